// The run recorder (`hapticd run --record DIR`). A TickSink: on the loop thread it evaluates the
// Model's column registry into a preallocated lock-free ring (no I/O, no allocation); a writer thread
// drains the ring into ticks.bin/.csv (kSim columns) and timing.bin/.csv (kWall columns).
// Real-time clock: a full ring drops the row and counts it (the loop never waits).
// Offline clock: the loop waits for room, so nothing is dropped and the content stays deterministic.
// Side logs (SideLogSpec): further logs in the same format whose rows someone else pushes on the loop
// thread through a RowSink (engine/core/row_sink.h) into their own preallocated lock-free ring, drained
// by the same writer thread with the same policy: the simulated glove's ground truth, truth.bin/.csv.
// Files written (see engine/record/README.md): scene.yaml, resolved.json, manifest.json, ticks.*, timing.*,
// and NAME.* per side log.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/row_sink.h"
#include "engine/core/spsc_ring.h"
#include "engine/loop/runner.h"
#include "engine/record/log_file.h"

namespace hapticd::record {

// What the manifest says about the run, besides the Model.
struct RunInfo {
  std::string start_time_utc;  // ISO 8601
  std::vector<std::string> command_line;
  std::string glove;                                        // driver description or "none"
  std::vector<std::string> devices;                         // driver descriptions
  std::vector<std::pair<std::string, std::string>> stages;  // name, status
};

// Checks a recording directory before the run starts and creates it (and its parents): refuses a path
// that is a file, one on a kernel pseudo-filesystem (/proc, /sys, ...), or one whose nearest existing
// parent cannot be written, with an InputError naming `option` (e.g. "--record"), the path and why.
void prepare_record_dir(const std::filesystem::path& dir, const std::string& option);

// A log beside ticks.bin whose rows a producer on the loop thread pushes (the recorder does not evaluate
// them): NAME.bin and NAME.csv, header "log": NAME, rows in the order pushed.
struct SideLogSpec {
  std::string name;  // "truth" → truth.bin, truth.csv
  std::vector<LogColumn> columns;
};

// One side log: the producer's RowSink (one thread) and the writer thread's consumer. Offline clock: a
// full ring makes begin_row() wait for room (nothing is dropped, the content is deterministic);
// real-time clock: it returns nullptr and counts the row dropped (the loop never waits).
class SideLog final : public RowSink {
 public:
  SideLog(const std::filesystem::path& dir, const SideLogSpec& spec, double rate_hz, std::size_t ring_rows,
          bool wait_when_full);
  ~SideLog() override;
  SideLog(const SideLog&) = delete;
  SideLog& operator=(const SideLog&) = delete;

  double* begin_row() noexcept override;
  void commit_row() noexcept override;
  std::size_t width() const noexcept override { return ring_.width(); }

  const std::string& name() const { return name_; }
  std::uint64_t rows_written() const { return rows_written_.load(); }
  std::uint64_t rows_dropped() const { return rows_dropped_.load(); }

  void drain();  // writer thread: every row pushed so far to disk
  void close();  // after the writer thread has stopped

 private:
  std::string name_;
  bool wait_when_full_;
  SpscRing<double> ring_;
  std::unique_ptr<LogWriter> writer_;
  std::atomic<std::uint64_t> rows_written_{0};
  std::atomic<std::uint64_t> rows_dropped_{0};
};

class Recorder final : public loop::TickSink {
 public:
  // Creates dir (and parents), writes scene.yaml, resolved.json and a provisional manifest, opens the
  // logs and starts the writer thread. Throws RuntimeFailure when the directory cannot be written.
  // side_logs: opened with the others, each with a ring of ring_rows rows.
  Recorder(const loop::Model& m, const std::filesystem::path& dir, const RunInfo& info,
           std::size_t ring_rows = 1u << 14, const std::vector<SideLogSpec>& side_logs = {});
  ~Recorder() override;

  void on_tick(const loop::Model& m, const loop::Data& d) noexcept override;

  // Drains the ring, closes the logs, writes the final manifest. Call once after the run.
  void finish(const loop::RunResult& result);

  std::uint64_t rows_written() const { return rows_written_.load(); }
  std::uint64_t rows_dropped() const { return rows_dropped_.load(); }
  const std::filesystem::path& dir() const { return dir_; }
  // The side log of that name (its producer's RowSink), or nullptr. Valid until the Recorder is gone.
  SideLog* side_log(const std::string& name) const;

 private:
  void writer_main();
  void write_manifest(const loop::RunResult* result);

  const loop::Model& m_;
  std::filesystem::path dir_;
  RunInfo info_;
  bool wait_when_full_;
  std::vector<std::size_t> sim_cols_, wall_cols_;  // indices into m.columns, in row order
  std::unique_ptr<SpscRing<double>> ring_;         // one slot = one row of m.columns.size() values
  std::unique_ptr<LogWriter> ticks_, timing_;
  std::vector<std::unique_ptr<SideLog>> side_;
  std::thread writer_;
  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> rows_written_{0};
  std::atomic<std::uint64_t> rows_dropped_{0};
  bool finished_ = false;
};

// "2026-01-31T12:34:56Z"
std::string utc_now_iso8601();

}  // namespace hapticd::record
