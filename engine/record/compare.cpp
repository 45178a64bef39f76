#include "engine/record/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/record/plots.h"

namespace hapticd::record {

double tolerance_for_unit(const std::string& unit, const CompareTolerances& tol) {
  if (unit == "N") return tol.force_N;
  if (unit == "us" || unit == "µs") return tol.servo_us;
  return tol.other;
}

std::filesystem::path recording_ticks_path(const std::string& run_dir_or_file) {
  std::filesystem::path path(run_dir_or_file);
  if (std::filesystem::is_directory(path)) path /= "ticks.bin";
  if (!std::filesystem::exists(path)) {
    throw InputError(run_dir_or_file + ": no such recording (a run directory or a ticks.bin)");
  }
  return path;
}

double row_time_s(const Log& log, uint64_t row) {
  const int t = log.column_index("t_s");
  if (t >= 0) return log.values[row * log.header.columns.size() + static_cast<size_t>(t)];
  return static_cast<double>(row) / (log.header.rate_hz > 0 ? log.header.rate_hz : 1.0);
}

Comparison compare_logs(const Log& run, const Log& golden, const CompareTolerances& tol,
                        const std::vector<std::string>& only) {
  Comparison c;
  c.run_rows = run.rows;
  c.golden_rows = golden.rows;
  c.rows_compared = std::min(run.rows, golden.rows);
  const size_t wr = run.header.columns.size(), wg = golden.header.columns.size();
  for (size_t gc = 0; gc < wg; ++gc) {
    const LogColumn& col = golden.header.columns[gc];
    if (!only.empty() &&
        std::none_of(only.begin(), only.end(), [&](const std::string& p) { return glob_match(p, col.name); })) {
      continue;
    }
    const int rc = run.column_index(col.name);
    if (rc < 0) {
      c.missing.push_back(col.name);
      continue;
    }
    ++c.columns_compared;
    ColumnDiff d;
    d.name = col.name;
    d.unit = col.unit;
    d.tol = tolerance_for_unit(col.unit, tol);
    for (uint64_t r = 0; r < c.rows_compared; ++r) {
      const double a = run.values[r * wr + static_cast<size_t>(rc)];
      const double b = golden.values[r * wg + gc];
      const bool both_nan = std::isnan(a) && std::isnan(b);
      const double diff = both_nan                         ? 0.0
                          : std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::infinity()
                                                           : std::abs(a - b);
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
    if (d.rows_over == 0) continue;
    d.first_t_s = row_time_s(run, d.first_row);
    d.max_t_s = row_time_s(run, d.max_row);
    c.diffs.push_back(d);
  }
  std::sort(c.diffs.begin(), c.diffs.end(), [](const ColumnDiff& a, const ColumnDiff& b) {
    return a.first_row != b.first_row ? a.first_row < b.first_row : a.name < b.name;
  });
  return c;
}

}  // namespace hapticd::record
