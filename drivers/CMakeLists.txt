add_subdirectory(serial)
add_subdirectory(glove)
add_subdirectory(device)
add_subdirectory(rig)
# The drivers' scene declarations, handed to the scene parser by engine/app (engine/ never includes drivers/).
add_library(hapticd_driver_catalog driver_catalog.cpp)
target_link_libraries(hapticd_driver_catalog PUBLIC hapticd_core PRIVATE hapticd_glove_sim hapticd_glove_serial)
hapticd_warnings(hapticd_driver_catalog)
