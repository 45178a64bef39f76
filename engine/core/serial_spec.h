// The serial spec `serial:PATH[@BAUD]` (or `PATH[@BAUD]`): one parser and one baud limit for the glove
// and the servo board, the command line and the scene. Engine-side (pure text) so that the scene's
// validation can use it too; the tty setup is drivers/serial.
#pragma once

#include <string>

namespace hapticd {

// Every baud rate a spec may ask for, bits/s; the tty decides at open whether it can do it.
inline constexpr int kMinSerialBaud = 300;
inline constexpr int kMaxSerialBaud = 12'000'000;

struct SerialTarget {
  std::string path;  // e.g. /dev/ttyUSB0; symlinks are followed on every (re)open
  int baud = 0;      // bits/s
};

// "serial:PATH[@BAUD]" or "PATH[@BAUD]" → path and baud (default_baud without @). Throws InputError
// naming the spec for an empty path or a baud that is not an integer in [kMinSerialBaud, kMaxSerialBaud].
SerialTarget parse_serial_target(const std::string& spec, int default_baud);

}  // namespace hapticd
