// Error models of the glove's sensor chips: InvenSense MPU6050 (accelerometer + gyroscope) and
// Honeywell HMC5883L (magnetometer). Each axis triad reads  y = T·x + b + n  (T: scale and
// cross-axis/misalignment, b: bias, n: white noise), then is quantised to the chip's counts and
// saturated at its range. The per-sensor T and b are drawn once from the seed (a "unit-to-unit"
// spread, as a batch of real boards has) and exposed as ground truth so calibration can be checked.
// Datasheet figures: /work/shared/notes/hand.md §4 (PS-MPU-6000A rev 3.4, HMC5883L).
#pragma once

#include <array>
#include <cstdint>

#include "drivers/glove/sim/rng.h"
#include "engine/core/math.h"
#include "engine/core/sensor_units.h"

namespace hapticd::glove::sim {

// Unit-to-unit spread and noise of the MPU6050. Spreads are 1σ of a normal draw per sensor.
struct Mpu6050Params {
  double acc_bias_xy_mg = 20.0;           // zero-g offset; datasheet ±50 mg (x, y)
  double acc_bias_z_mg = 30.0;            // datasheet ±80 mg (z)
  double acc_scale = 0.01;                // sensitivity error; datasheet ±3 %
  double acc_cross_axis = 0.005;          // cross-axis sensitivity / misalignment (rad); datasheet ±2 %
  double acc_noise_ug_rtHz = 400.0;       // noise density
  double gyr_bias_dps = 3.0;              // zero-rate offset; datasheet ±20 °/s worst case
  double gyr_scale = 0.01;                // datasheet ±3 %
  double gyr_cross_axis = 0.005;          // datasheet ±2 %
  double gyr_noise_dps_rtHz = 0.005;      // rate noise density
  double gyr_bias_walk_dps_rtS = 0.0005;  // in-run bias random walk (°/s per √s)
  double noise_bandwidth_Hz = 100.0;      // DLPF noise bandwidth: rms noise = density·√bandwidth
  double delay_s = kMpu6050Dlpf3Delay_s;  // DLPF group delay: a sample reads the motion this long before
  double temperature_C = 30.0;            // reported in temp counts: T = raw/340 + 36.53
};

// Unit-to-unit spread and noise of the HMC5883L (bias includes the board's own hard iron).
struct Hmc5883lParams {
  double bias_uT = 3.0;      // offset per axis (1σ)
  double scale = 0.02;       // gain error per axis (1σ); soft iron of the board included
  double cross_axis = 0.01;  // misalignment / soft-iron coupling (rad, 1σ)
  double noise_uT = 0.2;     // rms noise; datasheet noise floor 2 mG
  double rate_Hz = 75.0;     // continuous-mode output rate (datasheet max 75 Hz)
  // The magnetometer chip's axes turned against the MPU6050's by this angle about a random axis (two
  // chips on one board; one mount quaternion cannot correct it). 0: no draw (the seed's stream as before).
  double misalignment_deg = 0.0;
};

// One sensor's realised errors (SI units). Ideal: T = I, b = 0. mag_T includes the chip misalignment:
// mag_T = R_misalign · (I + distortion).
struct SensorErrors {
  Mat3 acc_T = Mat3::Identity();
  Vec3 acc_bias_m_s2 = Vec3::Zero();
  Mat3 gyr_T = Mat3::Identity();
  Vec3 gyr_bias_rad_s = Vec3::Zero();
  Mat3 mag_T = Mat3::Identity();
  Vec3 mag_bias_uT = Vec3::Zero();
};

// Draws one sensor's T and b from the spreads.
SensorErrors draw_sensor_errors(const Mpu6050Params& imu, const Hmc5883lParams& mag, Rng& rng);

// Per-sensor running state: the gyroscope bias drift and the held magnetometer sample.
struct SensorChannelState {
  Vec3 gyr_bias_drift_rad_s = Vec3::Zero();
  std::array<int16_t, 3> mag_held{};
  bool mag_overflow_held = false;
  int64_t mag_sample_index = -1;  // index of the last magnetometer sample taken
};

// Rounds value/unit to the nearest count and clamps to [lo, hi].
int16_t to_counts(double value, double unit_per_count, int lo, int hi) noexcept;

struct MpuCounts {
  std::array<int16_t, 3> acc{};
  std::array<int16_t, 3> gyr{};
  int16_t temp = 0;
};

// MPU6050 counts for true specific force f_S (m/s²) and angular rate w_S (rad/s), sensor axes.
// noise=false leaves only T, b, quantisation and saturation. dt_s advances the bias random walk.
MpuCounts mpu6050_counts(const Vec3& f_S_m_s2, const Vec3& w_S_rad_s, const SensorErrors& err, const Mpu6050Params& p,
                         const SensorRanges& ranges, bool noise, double dt_s, SensorChannelState& state,
                         Rng& rng) noexcept;

struct MagCounts {
  std::array<int16_t, 3> mag{};
  bool overflow = false;  // an axis left −2048…2047 and reads kMagOverflowCounts (−4096)
};

// HMC5883L counts for true field B_S (µT, sensor axes). Output range −2048…2047; overflow → −4096.
MagCounts hmc5883l_counts(const Vec3& B_S_uT, const SensorErrors& err, const Hmc5883lParams& p,
                          const SensorRanges& ranges, bool noise, Rng& rng) noexcept;

inline constexpr int kHmcMinCounts = -2048;
inline constexpr int kHmcMaxCounts = 2047;

}  // namespace hapticd::glove::sim
