#include "engine/hand/calibration.h"

#include <Eigen/SVD>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/core/input_file.h"
#include "engine/hand/kinematics.h"

namespace hapticd::hand {
namespace {

void set_mount(HandModel& m, int sensor, const Quat& q) {
  m.layout.sensors[static_cast<size_t>(sensor)].X_GS.linear() = q.normalized().toRotationMatrix();
}

}  // namespace

// ---- step 2 -------------------------------------------------------------------------------------

Quat average_quaternions(std::span<const Quat> qs) {
  if (qs.empty()) return Quat::Identity();
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  const Eigen::Vector4d ref = qs[0].coeffs();
  for (const Quat& q : qs) sum += (q.coeffs().dot(ref) < 0.0 ? -1.0 : 1.0) * q.coeffs();
  Quat out;
  out.coeffs() = sum.normalized();
  return out;
}

void calibrate_zero_pose(HandModel& model, const Quat* q_WS_zero) {
  // level the palm: at the zero pose the palm lies flat, so its z must be vertical
  const Quat q_WP0 = q_WS_zero[0] * sensor_mount(model.layout, 0).conjugate();
  const Quat level = Quat::FromTwoVectors(q_WP0 * Vec3::UnitZ(), Vec3::UnitZ());
  const Quat q_WP = (level * q_WP0).normalized();
  set_mount(model, 0, q_WP.conjugate() * q_WS_zero[0]);
  HandPose pose;
  forward_kinematics(model, JointAngles{}, pose);
  for (int i = 1; i < model.layout.count; ++i) {
    const int seg = model.layout.sensors[static_cast<size_t>(i)].segment;
    const Quat q_WG0 = q_WP * Quat(pose.X_PG[static_cast<size_t>(seg)].linear());
    set_mount(model, i, q_WG0.conjugate() * q_WS_zero[i]);
  }
}

double calibrate_palm_heading(HandModel& model, const Quat* q_WS_zero,
                              std::span<const std::array<Quat, kMaxSensors>> q_WS_samples,
                              std::span<const Finger> fingers) {
  const size_t n = std::min(q_WS_samples.size(), fingers.size());
  auto twist_cost = [&](const HandModel& m) {
    double sum = 0.0;
    JointAngles q;
    Quat q_WP;
    JointDiagnostics diag;
    for (size_t k = 0; k < n; ++k) {
      if (fingers[k] == Finger::kThumb) continue;
      estimate_joints(m, q_WS_samples[k].data(), q, q_WP, diag);
      sum += std::pow(diag.twist_rad[static_cast<size_t>(joint_index(fingers[k], Dof::kBaseFlexion))], 2);
    }
    return sum;
  };
  auto yawed = [&](double delta) {
    HandModel m = model;
    Pose& X = m.layout.sensors[0].X_GS;
    X.linear() = (Eigen::AngleAxisd(delta, Vec3::UnitZ()).toRotationMatrix() * X.linear()).eval();
    calibrate_zero_pose(m, q_WS_zero);
    return m;
  };
  const double cost0 = twist_cost(model);
  double best = 0.0, best_cost = cost0;
  constexpr double kStep = 0.05 * kRadPerDeg, kRange = 8.0 * kRadPerDeg;
  for (int i = -static_cast<int>(std::lround(kRange / kStep)); i <= static_cast<int>(std::lround(kRange / kStep));
       ++i) {
    const double c = twist_cost(yawed(i * kStep));
    if (c < best_cost) {
      best_cost = c;
      best = i * kStep;
    }
  }
  if (!(cost0 > 0.0) || !(best_cost < (2.0 / 3.0) * cost0)) return 0.0;
  model = yawed(best);
  return best;
}

// ---- step 3 -------------------------------------------------------------------------------------

LinkLengthResult calibrate_link_lengths(const HandModel& model, std::span<const PinchSample> samples,
                                        const LinkLengthParams& params) {
  constexpr int kUnknowns = kNumFingers * kSegmentsPerDigit;
  LinkLengthResult res;
  // Only pinches between sensed digits say anything: an unsensed finger's joints are not measured (the
  // prototype gloves sense the thumb and index only), so its samples are dropped and its lengths kept.
  auto sensed = [&](Finger f) { return model.joint_sensed[static_cast<size_t>(joint_index(f, Dof::kBaseFlexion))]; };
  std::vector<PinchSample> kept;
  kept.reserve(samples.size());
  for (const PinchSample& s : samples) {
    if (s.finger != Finger::kThumb && sensed(s.finger) && sensed(Finger::kThumb)) kept.push_back(s);
  }
  samples = kept;
  res.samples = static_cast<int>(samples.size());
  Eigen::VectorXd x0(kUnknowns);
  for (int f = 0; f < kNumFingers; ++f) {
    for (int k = 0; k < kSegmentsPerDigit; ++k)
      x0(f * 3 + k) = model.digits[static_cast<size_t>(f)].length_m[static_cast<size_t>(k)];
  }
  for (int f = 0; f < kNumFingers; ++f)
    res.length_m[static_cast<size_t>(f)] = model.digits[static_cast<size_t>(f)].length_m;
  if (samples.size() < 3) {
    res.reason = "need at least 3 pinch samples";
    return res;
  }
  const int rows = 3 * static_cast<int>(samples.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, kUnknowns);
  Eigen::VectorXd b(rows);
  HandPose pose;
  for (size_t i = 0; i < samples.size(); ++i) {
    const PinchSample& s = samples[i];
    forward_kinematics(model, s.q, pose);
    const int f = static_cast<int>(s.finger);
    for (int k = 0; k < kSegmentsPerDigit; ++k) {
      A.block<3, 1>(3 * static_cast<int>(i), k) +=
          pose.X_PG[static_cast<size_t>(segment_index(Finger::kThumb, k))].linear().col(0);
      A.block<3, 1>(3 * static_cast<int>(i), f * 3 + k) -=
          pose.X_PG[static_cast<size_t>(segment_index(s.finger, k))].linear().col(0);
    }
    b.segment<3>(3 * static_cast<int>(i)) = model.digits[static_cast<size_t>(f)].p_P_base - model.digits[0].p_P_base;
  }
  res.residual_rms_before_m = std::sqrt((A * x0 - b).squaredNorm() / samples.size());

  // conditioning of the columns that the pinches constrain
  std::vector<int> cols;
  for (int c = 0; c < kUnknowns; ++c) {
    if (A.col(c).norm() > 0.0) cols.push_back(c);
  }
  Eigen::MatrixXd Ac(rows, static_cast<Eigen::Index>(cols.size()));
  for (size_t j = 0; j < cols.size(); ++j) Ac.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ac);
  const auto& sv = svd.singularValues();
  res.condition_number = sv(sv.size() - 1) > 0.0 ? sv(0) / sv(sv.size() - 1) : 1e300;
  if (res.condition_number > params.max_condition) {
    std::ostringstream os;
    os << "pinch poses do not determine the link lengths (condition number " << res.condition_number << " > "
       << params.max_condition << "): vary the pinch postures";
    res.reason = os.str();
    res.residual_rms_after_m = res.residual_rms_before_m;
    return res;
  }
  // Regularised least squares, min |A x − b|² + Σ_c λ_c² (x_c − x0_c)², in two passes.
  // 1: a light, uniform λ² (well posed). The gap it leaves is the joint angles' error.
  // 2: that error is systematic, not noise: the samples share the mounts' and filters' errors, so
  //    thousands of them measure the gaps about once. As one measurement of per-axis variance σ² against
  //    a prior of each length's relative spread s: λ_c² = N σ² / (s x0_c)². Exact angles leave no gap
  //    and no prior; noisy ones lean on the starting lengths.
  const double n = static_cast<double>(samples.size());
  const double lambda2_min = params.min_prior_weight * (Ac.squaredNorm() / static_cast<double>(cols.size()));
  const Eigen::MatrixXd AtA = A.transpose() * A;  // shared by both passes
  const Eigen::VectorXd Atb = A.transpose() * b;
  auto solve = [&](const Eigen::VectorXd& prior) {
    const Eigen::MatrixXd N = AtA + Eigen::MatrixXd(prior.asDiagonal());
    return Eigen::VectorXd(N.ldlt().solve(Atb + prior.cwiseProduct(x0)));
  };
  Eigen::VectorXd prior = Eigen::VectorXd::Constant(kUnknowns, lambda2_min);
  const Eigen::VectorXd x1 = solve(prior);
  const double sigma2 = (A * x1 - b).squaredNorm() / (3.0 * n);  // per axis and sample
  for (int c = 0; c < kUnknowns; ++c) prior(c) += n * sigma2 / std::pow(params.length_spread * x0(c), 2);
  const Eigen::VectorXd x = solve(prior);
  res.residual_rms_after_m = std::sqrt((A * x - b).squaredNorm() / samples.size());
  if (res.residual_rms_after_m > params.max_gap_after_m) {
    std::ostringstream os;
    os << "the pinching fingertips still miss by " << 1e3 * res.residual_rms_after_m << " mm rms after the fit (> "
       << 1e3 * params.max_gap_after_m << " mm): joint estimates disturbed during the pinches; lengths kept";
    res.reason = os.str();
    return res;
  }
  for (int f = 0; f < kNumFingers; ++f) {
    for (int k = 0; k < kSegmentsPerDigit; ++k) {
      const double v = x(f * 3 + k);
      const double v0 = x0(f * 3 + k);
      if (!(v > 0.005 && v < 0.2) || std::abs(v - v0) > params.max_change * v0) {
        res.reason = "fitted length of " + std::string(segment_name(segment_index(static_cast<Finger>(f), k))) +
                     " is implausible (" + std::to_string(v) + " m)";
        return res;
      }
      res.length_m[static_cast<size_t>(f)][static_cast<size_t>(k)] = v;
    }
  }
  res.ok = true;
  return res;
}

