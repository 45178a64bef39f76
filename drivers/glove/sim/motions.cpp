#include "drivers/glove/sim/motions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "drivers/glove/sim/rng.h"
#include "engine/core/error.h"
#include "engine/hand/kinematics.h"

namespace hapticd::glove::sim {

using hand::Dof;
using hand::JointAngles;

double smootherstep7(double x) noexcept {
  x = std::clamp(x, 0.0, 1.0);
  const double x2 = x * x;
  return x2 * x2 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)));
}

namespace {

constexpr double kDeg = kRadPerDeg;

// A motion given by a function of time.
class FnMotion final : public Motion {
 public:
  FnMotion(double duration, std::function<void(double, MotionSample&)> f) : duration_(duration), f_(std::move(f)) {}
  double duration_s() const noexcept override { return duration_; }
  void sample(double t, MotionSample& out) const noexcept override { f_(std::clamp(t, 0.0, duration_), out); }

 private:
  double duration_;
  std::function<void(double, MotionSample&)> f_;
};

MotionPtr fn_motion(double duration, std::function<void(double, MotionSample&)> f) {
  return std::make_shared<FnMotion>(duration, std::move(f));
}

Pose palm_rest(const MotionParams& p) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(deg_to_rad(p.heading_deg), Vec3::UnitZ()).toRotationMatrix();
  X.translation() = p.p_W_palm;
  return X;
}

void couple_dip(JointAngles& q) {
  for (int f = 1; f < kNumFingers; ++f)
    q(static_cast<Finger>(f), Dof::kDistalFlexion) = 0.88 * q(static_cast<Finger>(f), Dof::kMiddleFlexion);
}

JointAngles lerp(const JointAngles& a, const JointAngles& b, double w) {
  JointAngles q;
  for (size_t j = 0; j < q.rad.size(); ++j) q.rad[j] = a.rad[j] + w * (b.rad[j] - a.rad[j]);
  return q;
}

void blend(const MotionSample& a, const MotionSample& b, double w, MotionSample& out) {
  const Quat qa(a.X_WP.linear()), qb(b.X_WP.linear());
  out.X_WP = Pose::Identity();
  out.X_WP.linear() = qa.slerp(w, qb).toRotationMatrix();
  out.X_WP.translation() = a.X_WP.translation() + w * (b.X_WP.translation() - a.X_WP.translation());
  out.q = lerp(a.q, b.q, w);
}

// Rotation vector → rotation matrix.
Mat3 exp_so3(const Vec3& r) {
  const double a = r.norm();
  if (a < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(a, r / a).toRotationMatrix();
}

// ---- Exp. 1: the eight-like path ----------------------------------------------------------------

struct EightPath {
  double a = 0.0;               // lemniscate scale (m)
  std::vector<double> heading;  // unwrapped tangent direction on a grid over s ∈ [0, 2π]
  double heading_at(double s) const {
    // raw atan2 unwrapped against the tabulated continuous heading
    const double raw = std::atan2(std::cos(2.0 * s), std::cos(s));
    const double u = std::clamp(s / (2.0 * kPi), 0.0, 1.0) * static_cast<double>(heading.size() - 1);
    const size_t i = std::min(static_cast<size_t>(u), heading.size() - 2);
    const double ref = heading[i] + (u - static_cast<double>(i)) * (heading[i + 1] - heading[i]);
    return ref + std::remainder(raw - ref, 2.0 * kPi);
  }
};

EightPath make_eight(double length_m) {
  EightPath e;
  e.a = length_m / eight_unit_length();
  const int n = 4097;
  e.heading.resize(n);
  double prev = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = 2.0 * kPi * i / (n - 1);
    const double raw = std::atan2(std::cos(2.0 * s), std::cos(s));
    const double v = i == 0 ? raw : prev + std::remainder(raw - prev, 2.0 * kPi);
    e.heading[static_cast<size_t>(i)] = v;
    prev = v;
  }
  return e;
}

