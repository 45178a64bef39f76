#include "engine/scene/driver_options.h"

namespace hapticd::scene {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

OptionDecl num(std::string key, std::string doc, double lo = -kInf, double hi = kInf) {
  OptionDecl d;
  d.key = std::move(key);
  d.type = OptionType::kNumber;
  d.doc = std::move(doc);
  d.lo = lo;
  d.hi = hi;
  return d;
}
OptionDecl integer(std::string key, std::string doc, double lo, double hi) {
  OptionDecl d = num(std::move(key), std::move(doc), lo, hi);
  d.type = OptionType::kInteger;
  return d;
}
OptionDecl boolean(std::string key, std::string doc) {
  OptionDecl d = num(std::move(key), std::move(doc));
  d.type = OptionType::kBool;
  return d;
}
OptionDecl string(std::string key, std::string doc, std::vector<std::string> choices = {}) {
  OptionDecl d = num(std::move(key), std::move(doc));
  d.type = OptionType::kString;
  d.choices = std::move(choices);
  return d;
}
OptionDecl numbers(std::string key, std::string doc, size_t count) {
  OptionDecl d = num(std::move(key), std::move(doc));
  d.type = OptionType::kNumbers;
  d.count = count;
  return d;
}
}  // namespace

const std::vector<DriverDecl>& glove_drivers() {
  static const std::vector<DriverDecl> drivers = {
      {"sim", "", false, "simulated glove (drivers/glove/sim): exact ground truth, deterministic for a seed",
       {
           integer("seed", "noise seed (default: the loop's seed)", 0, 9.0e15),
           string("motion", "named hand motion the simulated wearer performs (default natural)"),
           num("magnitude_uT", "Earth field magnitude, µT (default 48)", 0, 1000),
           num("inclination_deg", "Earth field inclination (dip), degrees, + down (default 60)", -90, 90),
           num("declination_deg", "Earth field declination, degrees, + east of north (default 2)", -180, 180),
           boolean("noise", "add sensor noise and biases (default true)"),
           numbers("dipole_position_m", "position of a magnetic disturbance dipole in W, m", 3),
           numbers("dipole_moment_Am2", "moment of that dipole, A·m² (default none)", 3),
       }},
      {"serial", "DEVICE[@BAUD]", true, "the glove's Arduino over a serial port (drivers/glove/serial)",
       {
           num("timeout_s", "no-frame time after which tracking counts as lost, s (default 0.1)", 0, 60),
       }},
      {"replay", "FILE", true, "a recorded glove log (RUNDIR/glove.raw), replayed tick for tick (drivers/glove/replay)",
       {
           boolean("loop", "start again at the end (default false)"),
       }},
      {"none", "", false, "no glove: fingertips follow the scene's script", {}},
  };
  return drivers;
}

const std::vector<DriverDecl>& device_drivers() {
  static const std::vector<DriverDecl> drivers = {
      {"sim", "", false, "simulated fingertip device (drivers/device/sim)", {}},
      {"serial", "DEVICE[@BAUD]", true, "servo board over a serial port (drivers/device/serial)",
       {
           num("timeout_s", "write timeout, s (default 0.01)", 0, 60),
       }},
  };
  return drivers;
}

const DriverDecl* find_driver(const std::vector<DriverDecl>& drivers, const std::string& kind) {
  for (const auto& d : drivers)
    if (d.kind == kind) return &d;
  return nullptr;
}

}  // namespace hapticd::scene
