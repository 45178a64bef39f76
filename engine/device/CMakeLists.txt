# The 3-wire fingertip platform: force → pose → wire lengths → servo angles → pulse widths (Eigen only).
# calibration.cpp reads the per-device calibration file (JSON, header-only nlohmann, private; off the hot path).
add_library(hapticd_device params.cpp skin.cpp kinematics.cpp device.cpp calibration.cpp)
target_link_libraries(hapticd_device PUBLIC hapticd_core PRIVATE nlohmann_json::nlohmann_json)
hapticd_warnings(hapticd_device)
