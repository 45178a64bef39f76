# The simulated glove: ground-truth motions → raw MPU6050/HMC5883L counts, ground truth alongside.
add_library(hapticd_glove_sim field.cpp sensor_model.cpp motions.cpp pinch_motion.cpp sim_glove.cpp truth_row.cpp)
target_link_libraries(hapticd_glove_sim PUBLIC hapticd_hand hapticd_core)
hapticd_warnings(hapticd_glove_sim)
add_subdirectory(experiments)
