// Data: every per-tick buffer of a run, preallocated by make_data() so that no tick allocates.
// Grouped by the stage that writes each field (MuJoCo style); a stage reads what earlier stages wrote.
// Stage owners add their group below, in pipeline order, with units and frames in names and comments.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "engine/core/device_driver.h"
#include "engine/core/glove_driver.h"
#include "engine/core/glove_frame.h"
#include "engine/core/servo_command.h"
#include "engine/device/device.h"
#include "engine/fusion/fuse_stage.h"
#include "engine/hand/joints.h"
#include "engine/loop/command.h"
#include "engine/loop/timing.h"
#include "engine/render/render.h"

namespace hapticd::loop {

struct Model;

// Glove frames taken per tick at most (a glove streams at or below the loop rate; more means backlog).
inline constexpr int kMaxGloveFramesPerTick = 8;

struct TickTiming {
  double duration_us = 0.0;    // wall time from tick start to the end of "write devices", µs
  double lateness_us = 0.0;    // tick start minus its scheduled start (real-time clock), µs
  bool deadline_miss = false;  // the tick ended after its period (real-time clock only)
  StageTimes stages{};         // per-stage wall time (timing.h; when stages.enabled)
};

// Why the devices are held at neutral, and what was last sent (the device-safety fields of one run).
struct SafetyData {
  // written by the runner
  bool driver_fault = false;             // a device driver reports a fault (disconnected): neutral meanwhile
  bool latched = false;                  // devices held at neutral for the rest of the run
  const char* latched_reason = nullptr;  // static string, why (for the summary)
  std::uint64_t latched_tick = 0;        // tick at which neutral was latched
  std::uint32_t latched_faults = 0;      // device::DeviceFault bits behind the latch
  bool at_neutral = true;                // the last thing sent to the devices was neutral() (or nothing)
  bool watchdog_hold = false;            // the watchdog tripped and waits for its stable period: neutral meanwhile
  double force_scale = 1.0;              // the watchdog's recovery ramp 0 → 1 on the devices' forces (device_forces)
  // written by stage_safety (and by the finiteness guard of a stage after it: the device stage)
  std::uint32_t faults = 0;   // device::DeviceFault bits of this tick (0: devices may act)
  bool hold_neutral = false;  // this tick the devices are sent neutral, not the command
  // written by step_sense / step_act: the finiteness guard run after each stage (step.h, README "Faults")
  int nonfinite_stage_index = 0;           // 1-based pipeline index of the first stage this tick whose output
                                           // was not finite (calibrate = 1 ... device = 12); 0: all finite
  std::string_view nonfinite_stage;        // its name ("" when all finite)
  const char* nonfinite_what = "";         // static text, which quantity (e.g. "fusion.sensors[].q_WS")
  std::uint64_t nonfinite_ticks = 0;       // ticks with a non-finite value since the run began
  std::uint64_t first_nonfinite_tick = 0;  // the first such tick (valid when nonfinite_ticks > 0)
  std::string_view first_nonfinite_stage;  // and its stage and quantity (for the summary)
  const char* first_nonfinite_what = "";
};

// A scene has one or two hands (scene `hands:`); each hand has its own Model and Data, and the hands
// share one contact world (engine/loop/README.md "Two hands").
inline constexpr int kMaxHands = 2;

struct Data {
  // ---- hands: set by make_data, fixed for the run. The first hand's Data takes the clients' object
  // commands (stage object_poses); the last hand's steps the shared world's dynamics (after every hand
  // applied its reactions), so both hands' proxies see the same world in a tick.
  int hand_index = 0;  // which of the scene's hands (0: the first in the file)
  int hand_count = 1;  // hands in the scene

  // ---- loop: written by the runner at the start of each tick
  std::uint64_t tick = 0;  // index of this tick, 0-based
  double t_s = 0.0;        // simulated time of this tick = tick / rate_hz, s (exact, never accumulated)

