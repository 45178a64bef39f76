#include "engine/hand/joint_filter.h"

#include <algorithm>
#include <cmath>

#include "engine/hand/joints.h"

namespace hapticd::hand {
namespace {

// "Up" (−gravity) in frame F: R_WFᵀ ẑ. From the filters' inclination only: no heading in it.
Vec3 up_in(const Quat& q_WF) { return q_WF.conjugate() * Vec3::UnitZ(); }

Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}
Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

// One joint in its coordinates: a hinge about y (n = 1: θ) or a base joint Ry(f)·Rz(σa) (n = 2: f, a).
struct Joint {
  int n = 1;
  double sigma = 1.0;  // +1 right hand, −1 left (the abduction's sign, kinematics.h)
  double* x[2] = {nullptr, nullptr};

  Mat3 R() const { return n == 1 ? rot_y(*x[0]) : Mat3(rot_y(*x[0]) * rot_z(sigma * *x[1])); }

  // x += the rotation rate over the tick (w_parent, w_child: increments in their own frames)
  void predict(const Vec3& w_parent, const Vec3& w_child) const {
    const Vec3 w_rel = w_child - R().transpose() * w_parent;
    if (n == 1) {
      *x[0] += w_rel.y();
      return;
    }
    const double a = sigma * *x[1];
    *x[0] += std::sin(a) * w_rel.x() + std::cos(a) * w_rel.y();
    *x[1] += sigma * w_rel.z();
  }

  // A hinge child's mount, learnt from motion: the child may turn relative to its parent only about y,
  // so the x and z components of the relative rate are the child frame's misalignment. A turn e of the
  // child frame (G'' = G'·Exp(e)) changes its rate by ω × e; a normalised least-mean-squares step of
  // `gain` on e_x and e_z (e_y is the angle's own offset, which the zero pose fixed). Returns the turn.
  // (The same step on a base joint's twist made every layout worse in bench tracking: it is not taken.)
  Vec3 hinge_axis_step(const Vec3& w_parent_rad_s, const Vec3& w_child_rad_s, double gain,
                       double rate_floor_rad_s) const {
    const Vec3 w_rel = w_child_rad_s - R().transpose() * w_parent_rad_s;
    // d(ω_rel)_x / de_z = ω_y and d(ω_rel)_z / de_x = −ω_y (rows x, z of [ω_child]×)
    const double wy = w_child_rad_s.y(), floor2 = rate_floor_rad_s * rate_floor_rad_s;
    return {gain * wy * w_rel.z() / (wy * wy + floor2), 0.0, -gain * wy * w_rel.x() / (wy * wy + floor2)};
  }

  // A damped Gauss-Newton step of `gain` toward h(x) = R(x)ᵀ up_parent = up_child. Returns the smallest
  // eigenvalue of JᵀJ (how well gravity observes the joint).
  double correct(const Vec3& up_parent, const Vec3& up_child, double gain, double damping) const {
    const Mat3 Ry = rot_y(*x[0]);
    const Vec3 u = Ry.transpose() * up_parent;  // up in the frame after flexion
    if (n == 1) {
      const Vec3 J = -Vec3::UnitY().cross(u);
      const double jj = J.squaredNorm();
      *x[0] += gain * J.dot(up_child - u) / (jj + damping);
      return jj;
    }
    const Mat3 Rz = rot_z(sigma * *x[1]);
    const Vec3 h = Rz.transpose() * u;
    const Vec3 Jf = -(Rz.transpose() * Vec3::UnitY().cross(u));
    const Vec3 Ja = -sigma * Vec3::UnitZ().cross(h);
    const Vec3 r = up_child - h;
    const double a11 = Jf.squaredNorm(), a12 = Jf.dot(Ja), a22 = Ja.squaredNorm();
    const double b1 = Jf.dot(r), b2 = Ja.dot(r);
    const double d11 = a11 + damping, d22 = a22 + damping;
    const double det = d11 * d22 - a12 * a12;
    if (det > 0.0) {
      *x[0] += gain * (d22 * b1 - a12 * b2) / det;
      *x[1] += gain * (d11 * b2 - a12 * b1) / det;
    }
    const double tr = a11 + a22, disc = std::sqrt(std::max(0.0, tr * tr - 4.0 * (a11 * a22 - a12 * a12)));
    return 0.5 * (tr - disc);
  }
};

}  // namespace

