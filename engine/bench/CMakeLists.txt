# Benchmarks that need no driver: `hapticd bench render` (the act half on a scene's script) and
# `hapticd bench mesh` (a large mesh collider's start-up, per phase).
add_library(hapticd_bench render_bench.cpp mesh_bench.cpp)
target_link_libraries(hapticd_bench PUBLIC hapticd_loop hapticd_scene hapticd_contact)
hapticd_warnings(hapticd_bench)
