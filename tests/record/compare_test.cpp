// record::compare_logs: column matching by name and pattern, tolerances by unit, the first differing
// tick and the largest difference, NaN handling, row counts; on logs built in memory with known changes.
#include "engine/record/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <unistd.h>

#include "engine/core/error.h"

namespace hapticd::record {
namespace {

// rows of t_s (1 kHz), f_N (unit N), servo_us (unit us), q_rad (unit rad): f = 0.1·r, servo = 1500 + r, q = 0.01·r
Log make_log(uint64_t rows) {
  Log log;
  log.header.log = "ticks";
  log.header.rate_hz = 1000.0;
  log.header.columns = {{"t_s", "s", ""}, {"f_N", "N", ""}, {"servo_us", "us", ""}, {"q_rad", "rad", ""}};
  log.rows = rows;
  for (uint64_t r = 0; r < rows; ++r) {
    const double x = static_cast<double>(r);
    log.values.insert(log.values.end(), {x / 1000.0, 0.1 * x, 1500.0 + x, 0.01 * x});
  }
  return log;
}

double& at(Log& log, uint64_t row, const std::string& col) {
  return log.values[row * log.header.columns.size() + static_cast<size_t>(log.column_index(col))];
}

TEST(Compare, IdenticalLogsAreTheSame) {
  const Log a = make_log(100);
  const Comparison c = compare_logs(a, a, {});
  EXPECT_FALSE(c.differ());
  EXPECT_EQ(c.columns_compared, 4);
  EXPECT_EQ(c.rows_compared, 100u);
  EXPECT_TRUE(c.diffs.empty());
  EXPECT_TRUE(c.missing.empty());
}

TEST(Compare, ToleranceFollowsTheUnit) {
  const CompareTolerances tol{0.5, 2.0, 1e-3};
  EXPECT_EQ(tolerance_for_unit("N", tol), 0.5);
  EXPECT_EQ(tolerance_for_unit("us", tol), 2.0);
  EXPECT_EQ(tolerance_for_unit("µs", tol), 2.0);
  EXPECT_EQ(tolerance_for_unit("rad", tol), 1e-3);
  EXPECT_EQ(tolerance_for_unit("", tol), 1e-3);

  const Log gold = make_log(50);
  Log run = gold;
  at(run, 10, "f_N") += 0.4;       // within 0.5 N
  at(run, 11, "servo_us") += 1.5;  // within 2 us
  at(run, 12, "q_rad") += 2e-3;    // beyond 1e-3
  const Comparison c = compare_logs(run, gold, tol);
  ASSERT_EQ(c.diffs.size(), 1u);
  EXPECT_EQ(c.diffs[0].name, "q_rad");
  EXPECT_EQ(c.diffs[0].tol, 1e-3);
  EXPECT_TRUE(c.differ());
}

TEST(Compare, FirstDifferingTickMaximumAndCount) {
  const Log gold = make_log(200);
  Log run = gold;
  // force: over 1e-3 N from tick 120 on, largest (0.05 N) at tick 150
  for (uint64_t r = 120; r < 200; ++r) at(run, r, "f_N") += r == 150 ? 0.05 : 0.01;
  at(run, 30, "f_N") += 5e-4;  // within the tolerance: neither the first tick nor counted
  const Comparison c = compare_logs(run, gold, {});
  ASSERT_EQ(c.diffs.size(), 1u);
  const ColumnDiff& d = c.diffs[0];
  EXPECT_EQ(d.name, "f_N");
  EXPECT_EQ(d.unit, "N");
  EXPECT_EQ(d.first_row, 120u);
  EXPECT_DOUBLE_EQ(d.first_t_s, 0.120);
  EXPECT_DOUBLE_EQ(d.run_value, 0.1 * 120 + 0.01);
  EXPECT_DOUBLE_EQ(d.golden_value, 0.1 * 120);
  EXPECT_NEAR(d.max_diff, 0.05, 1e-12);
  EXPECT_EQ(d.max_row, 150u);
  EXPECT_DOUBLE_EQ(d.max_t_s, 0.150);
  EXPECT_EQ(d.rows_over, 80u);
}

TEST(Compare, DiffsAreOrderedByFirstTickThenName) {
  const Log gold = make_log(100);
  Log run = gold;
  at(run, 70, "f_N") += 1.0;
  at(run, 40, "servo_us") += 10.0;
  at(run, 40, "q_rad") += 1.0;
  const Comparison c = compare_logs(run, gold, {});
  ASSERT_EQ(c.diffs.size(), 3u);
  EXPECT_EQ(c.diffs[0].name, "q_rad");     // tick 40, "q" < "s"
  EXPECT_EQ(c.diffs[1].name, "servo_us");  // tick 40
  EXPECT_EQ(c.diffs[2].name, "f_N");       // tick 70
}

TEST(Compare, NanEqualsNanAndDiffersFromANumberByInfinity) {
  const Log gold0 = make_log(20);
  Log gold = gold0, run = gold0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  at(gold, 5, "q_rad") = nan;
  at(run, 5, "q_rad") = nan;     // same
  at(run, 9, "servo_us") = nan;  // differs
  const Comparison c = compare_logs(run, gold, {});
  ASSERT_EQ(c.diffs.size(), 1u);
  EXPECT_EQ(c.diffs[0].name, "servo_us");
  EXPECT_EQ(c.diffs[0].first_row, 9u);
  EXPECT_TRUE(std::isinf(c.diffs[0].max_diff));
}

TEST(Compare, ColumnsAreMatchedByNameAndSelectedByPattern) {
  const Log gold = make_log(10);
  Log run = make_log(10);
  // the run lacks servo_us; its columns in another order must not matter
  Log reordered;
  reordered.header = run.header;
  reordered.header.columns = {{"q_rad", "rad", ""}, {"t_s", "s", ""}, {"f_N", "N", ""}};
  reordered.rows = run.rows;
  for (uint64_t r = 0; r < run.rows; ++r) {
    reordered.values.insert(reordered.values.end(), {at(run, r, "q_rad"), at(run, r, "t_s"), at(run, r, "f_N")});
  }
  Comparison c = compare_logs(reordered, gold, {});
  EXPECT_EQ(c.columns_compared, 3);
  ASSERT_EQ(c.missing.size(), 1u);
  EXPECT_EQ(c.missing[0], "servo_us");
  EXPECT_TRUE(c.diffs.empty());
  EXPECT_TRUE(c.differ());  // a missing column is a difference

  c = compare_logs(reordered, gold, {}, {"f_*", "q_rad"});
  EXPECT_EQ(c.columns_compared, 2);
  EXPECT_TRUE(c.missing.empty());
  EXPECT_FALSE(c.differ());

  c = compare_logs(reordered, gold, {}, {"nothing_*"});
  EXPECT_EQ(c.columns_compared, 0);
}

TEST(Compare, RowCountsThatDifferAreADifferenceAndTheCommonTicksAreCompared) {
  const Log gold = make_log(100);
  Log run = make_log(60);
  at(run, 59, "f_N") += 1.0;
  const Comparison c = compare_logs(run, gold, {});
  EXPECT_EQ(c.run_rows, 60u);
  EXPECT_EQ(c.golden_rows, 100u);
  EXPECT_EQ(c.rows_compared, 60u);
  ASSERT_EQ(c.diffs.size(), 1u);
  EXPECT_EQ(c.diffs[0].first_row, 59u);
  EXPECT_TRUE(c.differ());
  EXPECT_TRUE(compare_logs(make_log(60), gold, {}).differ());
}

TEST(Compare, TimeFromTheRateWhenThereIsNoTimeColumn) {
  Log log;
  log.header.rate_hz = 500.0;
  log.header.columns = {{"x", "", ""}};
  log.rows = 3;
  log.values = {0, 1, 2};
  EXPECT_DOUBLE_EQ(row_time_s(log, 2), 0.004);
  log.header.rate_hz = 0.0;
  EXPECT_DOUBLE_EQ(row_time_s(log, 2), 2.0);
  EXPECT_DOUBLE_EQ(row_time_s(make_log(10), 7), 0.007);
}

TEST(Compare, ARecordingIsItsDirectoryOrItsTicksFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / ("hapticd_compare_path_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_THROW(recording_ticks_path(dir.string()), InputError);  // a directory without ticks.bin
  const Log log = make_log(5);
  {
    LogWriter w(dir / "ticks.bin", dir / "ticks.csv", log.header);
    for (uint64_t r = 0; r < log.rows; ++r) w.write_row(&log.values[r * log.header.columns.size()]);
    w.close();
  }
  EXPECT_EQ(recording_ticks_path(dir.string()), dir / "ticks.bin");
  EXPECT_EQ(recording_ticks_path((dir / "ticks.bin").string()), dir / "ticks.bin");
  EXPECT_THROW(recording_ticks_path((dir / "nope.bin").string()), InputError);
  EXPECT_FALSE(compare_logs(read_log(recording_ticks_path(dir.string())), log, {}).differ());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hapticd::record
