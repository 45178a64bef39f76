// Records the raw glove stream while a run uses it: a GloveDriver that wraps the run's real driver.
// read() passes frames through and copies them, with the tick that took them, into a preallocated
// lock-free ring; a writer thread appends them to glove.raw (glove_log.h). health() also logs every
// change of tracking_lost, so a replay reproduces exactly what the loop saw.
// Real-time runs: a full ring drops the record and counts it (read() never waits).
// Offline runs (lossless = true): read() waits for room, so the log is complete and deterministic.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <thread>

#include "drivers/glove/replay/glove_log.h"
#include "engine/core/glove_driver.h"
#include "engine/core/spsc_ring.h"

namespace hapticd::glove {

class RecordingGlove final : public GloveDriver {
 public:
  RecordingGlove(std::unique_ptr<GloveDriver> inner, std::filesystem::path file, double loop_rate_hz, bool lossless,
                 size_t ring_records = 1u << 12);
  ~RecordingGlove() override;

  void start() override;          // starts the inner driver, creates the file, starts the writer
  void stop() noexcept override;  // stops the inner driver, drains the ring, writes the end record
  int read(GloveFrame* out, int max_frames) noexcept override;
  GloveHealth health() const noexcept override;  // call from the loop thread (it logs tracking changes)
  std::string describe() const override { return inner_->describe(); }
  void set_tracking_timeout(double seconds) noexcept override { inner_->set_tracking_timeout(seconds); }
  std::optional<SensorRanges> sensor_ranges() const override { return inner_->sensor_ranges(); }  // in glove.raw

  uint64_t records_written() const noexcept { return written_.load(); }
  uint64_t records_dropped() const noexcept { return dropped_.load(); }
  const std::filesystem::path& file() const noexcept { return file_; }
  // The writer's error, if any (empty when the log was written completely).
  std::string error() const;

 private:
  void push(const GloveLogRecord& r) const noexcept;
  void writer_main();

  std::unique_ptr<GloveDriver> inner_;
  std::filesystem::path file_;
  double rate_hz_;
  bool lossless_;
  mutable SpscRing<GloveLogRecord> ring_;
  std::thread writer_;
  std::atomic<bool> running_{false};
  uint64_t tick_ = 0;  // read() calls so far (the runner reads once per tick)
  mutable bool last_lost_ = false;
  mutable std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> written_{0};
  std::string error_;
  std::atomic<bool> failed_{false};
};

}  // namespace hapticd::glove
