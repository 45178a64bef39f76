# The simulated fingertip device: servo rate limit and lag, recorded commands, motor report.
add_library(hapticd_device_sim sim_device.cpp)
target_link_libraries(hapticd_device_sim PUBLIC hapticd_device)
hapticd_warnings(hapticd_device_sim)
