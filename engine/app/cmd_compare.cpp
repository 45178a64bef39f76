// hapticd compare RUN GOLDEN: a run's recording against a golden one, column by column, within
// tolerances by unit (N: --tol-force, us: --tol-servo, anything else: --tol). Says where they differ
// (first tick, time, column, both values) and how much at most; exit 1 when they differ. The comparison
// is record::compare_logs (engine/record/compare.h); this file parses the command and prints.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/app/cli_numbers.h"
#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/record/compare.h"
#include "engine/record/log_file.h"

namespace hapticd {

namespace {

struct Options {
  std::string run, golden;
  record::CompareTolerances tol;
  std::vector<std::string> only;  // column patterns; empty = every column in the golden
  int max_report = 20;
};

using ull = unsigned long long;

int run_compare(const Options& o) {
  const record::Log run = record::read_log(record::recording_ticks_path(o.run));
  const record::Log gold = record::read_log(record::recording_ticks_path(o.golden));
  const record::Comparison c = record::compare_logs(run, gold, o.tol, o.only);
  if (c.run_rows != c.golden_rows) {
    std::printf("rows differ: run has %llu ticks, golden %llu (compared the first %llu)\n",
                static_cast<ull>(c.run_rows), static_cast<ull>(c.golden_rows), static_cast<ull>(c.rows_compared));
  }
  for (const auto& m : c.missing) std::printf("column %s: in the golden recording, not in the run\n", m.c_str());
  int shown = 0;
  for (const auto& d : c.diffs) {
    if (shown++ >= o.max_report) continue;
    std::printf(
        "column %s: differs from tick %llu (t = %.6f s): run %.9g, golden %.9g (tolerance %g %s); "
        "%llu ticks over; max |diff| %.9g %s at tick %llu (t = %.6f s)\n",
        d.name.c_str(), static_cast<ull>(d.first_row), d.first_t_s, d.run_value, d.golden_value, d.tol, d.unit.c_str(),
        static_cast<ull>(d.rows_over), d.max_diff, d.unit.c_str(), static_cast<ull>(d.max_row), d.max_t_s);
  }
  if (shown > o.max_report) std::printf("... and %d more columns\n", shown - o.max_report);
  if (c.columns_compared == 0) throw InputError("no column of the golden recording matches the selection");
  std::printf(
      "%s: %d columns, %llu ticks compared; %zu columns differ beyond tolerance (force %g N, servo %g us, "
      "other %g)\n",
      c.differ() ? "DIFFER" : "SAME", c.columns_compared, static_cast<ull>(c.rows_compared), c.diffs.size(),
      o.tol.force_N, o.tol.servo_us, o.tol.other);
  return c.differ() ? kExitRuntimeFailure : kExitOk;
}

}  // namespace

void add_compare_command(CLI::App& app) {
  const CLI::Validator kNonNegative = app::number_in(0.0, std::numeric_limits<double>::infinity());
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Compare a run's recording with a golden recording within tolerances (exit 1 when they differ)");
  cmd->add_option("run", opts->run, "run directory (or its ticks.bin)")->required();
  cmd->add_option("golden", opts->golden, "golden run directory (or its ticks.bin)")->required();
  cmd->add_option("--tol-force", opts->tol.force_N, "tolerance on force columns (unit N), N")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_option("--tol-servo", opts->tol.servo_us, "tolerance on servo pulse columns (unit us), µs")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_option("--tol", opts->tol.other, "absolute tolerance on every other column")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_option("--columns", opts->only, "only these columns (names or patterns with *, e.g. 'f_F_*')");
  cmd->add_option("--max-report", opts->max_report, "columns listed at most")
      ->check(app::integer_in(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->callback([opts] { hapticd::app::run_subcommand("compare", [&] { return run_compare(*opts); }); });
}

}  // namespace hapticd
