#include "engine/device/compile.h"

#include <string>

#include "engine/core/error.h"
#include "engine/device/calibration.h"

namespace hapticd::device {

namespace {

const std::vector<std::string>& geometry_keys() {
  static const std::vector<std::string> keys = {
      "phi0_deg",        "r_static_m",     "r_mobile_m",      "rest_height_m", "spool_radius_m", "horn_radius_m",
      "horn_guide_m",    "horn_rest_deg",  "position_x_m",    "position_y_m",  "position_z_m",   "motor_radius_m",
      "motor_height_m",  "skin_b_n_m",     "skin_m_1_m",      "skin_k_n_m",    "tilt_max_deg",   "tilt_full_force_n",
      "contact_gap_m",   "engage_force_n", "force_cutoff_hz", "frame_hz",      "slew_deg_s",     "servo_speed_deg_s",
      "servo_range_deg", "neutral_us",     "us_per_deg",      "min_us",        "max_us",
  };
  return keys;
}

}  // namespace

DeviceParams params_from_scene(const scene::DeviceSpec& spec, int index) {
  const std::string ctx = "devices[" + std::to_string(index) + "].geometry";
  const scene::ParamMap& g = spec.geometry;
  g.check_keys(geometry_keys(), ctx);
  DeviceParams p;
  p.finger = spec.finger;
  p.name = std::string(kFingerNames[static_cast<size_t>(spec.finger)]);
  Geometry& geo = p.geometry;
  auto num = [&](const char* key, double& dst, double scale = 1.0) {
    if (g.has(key)) dst = g.get(key, 0.0) * scale;
  };
  num("phi0_deg", geo.phi0_rad, kRadPerDeg);
  num("r_static_m", geo.r_static_m);
  num("r_mobile_m", geo.r_mobile_m);
  num("rest_height_m", geo.rest_height_m);
  const bool horn = g.has("horn_radius_m") || g.has("horn_guide_m") || g.has("horn_rest_deg");
  if (horn && g.has("spool_radius_m"))
    throw InputError(g.entries.at("spool_radius_m").where,
                     "key 'spool_radius_m': a device is driven by a spool or by a horn, not both (in " + ctx + ")");
  geo.actuation = horn ? Actuation::kHorn : Actuation::kSpool;
  num("spool_radius_m", geo.spool_radius_m);
  num("horn_radius_m", geo.horn_radius_m);
  num("horn_guide_m", geo.horn_guide_m);
  num("horn_rest_deg", geo.horn_rest_rad, kRadPerDeg);
  num("position_x_m", geo.p_GF_m.x());
  num("position_y_m", geo.p_GF_m.y());
  num("position_z_m", geo.p_GF_m.z());
  num("motor_radius_m", geo.motor_radius_m);
  num("motor_height_m", geo.motor_height_m);
  if (g.has("skin_k_n_m")) {
    if (g.has("skin_b_n_m") || g.has("skin_m_1_m"))
      throw InputError(
          g.entries.at("skin_k_n_m").where,
          "key 'skin_k_n_m': the linear skin law (skin_k_n_m) excludes Serina's (skin_b_n_m, skin_m_1_m) (in " + ctx +
              ")");
    p.skin.law = SkinLaw::kLinear;
    num("skin_k_n_m", p.skin.linear_k_N_m);
  }
  num("skin_b_n_m", p.skin.serina_b_N_m);
  num("skin_m_1_m", p.skin.serina_m_1_m);
  RenderParams& r = p.render;
  r.f_max_N = spec.max_force_N;
  num("tilt_max_deg", r.tilt_max_rad, kRadPerDeg);
  num("tilt_full_force_n", r.tilt_full_force_N);
  num("contact_gap_m", r.contact_gap_m);
  num("engage_force_n", r.engage_force_N);
  num("force_cutoff_hz", r.force_cutoff_hz);
  num("frame_hz", r.frame_hz);
  num("slew_deg_s", r.slew_deg_s);
  num("servo_speed_deg_s", p.servo.speed_deg_s);
  num("servo_range_deg", p.servo.range_deg);
  for (ServoCalibration& c : p.calibration) {
    num("neutral_us", c.neutral_us);
    num("us_per_deg", c.us_per_deg);
    num("min_us", c.min_us);
    num("max_us", c.max_us);
  }
  // The calibration file (per servo) wins over the scene's all-servo values.
  if (!spec.calibration_file.empty()) {
    try {
      load_calibration_file(spec.calibration_file, p);
    } catch (const InputError& e) {
      throw InputError(spec.calibration_where,
                       std::string("devices[") + std::to_string(index) + "].calibration: " + e.what());
    }
  }
  try {
    validate(p, "devices[" + std::to_string(index) + "]");
  } catch (const InputError& e) {
    // Point at the scene key the message names (e.g. "geometry.r_static" ← r_static_m), else the device.
    const std::string msg = e.what();
    for (const auto& [key, param] : g.entries) {
      const std::string stem = key.substr(0, key.rfind('_'));
      if (msg.find("." + stem + ":") != std::string::npos || msg.find("." + key + ":") != std::string::npos)
        throw InputError(param.where, msg);
    }
    throw InputError(spec.where, msg);
  }
  return p;
}

DeviceModel compile(const std::vector<scene::DeviceSpec>& devices, double loop_rate_hz) {
  if (devices.size() > static_cast<size_t>(kMaxDevices))
    throw InputError(devices[kMaxDevices].where, "devices: at most " + std::to_string(kMaxDevices) + " devices");
  std::vector<DeviceParams> params;
  for (size_t i = 0; i < devices.size(); ++i) params.push_back(params_from_scene(devices[i], static_cast<int>(i)));
  try {
    return make_device_model(params, loop_rate_hz);
  } catch (const InputError& e) {
    throw InputError(devices.empty() ? SourceLocation{} : devices[0].where, e.what());
  }
}

}  // namespace hapticd::device
