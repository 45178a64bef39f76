#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/core/error.h"
#include "engine/loop/runner.h"
#include "engine/record/log_file.h"
#include "engine/record/plot.h"
#include "engine/record/plots.h"
#include "engine/record/recorder.h"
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
