// Scene → Model: the loop part, then each module's own compile (engine/<module>/compile.h) from its
// section of the SceneSpec, in pipeline order, then the column registry (which may depend on every part).
#include <algorithm>

#include "engine/core/error.h"
#include "engine/device/compile.h"
#include "engine/fusion/registry.h"
#include "engine/hand/compile.h"
#include "engine/hand/device_field.h"
#include "engine/loop/model.h"
#include "engine/render/compile.h"
#include "engine/scene/spec.h"

namespace hapticd::loop {

namespace {

// One filter for every sensor of the layout (engine/fusion's make_fusion_model), parameters from the
// scene's `filter:` section, which the parser has already checked against the filter registry.
fusion::FusionModel compile_fusion(const scene::SceneSpec& spec, double dt_s) {
  fusion::ParamMap params;
  for (const auto& [key, p] : spec.filter.params.entries) params[key] = p.value;
  return fusion::make_fusion_model(hand::layout_decl(spec.hand.sensor_layout).sensor_count, spec.filter.name, params,
                                   dt_s);
}
}  // namespace

hand::HandModel hand_model_from_scene(const scene::HandSpec& h) { return hand::model_from_scene(h); }

Model compile(const scene::SceneSpec& spec, const CompileOptions& options) {
  Model m;
  LoopParams lp;
  lp.rate_hz = spec.loop.rate_hz;
  lp.clock = spec.loop.clock == scene::ClockKind::kOffline ? ClockKind::kOffline : ClockKind::kRealtime;
  lp.duration_s = spec.loop.duration_s;
  lp.seed = spec.loop.seed;
  const scene::WatchdogSpec& w = spec.loop.watchdog;
  static_assert(scene::kWatchdogPolicyNames.size() == kWatchdogPolicyNames.size());
  lp.watchdog_misses = w.misses;
  lp.watchdog_policy = w.policy == scene::WatchdogPolicy::kLatch ? WatchdogPolicy::kLatch : WatchdogPolicy::kRecover;
  lp.watchdog_stable_s = w.stable_s;
  lp.watchdog_ramp_s = w.ramp_s;
  lp.watchdog_max_trips = w.max_trips;
  const scene::RealtimeSpec& rt = spec.loop.realtime;
  lp.realtime = {.priority = rt.priority, .lock_memory = rt.lock_memory, .cpu = rt.cpu, .stack_kib = rt.stack_kib};
  compile_loop_part(m, lp, options);
  m.scene_path = spec.file;
  m.scene_text = spec.text;

  // ---- module parts, in pipeline order (owners add theirs):
  m.fusion = compile_fusion(spec, m.dt_s);
  m.fusion.imu_delay_s = spec.glove.imu_delay_s;
  hand::Compiled hand = hand::compile(spec.hand);
  m.hand = std::move(hand.model);
  if (hand.calibration) {
    // the session's gyroscope bias (step 1) and scale (step 1b) replace the defaults
    const hand::HandCalibration& cal = *hand.calibration;
    for (int i = 0; i < std::min(cal.sensor_count, m.fusion.sensor_count); ++i) {
      m.fusion.sensors[static_cast<size_t>(i)].calibration.gyr_bias_rad_s = cal.gyro_bias_rad_s[static_cast<size_t>(i)];
      m.fusion.sensors[static_cast<size_t>(i)].calibration.gyr_T = cal.gyro_T[static_cast<size_t>(i)];
    }
  }
  m.hand_tracked = m.fusion.sensor_count > 0 && spec.glove.driver.kind != "none";
  m.p_W_wrist_anchor = hand.p_W_wrist_anchor;
  m.joint_heading_tau_s = hand.joint_heading_tau_s;
  m.tracker = hand.tracker;
  m.render = render::compile(spec, m.dt_s);
  m.device = device::compile(spec.devices, m.loop.rate_hz);
  if (spec.hand.device_compensation) {
    std::array<bool, kNumFingers> on{};
    for (int k = 0; k < m.device.count; ++k)
      on[static_cast<size_t>(m.device.params[static_cast<size_t>(k)].finger)] = true;
    m.device_field = hand::make_device_field_model(m.hand, on);
  }

  m.columns = build_columns(m);
  return m;
}

}  // namespace hapticd::loop
