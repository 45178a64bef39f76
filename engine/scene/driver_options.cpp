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
      // Keys and defaults: drivers/glove/sim (SimGloveOptions, parse_sim_glove_options), which also
      // checks the values this table cannot (motion names, sensor range tables).
      {"sim", "", false, "simulated glove (drivers/glove/sim): exact ground truth, deterministic for a seed",
       {
           integer("seed", "noise and random-motion seed (default 1)", 0, 9.0e15),
           string("motion", "motion name(s) joined with '+': still, calib_flat, calib_pinch, eight_fixed, eight_follow, index_flexion, index_abduction, grasp_rotation, random (default still)"),
           num("duration_s", "still/random/grasp_rotation length, s (0 = the motion's default)", 0, kInf),
           boolean("repeat", "loop the motion (default false)"),
           num("heading_deg", "direction of the fingers, degrees counter-clockwise from east (default 30)"),
           numbers("palm_position_m", "palm origin at rest in W, m (default [0, 0.3, 1])", 3),
           num("eight_length_m", "Exp. 1 path length, m (default 0.9)", 0, kInf),
           num("eight_follow_gain", "eight_follow: palm yaw gain (default 1/3)"),
           num("transition_s", "join between motions of a sequence, s (default 1)", 0, kInf),
           num("rate_hz", "IMU sample rate = frame rate, Hz (default 1000)", 0, kInf),
           boolean("noise", "white noise and gyroscope bias random walk (default true)"),
           boolean("imperfections", "unit-to-unit bias/scale/cross-axis, sensor misplacement (default true)"),
           num("earth_field_uT", "Earth field magnitude, µT", 0, 1000),
           num("inclination_deg", "Earth field inclination (dip), degrees, + down", -90, 90),
           num("declination_deg", "Earth field declination, degrees, + east of north", -180, 180),
           numbers("distortion_uT", "static field offset in W, µT", 3),
           string("devices", "fingers carrying device motors: auto, none, all or a comma list (default auto)"),
           num("dipole_moment_Am2", "servo motors' effective dipole moment, A·m² (default 0.005)", 0, kInf),
           numbers("dipole_axis", "moment direction in the carrying segment's frame", 3),
           numbers("dipole_offset_mm", "dipole position from the sensor on the device, mm", 3),
           numbers("dipole_offset_distal_mm", "dipole position from the distal segment's middle, mm", 3),
           num("motor_activity_gain", "moment × (1 + gain · activity) (default 0.2)", 0, kInf),
           num("misplacement_mm", "1σ sensor position error per axis, mm (default 1)", 0, kInf),
           num("misplacement_deg", "1σ sensor mounting rotation error per axis, degrees (default 2)", 0, kInf),
           num("length_error", "1σ relative error of the true segment lengths (default 0)", 0, kInf),
           num("acc_range_g", "accelerometer range, g: 2, 4, 8 or 16 (default 2)", 0, kInf),
           num("gyro_range_dps", "gyroscope range, °/s: 250, 500, 1000 or 2000 (default 250)", 0, kInf),
           num("mag_gain_Ga", "magnetometer range, Ga (default 1.3)", 0, kInf),
           num("mag_rate_hz", "magnetometer output rate, Hz (default 75)", 0, kInf),
           num("gyro_bias_dps", "gyroscope bias 1σ, °/s", 0, kInf),
           num("gyro_noise_dps_rtHz", "gyroscope noise density, °/s/√Hz", 0, kInf),
           num("gyro_bias_walk_dps_rtS", "gyroscope bias random walk, °/s/√s", 0, kInf),
           num("acc_noise_ug_rtHz", "accelerometer noise density, µg/√Hz", 0, kInf),
           num("mag_noise_uT", "magnetometer noise 1σ, µT", 0, kInf),
           num("mag_bias_uT", "magnetometer hard-iron bias 1σ, µT", 0, kInf),
           num("temperature_C", "sensor temperature, °C"),
           num("stencil_step_s", "finite-difference step for derivatives, s", 0, kInf),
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
