#include "engine/fusion/calibration.h"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/core/input_file.h"

namespace hapticd::fusion {

CalibratedSample apply_calibration(const SensorCalibration& c, const SensorRanges& r,
                                   const RawSensorSample& s) noexcept {
  auto v = [](const std::array<int16_t, 3>& a, double k) { return Vec3(a[0] * k, a[1] * k, a[2] * k); };
  CalibratedSample out;
  out.gyr_rad_s = c.gyr_T * (v(s.gyr, r.gyr_rad_s_per_count()) - c.gyr_bias_rad_s);
  out.acc_m_s2 = c.acc_T * (v(s.acc, r.acc_m_s2_per_count()) - c.acc_bias_m_s2);
  out.mag_uT = c.mag_S * (v(s.mag, r.mag_uT_per_count()) - c.mag_hard_iron_uT);
  return out;
}

GyroMatrixResult fit_gyro_matrix(const std::vector<GyroRotationSample>& samples, const GyroMatrixParams& p) {
  GyroMatrixResult res;
  using Mat39 = Eigen::Matrix<double, 3, 9>;
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  using Vec9 = Eigen::Matrix<double, 9, 1>;
  // the unknown is vec(T) (column-major): T ω = (ω^T ⊗ I3) vec(T)
  auto kron = [](const Vec3& w) {
    Mat39 K = Mat39::Zero();
    for (int c = 0; c < 3; ++c) K.block<3, 3>(0, 3 * c) = w(c) * Mat3::Identity();
    return K;
  };
  auto skew = [](const Vec3& v) {
    Mat3 S;
    S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return S;
  };
  res.rotation_deg = 0.0;
  for (const GyroRotationSample& s : samples) {
    if (s.gyr_rad_s.allFinite() && s.dt_s > 0.0 && s.dt_s <= 0.1)
      res.rotation_deg += rad_to_deg(s.gyr_rad_s.norm() * s.dt_s);
  }
  // One pass: intervals of mag_samples_per_interval field samples; m̂ carried between them by T_k ω.
  // The equations are linear in T for a given m̂; m̂ depends on T a little, so a few passes settle it.
  std::vector<std::pair<Mat39, Vec3>> rows;
  Mat9 N;
  Vec9 x;
  Mat3 T_k = Mat3::Identity();
  for (int pass = 0; pass < 3; ++pass) {
    rows.clear();
    N.setZero();
    Vec9 rhs = Vec9::Zero();
    bool open = false;
    int mags = 0;
    Vec3 m0 = Vec3::Zero(), m_hat = Vec3::Zero();
    Mat39 B = Mat39::Zero();
    for (const GyroRotationSample& s : samples) {
      if (!s.gyr_rad_s.allFinite() || !(s.dt_s > 0.0) || s.dt_s > 0.1) {  // a gap breaks the interval
        open = false;
        continue;
      }
      if (open) {
        B += skew(m_hat) * kron(s.gyr_rad_s) * s.dt_s;     // dm = [m]× T ω dt
        m_hat += m_hat.cross(T_k * s.gyr_rad_s) * s.dt_s;  // carried by the current estimate
      }
      if (!s.mag_fresh || !s.mag_uT.allFinite()) continue;
      if (open && ++mags == p.mag_samples_per_interval) {
        rows.emplace_back(B, s.mag_uT - m0);
        N += B.transpose() * B;
        rhs += B.transpose() * (s.mag_uT - m0);
        open = false;
      }
      if (!open) {
        open = true;
        mags = 0;
        m0 = m_hat = s.mag_uT;
        B.setZero();
      }
    }
    if (rows.size() < 20 || res.rotation_deg < p.min_rotation_deg) {
      std::ostringstream os;
      os << "gyroscope scale: the hand turned " << static_cast<int>(res.rotation_deg) << " deg in " << rows.size()
         << " intervals (at least " << p.min_rotation_deg
         << " deg and 20 intervals are needed): turn the hand about all axes";
      res.reason = os.str();
      return res;
    }
    if (pass == 0) {
      Eigen::SelfAdjointEigenSolver<Mat9> eig(N);
      const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(8);
      res.condition = lo > 0.0 ? hi / lo : 1e300;
      if (res.condition > p.max_condition) {
        std::ostringstream os;
        os << "gyroscope scale: the rotation did not cover all three axes (condition " << res.condition << " > "
           << p.max_condition << "): turn the hand about each axis";
        res.reason = os.str();
        return res;
      }
    }
    x = N.ldlt().solve(rhs);
    T_k = Eigen::Map<const Mat3>(x.data());
    if (!T_k.allFinite() || (T_k - Mat3::Identity()).cwiseAbs().maxCoeff() > p.max_correction) break;
  }
  double sq = 0.0;
  for (const auto& [Bk, dm] : rows) sq += (Bk * x - dm).squaredNorm();
  res.residual_rms_uT = std::sqrt(sq / static_cast<double>(rows.size()));
  if (!T_k.allFinite() || (T_k - Mat3::Identity()).cwiseAbs().maxCoeff() > p.max_correction) {
    std::ostringstream os;
    os << "gyroscope scale: the fitted correction is implausible (largest entry of T - I: "
       << (T_k - Mat3::Identity()).cwiseAbs().maxCoeff() << " > " << p.max_correction << "); was the field steady?";
    res.reason = os.str();
    return res;
  }
  res.T = T_k;
  res.ok = true;
  return res;
}

Vec3 fit_gyro_bias(const std::vector<Vec3>& gyr, const std::vector<Vec3>& acc, const GyroBiasParams& p) {
  if (static_cast<int>(gyr.size()) < p.min_samples)
    throw InputError("gyroscope bias: " + std::to_string(gyr.size()) + " samples, at least " +
                     std::to_string(p.min_samples) + " still samples are needed");
  auto mean_std = [](const std::vector<Vec3>& v, Vec3& mean, Vec3& sd) {
    mean.setZero();
    for (const Vec3& x : v) {
      if (!x.allFinite()) throw InputError("calibration: non-finite sample in the still window");
      mean += x;
    }
    mean /= static_cast<double>(v.size());
    sd.setZero();
    for (const Vec3& x : v) sd += (x - mean).cwiseAbs2();
    sd = (sd / static_cast<double>(v.size())).cwiseSqrt();
  };
  Vec3 mean, sd;
  mean_std(gyr, mean, sd);
  if (sd.maxCoeff() > p.max_std_rad_s) {
    std::ostringstream s;
    s << "gyroscope bias: the window was not still (gyroscope standard deviation " << rad_to_deg(sd.maxCoeff())
      << " deg/s > " << rad_to_deg(p.max_std_rad_s) << " deg/s); keep the hand still and repeat";
    throw InputError(s.str());
  }
  if (!acc.empty()) {
    Vec3 am, as;
    mean_std(acc, am, as);
    if (as.maxCoeff() > p.max_acc_std_m_s2) {
      std::ostringstream s;
      s << "gyroscope bias: the window was not still (accelerometer standard deviation " << as.maxCoeff() << " m/s^2 > "
        << p.max_acc_std_m_s2 << " m/s^2); keep the hand still and repeat";
      throw InputError(s.str());
    }
  }
  return mean;
}

AccFitResult fit_accelerometer(const std::vector<Vec3>& u, double g) {
  const int n = static_cast<int>(u.size());
  if (n < 9) throw InputError("accelerometer: " + std::to_string(n) + " poses, at least 9 static poses are needed");
  // the poses must point the gravity vector along every axis, both ways
  Vec3 mn = Vec3::Constant(1e9), mx = Vec3::Constant(-1e9);
  for (const Vec3& x : u) {
    if (!x.allFinite()) throw InputError("accelerometer: non-finite pose mean");
    mn = mn.cwiseMin(x);
    mx = mx.cwiseMax(x);
  }
  for (int k = 0; k < 3; ++k)
    if (mn(k) > -0.5 * g || mx(k) < 0.5 * g)
      throw InputError("accelerometer: the poses do not point axis " + std::string(1, "xyz"[k]) +
                       " both up and down; use at least the six faces");
  // parameters: bias (3), T lower-triangular (6: t00 t10 t11 t20 t21 t22); Levenberg-Marquardt
  Eigen::Matrix<double, 9, 1> x;
  x << 0, 0, 0, 1, 0, 1, 0, 0, 1;
  auto unpack = [](const Eigen::Matrix<double, 9, 1>& p, Vec3& b, Mat3& T) {
    b = p.head<3>();
    T << p(3), 0, 0, p(4), p(5), 0, p(6), p(7), p(8);
  };
  auto residuals = [&](const Eigen::Matrix<double, 9, 1>& p) {
    Vec3 b;
    Mat3 T;
    unpack(p, b, T);
    Eigen::VectorXd r(n);
    for (int i = 0; i < n; ++i) r(i) = (T * (u[static_cast<std::size_t>(i)] - b)).norm() - g;
    return r;
  };
  double lambda = 1e-3;
  Eigen::VectorXd r = residuals(x);
  for (int it = 0; it < 100; ++it) {
    Eigen::MatrixXd J(n, 9);
    for (int j = 0; j < 9; ++j) {
      Eigen::Matrix<double, 9, 1> xp = x;
      const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
      xp(j) += h;
      J.col(j) = (residuals(xp) - r) / h;
    }
    const Eigen::Matrix<double, 9, 9> H = J.transpose() * J;
    const Eigen::Matrix<double, 9, 1> grad = J.transpose() * r;
    Eigen::Matrix<double, 9, 9> Hd = H;
    Hd.diagonal() *= (1.0 + lambda);
    const Eigen::Matrix<double, 9, 1> step = Hd.ldlt().solve(-grad);
    const Eigen::VectorXd r2 = residuals(x + step);
    if (r2.squaredNorm() < r.squaredNorm()) {
      x += step;
      r = r2;
      lambda = std::max(1e-9, lambda * 0.3);
      if (step.norm() < 1e-12) break;
    } else {
      lambda *= 10;
      if (lambda > 1e6) break;
    }
  }
  AccFitResult res;
  unpack(x, res.bias_m_s2, res.T);
  res.rms_error_m_s2 = std::sqrt(r.squaredNorm() / n);
  return res;
}

MagFitResult fit_magnetometer(const std::vector<Vec3>& m, int min_samples) {
  const int n = static_cast<int>(m.size());
  if (n < min_samples)
    throw InputError("magnetometer: " + std::to_string(n) + " samples, at least " + std::to_string(min_samples) +
                     " are needed (rotate the sensor through many orientations)");
  Vec3 mean = Vec3::Zero();
  for (const Vec3& x : m) {
    if (!x.allFinite()) throw InputError("magnetometer: non-finite sample");
    mean += x;
  }
  mean /= n;
  // spread: the samples must fill three dimensions, not a plane (rotation about one axis only) or a line
  Mat3 C = Mat3::Zero();
  for (const Vec3& x : m) C += (x - mean) * (x - mean).transpose();
  C /= n;
  const Eigen::SelfAdjointEigenSolver<Mat3> es(C);
  const Vec3 ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();  // ascending
  if (ev(2) < 1e-6) throw InputError("magnetometer: all samples are the same (the sensor did not rotate)");
  if (ev(0) < 0.15 * ev(2))
    throw InputError("magnetometer: the samples lie near a plane (spread ratio " + std::to_string(ev(0) / ev(2)) +
                     " < 0.15); rotate the sensor about more than one axis");
  // quadric a x² + b y² + c z² + 2d xy + 2e xz + 2f yz + 2g x + 2h y + 2i z = 1, in centred and scaled
  // coordinates for conditioning
  const double s = ev(2);
  Eigen::MatrixXd D(n, 9);
  for (int i = 0; i < n; ++i) {
    const Vec3 p = (m[static_cast<std::size_t>(i)] - mean) / s;
    D.row(i) << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(), 2 * p.x() * p.y(), 2 * p.x() * p.z(), 2 * p.y() * p.z(),
        2 * p.x(), 2 * p.y(), 2 * p.z();
  }
  const Eigen::VectorXd v = D.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(n));
  Mat3 A;
  A << v(0), v(3), v(4), v(3), v(1), v(5), v(4), v(5), v(2);
  const Vec3 gv(v(6), v(7), v(8));
  const Eigen::SelfAdjointEigenSolver<Mat3> ea(A);
  if (!v.allFinite() || ea.eigenvalues().minCoeff() <= 0.0)
    throw InputError("magnetometer: the samples do not fit an ellipsoid (too few orientations or a disturbed field)");
  const Vec3 c = -A.ldlt().solve(gv);
  const double k = 1.0 + c.dot(A * c);
  if (!(k > 0.0)) throw InputError("magnetometer: degenerate ellipsoid fit");
  // (p − c)ᵀ (A/k) (p − c) = 1; W = sqrtm(A/k) maps the ellipsoid onto the unit sphere
  const Eigen::SelfAdjointEigenSolver<Mat3> ek(A / k);
  const Mat3 W = ek.eigenvectors() * ek.eigenvalues().cwiseSqrt().asDiagonal() * ek.eigenvectors().transpose();
  // keep the volume: the field strength is the geometric mean of the semi-axes
  const double field = std::cbrt(1.0 / W.determinant()) * s;
  MagFitResult r;
  r.hard_iron_uT = mean + s * c;
  r.S = W * (field / s);
  r.field_uT = field;
  double se = 0.0;
  for (const Vec3& x : m) {
    const double e = (r.S * (x - r.hard_iron_uT)).norm() / field - 1.0;
    se += e * e;
  }
  r.fit_error = std::sqrt(se / n);
  return r;
}

