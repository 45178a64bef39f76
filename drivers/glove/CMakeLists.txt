# The glove driver contract; implementations live in subfolders (sim/, serial/, replay/).
add_library(hapticd_glove_api INTERFACE)
target_link_libraries(hapticd_glove_api INTERFACE hapticd_core)
foreach(sub sim serial replay firmware)
  add_subdirectory(${sub})
endforeach()