MotionPtr eight_motion(const MotionParams& p, bool follow) {
  const double hold = 1.0, travel = 8.0;
  const EightPath path = make_eight(p.eight_length_m);
  const Pose X0 = palm_rest(p);
  const JointAngles q = grasp_pose();
  const double gain = follow ? p.eight_follow_gain : 0.0;
  const double psi0 = path.heading_at(0.0);
  return fn_motion(2 * hold + travel, [=](double t, MotionSample& out) {
    const double s = 2.0 * kPi * smootherstep7((t - hold) / travel);
    const Vec3 d(path.a * std::sin(s), 0.5 * path.a * std::sin(2.0 * s), 0.0);  // in the heading frame
    out.X_WP = X0;
    out.X_WP.translation() = X0.translation() + X0.linear() * d;
    out.X_WP.linear() =
        X0.linear() * Eigen::AngleAxisd(gain * (path.heading_at(s) - psi0), Vec3::UnitZ()).toRotationMatrix();
    out.q = q;
  });
}

// ---- Exp. 2: index cycles -----------------------------------------------------------------------

MotionPtr index_flexion_motion(const MotionParams& p) {
  const double hold = 1.0, period = 2.0;
  const int cycles = 5;
  const Pose X0 = palm_rest(p);
  return fn_motion(2 * hold + cycles * period, [=](double t, MotionSample& out) {
    const double tc = std::clamp(t - hold, 0.0, cycles * period);
    const double w = 0.5 * (1.0 - std::cos(2.0 * kPi * tc / period));  // 0 → 1 → 0, at rest at both ends
    out.X_WP = X0;
    out.q = flat_pose();
    out.q(Finger::kIndex, Dof::kBaseFlexion) = 60.0 * kDeg * w;
    out.q(Finger::kIndex, Dof::kMiddleFlexion) = 70.0 * kDeg * w;
    couple_dip(out.q);
  });
}

MotionPtr index_abduction_motion(const MotionParams& p) {
  const double hold = 1.0, period = 2.0;
  const int cycles = 5;
  const double T = cycles * period;
  const Pose X0 = palm_rest(p);
  return fn_motion(2 * hold + T, [=](double t, MotionSample& out) {
    const double tc = std::clamp(t - hold, 0.0, T);
    // full amplitude after half a period, eased in and out so the finger starts and ends at rest
    const double env = smootherstep7(tc / (0.5 * period)) * smootherstep7((T - tc) / (0.5 * period));
    out.X_WP = X0;
    out.q = flat_pose();
    out.q(Finger::kIndex, Dof::kBaseAbduction) = 20.0 * kDeg * env * std::sin(2.0 * kPi * tc / period);
  });
}

// ---- Exp. 3: free palm rotation holding a grasp -------------------------------------------------

// The palm turned freely about all three axes (roll, pitch, yaw up to 60°, 40°, 50°) with a fixed posture.
MotionPtr palm_rotation_motion(const MotionParams& p, const JointAngles& q) {
  const double hold = 1.0, T = p.duration_s > 0.0 ? p.duration_s : 20.0, ramp = 2.0;
  const Pose X0 = palm_rest(p);
  return fn_motion(2 * hold + T, [=](double t, MotionSample& out) {
    const double tc = std::clamp(t - hold, 0.0, T);
    const double env = smootherstep7(tc / ramp) * smootherstep7((T - tc) / ramp);
    const double w = 2.0 * kPi;
    // roll about the fingers' axis, pitch, yaw: incommensurate rates so the rotation covers the sphere
    const Vec3 r(60.0 * kDeg * std::sin(w * 0.21 * tc), 40.0 * kDeg * std::sin(w * 0.17 * tc + 0.7),
                 50.0 * kDeg * std::sin(w * 0.13 * tc + 1.9));
    const Vec3 sway(0.02 * std::sin(w * 0.11 * tc), 0.015 * std::sin(w * 0.09 * tc + 1.0),
                    0.01 * std::sin(w * 0.15 * tc + 2.0));
    out.X_WP = X0;
    out.X_WP.linear() = X0.linear() * exp_so3(env * r);
    out.X_WP.translation() = X0.translation() + env * sway;
    out.q = q;
  });
}

// Exp. 3: holding a grasp.
MotionPtr grasp_rotation_motion(const MotionParams& p) { return palm_rotation_motion(p, grasp_pose()); }

MotionPtr still_motion(const MotionParams& p, double default_duration) {
  const Pose X0 = palm_rest(p);
  return fn_motion(p.duration_s > 0.0 ? p.duration_s : default_duration, [=](double, MotionSample& out) {
    out.X_WP = X0;
    out.q = flat_pose();
  });
}