// ---- files ---------------------------------------------------------------------------------------------

namespace {
using nlohmann::json;
json vec_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
json mat_json(const Mat3& m) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back(json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return a;
}
Vec3 json_vec(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where + ": expected an array of 3 numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    if (!j[static_cast<std::size_t>(i)].is_number()) throw InputError(where + ": expected a number");
    v(i) = j[static_cast<std::size_t>(i)].get<double>();
  }
  return v;
}
Mat3 json_mat(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where + ": expected a 3×3 array");
  Mat3 m;
  for (int i = 0; i < 3; ++i) m.row(i) = json_vec(j[static_cast<std::size_t>(i)], where).transpose();
  return m;
}
}  // namespace

void save_calibration(const std::string& path, const GloveCalibration& c) {
  json j;
  j["format"] = "hapticd-calibration-1";
  j["glove"] = c.glove;
  j["sensors"] = json::array();
  for (const SensorCalibration& s : c.sensors) {
    j["sensors"].push_back({{"gyr_bias_rad_s", vec_json(s.gyr_bias_rad_s)},
                            {"gyr_T", mat_json(s.gyr_T)},
                            {"acc_bias_m_s2", vec_json(s.acc_bias_m_s2)},
                            {"acc_T", mat_json(s.acc_T)},
                            {"mag_hard_iron_uT", vec_json(s.mag_hard_iron_uT)},
                            {"mag_S", mat_json(s.mag_S)},
                            {"mag_field_uT", s.mag_field_uT},
                            {"mag_fit_error", s.mag_fit_error},
                            {"mag_in_place", s.mag_in_place}});
  }
  std::ofstream f(path);
  if (!f) throw RuntimeFailure("cannot write " + path);
  f << j.dump(2) << '\n';
  if (!f) throw RuntimeFailure("cannot write " + path);
}