void apply_link_lengths(HandModel& model, const LinkLengthResult& result) {
  if (!result.ok) return;
  for (size_t f = 0; f < kNumFingers; ++f) model.digits[f].length_m = result.length_m[f];
}

double solve_thumb_pinch(const HandModel& model, Finger finger, JointAngles& q, int iterations) {
  const Finger T = Finger::kThumb;
  const int n = model.thumb_ip_coupled ? 3 : 4;
  const std::array<Dof, 4> dofs = {Dof::kBaseFlexion, Dof::kBaseAbduction, Dof::kMiddleFlexion, Dof::kDistalFlexion};
  auto set = [&](const Eigen::Vector4d& t) {
    for (int i = 0; i < n; ++i) {
      const int j = joint_index(T, dofs[static_cast<size_t>(i)]);
      const JointLimit& L = model.limits[static_cast<size_t>(j)];
      q.rad[static_cast<size_t>(j)] = std::clamp(t(i), L.lo, L.hi);
    }
    if (model.thumb_ip_coupled) q(T, Dof::kDistalFlexion) = model.ip_mcp_ratio * q(T, Dof::kMiddleFlexion);
  };
  auto get = [&]() {
    Eigen::Vector4d t = Eigen::Vector4d::Zero();
    for (int i = 0; i < n; ++i) t(i) = q(T, dofs[static_cast<size_t>(i)]);
    return t;
  };
  const Vec3 target = fingertip_P(model, q, finger);
  auto err = [&]() { return Vec3(fingertip_P(model, q, T) - target); };
  Eigen::Vector4d t = get();
  if (t.head(n).norm() == 0.0) t << 0.6, 0.1, 0.5, 0.4;
  set(t);
  t = get();
  double mu = 1e-3;
  Vec3 e = err();
  for (int it = 0; it < iterations && e.norm() > 1e-9; ++it) {
    Eigen::Matrix<double, 3, 4> J = Eigen::Matrix<double, 3, 4>::Zero();
    for (int i = 0; i < n; ++i) {
      Eigen::Vector4d tp = t;
      tp(i) += 1e-7;
      set(tp);
      J.col(i) = (err() - e) / 1e-7;
    }
    const Eigen::Matrix4d H = J.transpose() * J + mu * Eigen::Matrix4d::Identity();
    const Eigen::Vector4d step = -H.ldlt().solve(J.transpose() * e);
    set(t + step);
    const Vec3 e_new = err();
    if (e_new.norm() < e.norm()) {
      t = get();
      e = e_new;
      mu = std::max(1e-9, mu * 0.3);
    } else {
      set(t);
      mu *= 10.0;
    }
  }
  set(t);
  return err().norm();
}

