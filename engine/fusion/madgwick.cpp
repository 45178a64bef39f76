#include "engine/fusion/madgwick.h"

#include "engine/fusion/gauss_newton.h"
#include "engine/fusion/held_field.h"

namespace hapticd::fusion {

std::vector<ParamDef> MadgwickParams::defs() {
  return {{"beta", &beta, "gradient step gain, rad/s (0.06)"},
          {"mag_hold_s", &mag_hold_s, "longest gyro-carried magnetometer hold, s (0.5)"}};
}

namespace {
// d(R(q)ᵀ d)/dq = d(R(q*) d)/dq* · diag(1, −1, −1, −1)
Eigen::Matrix<double, 3, 4> d_rotate_inv_dq(const Quat& q, const Vec3& d) {
  Eigen::Matrix<double, 3, 4> J = d_rotate_dq(q.conjugate(), d);
  J.rightCols<3>() *= -1.0;
  return J;
}
}  // namespace

void MadgwickFilter::do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept {
  held_.update(mag, gyr, dt);
  const Quat qw = q_ * Quat(0.0, gyr.x(), gyr.y(), gyr.z());
  Eigen::Vector4d qdot(0.5 * qw.w(), 0.5 * qw.x(), 0.5 * qw.y(), 0.5 * qw.z());
  if (acc != nullptr) {
    const Vec3 a = acc->normalized();
    const Mat3 Rt = q_.toRotationMatrix().transpose();
    Eigen::Vector4d grad = d_rotate_inv_dq(q_, Vec3::UnitZ()).transpose() * (Rt.col(2) - a);
    if (const Vec3* held = held_.get(p_.mag_hold_s)) {
      const Vec3 m = held->normalized();
      const Vec3 h = q_ * m;
      const Vec3 b(0.0, std::hypot(h.x(), h.y()), h.z());
      grad += d_rotate_inv_dq(q_, b).transpose() * (Rt * b - m);
    }
    const double gn = grad.norm();
    if (gn > 1e-12) qdot -= p_.beta * grad / gn;
  }
  q_.coeffs() += Eigen::Vector4d(qdot(1), qdot(2), qdot(3), qdot(0)) * dt;  // Eigen coeffs are x y z w
  q_.normalize();
}

}  // namespace hapticd::fusion
