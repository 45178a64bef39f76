# Hand model, forward kinematics, joint estimation and calibration (seed paper §III).
add_library(hapticd_hand hand_model.cpp kinematics.cpp joints.cpp calibration.cpp device_field.cpp heading_constraint.cpp
            joint_filter.cpp mag_free.cpp tracker_fusion.cpp compile.cpp)
# compile.cpp: the scene's `hand:` section (engine/scene) → HandModel.
target_link_libraries(hapticd_hand PUBLIC hapticd_core hapticd_scene PRIVATE nlohmann_json::nlohmann_json)
hapticd_warnings(hapticd_hand)
