add_executable(hapticd main.cpp cmd_check.cpp cmd_run.cpp cmd_plot.cpp cmd_export.cpp drivers.cpp run_summary.cpp)
target_link_libraries(hapticd PRIVATE hapticd_core hapticd_scene hapticd_loop hapticd_record
                      hapticd_glove_serial hapticd_glove_replay CLI11::CLI11)
set_target_properties(hapticd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
hapticd_warnings(hapticd)
