hapticd_test(hand_test SOURCES hand_model_test.cpp kinematics_test.cpp kinematics_dh_test.cpp joints_test.cpp
             calibration_test.cpp heading_constraint_test.cpp device_field_test.cpp layouts_test.cpp
             mag_free_test.cpp joint_filter_test.cpp tracker_fusion_test.cpp
             LIBS hapticd_hand hapticd_fusion hapticd_test_alloc LABELS hand)

# The commands, end to end (COMMAND hapticd: CMake runs the built target).
add_test(NAME hand_bench_tracking_exact
         COMMAND hapticd bench tracking --filter exact --experiment exp2_flexion --experiment exp3_devices)
set_tests_properties(hand_bench_tracking_exact PROPERTIES LABELS hand
  PASS_REGULAR_EXPRESSION "\"experiment\":\"exp2_flexion\",\"layout\":\"paper-12\",\"filter\":\"exact\",\
\"devices\":false,.*\"joint_rmse_deg\":0\\.0[0-9]*,.*\"experiment\":\"exp3_devices\",\"layout\":\"devices-11\"")
add_test(NAME hand_calibrate_sim
         COMMAND hapticd calibrate scenes/demo.yaml --out ${CMAKE_BINARY_DIR}/hand_calibrate_demo.json)
set_tests_properties(hand_calibrate_sim PROPERTIES LABELS hand WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  PASS_REGULAR_EXPRESSION "wrote .*hand_calibrate_demo.json")
add_test(NAME hand_bench_bad_filter COMMAND hapticd bench tracking --filter nope --experiment exp1_fixed)
set_tests_properties(hand_bench_bad_filter PROPERTIES LABELS hand WILL_FAIL TRUE)
# An experiment scene's glove options reach the bench: its duration_s makes a two-minute trial, which
# reports its first and last minute (exact orientations: the error left is the unsensed thumb IP's coupling).
add_test(NAME hand_bench_tracking_minutes
         COMMAND hapticd bench tracking --filter exact --experiment scenes/tests/natural_2min_devices.yaml)
set_tests_properties(hand_bench_tracking_minutes PROPERTIES LABELS hand WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  PASS_REGULAR_EXPRESSION "\"experiment\":\"natural_2min_devices\",.*\"joint_rmse_minute_deg\":\\{\"first\":0\\.[0-9]+,\"last\":0\\.[0-9]+\\}")
