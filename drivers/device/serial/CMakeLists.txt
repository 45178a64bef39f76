# The serial servo-board driver (termios) and its wire protocol (PROTOCOL.md).
add_library(hapticd_device_serial servo_protocol.cpp serial_device.cpp)
target_link_libraries(hapticd_device_serial PUBLIC hapticd_core hapticd_serial Threads::Threads)
hapticd_warnings(hapticd_device_serial)
