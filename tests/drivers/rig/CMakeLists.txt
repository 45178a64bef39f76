hapticd_test(sim_rig_test SOURCES sim_rig_test.cpp
             LIBS hapticd_rig hapticd_glove_drivers hapticd_device_drivers hapticd_glove_replay hapticd_test_alloc LABELS drivers rig sim)
