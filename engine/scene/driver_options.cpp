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
           // keys, units and defaults: drivers/glove/sim/README.md (SimGloveOptions)
           integer("seed", "seed of every random draw: sensor errors, noise, misplacement, random motion (default 1)", 0, 9.0e15),
           string("motion", "hand motion, names joined with '+': still, calib_flat, calib_pinch, eight_fixed, eight_follow, "
                            "index_flexion, index_abduction, grasp_rotation, random/natural (default still)"),
           num("duration_s", "length of still/random/grasp_rotation, s (default: the motion's own)", 0, 1e6),
           boolean("repeat", "loop the motion (default false)"),
           num("heading_deg", "direction of the fingers at rest, degrees counter-clockwise from east (default 30)", -360, 360),
           numbers("palm_position_m", "palm origin at rest in W, m (default 0, 0.3, 1.0)", 3),
           num("eight_length_m", "Exp. 1 path length, m (default 0.9)", 0.01, 10),
           num("eight_follow_gain", "eight_follow: palm yaw per turn of the path tangent (default 1/3)", -2, 2),
           num("transition_s", "smooth join between motions of a sequence, s (default 1)", 0.01, 60),
           num("rate_hz", "IMU sample and frame rate, Hz (default 1000)", 1, 8000),
           boolean("noise", "white noise and gyroscope bias random walk (default true)"),
           boolean("imperfections", "biases, scale and cross-axis errors, sensor misplacement (default true)"),
           num("magnitude_uT", "Earth field magnitude, µT (default 47, Siena)", 0, 1000),
           num("inclination_deg", "Earth field inclination (dip), degrees, + down (default 59)", -90, 90),
           num("declination_deg", "Earth field declination, degrees, + east of north (default 3)", -180, 180),
           numbers("distortion_uT", "uniform static room field added to Earth's, W, µT (default 0, 0, 0)", 3),
           numbers("world_dipole_position_m", "position of a fixed magnetic object in W, m", 3),
           numbers("world_dipole_moment_Am2", "moment of that object, W, A·m² (default none)", 3),
           string("devices", "fingers carrying a device magnet: auto (the layout's on-device sensors), none, all, or e.g. thumb,index"),
           num("dipole_moment_Am2", "device magnet moment, A·m² (default 0.005)", 0, 1),
           numbers("dipole_axis", "moment direction in the carrying segment's frame (default 0, 0, 1)", 3),
           numbers("dipole_offset_mm", "magnet position from the sensor on the device, segment frame, mm (default 20, 0, 0)", 3),
           numbers("dipole_offset_distal_mm", "magnet position from the distal phalanx middle when no sensor rides the device, mm (default 0, 0, 12)", 3),
           num("motor_activity_gain", "moment × (1 + gain · motor activity) (default 0.2)", 0, 10),
           num("misplacement_mm", "1σ sensor position error on its segment, mm (default 1)", 0, 50),
           num("misplacement_deg", "1σ sensor mounting rotation error, degrees (default 2)", 0, 45),
           num("length_error", "1σ relative error of the true segment lengths vs the scene's hand (default 0)", 0, 0.5),
           num("acc_range_g", "MPU6050 accelerometer range: 2, 4, 8, 16 g (default 2)", 2, 16),
           num("gyro_range_dps", "MPU6050 gyroscope range: 250, 500, 1000, 2000 °/s (default 250)", 250, 2000),
           num("mag_gain_Ga", "HMC5883L range: 0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1 Ga (default 1.3)", 0.88, 8.1),
           num("mag_rate_hz", "HMC5883L output rate, Hz (default 75)", 0.75, 8000),
           num("gyro_bias_dps", "1σ gyroscope zero-rate offset per axis, °/s (default 3)", 0, 100),
           num("gyro_noise_dps_rtHz", "gyroscope noise density, °/s/√Hz (default 0.005)", 0, 1),
           num("gyro_bias_walk_dps_rtS", "gyroscope bias random walk, °/s/√s (default 0.0005)", 0, 1),
           num("acc_noise_ug_rtHz", "accelerometer noise density, µg/√Hz (default 400)", 0, 1e5),
           num("mag_noise_uT", "magnetometer rms noise, µT (default 0.2)", 0, 100),
           num("mag_bias_uT", "1σ magnetometer offset per axis, µT (default 3)", 0, 1000),
           num("temperature_C", "MPU6050 temperature reported, °C (default 30)", -40, 85),
           num("stencil_step_s", "finite-difference step of the kinematics, s (default 0.001)", 1e-5, 0.05),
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
