hapticd_test(glove_driver_contract_test SOURCES glove_driver_contract_test.cpp LIBS hapticd_glove_api hapticd_test_alloc LABELS glove)
# One folder per implementation.
foreach(sub sim serial replay firmware)
  add_subdirectory(${sub})
endforeach()

# The fake glove on a pseudo-terminal, for the serial driver's tests and integration tests.
add_library(hapticd_fake_glove STATIC fake_glove.cpp)
target_link_libraries(hapticd_fake_glove PUBLIC hapticd_glove_protocol Threads::Threads)
hapticd_warnings(hapticd_fake_glove)
