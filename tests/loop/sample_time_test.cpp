// The hand is built from each sensor's orientation at its newest sample's time. The simulated MPU6050
// reads the motion 4.8 ms late (its low-pass filter, as the firmware sets it), and a filter's rectangle
// rule runs half a sample ahead; fusion::orientation_at_sample_time removes both (stage_joint_heading).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "drivers/glove/sim/sim_glove.h"
#include "engine/calibrate/hand_calibrator.h"
#include "engine/fusion/fuse_stage.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/step.h"

namespace hapticd::loop {
namespace {

namespace sim = glove::sim;

// RMS angle between the hand's sensor orientations and the truth over 2–6 s of random finger motion,
// ideal sensors, the glove at rate_hz, the host assuming host_delay_s.
double sensor_rmse_deg(double rate_hz, double host_delay_s) {
  const hand::HandModel nominal = hand::make_hand_model({});
  sim::SimGloveOptions o;
  o.motion = "random";
  o.motion_params.duration_s = 6.0;
  o.noise = false;
  o.imperfections = false;
  o.devices = "none";
  o.rate_Hz = rate_hz;
  o.room.earth.declination_deg = 0.0;   // W's north is magnetic north here (no declination key)
  o.ranges.gyro = GyroRange::k2000dps;  // the random finger motion exceeds ±250 °/s
  sim::SimGlove glove(nominal, o);
  glove.start();
  fusion::FusionModel fm = fusion::make_fusion_model(nominal.layout.count, "robust", {}, 1.0 / rate_hz);
  fm.ranges = o.ranges;
  fm.imu_delay_s = host_delay_s;
  const Model m = calibrate::make_glove_model(nominal, fm, rate_hz);
  Data d = make_data(m);
  GloveFrame frame;
  sim::SimTruth truth;
  double sum_sq = 0.0;
  int count = 0;
  const int frames = static_cast<int>(6.0 * rate_hz);
  for (int k = 0; k < frames; ++k) {
    if (glove.read_until(static_cast<double>(k) / rate_hz, &frame, &truth, 1) != 1) continue;
    d.glove_frames[0] = frame;
    d.glove_frame_count = 1;
    ++d.glove_frames_total;
    step_sense(m, d);
    step_act(m, d);
    if (truth.t_s < 2.0) continue;
    for (int s = 0; s < nominal.layout.count; ++s) {
      const double e = quat_angle_between(d.hand.q_WS[static_cast<size_t>(s)], truth.q_WS[static_cast<size_t>(s)]);
      sum_sq += e * e;
      ++count;
    }
  }
  return rad_to_deg(std::sqrt(sum_sq / count));
}

TEST(SampleTime, TheHandSeesEachSensorAtItsSamplesTimeAtAnyFrameRate) {
  for (const double rate_hz : {100.0, 1000.0}) {
    const double matched = sensor_rmse_deg(rate_hz, kMpu6050Dlpf3Delay_s);
    const double ignored = sensor_rmse_deg(rate_hz, 0.0);  // the delay not modelled: 4.8 ms behind
    std::printf(
        "[ figure ] %.0f frames/s, random finger motion: sensor orientation rmse %.3f deg with the "
        "4.8 ms IMU delay modelled, %.3f deg without\n",
        rate_hz, matched, ignored);
    EXPECT_LT(matched, 0.5 * ignored) << rate_hz;
  }
}

}  // namespace
}  // namespace hapticd::loop
