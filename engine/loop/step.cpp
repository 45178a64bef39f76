#include "engine/loop/step.h"

#include "engine/loop/hand_worker.h"

#include <algorithm>

#include "engine/core/monotonic_clock.h"
#include "engine/device/device.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"

namespace hapticd::loop {

namespace {
const Pipeline& default_pipeline_instance() {
  static const Pipeline p = default_pipeline();
  return p;
}

// Runs one stage and its finiteness guard. The first non-finite finding of the tick is kept (stage and
// quantity); any finding holds the devices neutral in this tick (the safety stage adds the fault bit for
// findings before it; after it, this sets the bit and hold_neutral itself).
static_assert(kNumTimedStages == kNumSenseStages + kNumActStages);

void run_stage(const Stage& s, int index, const Model& m, Data& d) noexcept {
  StageTimes& t = d.timing.stages;
  if (t.enabled) {
    const std::uint64_t t0 = monotonic_ns();
    s.fn(m, d);
    t.stage_us[static_cast<size_t>(index - 1)] = static_cast<double>(monotonic_ns() - t0) * 1e-3;
  } else {
    s.fn(m, d);
  }
  if (s.guard == nullptr) return;
  const char* what = s.guard(m, d);
  if (what == nullptr) return;
  SafetyData& sd = d.safety;
  if (sd.nonfinite_stage_index == 0) {
    sd.nonfinite_stage_index = index;
    sd.nonfinite_stage = s.name;
    sd.nonfinite_what = what;
  }
  sd.faults |= device::kFaultNonFinite;
  sd.hold_neutral = true;
}

void clear_nonfinite(SafetyData& s) noexcept {
  s.nonfinite_stage_index = 0;
  s.nonfinite_stage = {};
  s.nonfinite_what = "";
}
}  // namespace

void step_sense(const Pipeline& p, const Model& m, Data& d) noexcept {
  clear_nonfinite(d.safety);
  // Tracking lost until proven otherwise: with a glove, no frame fused yet (or none since a non-finite
  // sense value reset a filter) and none arriving this tick is lost, whatever the driver reports.
  if (m.hand_tracked && !d.tracking_proven && d.glove_frame_count == 0) d.tracking_lost = true;
  for (int i = 0; i < kNumSenseStages; ++i) run_stage(p.sense[static_cast<size_t>(i)], i + 1, m, d);
  if (m.hand_tracked && d.fusion.frame_count > 0 && d.safety.nonfinite_stage_index == 0) d.tracking_proven = true;
}

namespace {
// a finding of an earlier step_act without step_sense in between (benchmarks run step_act alone)
void begin_act(Data& d) noexcept {
  if (d.safety.nonfinite_stage_index > kNumSenseStages) clear_nonfinite(d.safety);
}

void end_act(Data& d) noexcept {
  SafetyData& s = d.safety;
  if (s.nonfinite_stage_index != 0) {
    if (s.nonfinite_ticks == 0) {
      s.first_nonfinite_tick = d.tick;
      s.first_nonfinite_stage = s.nonfinite_stage;
      s.first_nonfinite_what = s.nonfinite_what;
    }
    ++s.nonfinite_ticks;
  }
}
}  // namespace

void step_act(const Pipeline& p, const Model& m, Data& d) noexcept {
  begin_act(d);
  for (int i = 0; i < kNumActStages; ++i) run_stage(p.act[static_cast<size_t>(i)], kNumSenseStages + i + 1, m, d);
  end_act(d);
}

namespace {
// One stage of one hand, as a HandWorker job.
struct StageJob {
  const Stage* stage = nullptr;
  int index = 0;
  const Model* model = nullptr;
  Data* data = nullptr;
  static void run(void* self) noexcept {
    const auto& j = *static_cast<const StageJob*>(self);
    run_stage(*j.stage, j.index, *j.model, *j.data);
  }
};
}  // namespace

void step_act(const Pipeline& p, std::span<const Model* const> models, std::span<Data* const> data,
              HandWorker* worker) noexcept {
  const std::size_t n = std::min(models.size(), data.size());
  for (std::size_t h = 0; h < n; ++h) begin_act(*data[h]);
  for (int i = 0; i < kNumActStages; ++i) {
    const Stage& s = p.act[static_cast<size_t>(i)];
    const int index = kNumSenseStages + i + 1;
    if (worker != nullptr && n == 2 && s.hands_side_by_side) {
      StageJob second{&s, index, models[1], data[1]};
      worker->offer(&StageJob::run, &second);
      run_stage(s, index, *models[0], *data[0]);
      worker->finish();
      continue;
    }
    for (std::size_t h = 0; h < n; ++h) run_stage(s, index, *models[h], *data[h]);
  }
  for (std::size_t h = 0; h < n; ++h) end_act(*data[h]);
}

const Stage& pipeline_stage(const Pipeline& p, int index) noexcept {
  return index < kNumSenseStages ? p.sense[static_cast<size_t>(index)]
                                 : p.act[static_cast<size_t>(index - kNumSenseStages)];
}

void step_sense(const Model& m, Data& d) noexcept { step_sense(default_pipeline_instance(), m, d); }
void step_act(const Model& m, Data& d) noexcept { step_act(default_pipeline_instance(), m, d); }

}  // namespace hapticd::loop
