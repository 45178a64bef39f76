hapticd_test(loop_test SOURCES timing_test.cpp stage_timing_test.cpp runner_test.cpp hand_worker_test.cpp device_stage_test.cpp device_field_stage_test.cpp tracker_stage_test.cpp LIBS hapticd_loop LABELS loop tsan)
hapticd_test(loop_alloc_test SOURCES alloc_test.cpp LIBS hapticd_loop hapticd_glove_sim hapticd_device_drivers hapticd_test_alloc LABELS loop)
# run_summary.cpp (part of the hapticd executable) is compiled in to check the summary's non-finite line
hapticd_test(loop_nonfinite_test SOURCES nonfinite_test.cpp ${PROJECT_SOURCE_DIR}/engine/app/run_summary.cpp LIBS hapticd_loop hapticd_glove_sim hapticd_test_alloc LABELS loop)
hapticd_test(loop_sample_time_test SOURCES sample_time_test.cpp LIBS hapticd_loop hapticd_calibrate hapticd_glove_sim LABELS loop)
hapticd_test(loop_watchdog_test SOURCES watchdog_test.cpp LIBS hapticd_loop hapticd_test_alloc LABELS loop)
hapticd_test(loop_object_command_test SOURCES object_command_test.cpp LIBS hapticd_loop hapticd_test_alloc LABELS loop)
hapticd_test(loop_two_hands_test SOURCES two_hands_test.cpp LIBS hapticd_loop hapticd_glove_sim hapticd_device_drivers hapticd_test_alloc LABELS loop tsan)
