#include "engine/core/serial_spec.h"

#include <charconv>

#include "engine/core/error.h"

namespace hapticd {

SerialTarget parse_serial_target(const std::string& spec, int default_baud) {
  const std::string s = spec.rfind("serial:", 0) == 0 ? spec.substr(7) : spec;
  SerialTarget t{s, default_baud};
  const size_t at = s.rfind('@');
  if (at != std::string::npos) {
    const std::string b = s.substr(at + 1);
    int baud = 0;
    const auto [end, ec] = std::from_chars(b.data(), b.data() + b.size(), baud);
    if (b.empty() || ec != std::errc() || end != b.data() + b.size() || baud < kMinSerialBaud || baud > kMaxSerialBaud)
      throw InputError("serial spec '" + spec + "': baud rate '" + b + "' is not an integer number of bits/s in " +
                       std::to_string(kMinSerialBaud) + "…" + std::to_string(kMaxSerialBaud));
    t.path = s.substr(0, at);
    t.baud = baud;
  }
  if (t.path.empty())
    throw InputError("serial spec '" + spec + "': no device path (expected serial:/dev/ttyUSB0[@BAUD])");
  return t;
}

}  // namespace hapticd
