# Run recording (binary + CSV logs, manifest) and plots. OpenCV stays inside this module.
add_library(hapticd_record log_file.cpp recorder.cpp plot.cpp plots.cpp compare.cpp truth.cpp
            hand_geometry.cpp mcap_writer.cpp ros2_messages.cpp mcap_export.cpp)
target_link_libraries(hapticd_record PUBLIC hapticd_loop PRIVATE hapticd::opencv nlohmann_json::nlohmann_json Threads::Threads)
hapticd_warnings(hapticd_record)
