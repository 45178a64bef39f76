# hapticd_serial: PATH@BAUD specs and tty setup, shared by the serial glove and the serial servo board.
add_library(hapticd_serial serial_port.cpp serial_baud_linux.cpp)
target_link_libraries(hapticd_serial PUBLIC hapticd_core)
hapticd_warnings(hapticd_serial)
