hapticd_test(glove_driver_contract_test SOURCES glove_driver_contract_test.cpp LIBS hapticd_core hapticd_test_alloc LABELS glove)
# One folder per implementation.
foreach(sub sim serial replay firmware)
  add_subdirectory(${sub})
endforeach()

# The pty glove (a glove on a pseudo-terminal), for the serial driver's tests and integration tests.
add_library(hapticd_pty_glove STATIC pty_glove.cpp)
target_link_libraries(hapticd_pty_glove PUBLIC hapticd_glove_protocol Threads::Threads)
hapticd_warnings(hapticd_pty_glove)
