#include "drivers/glove/factory.h"

#include <cmath>
#include <map>
#include <sstream>

#include "drivers/glove/replay/replay_glove.h"
#include "drivers/glove/serial/serial_glove.h"
#include "drivers/serial/serial_port.h"
#include "engine/core/error.h"

namespace hapticd::glove {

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

}  // namespace

std::unique_ptr<sim::SimGlove> make_sim_glove(const scene::SceneSpec& spec, const loop::Model& m) {
  std::map<std::string, std::string> kv = option_strings(spec.glove.options);
  // the scene's glove seed, else loop.seed; --seed on the command line wins over both (a batch of seeds)
  if (!kv.count("seed") || m.loop.seed_from_command_line) kv["seed"] = std::to_string(m.loop.seed);
  sim::SimGloveOptions o;
  try {
    o = sim::parse_sim_glove_options(kv);
  } catch (const InputError& e) {
    throw InputError(spec.glove.options.where, e.what());
  }
  // the hand rests at the scene's wrist anchor unless the options place it
  if (!kv.count("palm_position_m")) o.motion_params.p_W_palm = spec.hand.X_WA.p_m;
  if (!kv.count("heading_deg")) {
    const Mat3 R = spec.hand.X_WA.q.toRotationMatrix();
    o.motion_params.heading_deg = rad_to_deg(std::atan2(R(1, 0), R(0, 0)));
  }
  auto g = std::make_unique<sim::SimGlove>(loop::hand_model_from_scene(spec.hand), o);
  g->use_tick_clock(m.loop.rate_hz);  // read k at t = k / rate: deterministic offline, the loop's pace in real time
  return g;
}

bool glove_driver_built(const std::string& kind) { return kind == "sim" || kind == "serial" || kind == "replay"; }

std::unique_ptr<GloveDriver> make_glove_driver(const scene::DriverSpec& s, const scene::SceneSpec& spec,
                                               const loop::Model& m) {
  if (s.kind == "sim") return make_sim_glove(spec, m);
  if (s.kind == "serial") {
    SerialGloveParams p = parse_serial_spec(s.argument);  // default baud: the firmware's
    const scene::OptionMap& o = spec.glove.options;
    p.tracking_timeout_s = o.number("timeout_s", p.tracking_timeout_s);
    try {  // the ranges the scene asks the glove for (HARDWARE.md); unset: what the glove reports
      if (o.has("acc_range_g")) p.ranges.acc = acc_range_from_g(o.number("acc_range_g", 0));
      if (o.has("gyro_range_dps")) p.ranges.gyro = gyro_range_from_dps(o.number("gyro_range_dps", 0));
      if (o.has("mag_gain_Ga")) p.ranges.mag = mag_gain_from_Ga(o.number("mag_gain_Ga", 0));
    } catch (const InputError& e) {
      throw InputError(o.where, e.what());
    }
    return std::make_unique<SerialGlove>(p);
  }
  if (s.kind == "replay")
    return std::make_unique<ReplayGlove>(s.argument, m.loop.rate_hz, spec.glove.options.boolean("loop", false));
  throw InputError("glove driver '" + s.text + "': not built (drivers/glove/" + s.kind + ")");
}

}  // namespace hapticd::glove
