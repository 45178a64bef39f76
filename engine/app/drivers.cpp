#include "engine/app/drivers.h"

#include <charconv>

#include "drivers/device/factory.h"
#include "drivers/glove/replay/replay_glove.h"
#include "drivers/glove/serial/serial_glove.h"
#include "engine/scene/driver_options.h"

namespace hapticd::app {

namespace {
std::string kinds_of(const std::vector<scene::DriverDecl>& decls) {
  std::string s;
  for (const auto& d : decls) s += (s.empty() ? "" : ", ") + (d.argument.empty() ? d.kind : d.kind + ":" + d.argument);
  return s;
}
}  // namespace

scene::DriverSpec parse_driver_spec(const std::string& text, DriverRole role, const std::string& option) {
  const auto& decls = role == DriverRole::kGlove ? scene::glove_drivers() : scene::device_drivers();
  scene::DriverSpec s;
  s.text = text;
  const auto colon = text.find(':');
  s.kind = text.substr(0, colon);
  s.argument = colon == std::string::npos ? "" : text.substr(colon + 1);
  s.where.file = option;
  const scene::DriverDecl* d = scene::find_driver(decls, s.kind);
  const std::string expected = "expected one of: " + kinds_of(decls);
  if (d == nullptr) throw InputError(option + " " + text + ": unknown driver '" + s.kind + "'; " + expected);
  if (d->argument.empty() && colon != std::string::npos)
    throw InputError(option + " " + text + ": driver '" + s.kind + "' takes no argument");
  if (d->argument_required && s.argument.empty())
    throw InputError(option + " " + text + ": expected " + s.kind + ":" + d->argument);
  if (s.kind == "serial") (void)serial_target(s, 1);  // validates the baud rate
  return s;
}

SerialTarget serial_target(const scene::DriverSpec& s, int default_baud) {
  SerialTarget t{s.argument, default_baud};
  const auto at = s.argument.find('@');
  if (at == std::string::npos) return t;
  t.port = s.argument.substr(0, at);
  const std::string b = s.argument.substr(at + 1);
  int baud = 0;
  const auto [end, ec] = std::from_chars(b.data(), b.data() + b.size(), baud);
  if (t.port.empty() || ec != std::errc() || end != b.data() + b.size() || baud <= 0)
    throw InputError(s.text + ": expected serial:DEVICE@BAUD with a positive integer baud rate");
  t.baud = baud;
  return t;
}

// ---- glove implementations register here, one line each:
//   if (s.kind == "sim") return glove::make_sim_glove(spec, m);
std::unique_ptr<glove::GloveDriver> make_glove(const scene::DriverSpec& s, const scene::SceneSpec& spec,
                                               const loop::Model& m) {
  if (s.kind == "none") return nullptr;
  if (s.kind == "serial") {
    const SerialTarget t = serial_target(s, 500000);  // the firmware's default baud
    glove::SerialGloveParams p;
    p.path = t.port;
    p.baud = t.baud;
    p.tracking_timeout_s = spec.glove.options.number("timeout_s", p.tracking_timeout_s);
    return std::make_unique<glove::SerialGlove>(p);
  }
  if (s.kind == "replay")
    return std::make_unique<glove::ReplayGlove>(s.argument, m.loop.rate_hz, spec.glove.options.boolean("loop", false));
  throw NotBuiltYet("glove driver '" + s.text + "' is not built yet (drivers/glove/" + s.kind + ")");
}

// ---- device implementations register here, one line each:
//   if (s.kind == "sim") return device::make_sim_device(dev, spec, m);
std::unique_ptr<device::DeviceDriver> make_device(const scene::DriverSpec& s, const scene::DeviceSpec&,
                                                  const scene::SceneSpec&, const loop::Model& m) {
  // sim and serial: one driver for every device of the Model (drivers/device/factory.h)
  if (s.kind == "sim" || s.kind == "serial") return device::make_device_driver(s.text, m.device, m.dt_s);
  throw NotBuiltYet("device driver '" + s.text + "' is not built yet (drivers/device/" + s.kind + ")");
}

}  // namespace hapticd::app
