#include "engine/fusion/robust.h"

#include <algorithm>

namespace hapticd::fusion {

namespace {
constexpr double kSqrt2 = 1.41421356237309504880;
double wrap_pi(double a) {
  if (a > kPi) return a - 2 * kPi;
  if (a < -kPi) return a + 2 * kPi;
  return a;
}
double first_order_k(double dt, double tau) { return tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0; }
void update_mag(const RobustCoeffs& c, RobustState& s, const Vec3& mag, double dt_mag) noexcept;
}  // namespace

RobustCoeffs Robust::setup(const RobustParams& p, double nominal_dt_s) noexcept {
  RobustCoeffs c;
  c.p = p;
  // 2nd-order Butterworth with cut-off √2/(2π tau) (the VQF convention for "time constant" tau)
  const double fc = (kSqrt2 / (2.0 * kPi)) / std::max(c.p.tau_acc_s, 1e-3);
  const double C = std::tan(kPi * std::min(fc * nominal_dt_s, 0.45));
  const double D = C * C + kSqrt2 * C + 1.0;
  c.b0 = C * C / D;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (C * C - 1.0) / D;
  c.a2 = (1.0 - kSqrt2 * C + C * C) / D;
  c.bias_clip = deg_to_rad(c.p.bias_clip_dps);
  c.rest_th_gyr2 = std::pow(deg_to_rad(c.p.rest_th_gyr_dps), 2);
  c.rest_th_acc2 = c.p.rest_th_acc_m_s2 * c.p.rest_th_acc_m_s2;
  c.dip_th = deg_to_rad(c.p.mag_dip_th_deg);
  if (c.p.acc_reject_deg > 0.0) c.cos_acc_reject = std::cos(deg_to_rad(c.p.acc_reject_deg));
  return c;
}

void Robust::init(const RobustCoeffs& /*c*/, RobustState& s, const Quat& q_WS) noexcept {
  s.q_IS = q_WS;
  s.q_inc = Quat::Identity();
  s.delta = 0.0;
  s.acc_lp_init = false;
  s.rest_lp_init = false;
  s.rest_t = 0.0;
  s.rest = s.acc_rejected = false;
  s.acc_reject_t = 0.0;
  s.mag_init = false;
  s.mag_dt = 0.0;
  s.mag_disturbed = false;
  s.undisturbed_t = s.cand_t = s.reject_t = 0.0;
  s.k_mag_init = 1.0;
  // the bias estimate survives a restart: it is a property of the sensor, not of the pose
}

void Robust::update(const RobustCoeffs& c, RobustState& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag,
                    double dt) noexcept {
  // rest detection (gyro part): deviation from a low-pass, and the low-pass itself small
  if (!s.rest_lp_init) {
    s.rest_gyr_lp = gyr;
    s.rest_acc_lp = acc != nullptr ? *acc : Vec3::Zero();
    s.rest_lp_init = true;
  }
  const double k_rest = first_order_k(dt, c.p.rest_tau_s);
  s.rest_gyr_lp += k_rest * (gyr - s.rest_gyr_lp);
  bool moving =
      (gyr - s.rest_gyr_lp).squaredNorm() >= c.rest_th_gyr2 || s.rest_gyr_lp.cwiseAbs().maxCoeff() > c.bias_clip;

  // strapdown with the bias removed
  s.q_IS = integrate_gyro(s.q_IS, gyr - s.bias, dt);

  s.acc_rejected = false;
  if (acc != nullptr) {
    s.rest_acc_lp += k_rest * (*acc - s.rest_acc_lp);
    moving = moving || (*acc - s.rest_acc_lp).squaredNorm() >= c.rest_th_acc2;
    // low-pass the accelerometer in the almost-inertial frame I
    Vec3 a_I = s.q_IS * *acc;
    // acceleration rejection: a sample further than acc_reject_deg from the estimated vertical is
    // replaced by the estimated gravity (for at most acc_reject_max_s in a row, then it is trusted again)
    if (c.cos_acc_reject > -1.5 && s.acc_lp_init) {
      const Vec3 up_I = s.q_inc.conjugate() * Vec3::UnitZ();
      const double an_raw = a_I.norm();
      if (a_I.dot(up_I) < c.cos_acc_reject * an_raw && s.acc_reject_t < c.p.acc_reject_max_s) {
        a_I = kStandardGravity_m_s2 * up_I;
        s.acc_rejected = true;
        s.acc_reject_t += dt;
      } else if (a_I.dot(up_I) >= c.cos_acc_reject * an_raw) {
        s.acc_reject_t = 0.0;
      }
    }
    if (!s.acc_lp_init) {
      s.z1 = (1.0 - c.b0) * a_I;
      s.z2 = (c.b2 - c.a2) * a_I;
      s.acc_lp_I = a_I;
      s.acc_lp_init = true;
    } else {
      s.acc_lp_I = c.b0 * a_I + s.z1;
      s.z1 = c.b1 * a_I - c.a1 * s.acc_lp_I + s.z2;
      s.z2 = c.b2 * a_I - c.a2 * s.acc_lp_I;
    }
    Vec3 a_W6 = s.q_inc * s.acc_lp_I;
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
      s.q_inc = (corr * s.q_inc).normalized();
      // bias in motion: the correction rate (world, horizontal) is −R (b − b̂); feed it back slowly
      if (c.p.tau_bias_motion_s > 0.0 && !s.rest) {
        Vec3 c_W(2.0 * corr.x() / dt, 2.0 * corr.y() / dt, 0.0);
        c_W = c_W.cwiseMax(-c.bias_clip).cwiseMin(c.bias_clip);
        const Vec3 e_S = (s.q_inc * s.q_IS).conjugate() * c_W;
        s.bias -= (dt / c.p.tau_bias_motion_s) * e_S;
      }
    }
  }

