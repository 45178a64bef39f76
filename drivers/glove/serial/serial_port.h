// POSIX serial port setup: raw 8N1, no flow control, any baud rate (termios2/BOTHER on Linux for
// rates without a B-constant). Off the real-time path.
#pragma once

#include <string>

namespace hapticd::glove {

// Opens path non-blocking and configures it; returns the fd, or -1 with *error set.
int open_serial_port(const std::string& path, int baud, std::string* error);
// Sets an arbitrary baud rate on an open tty through termios2 (Linux). False on failure.
bool set_custom_baud(int fd, int baud);
// Reads back the configured output baud rate (termios2); -1 on failure.
int get_baud(int fd);

}  // namespace hapticd::glove
