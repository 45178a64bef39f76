// Plays a raw glove log (glove_log.h) back as a glove driver: `--glove replay:FILE`.
// Read call k (the loop's tick k) returns the frames the recorded loop took at the tick that falls at
// the same scene time (the same tick when the rates agree), and health() the recorded tracking state:
// lost from a tracking record saying so until one saying otherwise, and on every tick that took a frame
// record whose tracking-lost flag is set (the frames are still delivered: fusion keeps running, the
// loop holds the devices neutral).
// So a real-time run replays at the recorded timing, an offline run as fast as it can, and an offline
// replay reproduces the recorded run bit for bit. After the log's end: no frames, tracking lost
// (or, with repeat, the log again from its start; sequence numbers then repeat too).
#pragma once

#include <filesystem>
#include <string>

#include "drivers/glove/replay/glove_log.h"
#include "engine/core/glove_driver.h"

namespace hapticd::glove {

class ReplayGlove final : public GloveDriver {
 public:
  // Reads the whole log now (throws InputError naming the file). loop_rate_hz: the replaying run's rate.
  // repeat: start again from the log's beginning at its end (the scene option `loop`).
  ReplayGlove(const std::filesystem::path& file, double loop_rate_hz, bool repeat = false);

  void start() override;
  void stop() noexcept override { health_.connected = false; }
  int read(GloveFrame* out, int max_frames) noexcept override;
  GloveHealth health() const noexcept override { return health_; }
  std::string describe() const override { return "replay:" + file_.string(); }
  // The recorded ranges (version 2); a version 1 log: the fixed ±2 g, ±250 °/s, ±1.3 Ga it was decoded with.
  std::optional<SensorRanges> sensor_ranges() const override { return log_.ranges.value_or(SensorRanges{}); }

  const GloveLog& log() const noexcept { return log_; }
  uint64_t recorded_ticks() const noexcept { return end_tick_; }

 private:
  // the recorded tick that read call k maps to
  uint64_t recorded_tick(uint64_t k) const noexcept;

  std::filesystem::path file_;
  GloveLog log_;
  double rate_hz_;
  bool repeat_ = false;
  uint64_t end_tick_ = 0;
  uint64_t base_call_ = 0;  // read() call at which the current pass through the log began
  size_t next_ = 0;         // next record
  uint64_t calls_ = 0;      // read() calls so far
  uint64_t last_frame_call_ = 0;
  bool any_frame_ = false;
  bool recorded_lost_ = false;  // the state of the last tracking record
  GloveHealth health_;
};

}  // namespace hapticd::glove
