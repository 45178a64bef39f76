# The 3-wire fingertip platform: force → pose → wire lengths → servo angles → pulse widths (Eigen only).
add_library(hapticd_device params.cpp skin.cpp kinematics.cpp device.cpp)
target_link_libraries(hapticd_device PUBLIC hapticd_core hapticd_device_api)
hapticd_warnings(hapticd_device)
