hapticd_test(glove_sim_physics_test SOURCES field_test.cpp sensor_model_test.cpp rigid_motion_test.cpp
             LIBS hapticd_glove_sim LABELS drivers glove sim)
hapticd_test(glove_sim_test SOURCES sim_glove_test.cpp motions_test.cpp
             LIBS hapticd_glove_sim hapticd_test_alloc LABELS drivers glove sim)
hapticd_test(glove_sim_run_test SOURCES sim_run_test.cpp LIBS hapticd_glove_replay
             LABELS drivers glove sim integration CLI)
