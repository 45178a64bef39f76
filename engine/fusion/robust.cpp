#include "engine/fusion/robust.h"

#include <algorithm>

namespace hapticd::fusion {

std::vector<ParamDef> RobustParams::defs() {
  return {{"tau_acc_s", &tau_acc_s, "inclination time constant, s (3)"},
          {"tau_mag_s", &tau_mag_s, "heading time constant, s (15)"},
          {"acc_reject_deg", &acc_reject_deg, "pause inclination correction beyond this disagreement, deg, 0 = off (0)"},
          {"acc_reject_max_s", &acc_reject_max_s, "longest inclination pause, s (5)"},
          {"tau_bias_rest_s", &tau_bias_rest_s, "gyro bias time constant at rest, s (2)"},
          {"tau_bias_motion_s", &tau_bias_motion_s, "gyro bias time constant in motion (inclination), s, 0 = off (120)"},
          {"tau_bias_mag_s", &tau_bias_mag_s, "vertical gyro bias time constant from heading, s, 0 = off (0)"},
          {"bias_clip_dps", &bias_clip_dps, "largest bias estimate, deg/s (2)"},
          {"rest_th_gyr_dps", &rest_th_gyr_dps, "rest gyro threshold, deg/s (2)"},
          {"rest_th_acc_m_s2", &rest_th_acc_m_s2, "rest accelerometer threshold, m/s^2 (0.5)"},
          {"rest_min_s", &rest_min_s, "rest minimum duration, s (1.5)"},
          {"rest_tau_s", &rest_tau_s, "rest detection low-pass, s (0.5)"},
          {"mag_norm_th", &mag_norm_th, "relative field norm threshold (0.15)"},
          {"mag_dip_th_deg", &mag_dip_th_deg, "dip threshold, deg (10)"},
          {"mag_current_tau_s", &mag_current_tau_s, "low-pass of current norm/dip, s (0.05)"},
          {"mag_ref_tau_s", &mag_ref_tau_s, "field reference adaptation, s (10)"},
          {"mag_min_undisturbed_s", &mag_min_undisturbed_s, "undisturbed time before trusting the field again, s (0.5)"},
          {"mag_new_s", &mag_new_s, "time a new steady field must be seen during rotation, s (20)"},
          {"mag_new_min_gyr_dps", &mag_new_min_gyr_dps, "rotation rate that counts towards a new field, deg/s (20)"},
          {"mag_max_reject_s", &mag_max_reject_s, "longest full magnetometer rejection, s (60)"},
          {"mag_reject_factor", &mag_reject_factor, "gain divisor after the longest rejection (2)"}};
}

namespace {
constexpr double kSqrt2 = 1.41421356237309504880;
double wrap_pi(double a) {
  if (a > kPi) return a - 2 * kPi;
  if (a < -kPi) return a + 2 * kPi;
  return a;
}
double first_order_k(double dt, double tau) { return tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0; }
}  // namespace

RobustFilter::RobustFilter(const RobustParams& p, double nominal_dt_s) noexcept : OrientationFilter(nominal_dt_s), p_(p) {
  // 2nd-order Butterworth with cut-off √2/(2π tau) (the VQF convention for "time constant" tau)
  const double fc = (kSqrt2 / (2.0 * kPi)) / std::max(p_.tau_acc_s, 1e-3);
  const double C = std::tan(kPi * std::min(fc * nominal_dt_s_, 0.45));
  const double D = C * C + kSqrt2 * C + 1.0;
  b0_ = C * C / D;
  b1_ = 2.0 * b0_;
  b2_ = b0_;
  a1_ = 2.0 * (C * C - 1.0) / D;
  a2_ = (1.0 - kSqrt2 * C + C * C) / D;
  bias_clip_ = deg_to_rad(p_.bias_clip_dps);
  rest_th_gyr2_ = std::pow(deg_to_rad(p_.rest_th_gyr_dps), 2);
  rest_th_acc2_ = p_.rest_th_acc_m_s2 * p_.rest_th_acc_m_s2;
  dip_th_ = deg_to_rad(p_.mag_dip_th_deg);
  if (p_.acc_reject_deg > 0.0) cos_acc_reject_ = std::cos(deg_to_rad(p_.acc_reject_deg));
}

void RobustFilter::do_init(const Quat& q_WS) noexcept {
  q_IS_ = q_WS;
  q_inc_ = Quat::Identity();
  delta_ = 0.0;
  acc_lp_init_ = false;
  rest_lp_init_ = false;
  rest_t_ = 0.0;
  rest_ = acc_rejected_ = false;
  acc_reject_t_ = 0.0;
  mag_init_ = false;
  mag_dt_ = 0.0;
  mag_disturbed_ = false;
  undisturbed_t_ = cand_t_ = reject_t_ = 0.0;
  k_mag_init_ = 1.0;
  // the bias estimate survives a restart: it is a property of the sensor, not of the pose
}

Quat RobustFilter::do_q_WS() const noexcept { return quat_about_z(delta_) * q_inc_ * q_IS_; }

uint32_t RobustFilter::do_flags() const noexcept {
  return (mag_disturbed_ ? kMagDisturbed : 0u) | (rest_ ? kRest : 0u) | (acc_rejected_ ? kAccRejected : 0u);
}

void RobustFilter::do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept {
  // rest detection (gyro part): deviation from a low-pass, and the low-pass itself small
  if (!rest_lp_init_) {
    rest_gyr_lp_ = gyr;
    rest_acc_lp_ = acc != nullptr ? *acc : Vec3::Zero();
    rest_lp_init_ = true;
  }
  const double k_rest = first_order_k(dt, p_.rest_tau_s);
  rest_gyr_lp_ += k_rest * (gyr - rest_gyr_lp_);
  bool moving = (gyr - rest_gyr_lp_).squaredNorm() >= rest_th_gyr2_ || rest_gyr_lp_.cwiseAbs().maxCoeff() > bias_clip_;

  // strapdown with the bias removed
  q_IS_ = integrate_gyro(q_IS_, gyr - bias_, dt);

  acc_rejected_ = false;
  if (acc != nullptr) {
    rest_acc_lp_ += k_rest * (*acc - rest_acc_lp_);
    moving = moving || (*acc - rest_acc_lp_).squaredNorm() >= rest_th_acc2_;
    // low-pass the accelerometer in the almost-inertial frame I
    Vec3 a_I = q_IS_ * *acc;
    // acceleration rejection: a sample further than acc_reject_deg from the estimated vertical is
    // replaced by the estimated gravity (for at most acc_reject_max_s in a row, then it is trusted again)
    if (cos_acc_reject_ > -1.5 && acc_lp_init_) {
      const Vec3 up_I = q_inc_.conjugate() * Vec3::UnitZ();
      const double an_raw = a_I.norm();
      if (a_I.dot(up_I) < cos_acc_reject_ * an_raw && acc_reject_t_ < p_.acc_reject_max_s) {
        a_I = kStandardGravity_m_s2 * up_I;
        acc_rejected_ = true;
        acc_reject_t_ += dt;
      } else if (a_I.dot(up_I) >= cos_acc_reject_ * an_raw) {
        acc_reject_t_ = 0.0;
      }
    }
    if (!acc_lp_init_) {
      z1_ = (1.0 - b0_) * a_I;
      z2_ = (b2_ - a2_) * a_I;
      acc_lp_I_ = a_I;
      acc_lp_init_ = true;
    } else {
      acc_lp_I_ = b0_ * a_I + z1_;
      z1_ = b1_ * a_I - a1_ * acc_lp_I_ + z2_;
      z2_ = b2_ * a_I - a2_ * acc_lp_I_;
    }
    Vec3 a_W6 = q_inc_ * acc_lp_I_;
    const double an = a_W6.norm();
    if (an > 1e-9) {
      a_W6 /= an;
      // inclination correction: the smallest rotation taking a_W6 onto +z (left-multiplied)
      const double w = std::sqrt(std::max(0.0, 0.5 * (a_W6.z() + 1.0)));
      Quat corr;
      if (w > 1e-6) {
        corr = Quat(w, 0.5 * a_W6.y() / w, -0.5 * a_W6.x() / w, 0.0);
      } else {
        corr = Quat(0.0, 1.0, 0.0, 0.0);
      }
      q_inc_ = (corr * q_inc_).normalized();
      // bias in motion: the correction rate (world, horizontal) is −R (b − b̂); feed it back slowly
      if (p_.tau_bias_motion_s > 0.0 && !rest_) {
        Vec3 c_W(2.0 * corr.x() / dt, 2.0 * corr.y() / dt, 0.0);
        c_W = c_W.cwiseMax(-bias_clip_).cwiseMin(bias_clip_);
        const Vec3 e_S = (q_inc_ * q_IS_).conjugate() * c_W;
        bias_ -= (dt / p_.tau_bias_motion_s) * e_S;
      }
    }
  }

  // rest: still for rest_min_s → bias from the low-passed gyro
  if (moving) {
    rest_t_ = 0.0;
    rest_ = false;
  } else {
    rest_t_ += dt;
    if (rest_t_ >= p_.rest_min_s) rest_ = true;
  }
  if (rest_) bias_ += first_order_k(dt, p_.tau_bias_rest_s) * (rest_gyr_lp_ - bias_);
  bias_ = bias_.cwiseMax(-bias_clip_).cwiseMin(bias_clip_);

  mag_dt_ += dt;
  if (mag != nullptr) {
    update_mag(*mag, mag_dt_);
    mag_dt_ = 0.0;
  }
}

void RobustFilter::update_mag(const Vec3& mag, double dt_mag) noexcept {
  const Quat q_W6 = q_inc_ * q_IS_;
  const Vec3 m = q_W6 * mag;
  const double n = m.norm();
  if (n < 1e-9) return;
  const double dip = -std::asin(std::clamp(m.z() / n, -1.0, 1.0));
  if (!mag_init_) {
    cur_norm_ = ref_norm_ = cand_norm_ = n;
    cur_dip_ = ref_dip_ = cand_dip_ = dip;
    mag_init_ = true;
  } else {
    const double kc = first_order_k(dt_mag, p_.mag_current_tau_s);
    cur_norm_ += kc * (n - cur_norm_);
    cur_dip_ += kc * (dip - cur_dip_);
  }

  // disturbance detection against the learned reference
  const double k_ref = first_order_k(dt_mag, p_.mag_ref_tau_s);
  if (std::abs(cur_norm_ - ref_norm_) < p_.mag_norm_th * ref_norm_ && std::abs(cur_dip_ - ref_dip_) < dip_th_) {
    undisturbed_t_ += dt_mag;
    if (undisturbed_t_ >= p_.mag_min_undisturbed_s) {
      mag_disturbed_ = false;
      ref_norm_ += k_ref * (cur_norm_ - ref_norm_);
      ref_dip_ += k_ref * (cur_dip_ - ref_dip_);
    }
  } else {
    undisturbed_t_ = 0.0;
    mag_disturbed_ = true;
  }
  // a new, steady field seen long enough while rotating becomes the reference
  if (std::abs(cur_norm_ - cand_norm_) < p_.mag_norm_th * cand_norm_ && std::abs(cur_dip_ - cand_dip_) < dip_th_) {
    if (rest_gyr_lp_.norm() >= deg_to_rad(p_.mag_new_min_gyr_dps)) cand_t_ += dt_mag;
    cand_norm_ += k_ref * (cur_norm_ - cand_norm_);
    cand_dip_ += k_ref * (cur_dip_ - cand_dip_);
    if (mag_disturbed_ && cand_t_ >= p_.mag_new_s) {
      ref_norm_ = cand_norm_;
      ref_dip_ = cand_dip_;
      mag_disturbed_ = false;
      undisturbed_t_ = p_.mag_min_undisturbed_s;
    }
  } else {
    cand_t_ = 0.0;
    cand_norm_ = cur_norm_;
    cand_dip_ = cur_dip_;
  }

  // heading correction (about world z only)
  const double dis = wrap_pi(std::atan2(m.x(), m.y()) - delta_);
  double k = first_order_k(dt_mag, p_.tau_mag_s);
  if (mag_disturbed_) {
    if (reject_t_ <= p_.mag_max_reject_s) {
      reject_t_ += dt_mag;
      k = 0.0;
    } else {
      k /= p_.mag_reject_factor;
    }
  } else {
    reject_t_ = std::max(reject_t_ - p_.mag_reject_factor * dt_mag, 0.0);
  }
  if (k_mag_init_ > 0.0) {
    k = std::max(k, k_mag_init_);
    k_mag_init_ = k_mag_init_ / (k_mag_init_ + 1.0);
    if (k_mag_init_ * p_.tau_mag_s < dt_mag) k_mag_init_ = 0.0;
  }
  delta_ = wrap_pi(delta_ + k * dis);
  // vertical bias from the heading correction while the field is trusted
  if (p_.tau_bias_mag_s > 0.0 && !mag_disturbed_ && !rest_ && k_mag_init_ == 0.0 && dt_mag > 0.0) {
    const double c_z = std::clamp(k * dis / dt_mag, -bias_clip_, bias_clip_);
    const Vec3 e_S = (quat_about_z(delta_) * q_W6).conjugate() * Vec3(0, 0, c_z);
    bias_ -= (dt_mag / p_.tau_bias_mag_s) * e_S;
  }
}

}  // namespace hapticd::fusion
