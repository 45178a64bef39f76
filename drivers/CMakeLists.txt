add_subdirectory(serial)
add_subdirectory(glove)
add_subdirectory(device)
add_subdirectory(rig)
