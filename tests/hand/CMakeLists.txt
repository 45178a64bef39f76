hapticd_test(hand_test SOURCES hand_model_test.cpp kinematics_test.cpp joints_test.cpp calibration_test.cpp
             LIBS hapticd_hand hapticd_test_alloc LABELS hand)
