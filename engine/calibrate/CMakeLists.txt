# The hand calibration session: the paper's steps (and 1b, 2b) over raw glove frames, through the loop's tick.
add_library(hapticd_calibrate hand_calibrator.cpp routine.cpp)
target_link_libraries(hapticd_calibrate PUBLIC hapticd_loop hapticd_hand hapticd_fusion)
hapticd_warnings(hapticd_calibrate)
