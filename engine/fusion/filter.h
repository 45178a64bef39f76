// One interface for every orientation filter: gyroscope (rad/s), accelerometer (m/s²), optional
// magnetometer (µT) and the real time step in, q_WS (sensor → ENU world) out.
//
// The base class guards every update (a non-finite gyro is replaced by the last good one, other
// non-finite or zero inputs are treated as absent, a bad dt is
// replaced by the nominal one, a non-finite or degenerate result is replaced by the last good estimate
// and flagged), initialises the filter from the first accelerometer (and magnetometer) sample, and
// aligns the heading when the first magnetometer sample arrives later than the first accelerometer one.
// Filters implement do_init/do_update only. update() is noexcept and allocates nothing.
#pragma once

#include <cstdint>
#include <string_view>

#include "engine/core/math.h"

namespace hapticd::fusion {

// Status bits of a filter after an update (FilterStatus::flags). Published with each sensor's state.
enum FilterFlag : uint32_t {
  kInitialised = 1u << 0,      // an accelerometer sample has been seen; q_WS is meaningful
  kHeadingValid = 1u << 1,     // a magnetometer sample has been used; heading is meaningful
  kMagDisturbed = 1u << 2,     // magnetic disturbance detected: magnetometer rejected or down-weighted
  kRest = 1u << 3,             // the sensor is at rest
  kAccRejected = 1u << 4,      // accelerometer ignored this tick (too far from 1 g)
  kRecovered = 1u << 5,        // the filter produced a non-finite result and was reset to the last good one
  kInputRejected = 1u << 6,    // an input of this tick was non-finite or dt was invalid
};

struct FilterStatus {
  uint32_t flags = 0;
  Vec3 gyr_bias_rad_s = Vec3::Zero();  // current gyroscope bias estimate (zero for filters without one)
};

class OrientationFilter {
 public:
  explicit OrientationFilter(double nominal_dt_s) noexcept;
  virtual ~OrientationFilter() = default;
  OrientationFilter(const OrientationFilter&) = delete;
  OrientationFilter& operator=(const OrientationFilter&) = delete;

  // One tick. mag_uT == nullptr means "no new magnetometer sample this tick" (slower magnetometer or a
  // missed sample); a non-finite acc or gyro is treated as missing too.
  void update(const Vec3& gyr_rad_s, const Vec3& acc_m_s2, const Vec3* mag_uT, double dt_s) noexcept;

  Quat q_WS() const noexcept { return q_good_; }
  FilterStatus status() const noexcept;
  void reset() noexcept;
  virtual std::string_view name() const noexcept = 0;
  // Turns the estimate about world z by dpsi (rad): a heading correction from outside the filter (the
  // hand's joint constraints, engine/hand/heading_constraint.h). Ignored before initialisation or when
  // not finite.
  void rotate_heading(double dpsi_rad) noexcept;

  // Largest step the filter integrates at once; longer gaps (missing samples) are clamped to this.
  static constexpr double kMaxDt_s = 0.1;

 protected:
  // Start (or restart) from q_WS.
  virtual void do_init(const Quat& q_WS) noexcept = 0;
  // One step. gyr is finite (the last good sample if this one was missing), acc/mag are nullptr when absent; dt > 0.
  virtual void do_update(const Vec3& gyr_rad_s, const Vec3* acc_m_s2, const Vec3* mag_uT, double dt_s) noexcept = 0;
  virtual Quat do_q_WS() const noexcept = 0;
  virtual uint32_t do_flags() const noexcept { return 0; }
  virtual Vec3 do_gyr_bias() const noexcept { return Vec3::Zero(); }
  // Rotate the estimate about world z by dpsi (used once when heading becomes observable).
  virtual void do_rotate_heading(double dpsi_rad) noexcept;

  double nominal_dt_s_;

 private:
  Quat q_good_ = Quat::Identity();
  Vec3 last_gyr_ = Vec3::Zero();
  uint32_t flags_ = 0;
};

// Orientation (sensor → ENU) from one accelerometer and, if given, one magnetometer sample.
// Without a magnetometer the heading is zero (sensor x axis projected onto east).
Quat quat_from_acc_mag(const Vec3& acc, const Vec3* mag) noexcept;

// Heading of the horizontal magnetic field seen by a sensor with orientation q_WS: the rotation about
// world z (rad) that would bring the field's horizontal part onto north.
double mag_heading_error(const Quat& q_WS, const Vec3& mag) noexcept;

// Rotation about world z by angle (rad).
inline Quat quat_about_z(double angle_rad) noexcept {
  return Quat(std::cos(0.5 * angle_rad), 0.0, 0.0, std::sin(0.5 * angle_rad));
}

// Strapdown step: q ⊗ exp(½ ω dt), normalised.
Quat integrate_gyro(const Quat& q, const Vec3& gyr_rad_s, double dt_s) noexcept;

}  // namespace hapticd::fusion
