// `hapticd bench tick` smoke run: one JSON line per scene and hand count (1, then 2) with the per-stage
// figures, the floor and their ratio, and the two-hand line's ratio to the one-hand line; the timed parts
// nest in the tick, so their means sum to at most the tick's (no wall-clock bound), except where two
// hands' sense halves and proxies ran side by side (parallel_hands).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "engine/loop/runner.h"
#include "tests/support/hapticd_exe.h"

namespace {

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

void expect_part(const nlohmann::json& p, const std::string& what) {
  ASSERT_TRUE(p.is_object()) << what;
  EXPECT_GE(p["median_us"].get<double>(), 0.0) << what;
  EXPECT_GE(p["p99_us"].get<double>(), p["median_us"].get<double>()) << what;
  EXPECT_GE(p["max_us"].get<double>(), p["p99_us"].get<double>()) << what;
  EXPECT_GE(p["mean_us"].get<double>(), 0.0) << what;
}

TEST(BenchTickCli, OneLinePerSceneWithStagesFloorAndRatio) {
  const std::string exe = hapticd::test::hapticd_exe();  // cwd is the source dir
  int status = -1;
  const std::string out = hapticd::test::run_command(exe + " bench tick --ticks 150 --warmup 20 2>&1", status);
  ASSERT_EQ(status, 0) << out;
  const auto lines = json_lines(out);
  ASSERT_EQ(lines.size(), 4u) << out;
  EXPECT_EQ(lines[0]["scene"], "demo");
  EXPECT_EQ(lines[1]["scene"], "demo");
  EXPECT_EQ(lines[2]["scene"], "bench_render");
  EXPECT_EQ(lines[3]["scene"], "bench_render");
  const std::vector<std::string> parts{"read_glove",
                                       "calibrate",
                                       "remove_device_field",
                                       "fuse",
                                       "joint_heading",
                                       "hand",
                                       "object_poses",
                                       "fingertip_script",
                                       "proxies_and_force_law",
                                       "reactions_and_dynamics",
                                       "device_forces",
                                       "safety",
                                       "device",
                                       "write_devices",
                                       "snapshot"};
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto& j = lines[i];
    const std::string scene = j["scene"];
    const int hands = i % 2 == 0 ? 1 : 2;
    EXPECT_EQ(j["bench"], "tick");
    EXPECT_EQ(j["filter"], "robust");
    EXPECT_EQ(j["hands"], hands);
    EXPECT_EQ(j["sensors"], 12 * hands) << scene;
    // the two-hand line compares itself with the one-hand line before it
    EXPECT_EQ(j.contains("over_one_hand"), hands == 2) << j.dump();
    if (hands == 2) {
      EXPECT_NEAR(j["over_one_hand"]["median"].get<double>(),
                  j["tick"]["median_us"].get<double>() / lines[i - 1]["tick"]["median_us"].get<double>(), 1e-9);
      EXPECT_EQ(j["fingertips"], 2 * lines[i - 1]["fingertips"].get<int>());
      EXPECT_EQ(j["colliders"], lines[i - 1]["colliders"]);  // one world
    }
    EXPECT_EQ(j["ticks"], 150);
    expect_part(j["tick"], scene + " tick");
    expect_part(j["floor"], scene + " floor");
    ASSERT_EQ(j["stages"].size(), parts.size()) << j.dump();
    double sum_mean_us = 0.0;
    for (const std::string& p : parts) {
      expect_part(j["stages"][p], scene + " " + p);
      sum_mean_us += j["stages"][p]["mean_us"].get<double>();
    }
    EXPECT_NEAR(j["stages_sum_mean_us"].get<double>(), sum_mean_us, 1e-6 * sum_mean_us);
    // every part is timed inside its tick: per tick, and so on average, the parts fit in the tick (but
    // two hands' sense halves side by side overlap)
    EXPECT_EQ(j["parallel_hands"].get<bool>(), hands == 2 && hapticd::loop::usable_cpus() >= 2) << j.dump();
    if (!j["parallel_hands"].get<bool>()) {
      EXPECT_LE(sum_mean_us, j["tick"]["mean_us"].get<double>() * (1 + 1e-12)) << j.dump();
    }
    // the sensing stages ran on replayed frames
    EXPECT_GT(j["stages"]["fuse"]["mean_us"].get<double>(), 0.0) << scene;
    EXPECT_GT(j["floor"]["median_us"].get<double>(), 0.0) << scene;
    EXPECT_NEAR(j["render_over_floor"].get<double>(),
                j["stages"]["proxies_and_force_law"]["median_us"].get<double>() / j["floor"]["median_us"].get<double>(),
                1e-9);
    EXPECT_GT(j["timing_hook_us"].get<double>(), 0.0);
  }
  const auto& b = lines[2];  // the configuration
  EXPECT_EQ(b["fingertips"], 5);
  EXPECT_EQ(b["colliders"], 12);
  EXPECT_GE(b["triangles"].get<int>(), 5000);
  EXPECT_EQ(b["devices"], 5);
  // its scripted fingertips press from the first tick: the renderer touches something, and so does the floor
  EXPECT_GT(b["contacts_per_tick"].get<double>(), 0.0);
  EXPECT_GT(b["floor_contacts_per_tick"].get<double>(), 0.0);
}

TEST(BenchTickCli, BadSceneOrFilterIsBadInput) {
  const std::string exe = hapticd::test::hapticd_exe();
  int status = -1;
  hapticd::test::run_command(exe + " bench tick --ticks 10 --scene scenes/no_such_scene.yaml 2>/dev/null", status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  hapticd::test::run_command(
      exe + " bench tick --ticks 10 --scene scenes/demo.yaml --filter no-such-filter 2>/dev/null", status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
