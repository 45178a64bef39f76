# Glove drivers; the contract they implement is engine/core/glove_driver.h.
add_subdirectory(sim)
add_subdirectory(serial)
add_subdirectory(replay)
add_subdirectory(firmware)
