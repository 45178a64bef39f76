# The fingertip-device driver contract; implementations live in subfolders (sim/, serial/).
add_library(hapticd_device_api INTERFACE)
target_include_directories(hapticd_device_api INTERFACE ${PROJECT_SOURCE_DIR})
foreach(sub sim serial)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
# --device sim | serial:PATH[@BAUD]
add_library(hapticd_device_drivers factory.cpp)
target_link_libraries(hapticd_device_drivers PUBLIC hapticd_device_sim hapticd_device_serial)
hapticd_warnings(hapticd_device_drivers)
