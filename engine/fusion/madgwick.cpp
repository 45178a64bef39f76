#include "engine/fusion/madgwick.h"

#include "engine/fusion/gauss_newton.h"
#include "engine/fusion/held_field.h"

namespace hapticd::fusion {

namespace {
// d(R(q)ᵀ d)/dq = d(R(q*) d)/dq* · diag(1, −1, −1, −1)
Eigen::Matrix<double, 3, 4> d_rotate_inv_dq(const Quat& q, const Vec3& d) {
  Eigen::Matrix<double, 3, 4> J = d_rotate_dq(q.conjugate(), d);
  J.rightCols<3>() *= -1.0;
  return J;
}
}  // namespace

void Madgwick::update(const MadgwickCoeffs& c, MadgwickState& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag,
                      double dt) noexcept {
  s.held.update(mag, gyr, dt);
  Quat& q = s.q;
  const Quat qw = q * Quat(0.0, gyr.x(), gyr.y(), gyr.z());
  Eigen::Vector4d qdot(0.5 * qw.w(), 0.5 * qw.x(), 0.5 * qw.y(), 0.5 * qw.z());
  if (acc != nullptr) {
    const Vec3 a = acc->normalized();
    const Mat3 Rt = q.toRotationMatrix().transpose();
    Eigen::Vector4d grad = d_rotate_inv_dq(q, Vec3::UnitZ()).transpose() * (Rt.col(2) - a);
    if (const Vec3* held = s.held.get(c.p.mag_hold_s)) {
      const Vec3 m = held->normalized();
      const Vec3 h = q * m;
      const Vec3 b(0.0, std::hypot(h.x(), h.y()), h.z());
      grad += d_rotate_inv_dq(q, b).transpose() * (Rt * b - m);
    }
    const double gn = grad.norm();
    if (gn > 1e-12) qdot -= c.p.beta * grad / gn;
  }
  q.coeffs() += Eigen::Vector4d(qdot(1), qdot(2), qdot(3), qdot(0)) * dt;  // Eigen coeffs are x y z w
  q.normalize();
}

}  // namespace hapticd::fusion
