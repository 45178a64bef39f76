#include "engine/app/drivers.h"

#include "drivers/device/factory.h"
#include "drivers/driver_catalog.h"
#include "drivers/glove/factory.h"
#include "engine/core/serial_spec.h"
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
  const auto& decls =
      role == DriverRole::kGlove ? hapticd::drivers::catalog().gloves : hapticd::drivers::catalog().devices;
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
  if (s.kind == "serial") {
    try {
      (void)parse_serial_target(s.argument, 1);  // validates the path and baud rate
    } catch (const InputError& e) {
      throw InputError(option + " " + text + ": " + e.what());
    }
  }
  return s;
}

// A simulated glove or simulated devices join the rig; every other kind comes from its factory.
std::unique_ptr<glove::GloveDriver> make_glove(const scene::DriverSpec& s, const DriverContext& ctx) {
  if (s.kind == "none") {
    // the scene's own `driver: none` is checked by the parser; --glove none is checked here, by the same rule
    if (!ctx.spec.script || ctx.spec.script->empty())
      throw InputError(s.where.file + " " + s.text + ": " + ctx.spec.file +
                       " has no 'script:' section, so nothing would move the fingertips "
                       "(a run without a glove needs scripted fingertips, engine/scene/README.md Script)");
    return nullptr;
  }
  if (s.kind == "sim") return ctx.rig.add_glove(glove::make_sim_glove(ctx.spec, ctx.m));
  if (glove::glove_driver_built(s.kind)) return glove::make_glove_driver(s, ctx.spec, ctx.m);
  throw NotBuiltYet("glove driver '" + s.text + "' is not wired into hapticd run yet (drivers/glove/" + s.kind + ")");
}

std::unique_ptr<device::DeviceDriver> make_devices(const scene::DriverSpec& s, const DriverContext& ctx) {
  if (s.kind == "sim") return ctx.rig.add_devices(device::make_sim_device(ctx.m.device, ctx.m.dt_s));
  if (s.kind == "serial") return device::make_device_driver(s.text, ctx.m.device, ctx.m.dt_s);
  throw NotBuiltYet("device driver '" + s.text + "' is not built yet (drivers/device/" + s.kind + ")");
}

}  // namespace hapticd::app
