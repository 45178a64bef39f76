// Host side of the glove wire protocol (PROTOCOL.md): a resynchronising stream parser and conversions
// between wire data frames and hapticd::GloveFrame. Pure: no I/O, no allocation, no exceptions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "drivers/glove/serial/glove_wire.h"
#include "engine/core/glove_frame.h"

namespace hapticd::glove {

struct ParserStats {
  uint64_t frames_ok = 0;        // frames with a valid header and CRC
  uint64_t frames_corrupt = 0;   // candidates (sync found) rejected by the header check or CRC
  uint64_t bytes_discarded = 0;  // bytes skipped while looking for the next frame
};

// Finds valid frames in a byte stream. After corruption it rescans from the byte after the rejected
// sync, so the next intact frame is found even when the corrupted one hid it (resync within a frame).
// Holds at most two maximal frames of bytes; work per byte is bounded.
class FrameParser {
 public:
  // Appends up to n bytes; returns how many were taken. Call next() until it returns nullptr, then
  // push the rest (there is always room for GW_MAX_FRAME bytes after next() returned nullptr).
  size_t push(const uint8_t* data, size_t n) noexcept;
  // The next valid frame (header + payload + CRC, *frame_len bytes), or nullptr when more bytes are
  // needed. The pointer is valid until the next push(), next() or reset().
  const uint8_t* next(size_t* frame_len) noexcept;

  // Feeds all n bytes, calling on_frame(const uint8_t* frame, size_t len) for each valid frame.
  template <class OnFrame>
  void feed(const uint8_t* data, size_t n, OnFrame&& on_frame) {
    while (n > 0) {
      const size_t k = push(data, n);
      data += k;
      n -= k;
      size_t len = 0;
      while (const uint8_t* f = next(&len)) on_frame(f, len);
    }
  }

  // Drops buffered bytes (after a reconnect: a half frame from the old port must not join the new one).
  void reset() noexcept { head_ = tail_ = 0; }
  size_t buffered() const noexcept { return tail_ - head_; }
  const ParserStats& stats() const noexcept { return stats_; }

 private:
  std::array<uint8_t, 2 * GW_MAX_FRAME> buf_{};
  size_t head_ = 0;
  size_t tail_ = 0;
  ParserStats stats_;
};

// Wire data payload → GloveFrame. sequence and glove_time_us get the wire's 16- and 32-bit values
// (SequenceUnwrapper extends them). False when the payload is malformed.
bool decode_data_payload(const uint8_t* payload, uint16_t len, GloveFrame& out) noexcept;
// A whole frame (as returned by FrameParser::next) of type GW_T_DATA → GloveFrame.
bool decode_data_frame(const uint8_t* frame, size_t len, GloveFrame& out) noexcept;
// GloveFrame → wire data frame (sequence and time truncated to 16/32 bits); returns bytes, 0 if cap
// is too small or the frame invalid (more than 16 sensors, ids not increasing).
size_t encode_data_frame(const GloveFrame& f, uint8_t* out, size_t cap) noexcept;

// Extends the wire's 16-bit sequence and 32-bit µs clock to 32/64 bits and counts sequence gaps.
// A backward jump of the sequence (step ≥ 32768) is a glove restart: the extended sequence and clock
// keep increasing (by one frame, by zero µs) instead of counting ~65000 lost frames.
class SequenceUnwrapper {
 public:
  struct Result {
    uint32_t sequence;
    uint64_t time_us;
    uint32_t gap;    // frames missing before this one (0 when consecutive)
    bool restarted;  // the sequence jumped back (by 32768 or more): the glove rebooted; gap is 0
  };
  Result update(uint16_t wire_sequence, uint32_t wire_time_us) noexcept;
  // Forget the history (the glove restarted): the next frame starts a new count.
  void reset() noexcept { started_ = false; }

 private:
  bool started_ = false;
  uint16_t last_wire_seq_ = 0;
  uint32_t last_wire_time_ = 0;
  uint32_t sequence_ = 0;
  uint64_t time_us_ = 0;
};

// Bytes in a data frame with n sensors, and frames per second at a baud rate (8N1: 10 bits a byte).
constexpr size_t data_frame_bytes(int n_sensors) { return GW_DATA_FRAME_BYTES(static_cast<size_t>(n_sensors)); }
constexpr double max_frame_rate_hz(int n_sensors, double baud) {
  return baud / 10.0 / static_cast<double>(data_frame_bytes(n_sensors));
}

}  // namespace hapticd::glove
