// The stages of one tick (DESIGN.md "One tick"), in two halves with a seam between them, as MuJoCo's
// mj_step1 / mj_step2 (step.h runs them):
//   sense: calibrate ► remove_device_field ► fuse ► joint_heading ► hand
//   act:   object_poses ► fingertip_script ► proxies_and_force_law ► reactions_and_dynamics ►
//          device_forces ► safety ► device
// Each stage is a function of (const Model&, Data&) that allocates nothing, locks nothing, does no I/O
// and throws nothing; it reads what earlier stages wrote (data.h groups the fields by writer). A stage
// whose Model part is empty returns at once (no glove: no sense stages; no devices: no device stage).
// Driver I/O (read glove, write devices) and the snapshot hand-off stay in the runner (runner.cpp).
#pragma once

#include <array>
#include <string_view>

#include "engine/core/math.h"

namespace hapticd::fusion {
struct FusionModel;
struct FusionData;
}  // namespace hapticd::fusion
namespace hapticd::hand {
struct HandModel;
struct HandData;
}  // namespace hapticd::hand

namespace hapticd::loop {

struct Model;
struct Data;

using StageFn = void (*)(const Model& m, Data& d);
// Run by step_sense / step_act after the stage: checks that what the stage writes is finite. On a NaN or
// Inf it puts that state back to a safe start (README "Faults") and returns what was not finite (static
// text); nullptr when all is finite. Real-time safe. Tests that swap `fn` keep the guard.
using StageGuard = const char* (*)(const Model& m, Data& d);

struct Stage {
  std::string_view name;    // what runs, as in the run summary and the loop README
  std::string_view module;  // where its algorithm lives
  StageFn fn = nullptr;
  StageGuard guard = nullptr;  // nullptr: the stage writes nothing that can be non-finite
  // Two hands may run it side by side (step_act with a HandWorker): it writes only its own hand's Data and
  // only reads what the hands share (the contact world).
  bool hands_side_by_side = false;
};

inline constexpr int kNumSenseStages = 5;
inline constexpr int kNumActStages = 7;

struct Pipeline {
  std::array<Stage, kNumSenseStages> sense;  // glove frames → hand (joints, fingertips)
  std::array<Stage, kNumActStages> act;      // fingertips → proxies, forces, dynamics, safety, servo commands
};

// The stage lists of every tick: run, calibrate, every benchmark. Tests replace single stages by name.
Pipeline default_pipeline();
// The stage called `name` in either half (nullptr if none): for tests and tools that swap one stage.
Stage* find_stage(Pipeline& p, std::string_view name);

// ---- sense (engine/fusion, engine/hand)
// Counts → SI for every glove frame of the tick (fusion.inputs), dt from the glove's clock.
void stage_calibrate(const Model& m, Data& d);
// The fingertip devices' magnets' predicted field removed from the magnetometer samples (hand.device_field
// on; engine/hand/device_field.h), at the hand pose of the previous tick.
void stage_remove_device_field(const Model& m, Data& d);
// One orientation filter step per sensor and frame: fusion.sensors[].q_WS.
void stage_fuse(const Model& m, Data& d);
// hand.q_WS from the fused sensors; then the joint-constraint heading correction turns each finger
// filter by its step (hand.joint_heading_tau_s > 0; engine/hand/heading_constraint.h). With `filter: hand`,
// the finger field check (mag_free.h) first and the joint filter last (joint_filter.h: the joints from
// the gyroscopes and gravity, the orientations' joints as a slow reference).
void stage_joint_heading(const Model& m, Data& d);
// Wrist pose commands, joints from hand.q_WS, forward kinematics; the fingertips become the contact
// inputs unless the scene scripts them.
void stage_hand(const Model& m, Data& d);

// ---- act (engine/render, engine/contact, engine/device)
// Client object commands: poses move kinematic bodies, material changes switch an entity's material.
void stage_object_poses(const Model& m, Data& d);
// The scene's script: sets the scripted fingertips' targets (no-op without a script: section).
void stage_fingertip_script(const Model& m, Data& d);
// God-object proxies against the scene's colliders and the material law: contacts, depths, f_W, f_G.
void stage_proxies_and_force_law(const Model& m, Data& d);
// Reactions on dynamic bodies and the dynamics step (Bullet).
void stage_reactions_and_dynamics(const Model& m, Data& d);
// Each device's input force: its finger's f_G (carrying segment's frame) in the device frame F.
void stage_device_forces(const Model& m, Data& d);
// The tick's device faults (tracking lost, driver fault, a non-finite value found so far this tick, the
// latched neutral of the watchdog or a shutdown) into safety.faults / safety.hold_neutral, before the
// device stage reads them.
void stage_safety(const Model& m, Data& d);
// Each device's force in F → platform pose → wire lengths → servo pulses (neutral on faults).
void stage_device(const Model& m, Data& d);

// The joint-constraint heading correction applied: each finger filter of `fusion` turned by its step,
// and q_WS[i] (the orientations the steps were measured on) updated to match. Real-time safe.
void apply_joint_heading(const hand::HandModel& model, double dt_s, double tau_s, const fusion::FusionModel& fm,
                         fusion::FusionData& fusion, Quat* q_WS);
// `filter: hand` (engine/hand/mag_free.h): which finger fields are verified clean this tick
// (hand.mag_free). Real-time safe.
void check_finger_fields(const hand::HandModel& model, double dt_s, const fusion::FusionData& fusion,
                         hand::HandData& hand);

}  // namespace hapticd::loop
