# engine/ (but engine/app) includes nothing from drivers/; the second test proves the check can fail.
set(check ${CMAKE_CURRENT_SOURCE_DIR}/engine_includes_no_drivers.cmake)
add_test(NAME layering_engine_includes_no_drivers COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${check})
add_test(NAME layering_check_rejects_a_drivers_include
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/bad_tree -P ${check})
set_tests_properties(layering_check_rejects_a_drivers_include PROPERTIES
  PASS_REGULAR_EXPRESSION "engine/loop/bad.h: #include \"drivers/glove/sim/sim_glove.h\""
  FAIL_REGULAR_EXPRESSION "allowed.cpp")
set_tests_properties(layering_engine_includes_no_drivers layering_check_rejects_a_drivers_include
                     PROPERTIES LABELS "drivers;layering")
