// Scene → Model. Each stage owner compiles its Model part here, from its section of the SceneSpec,
// between the loop part and the column registry (which may depend on every part).
#include <algorithm>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/fusion/registry.h"
#include "engine/hand/calibration.h"
#include "engine/hand/heading_constraint.h"
#include "engine/loop/compile_device.h"
#include "engine/loop/model.h"
#include "engine/render/compile.h"
#include "engine/scene/spec.h"

namespace hapticd::loop {

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int layout_sensor_count(scene::SensorLayout l) {
  switch (l) {
    case scene::SensorLayout::kPaper12: return 12;
    case scene::SensorLayout::kDevices11: return 11;
    case scene::SensorLayout::kPrototype6: return 6;
    case scene::SensorLayout::kPrototype5: return 5;
  }
  return 0;
}

// One filter for every sensor of the layout, parameters from the scene's `filter:` section; a bad key
// or value is reported at its place in the scene file.
fusion::FusionModel compile_fusion(const scene::SceneSpec& spec, double dt_s) {
  const std::string name = spec.filter.name;
  fusion::ParamMap params;
  for (const auto& [key, p] : spec.filter.params.entries) {
    try {
      fusion::make_filter_model(name, {{key, p.value}}, dt_s);
    } catch (const InputError& e) {
      throw InputError(p.where, e.what());
    }
    params[key] = p.value;
  }
  return fusion::make_fusion_model(layout_sensor_count(spec.hand.sensor_layout), name, params, dt_s);
}
}  // namespace

hand::HandModel hand_model_from_scene(const scene::HandSpec& h) {
  hand::HandParams p;
  p.side = h.side;
  p.hand_length_m = h.hand_length_m;
  p.hand_breadth_m = h.hand_breadth_m;
  p.layout = hand::layout_from_name(scene::kSensorLayoutNames[static_cast<std::size_t>(h.sensor_layout)]);
  for (std::size_t f = 0; f < kNumFingers; ++f) {
    const std::vector<double>& L = h.link_lengths_m[f];
    // thumb: metacarpal, proximal, distal; fingers: metacarpal (fixed in the palm), proximal, middle, distal
    const std::size_t skip = L.size() == 4 ? 1 : 0;
    for (std::size_t k = 0; k + skip < L.size() && k < hand::kSegmentsPerDigit; ++k) p.length_override_m[f][k] = L[k + skip];
  }
  return hand::make_hand_model(p);
}

Model compile(const scene::SceneSpec& spec, const CompileOptions& options) {
  Model m;
  LoopParams lp;
  lp.rate_hz = spec.loop.rate_hz;
  lp.clock = spec.loop.clock == scene::ClockKind::kOffline ? ClockKind::kOffline : ClockKind::kRealtime;
  lp.duration_s = spec.loop.duration_s;
  lp.seed = spec.loop.seed;
  compile_loop_part(m, lp, options);
  m.scene_path = spec.file;
  m.scene_text = spec.file.empty() ? std::string() : read_text(spec.file);

  // ---- module parts, in pipeline order (owners add theirs):
  m.fusion = compile_fusion(spec, m.dt_s);
  // m.hand = hand::compile(spec.hand);
  m.hand = hand_model_from_scene(spec.hand);
  if (!spec.hand.calibration_file.empty()) {
    const hand::HandCalibration cal = hand::read_calibration_json(spec.hand.calibration_file);
    hand::apply_calibration(m.hand, cal);
    // the session's gyroscope bias (step 1) and scale (step 1b) replace the defaults
    for (int i = 0; i < std::min(cal.sensor_count, m.fusion.sensor_count); ++i) {
      m.fusion.sensors[static_cast<size_t>(i)].calibration.gyr_bias_rad_s = cal.gyro_bias_rad_s[static_cast<size_t>(i)];
      m.fusion.sensors[static_cast<size_t>(i)].calibration.gyr_T = cal.gyro_T[static_cast<size_t>(i)];
    }
  }
  m.hand_tracked = m.fusion.sensor_count > 0 && spec.glove.driver.kind != "none";
  m.p_W_wrist_anchor = spec.hand.X_WA.p_m;
  m.joint_heading_tau_s = spec.hand.joint_heading_tau_s ? *spec.hand.joint_heading_tau_s
                                                        : hand::default_joint_heading_tau_s(m.hand.layout.id);
  m.render = render::compile(spec, m.dt_s);
  m.device = compile_devices(spec.devices, m.loop.rate_hz);

  m.columns = build_columns(m);
  return m;
}

}  // namespace hapticd::loop
