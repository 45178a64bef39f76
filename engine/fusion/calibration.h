// Sensor calibration: counts → SI (engine/core/sensor_units.h), then per-sensor corrections
//   gyr_rad_s = T_gyr (g_counts·scale − gyr_bias)          (T_gyr: scale and cross-axis, 3×3)
//   acc_m_s2  = T_acc (a_counts·scale − acc_bias)        (T_acc: scale and misalignment, 3×3)
//   mag_uT    = S_mag (m_counts·scale − mag_hard_iron)   (S_mag: soft iron, and magnetometer→IMU axes)
// The fits (gyroscope bias from a still window, accelerometer by least squares over static poses,
// magnetometer by ellipsoid fit) live here too; they run at setup, never on the hot path.
#pragma once

#include <string>
#include <vector>

#include "engine/core/glove_frame.h"
#include "engine/core/math.h"
#include "engine/core/sensor_units.h"

namespace hapticd::fusion {

struct SensorCalibration {
  Vec3 gyr_bias_rad_s = Vec3::Zero();
  Mat3 gyr_T = Mat3::Identity();  // scale and cross-axis of the gyroscope (fit_gyro_matrix)
  Vec3 acc_bias_m_s2 = Vec3::Zero();
  Mat3 acc_T = Mat3::Identity();
  Vec3 mag_hard_iron_uT = Vec3::Zero();
  Mat3 mag_S = Mat3::Identity();
  double mag_field_uT = 0.0;   // field strength of the fit (0 = not calibrated)
  double mag_fit_error = 0.0;  // relative RMS residual of the ellipsoid fit (0.01 = 1 %)
  bool mag_in_place = false;   // fitted with the fingertip devices mounted ("calibrate in place")
};

// Counts of one raw sample → calibrated SI vectors.
struct CalibratedSample {
  Vec3 gyr_rad_s, acc_m_s2, mag_uT;
};
CalibratedSample apply_calibration(const SensorCalibration& c, const SensorRanges& r,
                                   const RawSensorSample& s) noexcept;

// ---- fits -------------------------------------------------------------------------------------------

struct GyroBiasParams {
  int min_samples = 200;          // the paper: 200 samples at rest
  double max_std_rad_s = 0.02;    // per-axis standard deviation above this → not still (≈1.15 °/s)
  double max_acc_std_m_s2 = 0.3;  // accelerometer standard deviation above this → not still (if acc given)
};
// Mean of a still window. Throws InputError if the window is too short or was not still.
Vec3 fit_gyro_bias(const std::vector<Vec3>& gyr_rad_s, const std::vector<Vec3>& acc_m_s2, const GyroBiasParams& p = {});

// One sample of a rotation for fit_gyro_matrix: the gyroscope with its bias removed (gyr_T not applied),
// the calibrated magnetometer when it has a new sample, and the time since the previous sample.
struct GyroRotationSample {
  Vec3 gyr_rad_s = Vec3::Zero();
  Vec3 mag_uT = Vec3::Zero();
  bool mag_fresh = false;
  double dt_s = 0.0;
};
struct GyroMatrixParams {
  int mag_samples_per_interval = 8;  // field samples per interval (≈ 0.1 s at 75 Hz; longer ones fitted worse)
  double min_rotation_deg = 360.0;   // total rotation needed, over all axes
  double max_condition = 50.0;       // of the normal matrix: all three axes must have turned
  double max_correction = 0.1;       // |T − I| entries beyond this are refused (the datasheet: ±3 %, ±2 %)
};
struct GyroMatrixResult {
  bool ok = false;
  Mat3 T = Mat3::Identity();  // ω = T·ω_measured
  double condition = 0.0;
  double rotation_deg = 0.0;
  double residual_rms_uT = 0.0;  // field-change residual per interval after the fit
  std::string reason;            // why not ok
};
// Gyroscope scale and cross-axis from a free rotation of the sensor in a steady field (the in-place
// magnetometer calibration's rotation serves): a field fixed in the world turns in the sensor frame as
// dm/dt = m × ω = [m]× T ω_measured, linear in T. Over intervals of a few field samples the change of m is
// matched by least squares to the integral of [m̂]× T ω (m̂ carried by the gyroscope between samples).
// Not ok when the rotation is too small or not about all three axes, or the correction is implausible.
GyroMatrixResult fit_gyro_matrix(const std::vector<GyroRotationSample>& samples, const GyroMatrixParams& p = {});

struct AccFitResult {
  Vec3 bias_m_s2;
  Mat3 T;                 // a = T (u − bias), T lower-triangular (scale + misalignment)
  double rms_error_m_s2;  // RMS of |a| − g over the poses
};
// Least squares over static poses (one mean accelerometer vector per pose, ≥ 9 poses spanning all axes).
AccFitResult fit_accelerometer(const std::vector<Vec3>& pose_means_m_s2, double g_m_s2 = kStandardGravity_m_s2);

struct MagFitResult {
  Vec3 hard_iron_uT;
  Mat3 S;  // m = S (u − hard_iron), S symmetric positive definite; |m| = field_uT on the sphere
  double field_uT;
  double fit_error;  // relative RMS deviation of |m| from field_uT (0.01 = 1 %)
};
// Ellipsoid fit (general quadric, 9 parameters, least squares), as Merayo et al. 2000 / Magneto.
// Throws InputError on degenerate data: fewer than min_samples, samples spanning a plane or a line
// (too few orientations), or a fit that is not an ellipsoid.
MagFitResult fit_magnetometer(const std::vector<Vec3>& mag_uT, int min_samples = 100);

// ---- files (JSON, one per glove) ----------------------------------------------------------------------
struct GloveCalibration {
  std::string glove;                       // free-form glove name
  std::vector<SensorCalibration> sensors;  // by sensor index
};
void save_calibration(const std::string& path, const GloveCalibration& c);
GloveCalibration load_calibration(const std::string& path);  // throws InputError naming the file and key
// The sensors' file `hapticd calibrate --out CAL.json` writes beside the hand's (CAL.sensors.json for
// CAL.json), and `run` loads when the scene's hand.calibration is CAL.json and it exists.
std::string sensor_calibration_path(const std::string& hand_calibration_path);

}  // namespace hapticd::fusion
