// Per-stage timing (Data::timing.stages, RunResult::stage_us): what each stage took lands in its own
// slot, the parts nest in the tick, it stays zero when off, and its columns go to the wall-clock log.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/monotonic_clock.h"
#include "engine/loop/runner.h"
#include "engine/loop/step.h"

namespace hapticd::loop {
namespace {

constexpr double kSpinUs = 200.0;

// a stage that takes at least kSpinUs of wall time
void spin_stage(const Model&, Data&) {
  const std::uint64_t t0 = monotonic_ns();
  while (static_cast<double>(monotonic_ns() - t0) * 1e-3 < kSpinUs) {
  }
}

Model offline_model(double duration_s) {
  LoopParams p;
  p.rate_hz = 1000.0;
  p.duration_s = duration_s;
  p.clock = ClockKind::kOffline;
  return compile(p);
}

// every tick's parts as the sinks see them
struct PartsSink final : TickSink {
  std::vector<double> parts_sum_us, duration_us, spin_us;
  int spin_index = 0;
  void on_tick(const Model&, const Data& d) noexcept override {
    const StageTimes& s = d.timing.stages;
    double sum = s.read_glove_us + s.write_devices_us;
    for (double us : s.stage_us) sum += us;
    parts_sum_us.push_back(sum);
    duration_us.push_back(d.timing.duration_us);
    spin_us.push_back(s.stage_us[static_cast<std::size_t>(spin_index)]);
  }
};

TEST(StageTiming, EachStageInItsSlotAndThePartsNestInTheTick) {
  const Model m = offline_model(0.005);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "device_forces")->fn = &spin_stage;
  PartsSink sink;
  sink.parts_sum_us.reserve(16);
  sink.duration_us.reserve(16);
  sink.spin_us.reserve(16);
  sink.spin_index = kNumSenseStages + 4;  // device_forces: the 5th act stage
  TickSink* sinks[] = {&sink};
  Runner runner(m);
  const RunResult r = runner.run(d, p, {}, sinks, {});
  ASSERT_EQ(r.ticks, 5u);
  ASSERT_TRUE(r.stage_timing);
  ASSERT_EQ(sink.duration_us.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_GE(sink.spin_us[k], kSpinUs) << "tick " << k;
    EXPECT_LE(sink.parts_sum_us[k], sink.duration_us[k]) << "tick " << k;
  }
  EXPECT_GE(r.stage_us[static_cast<std::size_t>(sink.spin_index)].min_us, kSpinUs);
  EXPECT_EQ(r.stage_us[static_cast<std::size_t>(sink.spin_index)].count, 5u);
  for (std::size_t i = 0; i < r.stage_us.size(); ++i) {
    if (static_cast<int>(i) != sink.spin_index) {
      EXPECT_LT(r.stage_us[i].min_us, kSpinUs) << "stage " << i;
    }
  }
  EXPECT_EQ(r.snapshot_us.count, 5u);
}

TEST(StageTiming, OffLeavesEveryPartZero) {
  const Model m = offline_model(0.003);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "device_forces")->fn = &spin_stage;
  RunOptions o;
  o.stage_timing = false;
  Runner runner(m);
  const RunResult r = runner.run(d, p, {}, {}, o);
  EXPECT_FALSE(r.stage_timing);
  EXPECT_FALSE(d.timing.stages.enabled);
  for (const TimingSummary& s : r.stage_us) EXPECT_EQ(s.count, 0u);
  for (double us : d.timing.stages.stage_us) EXPECT_EQ(us, 0.0);
  EXPECT_GE(r.duration.min_us, kSpinUs) << "the stage ran";
}

// Wall-clock figures never reach ticks.bin: two offline runs must record it bit for bit.
TEST(StageTiming, ColumnsAreWallClockOnes) {
  const Model m = offline_model(0.001);
  std::vector<std::string> names;
  for (const Column& c : m.columns)
    if (c.name.starts_with("stage_") || c.name == "read_glove_us" || c.name == "write_devices_us" ||
        c.name == "snapshot_us") {
      EXPECT_EQ(c.clock, ColumnClock::kWall) << c.name;
      EXPECT_EQ(c.unit, "us") << c.name;
      names.push_back(c.name);
    }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kNumTimedStages + 3));
  EXPECT_NE(std::find(names.begin(), names.end(), "stage_proxies_and_force_law_us"), names.end());
}

}  // namespace
}  // namespace hapticd::loop
