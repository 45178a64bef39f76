#include "engine/fusion/gauss_newton.h"

namespace hapticd::fusion {

Eigen::Matrix<double, 3, 4> d_rotate_dq(const Quat& q, const Vec3& v) noexcept {
  // The report's rows r1..r3 with n = [a b c d] = [x y z w], reordered to columns (w, x, y, z).
  const double a = q.x(), b = q.y(), c = q.z(), d = q.w();
  const double X = v.x(), Y = v.y(), Z = v.z();
  Eigen::Matrix<double, 3, 4> J;
  // columns: d/dw (= d/dd), d/dx (= d/da), d/dy (= d/db), d/dz (= d/dc)
  J.row(0) << 2 * d * X - 2 * c * Y + 2 * b * Z, 2 * a * X + 2 * b * Y + 2 * c * Z, -2 * b * X + 2 * a * Y + 2 * d * Z,
      -2 * c * X - 2 * d * Y + 2 * a * Z;
  J.row(1) << 2 * c * X + 2 * d * Y - 2 * a * Z, 2 * b * X - 2 * a * Y - 2 * d * Z, 2 * a * X + 2 * b * Y + 2 * c * Z,
      2 * d * X - 2 * c * Y + 2 * b * Z;
  J.row(2) << -2 * b * X + 2 * a * Y + 2 * d * Z, 2 * c * X + 2 * d * Y - 2 * a * Z, -2 * d * X + 2 * c * Y - 2 * b * Z,
      2 * a * X + 2 * b * Y + 2 * c * Z;
  return J;
}

namespace {
// R(q) v with the unnormalised quadratic form of the report.
Vec3 rotate_quadratic(const Quat& q, const Vec3& v) {
  const double a = q.x(), b = q.y(), c = q.z(), d = q.w();
  Mat3 R;
  R << d * d + a * a - b * b - c * c, 2 * (a * b - c * d), 2 * (a * c + b * d),  //
      2 * (a * b + c * d), d * d + b * b - a * a - c * c, 2 * (b * c - a * d),   //
      2 * (a * c - b * d), 2 * (b * c + a * d), d * d + c * c - b * b - a * a;
  return R * v;
}
}  // namespace

Quat gauss_newton(const Quat& seed, const Vec3& acc, const Vec3* mag, int iterations) noexcept {
  const Vec3 A = acc.normalized();
  Eigen::Vector4d n(seed.w(), seed.x(), seed.y(), seed.z());
  for (int it = 0; it < iterations; ++it) {
    const Quat q(n(0), n(1), n(2), n(3));
    Eigen::Vector4d step;
    if (mag != nullptr) {
      const Vec3 M = mag->normalized();
      // magnetic compensation: the reference is the measured field's own dip under the current iterate
      const Vec3 h = q.normalized() * M;
      Vec3 bref(0.0, std::hypot(h.x(), h.y()), h.z());
      bref.normalize();
      Eigen::Matrix<double, 6, 1> eps;
      eps.head<3>() = Vec3::UnitZ() - rotate_quadratic(q, A);
      eps.tail<3>() = bref - rotate_quadratic(q, M);
      Eigen::Matrix<double, 6, 4> J;  // Jacobian of eps = −d(M y_b)/dn
      J.topRows<3>() = -d_rotate_dq(q, A);
      J.bottomRows<3>() = -d_rotate_dq(q, M);
      const Eigen::Matrix4d JtJ = J.transpose() * J;
      step = JtJ.ldlt().solve(J.transpose() * eps);
    } else {
      const Vec3 eps = Vec3::UnitZ() - rotate_quadratic(q, A);
      const Eigen::Matrix<double, 3, 4> J = -d_rotate_dq(q, A);
      // minimum-norm Gauss-Newton step: J^T (J J^T)^-1 eps (heading is unobservable without the field)
      const Mat3 JJt = J * J.transpose() + 1e-9 * Mat3::Identity();
      step = J.transpose() * JJt.ldlt().solve(eps);
    }
    n -= step;
    const double nn = n.norm();
    if (!(nn > 1e-9) || !n.allFinite()) return seed;
    n /= nn;
  }
  return Quat(n(0), n(1), n(2), n(3));
}

}  // namespace hapticd::fusion