void joint_filter_step(const HandModel& model, const JointFilterParams& p, const Quat* q_WS, const Vec3* w_S_rad,
                       uint32_t mag_clean_mask, double dt_s, JointFilterState& st) noexcept {
  const SensorLayout& L = model.layout;
  st.singular_mask = 0;
  st.followed_mask = 0;
  if (L.count == 0 || L.sensors[0].segment != kPalmSegment) return;
  const bool start = !st.started;
  const bool rates = !start && dt_s > 0.0;
  const double k_gravity = start ? 1.0 : std::clamp(dt_s / p.gravity_tau_s, 0.0, 1.0);
  const double k_axis = rates ? std::clamp(dt_s / p.axis_tau_s, 0.0, 1.0) : 0.0;
  const double k_follow = rates ? std::clamp(dt_s / p.follow_tau_s, 0.0, 1.0) : 0.0;
  const double k_reference = rates && p.reference_tau_s > 0.0 ? std::clamp(dt_s / p.reference_tau_s, 0.0, 1.0) : 0.0;
  const double sigma = model.side_sign();
  if (start) st.q = {};
  st.sensed_joint_mask = 0;

  // the same joints from the filters' orientations, heading included (joints.h): the reference
  measure_joints(model, q_WS, st.q_orientation, st.q_WP_orientation, st.diag_orientation);

  const Quat q_GS_palm = sensor_mount(model.layout, 0);
  const Quat q_WP = q_WS[0] * q_GS_palm.conjugate();
  const Vec3 w_P = q_GS_palm * w_S_rad[0];
  for (int f = 0; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    const DigitGeometry& d = model.digits[static_cast<size_t>(f)];
    Vec3 up_parent = up_in(q_WP * d.q_PB);  // the digit's base frame B first
    Vec3 w_parent = d.q_PB.conjugate() * w_P;
    int parent = 0;  // the palm's sensor
    for (int k = 0; k < kSegmentsPerDigit; ++k) {
      const int s = L.sensor_of_segment[static_cast<size_t>(segment_index(F, k))];
      if (s < 0) break;  // an unsensed segment ends what the chain can say
      const auto ss = static_cast<size_t>(s);
      const Quat q_GS = sensor_mount(model.layout, s);
      if (q_GS.coeffs() != st.mount_seen[ss].coeffs()) {  // a new mount (calibration): learn anew
        st.mount_seen[ss] = q_GS;
        st.q_axis[ss] = Quat::Identity();
      }
      const Quat q_SG = q_GS.conjugate() * st.q_axis[ss];
      const Vec3 up_child = up_in(q_WS[s] * q_SG);
      const Vec3 w_child = q_SG.conjugate() * w_S_rad[s];
      Joint j;
      j.sigma = sigma;
      int first = 0;
      if (k == 0) {
        j.n = 2;
        first = joint_index(F, Dof::kBaseFlexion);
        j.x[0] = &st.q.rad[static_cast<size_t>(first)];
        j.x[1] = &st.q(F, Dof::kBaseAbduction);
      } else {
        first = joint_index(F, k == 1 ? Dof::kMiddleFlexion : Dof::kDistalFlexion);
        j.x[0] = &st.q.rad[static_cast<size_t>(first)];
      }
      for (int i = 0; i < j.n; ++i) st.sensed_joint_mask |= 1u << (first + i);
      if (rates && w_parent.norm() < p.max_increment_rad && w_child.norm() < p.max_increment_rad) {
        j.predict(w_parent, w_child);
        if (j.n == 1 && k_axis > 0.0) {
          const Vec3 e = j.hinge_axis_step(w_parent / dt_s, w_child / dt_s, k_axis, p.axis_rate_floor_rad_s);
          Quat& q_axis = st.q_axis[ss];
          q_axis = (q_axis * Quat(1.0, 0.5 * e.x(), 0.5 * e.y(), 0.5 * e.z())).normalized();
          if (2.0 * std::acos(std::min(1.0, std::abs(q_axis.w()))) > p.max_axis_rad) q_axis = Quat::Identity();
        }
      }
      // both fields clean on a layout whose fingers carry no device: the orientations are the better joints
      const bool follow = rates && p.follow_clean && (mag_clean_mask >> s & 1u) && (mag_clean_mask >> parent & 1u);
      double observability = 0.0;
      for (int it = 0; it < (start ? 20 : 1); ++it)
        observability = j.correct(up_parent, up_child, follow ? 0.0 : k_gravity, start ? 1e-3 : p.damping);
      if (observability < p.min_observability) st.singular_mask |= 1u << s;
      if (follow) st.followed_mask |= 1u << s;
      const double k_ref = follow ? k_follow : k_reference;
      for (int i = 0; i < j.n; ++i) *j.x[i] += k_ref * (st.q_orientation.rad[static_cast<size_t>(first + i)] - *j.x[i]);
      parent = s;
      up_parent = up_child;
      w_parent = w_child;
    }
  }
  st.started = true;
}

JointFilterParams joint_filter_params(LayoutId layout) {
  JointFilterParams p;
  p.follow_clean = !layout_decl(layout).fingertip_devices;
  return p;
}

}  // namespace hapticd::hand
