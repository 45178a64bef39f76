// One `hapticd run`, assembled: the scene compiled into the Model, the drivers (drivers/*/factory.h and the
// simulated rig), the raw glove recording, the run recorder and the DDS publisher around loop::Runner,
// the stop signals, and the shut-down (devices to neutral, recordings flushed, plots drawn). cmd_run.cpp
// parses the command line into a RunRequest and prints the outcome.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/app/run_summary.h"
#include "engine/loop/model.h"
#include "engine/loop/runner.h"
#include "engine/record/plots.h"

namespace hapticd::app {

struct RunRequest {
  std::string scene;                      // scene file
  std::optional<double> duration_s;       // --duration (scene time, s)
  std::optional<loop::ClockKind> clock;   // --realtime / --offline
  std::string glove, device;              // --glove / --device driver specs (empty: the scene's)
  std::string record;                     // --record DIR (empty: the scene's outputs.record_dir)
  std::optional<std::uint64_t> seed;      // --seed
  bool dds = false;                       // --dds
  std::optional<int> dds_domain;          // --dds-domain
  std::vector<std::string> command_line;  // for the manifest
  bool show_progress = false;             // offline progress on stderr
  bool serial_hands = false;              // --serial-hands: a two-hand run keeps both hands on the loop thread
  // real-time options of the loop thread; each replaces the scene's loop.realtime key of the same name
  std::optional<int> rt_priority;   // --rt-priority (SCHED_FIFO, 1..99; 0 = normal scheduling)
  std::optional<bool> lock_memory;  // --lock-memory
  std::optional<int> cpu;           // --cpu
  std::optional<int> stack_kib;     // --prefault-stack
};

struct RunOutcome {
  std::unique_ptr<const loop::Model> model;  // on the heap: what ran kept its address while the run shut down
  std::vector<std::unique_ptr<const loop::Model>> more_models;  // a second hand's (scene hands:)
  loop::RunResult result;
  RunReport report;
  std::optional<record::PlotReport> plots;  // drawn when the scene asks for plots and the run was recorded
};

// Throws scene::SceneError (bad scene), InputError (bad request: exit 2) or another exception (run time).
RunOutcome run_scene(const RunRequest& request);

}  // namespace hapticd::app
