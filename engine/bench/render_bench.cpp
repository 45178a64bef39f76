#include "engine/bench/render_bench.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "engine/core/error.h"
#include "engine/device/device.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/step.h"
#include "engine/scene/scene.h"

namespace hapticd::bench {

void add_default_devices(loop::Model& m) {
  if (m.device.count > 0) return;
  std::vector<device::DeviceParams> params;
  for (int f = 0; f < kNumFingers; ++f) {
    if (!m.render.script[static_cast<size_t>(f)] || static_cast<int>(params.size()) >= device::kMaxDevices) continue;
    device::DeviceParams p;
    p.finger = static_cast<Finger>(f);
    p.name = std::string(kFingerNames[static_cast<size_t>(f)]);
    const double f_max_N = m.render.model.max_force_N[static_cast<size_t>(f)];
    if (f_max_N > 0) p.render.f_max_N = f_max_N;
    params.push_back(p);
  }
  m.device = device::make_device_model(params, m.loop.rate_hz);
}

RenderBenchResult run_render_bench(const RenderBenchConfig& o) {
  const scene::SceneSpec spec = scene::load_scene(o.scene, {.drivers = o.drivers});
  loop::Model m = loop::compile(spec);
  if (!m.render.scripted) throw InputError(o.scene + ": bench render needs a script: section (scripted fingertips)");
  add_default_devices(m);
  loop::Data d = loop::make_data(m);

  std::vector<double> us(static_cast<size_t>(o.ticks));
  int64_t contacts = 0;
  using clock = std::chrono::steady_clock;
  for (int i = -o.warmup; i < o.ticks; ++i) {
    d.tick = static_cast<std::uint64_t>(i + o.warmup);
    d.t_s = static_cast<double>(d.tick) / m.loop.rate_hz;
    const auto t0 = clock::now();
    loop::step_act(m, d);
    const auto t1 = clock::now();
    if (i < 0) continue;
    us[static_cast<size_t>(i)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    for (const auto& out : d.render.out) contacts += out.contact ? 1 : 0;
  }
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double q) { return sorted[static_cast<size_t>(q * static_cast<double>(sorted.size() - 1))]; };
  RenderBenchResult r;
  r.scene = spec.name;
  for (bool a : m.render.active) r.fingertips += a ? 1 : 0;
  r.colliders = d.render.world->first_spawn_slot();  // the scene's (not the empty spawn slots)
  r.triangles = d.render.world->num_triangles();
  r.devices = m.device.count;
  r.ticks = o.ticks;
  r.contacts_per_tick = static_cast<double>(contacts) / o.ticks;
  r.us_median = pct(0.5);
  r.us_p99 = pct(0.99);
  r.us_max = sorted.back();
  return r;
}

}  // namespace hapticd::bench
