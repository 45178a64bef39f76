// The serial module shared by the glove and the device drivers: the `PATH[@BAUD]` spec (one parser,
// one baud limit: engine/core/serial_spec.h) and POSIX tty setup (raw 8N1, no flow control, any baud
// rate: a B-constant when one exists, else termios2/BOTHER on Linux). Off the real-time path.
#pragma once

#include <string>

#include "engine/core/serial_spec.h"

namespace hapticd::serial {

// Opens path non-blocking and configures it; returns the fd, or -1 with *error set. Input and output
// queued before the open are flushed (bytes from before we were listening may be half frames).
int open_port(const std::string& path, int baud, std::string* error);
// Sets an arbitrary baud rate on an open tty through termios2 (Linux). False on failure.
bool set_custom_baud(int fd, int baud);
// Reads back the configured output baud rate (termios2); -1 on failure.
int get_baud(int fd);

}  // namespace hapticd::serial