  // ---- commands: written by the runner at the start of each tick (drained from the CommandQueue)
  std::array<Command, kMaxCommandsPerTick> commands{};
  int command_count = 0;             // valid entries in commands this tick
  std::uint64_t commands_total = 0;  // commands taken since the run began
  // written by the stage that applies each command: true where it could not (its answer says so)
  std::array<bool, kMaxCommandsPerTick> command_refused{};
  // meshes a command gave back (a spawn slot's previous storage, or a refused spawn's own mesh), owned by
  // whoever takes them from here (engine/publish frees them off the loop thread); nullptr: none
  std::array<contact::PreparedMesh*, kMaxCommandsPerTick> command_returned_mesh{};

  // ---- read glove: written by the runner from GloveDriver::read
  std::array<GloveFrame, kMaxGloveFramesPerTick> glove_frames{};  // oldest first
  int glove_frame_count = 0;                                      // new frames this tick (0: nothing new)
  std::uint64_t glove_frames_total = 0;                           // frames taken since the run began
  // GloveHealth::tracking_lost, or set by step_sense: until a valid frame has been fused (tracking_proven)
  // tracking counts as lost, whatever the driver says. Devices held at neutral meanwhile.
  bool tracking_lost = false;
  bool tracking_proven = false;       // a frame was fused with finite results (reset by a non-finite sense value)
  glove::GloveHealth glove_health{};  // the glove driver's health this tick (counters since start)
  // ---- check devices: written by the runner, the device drivers' health summed (counters since start)
  device::DeviceHealth device_health{};

  // ---- calibrate (engine/fusion): counts → SI per sensor for every frame of the tick (fusion.inputs)
  // ---- fuse (engine/fusion): q_WS (sensor → ENU), filter status and bias per sensor (fusion.sensors)
  fusion::FusionData fusion;
  // ---- hand (engine/hand): written by the hand stage from fusion.sensors[].q_WS. hand.p_W_wrist is the
  // palm origin (the scene's wrist anchor, then the latest kWristPose command); hand.q / hand.pose are
  // joint angles (rad), segment, fingertip and OpenXR poses in W. Read by contact (fingertips) and DDS.
  hand::HandData hand{};
  bool hand_valid = false;       // the hand stage ran on glove data this tick and tracking is not lost
  bool hand_pose_known = false;  // hand.pose holds a pose (from this or an earlier tick): remove_device_field uses it
  // ---- contact + force (engine/contact, engine/render): written by the contact and force stages.
  // render.in[f]: fingertip pose (from the scene's script, else the hand stage: p_W_tip, q_W_tip);
  // render.out[f]: contact flag, depth, normal, proxy, f_W and f_F (N, device frame) per finger;
  // render.world: the Bullet world (kinematic poses from kObjectPose commands, dynamic bodies).
  // The device stage reads render.out[finger].f_F.
  render::RenderData render;

  // ---- device (engine/device): written by the device stage, read by "write devices"
  // device.f_F_N[k] is the input: the desired force on device k's finger pad in its device frame F
  // (z_F toward the pad; engine/device/README.md), written by the force stage (device::f_F_from_f_G
  // converts a force in the carrying segment's frame). device.faults is set by stage_device from the
  // safety fields below. Everything else in `device` is the stage's output and state.
  device::DeviceData device{};
  device::ServoCommand servo{};  // pulse widths for every device (= device.servo)
  bool servo_valid = false;      // the device stage produced servo this tick (else nothing is written)

  // ---- safety (stage_safety and the runner). The runner writes the inputs: the device drivers' health
  // (driver_fault) and a latched neutral (latch_neutral: watchdog trip, shutdown). The safety stage turns
  // them and tracking_lost into this tick's fault bits, which the device stage obeys in the same tick.
  SafetyData safety{};

  // ---- timing: written by the runner after "write devices" (this tick's figures)
  TickTiming timing{};
  std::uint64_t consecutive_misses = 0;  // deadline misses in a row up to this tick
};

// Allocates and zero-initialises every buffer the Model needs.
Data make_data(const Model& m);
// The Data of every hand of a scene (hands[i]: hand i's Model, 1 or 2 of them): one contact world, built
// from the first hand's Model and shared by the others. Throws InputError beyond kMaxHands.
std::vector<Data> make_data(std::span<const Model* const> hands);

}  // namespace hapticd::loop
