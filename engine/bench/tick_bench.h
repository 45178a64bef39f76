// The whole real-glove tick timed per stage: what `hapticd bench tick` prints (engine/bench/README.md).
// A recorded glove stream (glove.raw) is replayed through loop::Runner (offline clock): read glove,
// calibrate, fuse, hand, proxies and force law, dynamics, devices, then the snapshot hand-off (every
// column evaluated into a row, as the recorder does on the loop thread). In the same run, after every
// tick, the floor: Bullet's own btCollisionWorld::contactTest for the same fingertip spheres against
// the same colliders (what any Bullet-based renderer pays), so render / floor is a ratio of one run.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/glove_driver.h"
#include "engine/scene/driver_options.h"

namespace hapticd::bench {

struct TickBenchConfig {
  std::string scene = "scenes/bench_render.yaml";
  std::string glove_raw;          // the glove stream replayed (repeated from its start at its end)
  std::string filter = "robust";  // the orientation filter of every sensor; "": the scene's own
  int hands = 1;                  // 1 or 2: the scene's hands; a one-hand scene's second hand is
                                  // its first mirrored to the other side (y → −y)
  std::string second_glove_raw;   // the second hand's stream ("": glove_raw again)
  // two hands: the second hand's read and sense half on the runner's worker thread (loop::RunOptions::
  // parallel_hands), where the machine has two CPUs or more; false: both on the loop thread, one after the other
  bool parallel_hands = true;
  int ticks = 20000;                              // timed ticks
  int warmup = 1000;                              // untimed ticks first
  const scene::DriverCatalog* drivers = nullptr;  // the drivers' option declarations (engine/app passes them)
  // Opens glove_raw for replay at the run's rate, repeated from its start at its end: engine/app, the
  // composition root, passes the replay driver (the engine knows drivers only by engine/core's contract).
  std::function<std::unique_ptr<glove::GloveDriver>(const std::string& glove_raw, double loop_rate_hz)> open_replay;
};

// One timed part over the timed ticks, µs.
struct PartStats {
  std::string name;
  double median_us = 0.0, p99_us = 0.0, mean_us = 0.0, max_us = 0.0;
};

struct TickBenchResult {
  std::string scene, filter;
  int hands = 1, sensors = 0, fingertips = 0, colliders = 0, devices = 0, ticks = 0;
  long long triangles = 0;
  double contacts_per_tick = 0.0;        // fingertips in contact per tick (the renderer's)
  double floor_contacts_per_tick = 0.0;  // contact points Bullet's contactTest reported per tick
  // read glove, the 12 pipeline stages (loop::default_pipeline order), write devices, snapshot
  std::vector<PartStats> parts;
  double parts_sum_mean_us = 0.0;  // the parts' means summed; <= tick.mean_us (the parts nest in the tick)
  PartStats tick;                  // tick start to the end of the snapshot
  PartStats floor;                 // contactTest of every active fingertip sphere, one tick
  double render_over_floor = 0.0;  // median proxies_and_force_law / median floor
  double timing_hook_us = 0.0;     // what the per-stage clock reads cost per tick (30 CLOCK_MONOTONIC reads)
  bool parallel_hands = false;  // the two hands' sense halves and proxies ran side by side (then the parts do not nest)
  double worker_share = 0.0;    // parallel_hands: the share of the second hand's jobs (2 a tick) the worker ran
};

// Throws InputError (bad scene, unreadable glove.raw, a glove.raw whose sensors do not match the scene)
// or scene::SceneError.
TickBenchResult run_tick_bench(const TickBenchConfig& config);

}  // namespace hapticd::bench
