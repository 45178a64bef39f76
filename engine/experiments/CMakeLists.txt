# The seed paper's experiments on the simulated glove (hapticd bench tracking). Like engine/app, this
# module composes the engine with a driver (the simulator, for its ground truth).
add_library(hapticd_experiments tracking.cpp render_bench.cpp)
target_link_libraries(hapticd_experiments PUBLIC hapticd_calibrate hapticd_glove_sim PRIVATE nlohmann_json::nlohmann_json)
hapticd_warnings(hapticd_experiments)
target_compile_definitions(hapticd_experiments PRIVATE HAPTICD_SOURCE_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/scenes/experiments")
