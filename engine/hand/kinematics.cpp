#include "engine/hand/kinematics.h"

namespace hapticd::hand {
namespace {

// The OpenXR joints in XR_HAND_JOINT_*_EXT order, each with its parent along the hand's bones (rt/tf's
// chains): palm -> wrist, palm -> <digit>_metacarpal -> ... -> <digit>_tip. The palm's parent is the world (-1).
struct XrJointEntry {
  std::string_view name;
  int parent;
};
constexpr std::array<XrJointEntry, kNumXrJoints> kXrJoints = {{
    {"palm", -1},
    {"wrist", kXrPalm},
    {"thumb_metacarpal", kXrPalm},
    {"thumb_proximal", 2},  // thumb_metacarpal
    {"thumb_distal", 3},    // thumb_proximal
    {"thumb_tip", 4},       // thumb_distal
    {"index_metacarpal", kXrPalm},
    {"index_proximal", 6},      // index_metacarpal
    {"index_intermediate", 7},  // index_proximal
    {"index_distal", 8},        // index_intermediate
    {"index_tip", 9},           // index_distal
    {"middle_metacarpal", kXrPalm},
    {"middle_proximal", 11},      // middle_metacarpal
    {"middle_intermediate", 12},  // middle_proximal
    {"middle_distal", 13},        // middle_intermediate
    {"middle_tip", 14},           // middle_distal
    {"ring_metacarpal", kXrPalm},
    {"ring_proximal", 16},      // ring_metacarpal
    {"ring_intermediate", 17},  // ring_proximal
    {"ring_distal", 18},        // ring_intermediate
    {"ring_tip", 19},           // ring_distal
    {"little_metacarpal", kXrPalm},
    {"little_proximal", 21},      // little_metacarpal
    {"little_intermediate", 22},  // little_proximal
    {"little_distal", 23},        // little_intermediate
    {"little_tip", 24},           // little_distal
}};
// Each parent comes before its child, so following parents always ends at the world.
constexpr bool parents_come_first() {
  for (int j = 0; j < kNumXrJoints; ++j)
    if (kXrJoints[static_cast<size_t>(j)].parent >= j) return false;
  return true;
}
static_assert(parents_come_first());

Quat rot_y(double a) { return Quat(std::cos(0.5 * a), 0.0, std::sin(0.5 * a), 0.0); }
Quat rot_z(double a) { return Quat(std::cos(0.5 * a), 0.0, 0.0, std::sin(0.5 * a)); }

// OpenXR joint frame of a segment frame: columns −y, z, −x (see q_G_xr), without a quaternion round trip.
Pose xr_pose(const Pose& X_PG) {
  Pose X = Pose::Identity();
  X.linear().col(0) = -X_PG.linear().col(1);
  X.linear().col(1) = X_PG.linear().col(2);
  X.linear().col(2) = -X_PG.linear().col(0);
  X.translation() = X_PG.translation();
  return X;
}

Pose make_pose(const Quat& q, const Vec3& p) {
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p;
  return X;
}

}  // namespace

std::string_view xr_joint_name(int joint) {
  return (joint >= 0 && joint < kNumXrJoints) ? kXrJoints[static_cast<size_t>(joint)].name : std::string_view("?");
}

int xr_parent_joint(int joint) {
  return (joint >= 0 && joint < kNumXrJoints) ? kXrJoints[static_cast<size_t>(joint)].parent : -1;
}

Quat q_G_xr() {
  Mat3 R;
  R.col(0) = -Vec3::UnitY();
  R.col(1) = Vec3::UnitZ();
  R.col(2) = -Vec3::UnitX();
  return Quat(R);
}

Quat base_joint_rotation(const HandModel& model, double flex_rad, double abd_rad) {
  return rot_y(flex_rad) * rot_z(model.side_sign() * abd_rad);
}

namespace {
// The digits' chains: segment frames and fingertips in P.
void segment_chain(const HandModel& model, const JointAngles& q, HandPose& out) {
  out.X_PG[kPalmSegment] = Pose::Identity();
  for (int f = 0; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    const DigitGeometry& d = model.digits[static_cast<size_t>(f)];
    // chain in quaternion/vector form (cheap), converted to poses once per segment
    Quat q_PG = d.q_PB * base_joint_rotation(model, q(F, Dof::kBaseFlexion), q(F, Dof::kBaseAbduction));
    Vec3 p_PG = d.p_P_base;
    const int seg0 = segment_index(F, 0);
    out.X_PG[static_cast<size_t>(seg0)] = make_pose(q_PG, p_PG);
    for (int k = 1; k < kSegmentsPerDigit; ++k) {
      p_PG += q_PG * Vec3(d.length_m[static_cast<size_t>(k - 1)], 0.0, 0.0);
      const double flex = k == 1 ? q(F, Dof::kMiddleFlexion) : q(F, Dof::kDistalFlexion);
      q_PG = q_PG * rot_y(flex);
      out.X_PG[static_cast<size_t>(seg0 + k)] = make_pose(q_PG, p_PG);
    }
    p_PG += q_PG * Vec3(d.length_m[kSegmentsPerDigit - 1], 0.0, 0.0);
    out.X_P_tip[static_cast<size_t>(f)] = make_pose(q_PG, p_PG);
  }
}

// The OpenXR joints in P, from the segment frames segment_chain filled.
void xr_joints(const HandModel& model, HandPose& out) {
  const Quat q_xr = q_G_xr();
  out.X_P_xr[kXrWrist] = xr_pose(Pose::Identity());
  out.X_P_xr[kXrPalm] = out.X_P_xr[kXrWrist];
  out.X_P_xr[kXrPalm].translation() = model.p_P_palm_centre;
  out.xr_radius_m[kXrPalm] = model.palm_radius_m;
  out.xr_radius_m[kXrWrist] = model.wrist_radius_m;
  for (int f = 0; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    const DigitGeometry& d = model.digits[static_cast<size_t>(f)];
    const int seg0 = segment_index(F, 0);
    const int x0 = xr_first_joint(F);
    int xi = x0;
    if (F != Finger::kThumb) {
      // finger metacarpal: from CMC toward MCP
      const Vec3 dir = (d.p_P_base - d.p_P_cmc).normalized();
      const Quat q_PM = Quat::FromTwoVectors(d.q_PB * Vec3::UnitX(), dir) * d.q_PB;
      out.X_P_xr[static_cast<size_t>(xi)] = make_pose(q_PM * q_xr, d.p_P_cmc);
      out.xr_radius_m[static_cast<size_t>(xi)] = d.metacarpal_radius_m;
      ++xi;
    }
    for (int k = 0; k < kSegmentsPerDigit; ++k, ++xi) {
      out.X_P_xr[static_cast<size_t>(xi)] = xr_pose(out.X_PG[static_cast<size_t>(seg0 + k)]);
      out.xr_radius_m[static_cast<size_t>(xi)] = d.radius_m[static_cast<size_t>(k)];
    }
    out.X_P_xr[static_cast<size_t>(xi)] = xr_pose(out.X_P_tip[static_cast<size_t>(f)]);
    out.xr_radius_m[static_cast<size_t>(xi)] = d.radius_m[kSegmentsPerDigit];
  }
}

void place_segments_in_world(const Pose& X_WP, HandPose& out) {
  out.X_WP = X_WP;
  for (size_t s = 0; s < kNumSegments; ++s) out.X_WG[s] = X_WP * out.X_PG[s];
  for (size_t f = 0; f < kNumFingers; ++f) {
    out.X_W_tip[f] = X_WP * out.X_P_tip[f];
    out.p_W_tip[f] = out.X_W_tip[f].translation();
  }
}
}  // namespace

void forward_kinematics(const HandModel& model, const JointAngles& q, HandPose& out) {
  segment_chain(model, q, out);
  xr_joints(model, out);
}

void place_in_world(const Pose& X_WP, HandPose& out) {
  place_segments_in_world(X_WP, out);
  for (size_t j = 0; j < kNumXrJoints; ++j) out.X_W_xr[j] = X_WP * out.X_P_xr[j];
}

void forward_kinematics(const HandModel& model, const JointAngles& q, const Pose& X_WP, HandPose& out) {
  forward_kinematics(model, q, out);
  place_in_world(X_WP, out);
}

void segment_kinematics(const HandModel& model, const JointAngles& q, const Pose& X_WP, HandPose& out) {
  segment_chain(model, q, out);
  place_segments_in_world(X_WP, out);
}

Vec3 fingertip_P(const HandModel& model, const JointAngles& q, Finger F) {
  const DigitGeometry& d = model.digits[static_cast<size_t>(F)];
  Quat q_PG = d.q_PB * base_joint_rotation(model, q(F, Dof::kBaseFlexion), q(F, Dof::kBaseAbduction));
  Vec3 p = d.p_P_base + q_PG * Vec3(d.length_m[0], 0.0, 0.0);
  q_PG = q_PG * rot_y(q(F, Dof::kMiddleFlexion));
  p += q_PG * Vec3(d.length_m[1], 0.0, 0.0);
  q_PG = q_PG * rot_y(q(F, Dof::kDistalFlexion));
  p += q_PG * Vec3(d.length_m[2], 0.0, 0.0);
  return p;
}

}  // namespace hapticd::hand