std::string sensor_calibration_path(const std::string& hand_calibration_path) {
  std::string p = hand_calibration_path;
  if (p.ends_with(".json")) p.resize(p.size() - 5);
  return p + ".sensors.json";
}

GloveCalibration load_calibration(const std::string& path) {
  const std::string text = read_input_file(path, "calibration file", kMaxSmallFileBytes);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(SourceLocation{path, 0, 0}, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "hapticd-calibration-1")
    throw InputError(SourceLocation{path, 0, 0}, "key 'format': expected \"hapticd-calibration-1\"");
  GloveCalibration c;
  c.glove = j.value("glove", "");
  if (!j.contains("sensors") || !j["sensors"].is_array())
    throw InputError(SourceLocation{path, 0, 0}, "key 'sensors': expected an array");
  for (std::size_t i = 0; i < j["sensors"].size(); ++i) {
    const json& s = j["sensors"][i];
    const std::string w = path + ": sensors[" + std::to_string(i) + "]";
    auto req = [&](const char* k) -> const json& {
      if (!s.contains(k)) throw InputError(w + ": missing key '" + k + "'");
      return s[k];
    };
    SensorCalibration sc;
    sc.gyr_bias_rad_s = json_vec(req("gyr_bias_rad_s"), w + ".gyr_bias_rad_s");
    if (s.contains("gyr_T")) sc.gyr_T = json_mat(s["gyr_T"], w + ".gyr_T");  // optional: identity before 2026-12
    sc.acc_bias_m_s2 = json_vec(req("acc_bias_m_s2"), w + ".acc_bias_m_s2");
    sc.acc_T = json_mat(req("acc_T"), w + ".acc_T");
    sc.mag_hard_iron_uT = json_vec(req("mag_hard_iron_uT"), w + ".mag_hard_iron_uT");
    sc.mag_S = json_mat(req("mag_S"), w + ".mag_S");
    sc.mag_field_uT = s.value("mag_field_uT", 0.0);
    sc.mag_fit_error = s.value("mag_fit_error", 0.0);
    sc.mag_in_place = s.value("mag_in_place", false);
    c.sensors.push_back(sc);
  }
  return c;
}

}  // namespace hapticd::fusion
