// The raw glove frame: what a glove driver (serial, simulated, replay) hands the engine each read.
// Counts are exactly what the sensor chips report; calibration turns them into SI units.
#pragma once

#include <array>
#include <cstdint>

namespace hapticd {

// The paper's glove has at most 12 sensors (palm + 11 on the digits); room for 16.
inline constexpr int kMaxSensors = 16;

// HMC5883L reports -4096 on an axis that overflowed its range.
inline constexpr int16_t kMagOverflowCounts = -4096;

enum RawSensorStatus : uint8_t {
  kSensorPresent = 1u << 0,   // the sensor answered in this frame
  kImuFresh = 1u << 1,        // accelerometer/gyroscope values are a new sample
  kMagFresh = 1u << 2,        // magnetometer values are a new sample (it runs slower: 75 Hz)
  kMagOverflow = 1u << 3,     // at least one magnetometer axis read kMagOverflowCounts
  kSensorI2cError = 1u << 4,  // the glove could not read this sensor
};

struct RawSensorSample {
  uint8_t sensor_id = 0;         // index in the scene's sensor layout
  uint8_t status = 0;            // RawSensorStatus bits
  std::array<int16_t, 3> acc{};  // MPU6050 accelerometer counts (sensor axes)
  std::array<int16_t, 3> gyr{};  // MPU6050 gyroscope counts
  int16_t temp = 0;              // MPU6050 temperature counts
  std::array<int16_t, 3> mag{};  // HMC5883L/QMC5883L magnetometer counts (sensor axes, x y z)
};

struct GloveFrame {
  uint64_t glove_time_us = 0;  // glove's own clock, microseconds
  uint32_t sequence = 0;       // frame counter from the glove (wraps)
  uint8_t sensor_count = 0;    // number of valid entries in sensors
  std::array<RawSensorSample, kMaxSensors> sensors{};
  // Host steady clock (ns) when the driver received the frame; 0 when unknown (simulated glove).
  // Replay restores the recorded value. Not used by the algorithms: the loop's tick time is.
  int64_t host_time_ns = 0;
};

}  // namespace hapticd
