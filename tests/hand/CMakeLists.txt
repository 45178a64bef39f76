hapticd_test(hand_test SOURCES hand_model_test.cpp kinematics_test.cpp LIBS hapticd_hand LABELS hand)
