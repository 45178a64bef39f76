include(GoogleTest)

# hapticd_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [LABELS l1 l2] [LOCK resource])
# One GoogleTest executable; its tests are discovered when ctest runs (not at build time).
function(hapticd_test name)
  cmake_parse_arguments(T "" "LOCK" "SOURCES;LIBS;LABELS" ${ARGN})
  # LOCK: tests sharing a resource (e.g. "dds": processes and CPU-hungry Python clients) never run together
  set(lock_property)
  if(T_LOCK)
    set(lock_property RESOURCE_LOCK ${T_LOCK})
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  hapticd_warnings(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    PROPERTIES LABELS "${T_LABELS}" ${lock_property} ENVIRONMENT "HAPTICD_SOURCE_DIR=${CMAKE_SOURCE_DIR};HAPTICD_BINARY_DIR=${CMAKE_BINARY_DIR};HAPTICD_EXE=${CMAKE_BINARY_DIR}/hapticd")
endfunction()