// ---- calibration file ---------------------------------------------------------------------------

HandCalibration calibration_from_model(const HandModel& model) {
  HandCalibration c;
  c.side = model.side;
  c.layout = model.layout.id;
  c.hand_length_m = model.hand_length_m;
  c.hand_breadth_m = model.hand_breadth_m;
  for (size_t f = 0; f < kNumFingers; ++f) c.length_m[f] = model.digits[f].length_m;
  c.sensor_count = model.layout.count;
  for (int i = 0; i < model.layout.count; ++i) c.q_GS[static_cast<size_t>(i)] = sensor_mount(model.layout, i);
  return c;
}

void apply_calibration(HandModel& model, const HandCalibration& cal) {
  if (cal.side != model.side) throw InputError("calibration is for the other hand");
  if (cal.layout != model.layout.id || cal.sensor_count != model.layout.count) {
    throw InputError("calibration is for sensor layout " + std::string(layout_name(cal.layout)) + ", the scene uses " +
                     std::string(layout_name(model.layout.id)));
  }
  for (size_t f = 0; f < kNumFingers; ++f) model.digits[f].length_m = cal.length_m[f];
  for (int i = 0; i < cal.sensor_count; ++i) set_mount(model, i, cal.q_GS[static_cast<size_t>(i)]);
}

