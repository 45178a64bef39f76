# Benchmarks of the tick that need no driver: `hapticd bench render` (the act half on a scene's script).
add_library(hapticd_bench render_bench.cpp)
target_link_libraries(hapticd_bench PUBLIC hapticd_loop)
hapticd_warnings(hapticd_bench)
