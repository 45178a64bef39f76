// The act half of the tick (engine/loop/step.h: fingertip script, proxies and force law, reactions and
// dynamics, device forces, safety, device IK) timed per tick on a scene's scripted fingertips: what
// `hapticd bench render` prints.
#pragma once

#include <cstdint>
#include <string>

#include "engine/scene/driver_options.h"

namespace hapticd::loop {
struct Model;
}

namespace hapticd::bench {

struct RenderBenchConfig {
  std::string scene = "scenes/bench_render.yaml";  // must have a script: section
  int ticks = 20000;                               // timed ticks
  int warmup = 1000;                               // untimed ticks first
  const scene::DriverCatalog* drivers = nullptr;   // the drivers' option declarations (engine/app passes them)
};

struct RenderBenchResult {
  std::string scene;  // the scene's name
  int fingertips = 0, colliders = 0, triangles = 0, devices = 0, ticks = 0;
  double contacts_per_tick = 0.0;
  double us_median = 0.0, us_p99 = 0.0, us_max = 0.0;  // wall time of step_act per tick, µs
};

// One 3-wire device per scripted finger (default geometry) when the scene declares none, so that the
// device stage runs as it would on a glove with devices (bench render, bench tick).
void add_default_devices(loop::Model& m);

// Throws InputError (a scene without a script, a bad scene) or scene::SceneError.
RenderBenchResult run_render_bench(const RenderBenchConfig& config);

}  // namespace hapticd::bench
