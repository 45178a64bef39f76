# Cost of the device stage: run `build/tests/bench/device/device_bench`.
add_executable(device_bench device_bench.cpp)
target_link_libraries(device_bench PRIVATE hapticd_device benchmark::benchmark)
hapticd_warnings(device_bench)
