// The hot path allocates nothing: 1000 ticks through the whole pipeline, drivers and commands.
#include <gtest/gtest.h>

#include "engine/loop/runner.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/fake_drivers.h"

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
    find_stage(p, "device")->fn = &make_command;
    test::FakeGloveDriver glove;
    test::FakeDeviceDriver dev;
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

// The same through the real demo scene: simulated glove (12 sensors), fusion, hand, contact against a
// 5,120-triangle mesh and a dynamic body, force, three devices and the simulated device driver.
#include "drivers/device/factory.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/scene/scene.h"

namespace hapticd::loop {
namespace {

class DemoScene : public ::testing::TestWithParam<double> {};

// parameter: the joint-constraint heading correction's time constant (0 = off, the demo's default)
TEST_P(DemoScene, ThousandTicksAllocateNothing) {
  const scene::SceneSpec spec = scene::load_scene("scenes/demo.yaml");
  CompileOptions co;
  co.clock = ClockKind::kOffline;
  co.duration_s = 1.5;
  Model m = compile(spec, co);
  m.joint_heading_tau_s = GetParam();
  Data d = make_data(m);
  const Pipeline p = default_pipeline();
  glove::sim::SimGlove glove(m.hand, glove::sim::parse_sim_glove_options(spec.glove.options.as_strings()));
  glove.use_tick_clock(m.loop.rate_hz);
  glove.start();
  auto devices = device::make_device_driver("sim", m.device, m.dt_s);
  devices->start();
  Drivers drv{&glove, {devices.get()}};
  Runner runner(m);
  RunOptions warm;
  warm.ticks = 500;  // first contacts and filter start-up happen here, outside the count
  runner.run(d, p, drv, {}, warm);
  RunOptions o;
  o.ticks = 1000;
  RunResult r;
  {
    hapticd::test::AllocCounter counter;
    r = runner.run(d, p, drv, {}, o);
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_EQ(r.ticks, 1000u);
  EXPECT_TRUE(d.hand_valid);
  devices->stop();
  glove.stop();
}

INSTANTIATE_TEST_SUITE_P(HotPath, DemoScene, ::testing::Values(0.0, 1.0));

}  // namespace
}  // namespace hapticd::loop
