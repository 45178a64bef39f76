# Glove drivers; the contract they implement is engine/core/glove_driver.h.
add_subdirectory(sim)
add_subdirectory(serial)
add_subdirectory(replay)
add_subdirectory(firmware)
# --glove sim | serial:PATH[@BAUD] | replay:FILE (drivers/glove/factory.h)
add_library(hapticd_glove_drivers factory.cpp)
target_link_libraries(hapticd_glove_drivers PUBLIC hapticd_glove_sim hapticd_glove_serial hapticd_glove_replay hapticd_loop
                                                   hapticd_scene)
hapticd_warnings(hapticd_glove_drivers)
