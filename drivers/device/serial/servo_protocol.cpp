#include "drivers/device/serial/servo_protocol.h"

#include <cstring>

namespace hapticd::device::wire {

uint16_t crc16_ccitt(const uint8_t* data, size_t len, uint16_t crc) noexcept {
  for (size_t i = 0; i < len; ++i) {
    crc = static_cast<uint16_t>(crc ^ (data[i] << 8));
    for (int b = 0; b < 8; ++b) crc = static_cast<uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

namespace {

size_t finish(uint8_t type, uint8_t seq, size_t payload_len, uint8_t* out) noexcept {
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = kVersion;
  out[3] = type;
  out[4] = seq;
  out[5] = static_cast<uint8_t>(payload_len);
  const uint16_t crc = crc16_ccitt(out + 2, 4 + payload_len);
  out[kHeaderBytes + payload_len] = static_cast<uint8_t>(crc & 0xFF);
  out[kHeaderBytes + payload_len + 1] = static_cast<uint8_t>(crc >> 8);
  return kHeaderBytes + payload_len + 2;
}

}  // namespace

size_t encode_pulses(uint8_t type, uint8_t seq, const ServoCommand& cmd, uint8_t* out) noexcept {
  const uint8_t n = cmd.device_count > kMaxDevices ? static_cast<uint8_t>(kMaxDevices) : cmd.device_count;
  uint8_t* p = out + kHeaderBytes;
  *p++ = n;
  *p++ = static_cast<uint8_t>(kServosPerDevice);
  for (size_t k = 0; k < n; ++k)
    for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s) {
      const uint16_t us = cmd.pulse_us[k][s];
      *p++ = static_cast<uint8_t>(us & 0xFF);
      *p++ = static_cast<uint8_t>(us >> 8);
    }
  return finish(type, seq, static_cast<size_t>(p - (out + kHeaderBytes)), out);
}

size_t encode_empty(uint8_t type, uint8_t seq, uint8_t* out) noexcept { return finish(type, seq, 0, out); }

size_t encode_ack(uint8_t seq, uint8_t acked_type, uint8_t acked_seq, uint8_t flags, uint16_t crc_errors,
                  uint8_t* out) noexcept {
  uint8_t* p = out + kHeaderBytes;
  p[0] = acked_type;
  p[1] = acked_seq;
  p[2] = flags;
  p[3] = static_cast<uint8_t>(crc_errors & 0xFF);
  p[4] = static_cast<uint8_t>(crc_errors >> 8);
  return finish(kAck, seq, 5, out);
}

bool decode_pulses(const Frame& f, ServoCommand& cmd) noexcept {
  if (f.type != kServo && f.type != kNeutral) return false;
  if (f.length < 2) return false;
  const uint8_t n = f.payload[0];
  if (n > kMaxDevices || f.payload[1] != kServosPerDevice) return false;
  if (f.length != 2 + n * kServosPerDevice * 2) return false;
  cmd.device_count = n;
  const uint8_t* p = f.payload.data() + 2;
  for (size_t k = 0; k < n; ++k)
    for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s, p += 2)
      cmd.pulse_us[k][s] = static_cast<uint16_t>(p[0] | (p[1] << 8));
  cmd.neutral = f.type == kNeutral;
  return true;
}

void Parser::drop(size_t n) noexcept {
  std::memmove(buf_.data(), buf_.data() + n, len_ - n);
  len_ -= n;
}

bool Parser::try_parse() noexcept {
  for (;;) {
    // find a sync pair at the start of the buffer
    size_t skip = 0;
    while (skip < len_ && !(buf_[skip] == kSync0 && (skip + 1 == len_ || buf_[skip + 1] == kSync1))) ++skip;
    if (skip > 0) {
      discarded_ += skip;
      drop(skip);
    }
    if (len_ < kHeaderBytes) return false;
    if (buf_[2] != kVersion || buf_[5] > kMaxPayload) {
      ++discarded_;
      drop(1);
      continue;
    }
    const size_t total = kHeaderBytes + buf_[5] + 2;
    if (len_ < total) return false;
    const uint16_t crc = crc16_ccitt(buf_.data() + 2, total - 4);
    const uint16_t got = static_cast<uint16_t>(buf_[total - 2] | (buf_[total - 1] << 8));
    if (crc != got) {
      ++crc_errors_;
      ++discarded_;
      drop(1);  // rescan from the next byte: a real frame may start inside the bad one
      continue;
    }
    frame_.type = buf_[3];
    frame_.seq = buf_[4];
    frame_.length = buf_[5];
    std::memcpy(frame_.payload.data(), buf_.data() + kHeaderBytes, frame_.length);
    drop(total);
    return true;
  }
}

bool Parser::push(uint8_t byte) noexcept {
  if (len_ == buf_.size()) {  // cannot happen with a valid length, but never overflow
    ++discarded_;
    drop(1);
  }
  buf_[len_++] = byte;
  return try_parse();
}

}  // namespace hapticd::device::wire
