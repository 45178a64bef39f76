// One tick of computation, in two halves with a seam (MuJoCo's mj_step1 / mj_step2):
//   step_sense: the glove frames in Data → calibrated samples, fused orientations, joints, fingertips
//   step_act:   fingertips → proxies and forces, dynamics, safety, servo commands in Data
// The runner (runner.h) wraps them in driver I/O and the clock; the hand calibrator, `hapticd calibrate`
// and every benchmark call the same two functions on the same Model/Data, and a tool that must look
// between the halves (the calibrator reads the calibrated samples and the joints) reads Data there.
// Real-time safe: nothing allocates, locks, does I/O or throws.
#pragma once

#include <span>

#include "engine/loop/stages.h"

namespace hapticd::loop {
class HandWorker;
}

namespace hapticd::loop {

void step_sense(const Pipeline& p, const Model& m, Data& d) noexcept;
void step_act(const Pipeline& p, const Model& m, Data& d) noexcept;
// The act half for every hand of a scene (models[h] with data[h], data.h "hands"): each stage runs for
// every hand before the next stage does, so both hands' proxies see the same world and the dynamics
// step (the last hand's) feels both hands' reactions. With one hand, step_act above.
// With a worker and two hands, a stage marked hands_side_by_side (proxies_and_force_law) runs the second
// hand's on the worker while this thread runs the first's (hand_worker.h): the same numbers.
void step_act(const Pipeline& p, std::span<const Model* const> models, std::span<Data* const> data,
              HandWorker* worker = nullptr) noexcept;

// Stage `index` (0-based) of the whole pipeline, sense then act: the order of StageTimes::stage_us.
const Stage& pipeline_stage(const Pipeline& p, int index) noexcept;

// The default pipeline's halves (default_pipeline()).
void step_sense(const Model& m, Data& d) noexcept;
void step_act(const Model& m, Data& d) noexcept;

}  // namespace hapticd::loop
