# The loop: Model/Data, the stage pipeline, the two clocks, the watchdog, stop signals.
add_library(hapticd_loop model.cpp compile.cpp columns.cpp stages.cpp step.cpp timing.cpp clock.cpp realtime.cpp runner.cpp hand_worker.cpp stop_signal.cpp)
target_link_libraries(hapticd_loop PUBLIC hapticd_core hapticd_scene hapticd_fusion hapticd_hand hapticd_device hapticd_render Threads::Threads)
hapticd_warnings(hapticd_loop)
