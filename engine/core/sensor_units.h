// Count scales of the glove's sensor chips: the one place where counts meet SI units.
// MPU6050 (datasheet RM-MPU-6000A §4.2/§4.4), HMC5883L (datasheet Table 9, gain setting), QMC5883L.
#pragma once

#include <cstdint>

#include "engine/core/math.h"

namespace hapticd {

// MPU6050 full-scale ranges (register ACCEL_CONFIG / GYRO_CONFIG).
enum class AccRange : uint8_t { k2g = 0, k4g = 1, k8g = 2, k16g = 3 };
enum class GyroRange : uint8_t { k250dps = 0, k500dps = 1, k1000dps = 2, k2000dps = 3 };

// counts per g: 16384, 8192, 4096, 2048
constexpr double acc_counts_per_g(AccRange r) { return 16384.0 / static_cast<double>(1 << static_cast<int>(r)); }
// counts per deg/s: 131, 65.5, 32.8, 16.4
constexpr double gyro_counts_per_dps(GyroRange r) { return 131.0 / static_cast<double>(1 << static_cast<int>(r)); }

// HMC5883L gain (CRB register GN bits) in counts per gauss; 1 gauss = 100 µT.
enum class MagGain : uint8_t {
  k0_88Ga = 0,
  k1_3Ga = 1,
  k1_9Ga = 2,
  k2_5Ga = 3,
  k4_0Ga = 4,
  k4_7Ga = 5,
  k5_6Ga = 6,
  k8_1Ga = 7
};
constexpr double mag_counts_per_gauss(MagGain g) {
  constexpr double table[8] = {1370, 1090, 820, 660, 440, 390, 330, 230};
  return table[static_cast<int>(g)];
}
constexpr double mag_counts_per_uT(MagGain g) { return mag_counts_per_gauss(g) / 100.0; }

// The MPU6050's samples come late by its digital low-pass filter's group delay. The firmware sets
// CONFIG DLPF_CFG = 3 (drivers/glove/firmware/main.cpp): 44 Hz accelerometer / 42 Hz gyroscope bandwidth,
// delays 4.9 ms and 4.8 ms (register map RM-MPU-6000A §4.3). Below ~10 Hz of hand motion the filter
// acts as a pure delay; one figure, the gyroscope's, stands for both.
inline constexpr double kMpu6050Dlpf3Delay_s = 0.0048;

// The paper's settings by default: ±2 g, ±250 °/s, ±1.3 Ga.
struct SensorRanges {
  AccRange acc = AccRange::k2g;
  GyroRange gyro = GyroRange::k250dps;
  MagGain mag = MagGain::k1_3Ga;

  double acc_m_s2_per_count() const { return kStandardGravity_m_s2 / acc_counts_per_g(acc); }
  double gyr_rad_s_per_count() const { return deg_to_rad(1.0) / gyro_counts_per_dps(gyro); }
  double mag_uT_per_count() const { return 1.0 / mag_counts_per_uT(mag); }
};

}  // namespace hapticd
