// The compiled Model: everything a run needs that does not change while it runs. Compiled once from
// the scene (compile.cpp); immutable afterwards; the stages read it as `const Model&`.
// Each stage owner adds its part as a member (`fusion::Model fusion;` ...) and fills it in compile.cpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/device/device.h"
#include "engine/fusion/fuse_stage.h"
#include "engine/hand/device_field.h"
#include "engine/hand/hand_model.h"
#include "engine/hand/tracker_fusion.h"
#include "engine/loop/columns.h"
#include "engine/loop/realtime.h"
#include "engine/loop/watchdog.h"
#include "engine/render/compile.h"

namespace hapticd::scene {
struct SceneSpec;
}

namespace hapticd::loop {

enum class ClockKind { kRealtime, kOffline };

// Loop settings with their defaults (the scene's `loop:` section overrides them).
struct LoopParams {
  double rate_hz = 1000.0;                 // tick rate, Hz (1 kHz: the haptic rate)
  ClockKind clock = ClockKind::kRealtime;  // --realtime / --offline override
  double duration_s = 10.0;                // run length in scene time, s; 0 = until stopped (--duration overrides)
  std::uint64_t seed = 1;                  // seed of every random source (simulated sensor noise, ...) (--seed)
  bool seed_from_command_line = false;     // --seed given: it replaces the simulated glove's own `seed` option too
  int watchdog_misses = 10;                // consecutive real-time deadline misses that put the devices to neutral
  // what follows a trip (scene loop.watchdog; engine/loop/README.md "Watchdog"); its `misses` is watchdog_misses
  WatchdogPolicy watchdog_policy = WatchdogPolicy::kRecover;
  double watchdog_stable_s = 0.5;  // recover: this long without a miss before the devices resume, s
  double watchdog_ramp_s = 0.25;   // recover: force ramp 0 → 1 after resuming, s
  int watchdog_max_trips = 3;      // recover: the trip that latches
  RealtimeOptions realtime;        // the loop thread's real-time options (scene loop.realtime; --rt-* flags)
  double spin_us = 80.0;           // real-time clock: busy-wait the last spin_us before each deadline, µs
};

// Overrides from the command line, applied at compile.
struct CompileOptions {
  std::optional<ClockKind> clock;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
};

// The watchdog settings of a LoopParams as one struct (watchdog.h).
WatchdogParams watchdog_params(const LoopParams& l);

struct Model {
  LoopParams loop;
  // derived from loop (compile)
  double dt_s = 1e-3;           // simulated time per tick = 1 / rate_hz, s
  std::uint64_t period_ns = 0;  // real-time tick period, ns (rounded to the nearest ns)
  std::uint64_t ticks = 0;      // ticks in a full run = round(duration_s * rate_hz); 0 = until stopped

  // the scene as read (recorded verbatim in the run directory)
  std::string scene_path;
  std::string scene_text;

  // what the recorder logs each tick (build_columns)
  ColumnRegistry columns;

  // ---- module parts (added by their owners) ----
  // calibrate + fuse (engine/fusion): per-sensor calibration and filter; sensor_count 0 = stages idle.
  // Filled at compile (fusion::make_fusion_model, or per sensor from the scene and calibration file).
  fusion::FusionModel fusion;
  // hand (engine/hand): the user's hand (scene's hand section, then its calibration file if any) and
  // the wrist anchor the palm sits at until a client sends a wrist pose.
  hand::HandModel hand;
  bool hand_tracked = false;  // a glove feeds the fusion stages (sensor_count > 0)
  Vec3 p_W_wrist_anchor = Vec3::Zero();
  double joint_heading_tau_s = 0.0;  // joint-constraint heading correction of the finger filters; 0 = off
  // hand.tracker: wrist pose commands come from a VR tracker and fuse with the palm sensor
  // (engine/hand/tracker_fusion.h); disabled: a wrist pose command sets the palm position only
  hand::TrackerFusionModel tracker;
  // the fingertip devices' magnets, removed from the magnetometer samples by remove_device_field
  // (engine/hand/device_field.h); magnet_count 0 = off (the default: the scene does not ask for it yet)
  hand::DeviceFieldModel device_field{};
  // contact + force (engine/contact, engine/render): colliders, materials, fingertips, scripts
  render::Compiled render;
  device::DeviceModel device;  // the fingertip devices (device::compile from the scene's devices:)
};

// Loop part only: validates the settings (InputError on a bad value) and derives dt, period, ticks.
Model compile(const LoopParams& loop, const CompileOptions& options = {});

// The loop part of compile (validation, dt, period, ticks); both compile()s call it first.
void compile_loop_part(Model& m, const LoopParams& loop, const CompileOptions& options);

// The scene's hand section as a hand model (lengths scaled from hand length/breadth or given per finger).
hand::HandModel hand_model_from_scene(const scene::HandSpec& h);

// Full compile from a parsed and validated scene (compile.cpp). Throws InputError.
Model compile(const scene::SceneSpec& spec, const CompileOptions& options = {});

}  // namespace hapticd::loop
