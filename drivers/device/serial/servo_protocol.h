// The servo-board wire protocol (PROTOCOL.md): framing, CRC-16/CCITT, encoder and a resynchronising
// parser shared by the host driver (board→host ACKs) and the test peer (host→board frames).
// Everything here is allocation-free and noexcept.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "engine/core/servo_command.h"

namespace hapticd::device::wire {

inline constexpr uint8_t kSync0 = 0xA5;
inline constexpr uint8_t kSync1 = 0x5A;
inline constexpr uint8_t kVersion = 1;
inline constexpr size_t kHeaderBytes = 6;  // sync0 sync1 version type seq length
inline constexpr size_t kMaxPayload = 64;
inline constexpr size_t kMaxFrame = kHeaderBytes + kMaxPayload + 2;

enum Type : uint8_t {
  kServo = 0x01,      // host→board: pulses for every servo
  kNeutral = 0x02,    // host→board: neutral pulses; the board stores them as its fallback and goes there
  kHeartbeat = 0x03,  // host→board: keep-alive when nothing else was sent
  kHello = 0x04,      // host→board: sent after every (re)connect
  kAck = 0x81,        // board→host: one per valid host frame
};

enum AckFlags : uint8_t {
  kAckAtNeutral = 1u << 0,        // the board is at its stored neutral
  kAckWatchdogTripped = 1u << 1,  // the board went neutral on its own since the previous ACK
  kAckNoNeutralStored = 1u << 2,  // no NEUTRAL frame received yet (outputs off)
};

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor ("123456789" → 0x29B1).
uint16_t crc16_ccitt(const uint8_t* data, size_t len, uint16_t crc = 0xFFFF) noexcept;

// Frame encoders: return the frame length written to out (kMaxFrame bytes available).
// kServo/kNeutral payload: u8 devices, u8 servos per device (3), then devices·3 × u16 LE pulse µs.
size_t encode_pulses(uint8_t type, uint8_t seq, const ServoCommand& cmd, uint8_t* out) noexcept;
size_t encode_empty(uint8_t type, uint8_t seq, uint8_t* out) noexcept;
// ACK payload: u8 acked type, u8 acked seq, u8 AckFlags, u16 LE board-side CRC error count.
size_t encode_ack(uint8_t seq, uint8_t acked_type, uint8_t acked_seq, uint8_t flags, uint16_t crc_errors,
                  uint8_t* out) noexcept;

struct Frame {
  uint8_t type = 0;
  uint8_t seq = 0;
  uint8_t length = 0;
  std::array<uint8_t, kMaxPayload> payload{};
};

// Decodes a kServo/kNeutral payload into cmd (pulses and device_count). False if malformed.
bool decode_pulses(const Frame& f, ServoCommand& cmd) noexcept;

// Byte-at-a-time parser: resynchronises on the next sync pair after a bad byte, length or CRC, so a
// corrupted frame costs at most itself. push() returns true when `frame()` holds a new valid frame.
class Parser {
 public:
  bool push(uint8_t byte) noexcept;
  const Frame& frame() const noexcept { return frame_; }
  uint64_t crc_errors() const noexcept { return crc_errors_; }
  uint64_t bytes_discarded() const noexcept { return discarded_; }

 private:
  bool try_parse() noexcept;  // on buf_: true = valid frame taken; false = need more bytes
  void drop(size_t n) noexcept;

  std::array<uint8_t, kMaxFrame> buf_{};
  size_t len_ = 0;
  Frame frame_{};
  uint64_t crc_errors_ = 0;
  uint64_t discarded_ = 0;
};

}  // namespace hapticd::device::wire
