// Fuzz target: the glove serial frame parser (drivers/glove/serial). Any byte stream, fed in chunks
// whose sizes come from the input, must never crash, hang or read out of bounds; every frame the
// parser yields must pass gw_check; every decoded data frame must re-encode to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <vector>

#include "drivers/glove/serial/protocol.h"

// Mode bit 7 of the first byte: the rest is a list of (type, length, payload) segments that are
// wrapped into frames with correct checksums, so the payload validation is fuzzed, not just the CRC.
static std::vector<uint8_t> wrap_segments(const uint8_t* data, size_t size) {
  std::vector<uint8_t> out;
  size_t at = 0;
  while (at + 2 <= size) {
    const uint8_t type = data[at];
    size_t len = data[at + 1] * 2u;  // 0…510: past the longest payload too
    at += 2;
    if (len > size - at) len = size - at;
    uint8_t frame[GW_HEADER_BYTES + 512 + GW_TRAILER_BYTES];
    gw_put_header(frame, type, static_cast<uint16_t>(len));
    std::memcpy(frame + GW_HEADER_BYTES, data + at, len);
    const size_t n = gw_put_trailer(frame, static_cast<uint16_t>(len));
    out.insert(out.end(), frame, frame + n);
    at += len;
  }
  return out;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const size_t chunk = 1 + data[0] % 64;  // 1…64 bytes per read(), like a serial port
  const bool wrap = (data[0] & 0x80) != 0;
  data += 1;
  size -= 1;
  std::vector<uint8_t> wrapped;
  if (wrap) {
    wrapped = wrap_segments(data, size);
    data = wrapped.data();
    size = wrapped.size();
  }
  hapticd::glove::FrameParser parser;
  hapticd::glove::SequenceUnwrapper unwrap;
  uint64_t last_time = 0;
  for (size_t at = 0; at < size; at += chunk) {
    const size_t n = size - at < chunk ? size - at : chunk;
    parser.feed(data + at, n, [&](const uint8_t* f, size_t len) {
      size_t checked = 0;
      if (gw_check(f, len, &checked) != GW_FRAME_OK || checked != len) __builtin_trap();
      hapticd::GloveFrame g;
      if (hapticd::glove::decode_data_frame(f, len, g)) {
        uint8_t again[GW_MAX_FRAME];
        const size_t k = hapticd::glove::encode_data_frame(g, again, sizeof again);
        if (k != len || std::memcmp(again, f, len) != 0) __builtin_trap();
        const auto r = unwrap.update(static_cast<uint16_t>(g.sequence), static_cast<uint32_t>(g.glove_time_us));
        if (r.time_us < last_time) __builtin_trap();  // the extended clock never goes back
        last_time = r.time_us;
      }
      uint8_t token = 0, cmd = 0, res = 0;
      gw_decode_ack(gw_frame_payload(f), gw_frame_payload_len(f), &token, &cmd, &res);
      gw_identity id{};
      gw_decode_identity(gw_frame_payload(f), gw_frame_payload_len(f), &id);
    });
    if (parser.buffered() > 2 * GW_MAX_FRAME) __builtin_trap();
  }
  return 0;
}
