#include "engine/hand/hand_model.h"

#include <algorithm>

#include "engine/core/error.h"

namespace hapticd::hand {
namespace {

constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "thumb_metacarpal_flexion", "thumb_metacarpal_abduction", "thumb_proximal_flexion",      "thumb_distal_flexion",
    "index_proximal_flexion",   "index_proximal_abduction",   "index_intermediate_flexion",  "index_distal_flexion",
    "middle_proximal_flexion",  "middle_proximal_abduction",  "middle_intermediate_flexion", "middle_distal_flexion",
    "ring_proximal_flexion",    "ring_proximal_abduction",    "ring_intermediate_flexion",   "ring_distal_flexion",
    "little_proximal_flexion",  "little_proximal_abduction",  "little_intermediate_flexion", "little_distal_flexion",
};
constexpr std::array<std::string_view, kNumJoints> kJointAnatomical = {
    "thumb_tm_flexion",    "thumb_tm_abduction", "thumb_mcp_flexion",    "thumb_ip_flexion",   "index_mcp_flexion",
    "index_mcp_abduction", "index_pip_flexion",  "index_dip_flexion",    "middle_mcp_flexion", "middle_mcp_abduction",
    "middle_pip_flexion",  "middle_dip_flexion", "ring_mcp_flexion",     "ring_mcp_abduction", "ring_pip_flexion",
    "ring_dip_flexion",    "little_mcp_flexion", "little_mcp_abduction", "little_pip_flexion", "little_dip_flexion",
};
constexpr std::array<std::string_view, kNumSegments> kSegmentNames = {
    "palm",         "thumb_metacarpal", "thumb_proximal",      "thumb_distal",  "index_proximal", "index_intermediate",
    "index_distal", "middle_proximal",  "middle_intermediate", "middle_distal", "ring_proximal",  "ring_intermediate",
    "ring_distal",  "little_proximal",  "little_intermediate", "little_distal",
};

// Buchholz, Armstrong & Goldstein 1992 coefficients × hand length (notes §1): thumb {MC, PP, DP},
// fingers {PP, MP, DP}. Finger metacarpals come from the joint positions below.
constexpr std::array<std::array<double, kSegmentsPerDigit>, kNumFingers> kLengthCoeff = {{
    {0.251, 0.196, 0.158},
    {0.265, 0.143, 0.097},
    {0.277, 0.170, 0.108},
    {0.259, 0.165, 0.107},
    {0.206, 0.117, 0.093},
}};

// Joint positions (mm) for HL = 190, HB = 85, right hand (notes §1, estimates): x and z scale with
// hand length, y with hand breadth. Base = TM (thumb) or MCP.
struct RefJoints {
  double cmc[3];
  double base[3];
};
constexpr std::array<RefJoints, kNumFingers> kRefJoints_mm = {{
    {{13.0, 23.0, -10.0}, {13.0, 23.0, -10.0}},
    {{12.0, 21.0, -2.0}, {83.0, 21.0, -2.0}},
    {{14.0, 0.0, 0.0}, {85.0, 0.0, 0.0}},
    {{15.0, -20.0, -3.0}, {78.0, -20.0, -3.0}},
    {{19.0, -39.0, -7.0}, {75.0, -39.0, -7.0}},
}};

// Thumb base at rest (right hand), "numerically tuned" as in the paper: the metacarpal points 40°
// radial of the middle metacarpal, rolled 45° about its own axis so that flexion sweeps across the palm.
constexpr double kThumbSplay_rad = 40.0 * kRadPerDeg;
constexpr double kThumbRoll_rad = -45.0 * kRadPerDeg;

// Table I of the paper (deg): flexion, extension, abduction/adduction range (symmetric: ± range/2).
struct TableRow {
  double base_flex, base_ext, base_abd, mid_flex, mid_ext, dist_flex, dist_ext;
};
constexpr std::array<TableRow, kNumFingers> kTableI = {{
    {90, 15, 60, 80, 0, 80, 10},  // thumb: TM, MCP, IP
    {90, 40, 60, 110, 0, 90, 5},  // index: MCP, PIP, DIP
    {90, 40, 45, 110, 0, 90, 5},  // middle
    {90, 40, 45, 120, 0, 90, 5},  // ring
    {90, 40, 50, 135, 0, 90, 5},  // little
}};

// OpenXR radii (m) for HB = 85 mm: metacarpal base, then each segment base, then tip.
constexpr std::array<std::array<double, 5>, kNumFingers> kRadii = {{
    {0.014, 0.014, 0.011, 0.010, 0.009},
    {0.012, 0.010, 0.009, 0.008, 0.007},
    {0.012, 0.010, 0.009, 0.008, 0.007},
    {0.012, 0.010, 0.009, 0.008, 0.007},
    {0.011, 0.009, 0.008, 0.007, 0.006},
}};

Vec3 scaled(const double (&mm)[3], double sx, double sy, double sz, double side) {
  return Vec3(mm[0] * 1e-3 * sx, side * mm[1] * 1e-3 * sy, mm[2] * 1e-3 * sz);
}

SensorSpec phalanx_sensor(int segment, double length_m, double scale, bool on_device) {
  SensorSpec s;
  s.segment = segment;
  s.on_device = on_device;
  // On the back of the segment; a device lifts and moves the sensor toward the fingertip.
  s.X_GS = Pose::Identity();
  s.X_GS.translation() =
      on_device ? Vec3(0.6 * length_m, 0.0, 0.016 * scale) : Vec3(0.5 * length_m, 0.0, 0.008 * scale);
  return s;
}

}  // namespace

