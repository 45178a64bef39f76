#include "drivers/glove/serial/protocol.h"

#include <cstring>

namespace hapticd::glove {

size_t FrameParser::push(const uint8_t* data, size_t n) noexcept {
  if (head_ > 0 && buf_.size() - tail_ < n) {
    std::memmove(buf_.data(), buf_.data() + head_, tail_ - head_);
    tail_ -= head_;
    head_ = 0;
  }
  const size_t k = n < buf_.size() - tail_ ? n : buf_.size() - tail_;
  std::memcpy(buf_.data() + tail_, data, k);
  tail_ += k;
  return k;
}

const uint8_t* FrameParser::next(size_t* frame_len) noexcept {
  while (head_ < tail_) {
    // skip to the next possible sync byte
    if (buf_[head_] != GW_SYNC0) {
      const void* p = std::memchr(buf_.data() + head_, GW_SYNC0, tail_ - head_);
      const size_t to = p ? static_cast<size_t>(static_cast<const uint8_t*>(p) - buf_.data()) : tail_;
      stats_.bytes_discarded += to - head_;
      head_ = to;
      if (head_ == tail_) break;
    }
    size_t len = 0;
    const int r = gw_check(buf_.data() + head_, tail_ - head_, &len);
    if (r == GW_NEED_MORE) return nullptr;
    if (r == GW_FRAME_OK) {
      const uint8_t* f = buf_.data() + head_;
      head_ += len;
      ++stats_.frames_ok;
      *frame_len = len;
      return f;
    }
    if (r != GW_BAD_SYNC) ++stats_.frames_corrupt;
    // rescan from the byte after this false start
    ++head_;
    ++stats_.bytes_discarded;
  }
  head_ = tail_ = 0;
  return nullptr;
}

bool decode_data_payload(const uint8_t* payload, uint16_t len, GloveFrame& out) noexcept {
  gw_data_header h{};
  std::array<gw_sensor, GW_MAX_SENSORS> s{};
  if (!gw_decode_data(payload, len, &h, s.data())) return false;
  out.sequence = h.sequence;
  out.glove_time_us = h.time_us;
  out.sensor_count = h.sensor_count;
  for (size_t i = 0; i < h.sensor_count; ++i) {
    RawSensorSample& d = out.sensors[i];
    d.sensor_id = s[i].id;
    d.status = s[i].status;
    for (size_t k = 0; k < 3; ++k) {
      d.acc[k] = s[i].acc[k];
      d.gyr[k] = s[i].gyr[k];
      d.mag[k] = s[i].mag[k];
    }
    d.temp = s[i].temp;
  }
  for (size_t i = h.sensor_count; i < out.sensors.size(); ++i) out.sensors[i] = RawSensorSample{};
  return true;
}

bool decode_data_frame(const uint8_t* frame, size_t len, GloveFrame& out) noexcept {
  if (len < GW_OVERHEAD_BYTES || gw_frame_type(frame) != GW_T_DATA) return false;
  const uint16_t payload_len = gw_frame_payload_len(frame);
  if (static_cast<size_t>(payload_len) + GW_OVERHEAD_BYTES != len) return false;
  return decode_data_payload(gw_frame_payload(frame), payload_len, out);
}

size_t encode_data_frame(const GloveFrame& f, uint8_t* out, size_t cap) noexcept {
  if (f.sensor_count > GW_MAX_SENSORS) return 0;
  gw_data_header h{};
  h.sequence = static_cast<uint16_t>(f.sequence);
  h.time_us = static_cast<uint32_t>(f.glove_time_us);
  h.sensor_count = f.sensor_count;
  std::array<gw_sensor, GW_MAX_SENSORS> s{};
  int last_id = -1;
  for (size_t i = 0; i < f.sensor_count; ++i) {
    const RawSensorSample& d = f.sensors[i];
    if (d.sensor_id >= GW_MAX_SENSORS || static_cast<int>(d.sensor_id) <= last_id) return 0;
    last_id = d.sensor_id;
    s[i].id = d.sensor_id;
    s[i].status = d.status;
    for (size_t k = 0; k < 3; ++k) {
      s[i].acc[k] = d.acc[k];
      s[i].gyr[k] = d.gyr[k];
      s[i].mag[k] = d.mag[k];
    }
    s[i].temp = d.temp;
  }
  return gw_encode_data(out, cap, &h, s.data());
}

SequenceUnwrapper::Result SequenceUnwrapper::update(uint16_t wire_sequence, uint32_t wire_time_us) noexcept {
  uint32_t gap = 0;
  bool restarted = false;
  if (!started_) {
    started_ = true;
    sequence_ = wire_sequence;
    time_us_ = wire_time_us;
  } else {
    const auto step = static_cast<uint16_t>(wire_sequence - last_wire_seq_);
    if (step >= 0x8000u) {
      restarted = true;
      sequence_ += 1;
    } else {
      gap = step == 0 ? 0u : step - 1u;  // a repeated sequence number is not a gap
      sequence_ += step;
      time_us_ += static_cast<uint32_t>(wire_time_us - last_wire_time_);
    }
  }
  last_wire_seq_ = wire_sequence;
  last_wire_time_ = wire_time_us;
  return {sequence_, time_us_, gap, restarted};
}

}  // namespace hapticd::glove
