// What a run reports about itself: the drivers' health counters and the watchdog's story reach the run
// summary (engine/app/run_summary.cpp) and manifest.json (engine/record), from fake drivers whose health
// reports counts.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/app/run_summary.h"
#include "engine/loop/runner.h"
#include "engine/record/recorder.h"
#include "tests/support/fake_drivers.h"

namespace hapticd {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  TempDir() {
    char tmpl[] = "/tmp/hapticd-run-report-XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path path;
};

loop::Model offline_model() {
  loop::LoopParams lp;
  lp.clock = loop::ClockKind::kOffline;
  lp.duration_s = 0.05;
  return loop::compile(lp);
}

// A stage that makes the drivers' counters move during the run: the report has the end values.
test::FakeGloveDriver* g_glove = nullptr;
test::FakeDeviceDriver* g_dev = nullptr;
void bump_counters(const loop::Model&, loop::Data& d) {
  if (d.tick != 20) return;
  g_glove->counts.frames_dropped = 3;
  g_glove->counts.frames_corrupt = 2;
  g_glove->counts.bytes_discarded = 40;
  g_glove->counts.frames_overrun = 6;
  g_glove->counts.reconnects = 1;
  g_dev->counts.ack_timeouts = 4;
  g_dev->counts.reconnects = 2;
  g_dev->counts.commands_dropped = 5;
  g_dev->counts.write_errors = 7;
  g_dev->counts.acks = 30;
  g_dev->counts.rx_corrupt = 8;
  g_dev->counts.board_watchdog_trips = 9;
}
void command(const loop::Model&, loop::Data& d) { d.servo_valid = true; }

TEST(RunReport, DriverHealthReachesTheSummaryAndTheManifest) {
  const loop::Model m = offline_model();
  loop::Data d = loop::make_data(m);
  loop::Pipeline p = loop::default_pipeline();
  loop::find_stage(p, "calibrate")->fn = &bump_counters;
  loop::find_stage(p, "device")->fn = &command;
  test::FakeGloveDriver glove;
  test::FakeDeviceDriver dev;
  g_glove = &glove;
  g_dev = &dev;
  loop::Drivers drv{&glove, {&dev}};
  TempDir dir;
  record::Recorder rec(m, dir.path / "run", {});
  loop::TickSink* sinks[] = {&rec};
  loop::Runner runner(m);
  const loop::RunResult r = runner.run(d, p, drv, sinks, {});
  rec.finish(r);
  EXPECT_EQ(d.glove_health.frames_dropped, 3u) << "the tick's copy in Data (what HandState publishes)";
  EXPECT_EQ(d.device_health.ack_timeouts, 4u);

  std::ostringstream out;
  print_summary(out, m, r, RunReport{});
  const std::string s = out.str();
  EXPECT_NE(s.find("glove health  50 frames, 3 dropped, 2 corrupt, 40 bytes discarded resyncing, 6 overrun, "
                   "1 reconnects"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("device health 50 frames sent, 5 dropped, 7 write errors, 2 reconnects, 30 ACKs, 4 ACK timeouts, "
                   "8 corrupt from the board, 9 board watchdog trips"),
            std::string::npos)
      << s;

  std::ifstream in(dir.path / "run" / "manifest.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& g = j.at("driver_health").at("glove");
  EXPECT_EQ(g.at("frames_received"), 50);
  EXPECT_EQ(g.at("frames_dropped"), 3);
  EXPECT_EQ(g.at("frames_corrupt"), 2);
  EXPECT_EQ(g.at("bytes_discarded"), 40);
  EXPECT_EQ(g.at("frames_overrun"), 6);
  EXPECT_EQ(g.at("reconnects"), 1);
  const auto& v = j.at("driver_health").at("devices");
  EXPECT_EQ(v.at("ack_timeouts"), 4);
  EXPECT_EQ(v.at("commands_dropped"), 5);
  EXPECT_EQ(v.at("reconnects"), 2);
  EXPECT_EQ(v.at("write_errors"), 7);
  EXPECT_EQ(v.at("board_watchdog_trips"), 9);
}

TEST(RunReport, NoDriversNoHealthLines) {
  const loop::Model m = offline_model();
  loop::Data d = loop::make_data(m);
  loop::Runner runner(m);
  const loop::RunResult r = runner.run(d, loop::default_pipeline(), {}, {}, {});
  std::ostringstream out;
  print_summary(out, m, r, RunReport{});
  EXPECT_EQ(out.str().find("health"), std::string::npos) << out.str();
}

TEST(RunReport, WatchdogStoryInTheSummaryAndTheManifest) {
  loop::LoopParams lp;
  lp.duration_s = 1.0;
  const loop::Model m = loop::compile(lp);  // real-time: the summary prints the watchdog line
  loop::RunResult r;
  r.ticks = 1000;
  r.watchdog = loop::watchdog_params(m.loop);
  r.watchdog_limit = 10;
  std::ostringstream ok;
  print_summary(ok, m, r, RunReport{});
  EXPECT_NE(ok.str().find("watchdog      ok (limit 10 consecutive misses, policy recover after 0.5 s stable, "
                          "ramp 0.25 s, latch on trip 3)"),
            std::string::npos)
      << ok.str();
  EXPECT_NE(ok.str().find("real time     off"), std::string::npos) << ok.str();

  r.watchdog_tripped = true;
  r.watchdog_trips = 3;
  r.watchdog_tick = 104;
  r.trip_ticks = {104, 304, 504};
  r.watchdog_recoveries = 2;
  r.recovered_ticks = {204, 404};
  r.watchdog_latched = true;
  r.watchdog_neutral_ticks = 696;
  r.realtime = {.requested = true, .all_ok = false, .fifo = false, .text = "SCHED_FIFO 80 FAILED (x)"};
  std::ostringstream tripped;
  print_summary(tripped, m, r, RunReport{});
  EXPECT_NE(tripped.str().find("watchdog      TRIPPED at tick 104: 3 trips (ticks 104, 304, 504), recovered at "
                               "ticks 204, 404, LATCHED neutral; devices held neutral by it for 696 ticks"),
            std::string::npos)
      << tripped.str();
  EXPECT_NE(tripped.str().find("real time     SCHED_FIFO 80 FAILED (x)"), std::string::npos);

  TempDir dir;
  record::Recorder rec(m, dir.path / "run", {});
  rec.finish(r);
  std::ifstream in(dir.path / "run" / "manifest.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& w = j.at("watchdog");
  EXPECT_EQ(w.at("policy"), "recover");
  EXPECT_EQ(w.at("trips"), 3);
  EXPECT_EQ(w.at("trip_ticks"), nlohmann::json::array({104, 304, 504}));
  EXPECT_EQ(w.at("recovered_ticks"), nlohmann::json::array({204, 404}));
  EXPECT_EQ(w.at("latched"), true);
  EXPECT_EQ(j.at("realtime").at("obtained"), "SCHED_FIFO 80 FAILED (x)");
  EXPECT_EQ(j.at("realtime").at("all_ok"), false);
  EXPECT_TRUE(j.at("driver_health").at("glove").is_null());
}

}  // namespace
}  // namespace hapticd
