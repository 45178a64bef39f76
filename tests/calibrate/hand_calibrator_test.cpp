// The hand calibrator runs the loop's own tick and fits what the simulator drew: the gyroscope bias
// (step 1), the mounts (step 2), and refuses a hand that moved during the still step.
#include "engine/calibrate/hand_calibrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "drivers/glove/sim/motions.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/core/error.h"
#include "engine/fusion/registry.h"
#include "engine/hand/hand_model.h"
#include "engine/loop/step.h"

namespace hapticd::calibrate {
namespace {

namespace sim = glove::sim;

// The simulator's ideal sensor-level calibration (as bench tracking takes it), the gyro bias left to step 1.
fusion::FusionModel fusion_of(const sim::SimGlove& g, const std::string& filter) {
  fusion::FusionModel fm;
  fm.sensor_count = g.sensor_count();
  fm.ranges = g.options().ranges;
  for (int i = 0; i < fm.sensor_count; ++i) {
    const sim::SensorErrors& e = g.sensor_errors(i);
    fusion::SensorCalibration& c = fm.sensors[static_cast<size_t>(i)].calibration;
    c.acc_T = e.acc_T.inverse();
    c.acc_bias_m_s2 = e.acc_bias_m_s2;
    c.mag_S = e.mag_T.inverse();
    c.mag_hard_iron_uT = e.mag_bias_uT;
    fm.sensors[static_cast<size_t>(i)].filter = fusion::make_filter_model(filter, {}, 1.0 / g.options().rate_Hz);
  }
  return fm;
}

struct Session {
  hand::HandModel nominal = hand::make_hand_model({});
  sim::SimGloveOptions opt;
  std::unique_ptr<sim::SimGlove> glove;
  explicit Session(const char* motion, uint64_t seed = 3) {
    opt.seed = seed;
    opt.devices = "none";
    glove = std::make_unique<sim::SimGlove>(nominal, opt, sim::make_motion(motion, nominal, opt.motion_params));
    glove->start();
  }
  // feeds every frame up to t1_s (s of glove time)
  void feed(HandCalibrator& cal, double t1_s) {
    GloveFrame frame;
    sim::SimTruth truth;
    for (; t_s <= t1_s; t_s += 1e-3) {
      if (glove->read_until(t_s, &frame, &truth, 1) == 1) cal.add(frame);
    }
  }
  double t_s = 0.0;
};

// step 1 on the flat hand: the bias fitted over 0.3–1.5 s
void still_step(Session& s, HandCalibrator& cal) {
  s.feed(cal, 0.3);
  cal.begin_still();
  s.feed(cal, 1.5);
  cal.end_still();
}

TEST(HandCalibrator, RunsTheLoopsTickFrameByFrame) {
  Session s("calib_flat");
  HandCalibrator cal(make_glove_model(s.nominal, fusion_of(*s.glove, "robust"), s.opt.rate_Hz));
  // the same Model through loop::step_sense/step_act by hand, frame by frame
  const loop::Model m = make_glove_model(s.nominal, fusion_of(*s.glove, "robust"), s.opt.rate_Hz);
  loop::Data d = loop::make_data(m);
  sim::SimGlove twin(s.nominal, s.opt, sim::make_motion("calib_flat", s.nominal, s.opt.motion_params));
  twin.start();
  GloveFrame frame;
  sim::SimTruth truth;
  for (int k = 0; k < 500; ++k) {
    const double t = 1e-3 * k;
    ASSERT_EQ(s.glove->read_until(t, &frame, &truth, 1), 1);
    cal.add(frame);
    ASSERT_EQ(twin.read_until(t, &frame, &truth, 1), 1);
    d.glove_frames[0] = frame;
    d.glove_frame_count = 1;
    ++d.glove_frames_total;
    loop::step_sense(m, d);
    loop::step_act(m, d);
  }
  EXPECT_EQ(cal.frames(), 500u);
  for (size_t j = 0; j < hand::kNumJoints; ++j) EXPECT_EQ(cal.hand_data().q.rad[j], d.hand.q.rad[j]) << j;
  for (int i = 0; i < m.fusion.sensor_count; ++i) {
    EXPECT_TRUE(cal.q_WS()[static_cast<size_t>(i)].isApprox(d.hand.q_WS[static_cast<size_t>(i)], 0.0)) << i;
  }
}

TEST(HandCalibrator, StillStepFitsTheSimulatedGyroscopeBias) {
  Session s("calib_flat");
  HandCalibrator cal(make_glove_model(s.nominal, fusion_of(*s.glove, "robust"), s.opt.rate_Hz));
  still_step(s, cal);
  for (int i = 0; i < s.glove->sensor_count(); ++i) {
    const Vec3 fit = cal.fusion_model().sensors[static_cast<size_t>(i)].calibration.gyr_bias_rad_s;
    const Vec3 truth = s.glove->sensor_errors(i).gyr_bias_rad_s;
    EXPECT_GT(truth.norm(), deg_to_rad(0.5)) << "the simulator draws a bias worth fitting";
    EXPECT_LT((fit - truth).norm(), deg_to_rad(0.1)) << "sensor " << i;
  }
  // the result carries it
  const hand::HandCalibration c = cal.result();
  EXPECT_EQ(c.gyro_bias_rad_s[3], cal.fusion_model().sensors[3].calibration.gyr_bias_rad_s);
}

TEST(HandCalibrator, StillStepRefusesAMovingHandAndNamesTheSensor) {
  Session s("calib_rotate");  // the hand turns about every axis: nothing is still
  HandCalibrator cal(make_glove_model(s.nominal, fusion_of(*s.glove, "robust"), s.opt.rate_Hz));
  s.feed(cal, 1.0);
  cal.begin_still();
  s.feed(cal, 3.0);
  try {
    cal.end_still();
    FAIL() << "a moving hand was accepted as still";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor 0"), std::string::npos) << e.what();
  }
}

TEST(HandCalibrator, ZeroPoseRemovesTheMountErrors) {
  Session s("calib_flat");
  HandCalibrator cal(make_glove_model(s.nominal, fusion_of(*s.glove, "robust"), s.opt.rate_Hz));
  still_step(s, cal);
  s.feed(cal, 2.0);  // the filters converge with the bias removed (calib_flat lasts 3 s)
  // before the zero pose the misplaced mounts (2° 1σ) show as joint angles on the flat hand
  double before = 0.0;
  for (double q : cal.hand_data().q.rad) before = std::max(before, std::abs(q));
  cal.begin_zero();
  s.feed(cal, 2.8);
  cal.end_zero();
  s.feed(cal, 2.95);
  double after = 0.0;
  for (double q : cal.hand_data().q.rad) after = std::max(after, std::abs(q));
  EXPECT_GT(rad_to_deg(before), 1.0);
  EXPECT_LT(rad_to_deg(after), 0.5) << "flat hand after the zero pose";
  EXPECT_LT(after, before / 3);
}

}  // namespace
}  // namespace hapticd::calibrate