// ---- calibration: pinches -----------------------------------------------------------------------

MotionPtr pinch_motion(const hand::HandModel& model, const MotionParams& p) {
  std::vector<JointAngles> poses;
  for (int f = 1; f < kNumFingers; ++f) poses.push_back(pinch_pose(model, static_cast<Finger>(f)));
  const double move = 1.5, hold = 1.5;
  const double per = 2 * move + hold;
  const Pose X0 = palm_rest(p);
  const double T = 1.0 + per * static_cast<double>(poses.size());
  return fn_motion(T, [=](double t, MotionSample& out) {
    out.X_WP = X0;
    out.q = flat_pose();
    const double tc = t - 1.0;
    if (tc <= 0.0) return;
    const size_t i = std::min(static_cast<size_t>(tc / per), poses.size() - 1);
    const double u = tc - per * static_cast<double>(i);
    const double w = u < move          ? smootherstep7(u / move)
                     : u < move + hold ? 1.0
                                       : 1.0 - smootherstep7((u - move - hold) / move);
    out.q = lerp(flat_pose(), poses[i], w);
  });
}

// ---- seeded natural motion ----------------------------------------------------------------------

struct SineSum {
  std::array<double, 3> amp{}, freq_hz{}, phase{};
  double operator()(double t) const {
    double v = 0.0;
    for (size_t k = 0; k < 3; ++k) v += amp[k] * std::sin(2.0 * kPi * freq_hz[k] * t + phase[k]);
    return v;
  }
};

// Amplitudes summing to 1: the sum stays in [−1, 1].
SineSum draw_sines(Rng& rng, double f_lo, double f_hi) {
  SineSum s;
  double total = 0.0;
  for (size_t k = 0; k < 3; ++k) {
    s.amp[k] = rng.uniform(0.3, 1.0);
    total += s.amp[k];
    s.freq_hz[k] = rng.uniform(f_lo, f_hi);
    s.phase[k] = rng.uniform(0.0, 2.0 * kPi);
  }
  for (double& a : s.amp) a /= total;
  return s;
}

MotionPtr random_motion(const hand::HandModel& model, const MotionParams& p) {
  Rng rng(stream_seed(p.seed, 0x6d6f74696f6eull));  // "motion"
  const double T = p.duration_s > 0.0 ? p.duration_s : 30.0, ramp = 1.5;
  struct JointPlan {
    double centre = 0.0, half = 0.0;
    SineSum s;
    bool active = false;
  };
  std::array<JointPlan, hand::kNumJoints> plan{};
  for (int f = 0; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    for (int d = 0; d < hand::kDofsPerDigit; ++d) {
      if (f > 0 && d == static_cast<int>(Dof::kDistalFlexion)) continue;  // coupled to the PIP
      const size_t j = static_cast<size_t>(hand::joint_index(F, static_cast<Dof>(d)));
      const hand::JointLimit L = model.limits[j];
      double lo = 0.0, hi = 0.0;
      if (d == static_cast<int>(Dof::kBaseAbduction)) {
        lo = 0.6 * L.lo;
        hi = 0.6 * L.hi;
      } else {
        // natural range: little extension, up to 70 % of the flexion limit
        lo = std::max(L.lo, -10.0 * kDeg);
        hi = 0.7 * L.hi;
      }
      plan[j] = {0.5 * (lo + hi), 0.5 * (hi - lo), draw_sines(rng, 0.1, 0.8), true};
    }
  }
  const SineSum px = draw_sines(rng, 0.05, 0.3), py = draw_sines(rng, 0.05, 0.3), pz = draw_sines(rng, 0.05, 0.3);
  const SineSum rx = draw_sines(rng, 0.05, 0.4), ry = draw_sines(rng, 0.05, 0.4), rz = draw_sines(rng, 0.05, 0.4);
  const Pose X0 = palm_rest(p);
  const double ip_ratio = model.ip_mcp_ratio;
  return fn_motion(T, [=](double t, MotionSample& out) {
    const double env = smootherstep7(t / ramp) * smootherstep7((T - t) / ramp);
    out.q = flat_pose();
    for (size_t j = 0; j < plan.size(); ++j)
      if (plan[j].active) out.q.rad[j] = env * (plan[j].centre + plan[j].half * plan[j].s(t));
    couple_dip(out.q);
    // the thumb IP follows its MCP (Eq. 5) with its own small wander, inside its limits
    const size_t ip = static_cast<size_t>(hand::joint_index(Finger::kThumb, Dof::kDistalFlexion));
    const size_t mcp = static_cast<size_t>(hand::joint_index(Finger::kThumb, Dof::kMiddleFlexion));
    out.q.rad[ip] = ip_ratio * out.q.rad[mcp] + env * 5.0 * kDeg * plan[ip].s(t);
    out.X_WP = X0;
    out.X_WP.translation() = X0.translation() + env * Vec3(0.08 * px(t), 0.08 * py(t), 0.06 * pz(t));
    out.X_WP.linear() =
        X0.linear() * exp_so3(env * Vec3(35.0 * kDeg * rx(t), 30.0 * kDeg * ry(t), 35.0 * kDeg * rz(t)));
  });
}

