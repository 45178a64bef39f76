// Fuzz target: the raw glove log reader (drivers/glove/replay/glove_log.h, glove.raw). Arbitrary bytes
// as a glove.raw file: never crash, hang or trip a sanitizer; InputError is the only refusal. Every
// record of an accepted log must be one the writer could have written: a known kind, at most kMaxSensors
// sensors, and encoding it then decoding it again gives the same record.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "drivers/glove/replay/glove_log.h"
#include "engine/core/error.h"
#include "tests/fuzz/fuzz_file.h"

namespace {

bool same(const hapticd::glove::GloveLogRecord& a, const hapticd::glove::GloveLogRecord& b) {
  if (a.kind != b.kind || a.tracking_lost != b.tracking_lost || a.tick != b.tick) return false;
  if (a.kind != hapticd::glove::GloveLogKind::kFrame) return true;
  const hapticd::GloveFrame &f = a.frame, &g = b.frame;
  if (f.sensor_count != g.sensor_count || f.sequence != g.sequence || f.host_time_ns != g.host_time_ns ||
      f.glove_time_us != g.glove_time_us)
    return false;
  for (size_t i = 0; i < f.sensor_count; ++i) {
    const auto &s = f.sensors[i], &t = g.sensors[i];
    if (s.sensor_id != t.sensor_id || s.status != t.status || s.acc != t.acc || s.gyr != t.gyr || s.temp != t.temp ||
        s.mag != t.mag)
      return false;
  }
  return true;
}

void check(const hapticd::glove::GloveLogRecord& r) {
  using hapticd::glove::GloveLogKind;
  if (r.kind != GloveLogKind::kFrame && r.kind != GloveLogKind::kTracking && r.kind != GloveLogKind::kEnd)
    __builtin_trap();
  if (r.frame.sensor_count > hapticd::kMaxSensors) __builtin_trap();
  std::vector<uint8_t> bytes;
  hapticd::glove::encode_glove_record(r, bytes);
  hapticd::glove::GloveLogRecord again;
  if (hapticd::glove::decode_glove_record(bytes.data(), bytes.size(), again) != bytes.size()) __builtin_trap();
  if (!same(r, again)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hapticd::fuzz::ScratchFile file(".raw");
  try {
    bool truncated = false;
    const hapticd::glove::GloveLog log = hapticd::glove::read_glove_log(file.write(data, size), &truncated);
    if (log.header.source.size() > 64) __builtin_trap();
    for (const auto& r : log.records) check(r);
  } catch (const hapticd::InputError&) {
  }
  return 0;
}
