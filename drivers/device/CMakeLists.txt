# Fingertip-device drivers; the contract they implement is engine/core/device_driver.h.
add_subdirectory(sim)
add_subdirectory(serial)
# --device sim | serial:PATH[@BAUD]
add_library(hapticd_device_drivers factory.cpp)
target_link_libraries(hapticd_device_drivers PUBLIC hapticd_device_sim hapticd_device_serial)
hapticd_warnings(hapticd_device_drivers)
