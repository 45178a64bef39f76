// The stage list of one tick (DESIGN.md "One tick"):
//   read glove ► calibrate ► fuse ► hand ► contact ► force ► device ► write devices ► snapshot
// read glove, write devices and snapshot move data between drivers/sinks and Data (runner.cpp);
// the six compute stages are functions of (const Model&, Data&) listed here. A stage that is not
// built yet is an explicit pass-through: it writes nothing, and the run summary says so.
//
// Wiring a stage in (stage owners): add your Model part (model.h) and Data group (data.h), fill the
// Model part in compile.cpp, replace the pass-through body in stages.cpp by a call into your module,
// set `built = true` in default_pipeline(), and add your columns in columns.cpp.
#pragma once

#include <array>
#include <string_view>

#include "engine/core/math.h"

namespace hapticd::fusion {
struct FusionData;
}
namespace hapticd::hand {
struct HandModel;
}

namespace hapticd::loop {

struct Model;
struct Data;

using StageFn = void (*)(const Model& m, Data& d);

struct Stage {
  std::string_view name;    // as in DESIGN.md and the run summary
  std::string_view module;  // where its algorithm lives
  StageFn fn = nullptr;
  bool built = false;       // false: pass-through, reported "not built yet"
};

inline constexpr int kNumComputeStages = 6;

struct Pipeline {
  std::array<Stage, kNumComputeStages> compute;  // calibrate, fuse, hand, contact, force, device
};

Pipeline default_pipeline();

// The stage functions (real-time safe: no allocation, lock, I/O or exception).
void stage_calibrate(const Model& m, Data& d);
void stage_fuse(const Model& m, Data& d);
void stage_hand(const Model& m, Data& d);

// The joint-constraint heading correction (engine/hand/heading_constraint.h) applied: each finger
// filter of `fusion` turned by its step, and q_WS[i] (the orientations the steps were measured on)
// updated to match. Shared by stage_hand and the calibrator. Real-time safe.
void apply_joint_heading(const hand::HandModel& model, double dt_s, double tau_s, fusion::FusionData& fusion, Quat* q_WS);
void stage_contact(const Model& m, Data& d);
void stage_force(const Model& m, Data& d);
void stage_device(const Model& m, Data& d);

}  // namespace hapticd::loop
