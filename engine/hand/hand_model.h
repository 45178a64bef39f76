// The hand model of the seed paper (§III-A): metacarpals fixed in the palm; thumb TM and finger MCP
// joints with two DoF (flexion, abduction); thumb MCP/IP and finger PIP/DIP with one DoF; couplings
// DIP = 0.88·PIP (Eq. 4) and, when the thumb's distal phalanx carries no sensor, IP = 0.77·MCP (Eq. 5);
// Table I static limits; left and right hands; the glove's sensor layouts.
//
// Frames (both hands, all right-handed):
//   Palm P: origin at the midpoint of the distal wrist crease on the middle metacarpal axis;
//           x distal along MC3, z dorsal (out of the back of the hand), y = z × x. For a right hand y
//           points radial (toward the thumb); for a left hand y points ulnar. The left hand is the
//           mirror image of the right through the palm's x–z plane (y → −y).
//   Segment G (every phalanx, thumb metacarpal): origin at the segment's proximal joint, x along the
//           bone toward the fingertip, z dorsal, y = z × x (radial on a right hand). At the zero pose
//           (hand flat, fingers together) every finger segment is parallel to the palm frame.
//   Base B of a digit: the frame of its 2-DoF joint (thumb TM, finger MCP) at rest, fixed in the palm.
//
// Joint angles (radians inside, degrees only at the edges), same signs for both hands:
//   flexion  > 0 bends the digit toward the palm (a positive rotation about the segment's +y);
//            extension is negative flexion.
//   abduction > 0 moves the digit toward the radial side (toward the thumb; for the thumb: away from
//            the index, about the thumb base's dorsal axis). Right hand: +rotation about +z; left: about −z.
//   A 2-DoF joint is R_BG = Ry(flexion)·Rz(±abduction)·Rx(twist) ("flexion then abduction").
//
// Joint names follow OpenXR: a joint is named after the bone it is the base of (notes/hand.md §6):
//   thumb_metacarpal = TM, thumb_proximal = thumb MCP, thumb_distal = thumb IP,
//   <finger>_proximal = MCP, <finger>_intermediate = PIP, <finger>_distal = DIP.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "engine/core/finger.h"
#include "engine/core/glove_frame.h"
#include "engine/core/math.h"
#include "engine/hand/layouts.h"

namespace hapticd::hand {

// ---- joints -------------------------------------------------------------------------------------

// Per digit: the base joint's flexion and abduction, then the two 1-DoF joints.
enum class Dof : int { kBaseFlexion = 0, kBaseAbduction = 1, kMiddleFlexion = 2, kDistalFlexion = 3 };
inline constexpr int kDofsPerDigit = 4;
inline constexpr int kNumJoints = kNumFingers * kDofsPerDigit;  // 20 joint angles (+ palm quaternion = 24)

constexpr int joint_index(Finger f, Dof d) { return static_cast<int>(f) * kDofsPerDigit + static_cast<int>(d); }

// "index_proximal_flexion", "thumb_metacarpal_abduction", ... (OpenXR bone names, see header comment).
std::string_view joint_name(int joint);
// Anatomical name: "index_mcp_flexion", "thumb_tm_abduction", "index_pip_flexion", "thumb_ip_flexion".
std::string_view joint_anatomical_name(int joint);
// Joint index from either name; -1 if unknown.
int joint_from_name(std::string_view name);

// The 20 joint angles of one hand (rad). Indexed by joint_index(); signs in the header comment.
struct JointAngles {
  std::array<double, kNumJoints> rad{};

