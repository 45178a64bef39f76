# The hapticd executable: main.cpp and one file per subcommand (cmd_*.cpp).
add_executable(hapticd main.cpp cli_numbers.cpp cmd_check.cpp cmd_run.cpp run_session.cpp cmd_plot.cpp cmd_export.cpp
               cmd_fuse.cpp drivers.cpp run_summary.cpp cmd_bench.cpp cmd_bench_render.cpp cmd_bench_mesh.cpp
               cmd_bench_tick.cpp cmd_compare.cpp cmd_bench_tracking.cpp cmd_calibrate.cpp cmd_batch.cpp)
target_link_libraries(hapticd PRIVATE hapticd_core hapticd_scene hapticd_loop hapticd_record hapticd_hand
                      hapticd_calibrate hapticd_bench hapticd_sim_experiments
                      hapticd_glove_serial hapticd_glove_replay hapticd_glove_sim hapticd_publish hapticd_fusion
                      hapticd_device_drivers hapticd_glove_drivers hapticd_rig hapticd_driver_catalog
                      hapticd_render hapticd_device nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog)
set_target_properties(hapticd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
hapticd_warnings(hapticd)
