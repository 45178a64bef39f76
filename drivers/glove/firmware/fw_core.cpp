#include "drivers/glove/firmware/fw_core.h"

namespace fw {
namespace {

int16_t be16(const uint8_t* p) { return static_cast<int16_t>(static_cast<uint16_t>(p[0] << 8) | p[1]); }
int16_t le16(const uint8_t* p) { return static_cast<int16_t>(static_cast<uint16_t>(p[1] << 8) | p[0]); }

}  // namespace

void pack_mpu(const uint8_t regs[kMpuBurstBytes], gw_sensor* s) {
  if (regs[0] & 0x01u) s->status = static_cast<uint8_t>(s->status | GW_ST_IMU_FRESH);
  for (int i = 0; i < 3; ++i) s->acc[i] = be16(regs + 1 + 2 * i);
  s->temp = be16(regs + 7);
  for (int i = 0; i < 3; ++i) s->gyr[i] = be16(regs + 9 + 2 * i);
}

void pack_hmc(const uint8_t regs[kMagBurstBytes], gw_sensor* s) {
  s->mag[0] = be16(regs + 0);
  s->mag[2] = be16(regs + 2);  // the HMC5883L's registers are X, Z, Y
  s->mag[1] = be16(regs + 4);
  for (int i = 0; i < 3; ++i)
    if (s->mag[i] == -4096) s->status = static_cast<uint8_t>(s->status | GW_ST_MAG_OVERFLOW);
}

void pack_qmc(const uint8_t regs[kMagBurstBytes], bool overflow, gw_sensor* s) {
  for (int i = 0; i < 3; ++i) s->mag[i] = le16(regs + 2 * i);
  if (overflow) s->status = static_cast<uint8_t>(s->status | GW_ST_MAG_OVERFLOW);
}

void FrameBuilder::begin(uint8_t* buf, uint16_t sequence, uint32_t time_us, uint8_t count) {
  buf_ = buf;
  len_ = static_cast<uint16_t>(GW_DATA_FIXED_BYTES + count * GW_SENSOR_BYTES);
  p_ = buf + gw_put_header(buf, GW_T_DATA, len_);
  gw_put_u16(p_, sequence);
  gw_put_u16(p_ + 2, static_cast<uint16_t>(time_us));
  gw_put_u16(p_ + 4, static_cast<uint16_t>(time_us >> 16));
  p_[6] = count;
  p_ += GW_DATA_FIXED_BYTES;
}

void FrameBuilder::add(const gw_sensor& s) { p_ += gw_encode_sensor(p_, &s); }

size_t FrameBuilder::finish() { return gw_put_trailer(buf_, len_); }

uint8_t hmc_rate_code(uint16_t hz) {
  // codes 0..6: 0.75, 1.5, 3, 7.5, 15, 30, 75 Hz
  if (hz <= 1) return 1;
  if (hz <= 3) return 2;
  if (hz <= 7) return 3;
  if (hz <= 15) return 4;
  if (hz <= 30) return 5;
  return 6;
}

uint8_t qmc_rate_code(uint16_t hz) {
  // codes 0..3: 10, 50, 100, 200 Hz
  if (hz <= 10) return 0;
  if (hz <= 50) return 1;
  if (hz <= 100) return 2;
  return 3;
}

size_t handle_command(const uint8_t* frame, Config* cfg, const Inventory* inv, uint8_t* out, size_t cap) {
  const uint8_t type = gw_frame_type(frame);
  const uint8_t* p = gw_frame_payload(frame);
  if (type < 0x10) return 0;
  const uint8_t token = p[0];
  uint8_t result = GW_ACK_OK;
  switch (type) {
    case GW_T_CMD_START:
      cfg->streaming = true;
      break;
    case GW_T_CMD_STOP:
      cfg->streaming = false;
      break;
    case GW_T_CMD_SET_RANGES:
      if (p[1] > 3 || p[2] > 3 || p[3] > 7) {
        result = GW_ACK_BAD_ARGUMENT;
      } else {
        cfg->acc_range = p[1];
        cfg->gyro_range = p[2];
        cfg->mag_gain = p[3];
        cfg->sensors_dirty = true;
      }
      break;
    case GW_T_CMD_SET_RATE: {
      const uint16_t rate = gw_get_u16(p + 1);
      const uint16_t mag = gw_get_u16(p + 3);
      if (rate < 1 || rate > 1000 || mag < 1 || mag > 200) {
        result = GW_ACK_BAD_ARGUMENT;
      } else {
        cfg->frame_rate_hz = rate;
        cfg->mag_rate_hz = mag;
        cfg->sensors_dirty = true;
      }
      break;
    }
    case GW_T_CMD_IDENTIFY: {
      gw_identity id{};
      id.token = token;
      id.fw_major = kFwMajor;
      id.fw_minor = kFwMinor;
      id.sensor_count = inv->count;
      id.sensor_mask = inv->mask;
      id.frame_rate_hz = cfg->frame_rate_hz;
      for (unsigned i = 0; i < GW_MAX_SENSORS; ++i) id.mag_kind[i] = inv->mag_kind[i];
      id.ranges_known = 1;
      id.acc_range = cfg->acc_range;
      id.gyro_range = cfg->gyro_range;
      id.mag_gain = cfg->mag_gain;
      return gw_encode_identity(out, cap, &id);
    }
    default:
      result = GW_ACK_UNKNOWN_COMMAND;
      break;
  }
  return gw_encode_ack(out, cap, token, type, result);
}

const uint8_t* CommandReader::feed(uint8_t b) {
  if (n_ == 0 && b != GW_SYNC0) return nullptr;
  buf_[n_++] = b;
  for (;;) {
    size_t len = 0;
    const int r = gw_check(buf_, n_, &len);
    if (r == GW_FRAME_OK) {
      n_ = 0;
      return buf_;  // valid until the next feed
    }
    if (r == GW_NEED_MORE && (n_ < GW_HEADER_BYTES || gw_frame_payload_len(buf_) + GW_OVERHEAD_BYTES <= kCap))
      return nullptr;
    // not a frame (or too long for a command): drop the first byte and rescan
    uint8_t k = 1;
    while (k < n_ && buf_[k] != GW_SYNC0) ++k;
    for (uint8_t i = k; i < n_; ++i) buf_[i - k] = buf_[i];
    n_ = static_cast<uint8_t>(n_ - k);
    if (n_ == 0) return nullptr;
  }
}

}  // namespace fw
