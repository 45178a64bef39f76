// The firmware's encoder and command handling, compiled for the host from the firmware's own sources
// (fw_core.cpp, glove_wire.c with the AVR's table-free CRC), against the shared vectors and the host parser.
#include <gtest/gtest.h>

#include <vector>

#include "drivers/glove/firmware/fw_core.h"
#include "drivers/glove/serial/protocol.h"
#include "tests/drivers/glove/glove_test_util.h"
#include "tests/drivers/glove/wire_vectors.h"

namespace {

using hapticd::GloveFrame;
using hapticd::RawSensorSample;
using hapticd::glove::test::vector_sensor;

void put_be(uint8_t* p, int16_t v) {
  p[0] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
  p[1] = static_cast<uint8_t>(v);
}
void put_le(uint8_t* p, int16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
}

// What the firmware reads from the chips for vector sensor i: the MPU burst, then an HMC5883L (even
// i) or QMC5883L (odd i), packed as main.cpp's read_slot does.
gw_sensor firmware_sample(int i) {
  const RawSensorSample e = vector_sensor(i);
  uint8_t mpu[fw::kMpuBurstBytes] = {};
  mpu[0] = (e.status & GW_ST_IMU_FRESH) ? 0x01 : 0x00;  // INT_STATUS.DATA_RDY
  for (int k = 0; k < 3; ++k) put_be(mpu + 1 + 2 * k, e.acc[static_cast<size_t>(k)]);
  put_be(mpu + 7, e.temp);
  for (int k = 0; k < 3; ++k) put_be(mpu + 9 + 2 * k, e.gyr[static_cast<size_t>(k)]);
  gw_sensor s{};
  s.id = e.sensor_id;
  s.status = GW_ST_PRESENT;
  fw::pack_mpu(mpu, &s);
  uint8_t mag[fw::kMagBurstBytes] = {};
  if (i % 2 == 0) {  // HMC5883L: X, Z, Y big-endian; overflow shows as -4096
    put_be(mag + 0, e.mag[0]);
    put_be(mag + 2, e.mag[2]);
    put_be(mag + 4, e.mag[1]);
    fw::pack_hmc(mag, &s);
  } else {  // QMC5883L: X, Y, Z little-endian; overflow from its status register
    for (int k = 0; k < 3; ++k) put_le(mag + 2 * k, e.mag[static_cast<size_t>(k)]);
    fw::pack_qmc(mag, (e.status & GW_ST_MAG_OVERFLOW) != 0, &s);
  }
  if (e.status & GW_ST_MAG_FRESH) s.status = static_cast<uint8_t>(s.status | GW_ST_MAG_FRESH);
  return s;
}

TEST(FirmwareTest, TableFreeCrcMatchesTheCheckValue) {
  const uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(gw_crc16(msg, sizeof msg), 0x29B1);
}

TEST(FirmwareTest, EncoderProducesTheSharedVectorsFromRegisterImages) {
  for (int n : {1, 12}) {
    std::vector<uint8_t> buf(GW_DATA_FRAME_BYTES(12));
    fw::FrameBuilder b;
    const uint16_t seq = n == 1 ? 0x1234 : 0xFFFF;
    const uint32_t t = n == 1 ? 0x89ABCDEFu : 4000000000u;
    b.begin(buf.data(), seq, t, static_cast<uint8_t>(n));
    for (int i = 0; i < n; ++i) b.add(firmware_sample(i));
    buf.resize(b.finish());
    if (n == 1)
      EXPECT_EQ(buf, std::vector<uint8_t>(std::begin(kVecData1), std::end(kVecData1)));
    else
      EXPECT_EQ(buf, std::vector<uint8_t>(std::begin(kVecData12), std::end(kVecData12)));

    // and the host parser reads it back
    hapticd::glove::FrameParser p;
    int frames = 0;
    p.feed(buf.data(), buf.size(), [&](const uint8_t* f, size_t len) {
      GloveFrame g;
      ASSERT_TRUE(hapticd::glove::decode_data_frame(f, len, g));
      ASSERT_EQ(g.sensor_count, n);
      for (int i = 0; i < n; ++i) {
        const RawSensorSample e = vector_sensor(i);
        const RawSensorSample& s = g.sensors[static_cast<size_t>(i)];
        EXPECT_EQ(s.status, e.status) << i;
        EXPECT_EQ(s.acc, e.acc);
        EXPECT_EQ(s.gyr, e.gyr);
        EXPECT_EQ(s.mag, e.mag);
        EXPECT_EQ(s.temp, e.temp);
      }
      ++frames;
    });
    EXPECT_EQ(frames, 1);
  }
}

struct Glove {
  fw::Config cfg;
  fw::Inventory inv;
  fw::CommandReader reader;
  // Feeds bytes; returns the answer frames.
  std::vector<std::vector<uint8_t>> feed(const std::vector<uint8_t>& bytes) {
    std::vector<std::vector<uint8_t>> out;
    for (uint8_t b : bytes) {
      const uint8_t* f = reader.feed(b);
      if (!f) continue;
      std::vector<uint8_t> a(64);
      a.resize(fw::handle_command(f, &cfg, &inv, a.data(), a.size()));
      if (!a.empty()) out.push_back(a);
    }
    return out;
  }
};

std::vector<uint8_t> command(uint8_t type, std::vector<uint8_t> payload) {
  std::vector<uint8_t> f(64);
  f.resize(gw_encode_frame(f.data(), f.size(), type, payload.data(), static_cast<uint16_t>(payload.size())));
  return f;
}

void expect_ack(const std::vector<uint8_t>& a, uint8_t token, uint8_t type, uint8_t result) {
  size_t len = 0;
  ASSERT_EQ(gw_check(a.data(), a.size(), &len), GW_FRAME_OK);
  uint8_t t = 0, c = 0, r = 0;
  ASSERT_TRUE(gw_decode_ack(gw_frame_payload(a.data()), gw_frame_payload_len(a.data()), &t, &c, &r));
  EXPECT_EQ(t, token);
  EXPECT_EQ(c, type);
  EXPECT_EQ(r, result);
}

TEST(FirmwareTest, CommandsChangeTheConfigurationAndAreAcknowledged) {
  Glove g;
  g.inv.count = 2;
  g.inv.mask = 0b11;
  g.inv.mag_kind[0] = GW_MAG_HMC5883L;
  g.inv.mag_kind[1] = GW_MAG_QMC5883L;
  // garbage and a truncated command before a valid STOP
  std::vector<uint8_t> bytes = {0x00, 0xA5, 0x13, 0xA5, 0x5A, 0x01};
  const auto stop = command(GW_T_CMD_STOP, {7});
  bytes.insert(bytes.end(), stop.begin(), stop.end());
  auto answers = g.feed(bytes);
  ASSERT_EQ(answers.size(), 1u);
  expect_ack(answers[0], 7, GW_T_CMD_STOP, GW_ACK_OK);
  EXPECT_FALSE(g.cfg.streaming);

  answers = g.feed(std::vector<uint8_t>(std::begin(kVecCmdStart), std::end(kVecCmdStart)));
  ASSERT_EQ(answers.size(), 1u);
  expect_ack(answers[0], 9, GW_T_CMD_START, GW_ACK_OK);
  EXPECT_TRUE(g.cfg.streaming);

  answers = g.feed(command(GW_T_CMD_SET_RANGES, {1, 0, 3, 5}));
  expect_ack(answers.at(0), 1, GW_T_CMD_SET_RANGES, GW_ACK_OK);
  EXPECT_EQ(g.cfg.gyro_range, 3);
  EXPECT_EQ(g.cfg.mag_gain, 5);
  EXPECT_TRUE(g.cfg.sensors_dirty);
  answers = g.feed(command(GW_T_CMD_SET_RANGES, {2, 4, 0, 0}));
  expect_ack(answers.at(0), 2, GW_T_CMD_SET_RANGES, GW_ACK_BAD_ARGUMENT);
  EXPECT_EQ(g.cfg.acc_range, 0);

  answers = g.feed(std::vector<uint8_t>(std::begin(kVecCmdSetRate), std::end(kVecCmdSetRate)));
  expect_ack(answers.at(0), 3, GW_T_CMD_SET_RATE, GW_ACK_OK);
  EXPECT_EQ(g.cfg.frame_rate_hz, 200);
  EXPECT_EQ(g.cfg.mag_rate_hz, 75);

  answers = g.feed(command(GW_T_CMD_IDENTIFY, {4}));
  ASSERT_EQ(answers.size(), 1u);
  gw_identity id{};
  ASSERT_TRUE(gw_decode_identity(gw_frame_payload(answers[0].data()), gw_frame_payload_len(answers[0].data()), &id));
  EXPECT_EQ(id.token, 4);
  EXPECT_EQ(id.sensor_count, 2);
  EXPECT_EQ(id.frame_rate_hz, 200);
  EXPECT_EQ(id.mag_kind[1], GW_MAG_QMC5883L);
  // IDENTITY reports the ranges in use: the last accepted SET_RANGES, not the refused one
  EXPECT_EQ(id.fw_minor, 1);
  EXPECT_EQ(id.ranges_known, 1);
  EXPECT_EQ(id.acc_range, g.cfg.acc_range);
  EXPECT_EQ(id.gyro_range, 3);
  EXPECT_EQ(id.mag_gain, 5);

  // a corrupted command is ignored; the next one is understood
  auto bad = command(GW_T_CMD_STOP, {5});
  bad[6] ^= 0x40;
  auto good = command(GW_T_CMD_STOP, {6});
  bad.insert(bad.end(), good.begin(), good.end());
  answers = g.feed(bad);
  ASSERT_EQ(answers.size(), 1u);
  expect_ack(answers[0], 6, GW_T_CMD_STOP, GW_ACK_OK);
}

TEST(FirmwareTest, MagnetometerRateCodes) {
  EXPECT_EQ(fw::hmc_rate_code(75), 6);
  EXPECT_EQ(fw::hmc_rate_code(15), 4);
  EXPECT_EQ(fw::hmc_rate_code(1), 1);
  EXPECT_EQ(fw::qmc_rate_code(200), 3);
  EXPECT_EQ(fw::qmc_rate_code(75), 2);
  EXPECT_EQ(fw::qmc_rate_code(10), 0);
}

}  // namespace
