// The calibrate and fuse stages inside the loop: raw counts in, q_WS per sensor out, several frames per
// tick, a sensor that misses frames, and no heap allocation per tick.
#include <gtest/gtest.h>

#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/stages.h"
#include "tests/support/alloc_counter.h"

namespace hapticd {
namespace {

// A still sensor with orientation q_WS, as the MPU6050/HMC5883L would report it (default ranges).
RawSensorSample still_sample(uint8_t id, const Quat& q_WS, const SensorRanges& r) {
  const Vec3 acc = q_WS.conjugate() * Vec3(0, 0, kStandardGravity_m_s2) / r.acc_m_s2_per_count();
  const Vec3 mag = q_WS.conjugate() * Vec3(0, 20, -40) / r.mag_uT_per_count();
  RawSensorSample s;
  s.sensor_id = id;
  s.status = kSensorPresent | kImuFresh | kMagFresh;
  for (int k = 0; k < 3; ++k) {
    s.acc[static_cast<std::size_t>(k)] = static_cast<int16_t>(std::lround(acc(k)));
    s.mag[static_cast<std::size_t>(k)] = static_cast<int16_t>(std::lround(mag(k)));
  }
  return s;
}

TEST(FusionInLoop, CalibrateAndFuseEverySensor) {
  loop::Model m = loop::compile(loop::LoopParams{});
  m.fusion = fusion::make_fusion_model(2, "robust", {}, m.dt_s);
  m.columns = loop::build_columns(m);
  loop::Data d = loop::make_data(m);
  const Quat q0 = Quat::Identity();
  const Quat q1(Eigen::AngleAxisd(0.6, Vec3(1, 2, -1).normalized()));
  GloveFrame f;
  f.sensor_count = 2;
  f.sensors[0] = still_sample(0, q0, m.fusion.ranges);
  f.sensors[1] = still_sample(1, q1, m.fusion.ranges);
  auto tick = [&](int frames) {
    for (int k = 0; k < frames; ++k) {
      f.glove_time_us += 1000;
      d.glove_frames[static_cast<std::size_t>(k)] = f;
    }
    d.glove_frame_count = frames;
    loop::stage_calibrate(m, d);
    loop::stage_fuse(m, d);
  };
  for (int i = 0; i < 200; ++i) tick(1);
  hapticd::test::AllocCounter counter;
  for (int i = 0; i < 200; ++i) tick(i % 3);  // 0, 1 or 2 frames per tick
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_LT(rad_to_deg(quat_angle_between(d.fusion.sensors[0].q_WS, q0)), 1.0);
  EXPECT_LT(rad_to_deg(quat_angle_between(d.fusion.sensors[1].q_WS, q1)), 1.0);
  EXPECT_TRUE(d.fusion.sensors[1].status.flags & fusion::kInitialised);
  // the quaternion columns are registered and read the fused state
  bool found = false;
  for (const auto& c : m.columns)
    if (c.name == "q_WS_s1_w") {
      found = true;
      EXPECT_DOUBLE_EQ(c.get(d, c.arg), d.fusion.sensors[1].q_WS.w());
    }
  EXPECT_TRUE(found);
  // sensor 1 stops answering for 50 frames, then comes back: its filter integrates the whole gap
  f.sensors[1].status = 0;
  for (int i = 0; i < 50; ++i) tick(1);
  f.sensors[1] = still_sample(1, q1, m.fusion.ranges);
  tick(1);
  EXPECT_LT(rad_to_deg(quat_angle_between(d.fusion.sensors[1].q_WS, q1)), 1.0);
}

}  // namespace
}  // namespace hapticd
