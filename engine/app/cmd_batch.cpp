// hapticd batch SCENE... --out DIR: many offline runs (scenes × seeds) side by side, --jobs at a time.
// Each run is this same binary as a child process, `hapticd run SCENE --offline --seed S --record
// DIR/<scene>-seed<S>` (its output in DIR/<scene>-seed<S>.log), so a run that crashes or is refused takes
// nothing else down and every recording is exactly what `hapticd run` writes. At the end one table (stdout
// and DIR/batch.csv) from each run's manifest.json: status, ticks, wall time, × real time, tick timing.
// A progress bar goes to stderr when it is a terminal. Exit: 0 when every run exited 0, else the worst
// code of a run (2 a refused input, 1 a failure).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/app/cli_numbers.h"
#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/loop/runner.h"
#include "engine/record/recorder.h"

extern char** environ;

namespace hapticd {

namespace {

namespace fs = std::filesystem;

struct Options {
  std::vector<std::string> scenes;
  std::string out;
  int seeds = 1;
  std::int64_t seed = 1;
  double duration_s = -1.0;  // < 0: each scene's own
  int jobs = 0;              // 0: one per CPU
};

struct Job {
  std::string scene, name;  // scene path; "<stem>-seed<S>"
  std::int64_t seed = 0;
  pid_t pid = -1;
  int exit_code = -1;  // -1: not finished
  std::string signal;  // set when the child was killed by a signal
};

// The run's row of the table, from its manifest.json (fields missing when the run never started).
struct Row {
  std::string status = "not started";
  double ticks = 0, sim_s = 0, wall_s = 0, mean_us = 0, p99_us = 0;
  std::string note;
};

Row read_row(const fs::path& dir, const fs::path& log, const Job& j) {
  Row r;
  std::ifstream in(dir / "manifest.json");
  if (in) {
    try {
      const nlohmann::json m = nlohmann::json::parse(in);
      r.status = m.value("status", "unknown");
      r.ticks = m.value("ticks", 0.0);
      r.sim_s = m.value("sim_time_s", 0.0);
      r.wall_s = m.value("wall_time_s", 0.0);
      if (m.contains("timing_us") && m["timing_us"].contains("tick_duration")) {
        r.mean_us = m["timing_us"]["tick_duration"].value("mean", 0.0);
        r.p99_us = m["timing_us"]["tick_duration"].value("p99", 0.0);
      }
    } catch (const nlohmann::json::exception&) {
      r.status = "manifest unreadable";
    }
  }
  if (j.exit_code != 0) {
    // the run's own reason: its first error line ("FILE:LINE:COL: error: ..." or "hapticd run: ..."),
    // else its last line
    std::ifstream l(log);
    std::string line, last;
    while (std::getline(l, line)) {
      if (line.find(": error:") != std::string::npos || line.rfind("hapticd", 0) == 0) {
        r.note = line;
        break;
      }
      if (!line.empty()) last = line;
    }
    if (r.note.empty()) r.note = last;
    if (!j.signal.empty()) r.note = "killed by " + j.signal;
    if (r.note.empty()) r.note = "exit " + std::to_string(j.exit_code) + " (see the log)";
  }
  return r;
}

pid_t spawn_run(const std::string& self, const Options& o, const Job& j, const fs::path& dir, const fs::path& log,
                bool serial_hands) {
  std::vector<std::string> args = {self,       "run",       j.scene, "--offline", "--seed", std::to_string(j.seed),
                                   "--record", dir.string()};
  if (serial_hands) args.emplace_back("--serial-hands");
  if (o.duration_s >= 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", o.duration_s);
    args.push_back("--duration");
    args.push_back(buf);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, self.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + self + ": " + std::strerror(rc));
  return pid;
}

void show_progress(int done, int running, int total) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::fprintf(stderr, "\r[%s%s] %d/%d runs done, %d running ", std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(kWidth - filled), '.').c_str(), done, total, running);
  std::fflush(stderr);
}

