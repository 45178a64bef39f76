hapticd_test(loop_test SOURCES timing_test.cpp runner_test.cpp device_stage_test.cpp device_field_stage_test.cpp LIBS hapticd_loop LABELS loop tsan)
hapticd_test(loop_alloc_test SOURCES alloc_test.cpp LIBS hapticd_loop hapticd_glove_sim hapticd_device_drivers hapticd_test_alloc LABELS loop)
