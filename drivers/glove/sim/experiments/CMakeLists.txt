# The seed paper's experiments on the simulated glove (`hapticd bench tracking`, the scripted calibration of
# `hapticd calibrate`): the calibration session and tracking through the loop's tick, scored against the
# simulator's exact truth. The experiments themselves are scenes: scenes/experiments/.
add_library(hapticd_sim_experiments tracking.cpp)
target_link_libraries(hapticd_sim_experiments PUBLIC hapticd_calibrate hapticd_glove_sim PRIVATE hapticd_glove_replay hapticd_driver_catalog nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(hapticd_sim_experiments PRIVATE HAPTICD_SOURCE_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/scenes/experiments")
hapticd_warnings(hapticd_sim_experiments)
