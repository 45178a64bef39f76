// The hot path allocates nothing: 1000 ticks through the whole pipeline, drivers and commands.
#include <gtest/gtest.h>

#include "engine/loop/runner.h"
#include "tests/loop/fakes.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::loop {
namespace {

void make_command(const Model&, Data& d) { d.servo_valid = true; }

TEST(HotPath, ThousandTicksAllocateNothing) {
  for (ClockKind clock : {ClockKind::kOffline, ClockKind::kRealtime}) {
    LoopParams lp;
    lp.rate_hz = 10000.0;  // 1000 ticks in 0.1 s of real time
    lp.duration_s = 0.1;
    lp.clock = clock;
    const Model m = compile(lp);
    Data d = make_data(m);
    Pipeline p = default_pipeline();
    p.compute[5].fn = &make_command;
    test::FakeGlove glove;
    test::FakeDevice dev;
    Drivers drv{&glove, {&dev}};
    CommandQueue q(64);
    for (int i = 0; i < 40; ++i) q.try_push(Command{});
    RunOptions o;
    o.commands = &q;
    Runner runner(m);
    RunResult r;
    {
      hapticd::test::AllocCounter counter;
      r = runner.run(d, p, drv, {}, o);
      EXPECT_EQ(counter.allocations(), 0u);
    }
    EXPECT_EQ(r.ticks, 1000u);
    EXPECT_EQ(dev.writes, 1000);
  }
}

}  // namespace
}  // namespace hapticd::loop