void write_calibration_json(const std::string& path, const HandCalibration& cal) {
  nlohmann::ordered_json j;
  j["format"] = "hapticd-hand-calibration";
  j["version"] = 1;
  j["side"] = cal.side == HandSide::kRight ? "right" : "left";
  j["layout"] = std::string(layout_name(cal.layout));
  j["hand_length_m"] = cal.hand_length_m;
  j["hand_breadth_m"] = cal.hand_breadth_m;
  nlohmann::ordered_json lengths;
  for (size_t f = 0; f < kNumFingers; ++f) {
    lengths[std::string(kFingerNames[f])] = {cal.length_m[f][0], cal.length_m[f][1], cal.length_m[f][2]};
  }
  j["segment_lengths_m"] = lengths;
  nlohmann::ordered_json sensors = nlohmann::ordered_json::array();
  for (int i = 0; i < cal.sensor_count; ++i) {
    const Quat& q = cal.q_GS[static_cast<size_t>(i)];
    const Vec3& b = cal.gyro_bias_rad_s[static_cast<size_t>(i)];
    const Mat3& T = cal.gyro_T[static_cast<size_t>(i)];
    sensors.push_back(
        {{"q_GS_wxyz", {q.w(), q.x(), q.y(), q.z()}},
         {"gyro_bias_rad_s", {b.x(), b.y(), b.z()}},
         {"gyro_T", {{T(0, 0), T(0, 1), T(0, 2)}, {T(1, 0), T(1, 1), T(1, 2)}, {T(2, 0), T(2, 1), T(2, 2)}}}});
  }
  j["sensors"] = sensors;
  j["link_length_fit"] = {{"condition_number", cal.link_condition_number}, {"residual_rms_m", cal.link_residual_rms_m}};
  std::ofstream out(path);
  if (!out) throw RuntimeFailure("cannot write " + path);
  out << j.dump(2) << "\n";
  if (!out) throw RuntimeFailure("write failed: " + path);
}

