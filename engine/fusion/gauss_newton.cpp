#include "engine/fusion/gauss_newton.h"

#include <cmath>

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
// R(q) v with the unnormalised quadratic form of the report, without building the matrix.
Vec3 rotate_quadratic(const Quat& q, const Vec3& v) {
  const double a = q.x(), b = q.y(), c = q.z(), d = q.w();
  const double X = v.x(), Y = v.y(), Z = v.z();
  return {(d * d + a * a - b * b - c * c) * X + 2 * (a * b - c * d) * Y + 2 * (a * c + b * d) * Z,
          2 * (a * b + c * d) * X + (d * d + b * b - a * a - c * c) * Y + 2 * (b * c - a * d) * Z,
          2 * (a * c - b * d) * X + 2 * (b * c + a * d) * Y + (d * d + c * c - b * b - a * a) * Z};
}

// (w, x, y, z) of the quaternion product q ⊗ (0, v).
Eigen::Vector4d times_pure(const Quat& q, const Vec3& v) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  return {-x * v.x() - y * v.y() - z * v.z(), w * v.x() + y * v.z() - z * v.y(), w * v.y() + z * v.x() - x * v.z(),
          w * v.z() + x * v.y() - y * v.x()};
}

// Solves the normal equations JᵀJ step = r of the two-vector problem in closed form. Where Eigen's
// pivoting LDLT was a quarter of the demo's tick (12 sensors × 3 iterations per tick), this is a few dot
// products. Why it holds: d(R(q)v)/dq·δ = 2 Im(δ ⊗ v ⊗ q*), three rows of the right-multiplication
// matrix of v ⊗ q*, whose four rows are orthogonal with norm |v||q|; the missing real row is
// −(q ⊗ v)ᵀ. So J_vᵀJ_v = 4(|v|²|q|² I − (q⊗v)(q⊗v)ᵀ), and with unit A and M
//   JᵀJ = 4(c I − U Uᵀ),  c = 2|q|²,  U = [q⊗A, q⊗M],
// inverted by the Woodbury identity with a 2×2: (cI − UUᵀ)⁻¹ = (I + U (cI − UᵀU)⁻¹ Uᵀ) / c.
// false when A ∥ M (the 2×2 is singular: heading is unobservable); the caller then takes the LDLT step.
// A and M must be unit: c assumes it.
bool solve_two_vector_normal_equations(const Quat& q, const Vec3& A, const Vec3& M, const Eigen::Vector4d& r,
                                       Eigen::Vector4d& step) noexcept {
  const Eigen::Vector4d u = times_pure(q, A), w = times_pure(q, M);
  const double c = 2.0 * q.squaredNorm();
  const double uu = c - u.squaredNorm(), ww = c - w.squaredNorm(), uw = -u.dot(w);  // cI − UᵀU
  const double det = uu * ww - uw * uw;
  if (!(det > 1e-12 * c * c)) return false;
  const double ur = u.dot(r), wr = w.dot(r);
  const double ku = (ww * ur - uw * wr) / det, kw = (uu * wr - uw * ur) / det;  // (cI − UᵀU)⁻¹ Uᵀ r
  step = (r + ku * u + kw * w) / (4.0 * c);
  return true;
}
}  // namespace

Quat gauss_newton(const Quat& seed, const Vec3& acc, const Vec3* mag, int iterations) noexcept {
  const Vec3 A = acc.normalized();
  // a zero sample (normalized() leaves it zero; a dead sensor, free fall) observes nothing: without
  // gravity the seed stands, without a field the step is the accelerometer's alone (the closed form
  // below needs two unit vectors, and the singular LDLT's step in the unobserved direction would shrink
  // the rest of it on renormalising)
  if (!(A.squaredNorm() > 0.5)) return seed;
  if (mag != nullptr && !(mag->squaredNorm() > 0.0)) mag = nullptr;
  const Vec3 M = mag != nullptr ? mag->normalized() : Vec3::Zero();
  // every iterate is unit (normalised after each step, the seed here), so R(q) is a rotation and the
  // field's reference below keeps its unit norm
  Eigen::Vector4d n = Eigen::Vector4d(seed.w(), seed.x(), seed.y(), seed.z()).normalized();
  for (int it = 0; it < iterations; ++it) {
    const Quat q(n(0), n(1), n(2), n(3));
    Eigen::Vector4d step;
    if (mag != nullptr) {
      // magnetic compensation: the reference is the measured field's own dip under the current iterate
      const Vec3 h = q * M;
      const Vec3 bref(0.0, std::sqrt(h.x() * h.x() + h.y() * h.y()), h.z());
      const Vec3 eps_acc = Vec3::UnitZ() - rotate_quadratic(q, A);
      const Vec3 eps_mag = bref - rotate_quadratic(q, M);
      // J = −[d(R A)/dq; d(R M)/dq] (6×4); Jᵀ eps summed over its two 3-row blocks without forming J
      const Eigen::Matrix<double, 3, 4> Ja = d_rotate_dq(q, A);
      const Eigen::Matrix<double, 3, 4> Jm = d_rotate_dq(q, M);
      const Eigen::Vector4d Jt_eps = -(Ja.transpose() * eps_acc + Jm.transpose() * eps_mag);
      if (!solve_two_vector_normal_equations(q, A, M, Jt_eps, step)) {
        const Eigen::Matrix4d JtJ = Ja.transpose() * Ja + Jm.transpose() * Jm;
        step = JtJ.ldlt().solve(Jt_eps);
      }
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
