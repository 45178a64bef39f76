#include "drivers/glove/sim/sensor_model.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "engine/core/glove_frame.h"

namespace hapticd::glove::sim {

namespace {

constexpr double kMg_m_s2 = 1e-3 * kStandardGravity_m_s2;

// I + diag(scale) + off-diagonal cross-axis terms: a general small linear distortion.
Mat3 draw_distortion(double scale_sd, double cross_sd, Rng& rng) {
  Mat3 t = Mat3::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t(r, c) += rng.normal(r == c ? scale_sd : cross_sd);
  return t;
}

}  // namespace

SensorErrors draw_sensor_errors(const Mpu6050Params& imu, const Hmc5883lParams& mag, Rng& rng) {
  SensorErrors e;
  e.acc_T = draw_distortion(imu.acc_scale, imu.acc_cross_axis, rng);
  e.acc_bias_m_s2 =
      Vec3(rng.normal(imu.acc_bias_xy_mg), rng.normal(imu.acc_bias_xy_mg), rng.normal(imu.acc_bias_z_mg)) * kMg_m_s2;
  e.gyr_T = draw_distortion(imu.gyr_scale, imu.gyr_cross_axis, rng);
  e.gyr_bias_rad_s = rng.normal3(deg_to_rad(imu.gyr_bias_dps));
  e.mag_T = draw_distortion(mag.scale, mag.cross_axis, rng);
  e.mag_bias_uT = rng.normal3(mag.bias_uT);
  if (mag.misalignment_deg > 0.0) {
    const Vec3 axis = rng.normal3(1.0);
    if (axis.norm() > 1e-9)
      e.mag_T = Eigen::AngleAxisd(deg_to_rad(mag.misalignment_deg), axis.normalized()).toRotationMatrix() * e.mag_T;
  }
  return e;
}

int16_t to_counts(double value, double unit_per_count, int lo, int hi) noexcept {
  const double c = value / unit_per_count;
  if (!(c == c)) return 0;  // NaN: a broken input reads as zero rather than UB
  if (c >= static_cast<double>(hi)) return static_cast<int16_t>(hi);
  if (c <= static_cast<double>(lo)) return static_cast<int16_t>(lo);
  return static_cast<int16_t>(std::lround(c));
}

MpuCounts mpu6050_counts(const Vec3& f_S_m_s2, const Vec3& w_S_rad_s, const SensorErrors& err, const Mpu6050Params& p,
                         const SensorRanges& ranges, bool noise, double dt_s, SensorChannelState& state,
                         Rng& rng) noexcept {
  constexpr int lo = std::numeric_limits<int16_t>::min();
  constexpr int hi = std::numeric_limits<int16_t>::max();
  Vec3 acc = err.acc_T * f_S_m_s2 + err.acc_bias_m_s2;
  Vec3 gyr = err.gyr_T * w_S_rad_s + err.gyr_bias_rad_s + state.gyr_bias_drift_rad_s;
  if (noise) {
    const double bw = std::sqrt(p.noise_bandwidth_Hz);
    acc += rng.normal3(p.acc_noise_ug_rtHz * 1e-6 * kStandardGravity_m_s2 * bw);
    gyr += rng.normal3(deg_to_rad(p.gyr_noise_dps_rtHz) * bw);
    if (dt_s > 0.0) state.gyr_bias_drift_rad_s += rng.normal3(deg_to_rad(p.gyr_bias_walk_dps_rtS) * std::sqrt(dt_s));
  }
  MpuCounts out;
  const double acc_unit = ranges.acc_m_s2_per_count();
  const double gyr_unit = ranges.gyr_rad_s_per_count();
  for (int i = 0; i < 3; ++i) {
    out.acc[static_cast<size_t>(i)] = to_counts(acc[i], acc_unit, lo, hi);
    out.gyr[static_cast<size_t>(i)] = to_counts(gyr[i], gyr_unit, lo, hi);
  }
  out.temp = to_counts(p.temperature_C - 36.53, 1.0 / 340.0, lo, hi);
  return out;
}

MagCounts hmc5883l_counts(const Vec3& B_S_uT, const SensorErrors& err, const Hmc5883lParams& p,
                          const SensorRanges& ranges, bool noise, Rng& rng) noexcept {
  Vec3 b = err.mag_T * B_S_uT + err.mag_bias_uT;
  if (noise) b += rng.normal3(p.noise_uT);
  MagCounts out;
  const double unit = ranges.mag_uT_per_count();
  for (int i = 0; i < 3; ++i) {
    const double c = b[i] / unit;
    // the ADC overflows beyond its 12-bit range: that axis reads −4096 (datasheet, data output registers)
    if (!(c == c) || c >= kHmcMaxCounts + 0.5 || c < kHmcMinCounts - 0.5) {
      out.mag[static_cast<size_t>(i)] = kMagOverflowCounts;
      out.overflow = true;
    } else {
      out.mag[static_cast<size_t>(i)] = static_cast<int16_t>(std::lround(c));
    }
  }
  return out;
}

}  // namespace hapticd::glove::sim
