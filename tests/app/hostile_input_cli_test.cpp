// Hostile input on the command line (issue 15): every case exits 2 (bad input) with a message naming what
// and where, never an abort, a hang or a library's raw text; `check` on a 50 MB hostile scene stays within
// 10x the file's size in memory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/files.h"
#include "tests/support/hapticd_exe.h"

namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::Not;

struct Result {
  int exit_code = -1;    // -1: timed out (killed), 128+N: killed by signal N
  std::string output;    // stdout and stderr
  long max_rss_kib = 0;  // peak resident set size of the process
};

// Runs hapticd with `args` (no shell), stdout and stderr into one file, killed after timeout_s.
Result run(const std::vector<std::string>& args, double timeout_s = 60.0) {
  static int n = 0;
  const fs::path out = hapticd::test::fresh_temp_dir("hostile_out") / ("out" + std::to_string(n++) + ".txt");
  std::vector<std::string> all{hapticd::test::hapticd_exe()};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Result r;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  struct rusage ru {};
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &ru);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() > until) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &ru);
      r.output = hapticd::test::slurp(out);
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.output = hapticd::test::slurp(out);
  r.max_rss_kib = ru.ru_maxrss;
  return r;
}

// No library text: what the user sees is ours.
void expect_no_raw_text(const Result& r) {
  EXPECT_THAT(r.output, Not(HasSubstr("std::bad_alloc")));
  EXPECT_THAT(r.output, Not(HasSubstr("filesystem error")));
  EXPECT_THAT(r.output, Not(HasSubstr("basic_")));
  EXPECT_THAT(r.output, Not(HasSubstr("terminate called")));
}

fs::path temp(const std::string& name) { return hapticd::test::fresh_temp_dir("hostile_" + name); }

