// Velocity and acceleration of a rigid frame from its pose trajectory, by fourth-order central
// differences over a five-point stencil (t−2h … t+2h). The trajectory comes from the hand's forward
// kinematics, which has no analytic derivatives; at h = 1 ms the truncation error of a few-hertz
// finger motion is below 1e-6 (rad/s, m/s²) and rounding stays near 1e-9.
#pragma once

#include <array>

#include "engine/core/math.h"

namespace hapticd::glove::sim {

inline constexpr int kStencil = 5;  // samples at t + (k − 2)·h, k = 0…4
inline constexpr double kDefaultStencilStep_s = 1e-3;

struct FrameMotion {
  Mat3 R_WF = Mat3::Identity();  // orientation at t
  Vec3 p_W = Vec3::Zero();       // origin position at t
  Vec3 v_W = Vec3::Zero();       // origin velocity
  Vec3 a_W = Vec3::Zero();       // origin acceleration (without gravity)
  Vec3 w_F = Vec3::Zero();       // angular velocity in the frame's own axes (what a gyroscope reads)
};

// X[k] = pose of frame F in W at t + (k − 2)·h.
inline FrameMotion frame_motion(const std::array<Pose, kStencil>& X, double h) noexcept {
  FrameMotion m;
  const Pose& X0 = X[2];
  m.R_WF = X0.linear();
  m.p_W = X0.translation();
  const double d1 = 1.0 / (12.0 * h);
  const double d2 = 1.0 / (12.0 * h * h);
  m.v_W = (X[0].translation() - 8.0 * X[1].translation() + 8.0 * X[3].translation() - X[4].translation()) * d1;
  m.a_W = (-X[0].translation() + 16.0 * X[1].translation() - 30.0 * X0.translation() + 16.0 * X[3].translation() -
           X[4].translation()) *
          d2;
  const Mat3 Rdot = (X[0].linear() - 8.0 * X[1].linear() + 8.0 * X[3].linear() - X[4].linear()) * d1;
  const Mat3 W = m.R_WF.transpose() * Rdot;  // skew(w_F) up to O(h⁴)
  m.w_F = Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) * 0.5;
  return m;
}

}  // namespace hapticd::glove::sim
