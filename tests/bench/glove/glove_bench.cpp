// Glove protocol speed: parsing one 12-sensor frame (resync scan, header, CRC-16, Fletcher-16,
// payload validation, conversion to GloveFrame); the CRC alone; encoding. And the simulated glove's
// cost per frame (the offline runs' own share): the demo's glove (paper-12, random motion, 3 devices),
// without noise, and without the devices' fields, side by side.
// Run: build/tests/bench/glove/glove_bench
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "drivers/glove/serial/protocol.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/hand/hand_model.h"

namespace {

using namespace hapticd;
using namespace hapticd::glove;

GloveFrame make_frame(int n) {
  std::mt19937 rng(1);
  GloveFrame f;
  f.sensor_count = static_cast<uint8_t>(n);
  f.sequence = 42;
  f.glove_time_us = 123456789;
  for (int i = 0; i < n; ++i) {
    RawSensorSample& s = f.sensors[static_cast<size_t>(i)];
    s.sensor_id = static_cast<uint8_t>(i);
    s.status = kSensorPresent | kImuFresh;
    for (auto& v : s.acc) v = static_cast<int16_t>(rng());
    for (auto& v : s.gyr) v = static_cast<int16_t>(rng());
    for (auto& v : s.mag) v = static_cast<int16_t>(rng());
    s.temp = static_cast<int16_t>(rng());
  }
  return f;
}

std::vector<uint8_t> encoded(int n) {
  std::vector<uint8_t> b(GW_MAX_FRAME);
  b.resize(encode_data_frame(make_frame(n), b.data(), b.size()));
  return b;
}

void BM_ParseFrame(benchmark::State& state) {
  const auto bytes = encoded(static_cast<int>(state.range(0)));
  FrameParser parser;
  GloveFrame out;
  int64_t frames = 0;
  for (auto _ : state) {
    parser.feed(bytes.data(), bytes.size(),
                [&](const uint8_t* f, size_t len) { frames += decode_data_frame(f, len, out) ? 1 : 0; });
    benchmark::DoNotOptimize(out);
  }
  if (frames != state.iterations()) state.SkipWithError("frames lost");
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(bytes.size()));
  state.counters["bytes/frame"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_ParseFrame)->Arg(12)->Arg(6)->Arg(1);

void BM_Crc16(benchmark::State& state) {
  const auto bytes = encoded(12);
  for (auto _ : state) benchmark::DoNotOptimize(gw_crc16(bytes.data(), bytes.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(bytes.size()));
}
BENCHMARK(BM_Crc16);

void BM_EncodeFrame12(benchmark::State& state) {
  const GloveFrame f = make_frame(12);
  uint8_t buf[GW_MAX_FRAME];
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_data_frame(f, buf, sizeof buf));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodeFrame12);

}  // namespace

// One frame of the simulated glove as the loop reads it at 1 kHz (read_until at the frame's time).
void BM_SimGloveFrame(benchmark::State& state, bool noise, const char* devices) {
  hand::HandParams hp;
  hp.layout = hand::LayoutId::kPaper12;
  sim::SimGloveOptions o;
  o.seed = 7;
  o.motion = "random";
  o.noise = noise;
  o.devices = devices;
  sim::SimGlove g(hand::make_hand_model(hp), o);
  g.start();
  GloveFrame f;
  uint64_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.read_until(static_cast<double>(k) / o.rate_Hz, &f, nullptr, 1));
    ++k;
  }
}
BENCHMARK_CAPTURE(BM_SimGloveFrame, demo, true, "thumb,index,middle")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimGloveFrame, no_noise, false, "thumb,index,middle")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimGloveFrame, no_devices, true, "none")->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