// ---- row 1: check /dev/zero, a directory
TEST(HostileInput, SceneFileThatIsNotARegularFile) {
  Result r = run({"check", "/dev/zero"}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("/dev/zero: error: scene file is a character device, not a regular file"));
  expect_no_raw_text(r);
  r = run({"check", temp("dir").string()}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scene file is a directory, not a regular file"));
  r = run({"run", "/dev/zero", "--offline", "--duration", "1"}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scene file is a character device"));
}

// ---- rows 8-9: 50 MB scenes with 500k entities / 2M errors: refused by the limits, memory <= 10x the file
void write_big_scene(const fs::path& p, bool with_errors) {
  std::ofstream f(p);
  f << "format: hapticd-scene/1\nentities:\n";
  std::size_t size = 0;
  for (int i = 0; size < 50'000'000; ++i) {
    const std::string line =
        with_errors ? "  - {name: e" + std::to_string(i) +
                          ", colider: 1, collider: {type: sphere, radius: big}, rigid_body: {type: dynamik}}\n"
                    : "  - {name: e" + std::to_string(i) + ", collider: {type: sphere, radius: 0.01}}\n";
    f << line;
    size += line.size();
  }
}

TEST(HostileInput, FiftyMegabyteScenesAreRefusedWithinTenTimesTheirSize) {
  const fs::path dir = temp("big");
  for (const bool with_errors : {false, true}) {
    const fs::path p = dir / (with_errors ? "errors.yaml" : "entities.yaml");
    write_big_scene(p, with_errors);
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = run({"check", p.string()}, 60);
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 2000);
    EXPECT_THAT(r.output, HasSubstr("error: key 'entities': entity 10001 is over the limit of 10000 entities"));
    const double file_kib = static_cast<double>(fs::file_size(p)) / 1024.0;
    EXPECT_LE(static_cast<double>(r.max_rss_kib), 10.0 * file_kib) << "peak RSS " << r.max_rss_kib << " KiB";
    EXPECT_LT(elapsed_s, 30.0);
    fs::remove(p);
  }
}

// ---- rows 20-21 and every number option: one strict parser, the range in the message
TEST(HostileInput, NumbersOnTheCommandLineAreCheckedAgainstTheirRange) {
  const std::string seed_range = "--seed: expected an integer in [0, 9223372036854775807]";
  for (const char* bad : {"-1", "18446744073709551616", "9223372036854775808", "0x10", "010", "1.5", "", "7s"}) {
    const Result r = run({"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "0.01", "--seed", bad}, 20);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(seed_range)) << bad;
  }
  // the range's ends are accepted by the option (a simulated glove then keeps its own seed range)
  EXPECT_EQ(run({"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "0.01", "--seed", "0"}).exit_code, 0);
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "nan"},
       "--duration: expected a number in [0, 1e+07] (s), got 'nan'"},
      {{"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "1e400"}, "--duration: expected a number"},
      {{"run", "scenes/tests/minimal.yaml", "--dds-domain", "0x10"}, "--dds-domain: expected an integer in [0, 232]"},
      {{"bench", "tracking", "--seed", "-1"}, seed_range},
      {{"bench", "tracking", "--seeds", "1001"}, "--seeds: expected an integer in [1, 1000]"},
      {{"bench", "tracking", "--length-error", "inf"}, "--length-error: expected a number in [0, 1]"},
      {{"bench", "render", "--ticks", "-5"}, "--ticks: expected an integer in [1, 2147483647]"},
      {{"bench", "render", "--warmup", "3000000000"}, "--warmup: expected an integer in [0, 2147483647]"},
      {{"compare", "a", "b", "--tol-force", "nan"}, "--tol-force: expected a number >= 0, got 'nan'"},
      {{"compare", "a", "b", "--max-report", "-1"}, "--max-report: expected an integer in [0, 2147483647]"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args, 20);
    EXPECT_EQ(r.exit_code, 2) << c.args[0] << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message));
  }
}

// ---- row 22: --glove none needs a script
TEST(HostileInput, GloveNoneWithoutAScriptIsRefused) {
  Result r = run({"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "0.01", "--glove", "none"}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--glove none: scenes/tests/minimal.yaml has no 'script:' section"));
  r = run({"run", "scenes/press_slide.yaml", "--offline", "--duration", "0.01", "--glove", "none"}, 60);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// ---- rows 14-15: --glove replay: of a device, a directory, a corrupted log
TEST(HostileInput, ReplayOfSomethingThatIsNotAGloveLog) {
  const fs::path dir = temp("replay");
  Result r =
      run({"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "0.01", "--glove", "replay:/dev/zero"}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("/dev/zero: glove log is a character device, not a regular file"));
  expect_no_raw_text(r);
  r = run({"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "0.01", "--glove", "replay:" + dir.string()},
          20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(dir.string() + ": glove log is a directory, not a regular file"));
  expect_no_raw_text(r);
  // a header whose length field claims 4 GiB: refused, nothing that size allocated
  std::string header = std::string("HGLOVERW") + std::string("\x01\x00\x00\x00\xff\xff\xff\xff", 8);
  header.resize(96, '\0');
  std::ofstream(dir / "huge_header.raw", std::ios::binary) << header;
  r = run({"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "0.01", "--glove",
           "replay:" + (dir / "huge_header.raw").string()},
          20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bad glove log header size (4294967295 bytes)"));
  EXPECT_LT(r.max_rss_kib, 200 * 1024);
  r = run({"export", "/dev/zero", "--glove-csv", (dir / "out.csv").string()}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_no_raw_text(r);
}

// ---- --record to a file, /proc, /sys: refused before the run, naming the path
TEST(HostileInput, RecordingIntoABadPlace) {
  const fs::path dir = temp("record");
  std::ofstream(dir / "a_file") << "x";
  struct Case {
    std::string path, message;
  };
  const std::vector<Case> cases = {
      {(dir / "a_file").string(), "--record " + (dir / "a_file").string() + ": exists and is not a directory"},
      {(dir / "a_file" / "sub").string(), (dir / "a_file").string() + " is not a directory"},
      {"/proc/hapticd_run", "--record /proc/hapticd_run: is on /proc (procfs), a kernel pseudo-filesystem"},
      {"/sys/hapticd_run", "--record /sys/hapticd_run: is on /sys (sysfs), a kernel pseudo-filesystem"},
  };
  for (const Case& c : cases) {
    const Result r =
        run({"run", "scenes/tests/minimal.yaml", "--offline", "--duration", "0.01", "--record", c.path}, 20);
    EXPECT_EQ(r.exit_code, 2) << c.path << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message));
    expect_no_raw_text(r);
  }
}

// ---- the readers behind plot and compare: a ticks.bin that is not a file
TEST(HostileInput, RecordedLogsThatAreNotFiles) {
  const fs::path dir = temp("plot");
  std::ofstream(dir / "manifest.json") << "{}";
  fs::create_directories(dir / "ticks.bin");
  Result r = run({"plot", dir.string()}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ticks.bin: recorded log is a directory, not a regular file"));
  r = run({"compare", "/dev/zero", "/dev/zero"}, 20);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("/dev/zero: recorded log is a character device"));
  expect_no_raw_text(r);
}

}  // namespace
