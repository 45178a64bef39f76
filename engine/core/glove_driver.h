// The glove driver contract the loop consumes; drivers/glove (serial, simulated and replay gloves)
// implements it.
// The loop calls read() and health() on the real-time thread: they must never block, allocate or throw.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/core/glove_frame.h"
#include "engine/core/sensor_units.h"

namespace hapticd::glove {

struct GloveHealth {
  uint64_t frames_received = 0;  // complete, valid frames decoded
  uint64_t frames_dropped = 0;   // sequence gaps: frames the glove sent that never arrived intact
  uint64_t frames_corrupt = 0;   // CRC or framing failures
  uint64_t bytes_discarded = 0;  // bytes skipped while resynchronising
  uint64_t frames_overrun = 0;   // decoded but overwritten before read() took them (reader too slow)
  uint64_t reconnects = 0;       // times the port came back after vanishing
  double seconds_since_last_frame = 0.0;
  bool connected = false;
  // No frame within the driver's tracking timeout (or not connected): the loop puts devices to neutral.
  bool tracking_lost = false;
  uint8_t sensor_count = 0;        // sensors in the newest frame
  uint32_t sensors_seen_mask = 0;  // bit i: sensor id i has appeared in some frame
  // Per sensor id: frames in which the sensor was missing, or reported an I2C error.
  std::array<uint64_t, kMaxSensors> sensor_dropouts{};
  // Per sensor id: consecutive frames (up to the newest) without a fresh accelerometer/gyroscope sample.
  std::array<uint32_t, kMaxSensors> sensor_stale_frames{};
};

// Updates the per-sensor counters of h for one accepted frame. Shared by every implementation so the
// counters mean the same thing everywhere. Real-time safe.
inline void account_sensors(GloveHealth& h, const GloveFrame& f) noexcept {
  std::array<bool, kMaxSensors> seen{};
  for (int i = 0; i < f.sensor_count && i < kMaxSensors; ++i) {
    const RawSensorSample& s = f.sensors[static_cast<size_t>(i)];
    if (s.sensor_id >= kMaxSensors) continue;
    const size_t id = s.sensor_id;
    seen[id] = true;
    h.sensors_seen_mask |= 1u << id;
    const bool ok = (s.status & kSensorPresent) != 0 && (s.status & kSensorI2cError) == 0;
    if (!ok) ++h.sensor_dropouts[id];
    h.sensor_stale_frames[id] = (ok && (s.status & kImuFresh) != 0) ? 0u : h.sensor_stale_frames[id] + 1u;
  }
  // A sensor that was in earlier frames but is absent from this one counts as a dropout.
  for (size_t id = 0; id < kMaxSensors; ++id) {
    if (!seen[id] && (h.sensors_seen_mask & (1u << id)) != 0) {
      ++h.sensor_dropouts[id];
      ++h.sensor_stale_frames[id];
    }
  }
  h.sensor_count = f.sensor_count;
}

class GloveDriver {
 public:
  virtual ~GloveDriver() = default;

  // Opens the device and starts streaming. Off the real-time path; throws InputError/RuntimeFailure.
  virtual void start() = 0;
  // Stops streaming and releases the device. Never throws.
  virtual void stop() noexcept = 0;

  // Copies up to max_frames of the newest complete frames (oldest first) into out; returns how many.
  // Zero means nothing new since the last call. Never blocks. Real-time safe.
  virtual int read(GloveFrame* out, int max_frames) noexcept = 0;

  virtual GloveHealth health() const noexcept = 0;
  virtual std::string describe() const = 0;  // e.g. "serial:/dev/ttyUSB0@57600"

  // The chip ranges the glove's counts are in (drivers/glove/HARDWARE.md), known after start(): the run
  // decodes counts with them. nullopt: the driver does not know (the decoder keeps the model's).
  virtual std::optional<SensorRanges> sensor_ranges() const { return std::nullopt; }

  // No frame for longer than this → health().tracking_lost. Set before start(); default 0.1 s.
  // Drivers that never lose tracking (simulated glove, offline replay) may ignore it.
  virtual void set_tracking_timeout(double seconds) noexcept { tracking_timeout_s_ = seconds; }
  double tracking_timeout() const noexcept { return tracking_timeout_s_; }

 private:
  double tracking_timeout_s_ = 0.1;
};

}  // namespace hapticd::glove
