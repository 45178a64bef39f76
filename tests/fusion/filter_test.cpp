// Every filter behind the common interface: convergence on synthetic data with known truth, slow and
// missing magnetometer samples, bad inputs, no NaN, no heap allocation per update.
#include <gtest/gtest.h>

#include "engine/fusion/metric.h"
#include "engine/fusion/registry.h"
#include "tests/fusion/synthetic.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::fusion {
namespace {

using test::synth;

double err_deg(const Quat& a, const Quat& b) { return rad_to_deg(quat_angle_between(a, b)); }

// Runs the filter over the samples after feeding `wrong_start` as the very first sample (so the filter
// initialises away from the truth and has to converge). Returns the final error in degrees.
double run(Filter& f, const std::vector<test::SynthSample>& s, const Quat* wrong_start = nullptr,
           double* max_err_last_half = nullptr) {
  const double dt = s[1].t - s[0].t;
  if (wrong_start) {
    const Vec3 acc = wrong_start->conjugate() * Vec3(0, 0, kStandardGravity_m_s2);
    const Vec3 mag = wrong_start->conjugate() * test::kEarthField_uT;
    f.update(Vec3::Zero(), acc, &mag, dt);
  }
  double m = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    f.update(s[i].gyr, s[i].acc, s[i].has_mag ? &s[i].mag : nullptr, dt);
    if (max_err_last_half && i > s.size() / 2) m = std::max(m, err_deg(f.q_WS(), s[i].q_WS));
  }
  if (max_err_last_half) *max_err_last_half = m;
  return err_deg(f.q_WS(), s.back().q_WS);
}

class EachFilter : public ::testing::TestWithParam<std::string> {
 protected:
  Filter make(double rate_hz) { return make_filter(GetParam(), {}, 1.0 / rate_hz); }
};

TEST_P(EachFilter, InitialisesFromFirstSample) {
  const Quat q0(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  auto f = make(100);
  const auto s = synth(0.05, 100, q0, Vec3::Zero());
  f.update(s[0].gyr, s[0].acc, &s[0].mag, 0.01);
  EXPECT_LT(err_deg(f.q_WS(), q0), 0.01);
  EXPECT_TRUE(f.status().flags & kInitialised);
  EXPECT_TRUE(f.status().flags & kHeadingValid);
}

TEST_P(EachFilter, RotateHeadingTurnsTheEstimateAboutWorldZOnly) {
  const Quat q0(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  auto f = make(100);
  f.rotate_heading(0.2);  // before initialisation: nothing to turn
  EXPECT_FALSE(f.status().flags & kInitialised);
  const auto s = synth(0.05, 100, q0, Vec3::Zero());
  f.update(s[0].gyr, s[0].acc, &s[0].mag, 0.01);
  const Quat before = f.q_WS();
  f.rotate_heading(0.2);
  const Quat turned = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ())) * before;
  EXPECT_LT(err_deg(f.q_WS(), turned), 1e-9);
  EXPECT_GE(f.q_WS().w(), 0.0);
  for (int k = 0; k < 8; ++k) {  // all the way round: the output keeps w ≥ 0
    f.rotate_heading(1.0);
    EXPECT_GE(f.q_WS().w(), 0.0) << k;
  }
  f.rotate_heading(-8.0);
  f.rotate_heading(std::nan(""));  // ignored
  EXPECT_LT(err_deg(f.q_WS(), turned), 1e-9);
  // the filter carries on from the turned estimate (the next gyro-only step barely moves it)
  f.update(Vec3::Zero(), s[1].acc, nullptr, 0.01);
  EXPECT_LT(err_deg(f.q_WS(), turned), 0.5);
}