HandCalibration read_calibration_json(const std::string& path) {
  const std::string text = read_input_file(path, "calibration file", kMaxSmallFileBytes);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(SourceLocation{path, 0, 0}, std::string("not valid JSON: ") + e.what());
  }
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(SourceLocation{path, 0, 0}, "key '" + key + "': " + what);
  };
  HandCalibration c;
  try {
    if (j.value("format", "") != "hapticd-hand-calibration") fail("format", "expected \"hapticd-hand-calibration\"");
    if (j.value("version", 0) != 1) fail("version", "expected 1");
    const std::string side = j.at("side").get<std::string>();
    if (side != "right" && side != "left") fail("side", "expected right or left");
    c.side = side == "right" ? HandSide::kRight : HandSide::kLeft;
    try {
      c.layout = layout_from_name(j.at("layout").get<std::string>());
    } catch (const InputError& e) {
      fail("layout", e.what());
    }
    c.hand_length_m = j.at("hand_length_m").get<double>();
    c.hand_breadth_m = j.at("hand_breadth_m").get<double>();
    for (size_t f = 0; f < kNumFingers; ++f) {
      const std::string key = "segment_lengths_m." + std::string(kFingerNames[f]);
      const auto& a = j.at("segment_lengths_m").at(std::string(kFingerNames[f]));
      if (!a.is_array() || a.size() != 3) fail(key, "expected 3 lengths");
      for (size_t k = 0; k < 3; ++k) {
        const double v = a[k].get<double>();
        if (!(v > 0.005 && v < 0.2)) fail(key, "length out of range 0.005–0.2 m");
        c.length_m[f][k] = v;
      }
    }
    const auto& s = j.at("sensors");
    if (!s.is_array() || s.empty() || s.size() > kMaxSensors) fail("sensors", "expected 1–16 sensors");
    c.sensor_count = static_cast<int>(s.size());
    for (size_t i = 0; i < s.size(); ++i) {
      const std::string key = "sensors[" + std::to_string(i) + "]";
      const auto& q = s[i].at("q_GS_wxyz");
      if (!q.is_array() || q.size() != 4) fail(key + ".q_GS_wxyz", "expected [w, x, y, z]");
      Quat qq(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
      if (std::abs(qq.norm() - 1.0) > 1e-3) fail(key + ".q_GS_wxyz", "not a unit quaternion");
      c.q_GS[i] = qq.normalized();
      const auto& b = s[i].at("gyro_bias_rad_s");
      if (!b.is_array() || b.size() != 3) fail(key + ".gyro_bias_rad_s", "expected [x, y, z]");
      c.gyro_bias_rad_s[i] = Vec3(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
      c.gyro_T[i] = Mat3::Identity();
      if (s[i].contains("gyro_T")) {  // optional (files before the gyroscope-scale step have none)
        const auto& t = s[i]["gyro_T"];
        if (!t.is_array() || t.size() != 3) fail(key + ".gyro_T", "expected a 3×3 array of rows");
        for (size_t r = 0; r < 3; ++r) {
          if (!t[r].is_array() || t[r].size() != 3) fail(key + ".gyro_T", "expected a 3×3 array of rows");
          for (size_t k = 0; k < 3; ++k) c.gyro_T[i](static_cast<int>(r), static_cast<int>(k)) = t[r][k].get<double>();
        }
        if ((c.gyro_T[i] - Mat3::Identity()).cwiseAbs().maxCoeff() > 0.2)
          fail(key + ".gyro_T", "implausible (more than 20 % from identity)");
      }
    }
    if (j.contains("link_length_fit")) {
      c.link_condition_number = j["link_length_fit"].value("condition_number", 0.0);
      c.link_residual_rms_m = j["link_length_fit"].value("residual_rms_m", 0.0);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(SourceLocation{path, 0, 0}, std::string("bad calibration file: ") + e.what());
  }
  return c;
}

}  // namespace hapticd::hand
