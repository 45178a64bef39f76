include(GoogleTest)

# hapticd_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [LABELS l1 l2] [LOCK resource] [CLI])
# One GoogleTest executable; its tests are discovered when ctest runs (not at build time).
# CLI: the test runs the hapticd binary: it is built first, and hapticd::test::hapticd_exe()
# (tests/support/hapticd_exe.h) says where it is.
# LABELS tsan: the test exercises threads (publisher, recorder, serial readers, ring, runner); the TSan
# build (HAPTICD_SANITIZE=thread) builds only these (target tsan_all) and runs them (ctest -L tsan).
#
# The properties are set by a small script ctest includes after the discovery, not through
# gtest_discover_tests(PROPERTIES ...): CMake 3.25 flattens list values there, so a second label or
# environment variable turned into a bogus key/value pair (LOCK and two of the three variables were lost).
add_custom_target(tsan_all)
function(hapticd_test name)
  cmake_parse_arguments(T "CLI" "LOCK" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  if(T_CLI)
    target_link_libraries(${name} PRIVATE hapticd_test_cli)
    add_dependencies(${name} hapticd)
  endif()
  hapticd_warnings(${name})
  if("tsan" IN_LIST T_LABELS)
    add_dependencies(tsan_all ${name})
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    TEST_LIST ${name}_TESTS)
  set(env "HAPTICD_SOURCE_DIR=${CMAKE_SOURCE_DIR};HAPTICD_BINARY_DIR=${CMAKE_BINARY_DIR}")
  list(APPEND env ${HAPTICD_SANITIZER_ENV})  # empty unless HAPTICD_SANITIZE (cmake/Sanitizers.cmake)
  set(labels "${T_LABELS}")
  # LOCK: tests sharing a resource (e.g. "dds": processes and CPU-hungry Python clients) never run together
  set(lock "")
  if(T_LOCK)
    set(lock " RESOURCE_LOCK \"${T_LOCK}\"")
  endif()
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_properties.cmake")
  file(WRITE "${script}"
    "foreach(t IN LISTS ${name}_TESTS)\n"
    "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels}\" ENVIRONMENT \"${env}\"${lock})\n"
    "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()
