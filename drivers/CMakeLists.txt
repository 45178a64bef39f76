add_subdirectory(glove)
add_subdirectory(device)
