// Drives the hapticd binary as a user would: exit codes, run summaries, recordings, signals, plots.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/loop/runner.h"
#include "engine/record/log_file.h"
#include "tests/support/files.h"
#include "tests/support/hapticd_exe.h"

namespace {

namespace fs = std::filesystem;

std::string exe() { return hapticd::test::hapticd_exe(); }

fs::path temp_dir(const std::string& name) { return hapticd::test::fresh_temp_dir("cli_" + name); }

using hapticd::test::slurp;

struct Proc {
  pid_t pid = -1;
  fs::path out, err;
};

Proc spawn(const std::vector<std::string>& args, const fs::path& dir) {
  Proc p{-1, dir / "stdout.txt", dir / "stderr.txt"};
  std::vector<std::string> all{exe()};
  all.insert(all.end(), args.begin(), args.end());
  p.pid = fork();
  if (p.pid == 0) {
    const int o = open(p.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(p.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return p;
}

// Exit code, or -1 on a timeout (the process is then killed), or 128+N when killed by signal N.
int wait_for(const Proc& p, double timeout_s = 60.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(p.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      kill(p.pid, SIGKILL);
      waitpid(p.pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::vector<std::string>& args, const std::string& name = "cmd") {
  const fs::path dir = temp_dir(name);
  const Proc p = spawn(args, dir);
  const int code = wait_for(p);
  return {code, slurp(p.out), slurp(p.err)};
}

const char* kScene = "scenes/tests/loop_short.yaml";

TEST(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(run({"--help"}).code, 0);
  EXPECT_EQ(run({"--version"}).code, 0);
  const Result r = run({"run", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--duration"), std::string::npos);
  EXPECT_NE(r.out.find("--record"), std::string::npos);
  EXPECT_EQ(run({"plot", "--help"}).code, 0);
}

TEST(Cli, BadUsageAndBadInputExitTwo) {
  EXPECT_EQ(run({"run", kScene, "--no-such-option"}).code, 2);
  EXPECT_EQ(run({"run"}).code, 2) << "SCENE is required";
  EXPECT_EQ(run({"run", kScene, "--realtime", "--offline"}).code, 2);
  EXPECT_EQ(run({"run", kScene, "--duration", "-1"}).code, 2);
  const Result missing = run({"run", "scenes/tests/does_not_exist.yaml"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("does_not_exist.yaml"), std::string::npos) << missing.err;
  const Result bad_glove = run({"run", kScene, "--glove", "bogus"});
  EXPECT_EQ(bad_glove.code, 2);
  EXPECT_NE(bad_glove.err.find("unknown driver 'bogus'"), std::string::npos) << bad_glove.err;
  EXPECT_EQ(run({"run", kScene, "--glove", "serial:/dev/ttyUSB0@fast"}).code, 2);
  EXPECT_EQ(run({"run", kScene, "--device", "sim"}).code, 2) << "the scene has no devices";
  const Result no_duration = run({"run", kScene, "--offline", "--duration", "0"});
  EXPECT_EQ(no_duration.code, 2) << "an offline run needs an end";
  EXPECT_NE(no_duration.err.find("needs a duration"), std::string::npos) << no_duration.err;
  EXPECT_EQ(run({"plot", "scenes"}).code, 2) << "not a recording";
}

TEST(Cli, OptionValuesAreValidated) {
  for (const char* d : {"-1", "abc", "inf", "nan", "2e7"}) {
    EXPECT_EQ(run({"run", kScene, "--duration", d}).code, 2) << d;
  }
  for (const char* s : {"-1", "x", "18446744073709551616"}) {
    EXPECT_EQ(run({"run", kScene, "--duration", "0.01", "--seed", s}).code, 2) << s;
  }
  const Result seed = run({"run", kScene, "--duration", "0.01", "--seed", "-1"});
  EXPECT_NE(seed.err.find("--seed"), std::string::npos) << seed.err;  // said at the option, not later by a driver
  EXPECT_EQ(run({"run", kScene, "--duration", "0.01", "--seed", "9223372036854775807"}).code, 0);
  EXPECT_EQ(run({"compare", "scenes", "scenes", "--tol", "-1"}).code, 2);
  EXPECT_EQ(run({"compare", "scenes", "scenes", "--max-report", "-1"}).code, 2);
}

TEST(Cli, LogLevelSelectsTheLinesOnStderrAndKeepsStdoutClean) {
  const Result info = run({"check", kScene});
  const Result debug = run({"--log-level", "debug", "check", kScene});
  ASSERT_EQ(info.code, 0) << info.err;
  ASSERT_EQ(debug.code, 0) << debug.err;
  EXPECT_EQ(debug.out, info.out);  // the summary on stdout is the same
  EXPECT_EQ(info.err.find("[debug]"), std::string::npos) << info.err;
  EXPECT_NE(debug.err.find("hapticd [debug] version"), std::string::npos) << debug.err;
  EXPECT_EQ(run({"--log-level", "off", "check", kScene}).err, "");
  const Result bad = run({"--log-level", "verbose", "check", kScene});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--log-level"), std::string::npos) << bad.err;
  EXPECT_NE(run({"--help"}).out.find("--log-level"), std::string::npos);
}

TEST(Cli, OfflineRunPrintsASummaryAndRecordsEveryTick) {
  const fs::path dir = temp_dir("offline");
  const Result r = run({"run", kScene, "--record", (dir / "rec").string()}, "offline_run");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ticks         2000 (2.000 s scene time)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tick timing   mean"), std::string::npos) << r.out;
  for (const char* stage :
       {"calibrate", "fuse", "joint_heading", "hand", "proxies_and_force_law", "safety", "device"}) {
    EXPECT_NE(r.out.find("    " + std::string(stage) + " "), std::string::npos) << stage << "\n"
                                                                                << r.out;  // every stage listed
  }
  EXPECT_NE(r.out.find("built (act, engine/device)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("recording     " + (dir / "rec").string()), std::string::npos) << r.out;
  const auto log = hapticd::record::read_log(dir / "rec" / "ticks.bin");
  EXPECT_EQ(log.rows, 2000u);
  const auto manifest = nlohmann::json::parse(slurp(dir / "rec" / "manifest.json"));
  EXPECT_EQ(manifest["seed"], 3);
  EXPECT_EQ(manifest["status"], "completed");
  EXPECT_EQ(manifest["command_line"].size(), 5u);

  const Result p = run({"plot", (dir / "rec").string(), "--out", (dir / "png").string()}, "plot");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_TRUE(fs::exists(dir / "png" / "loop_timing.png"));
  EXPECT_TRUE(fs::exists(dir / "png" / "loop_timing_hist.png"));
}

TEST(Cli, TwoOfflineRunsGiveByteIdenticalRecordings) {
  const fs::path dir = temp_dir("determinism");
  for (const char* name : {"a", "b"})
    ASSERT_EQ(run({"run", kScene, "--seed", "11", "--record", (dir / name).string()}, name).code, 0);
  for (const char* f : {"ticks.bin", "ticks.csv", "scene.yaml", "resolved.json"}) {
    const std::string a = slurp(dir / "a" / f), b = slurp(dir / "b" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs";
  }
  const Result other = run({"run", kScene, "--seed", "12", "--record", (dir / "c").string()}, "c");
  ASSERT_EQ(other.code, 0);
  EXPECT_NE(slurp(dir / "a" / "resolved.json"), slurp(dir / "c" / "resolved.json")) << "the seed is recorded";
}

// A two-hand scene: each hand recorded (the second into its side's subdirectory), both deterministic;
// `calibrate --hand` names a hand the scene has.
TEST(Cli, HandFilterRecordsWhichFieldsWereCleanAndWhichJointsSingular) {
  // `filter: hand` on a layout with devices (engine/hand/joint_filter.h): three mask columns, the palm's
  // field always counted, and next to the devices no joint follows its orientation joints
  const fs::path dir = temp_dir("hand_filter");
  const Result r =
      run({"run", "scenes/tests/natural_2min_devices.yaml", "--duration", "2", "--record", (dir / "rec").string()},
          "hand_filter");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto log = hapticd::record::read_log(dir / "rec" / "ticks.bin");
  const std::vector<double> clean = log.column("mag_clean_mask"), singular = log.column("joint_singular_mask"),
                            followed = log.column("joint_followed_mask"), valid = log.column("hand_valid");
  ASSERT_EQ(clean.size(), 2000u);
  ASSERT_EQ(singular.size(), 2000u);
  ASSERT_EQ(followed.size(), 2000u);
  for (size_t k = 0; k < clean.size(); ++k) {
    if (valid[k] == 0.0) continue;
    EXPECT_EQ(static_cast<uint32_t>(clean[k]) & 1u, 1u) << "tick " << k << ": the palm's field";
    EXPECT_EQ(followed[k], 0.0) << "tick " << k;
    EXPECT_LT(singular[k], 2048.0) << "tick " << k << ": bits of the 11 sensors only";
  }
}

TEST(Cli, TwoHandSceneRecordsEachHandDeterministically) {
  const fs::path dir = temp_dir("two_hands");
  // c: both hands on the loop thread (--serial-hands); a and b: the second on the worker where two CPUs
  // are usable (the scene's clock is offline). The three recordings are the same bytes.
  for (const char* name : {"a", "b", "c"}) {
    std::vector<std::string> args = {"run",      "scenes/two_hands.yaml", "--duration", "1",
                                     "--record", (dir / name).string()};
    const bool serial = std::string(name) == "c";
    if (serial) args.emplace_back("--serial-hands");
    const Result r = run(args, name);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("left hand's recording " + (dir / name / "left").string() + ": 1000 rows, 0 dropped"),
              std::string::npos)
        << r.out;
    const bool on_worker = !serial && hapticd::loop::usable_cpus() >= 2;
    EXPECT_EQ(r.out.find("proxies on a worker thread") != std::string::npos, on_worker) << name << "\n" << r.out;
  }
  for (const char* f : {"ticks.bin", "truth.bin", "glove.raw", "resolved.json"}) {
    for (const char* hand : {"", "left"}) {
      const std::string a = slurp(dir / "a" / hand / f);
      EXPECT_FALSE(a.empty()) << hand << "/" << f;
      for (const char* other : {"b", "c"})
        EXPECT_TRUE(a == slurp(dir / other / hand / f)) << other << "/" << hand << "/" << f << " differs";
    }
  }
  EXPECT_EQ(hapticd::record::read_log(dir / "a" / "left" / "ticks.bin").rows, 1000u);
  const auto right = nlohmann::json::parse(slurp(dir / "a" / "resolved.json"));
  const auto left = nlohmann::json::parse(slurp(dir / "a" / "left" / "resolved.json"));
  EXPECT_EQ(right["hand"]["side"], "right");
  EXPECT_EQ(left["hand"]["side"], "left");
  EXPECT_NE(slurp(dir / "a" / "glove.raw"), slurp(dir / "a" / "left" / "glove.raw"));  // two gloves

  // (the left hand's whole calibration session: CalibrateCli.HandPicksOneHandOfATwoHandScene)
  const Result none = run({"calibrate", kScene, "--hand", "left", "--out", (dir / "x.json").string()}, "no_left");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("the scene has no left hand"), std::string::npos) << none.err;
}

// SIGINT and SIGTERM stop a real-time run cleanly: exit 0, summary, a complete recording.
void stop_with(int sig, const char* name) {
  const fs::path dir = temp_dir(std::string("signal_") + name);
  const fs::path rec = dir / "rec";
  const Proc p = spawn({"run", kScene, "--realtime", "--duration", "60", "--record", rec.string()}, dir);
  // wait for the run to start (the provisional manifest), then let it tick a little
  for (int i = 0; i < 500 && !fs::exists(rec / "ticks.bin"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(kill(p.pid, sig), 0);
  const int code = wait_for(p, 20.0);
  const std::string out = slurp(p.out);
  EXPECT_EQ(code, 0) << out << slurp(p.err);
  EXPECT_NE(out.find(std::string("stopped       by ") + name), std::string::npos) << out;
  const auto manifest = nlohmann::json::parse(slurp(rec / "manifest.json"));
  EXPECT_EQ(manifest["status"], "stopped by signal");
  EXPECT_EQ(manifest["signal"], sig);
  const std::uint64_t ticks = manifest["ticks"];
  EXPECT_GT(ticks, 100u);
  EXPECT_LT(ticks, 60000u);
  EXPECT_EQ(manifest["rows_dropped"], 0);
  EXPECT_EQ(hapticd::record::read_log(rec / "ticks.bin").rows, ticks) << "every tick run is on disk";
  EXPECT_EQ(hapticd::record::read_log(rec / "timing.bin").rows, ticks);
  const std::string csv = slurp(rec / "ticks.csv");
  EXPECT_EQ(static_cast<std::uint64_t>(std::count(csv.begin(), csv.end(), '\n')), ticks + 1);
}

TEST(Cli, SigintStopsARealtimeRunCleanly) { stop_with(SIGINT, "SIGINT"); }
TEST(Cli, SigtermStopsARealtimeRunCleanly) { stop_with(SIGTERM, "SIGTERM"); }

}  // namespace

namespace {

// The tracking benchmark end to end on one experiment: the calibration steps ran (link lengths fitted,
// the gyroscopes' scale error cut), and the paper's floor holds for Exp. 1 with both filters.
TEST(Cli, BenchTrackingCalibratesAndMeetsThePapersExp1Floor) {
  const Result r = run({"bench", "tracking", "--experiment", "exp1_fixed", "--filter", "gn-cf", "--filter", "robust"},
                       "bench_tracking");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    ++n;
    EXPECT_EQ(j["experiment"], "exp1_fixed");
    EXPECT_TRUE(j["link_fit"]["ok"].get<bool>()) << line;
    EXPECT_TRUE(j["gyro_scale"].get<bool>());
    const double before = j["gyro_T_error_pct"]["before"], after = j["gyro_T_error_pct"]["after"];
    EXPECT_GT(before, 0.5);  // the simulated chips are off by about 1 %
    EXPECT_LT(after, 0.5 * before) << line;
    EXPECT_LT(j["joint_max_dev_deg"].get<double>(), 2.5) << line;  // the paper's Exp. 1 figure
  }
  EXPECT_EQ(n, 2);
}

// A glove at the firmware's default ranges (±4 g, ±2000 °/s: 8x fewer counts per °/s) is decoded with
// them and still meets Exp. 1's floor; the line says which ranges ran.
TEST(Cli, BenchTrackingAtTheFirmwaresRanges) {
  const Result r = run({"bench", "tracking", "--experiment", "exp1_fixed", "--filter", "robust", "--layout",
                        "prototype-6", "--ranges", "firmware"},
                       "bench_tracking_ranges");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(j["acc_range_g"].get<double>(), 4.0);
  EXPECT_EQ(j["gyro_range_dps"].get<double>(), 2000.0);
  EXPECT_LT(j["joint_max_dev_deg"].get<double>(), 2.5) << r.out;
  EXPECT_EQ(run({"bench", "tracking", "--ranges", "fast"}, "bench_tracking_bad_ranges").code, 2);
}

}  // namespace
