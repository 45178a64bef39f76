#include <gtest/gtest.h>

#include "drivers/glove/sim/rigid_motion.h"

namespace hapticd::glove::sim {
namespace {

template <class F>
std::array<Pose, kStencil> stencil(F pose_at, double t, double h) {
  std::array<Pose, kStencil> X;
  for (int k = 0; k < kStencil; ++k) X[static_cast<size_t>(k)] = pose_at(t + (k - 2) * h);
  return X;
}

TEST(FrameMotion, CircularMotionHasCentripetalAcceleration) {
  // a frame carried on a circle of radius r at rate w, turning with it (like a point on a disc)
  const double r = 0.3, w = 2.0 * kPi * 1.5;
  auto pose_at = [&](double t) {
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(w * t, Vec3::UnitZ()).toRotationMatrix();
    X.translation() = Vec3(r * std::cos(w * t), r * std::sin(w * t), 1.0);
    return X;
  };
  for (double t : {0.0, 0.37, 1.91}) {
    const FrameMotion m = frame_motion(stencil(pose_at, t, kDefaultStencilStep_s), kDefaultStencilStep_s);
    const Vec3 p = m.p_W - Vec3(0, 0, 1.0);
    const Vec3 a_expect = -w * w * p;  // |a| = w²r = 26.6 m/s² toward the centre
    EXPECT_LT((m.a_W - a_expect).norm(), 1e-6) << m.a_W.transpose();
    EXPECT_NEAR(m.v_W.norm(), w * r, 1e-8);
    EXPECT_LT((m.w_F - Vec3(0, 0, w)).norm(), 1e-8);
  }
}

TEST(FrameMotion, BodyRateOfATumblingFrame) {
  // R(t) = Rz(a t)·Rx(b t): body rate = Rx(b t)ᵀ·(0,0,a) + (b,0,0)
  const double a = 1.3, b = -2.1;
  auto pose_at = [&](double t) {
    Pose X = Pose::Identity();
    X.linear() = (Eigen::AngleAxisd(a * t, Vec3::UnitZ()) * Eigen::AngleAxisd(b * t, Vec3::UnitX())).toRotationMatrix();
    return X;
  };
  const double t = 0.8;
  const FrameMotion m = frame_motion(stencil(pose_at, t, 1e-3), 1e-3);
  const Vec3 expect =
      Eigen::AngleAxisd(b * t, Vec3::UnitX()).toRotationMatrix().transpose() * Vec3(0, 0, a) + Vec3(b, 0, 0);
  EXPECT_LT((m.w_F - expect).norm(), 1e-9);
}

}  // namespace
}  // namespace hapticd::glove::sim
