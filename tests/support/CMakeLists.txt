# Test-only support: the heap-allocation counter (replaces global operator new/delete when linked).
add_library(hapticd_test_alloc STATIC alloc_counter.cpp)
target_include_directories(hapticd_test_alloc PUBLIC ${PROJECT_SOURCE_DIR})
hapticd_warnings(hapticd_test_alloc)

# Test-only support: where the hapticd binary is (tests that run it: hapticd_test(... CLI)).
add_library(hapticd_test_cli STATIC hapticd_exe.cpp)
target_include_directories(hapticd_test_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hapticd_test_cli PRIVATE HAPTICD_EXE_PATH="$<TARGET_FILE:hapticd>")
hapticd_warnings(hapticd_test_cli)
