// Fuzz target: the fuse CSV reader (engine/fusion/imu_log.h, `hapticd fuse --in`). Arbitrary bytes as
// a CSV file (plain, or gzip when they start with its magic): never crash, hang or trip a sanitizer;
// InputError is the only refusal. An accepted log keeps the documented promises: at least 2 rows, time
// strictly increasing, every value finite, every per-row column as long as the time column.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "engine/core/error.h"
#include "engine/fusion/imu_log.h"
#include "tests/fuzz/fuzz_file.h"

namespace {

using hapticd::all_finite;

void check(const hapticd::fusion::ImuLog& log) {
  const size_t n = log.size();
  if (n < 2) __builtin_trap();
  if (log.gyr_rad_s.size() != n || log.acc_m_s2.size() != n || log.mag_uT.size() != n || log.has_mag.size() != n ||
      log.ref_q_WS.size() != n || log.has_ref.size() != n || log.movement.size() != n)
    __builtin_trap();
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(log.t_s[i]) || (i > 0 && !(log.t_s[i] > log.t_s[i - 1]))) __builtin_trap();
    if (!all_finite(log.gyr_rad_s[i]) || !all_finite(log.acc_m_s2[i]) || !all_finite(log.mag_uT[i])) __builtin_trap();
    if (!all_finite(log.ref_q_WS[i])) __builtin_trap();
    if (log.has_mag[i] && !log.has_mag_column) __builtin_trap();
    if (log.has_ref[i] && !log.has_ref_column) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hapticd::fuzz::ScratchFile file(".csv");
  try {
    check(hapticd::fusion::read_imu_log(file.write(data, size)));
  } catch (const hapticd::InputError&) {
  }
  return 0;
}
