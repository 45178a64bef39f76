// The glove driver contract. Serial, simulated and replay gloves all implement it.
// The loop calls read() once per tick on the real-time thread: it must never block, allocate or throw.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/glove_frame.h"

namespace hapticd::glove {

struct GloveHealth {
  uint64_t frames_received = 0;
  uint64_t frames_dropped = 0;    // sequence gaps
  uint64_t frames_corrupt = 0;    // CRC or framing failures
  uint64_t bytes_discarded = 0;   // bytes skipped while resynchronising
  double seconds_since_last_frame = 0.0;
  bool connected = false;
};

class GloveDriver {
 public:
  virtual ~GloveDriver() = default;

  // Opens the device and starts streaming. Off the real-time path; throws InputError/RuntimeFailure.
  virtual void start() = 0;
  // Stops streaming and releases the device. Never throws.
  virtual void stop() noexcept = 0;

  // Copies up to max_frames of the newest complete frames (oldest first) into out; returns how many.
  // Zero means nothing new since the last call. Real-time safe.
  virtual int read(GloveFrame* out, int max_frames) noexcept = 0;

  virtual GloveHealth health() const noexcept = 0;
  virtual std::string describe() const = 0;  // e.g. "serial:/dev/ttyUSB0@57600"
};

}  // namespace hapticd::glove
