hapticd_test(glove_driver_contract_test SOURCES glove_driver_contract_test.cpp LIBS hapticd_glove_api hapticd_test_alloc LABELS glove)
# One folder per implementation.
foreach(sub sim serial replay firmware)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