int run_batch(const Options& o) {
  for (const std::string& s : o.scenes) {
    std::error_code ec;
    if (!fs::is_regular_file(s, ec)) throw InputError("scene '" + s + "': not a readable file");
  }
  std::vector<Job> jobs;
  for (const std::string& s : o.scenes) {
    for (int k = 0; k < o.seeds; ++k) {
      Job j;
      j.scene = s;
      j.seed = o.seed + k;
      j.name = fs::path(s).stem().string() + "-seed" + std::to_string(j.seed);
      jobs.push_back(j);
    }
  }
  // two scenes with one stem would write one directory: refuse
  for (size_t a = 0; a < jobs.size(); ++a)
    for (size_t b = a + 1; b < jobs.size(); ++b)
      if (jobs[a].name == jobs[b].name)
        throw InputError("scenes '" + jobs[a].scene + "' and '" + jobs[b].scene +
                         "' share a file name: their runs would both go to " +
                         (fs::path(o.out) / jobs[a].name).string());

  record::prepare_record_dir(o.out, "--out");
  fs::create_directories(o.out);
  std::error_code ec;
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw std::runtime_error("cannot find this program's path (/proc/self/exe): " + ec.message());

  const int parallel = o.jobs > 0 ? o.jobs : loop::usable_cpus();
  // runs side by side already fill the CPUs: a two-hand run's spinning worker thread would only take a
  // core from another run
  const bool serial_hands = parallel > 1 && jobs.size() > 1;
  const bool tty = isatty(STDERR_FILENO) == 1;
  const auto t0 = std::chrono::steady_clock::now();
  size_t next = 0;
  int running = 0, done = 0;
  const int total = static_cast<int>(jobs.size());
  while (done < total) {
    while (running < parallel && next < jobs.size()) {
      Job& j = jobs[next++];
      const fs::path dir = fs::path(o.out) / j.name;
      j.pid = spawn_run(self, o, j, dir, fs::path(o.out) / (j.name + ".log"), serial_hands);
      ++running;
    }
    if (tty) show_progress(done, running, total);
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    for (Job& j : jobs) {
      if (j.pid != pid) continue;
      if (WIFEXITED(status)) {
        j.exit_code = WEXITSTATUS(status);
      } else {
        j.exit_code = kExitRuntimeFailure;
        j.signal = WIFSIGNALED(status) ? std::string("signal ") + std::to_string(WTERMSIG(status)) : "an unknown cause";
      }
      --running;
      ++done;
    }
  }
  if (tty) std::fprintf(stderr, "\r%70s\r", "");
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::ofstream csv(fs::path(o.out) / "batch.csv");
  csv << "scene,seed,exit,status,ticks,sim_time_s,wall_time_s,x_real_time,tick_mean_us,tick_p99_us,recording,note\n";
  std::printf("%-24s %6s %4s %-16s %9s %9s %8s %9s %9s  %s\n", "run", "seed", "exit", "status", "ticks", "wall_s",
              "x_real", "mean_us", "p99_us", "note");
  int worst = kExitOk;
  double wall_sum = 0, sim_sum = 0;
  for (const Job& j : jobs) {
    const fs::path dir = fs::path(o.out) / j.name;
    const Row r = read_row(dir, fs::path(o.out) / (j.name + ".log"), j);
    const double x = r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0;
    wall_sum += r.wall_s;
    sim_sum += r.sim_s;
    std::printf("%-24s %6lld %4d %-16s %9.0f %9.3f %8.1f %9.2f %9.2f  %s\n", j.name.c_str(),
                static_cast<long long>(j.seed), j.exit_code, r.status.c_str(), r.ticks, r.wall_s, x, r.mean_us,
                r.p99_us, r.note.c_str());
    std::string note = r.note;
    std::replace(note.begin(), note.end(), '"', '\'');
    csv << j.scene << ',' << j.seed << ',' << j.exit_code << ',' << r.status << ',' << r.ticks << ',' << r.sim_s << ','
        << r.wall_s << ',' << x << ',' << r.mean_us << ',' << r.p99_us << ',' << dir.string() << ",\"" << note
        << "\"\n";
    if (j.exit_code == kExitBadInput) {
      worst = kExitBadInput;
    } else if (j.exit_code != kExitOk && worst == kExitOk) {
      worst = kExitRuntimeFailure;
    }
  }
  std::printf(
      "%d runs, %d at a time: %.3f s of scene time in %.3f s elapsed (%.1fx real time; the runs' own wall "
      "times add up to %.3f s); table in %s\n",
      total, parallel, sim_sum, elapsed_s, elapsed_s > 0 ? sim_sum / elapsed_s : 0.0, wall_sum,
      (fs::path(o.out) / "batch.csv").c_str());
  return worst;
}

}  // namespace

void add_batch_command(CLI::App& app) {
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Offline runs of scenes × seeds in parallel (child processes), one summary table (exit: the worst run's)");
  cmd->add_option("scenes", opts->scenes, "scene files")->required();
  cmd->add_option("--out", opts->out, "directory for every run's recording, its log and batch.csv")->required();
  cmd->add_option("--seeds", opts->seeds, "runs per scene, seeds --seed, --seed+1, ...")
      ->check(app::integer_in(1, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "first seed")
      ->check(app::integer_in(0, std::numeric_limits<std::int64_t>::max() - 100000))
      ->capture_default_str();
  cmd->add_option("--duration", opts->duration_s, "scene time per run, s (default: each scene's)")
      ->check(app::number_in(0.0, 1e7));
  cmd->add_option("--jobs", opts->jobs, "runs at a time (default: one per CPU)")->check(app::integer_in(1, 1024));
  cmd->callback([opts] { hapticd::app::run_subcommand("batch", [&] { return run_batch(*opts); }); });
}

}  // namespace hapticd
