# hapticd_rig: the simulated glove and devices of a run, their motors linked to the glove explicitly.
add_library(hapticd_rig sim_rig.cpp)
target_link_libraries(hapticd_rig PUBLIC hapticd_glove_sim hapticd_device_sim)
hapticd_warnings(hapticd_rig)