std::string_view joint_name(int joint) {
  return (joint >= 0 && joint < kNumJoints) ? kJointNames[static_cast<size_t>(joint)] : std::string_view("?");
}
std::string_view joint_anatomical_name(int joint) {
  return (joint >= 0 && joint < kNumJoints) ? kJointAnatomical[static_cast<size_t>(joint)] : std::string_view("?");
}
int joint_from_name(std::string_view name) {
  for (int j = 0; j < kNumJoints; ++j) {
    if (kJointNames[static_cast<size_t>(j)] == name || kJointAnatomical[static_cast<size_t>(j)] == name) return j;
  }
  return -1;
}
std::string_view segment_name(int segment) {
  return (segment >= 0 && segment < kNumSegments) ? kSegmentNames[static_cast<size_t>(segment)] : std::string_view("?");
}
int segment_from_name(std::string_view name) {
  for (int s = 0; s < kNumSegments; ++s) {
    if (kSegmentNames[static_cast<size_t>(s)] == name) return s;
  }
  return -1;
}

std::string_view layout_name(LayoutId id) {
  const auto i = static_cast<size_t>(id);
  return i < kLayouts.size() ? kLayouts[i].name : "?";
}

LayoutId layout_from_name(std::string_view name) {
  for (const LayoutDecl& l : kLayouts) {
    if (l.name == name) return l.id;
  }
  std::string expected;
  for (size_t i = 0; i < kLayouts.size(); ++i)
    expected += std::string(i == 0 ? "" : i + 1 == kLayouts.size() ? " or " : ", ") + kLayouts[i].name;
  throw InputError("unknown sensor layout '" + std::string(name) + "' (expected " + expected + ")");
}

std::array<std::array<double, kSegmentsPerDigit>, kNumFingers> default_lengths_m(double hand_length_m) {
  std::array<std::array<double, kSegmentsPerDigit>, kNumFingers> out{};
  for (size_t f = 0; f < kNumFingers; ++f) {
    for (size_t k = 0; k < kSegmentsPerDigit; ++k) out[f][k] = kLengthCoeff[f][k] * hand_length_m;
  }
  return out;
}

SensorLayout make_layout(LayoutId id, const HandModel& model) {
  SensorLayout L;
  L.id = id;
  L.sensor_of_segment.fill(-1);
  const double scale = model.hand_breadth_m / 0.085;
  auto add = [&](const SensorSpec& s) {
    L.sensor_of_segment[static_cast<size_t>(s.segment)] = L.count;
    L.sensors[static_cast<size_t>(L.count++)] = s;
  };
  SensorSpec palm;
  palm.segment = kPalmSegment;
  palm.X_GS.translation() = Vec3(0.5 * model.digits[2].p_P_base.x(), 0.0, 0.015 * scale);
  add(palm);

  const bool devices = layout_decl(id).fingertip_devices;
  const bool thumb_distal = id == LayoutId::kPaper12 || id == LayoutId::kPrototype6;
  const int fingers_sensed = (id == LayoutId::kPaper12 || id == LayoutId::kDevices11) ? kNumFingers : 2;
  const auto& th = model.digits[0].length_m;
  add(phalanx_sensor(segment_index(Finger::kThumb, 0), th[0], scale, false));
  // With devices the thumb's middle sensor rides on the device (paper §III-B).
  add(phalanx_sensor(segment_index(Finger::kThumb, 1), th[1], scale, devices));
  if (thumb_distal) add(phalanx_sensor(segment_index(Finger::kThumb, 2), th[2], scale, false));
  for (int f = 1; f < fingers_sensed; ++f) {
    const auto& len = model.digits[static_cast<size_t>(f)].length_m;
    add(phalanx_sensor(segment_index(static_cast<Finger>(f), 0), len[0], scale, false));
    add(phalanx_sensor(segment_index(static_cast<Finger>(f), 1), len[1], scale, devices));
  }
  return L;
}

