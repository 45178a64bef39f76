#include <cmath>
#include <string>

#include "engine/core/error.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/render/render.h"

namespace hapticd::loop {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}
}  // namespace

void compile_loop_part(Model& m, const LoopParams& loop, const CompileOptions& options) {
  m.loop = loop;
  if (options.clock) m.loop.clock = *options.clock;
  if (options.duration_s) m.loop.duration_s = *options.duration_s;
  if (options.seed) {
    m.loop.seed = *options.seed;
    m.loop.seed_from_command_line = true;
  }

  const LoopParams& l = m.loop;
  require(std::isfinite(l.rate_hz) && l.rate_hz > 0.0 && l.rate_hz <= 100000.0,
          "loop rate must be in (0, 100000] Hz, got " + std::to_string(l.rate_hz));
  require(std::isfinite(l.duration_s) && l.duration_s >= 0.0 && l.duration_s <= 1e7,
          "duration must be in [0, 1e7] s (0: until stopped), got " + std::to_string(l.duration_s));
  require(l.watchdog_misses >= 1, "watchdog misses must be at least 1, got " + std::to_string(l.watchdog_misses));
  require(std::isfinite(l.spin_us) && l.spin_us >= 0.0, "spin must be >= 0 µs");
  require(std::isfinite(l.watchdog_stable_s) && l.watchdog_stable_s >= 0.0 && l.watchdog_stable_s <= 3600.0,
          "watchdog stable period must be in [0, 3600] s, got " + std::to_string(l.watchdog_stable_s));
  require(std::isfinite(l.watchdog_ramp_s) && l.watchdog_ramp_s >= 0.0 && l.watchdog_ramp_s <= 60.0,
          "watchdog force ramp must be in [0, 60] s, got " + std::to_string(l.watchdog_ramp_s));
  require(l.watchdog_max_trips >= 1,
          "watchdog max trips must be at least 1, got " + std::to_string(l.watchdog_max_trips));
  const RealtimeOptions& rt = l.realtime;
  require(rt.priority >= 0 && rt.priority <= kMaxRealtimePriority,
          "real-time priority must be in [0, 99] (0: normal scheduling), got " + std::to_string(rt.priority));
  require(rt.cpu >= -1 && rt.cpu < 1024,
          "real-time CPU must be in [-1, 1023] (-1: any), got " + std::to_string(rt.cpu));
  require(rt.stack_kib >= 0 && rt.stack_kib <= kMaxPrefaultStackKib,
          "pre-faulted stack must be in [0, 8192] KiB, got " + std::to_string(rt.stack_kib));

  m.dt_s = 1.0 / l.rate_hz;
  m.period_ns = static_cast<std::uint64_t>(std::llround(1e9 / l.rate_hz));
  m.ticks = static_cast<std::uint64_t>(std::llround(l.duration_s * l.rate_hz));
  require(l.duration_s == 0.0 || m.ticks >= 1, "duration is shorter than one tick");
}

WatchdogParams watchdog_params(const LoopParams& l) {
  return {.misses = l.watchdog_misses,
          .policy = l.watchdog_policy,
          .stable_s = l.watchdog_stable_s,
          .ramp_s = l.watchdog_ramp_s,
          .max_trips = l.watchdog_max_trips};
}

Model compile(const LoopParams& loop, const CompileOptions& options) {
  Model m;
  compile_loop_part(m, loop, options);
  m.columns = build_columns(m);
  return m;
}

namespace {
Data make_hand_data(const Model& m, std::shared_ptr<contact::ContactWorld> shared_world) {
  // Model-sized buffers (per sensor, per collider) are sized here.
  Data d{};
  fusion::make_fusion_data(m.fusion, d.fusion);  // one filter per sensor, allocated here, not per tick
  d.render = render::make_render_data(m.render.model, m.render.colliders, m.render.world, std::move(shared_world));
  for (int f = 0; f < kNumFingers; ++f)
    d.render.in[static_cast<size_t>(f)].active = m.render.active[static_cast<size_t>(f)];
  d.hand.p_W_wrist = m.p_W_wrist_anchor;
  d.device = device::make_device_data(m.device);
  d.servo = d.device.servo;
  return d;
}
}  // namespace

Data make_data(const Model& m) { return make_hand_data(m, nullptr); }

std::vector<Data> make_data(std::span<const Model* const> hands) {
  const int n = static_cast<int>(hands.size());
  require(n >= 1 && n <= kMaxHands, "a scene has 1 or 2 hands, got " + std::to_string(n));
  std::vector<Data> ds;
  ds.reserve(hands.size());
  for (int h = 0; h < n; ++h) {
    ds.push_back(make_hand_data(*hands[static_cast<size_t>(h)], h == 0 ? nullptr : ds.front().render.world));
    ds.back().hand_index = h;
    ds.back().hand_count = n;
  }
  return ds;
}

}  // namespace hapticd::loop
