// Helpers shared by the glove tests: random frames and the expected values of the wire vectors.
#pragma once

#include <cstdint>
#include <random>

#include "engine/core/glove_frame.h"

namespace hapticd::glove::test {

// Sensor i of the data vectors in wire_vectors.h (the formula of make_vectors.py).
inline RawSensorSample vector_sensor(int i) {
  RawSensorSample s;
  s.sensor_id = static_cast<uint8_t>(i < 6 ? i : i + 1);
  s.status = static_cast<uint8_t>(i % 3 == 0 ? 0x07 : (i % 3 == 1 ? 0x03 : 0x0B));
  s.acc = {static_cast<int16_t>(1000 + i), static_cast<int16_t>(-2000 - i), static_cast<int16_t>(16384 - 7 * i)};
  s.gyr = {static_cast<int16_t>(-32768 + i), static_cast<int16_t>(32767 - i), static_cast<int16_t>(5 * i)};
  s.temp = static_cast<int16_t>(-1234 + i);
  s.mag = {static_cast<int16_t>((s.status & 0x08) ? -4096 : 300 + i), static_cast<int16_t>(-150 - i),
           static_cast<int16_t>(2047 - i)};
  return s;
}

// A random frame with n sensors (ids increasing, random gaps), random counts and valid status bits.
inline GloveFrame random_frame(std::mt19937& rng, int n, uint32_t sequence, uint64_t time_us) {
  GloveFrame f;
  f.sequence = sequence;
  f.glove_time_us = time_us;
  f.sensor_count = static_cast<uint8_t>(n);
  std::uniform_int_distribution<int> counts(-32768, 32767);
  std::uniform_int_distribution<int> status(0, 31);
  // choose n distinct ids out of 16, in increasing order
  int id = 0;
  for (int i = 0; i < n; ++i) {
    const int room = (kMaxSensors - id) - (n - i);
    id += room > 0 ? std::uniform_int_distribution<int>(0, room > 2 ? 2 : room)(rng) : 0;
    RawSensorSample& s = f.sensors[static_cast<size_t>(i)];
    s.sensor_id = static_cast<uint8_t>(id++);
    s.status = static_cast<uint8_t>(status(rng));
    for (auto& v : s.acc) v = static_cast<int16_t>(counts(rng));
    for (auto& v : s.gyr) v = static_cast<int16_t>(counts(rng));
    for (auto& v : s.mag) v = static_cast<int16_t>(counts(rng));
    s.temp = static_cast<int16_t>(counts(rng));
  }
  return f;
}

inline bool same_frame(const GloveFrame& a, const GloveFrame& b) {
  if (a.sequence != b.sequence || a.glove_time_us != b.glove_time_us || a.sensor_count != b.sensor_count) return false;
  for (size_t i = 0; i < a.sensor_count; ++i) {
    const RawSensorSample& x = a.sensors[i];
    const RawSensorSample& y = b.sensors[i];
    if (x.sensor_id != y.sensor_id || x.status != y.status || x.acc != y.acc || x.gyr != y.gyr || x.temp != y.temp ||
        x.mag != y.mag)
      return false;
  }
  return true;
}

}  // namespace hapticd::glove::test
