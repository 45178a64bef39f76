#include "engine/app/drivers.h"
#include "engine/loop/model.h"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "drivers/glove/sim/sim_glove.h"
#include "engine/hand/hand_model.h"

#include "drivers/device/factory.h"
#include "drivers/driver_catalog.h"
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
  const auto& decls = role == DriverRole::kGlove ? hapticd::drivers::catalog().gloves
                                                   : hapticd::drivers::catalog().devices;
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

namespace {


// Typed scene options → the driver's string map (vectors as "x,y,z").
std::map<std::string, std::string> option_strings(const scene::OptionMap& options) {
  std::map<std::string, std::string> kv;
  for (const auto& [key, opt] : options.entries) {
    std::ostringstream s;
    s.precision(17);
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>) {
            s << (v ? "true" : "false");
          } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            for (size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
          } else {
            s << v;
          }
        },
        opt.value);
    kv[key] = s.str();
  }
  return kv;
}

std::unique_ptr<glove::GloveDriver> make_sim_glove(const scene::SceneSpec& spec, const loop::Model& m) {
  std::map<std::string, std::string> kv = option_strings(spec.glove.options);
  if (!kv.count("seed")) kv["seed"] = std::to_string(m.loop.seed);  // --seed / loop.seed
  glove::sim::SimGloveOptions o;
  try {
    o = glove::sim::parse_sim_glove_options(kv);
  } catch (const InputError& e) {
    throw InputError(spec.glove.options.where, e.what());
  }
  // the hand rests at the scene's wrist anchor unless the options place it
  if (!kv.count("palm_position_m")) o.motion_params.p_W_palm = spec.hand.X_WA.p_m;
  if (!kv.count("heading_deg")) {
    const Mat3 R = spec.hand.X_WA.q.toRotationMatrix();
    o.motion_params.heading_deg = rad_to_deg(std::atan2(R(1, 0), R(0, 0)));
  }
  auto g = std::make_unique<glove::sim::SimGlove>(loop::hand_model_from_scene(spec.hand), o);
  g->use_tick_clock(m.loop.rate_hz);  // read k at t = k / rate: deterministic offline, the loop's pace in real time
  return g;
}

}  // namespace

// ---- glove implementations register here, one line each, e.g.
//   if (s.kind == "sim") return make_sim_glove(ctx);  // offline: set_clock([&d = ctx.d] { return d.t_s; })
std::unique_ptr<glove::GloveDriver> make_glove(const scene::DriverSpec& s, const DriverContext& ctx) {
  const scene::SceneSpec& spec = ctx.spec;
  const loop::Model& m = ctx.m;
  if (s.kind == "none") return nullptr;
  if (s.kind == "sim") return make_sim_glove(spec, m);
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
  throw NotBuiltYet("glove driver '" + s.text + "' is not wired into hapticd run yet (drivers/glove/" + s.kind + ")");
}

// ---- device drivers register here: one driver serves every device of the Model (drivers/device/factory.h)
std::unique_ptr<device::DeviceDriver> make_devices(const scene::DriverSpec& s, const DriverContext& ctx) {
  if (s.kind == "sim" || s.kind == "serial") return device::make_device_driver(s.text, ctx.m.device, ctx.m.dt_s);
  throw NotBuiltYet("device driver '" + s.text + "' is not built yet (drivers/device/" + s.kind + ")");
}

}  // namespace hapticd::app