// ---- sequences ----------------------------------------------------------------------------------

class SequenceMotion final : public Motion {
 public:
  SequenceMotion(std::vector<MotionPtr> parts, double transition) : parts_(std::move(parts)), transition_(transition) {
    double t = 0.0;
    for (size_t i = 0; i < parts_.size(); ++i) {
      start_.push_back(t);
      t += parts_[i]->duration_s() + (i + 1 < parts_.size() ? transition_ : 0.0);
    }
    duration_ = t;
  }
  double duration_s() const noexcept override { return duration_; }
  void sample(double t, MotionSample& out) const noexcept override {
    t = std::clamp(t, 0.0, duration_);
    size_t i = parts_.size() - 1;
    while (i > 0 && t < start_[i]) --i;
    const double local = t - start_[i];
    const double d = parts_[i]->duration_s();
    if (local <= d || i + 1 == parts_.size()) {
      parts_[i]->sample(local, out);
      return;
    }
    // between part i's end and part i+1's start
    MotionSample a, b;
    parts_[i]->sample(d, a);
    parts_[i + 1]->sample(0.0, b);
    blend(a, b, smootherstep7((local - d) / transition_), out);
  }

 private:
  std::vector<MotionPtr> parts_;
  std::vector<double> start_;
  double transition_ = 1.0;
  double duration_ = 0.0;
};

}  // namespace

double eight_unit_length() {
  // |d/ds (sin s, ½ sin 2s)| = sqrt(cos² s + cos² 2s), integrated by Simpson's rule
  const int n = 20000;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = 2.0 * kPi * i / n;
    const double v = std::sqrt(std::cos(s) * std::cos(s) + std::cos(2 * s) * std::cos(2 * s));
    sum += v * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return sum * (2.0 * kPi / n) / 3.0;
}

JointAngles flat_pose() { return JointAngles{}; }

JointAngles grasp_pose() {
  JointAngles q;
  const std::array<double, kNumFingers> abd = {0.0, 5.0, 0.0, -5.0, -10.0};
  for (int f = 1; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    q(F, Dof::kBaseFlexion) = 35.0 * kDeg;
    q(F, Dof::kBaseAbduction) = abd[static_cast<size_t>(f)] * kDeg;
    q(F, Dof::kMiddleFlexion) = 45.0 * kDeg;
  }
  couple_dip(q);
  q(Finger::kThumb, Dof::kBaseFlexion) = 20.0 * kDeg;
  q(Finger::kThumb, Dof::kBaseAbduction) = 25.0 * kDeg;
  q(Finger::kThumb, Dof::kMiddleFlexion) = 25.0 * kDeg;
  q(Finger::kThumb, Dof::kDistalFlexion) = 0.77 * 25.0 * kDeg;
  return q;
}

