# hapticd_fusion: calibration, orientation filters (gn-cf, madgwick, ekf, robust), the fusion stages of
# the loop, the BROAD metric and the single-sensor IMU log reader. Eigen for math; zlib and
# nlohmann-json privately for the log and calibration files.
add_library(hapticd_fusion
  calibration.cpp ekf.cpp filter.cpp fuse_stage.cpp gauss_newton.cpp gn_cf.cpp imu_log.cpp madgwick.cpp
  metric.cpp params.cpp registry.cpp robust.cpp)
target_link_libraries(hapticd_fusion PUBLIC hapticd_core PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
hapticd_warnings(hapticd_fusion)
