// Synthetic IMU data with known truth for the filter tests.
#pragma once

#include <functional>
#include <vector>

#include "engine/core/math.h"

namespace hapticd::fusion::test {

struct SynthSample {
  double t;
  Quat q_WS;  // truth
  Vec3 gyr, acc;
  Vec3 mag;
  bool has_mag;
};

inline const Vec3 kEarthField_uT(0.0, 20.0, -40.0);  // north and down, ENU

// Constant body rate `w_S` (rad/s) from q0, rate_hz gyro, magnetometer every mag_every-th tick,
// constant gyro bias added, `mag_offset(t)` added to the field (a disturbance in the sensor frame).
inline std::vector<SynthSample> synth(double duration_s, double rate_hz, const Quat& q0, const Vec3& w_S,
                                      int mag_every = 1, const Vec3& gyr_bias = Vec3::Zero(),
                                      std::function<Vec3(double)> mag_offset_S = nullptr) {
  std::vector<SynthSample> out;
  const double dt = 1.0 / rate_hz;
  Quat q = q0;
  const int n = static_cast<int>(duration_s * rate_hz);
  for (int i = 0; i < n; ++i) {
    SynthSample s;
    s.t = i * dt;
    s.q_WS = q;
    s.gyr = w_S + gyr_bias;
    s.acc = q.conjugate() * Vec3(0, 0, kStandardGravity_m_s2);
    s.mag = q.conjugate() * kEarthField_uT + (mag_offset_S ? mag_offset_S(s.t) : Vec3::Zero());
    s.has_mag = (i % mag_every) == 0;
    out.push_back(s);
    const double a = w_S.norm() * dt;
    if (a > 0) q = (q * Quat(Eigen::AngleAxisd(a, w_S.normalized()))).normalized();
  }
  return out;
}

}  // namespace hapticd::fusion::test
