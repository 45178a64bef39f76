// hapticd bench render: the act half of the tick timed on a scene's scripted fingertips (engine/bench).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <iostream>
#include <limits>
#include <string>

#include "drivers/driver_catalog.h"
#include "engine/app/cli_numbers.h"
#include "engine/app/subcommand.h"
#include "engine/bench/render_bench.h"
#include "engine/core/error.h"

namespace hapticd {

namespace {

int run_bench_render(const bench::RenderBenchConfig& o) {
  const bench::RenderBenchResult r = bench::run_render_bench(o);
  nlohmann::json j;
  j["bench"] = "render";
  j["scene"] = r.scene;
  j["fingertips"] = r.fingertips;
  j["colliders"] = r.colliders;
  j["triangles"] = r.triangles;
  j["devices"] = r.devices;
  j["ticks"] = r.ticks;
  j["contacts_per_tick"] = r.contacts_per_tick;
  j["us_per_tick_median"] = r.us_median;
  j["us_per_tick_p99"] = r.us_p99;
  j["us_per_tick_max"] = r.us_max;
  j["stages"] = "step_act: fingertip_script+proxies_and_force_law+reactions_and_dynamics+device_forces+safety+device";
  std::cout << j.dump() << std::endl;
  return kExitOk;
}

}  // namespace

// --ticks and --warmup fill an int
constexpr std::int64_t kMaxTicks = std::numeric_limits<int>::max();

void add_bench_render_command(CLI::App& bench) {
  auto opts = std::make_shared<bench::RenderBenchConfig>();
  opts->drivers = &drivers::catalog();
  CLI::App* cmd = bench.add_subcommand(
      "render", "Time the act half of the tick (proxies, force law, dynamics, device IK) per tick (JSON line)");
  cmd->add_option("--scene", opts->scene, "scene with a script: section")->capture_default_str();
  cmd->add_option("--ticks", opts->ticks, "timed ticks")->capture_default_str()->check(app::integer_in(1, kMaxTicks));
  cmd->add_option("--warmup", opts->warmup, "untimed ticks first")
      ->capture_default_str()
      ->check(app::integer_in(0, kMaxTicks));
  cmd->callback([opts] { hapticd::app::run_subcommand("bench render", [&] { return run_bench_render(*opts); }); });
}

}  // namespace hapticd
