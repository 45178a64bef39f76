#include "engine/fusion/filter.h"

namespace hapticd::fusion {

OrientationFilter::OrientationFilter(double nominal_dt_s) noexcept
    : nominal_dt_s_(std::isfinite(nominal_dt_s) && nominal_dt_s > 0.0 ? nominal_dt_s : 0.001) {}

namespace {
bool usable(const Vec3& v) { return v.allFinite() && v.squaredNorm() > 1e-12; }
}  // namespace

Quat quat_from_acc_mag(const Vec3& acc, const Vec3* mag) noexcept {
  const Vec3 up = acc.normalized();
  // East = mag × up (the field points north and down); without a usable field, use the sensor x axis.
  Vec3 east = Vec3::UnitX() - up.x() * up;
  if (mag != nullptr) {
    const Vec3 e = mag->cross(up);
    if (e.norm() > 1e-6 * mag->norm()) east = e;
  }
  if (east.squaredNorm() < 1e-12) east = Vec3::UnitY().cross(up);
  east.normalize();
  const Vec3 north = up.cross(east);
  Mat3 R_WS;
  R_WS.row(0) = east;
  R_WS.row(1) = north;
  R_WS.row(2) = up;
  return Quat(R_WS).normalized();
}

double mag_heading_error(const Quat& q_WS, const Vec3& mag) noexcept {
  const Vec3 m_W = q_WS * mag;
  // Angle of the horizontal field from north, counter-clockwise positive (ENU): rotating the estimate by
  // this much about z brings the field onto north.
  return std::atan2(m_W.x(), m_W.y());
}

Quat integrate_gyro(const Quat& q, const Vec3& gyr_rad_s, double dt_s) noexcept {
  const double n = gyr_rad_s.norm();
  const double angle = n * dt_s;
  if (angle < 1e-12) return q;
  const double s = std::sin(0.5 * angle) / n;
  const Quat dq(std::cos(0.5 * angle), s * gyr_rad_s.x(), s * gyr_rad_s.y(), s * gyr_rad_s.z());
  return (q * dq).normalized();
}

void OrientationFilter::do_rotate_heading(double dpsi_rad) noexcept { do_init(quat_about_z(dpsi_rad) * do_q_WS()); }

void OrientationFilter::update(const Vec3& gyr_rad_s, const Vec3& acc_m_s2, const Vec3* mag_uT, double dt_s) noexcept {
  uint32_t in_flags = 0;
  Vec3 gyr = gyr_rad_s;
  if (!gyr.allFinite()) {
    gyr = last_gyr_;  // a missing rate sample: the last good one is the best guess
    in_flags |= kInputRejected;
  } else {
    last_gyr_ = gyr;
  }
  const bool acc_ok = usable(acc_m_s2);
  if (!acc_ok && !acc_m_s2.allFinite()) in_flags |= kInputRejected;
  const Vec3* mag = mag_uT;
  if (mag != nullptr && !usable(*mag)) {
    if (!mag->allFinite()) in_flags |= kInputRejected;
    mag = nullptr;
  }
  double dt = dt_s;
  if (!std::isfinite(dt) || dt <= 0.0) {
    dt = nominal_dt_s_;
    in_flags |= kInputRejected;
  }
  dt = std::min(dt, kMaxDt_s);

  if (!(flags_ & kInitialised)) {
    if (!acc_ok) {
      flags_ = in_flags;
      return;
    }
    q_good_ = quat_from_acc_mag(acc_m_s2, mag);
    do_init(q_good_);
    flags_ = kInitialised | (mag != nullptr ? kHeadingValid : 0u) | in_flags;
    return;
  }
  if (!(flags_ & kHeadingValid) && mag != nullptr) {
    // First magnetometer sample after an accelerometer-only start: jump to the magnetic heading once.
    do_rotate_heading(mag_heading_error(do_q_WS(), *mag));
    flags_ |= kHeadingValid;
  }

  do_update(gyr, acc_ok ? &acc_m_s2 : nullptr, mag, dt);

  Quat q = do_q_WS();
  uint32_t recovered = 0;
  const double n = q.norm();
  if (!q.coeffs().allFinite() || n < 0.5 || n > 1.5) {
    do_init(q_good_);
    q = q_good_;
    recovered = kRecovered;
  } else {
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one hemisphere on output: w ≥ 0
    q_good_ = q;
  }
  flags_ = (flags_ & (kInitialised | kHeadingValid)) | in_flags | recovered | do_flags();
}

FilterStatus OrientationFilter::status() const noexcept {
  FilterStatus s;
  s.flags = flags_;
  s.gyr_bias_rad_s = do_gyr_bias();
  return s;
}

void OrientationFilter::rotate_heading(double dpsi_rad) noexcept {
  if (!(flags_ & kInitialised) || !std::isfinite(dpsi_rad) || dpsi_rad == 0.0) return;
  do_rotate_heading(dpsi_rad);
  Quat q = do_q_WS();
  if (!all_finite(q) || !(q.norm() > 0.5)) return;
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the interface's convention: w ≥ 0
  q_good_ = q;
}

void OrientationFilter::reset() noexcept {
  flags_ = 0;
  q_good_ = Quat::Identity();
  last_gyr_.setZero();
  do_init(q_good_);
}

}  // namespace hapticd::fusion
