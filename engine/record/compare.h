// A run's recording against a golden one (`hapticd compare`): the golden's columns (optionally only those
// matching patterns) looked up by name in the run, each compared tick by tick over the ticks both have,
// within a tolerance chosen by the column's unit (N: force, us/µs: servo pulse, anything else: other).
// NaN equals NaN; NaN against a number differs by infinity.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/record/log_file.h"

namespace hapticd::record {

struct CompareTolerances {
  double force_N = 1e-3;  // columns with unit "N"
  double servo_us = 1.0;  // columns with unit "us" or "µs"
  double other = 1e-6;    // every other column (absolute)
};

// Tolerance for a column of this unit.
double tolerance_for_unit(const std::string& unit, const CompareTolerances& tol);

// A column that differs beyond its tolerance on at least one tick.
struct ColumnDiff {
  std::string name, unit;
  double tol = 0.0;
  uint64_t first_row = 0;                      // first tick over the tolerance
  double first_t_s = 0.0;                      // its time in the run
  double run_value = 0.0, golden_value = 0.0;  // the values at first_row
  double max_diff = 0.0;                       // largest |run − golden| (infinity for NaN against a number)
  uint64_t max_row = 0;
  double max_t_s = 0.0;
  uint64_t rows_over = 0;  // ticks over the tolerance
};

struct Comparison {
  uint64_t run_rows = 0, golden_rows = 0;
  uint64_t rows_compared = 0;        // min of the two
  int columns_compared = 0;          // golden columns selected and found in the run
  std::vector<std::string> missing;  // golden columns selected but absent from the run
  std::vector<ColumnDiff> diffs;     // by first differing tick, then name
  bool differ() const { return run_rows != golden_rows || !missing.empty() || !diffs.empty(); }
};

// only: column names or glob patterns ('*'); empty = every column of the golden.
Comparison compare_logs(const Log& run, const Log& golden, const CompareTolerances& tol,
                        const std::vector<std::string>& only = {});

// The ticks.bin of a recording given as its run directory or the file itself; InputError when absent.
std::filesystem::path recording_ticks_path(const std::string& run_dir_or_file);

// Time of a row: the log's t_s column, or row / rate_hz when it has none (row itself without a rate).
double row_time_s(const Log& log, uint64_t row);

}  // namespace hapticd::record