  double& operator()(Finger f, Dof d) { return rad[static_cast<size_t>(joint_index(f, d))]; }
  double operator()(Finger f, Dof d) const { return rad[static_cast<size_t>(joint_index(f, d))]; }
};

// ---- segments -----------------------------------------------------------------------------------

// The palm, then three moving segments per digit: thumb metacarpal/proximal/distal,
// finger proximal/intermediate/distal. Finger metacarpals are fixed in the palm.
inline constexpr int kSegmentsPerDigit = 3;
inline constexpr int kNumSegments = 1 + kNumFingers * kSegmentsPerDigit;  // 16
inline constexpr int kPalmSegment = 0;
constexpr int segment_index(Finger f, int k) { return 1 + static_cast<int>(f) * kSegmentsPerDigit + k; }
std::string_view segment_name(int segment);    // "palm", "thumb_metacarpal", "index_intermediate", ...
int segment_from_name(std::string_view name);  // -1 if unknown

// ---- geometry -----------------------------------------------------------------------------------

struct DigitGeometry {
  Vec3 p_P_cmc = Vec3::Zero();                       // base of the metacarpal (OpenXR *_METACARPAL joint); thumb: = TM
  Vec3 p_P_base = Vec3::Zero();                      // 2-DoF joint centre (thumb TM, finger MCP), palm frame, m
  Quat q_PB = Quat::Identity();                      // rest orientation of the digit base frame B in the palm
  std::array<double, kSegmentsPerDigit> length_m{};  // joint-to-joint; the last runs to the fingertip
  double metacarpal_radius_m = 0.0;                  // OpenXR radius at the metacarpal base
  std::array<double, kSegmentsPerDigit + 1> radius_m{};  // OpenXR radii at each segment base, then tip
};

// Static limits of one joint (rad): lo ≤ angle ≤ hi.
struct JointLimit {
  double lo = 0.0;
  double hi = 0.0;
};

// ---- sensor layouts -----------------------------------------------------------------------------

struct SensorSpec {
  int segment = kPalmSegment;    // the segment the sensor is strapped to
  Pose X_GS = Pose::Identity();  // sensor pose on that segment (segment frame G); rotation = mount
  bool on_device = false;        // mounted on a fingertip device instead of the glove fabric
};

struct SensorLayout {
  LayoutId id = LayoutId::kPaper12;
  int count = 0;
  std::array<SensorSpec, kMaxSensors> sensors{};
  // sensor index carried by each segment, -1 if the segment has no sensor.
  std::array<int, kNumSegments> sensor_of_segment{};
};

// Sensor i's mount on its segment, q_GS (the layout's nominal one, or the zero pose's calibration).
inline Quat sensor_mount(const SensorLayout& layout, int i) {
  return Quat(layout.sensors[static_cast<size_t>(i)].X_GS.linear());
}

// The sensor riding on finger f's fingertip device (SensorSpec::on_device), or -1 if the layout has none.
inline int device_sensor(const SensorLayout& layout, Finger f) {
  for (int i = 0; i < layout.count; ++i) {
    const SensorSpec& s = layout.sensors[static_cast<size_t>(i)];
    if (s.on_device && s.segment != kPalmSegment && (s.segment - 1) / kSegmentsPerDigit == static_cast<int>(f))
      return i;
  }
  return -1;
}

std::string_view layout_name(LayoutId id);  // kLayouts[id].name: "paper-12", "devices-11", ...
// Throws InputError for an unknown name.
LayoutId layout_from_name(std::string_view name);

// ---- the model ----------------------------------------------------------------------------------

struct HandParams {
  HandSide side = HandSide::kRight;
  double hand_length_m = 0.190;   // distal wrist crease to middle fingertip (notes §1)
  double hand_breadth_m = 0.085;  // across the MCPs
  LayoutId layout = LayoutId::kPaper12;
  // Explicit per-user lengths (m) override the anthropometric ones where > 0:
  // thumb {MC, PP, DP}, fingers {PP, MP, DP}.
  std::array<std::array<double, kSegmentsPerDigit>, kNumFingers> length_override_m{};
  double dip_pip_ratio = 0.88;  // Eq. (4)
  double ip_mcp_ratio = 0.77;   // Eq. (5), used when the thumb distal phalanx has no sensor
};

// Immutable once built. Build with make_hand_model(); calibration may replace lengths and mounts.
struct HandModel {
  HandSide side = HandSide::kRight;
  double hand_length_m = 0.190;
  double hand_breadth_m = 0.085;
  std::array<DigitGeometry, kNumFingers> digits{};
  std::array<JointLimit, kNumJoints> limits{};
  double dip_pip_ratio = 0.88;
  double ip_mcp_ratio = 0.77;
  bool thumb_ip_coupled = false;        // true when no sensor on the thumb distal phalanx
  Vec3 p_P_palm_centre = Vec3::Zero();  // OpenXR PALM joint (centre of the middle metacarpal)
  double palm_radius_m = 0.0;
  double wrist_radius_m = 0.0;
  SensorLayout layout{};
  // true when the joint is estimated from sensors (false: unsensed digit or coupled joint).
  std::array<bool, kNumJoints> joint_sensed{};

  double side_sign() const { return side == HandSide::kRight ? 1.0 : -1.0; }
};

// Throws InputError on non-positive sizes or lengths.
HandModel make_hand_model(const HandParams& params);

// Anthropometric default lengths (m) for a hand length (Buchholz et al. 1992 coefficients, notes §1).
std::array<std::array<double, kSegmentsPerDigit>, kNumFingers> default_lengths_m(double hand_length_m);

// Builds one of the paper's layouts for a hand (mount poses depend on the segment lengths).
SensorLayout make_layout(LayoutId id, const HandModel& model);

// Couplings (Eq. 4 always, Eq. 5 when model.thumb_ip_coupled): overwrite the coupled joints.
void apply_couplings(const HandModel& model, JointAngles& q);
// Clamps to Table I; sets bit j of *clamped_mask (if given) for every joint that was out of range.
void apply_limits(const HandModel& model, JointAngles& q, uint32_t* clamped_mask = nullptr);

// Mirror of a rotation through the palm's x–z plane (how the left hand relates to the right).
inline Quat mirror_xz(const Quat& q) { return Quat(q.w(), -q.x(), q.y(), -q.z()); }

}  // namespace hapticd::hand
