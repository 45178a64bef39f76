add_executable(hapticd main.cpp cmd_check.cpp cmd_run.cpp cmd_plot.cpp cmd_export.cpp cmd_fuse.cpp drivers.cpp run_summary.cpp
               cmd_bench.cpp cmd_bench_render.cpp cmd_compare.cpp)
target_link_libraries(hapticd PRIVATE hapticd_core hapticd_scene hapticd_loop hapticd_record
                      hapticd_glove_serial hapticd_glove_replay hapticd_glove_sim hapticd_publish hapticd_fusion
                      hapticd_device_drivers hapticd_glove_drivers hapticd_rig hapticd_render hapticd_device nlohmann_json::nlohmann_json CLI11::CLI11)
set_target_properties(hapticd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
hapticd_warnings(hapticd)
# The bench group (cmd_bench.cpp) is always built (bench render); hand calibration and the tracking benchmark need the fusion filters and the simulated glove.
if(TARGET hapticd_fusion)
  target_sources(hapticd PRIVATE cmd_bench_tracking.cpp bench_tracking.cpp hand_calibrator.cpp cmd_calibrate.cpp)
  target_link_libraries(hapticd PRIVATE hapticd_fusion hapticd_hand hapticd_glove_sim hapticd_glove_serial nlohmann_json::nlohmann_json)
  target_compile_definitions(hapticd PRIVATE HAPTICD_HAVE_TRACKING=1)
endif()
