# The 3-wire fingertip platform: force → pose → wire lengths → servo angles → pulse widths (Eigen only).
# calibration.cpp reads the per-device calibration file (JSON, header-only nlohmann, private; off the hot path).
add_library(hapticd_device params.cpp skin.cpp kinematics.cpp device.cpp calibration.cpp compile.cpp)
# compile.cpp: the scene's `devices:` section (engine/scene) → DeviceModel.
target_link_libraries(hapticd_device PUBLIC hapticd_core hapticd_device_api hapticd_scene
                      PRIVATE nlohmann_json::nlohmann_json)
hapticd_warnings(hapticd_device)
