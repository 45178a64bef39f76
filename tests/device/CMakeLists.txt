hapticd_test(device_test SOURCES kinematics_test.cpp skin_test.cpp device_step_test.cpp calibration_test.cpp
             compile_test.cpp
             LIBS hapticd_device hapticd_test_alloc LABELS device)
