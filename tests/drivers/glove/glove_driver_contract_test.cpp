// The shared per-sensor health accounting of the glove driver contract.
#include <gtest/gtest.h>

#include "engine/core/glove_driver.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::glove {
namespace {

GloveFrame frame_with(std::initializer_list<std::pair<uint8_t, uint8_t>> id_status) {
  GloveFrame f;
  for (auto [id, status] : id_status) {
    f.sensors[f.sensor_count].sensor_id = id;
    f.sensors[f.sensor_count].status = status;
    ++f.sensor_count;
  }
  return f;
}

constexpr uint8_t kOk = kSensorPresent | kImuFresh;

TEST(GloveHealthTest, CountsDropoutsAndStaleFramesPerSensor) {
  GloveHealth h;
  account_sensors(h, frame_with({{0, kOk}, {1, kOk}, {2, kOk}}));
  EXPECT_EQ(h.sensor_count, 3);
  EXPECT_EQ(h.sensors_seen_mask, 0b111u);
  EXPECT_EQ(h.sensor_dropouts[1], 0u);

  // sensor 1: I2C error; sensor 2: present but no fresh IMU sample (stale, not a dropout)
  account_sensors(h, frame_with({{0, kOk}, {1, kSensorPresent | kSensorI2cError}, {2, kSensorPresent}}));
  EXPECT_EQ(h.sensor_dropouts[0], 0u);
  EXPECT_EQ(h.sensor_dropouts[1], 1u);
  EXPECT_EQ(h.sensor_dropouts[2], 0u);
  EXPECT_EQ(h.sensor_stale_frames[1], 1u);
  EXPECT_EQ(h.sensor_stale_frames[2], 1u);

  // sensor 2 vanishes from the frame: a dropout, and still stale
  account_sensors(h, frame_with({{0, kOk}, {1, kOk}}));
  EXPECT_EQ(h.sensor_dropouts[2], 1u);
  EXPECT_EQ(h.sensor_stale_frames[2], 2u);
  EXPECT_EQ(h.sensor_stale_frames[1], 0u);
  // never-seen ids are not counted
  EXPECT_EQ(h.sensor_dropouts[5], 0u);
}

TEST(GloveHealthTest, AccountingAllocatesNothing) {
  GloveHealth h;
  const GloveFrame f = frame_with({{0, kOk}, {3, kSensorPresent}});
  test::AllocCounter c;
  for (int i = 0; i < 100; ++i) account_sensors(h, f);
  EXPECT_EQ(c.allocations(), 0u);
  EXPECT_EQ(h.sensor_stale_frames[3], 100u);
}

}  // namespace
}  // namespace hapticd::glove
