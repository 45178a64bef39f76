// hapticd run SCENE: load and compile the scene, create the drivers, run the loop with either clock
// until the scene's duration (or --duration, or SIGINT/SIGTERM), then print a summary. With --record,
// every tick is logged (engine/record/README.md).
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/app/cli_numbers.h"
#include "engine/app/run_session.h"
#include "engine/app/run_summary.h"
#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"

namespace hapticd {

std::vector<std::string>& command_line();  // main.cpp

namespace {

struct RunArgs {
  app::RunRequest request;
  bool realtime = false;
  bool offline = false;
  bool lock_memory = false;
  bool rt = false;
};

// --rt: the usual real-time set (engine/loop/README.md "Real-time options"); explicit flags win
constexpr int kRtPriority = 80;
constexpr int kRtStackKib = 512;

int run_command(RunArgs& a) {
  if (a.realtime) a.request.clock = loop::ClockKind::kRealtime;
  if (a.offline) a.request.clock = loop::ClockKind::kOffline;
  if (a.lock_memory) a.request.lock_memory = true;
  if (a.rt) {
    if (!a.request.rt_priority) a.request.rt_priority = kRtPriority;
    if (!a.request.lock_memory) a.request.lock_memory = true;
    if (!a.request.stack_kib) a.request.stack_kib = kRtStackKib;
  }
  a.request.command_line = command_line();
  a.request.show_progress = isatty(STDERR_FILENO) != 0;
  app::RunOutcome out;
  try {
    out = app::run_scene(a.request);
  } catch (const scene::SceneError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << d.str() << "\n";
    return kExitBadInput;
  }
  print_summary(std::cout, *out.model, out.result, out.report);
  if (out.plots)
    std::cout << "  plots         " << out.plots->written.size() << " PNG in " << out.report.record_dir << "/plots\n";
  return kExitOk;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scene headless (simulated glove and devices unless told otherwise)");
  cmd->add_option("SCENE", a->request.scene, "scene file (YAML, format: hapticd-scene/1)")->required();
  cmd->add_option("--duration", a->request.duration_s,
                  "run length in scene time, s (default: the scene's loop.duration_s; 0 = until stopped)")
      ->check(app::number_in(0.0, 1e7, "s"));  // the loop's limits (engine/loop/model.cpp)
  auto* rt = cmd->add_flag("--realtime", a->realtime,
                           "hold the scene's rate against the wall clock (default: the scene's loop.clock)");
  auto* off =
      cmd->add_flag("--offline", a->offline, "as fast as the CPU allows; deterministic for a scene, inputs and seed");
  rt->excludes(off);
  cmd->add_option("--glove", a->request.glove,
                  "glove driver: sim | serial:DEVICE[@BAUD] | replay:FILE | none (default: the scene's)");
  cmd->add_option("--device", a->request.device,
                  "driver of every fingertip device: sim | serial:DEVICE[@BAUD] (default: the scene's)");
  cmd->add_option("--record", a->request.record, "record the run into this directory (scene, manifest, per-tick logs)");
  cmd->add_option("--seed", a->request.seed, "seed of every random source (default: the scene's loop.seed)")
      ->check(app::integer_in(0, app::kMaxSeed));
  cmd->add_flag("--rt", a->rt,
                "real-time options: SCHED_FIFO 80, memory locked, 512 KiB stack pre-faulted (the --rt-* flags and "
                "--cpu override its parts)");
  cmd->add_option(
         "--rt-priority", a->request.rt_priority,
         "SCHED_FIFO priority of the loop thread, 1..99; 0 = normal scheduling (default: loop.realtime.priority)")
      ->check(app::integer_in(0, 99));
  cmd->add_flag("--lock-memory", a->lock_memory,
                "lock the process's memory, mlockall (default: loop.realtime.lock_memory)");
  cmd->add_option("--cpu", a->request.cpu, "pin the loop thread to this CPU; -1 = any (default: loop.realtime.cpu)")
      ->check(app::integer_in(-1, 1023));
  cmd->add_option("--prefault-stack", a->request.stack_kib,
                  "pre-fault this many KiB of the loop thread's stack, 0..8192 (default: loop.realtime.stack_kib)")
      ->check(app::integer_in(0, 8192));
  cmd->add_flag("--serial-hands", a->request.serial_hands,
                "a two-hand offline run keeps its second hand on the loop thread (default: on a worker thread "
                "beside the first when two or more CPUs are usable)");
  cmd->add_flag("--dds", a->request.dds,
                "publish the state over DDS and take client commands (default: the scene's outputs.dds.enabled)");
  cmd->add_option("--dds-domain", a->request.dds_domain, "DDS domain id (default: the scene's outputs.dds.domain_id)")
      ->check(app::integer_in(0, 232));
  cmd->callback([a] { hapticd::app::run_subcommand("run", [&] { return run_command(*a); }); });
}

}  // namespace hapticd
