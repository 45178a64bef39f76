# hapticd_glove_protocol: the pure wire format (C encoder/decoder shared with the firmware) and the
# host's resynchronising parser. See PROTOCOL.md.
add_library(hapticd_glove_protocol glove_wire.c protocol.cpp)
target_link_libraries(hapticd_glove_protocol PUBLIC hapticd_core)
hapticd_warnings(hapticd_glove_protocol)

# hapticd_glove_serial: the serial glove driver (termios, reader thread, reconnect).
add_library(hapticd_glove_serial serial_glove.cpp)
target_link_libraries(hapticd_glove_serial PUBLIC hapticd_glove_protocol hapticd_serial Threads::Threads)
hapticd_warnings(hapticd_glove_serial)
