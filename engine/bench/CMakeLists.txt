# Benchmarks: `hapticd bench render` (the act half on a scene's script), `hapticd bench mesh` (a large mesh
# collider's start-up, per phase), `hapticd bench tick` (the whole tick on a replayed glove stream, per
# stage, beside Bullet's own contactTest: the floor).
add_library(hapticd_bench render_bench.cpp mesh_bench.cpp tick_bench.cpp)
target_link_libraries(hapticd_bench PUBLIC hapticd_loop hapticd_scene hapticd_contact PRIVATE PkgConfig::BULLET64)
hapticd_warnings(hapticd_bench)
