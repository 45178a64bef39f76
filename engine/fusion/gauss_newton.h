// Comotti's Gauss-Newton observation of orientation from one accelerometer and one magnetometer sample
// (D. Comotti, "Orientation estimation based on Gauss-Newton method and implementation of a quaternion
// complementary filter", 2011; MATLAB GaussNewtonMethod.m/ComputeJacobian.m, after Marins et al. 2001).
// Shared by gn-cf and ekf.
//
// The equations are the report's (notes/orientation.md §4), written for the ENU world frame: the
// report's earth frame has the horizontal field on x (north-west-up); here the field's horizontal part
// is on y (north), i.e. y_e = [0 0 1 0 bn bu]. This is the same algorithm in a world frame rotated 90°
// about z, so no conversion of the output is needed. The Jacobian does not depend on y_e.
#pragma once

#include "engine/core/math.h"

namespace hapticd::fusion {

// d(R(q) v)/dq for q = (w, x, y, z) (unnormalised quadratic form R, body → earth); 3×4, columns w x y z.
Eigen::Matrix<double, 3, 4> d_rotate_dq(const Quat& q, const Vec3& v) noexcept;

// Gauss-Newton from the seed q (the previous filtered estimate, which stops the q/−q flip after large
// accelerations), `iterations` steps. acc and mag need not be normalised. The magnetic reference is
// recomputed from the current iterate each step (the report's magnetic distortion compensation).
// With mag == nullptr only the gravity rows are used and the minimum-norm step is taken (heading stays).
// A zero (or non-finite) field sample counts as none; a zero (or non-finite) accelerometer sample
// observes nothing and the seed is returned.
Quat gauss_newton(const Quat& seed, const Vec3& acc, const Vec3* mag, int iterations) noexcept;

}  // namespace hapticd::fusion
