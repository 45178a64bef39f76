# The glove driver contract; implementations live in subfolders (sim/, serial/, replay/).
add_library(hapticd_glove_api INTERFACE)
target_link_libraries(hapticd_glove_api INTERFACE hapticd_core)
foreach(sub sim serial replay firmware)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
