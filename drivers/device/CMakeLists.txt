# The fingertip-device driver contract; implementations live in subfolders (sim/, serial/).
add_library(hapticd_device_api INTERFACE)
target_include_directories(hapticd_device_api INTERFACE ${PROJECT_SOURCE_DIR})
foreach(sub sim serial)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