TEST_P(EachFilter, StillConvergesFromWrongStart) {
  const Quat truth(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  const Quat wrong = Quat(Eigen::AngleAxisd(deg_to_rad(30), Vec3(0.2, 1, 0.5).normalized())) * truth;
  auto f = make(100);
  EXPECT_LT(run(f, synth(60, 100, truth, Vec3::Zero()), &wrong), 1.0);
}

TEST_P(EachFilter, ConstantRateRotation) {
  const Quat q0(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  auto f = make(200);
  double worst = 0;
  run(f, synth(30, 200, q0, Vec3(deg_to_rad(40), deg_to_rad(-25), deg_to_rad(60))), nullptr, &worst);
  EXPECT_LT(worst, 2.0);
}

TEST_P(EachFilter, SlowMagnetometer75HzBeside1kHzGyro) {
  // mag on 1 tick in 13 (≈ 77 Hz at 1 kHz); rotating about a tilted axis
  const Quat q0(Eigen::AngleAxisd(-0.5, Vec3(0, 1, 1).normalized()));
  auto f = make(1000);
  double worst = 0;
  run(f, synth(20, 1000, q0, Vec3(deg_to_rad(20), deg_to_rad(30), deg_to_rad(-45)), 13), nullptr, &worst);
  EXPECT_LT(worst, 2.0);
}

TEST_P(EachFilter, RecoversAfterMagneticDisturbanceStep) {
  // 30 µT added in the sensor frame from 10 s to 15 s (a motor switched on next to the sensor), then off
  const Quat q0(Eigen::AngleAxisd(0.2, Vec3::UnitY()));
  auto f = make(100);
  auto s = synth(45, 100, q0, Vec3(0, 0, deg_to_rad(10)), 1, Vec3::Zero(),
                 [](double t) { return (t > 10 && t < 15) ? Vec3(30, 0, 0) : Vec3::Zero(); });
  EXPECT_LT(run(f, s), 2.0);
}

TEST_P(EachFilter, NonFiniteInputsNeverGiveNaN) {
  auto f = make(100);
  auto s = synth(5, 100, Quat::Identity(), Vec3(0, 0, 0.3));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    Vec3 g = s[i].gyr, a = s[i].acc, m = s[i].mag;
    double dt = 0.01;
    if (i % 7 == 3) g.x() = nan;
    if (i % 11 == 5) a.y() = inf;
    if (i % 13 == 2) m.z() = nan;
    if (i % 17 == 1) a.setZero();
    if (i % 19 == 4) dt = -1;
    if (i % 23 == 6) dt = nan;
    f.update(g, a, &m, dt);
    ASSERT_TRUE(f.q_WS().coeffs().allFinite());
    ASSERT_NEAR(f.q_WS().norm(), 1.0, 1e-9);
    if (i % 7 == 3) {
      EXPECT_TRUE(f.status().flags & kInputRejected);
    }
  }
  EXPECT_LT(err_deg(f.q_WS(), s.back().q_WS), 5.0);
}

TEST_P(EachFilter, NoAccelerometerYetMeansNotInitialised) {
  auto f = make(100);
  const Vec3 m = test::kEarthField_uT;
  f.update(Vec3::Zero(), Vec3::Zero(), &m, 0.01);
  EXPECT_FALSE(f.status().flags & kInitialised);
}

TEST_P(EachFilter, ZeroHeapAllocationsPerUpdate) {
  auto f = make(1000);
  auto s = synth(2, 1000, Quat::Identity(), Vec3(0.1, 0.2, 0.3), 13);
  f.update(s[0].gyr, s[0].acc, &s[0].mag, 0.001);
  hapticd::test::AllocCounter counter;
  for (const auto& x : s) f.update(x.gyr, x.acc, x.has_mag ? &x.mag : nullptr, 0.001);
  EXPECT_EQ(counter.allocations(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Filters, EachFilter, ::testing::ValuesIn(filter_names()), [](const auto& param_info) {
  std::string n = param_info.param;
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
});

TEST(Factory, UnknownNameAndKeyListTheValidOnes) {
  try {
    make_filter("nope", {}, 0.01);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("gn-cf"), std::string::npos);
  }
  try {
    make_filter("gn-cf", {{"tau", 1.0}}, 0.01);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tau_s"), std::string::npos);
  }
  EXPECT_THROW(parse_param("tau_s=abc"), std::exception);
  EXPECT_THROW(parse_param("tau_s"), std::exception);
  EXPECT_EQ(parse_param("tau_s=0.5").second, 0.5);
}

TEST(Metric, MatchesHandComputedCase) {
  // estimate = reference rotated in the earth frame by 10° about z (pure heading) then 5° about x:
  // d = Rx(5°) Rz(10°): w = cos5 cos2.5... computed by hand below
  const Quat r(Eigen::AngleAxisd(0.9, Vec3(1, -1, 2).normalized()));
  const Quat d = Quat(Eigen::AngleAxisd(deg_to_rad(10), Vec3::UnitZ()));
  const OrientationError e = orientation_error(d * r, r);
  EXPECT_NEAR(rad_to_deg(e.total_rad), 10.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.heading_rad), 10.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.inclination_rad), 0.0, 1e-6);
  // d = (w, x, 0, z) = (0.9, 0.3, 0, 0.3162...) normalised by hand: |d|² = 0.81 + 0.09 + 0.1 = 1
  const Quat d2(0.9, 0.3, 0.0, std::sqrt(0.1));
  const OrientationError e2 = orientation_error(d2 * r, r);
  EXPECT_NEAR(e2.total_rad, 2 * std::acos(0.9), 1e-12);
  EXPECT_NEAR(e2.heading_rad, 2 * std::atan(std::sqrt(0.1) / 0.9), 1e-12);
  EXPECT_NEAR(e2.inclination_rad, 2 * std::acos(std::sqrt(0.81 + 0.1)), 1e-12);
  RmseAccumulator acc;
  acc.add(d2 * r, r);
  acc.add(r, r);  // zero error
  EXPECT_NEAR(acc.total_deg(), rad_to_deg(std::sqrt(0.5 * 4 * std::acos(0.9) * std::acos(0.9))), 1e-9);
  EXPECT_EQ(acc.samples(), 2u);
}

}  // namespace
}  // namespace hapticd::fusion
