// The data-driven calibration routine (engine/calibrate/routine.h) on the simulated glove with the
// magnetometer errors of a real board (10 µT hard iron, 5 % soft iron, the chip turned 2° against the
// MPU6050), at 100 frames/s (the firmware's default, where the fixed-count windows were refused) and at
// 1 kHz: every step is found from the data and the sensor calibration it fits makes the hand track.
#include <gtest/gtest.h>

#include "drivers/glove/sim/experiments/tracking.h"
#include "drivers/glove/sim/motions.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/calibrate/routine.h"
#include "engine/core/error.h"
#include "engine/fusion/registry.h"

namespace hapticd {
namespace {

experiments::TrackingResult run_at(double rate_hz) {
  experiments::TrackingConfig cfg;
  cfg.experiment = "exp2_flexion";
  cfg.layout = hand::LayoutId::kPrototype6;  // 6 sensors: the test stays short
  cfg.filter = "gn-cf";
  cfg.seed = 3;
  cfg.estimate_sensor_calibration = true;
  cfg.glove_rate_hz = rate_hz;
  cfg.mag_hard_iron_uT = 10.0;
  cfg.mag_soft_iron = 0.05;
  cfg.mag_misalignment_deg = 2.0;
  return experiments::run_tracking_experiment(cfg);
}

void expect_calibrated(const experiments::TrackingResult& r) {
  EXPECT_TRUE(r.sensor_calibration_estimated);
  // hard iron to a fraction of a µT, the chip's axes to a fraction of a degree (2° uncorrected)
  EXPECT_LT(r.mag_hard_iron_error_uT, 1.0);
  EXPECT_LT(r.mag_alignment_error_deg, 1.0);
  EXPECT_EQ(r.gyro_scale_refused, 0);
  EXPECT_LT(r.gyro_T_error_after, r.gyro_T_error_before);
  EXPECT_TRUE(r.link_fit_ok);
  EXPECT_GT(r.pinch_samples, 100);
  EXPECT_LT(r.joint_rmse_deg, 1.0);
  EXPECT_LT(r.tip_rmse_mm, 4.0);
}

TEST(CalibrationRoutine, FindsEveryStepAt100FramesPerSecond) {
  const experiments::TrackingResult r = run_at(100.0);
  EXPECT_DOUBLE_EQ(r.glove_rate_hz, 100.0);
  expect_calibrated(r);
}

TEST(CalibrationRoutine, FindsEveryStepAt1kFramesPerSecond) {
  const experiments::TrackingResult r = run_at(1000.0);
  EXPECT_DOUBLE_EQ(r.glove_rate_hz, 1000.0);
  expect_calibrated(r);
}

// A recording that stops in the turn step is refused, naming the step; a hand that keeps moving never
// passes step 1.
TEST(CalibrationRoutine, RefusesDataThatNeverReachThePinches) {
  const hand::HandModel nominal = hand::make_hand_model({});
  glove::sim::SimGloveOptions opt;
  opt.rate_Hz = 100.0;
  glove::sim::SimGlove g(nominal, opt, glove::sim::make_motion("still", nominal));
  fusion::FusionModel fm;
  fm.sensor_count = g.sensor_count();
  fm.ranges = opt.ranges;
  for (auto& s : fm.sensors) s.filter = fusion::make_filter_model("gn-cf", {}, 0.01);
  calibrate::HandCalibrator cal(calibrate::make_glove_model(nominal, fm, opt.rate_Hz));
  calibrate::CalibrationRoutine routine(cal);
  g.start();
  GloveFrame frame;
  for (int k = 0; k <= 300; ++k) {  // 3 s flat and still
    if (g.read_until(k / opt.rate_Hz, &frame, nullptr, 1) == 1) routine.add(frame);
  }
  EXPECT_EQ(routine.step(), calibrate::RoutineStep::kWaitTurn) << "1 s of stillness gives the bias at 100 Hz";
  EXPECT_FALSE(routine.done());
  try {
    (void)routine.finish();
    ADD_FAILURE() << "finish() accepted data without pinches";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("waiting for the turn"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapticd
