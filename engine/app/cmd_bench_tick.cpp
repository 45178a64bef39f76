// hapticd bench tick [--scene FILE]...: the whole real-glove tick per stage, beside the bare Bullet floor
// (engine/bench/tick_bench.h). Each scene's own simulated glove is first recorded to glove.raw by an
// offline `hapticd run --record` in a temporary directory (or --glove-raw FILE is replayed), so the timed
// run parses frames from a recorded stream and pays no simulator.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "drivers/driver_catalog.h"
#include "drivers/glove/replay/replay_glove.h"
#include "engine/app/cli_numbers.h"
#include "engine/app/run_session.h"
#include "engine/app/subcommand.h"
#include "engine/bench/tick_bench.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"

namespace hapticd {

namespace {

struct TickOptions {
  std::vector<std::string> scenes{"scenes/demo.yaml", "scenes/bench_render.yaml"};
  std::string glove_raw;  // empty: record each scene's simulated glove first
  std::vector<int> hands{1, 2};
  bench::TickBenchConfig bench;
};

// A temporary directory removed with this object (also on an exception).
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& stem) {
    path = std::filesystem::temp_directory_path() / (stem + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

nlohmann::ordered_json part_json(const bench::PartStats& p) {
  return {{"median_us", p.median_us}, {"p99_us", p.p99_us}, {"mean_us", p.mean_us}, {"max_us", p.max_us}};
}

// An offline run of the scene with its own glove, long enough for warmup + ticks, recorded to dir:
// dir/glove.raw is the stream the bench replays.
std::string record_glove(const std::string& scene_file, const bench::TickBenchConfig& c, const std::string& dir) {
  const scene::SceneSpec spec = scene::load_scene(scene_file, {.drivers = &drivers::catalog()});
  app::RunRequest req;
  req.scene = scene_file;
  req.duration_s = static_cast<double>(c.warmup + c.ticks + 1) / spec.loop.rate_hz;
  req.clock = loop::ClockKind::kOffline;
  req.record = dir;
  req.command_line = {"hapticd", "bench", "tick"};
  app::run_scene(req);
  return (std::filesystem::path(dir) / "glove.raw").string();
}

int run_bench_tick(const TickOptions& o) {
  const TempDir tmp("hapticd-bench-tick");
  for (std::size_t i = 0; i < o.scenes.size(); ++i) {
    bench::TickBenchConfig c = o.bench;
    c.scene = o.scenes[i];
    c.open_replay = [](const std::string& file, double rate_hz) -> std::unique_ptr<glove::GloveDriver> {
      return std::make_unique<glove::ReplayGlove>(file, rate_hz, /*repeat=*/true);
    };
    c.glove_raw = !o.glove_raw.empty() ? o.glove_raw
                                       : record_glove(c.scene, c, (tmp.path / ("scene" + std::to_string(i))).string());
    // a two-hand scene's recording has the second hand's stream in its side's subdirectory
    if (o.glove_raw.empty()) {
      const std::filesystem::path dir = std::filesystem::path(c.glove_raw).parent_path();
      for (const char* side : {"left", "right"})
        if (std::filesystem::exists(dir / side / "glove.raw")) c.second_glove_raw = (dir / side / "glove.raw").string();
    }
    double one_hand_median_us = 0.0, one_hand_p99_us = 0.0;
    for (const int hands : o.hands) {
      c.hands = hands;
      const bench::TickBenchResult r = bench::run_tick_bench(c);
      nlohmann::ordered_json j;
      j["bench"] = "tick";
      j["scene"] = r.scene;
      j["filter"] = r.filter;
      j["hands"] = r.hands;
      j["parallel_hands"] = r.parallel_hands;
      if (r.parallel_hands) j["worker_share"] = r.worker_share;
      j["sensors"] = r.sensors;
      j["fingertips"] = r.fingertips;
      j["colliders"] = r.colliders;
      j["triangles"] = r.triangles;
      j["devices"] = r.devices;
      j["ticks"] = r.ticks;
      j["contacts_per_tick"] = r.contacts_per_tick;
      j["tick"] = part_json(r.tick);
      nlohmann::ordered_json stages;
      for (const bench::PartStats& p : r.parts) stages[p.name] = part_json(p);
      j["stages"] = stages;
      j["stages_sum_mean_us"] = r.parts_sum_mean_us;
      j["floor"] = part_json(r.floor);
      j["floor_contacts_per_tick"] = r.floor_contacts_per_tick;
      j["render_over_floor"] = r.render_over_floor;
      j["timing_hook_us"] = r.timing_hook_us;
      if (hands == 1) {
        one_hand_median_us = r.tick.median_us;
        one_hand_p99_us = r.tick.p99_us;
      } else if (one_hand_median_us > 0.0) {  // the same scene with one hand, earlier in this run
        j["over_one_hand"] = {{"median", r.tick.median_us / one_hand_median_us},
                              {"p99", r.tick.p99_us / one_hand_p99_us}};
      }
      std::cout << j.dump() << std::endl;
    }
  }
  return kExitOk;
}

}  // namespace

// --ticks and --warmup fill an int
constexpr std::int64_t kMaxTicks = std::numeric_limits<int>::max() / 2;

void add_bench_tick_command(CLI::App& bench) {
  auto o = std::make_shared<TickOptions>();
  o->bench.drivers = &drivers::catalog();
  CLI::App* cmd = bench.add_subcommand(
      "tick", "Time the whole tick per stage on a replayed glove stream, beside Bullet's contactTest (JSON lines)");
  cmd->add_option("--scene", o->scenes, "scene file(s), one JSON line each")->capture_default_str();
  cmd->add_option("--glove-raw", o->glove_raw,
                  "replay this glove.raw for every scene (default: record each scene's own glove first)");
  cmd->add_option("--hands", o->hands,
                  "hands per run, one JSON line each (2 on a one-hand scene: its hand and its mirror image)")
      ->capture_default_str()
      ->check(CLI::Range(1, 2));
  cmd->add_option("--filter", o->bench.filter, "orientation filter of every sensor (\"\": the scene's own)")
      ->capture_default_str();
  cmd->add_flag(
      "--serial-hands", [o](std::int64_t) { o->bench.parallel_hands = false; },
      "two hands: both sense halves on the loop thread, one after the other (default: the second on a worker "
      "thread, given two CPUs)");
  cmd->add_option("--ticks", o->bench.ticks, "timed ticks")
      ->capture_default_str()
      ->check(app::integer_in(1, kMaxTicks));
  cmd->add_option("--warmup", o->bench.warmup, "untimed ticks first")
      ->capture_default_str()
      ->check(app::integer_in(0, kMaxTicks));
  cmd->callback([o] { hapticd::app::run_subcommand("bench tick", [&] { return run_bench_tick(*o); }); });
}

}  // namespace hapticd
