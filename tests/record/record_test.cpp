#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/core/error.h"
#include "engine/hand/hand_model.h"
#include "engine/loop/runner.h"
#include "engine/record/log_file.h"
#include "engine/record/plot.h"
#include "engine/record/plots.h"
#include "engine/record/recorder.h"
#include "engine/record/truth.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/files.h"

namespace hapticd::record {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("hapticd_record_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

using hapticd::test::slurp;

loop::Model offline_model(double duration_s) {
  loop::LoopParams lp;
  lp.clock = loop::ClockKind::kOffline;
  lp.duration_s = duration_s;
  loop::Model m = loop::compile(lp);
  m.scene_path = "inline";
  m.scene_text = "format: hapticd-scene/1\n";
  return m;
}

loop::RunResult record_run(const loop::Model& m, const fs::path& dir) {
  loop::Data d = loop::make_data(m);
  Recorder rec(m, dir, RunInfo{utc_now_iso8601(), {"test"}, "none", {}, {}}, /*ring_rows=*/64);
  loop::TickSink* sinks[] = {&rec};
  loop::Runner runner(m);
  const loop::RunResult r = runner.run(d, loop::default_pipeline(), {}, sinks, {});
  rec.finish(r);
  return r;
}

TEST(LogFile, RoundTripsRowsAndHeader) {
  const fs::path dir = temp_dir("log");
  fs::create_directories(dir);
  LogHeader h{"ticks", 1000.0, {{"t_s", "s", "time"}, {"x_m", "m", "x"}}};
  {
    LogWriter w(dir / "a.bin", dir / "a.csv", h);
    const double rows[3][2] = {{0.0, 0.1}, {0.001, -2.5e-7}, {0.002, 1e300}};
    for (const auto& row : rows) w.write_row(row);
    w.close();
  }
  const Log log = read_log(dir / "a.bin");
  EXPECT_EQ(log.header.log, "ticks");
  EXPECT_EQ(log.header.rate_hz, 1000.0);
  ASSERT_EQ(log.header.columns.size(), 2u);
  EXPECT_EQ(log.header.columns[1].unit, "m");
  EXPECT_EQ(log.rows, 3u);
  EXPECT_EQ(log.column("x_m")[1], -2.5e-7);
  EXPECT_EQ(log.column("x_m")[2], 1e300);
  EXPECT_TRUE(log.column("nope").empty());
  EXPECT_EQ(slurp(dir / "a.csv"), "t_s,x_m\n0,0.1\n0.001,-2.5e-07\n0.002,1e+300\n");
  // a truncated last row (a crash mid-write) is ignored, not an error
  fs::resize_file(dir / "a.bin", fs::file_size(dir / "a.bin") - 3);
  EXPECT_EQ(read_log(dir / "a.bin").rows, 2u);
  std::ofstream(dir / "junk.bin") << "not a log";
  EXPECT_THROW(read_log(dir / "junk.bin"), InputError);
}

TEST(Recorder, WritesEveryTickAndTheRunFiles) {
  const fs::path dir = temp_dir("files");
  const loop::Model m = offline_model(2.0);
  const loop::RunResult r = record_run(m, dir);
  for (const char* f :
       {"scene.yaml", "resolved.json", "manifest.json", "ticks.bin", "ticks.csv", "timing.bin", "timing.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(slurp(dir / "scene.yaml"), m.scene_text);
  const Log ticks = read_log(dir / "ticks.bin");
  const Log timing = read_log(dir / "timing.bin");
  EXPECT_EQ(ticks.rows, 2000u) << "a 64-row ring: the offline loop waits for the writer, nothing is dropped";
  EXPECT_EQ(timing.rows, 2000u);
  EXPECT_EQ(ticks.column("tick").back(), 1999.0);
  EXPECT_EQ(ticks.column("t_s")[1000], 1.0);
  EXPECT_GE(timing.column_index("tick_duration_us"), 0);
  EXPECT_LT(ticks.column_index("tick_duration_us"), 0) << "wall-clock columns stay out of ticks.bin";
  const auto manifest = nlohmann::json::parse(slurp(dir / "manifest.json"));
  EXPECT_EQ(manifest["status"], "completed");
  EXPECT_EQ(manifest["ticks"], 2000);
  EXPECT_EQ(manifest["clock"], "offline");
  EXPECT_EQ(manifest["rows_dropped"], 0);
  EXPECT_FALSE(manifest["git_revision"].get<std::string>().empty());
  EXPECT_EQ(r.ticks, 2000u);
}

TEST(Recorder, OfflineRecordingsAreByteIdentical) {
  const loop::Model m = offline_model(3.0);
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b");
  record_run(m, a);
  record_run(m, b);
  for (const char* f : {"ticks.bin", "ticks.csv", "scene.yaml", "resolved.json"}) {
    const std::string x = slurp(a / f), y = slurp(b / f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_TRUE(x == y) << f << " differs between two offline runs";
  }
}

TEST(Recorder, OnTickAllocatesNothing) {
  const loop::Model m = offline_model(1.0);
  loop::Data d = loop::make_data(m);
  const fs::path dir = temp_dir("alloc");
  Recorder rec(m, dir, RunInfo{}, 1u << 12);
  loop::TickSink* sinks[] = {&rec};
  loop::Runner runner(m);
  loop::RunResult r;
  {
    hapticd::test::AllocCounter counter;
    r = runner.run(d, loop::default_pipeline(), {}, sinks, {});
    EXPECT_EQ(counter.allocations(), 0u);
  }
  rec.finish(r);
  EXPECT_EQ(rec.rows_written(), 1000u);
}

// A side log (the simulated glove's truth in hapticd run): rows pushed through its RowSink land in
// NAME.bin/.csv beside ticks.bin, in order, and the manifest lists the file and its counts.
TEST(Recorder, SideLogWritesItsRowsBesideTheTicks) {
  const fs::path dir = temp_dir("side");
  const loop::Model m = offline_model(0.5);
  loop::Data d = loop::make_data(m);
  const SideLogSpec spec{"truth", {{"tick", "", "tick"}, {"x_m", "m", "x"}}};
  Recorder rec(m, dir, RunInfo{}, /*ring_rows=*/4, {spec});
  EXPECT_EQ(rec.side_log("nope"), nullptr);
  SideLog* side = rec.side_log("truth");
  ASSERT_NE(side, nullptr);
  EXPECT_EQ(side->width(), 2u);
  // a 4-row ring, 100 rows: the offline clock waits for the writer, nothing is dropped
  for (int i = 0; i < 100; ++i) {
    double* row = side->begin_row();
    ASSERT_NE(row, nullptr);
    row[0] = i;
    row[1] = 0.5 * i;
    side->commit_row();
  }
  loop::TickSink* sinks[] = {&rec};
  loop::Runner runner(m);
  rec.finish(runner.run(d, loop::default_pipeline(), {}, sinks, {}));
  const Log log = read_log(dir / "truth.bin");
  EXPECT_EQ(log.header.log, "truth");
  ASSERT_EQ(log.rows, 100u);
  EXPECT_EQ(log.column("x_m")[99], 49.5);
  EXPECT_EQ(log.header.columns[1].unit, "m");
  EXPECT_EQ(slurp(dir / "truth.csv").substr(0, 15), "tick,x_m\n0,0\n1,");
  EXPECT_EQ(read_log(dir / "ticks.bin").rows, 500u) << "the ticks are unchanged";
  const auto manifest = nlohmann::json::parse(slurp(dir / "manifest.json"));
  EXPECT_EQ(manifest["files"]["truth"][0], "truth.bin");
  EXPECT_EQ(manifest["side_logs"]["truth"]["rows_written"], 100);
  EXPECT_EQ(manifest["side_logs"]["truth"]["rows_dropped"], 0);
}

// Real-time clock: a full side log drops the row and counts it (the loop never waits); no allocation.
TEST(Recorder, SideLogDropsWhenFullInRealTimeAndAllocatesNothing) {
  const fs::path dir = temp_dir("side_rt");
  fs::create_directories(dir);
  SideLog side(dir, SideLogSpec{"truth", {{"tick", "", "tick"}}}, 1000.0, /*ring_rows=*/2, /*wait_when_full=*/false);
  {
    hapticd::test::AllocCounter counter;
    for (int i = 0; i < 2; ++i) {
      double* row = side.begin_row();
      ASSERT_NE(row, nullptr);
      row[0] = i;
      side.commit_row();
    }
    EXPECT_EQ(side.begin_row(), nullptr) << "full: nobody drains it here";
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_EQ(side.rows_dropped(), 1u);
  side.drain();
  side.close();
  EXPECT_EQ(side.rows_written(), 2u);
  EXPECT_EQ(read_log(dir / "truth.bin").column("tick"), (std::vector<double>{0.0, 1.0}));
}

// ---- ground truth: the estimate's errors, paired by tick

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// ticks.bin and truth.bin of 4 ticks with known errors: index proximal flexion +2°, ring (not tracked)
// every joint +10°, index tip 3 mm off along y, sensor 0 turned 10° about z; tick 2 untracked; the
// truth log lacks tick 1 (a dropped row).
void write_truth_fixture(const fs::path& dir) {
  fs::create_directories(dir);
  LogHeader th{"ticks", 1000.0, {{"tick", "", ""}, {"t_s", "s", ""}, {"hand_valid", "", ""}}};
  LogHeader tr{"truth", 1000.0, {{"tick", "", ""}, {"t_s", "s", ""}}};
  for (int j = 0; j < hand::kNumJoints; ++j) {
    th.columns.push_back({std::string(hand::joint_name(j)), "rad", ""});
    tr.columns.push_back({std::string(hand::joint_name(j)), "rad", ""});
  }
  for (const char* f : {"thumb", "index", "middle", "ring", "little"})
    for (const char* a : {"x", "y", "z"}) {
      th.columns.push_back({std::string("p_P_tip_") + f + "_" + a + "_m", "m", ""});
      tr.columns.push_back({std::string("p_P_tip_") + f + "_" + a + "_m", "m", ""});
    }
  for (const char* c : {"w", "x", "y", "z"}) {
    th.columns.push_back({std::string("q_WS_s0_") + c, "", ""});
    tr.columns.push_back({std::string("q_WS_s0_") + c, "", ""});
  }
  LogWriter wt(dir / "ticks.bin", dir / "ticks.csv", th), wr(dir / "truth.bin", dir / "truth.csv", tr);
  for (int k = 0; k < 4; ++k) {
    std::vector<double> e{double(k), k / 1000.0, k == 2 ? 0.0 : 1.0}, t{double(k), k / 1000.0};
    for (int j = 0; j < hand::kNumJoints; ++j) {
      const double truth = 0.1 * j + 0.01 * k;
      double est = truth;
      if (j == 4) est += 2 * kDeg;       // index_proximal_flexion
      if (j / 4 == 3) est += 10 * kDeg;  // ring
      e.push_back(est);
      t.push_back(truth);
    }
    for (int f = 0; f < 5; ++f)
      for (int a = 0; a < 3; ++a) {
        const double truth = 0.01 * f + 0.02 * a;
        e.push_back(truth + (f == 1 && a == 1 ? 0.003 : 0.0));
        t.push_back(truth);
      }
    const double h = 5 * kDeg;  // half of 10°
    for (double v : {std::cos(h), 0.0, 0.0, std::sin(h)}) e.push_back(v);
    for (double v : {-1.0, 0.0, 0.0, 0.0}) t.push_back(v);  // identity, the other sign
    wt.write_row(e.data());
    if (k != 1) wr.write_row(t.data());
  }
  wt.close();
  wr.close();
  std::ofstream(dir / "manifest.json") << R"({"format":"hapticd-run/1","clock":"offline","rate_hz":1000})";
  std::ofstream(dir / "resolved.json") << R"({"hand":{"tracked_digits":["thumb","index","middle","little"]}})";
}

TEST(Truth, ErrorsPairRowsByTickAndScoreTheTrackedDigits) {
  const fs::path dir = temp_dir("truth_errors");
  write_truth_fixture(dir);
  std::array<bool, kNumFingers> tracked{true, true, true, false, true};
  const TruthErrors e = truth_errors(read_log(dir / "ticks.bin"), read_log(dir / "truth.bin"), tracked);
  ASSERT_EQ(e.t_s, (std::vector<double>{0.0, 0.002, 0.003})) << "tick 1 has no truth";
  ASSERT_EQ(e.joint_rms_deg[1].size(), 3u);
  EXPECT_NEAR(e.joint_rms_deg[1][0], 1.0, 1e-9) << "one joint of four off by 2 deg: RMS 1 deg";
  EXPECT_NEAR(e.joint_rms_deg[3][0], 10.0, 1e-9);
  EXPECT_NEAR(e.joint_rms_deg[0][0], 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(e.joint_rms_deg[1][1])) << "tick 2: the hand was not tracked";
  // over the tracked digits (16 joints, the ring's left out): sqrt(4 / 16) = 0.5 deg
  EXPECT_NEAR(e.joint_rms_all_deg[0], 0.5, 1e-9);
  EXPECT_NEAR(e.joint_rms_all_run_deg, 0.5, 1e-9);
  EXPECT_NEAR(e.tip_error_mm[1][2], 3.0, 1e-9);
  EXPECT_NEAR(e.tip_error_mm[2][2], 0.0, 1e-9);
  EXPECT_NEAR(e.tip_rms_run_mm[1], 3.0, 1e-9);
  ASSERT_EQ(e.sensor_error_deg.size(), 1u);
  EXPECT_NEAR(e.sensor_error_deg[0][0], 10.0, 1e-6) << "sign-invariant angle";
  tracked.fill(true);
  // with the ring scored: (2² + 4 · 10²) / 20 joints
  EXPECT_NEAR(truth_errors(read_log(dir / "ticks.bin"), read_log(dir / "truth.bin"), tracked).joint_rms_all_run_deg,
              std::sqrt(404.0 / 20.0), 1e-9);
}

TEST(Plot, TruthFiguresAreDrawnOnlyWhenTheRunHasTruth) {
  const fs::path dir = temp_dir("truth_plot");
  write_truth_fixture(dir);
  const char* files[] = {"truth_joint_error.png", "truth_fingertip_error.png", "truth_sensor_error.png"};
  const PlotReport with = plot_run(dir, dir / "plots");
  for (const char* f : files) {
    const Image img = read_png(dir / "plots" / f);
    EXPECT_EQ(img.width, 1280) << f;
    EXPECT_NE(std::find(with.written.begin(), with.written.end(), dir / "plots" / f), with.written.end()) << f;
  }
  fs::remove(dir / "truth.bin");
  const PlotReport without = plot_run(dir, dir / "plots2");
  for (const char* f : files) {
    EXPECT_FALSE(fs::exists(dir / "plots2" / f)) << f;
    bool said = false;
    for (const std::string& s : without.skipped) said = said || s.rfind(std::string(f) + ": no truth.bin", 0) == 0;
    EXPECT_TRUE(said) << f << " is listed as skipped";
  }
}

TEST(Plot, GlobMatch) {
  EXPECT_TRUE(glob_match("f_F_*_z_N", "f_F_index_z_N"));
  EXPECT_FALSE(glob_match("f_F_*_z_N", "f_F_index_x_N"));
  EXPECT_TRUE(glob_match("*", "anything"));
  EXPECT_TRUE(glob_match("tick", "tick"));
  EXPECT_FALSE(glob_match("tick", "ticks"));
}

bool is_background(const Image& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

// A horizontal line through the middle of the y range: coloured pixels on that row inside the
// plot area, white pixels well above and below it.
TEST(Plot, LinePlotDrawsTheLineWhereItShouldBe) {
  LinePlot p;
  p.title = "test";
  p.x_label = "time (s)";
  p.y_label = "value (N)";
  p.width = 800;
  p.height = 400;
  Series low{"low", {0.0, 10.0}, {0.0, 0.0}}, high{"high", {0.0, 10.0}, {2.0, 2.0}};
  Series mid{"mid", {}, {}};
  for (int i = 0; i <= 100; ++i) {
    mid.x.push_back(i * 0.1);
    mid.y.push_back(1.0);
  }
  p.series = {low, mid, high};
  const Rendered r = render(p);
  ASSERT_EQ(r.image.width, 800);
  ASSERT_EQ(r.image.height, 400);
  const int y = r.py(1.0);
  int coloured = 0, checked = 0;
  for (int x = r.px(2.0); x <= r.px(8.0); x += 5, ++checked)
    if (!is_background(r.image, x, y)) ++coloured;
  EXPECT_EQ(coloured, checked);
  // between the lines (a quarter of the way from mid to high) stays background, away from grid lines
  const int y_between = (r.py(1.0) + r.py(2.0)) / 2 + 3;
  int stray = 0;
  for (int x = r.px(1.1); x <= r.px(1.9); ++x)
    if (!is_background(r.image, x, y_between)) ++stray;
  EXPECT_LE(stray, 2) << "only an occasional grid line";

  const fs::path dir = temp_dir("png");
  fs::create_directories(dir);
  write_png(r.image, dir / "p.png");
  const Image back = read_png(dir / "p.png");
  EXPECT_EQ(back.width, 800);
  EXPECT_EQ(back.height, 400);
  EXPECT_EQ(back.bgr, r.image.bgr) << "PNG is lossless";
}

TEST(Plot, PlotRunWritesTheLoopTimingFigures) {
  const fs::path dir = temp_dir("plotrun");
  record_run(offline_model(1.0), dir);
  const PlotReport rep = plot_run(dir, dir / "plots");
  ASSERT_GE(rep.written.size(), 2u);
  for (const fs::path& f : rep.written) {
    const Image img = read_png(f);
    EXPECT_EQ(img.width, 1280) << f;
    EXPECT_EQ(img.height, 640) << f;
  }
  EXPECT_THROW(plot_run(dir / "missing", dir / "x"), InputError);
}

}  // namespace
}  // namespace hapticd::record

namespace hapticd::record {
namespace {

// Dozens of series (a quaternion per sensor): the legend is cut to what fits, nothing throws.
TEST(Plot, ManySeriesFitTheLegend) {
  LinePlot p;
  p.title = "many";
  p.x_label = "time (s)";
  p.y_label = "q";
  p.height = 300;
  char name[32];
  for (int i = 0; i < 60; ++i) {
    std::snprintf(name, sizeof name, "series number %d", i);
    p.series.push_back({name, {0.0, 1.0}, {0.01 * i, 0.02 * i}});
  }
  Rendered r;
  ASSERT_NO_THROW(r = render(p));
  EXPECT_EQ(r.image.height, 300);
  Histogram h;
  h.height = 200;
  for (int i = 0; i < 40; ++i) {
    std::snprintf(name, sizeof name, "s%d", i);
    h.series.push_back({name, {}, {1.0 * i, 2.0 * i}});
  }
  ASSERT_NO_THROW(render(h));
}

}  // namespace
}  // namespace hapticd::record
