hapticd_test(glove_sim_physics_test SOURCES field_test.cpp sensor_model_test.cpp rigid_motion_test.cpp
             LIBS hapticd_glove_sim LABELS drivers glove sim)
