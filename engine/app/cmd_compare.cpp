// hapticd compare RUN GOLDEN: a run's recording against a golden one, column by column, within
// tolerances by unit (N: --tol-force, us: --tol-servo, anything else: --tol). Says where they differ
// (first tick, time, column, both values) and how much at most; exit 1 when they differ.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/record/log_file.h"
#include "engine/record/plots.h"

namespace hapticd {

namespace {

struct Options {
  std::string run, golden;
  double tol_force_N = 1e-3;
  double tol_servo_us = 1.0;
  double tol_other = 1e-6;
  std::vector<std::string> only;  // column patterns; empty = every column in the golden
  int max_report = 20;
};

std::filesystem::path ticks_path(const std::string& p) {
  std::filesystem::path path(p);
  if (std::filesystem::is_directory(path)) path /= "ticks.bin";
  if (!std::filesystem::exists(path)) throw InputError(p + ": no such recording (a run directory or a ticks.bin)");
  return path;
}

struct ColumnDiff {
  std::string name, unit;
  double tol = 0;
  uint64_t first_row = 0;
  double run_value = 0, golden_value = 0;
  double max_diff = 0;
  uint64_t max_row = 0;
  uint64_t rows_over = 0;
};

int run_compare(const Options& o) {
  const record::Log run = record::read_log(ticks_path(o.run));
  const record::Log gold = record::read_log(ticks_path(o.golden));
  const int t_run = run.column_index("t_s");
  auto time_of = [&](uint64_t row) {
    return t_run >= 0 ? run.values[row * run.header.columns.size() + static_cast<size_t>(t_run)]
                      : static_cast<double>(row) / (run.header.rate_hz > 0 ? run.header.rate_hz : 1.0);
  };
  bool differ = false;
  int compared = 0;
  std::vector<std::string> missing;
  std::vector<ColumnDiff> diffs;
  const uint64_t rows = std::min(run.rows, gold.rows);
  const size_t wr = run.header.columns.size(), wg = gold.header.columns.size();
  for (size_t gc = 0; gc < wg; ++gc) {
    const record::LogColumn& col = gold.header.columns[gc];
    if (!o.only.empty()) {
      bool want = false;
      for (const auto& pat : o.only) want = want || record::glob_match(pat, col.name);
      if (!want) continue;
    }
    const int rc = run.column_index(col.name);
    if (rc < 0) {
      missing.push_back(col.name);
      continue;
    }
    ++compared;
    ColumnDiff d;
    d.name = col.name;
    d.unit = col.unit;
    d.tol = col.unit == "N" ? o.tol_force_N : (col.unit == "us" || col.unit == "µs") ? o.tol_servo_us : o.tol_other;
    for (uint64_t r = 0; r < rows; ++r) {
      const double a = run.values[r * wr + static_cast<size_t>(rc)];
      const double b = gold.values[r * wg + gc];
      const bool both_nan = std::isnan(a) && std::isnan(b);
      const double diff = both_nan ? 0.0 : std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::infinity() : std::abs(a - b);
      if (diff > d.max_diff) {
        d.max_diff = diff;
        d.max_row = r;
      }
      if (diff > d.tol) {
        if (d.rows_over == 0) {
          d.first_row = r;
          d.run_value = a;
          d.golden_value = b;
        }
        ++d.rows_over;
      }
    }
    if (d.rows_over > 0) diffs.push_back(d);
  }
  if (run.rows != gold.rows) {
    differ = true;
    std::printf("rows differ: run has %llu ticks, golden %llu (compared the first %llu)\n",
                static_cast<unsigned long long>(run.rows), static_cast<unsigned long long>(gold.rows),
                static_cast<unsigned long long>(rows));
  }
  for (const auto& m : missing) {
    differ = true;
    std::printf("column %s: in the golden recording, not in the run\n", m.c_str());
  }
  std::sort(diffs.begin(), diffs.end(), [](const ColumnDiff& a, const ColumnDiff& b) {
    return a.first_row != b.first_row ? a.first_row < b.first_row : a.name < b.name;
  });
  int shown = 0;
  for (const auto& d : diffs) {
    differ = true;
    if (shown++ >= o.max_report) continue;
    std::printf("column %s: differs from tick %llu (t = %.6f s): run %.9g, golden %.9g (tolerance %g %s); "
                "%llu ticks over; max |diff| %.9g %s at tick %llu (t = %.6f s)\n",
                d.name.c_str(), static_cast<unsigned long long>(d.first_row), time_of(d.first_row), d.run_value,
                d.golden_value, d.tol, d.unit.c_str(), static_cast<unsigned long long>(d.rows_over), d.max_diff,
                d.unit.c_str(), static_cast<unsigned long long>(d.max_row), time_of(d.max_row));
  }
  if (shown > o.max_report) std::printf("... and %d more columns\n", shown - o.max_report);
  if (compared == 0) throw InputError("no column of the golden recording matches the selection");
  std::printf("%s: %d columns, %llu ticks compared; %zu columns differ beyond tolerance (force %g N, servo %g us, other %g)\n",
              differ ? "DIFFER" : "SAME", compared, static_cast<unsigned long long>(rows), diffs.size(), o.tol_force_N,
              o.tol_servo_us, o.tol_other);
  return differ ? kExitRuntimeFailure : kExitOk;
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Compare a run's recording with a golden recording within tolerances (exit 1 when they differ)");
  cmd->add_option("run", opts->run, "run directory (or its ticks.bin)")->required();
  cmd->add_option("golden", opts->golden, "golden run directory (or its ticks.bin)")->required();
  cmd->add_option("--tol-force", opts->tol_force_N, "tolerance on force columns (unit N), N")->capture_default_str();
  cmd->add_option("--tol-servo", opts->tol_servo_us, "tolerance on servo pulse columns (unit us), µs")->capture_default_str();
  cmd->add_option("--tol", opts->tol_other, "absolute tolerance on every other column")->capture_default_str();
  cmd->add_option("--columns", opts->only, "only these columns (names or patterns with *, e.g. 'f_F_*')");
  cmd->add_option("--max-report", opts->max_report, "columns listed at most")->capture_default_str();
  cmd->callback([opts] { hapticd::app::run_subcommand("compare", [&] { return run_compare(*opts); }); });
}

}  // namespace hapticd
