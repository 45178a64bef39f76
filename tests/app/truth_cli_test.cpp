// Ground truth in recordings (issue 12 point 5), through the hapticd binary: a run with the simulated
// glove records truth.bin/.csv (engine/record/README.md "Ground truth"), which agrees with the estimate
// of an ideal glove, has exactly the documented columns, is byte-identical between offline runs, and
// `hapticd plot` draws the error figures from it (and only from it).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "engine/core/math.h"
#include "engine/record/log_file.h"
#include "engine/record/truth.h"
#include "tests/support/files.h"
#include "tests/support/hapticd_exe.h"

namespace {

namespace fs = std::filesystem;
using hapticd::test::slurp;

const char* kScene = "scenes/tests/sim_truth.yaml";  // ideal glove, random motion, 3 s offline

using CmdResult = hapticd::test::HapticdResult;
using hapticd::test::run_hapticd;

fs::path record(const fs::path& dir, const std::string& extra = "") {
  const CmdResult r = run_hapticd("run " + std::string(kScene) + " --record " + dir.string() + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir;
}

// The column names of engine/record/README.md's "Ground truth" table, placeholders (<finger>, <i>, ...)
// turned into patterns.
std::vector<std::pair<std::string, std::regex>> documented_truth_columns() {
  const std::string readme = slurp("engine/record/README.md");
  const auto start = readme.find("### Ground truth");
  EXPECT_NE(start, std::string::npos) << "engine/record/README.md has no Ground truth section";
  const auto end = readme.find("\n#", start + 4);
  const std::string section = readme.substr(start, end - start);
  std::vector<std::pair<std::string, std::regex>> out;
  const std::regex row(R"(\n\| `([^`]+)` \|)");
  for (auto it = std::sregex_iterator(section.begin(), section.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    // each placeholder stands for the values the README names for it
    static const std::vector<std::pair<std::string, std::string>> kPlaceholders = {
        {"<axis>", "(x|y|z)"},
        {"<c>", "(w|x|y|z)"},
        {"<i>", "(0|[1-9][0-9]*)"},
        {"<finger>", "(thumb|index|middle|ring|little)"},
        {"<digit>", "(thumb|index|middle|ring|little)"},
        {"<joint>", "(metacarpal|proximal|intermediate|distal)"},
        {"<dof>", "(flexion|abduction)"}};
    std::string pattern = name;
    for (const auto& [from, to] : kPlaceholders)
      for (auto at = pattern.find(from); at != std::string::npos; at = pattern.find(from, at + to.size()))
        pattern.replace(at, from.size(), to);
    EXPECT_EQ(pattern.find('<'), std::string::npos) << "unknown placeholder in " << name;
    out.emplace_back(name, std::regex("^" + pattern + "$"));
  }
  return out;
}

TEST(TruthCli, SimGloveRecordingCarriesTruthThatAgreesWithAnIdealGlove) {
  const fs::path dir = record(hapticd::test::fresh_temp_dir("truth_ideal") / "rec");
  ASSERT_TRUE(fs::exists(dir / "truth.bin"));
  ASSERT_TRUE(fs::exists(dir / "truth.csv"));
  const hapticd::record::Log ticks = hapticd::record::read_log(dir / "ticks.bin");
  const hapticd::record::Log truth = hapticd::record::read_log(dir / "truth.bin");
  EXPECT_EQ(truth.header.log, "truth");
  ASSERT_EQ(truth.rows, 3000u) << "one row per tick";
  ASSERT_EQ(ticks.rows, 3000u);
  EXPECT_EQ(truth.column("tick"), ticks.column("tick"));
  EXPECT_EQ(truth.column("t_s"), ticks.column("t_s"));
  EXPECT_EQ(truth.column("sample"), truth.column("tick")) << "a 1 kHz glove on a 1 kHz loop: tick k reads sample k";
  const auto manifest = nlohmann::json::parse(slurp(dir / "manifest.json"));
  EXPECT_EQ(manifest["files"]["truth"][0], "truth.bin");
  EXPECT_EQ(manifest["side_logs"]["truth"]["rows_written"], 3000);

  // every column is documented, every documented column is there (12 sensors: q_WS_s0 … s11)
  const auto documented = documented_truth_columns();
  ASSERT_GE(documented.size(), 10u);
  for (const auto& c : truth.header.columns) {
    bool found = false;
    for (const auto& [name, re] : documented) found = found || std::regex_match(c.name, re);
    EXPECT_TRUE(found) << "truth.bin column " << c.name << " is not in engine/record/README.md";
  }
  for (const auto& [name, re] : documented) {
    bool found = false;
    for (const auto& c : truth.header.columns) found = found || std::regex_match(c.name, re);
    EXPECT_TRUE(found) << "documented column " << name << " is not in truth.bin";
  }
  EXPECT_GE(truth.column_index("q_WS_s11_z"), 0);
  EXPECT_LT(truth.column_index("q_WS_s12_w"), 0);

  // the truth itself: the palm near its anchor (random motion: ±8 cm), fingertips in P = X_WP⁻¹ p_W
  const auto px = truth.column("p_W_palm_x_m"), pw = truth.column("q_WP_w");
  for (std::size_t k = 0; k < truth.rows; k += 250) {
    EXPECT_NEAR(px[k], -0.15, 0.1) << k;
    EXPECT_GE(pw[k], 0.0);
    const hapticd::Quat q(truth.column("q_WP_w")[k], truth.column("q_WP_x")[k], truth.column("q_WP_y")[k],
                          truth.column("q_WP_z")[k]);
    const hapticd::Vec3 p_W(truth.column("p_W_tip_index_x_m")[k], truth.column("p_W_tip_index_y_m")[k],
                            truth.column("p_W_tip_index_z_m")[k]);
    const hapticd::Vec3 palm(px[k], truth.column("p_W_palm_y_m")[k], truth.column("p_W_palm_z_m")[k]);
    const hapticd::Vec3 p_P = q.conjugate() * (p_W - palm);
    EXPECT_NEAR(p_P.x(), truth.column("p_P_tip_index_x_m")[k], 1e-9);
    EXPECT_NEAR(p_P.z(), truth.column("p_P_tip_index_z_m")[k], 1e-9);
  }

  // an ideal glove: the estimate agrees with the truth
  std::array<bool, hapticd::kNumFingers> tracked{};
  tracked.fill(true);
  const hapticd::record::TruthErrors e = hapticd::record::truth_errors(ticks, truth, tracked);
  EXPECT_LT(e.joint_rms_all_run_deg, 1.0);
  for (std::size_t f = 0; f < hapticd::kNumFingers; ++f) {
    EXPECT_LT(e.joint_rms_run_deg[f], 1.5) << f;
    EXPECT_LT(e.tip_rms_run_mm[f], 2.0) << f;
    double worst = 0.0;
    for (double v : e.tip_error_mm[f])
      if (std::isfinite(v)) worst = std::max(worst, v);
    EXPECT_LT(worst, 5.0) << f;
  }
  // the sensors' fused orientations: off by the heading between magnetic and geographic north only (the
  // filters take magnetic north as north; truth is in ENU; the simulated declination is 3°)
  ASSERT_EQ(e.sensor_rms_run_deg.size(), 12u);
  for (double s : e.sensor_rms_run_deg) EXPECT_NEAR(s, 3.0, 0.5);
  // and the joints really move: the truth is not a constant the estimate happens to sit at
  const auto flex = truth.column("index_proximal_flexion");
  EXPECT_GT(*std::max_element(flex.begin(), flex.end()) - *std::min_element(flex.begin(), flex.end()),
            hapticd::deg_to_rad(10.0));
}

TEST(TruthCli, TruthIsByteIdenticalBetweenOfflineRunsAndFollowsTheSeed) {
  const fs::path dir = hapticd::test::fresh_temp_dir("truth_det");
  record(dir / "a", "--duration 1");
  record(dir / "b", "--duration 1");
  record(dir / "c", "--duration 1 --seed 6");
  for (const char* f : {"truth.bin", "truth.csv", "ticks.bin"}) {
    const std::string a = slurp(dir / "a" / f), b = slurp(dir / "b" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs between two offline runs";
  }
  EXPECT_NE(slurp(dir / "a" / "truth.bin"), slurp(dir / "c" / "truth.bin")) << "another seed, another motion";
}

TEST(TruthCli, PlotDrawsTheErrorFiguresOnlyWithTruth) {
  const fs::path dir = hapticd::test::fresh_temp_dir("truth_plot");
  record(dir / "sim", "--duration 1");
  const CmdResult p = run_hapticd("plot " + (dir / "sim").string() + " --out " + (dir / "png_sim").string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  for (const char* f : {"truth_joint_error.png", "truth_fingertip_error.png", "truth_sensor_error.png"})
    EXPECT_TRUE(fs::exists(dir / "png_sim" / f)) << f << "\n" << p.output;

  // the same glove stream replayed: no simulator, no truth, no error figures (the rest as before)
  const CmdResult replay = run_hapticd("run " + std::string(kScene) + " --duration 1 --glove replay:" +
                                       (dir / "sim" / "glove.raw").string() + " --record " + (dir / "replay").string());
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_FALSE(fs::exists(dir / "replay" / "truth.bin"));
  EXPECT_EQ(slurp(dir / "replay" / "ticks.bin"), slurp(dir / "sim" / "ticks.bin")) << "the replay reproduces the run";
  const CmdResult q = run_hapticd("plot " + (dir / "replay").string() + " --out " + (dir / "png_replay").string());
  ASSERT_EQ(q.exit_code, 0) << q.output;
  EXPECT_TRUE(fs::exists(dir / "png_replay" / "joints_index.png"));
  for (const char* f : {"truth_joint_error.png", "truth_fingertip_error.png", "truth_sensor_error.png"}) {
    EXPECT_FALSE(fs::exists(dir / "png_replay" / f)) << f;
    EXPECT_NE(q.output.find(std::string("skipped ") + f + ": no truth.bin"), std::string::npos) << q.output;
  }
}

}  // namespace