JointAngles pinch_pose(const hand::HandModel& model, Finger finger) {
  // unknowns: thumb TM flex, TM abd, MCP (IP = 0.77·MCP), finger MCP flex, MCP abd, PIP (DIP = 0.88·PIP)
  const std::array<std::pair<Finger, Dof>, 6> dofs = {{{Finger::kThumb, Dof::kBaseFlexion},
                                                       {Finger::kThumb, Dof::kBaseAbduction},
                                                       {Finger::kThumb, Dof::kMiddleFlexion},
                                                       {finger, Dof::kBaseFlexion},
                                                       {finger, Dof::kBaseAbduction},
                                                       {finger, Dof::kMiddleFlexion}}};
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  const Vec6 x0 = (Vec6() << 30, 20, 20, 45, 0, 40).finished() * kDeg;  // a natural pinch to start from
  auto pose_of = [&](const Vec6& x) {
    JointAngles q;
    for (size_t k = 0; k < 6; ++k) q(dofs[k].first, dofs[k].second) = x[static_cast<Eigen::Index>(k)];
    q(Finger::kThumb, Dof::kDistalFlexion) = 0.77 * q(Finger::kThumb, Dof::kMiddleFlexion);
    couple_dip(q);
    return q;
  };
  auto residual = [&](const Vec6& x) {
    const JointAngles q = pose_of(x);
    return Vec3(hand::fingertip_P(model, q, Finger::kThumb) - hand::fingertip_P(model, q, finger));
  };
  // minimum-norm Gauss–Newton steps on the gap (the problem has 3 spare DoF): from the natural pinch
  // it converges to a nearby pose that closes it
  Vec6 x = x0;
  for (int it = 0; it < 100; ++it) {
    const Vec3 r = residual(x);
    Eigen::Matrix<double, 3, 6> J;
    for (int k = 0; k < 6; ++k) {
      Vec6 dx = Vec6::Zero();
      dx[k] = 1e-6;
      J.col(k) = (residual(x + dx) - residual(x - dx)) / 2e-6;
    }
    const Mat3 JJt = J * J.transpose() + 1e-10 * Mat3::Identity();
    const Vec6 step = -J.transpose() * JJt.ldlt().solve(r);
    x += step;
    for (size_t k = 0; k < 6; ++k) {
      const hand::JointLimit L = model.limits[static_cast<size_t>(hand::joint_index(dofs[k].first, dofs[k].second))];
      x[static_cast<Eigen::Index>(k)] = std::clamp(x[static_cast<Eigen::Index>(k)], L.lo, L.hi);
    }
    if (step.norm() < 1e-12) break;
  }
  if (residual(x).norm() > 1e-4) {
    throw RuntimeFailure("pinch pose for " + std::string(kFingerNames[static_cast<size_t>(finger)]) +
                         " did not converge: fingertip gap " + std::to_string(residual(x).norm() * 1e3) + " mm");
  }
  return pose_of(x);
}

MotionPtr make_sequence(std::initializer_list<MotionPtr> parts, double transition_s) {
  return std::make_shared<SequenceMotion>(std::vector<MotionPtr>(parts), transition_s);
}
MotionPtr make_sequence(std::vector<MotionPtr> parts, double transition_s) {
  return std::make_shared<SequenceMotion>(std::move(parts), transition_s);
}

MotionPtr make_motion(std::string_view spec, const hand::HandModel& model, const MotionParams& p) {
  if (spec.find('+') != std::string_view::npos) {
    std::vector<MotionPtr> parts;
    size_t start = 0;
    while (start <= spec.size()) {
      const size_t end = std::min(spec.find('+', start), spec.size());
      parts.push_back(make_motion(spec.substr(start, end - start), model, p));
      start = end + 1;
    }
    return std::make_shared<SequenceMotion>(std::move(parts), p.transition_s);
  }
  if (spec == "still") return still_motion(p, 10.0);
  if (spec == "calib_flat") {
    MotionParams flat = p;
    flat.duration_s = 0.0;  // always the default 3 s: at 1 kHz well over the 200 samples the calibration needs
    return still_motion(flat, 3.0);
  }
  if (spec == "calib_pinch") return pinch_motion(model, p);
  if (spec == "calib_rotate") return palm_rotation_motion(p, flat_pose());
  if (spec == "eight_fixed") return eight_motion(p, false);
  if (spec == "eight_follow") return eight_motion(p, true);
  if (spec == "index_flexion") return index_flexion_motion(p);
  if (spec == "index_abduction") return index_abduction_motion(p);
  if (spec == "grasp_rotation") return grasp_rotation_motion(p);
  if (spec == "random" || spec == "natural") return random_motion(model, p);
  throw InputError("unknown motion '" + std::string(spec) +
                   "' (known: still, calib_flat, calib_pinch, calib_rotate, eight_fixed, eight_follow, index_flexion, "
                   "index_abduction, grasp_rotation, random (alias natural); join with +)");
}

}  // namespace hapticd::glove::sim