  // rest: still for rest_min_s → bias from the low-passed gyro
  if (moving) {
    s.rest_t = 0.0;
    s.rest = false;
  } else {
    s.rest_t += dt;
    if (s.rest_t >= c.p.rest_min_s) s.rest = true;
  }
  if (s.rest) s.bias += first_order_k(dt, c.p.tau_bias_rest_s) * (s.rest_gyr_lp - s.bias);
  s.bias = s.bias.cwiseMax(-c.bias_clip).cwiseMin(c.bias_clip);

  s.mag_dt += dt;
  if (mag != nullptr) {
    update_mag(c, s, *mag, s.mag_dt);
    s.mag_dt = 0.0;
  }
}

namespace {
// heading correction and field disturbance detection, once per magnetometer sample
void update_mag(const RobustCoeffs& c, RobustState& s, const Vec3& mag, double dt_mag) noexcept {
  const Quat q_W6 = s.q_inc * s.q_IS;
  const Vec3 m = q_W6 * mag;
  const double n = m.norm();
  if (n < 1e-9) return;
  const double dip = -std::asin(std::clamp(m.z() / n, -1.0, 1.0));
  if (!s.mag_init) {
    s.cur_norm = s.ref_norm = s.cand_norm = n;
    s.cur_dip = s.ref_dip = s.cand_dip = dip;
    s.mag_init = true;
  } else {
    const double kc = first_order_k(dt_mag, c.p.mag_current_tau_s);
    s.cur_norm += kc * (n - s.cur_norm);
    s.cur_dip += kc * (dip - s.cur_dip);
  }

  // disturbance detection against the learned reference
  const double k_ref = first_order_k(dt_mag, c.p.mag_ref_tau_s);
  if (std::abs(s.cur_norm - s.ref_norm) < c.p.mag_norm_th * s.ref_norm && std::abs(s.cur_dip - s.ref_dip) < c.dip_th) {
    s.undisturbed_t += dt_mag;
    if (s.undisturbed_t >= c.p.mag_min_undisturbed_s) {
      s.mag_disturbed = false;
      s.ref_norm += k_ref * (s.cur_norm - s.ref_norm);
      s.ref_dip += k_ref * (s.cur_dip - s.ref_dip);
    }
  } else {
    s.undisturbed_t = 0.0;
    s.mag_disturbed = true;
  }
  // a new, steady field seen long enough while rotating becomes the reference
  if (std::abs(s.cur_norm - s.cand_norm) < c.p.mag_norm_th * s.cand_norm &&
      std::abs(s.cur_dip - s.cand_dip) < c.dip_th) {
    if (s.rest_gyr_lp.norm() >= deg_to_rad(c.p.mag_new_min_gyr_dps)) s.cand_t += dt_mag;
    s.cand_norm += k_ref * (s.cur_norm - s.cand_norm);
    s.cand_dip += k_ref * (s.cur_dip - s.cand_dip);
    if (s.mag_disturbed && s.cand_t >= c.p.mag_new_s) {
      s.ref_norm = s.cand_norm;
      s.ref_dip = s.cand_dip;
      s.mag_disturbed = false;
      s.undisturbed_t = c.p.mag_min_undisturbed_s;
    }
  } else {
    s.cand_t = 0.0;
    s.cand_norm = s.cur_norm;
    s.cand_dip = s.cur_dip;
  }

  // heading correction (about world z only)
  const double dis = wrap_pi(std::atan2(m.x(), m.y()) - s.delta);
  double k = first_order_k(dt_mag, c.p.tau_mag_s);
  if (s.mag_disturbed) {
    if (s.reject_t <= c.p.mag_max_reject_s) {
      s.reject_t += dt_mag;
      k = 0.0;
    } else {
      k /= c.p.mag_reject_factor;
    }
  } else {
    s.reject_t = std::max(s.reject_t - c.p.mag_reject_factor * dt_mag, 0.0);
  }
  if (s.k_mag_init > 0.0) {
    k = std::max(k, s.k_mag_init);
    s.k_mag_init = s.k_mag_init / (s.k_mag_init + 1.0);
    if (s.k_mag_init * c.p.tau_mag_s < dt_mag) s.k_mag_init = 0.0;
  }
  s.delta = wrap_pi(s.delta + k * dis);
  // vertical bias from the heading correction while the field is trusted
  if (c.p.tau_bias_mag_s > 0.0 && !s.mag_disturbed && !s.rest && s.k_mag_init == 0.0 && dt_mag > 0.0) {
    const double c_z = std::clamp(k * dis / dt_mag, -c.bias_clip, c.bias_clip);
    const Vec3 e_S = (quat_about_z(s.delta) * q_W6).conjugate() * Vec3(0, 0, c_z);
    s.bias -= (dt_mag / c.p.tau_bias_mag_s) * e_S;
  }
}

}  // namespace

}  // namespace hapticd::fusion