HandModel make_hand_model(const HandParams& p) {
  if (!(p.hand_length_m > 0.05 && p.hand_length_m < 0.4) || !(p.hand_breadth_m > 0.03 && p.hand_breadth_m < 0.2)) {
    throw InputError("hand length/breadth out of range (length 0.05–0.4 m, breadth 0.03–0.2 m)");
  }
  HandModel m;
  m.side = p.side;
  m.hand_length_m = p.hand_length_m;
  m.hand_breadth_m = p.hand_breadth_m;
  m.dip_pip_ratio = p.dip_pip_ratio;
  m.ip_mcp_ratio = p.ip_mcp_ratio;
  const double s = m.side_sign();
  const double sx = p.hand_length_m / 0.190;
  const double sy = p.hand_breadth_m / 0.085;
  const auto len = default_lengths_m(p.hand_length_m);
  for (size_t f = 0; f < kNumFingers; ++f) {
    DigitGeometry& d = m.digits[f];
    d.p_P_cmc = scaled(kRefJoints_mm[f].cmc, sx, sy, sx, s);
    d.p_P_base = scaled(kRefJoints_mm[f].base, sx, sy, sx, s);
    for (size_t k = 0; k < kSegmentsPerDigit; ++k) {
      const double o = p.length_override_m[f][k];
      if (o < 0.0 || o > 0.2) throw InputError("explicit segment length out of range (0–0.2 m)");
      d.length_m[k] = o > 0.0 ? o : len[f][k];
    }
    d.metacarpal_radius_m = kRadii[f][0] * sy;
    for (size_t k = 0; k < 4; ++k) d.radius_m[k] = kRadii[f][k + 1] * sy;
  }
  const Quat q_thumb_right =
      Quat(Eigen::AngleAxisd(kThumbSplay_rad, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(kThumbRoll_rad, Vec3::UnitX()));
  m.digits[0].q_PB = s > 0 ? q_thumb_right : mirror_xz(q_thumb_right);

  const double r = kRadPerDeg;
  for (size_t f = 0; f < kNumFingers; ++f) {
    const TableRow& t = kTableI[f];
    const auto F = static_cast<Finger>(f);
    m.limits[static_cast<size_t>(joint_index(F, Dof::kBaseFlexion))] = {-t.base_ext * r, t.base_flex * r};
    m.limits[static_cast<size_t>(joint_index(F, Dof::kBaseAbduction))] = {-0.5 * t.base_abd * r, 0.5 * t.base_abd * r};
    m.limits[static_cast<size_t>(joint_index(F, Dof::kMiddleFlexion))] = {-t.mid_ext * r, t.mid_flex * r};
    m.limits[static_cast<size_t>(joint_index(F, Dof::kDistalFlexion))] = {-t.dist_ext * r, t.dist_flex * r};
  }
  m.p_P_palm_centre = 0.5 * (m.digits[2].p_P_cmc + m.digits[2].p_P_base);
  m.palm_radius_m = 0.030 * sy;
  m.wrist_radius_m = 0.025 * sy;

  m.layout = make_layout(p.layout, m);
  const auto has = [&](Finger f, int k) {
    return m.layout.sensor_of_segment[static_cast<size_t>(segment_index(f, k))] >= 0;
  };
  m.thumb_ip_coupled = !has(Finger::kThumb, 2);
  for (int f = 0; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    const bool base = has(F, 0);
    const bool mid = base && has(F, 1);
    m.joint_sensed[static_cast<size_t>(joint_index(F, Dof::kBaseFlexion))] = base;
    m.joint_sensed[static_cast<size_t>(joint_index(F, Dof::kBaseAbduction))] = base;
    m.joint_sensed[static_cast<size_t>(joint_index(F, Dof::kMiddleFlexion))] = mid;
    m.joint_sensed[static_cast<size_t>(joint_index(F, Dof::kDistalFlexion))] = mid && has(F, 2);
  }
  return m;
}

void apply_couplings(const HandModel& model, JointAngles& q) {
  for (int f = 1; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    q(F, Dof::kDistalFlexion) = model.dip_pip_ratio * q(F, Dof::kMiddleFlexion);
  }
  if (model.thumb_ip_coupled) {
    q(Finger::kThumb, Dof::kDistalFlexion) = model.ip_mcp_ratio * q(Finger::kThumb, Dof::kMiddleFlexion);
  }
}

void apply_limits(const HandModel& model, JointAngles& q, uint32_t* clamped_mask) {
  uint32_t mask = 0;
  for (size_t j = 0; j < kNumJoints; ++j) {
    const JointLimit& L = model.limits[j];
    const double v = std::clamp(q.rad[j], L.lo, L.hi);
    if (v != q.rad[j]) mask |= 1u << j;
    q.rad[j] = v;
  }
  if (clamped_mask) *clamped_mask = mask;
}

}  // namespace hapticd::hand
