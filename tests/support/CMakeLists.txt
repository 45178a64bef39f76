# Test-only support: the heap-allocation counter (replaces global operator new/delete when linked).
add_library(hapticd_test_alloc STATIC alloc_counter.cpp)
target_include_directories(hapticd_test_alloc PUBLIC ${PROJECT_SOURCE_DIR})
hapticd_warnings(hapticd_test_alloc)
