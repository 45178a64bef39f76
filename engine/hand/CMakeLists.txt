# Hand model, forward kinematics, joint estimation and calibration (seed paper §III).
add_library(hapticd_hand hand_model.cpp kinematics.cpp)
target_link_libraries(hapticd_hand PUBLIC hapticd_core)
hapticd_warnings(hapticd_hand)
