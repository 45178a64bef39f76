// hapticd bench render: time contact + force + device IK per tick for a scene's scripted fingertips.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include "drivers/driver_catalog.h"
#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/device/device.h"
#include "engine/render/compile.h"
#include "engine/render/render.h"
#include "engine/scene/scene.h"

namespace hapticd {

namespace {

struct Options {
  std::string scene = "scenes/bench_render.yaml";
  int ticks = 20000;
  int warmup = 1000;
};

int run_bench_render(const Options& o) {
  const scene::SceneSpec spec = scene::load_scene(o.scene, {.drivers = &drivers::catalog()});
  const double rate = spec.loop.rate_hz;
  const render::Compiled c = render::compile(spec, 1.0 / rate);
  if (!c.scripted) throw InputError(o.scene + ": bench render needs a script: section (scripted fingertips)");
  render::RenderData data = render::make_render_data(c.model, c.colliders, c.world);

  // one 3-wire device per scripted finger (default geometry), as the device stage runs them
  std::vector<device::DeviceParams> dev_params;
  std::vector<int> dev_finger;
  for (int f = 0; f < kNumFingers; ++f) {
    if (!c.script[static_cast<size_t>(f)] || static_cast<int>(dev_params.size()) >= device::kMaxDevices) continue;
    device::DeviceParams p;
    p.finger = static_cast<Finger>(f);
    p.name = std::string(kFingerNames[static_cast<size_t>(f)]);
    if (c.model.max_force_N[static_cast<size_t>(f)] > 0) p.render.f_max_N = c.model.max_force_N[static_cast<size_t>(f)];
    dev_params.push_back(p);
    dev_finger.push_back(f);
  }
  const device::DeviceModel dm = device::make_device_model(dev_params, rate);
  device::DeviceData dd = device::make_device_data(dm);

  std::vector<double> us(static_cast<size_t>(o.ticks));
  int64_t contacts = 0;
  using clock = std::chrono::steady_clock;
  for (int i = -o.warmup; i < o.ticks; ++i) {
    const double t = (i + o.warmup) / rate;
    render::apply_script(c, t, data);  // input, outside the timed part (a driver fills it)
    const auto t0 = clock::now();
    render::render_fingers(c.model, data);
    render::apply_reactions_and_step(c.model, data);
    for (size_t k = 0; k < dev_finger.size(); ++k) dd.f_F_N[k] = device::f_F_from_f_G(data.out[static_cast<size_t>(dev_finger[k])].f_G);
    device::device_step(dm, dd);
    const auto t1 = clock::now();
    if (i < 0) continue;
    us[static_cast<size_t>(i)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    for (const auto& out : data.out) contacts += out.contact ? 1 : 0;
  }
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double q) { return sorted[static_cast<size_t>(q * static_cast<double>(sorted.size() - 1))]; };
  int fingertips = 0;
  for (bool a : c.active) fingertips += a ? 1 : 0;
  nlohmann::json j;
  j["bench"] = "render";
  j["scene"] = spec.name;
  j["fingertips"] = fingertips;
  j["colliders"] = data.world->num_colliders();
  j["triangles"] = data.world->num_triangles();
  j["devices"] = dm.count;
  j["ticks"] = o.ticks;
  j["contacts_per_tick"] = static_cast<double>(contacts) / o.ticks;
  j["us_per_tick_median"] = pct(0.5);
  j["us_per_tick_p99"] = pct(0.99);
  j["us_per_tick_max"] = sorted.back();
  j["stages"] = "contact+force+dynamics+device_ik";
  std::cout << j.dump() << std::endl;
  return kExitOk;
}

}  // namespace

void add_bench_render_command(CLI::App& bench) {
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand("render", "Time contact + force + device IK per tick (JSON line)");
  cmd->add_option("--scene", opts->scene, "scene with a script: section")->capture_default_str();
  cmd->add_option("--ticks", opts->ticks, "timed ticks")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--warmup", opts->warmup, "untimed ticks first")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->callback([opts] { hapticd::app::run_subcommand("bench render", [&] { return run_bench_render(*opts); }); });
}

}  // namespace hapticd
