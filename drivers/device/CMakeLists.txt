# The fingertip-device driver contract; implementations live in subfolders (sim/, serial/).
add_library(hapticd_device_api INTERFACE)
target_include_directories(hapticd_device_api INTERFACE ${PROJECT_SOURCE_DIR})
foreach(sub sim serial)
  add_subdirectory(${sub})
endforeach()
# --device sim | serial:PATH[@BAUD]
add_library(hapticd_device_drivers factory.cpp)
target_link_libraries(hapticd_device_drivers PUBLIC hapticd_device_sim hapticd_device_serial)
hapticd_warnings(hapticd_device_drivers)
