// The Gauss-Newton observation (gauss_newton.h) against the report's own formulation written out here:
// the 6×4 Jacobian stacked, its normal equations solved by Eigen's pivoting LDLT. The engine solves the
// same equations in closed form (Woodbury with a 2×2; it is on every tick for every sensor), so the two
// must agree to rounding, converge to the true orientation, and fall back where the closed form does not
// hold (A ∥ M, a zero vector).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/fusion/gauss_newton.h"

namespace hapticd::fusion {
namespace {

// The report's iteration as it reads (Comotti 2011, notes/orientation.md §4), with the ENU reference.
Quat reference_gauss_newton(const Quat& seed, const Vec3& acc, const Vec3& mag, int iterations) {
  const Vec3 A = acc.normalized();
  const Vec3 M = mag.normalized();
  Eigen::Vector4d n(seed.w(), seed.x(), seed.y(), seed.z());
  for (int it = 0; it < iterations; ++it) {
    const Quat q(n(0), n(1), n(2), n(3));
    const Mat3 R = q.normalized().toRotationMatrix();
    const Vec3 h = R * M;
    const Vec3 bref = Vec3(0.0, std::hypot(h.x(), h.y()), h.z()).normalized();
    Eigen::Matrix<double, 6, 1> eps;
    eps.head<3>() = Vec3::UnitZ() - R * A;
    eps.tail<3>() = bref - R * M;
    Eigen::Matrix<double, 6, 4> J;
    J.topRows<3>() = -d_rotate_dq(q, A);
    J.bottomRows<3>() = -d_rotate_dq(q, M);
    const Eigen::Matrix4d JtJ = J.transpose() * J;
    n -= JtJ.ldlt().solve(J.transpose() * eps);
    n.normalize();
  }
  return Quat(n(0), n(1), n(2), n(3));
}

double angle_deg(const Quat& a, const Quat& b) {
  return std::abs(a.angularDistance(b)) * 180.0 / 3.14159265358979323846;
}

Quat random_quat(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Quat(g(rng), g(rng), g(rng), g(rng)).normalized();
}

const Vec3 kField_uT(0.0, 20.0, -40.0);  // ENU: north on y, dip downwards

TEST(GaussNewton, AgreesWithTheReportsLdltFormulationToRounding) {
  std::mt19937 rng(3);
  std::normal_distribution<double> tilt(0.0, 0.3);
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const Quat truth = random_quat(rng);
    // seed up to ≈ 30° away, as after a fast motion
    const Quat off(Eigen::AngleAxisd(std::abs(tilt(rng)), Vec3(tilt(rng), tilt(rng), 1.0).normalized()));
    const Quat seed = (off * truth).normalized();
    const Vec3 acc = truth.conjugate() * Vec3(0, 0, 9.81);
    const Vec3 mag = truth.conjugate() * kField_uT;
    for (int iterations : {1, 3}) {
      const Quat fast = gauss_newton(seed, acc, &mag, iterations);
      const Quat ref = reference_gauss_newton(seed, acc, mag, iterations);
      worst = std::max(worst, (fast.coeffs() - ref.coeffs()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(GaussNewton, IterationsConvergeToTheTrueOrientation) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Quat truth = random_quat(rng);
    const Quat seed = (Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized())) * truth).normalized();
    const Vec3 acc = truth.conjugate() * Vec3(0, 0, 9.81);
    const Vec3 mag = truth.conjugate() * kField_uT;
    // 23° off: three iterations (the filters' default) leave about half a degree, ten converge
    EXPECT_LT(angle_deg(gauss_newton(seed, acc, &mag, 3), truth), 1.0) << "trial " << trial;
    EXPECT_LT(angle_deg(gauss_newton(seed, acc, &mag, 10), truth), 0.01) << "trial " << trial;
  }
}

TEST(GaussNewton, AFieldAlongGravityFallsBackAndStaysFinite) {
  // mag ∥ acc: heading is unobservable and the normal equations are singular; the step must neither
  // blow up nor return a NaN
  const Quat truth(Eigen::AngleAxisd(0.3, Vec3(0.2, 1.0, 0.1).normalized()));
  const Vec3 acc = truth.conjugate() * Vec3(0, 0, 9.81);
  const Vec3 mag = truth.conjugate() * Vec3(0, 0, -40.0);
  const Quat q = gauss_newton(Quat::Identity(), acc, &mag, 3);
  ASSERT_TRUE(q.coeffs().allFinite());
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  // gravity is still observed: the estimate's up is the truth's up
  EXPECT_LT(((q * acc.normalized()) - Vec3::UnitZ()).norm(), 0.05);
}

TEST(GaussNewton, AZeroSampleObservesNothing) {
  // a dead magnetometer reads zeros: the step is the accelerometer's alone, bit for bit (the closed form
  // assumes two unit vectors and the singular LDLT shrinks the step: both left several degrees of tilt
  // from 20°); a zero accelerometer (free fall) leaves the seed
  std::mt19937 rng(5);
  const Vec3 zero = Vec3::Zero();
  for (int trial = 0; trial < 50; ++trial) {
    const Quat truth = random_quat(rng);
    const Quat seed = (Quat(Eigen::AngleAxisd(0.35, Vec3(1, -2, 0).normalized())) * truth).normalized();
    const Vec3 acc = truth.conjugate() * Vec3(0, 0, 9.81);
    const Vec3 mag = truth.conjugate() * kField_uT;
    const Quat without_field = gauss_newton(seed, acc, nullptr, 1);
    const Quat q = gauss_newton(seed, acc, &zero, 1);
    EXPECT_EQ(q.coeffs(), without_field.coeffs()) << "trial " << trial;
    EXPECT_LT(((q * acc.normalized()) - Vec3::UnitZ()).norm(), 1e-6) << "trial " << trial;  // from 20°
    EXPECT_EQ(gauss_newton(seed, zero, &mag, 3).coeffs(), seed.coeffs()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace hapticd::fusion
