#!/usr/bin/env bash
# Installs what the tests need, builds hapticd with its tests, and runs every test with ctest; then the
# same code under sanitizers and fuzzers. Exits non-zero when any step or any test fails. Used as-is by
# .ci/run. Four jobs (README "Tests"), all by default, or only those named as arguments:
#   release  the Release build, every test                 (BUILD_DIR, default build)
#   fuzz     clang libFuzzer+ASan+UBSan, each fuzz target for HAPTICD_FUZZ_SECONDS (${BUILD_DIR}-fuzz)
#   asan     gcc ASan+UBSan (leaks detected), every test    (${BUILD_DIR}-asan)
#   tsan     gcc TSan, the tests labelled tsan (threads)   (${BUILD_DIR}-tsan)
#   HAPTICD_WERROR=ON to treat warnings as errors (CI sets it)    JOBS (default nproc)
# Each job prints its wall time ("run-tests: <job> took N s").
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"
werror="${HAPTICD_WERROR:-OFF}"
python="$PWD/$build/venv/bin/python"
selected=("$@")
[ ${#selected[@]} -gt 0 ] || selected=(release fuzz asan tsan)
for job in "${selected[@]}"; do
  case "$job" in
    release | fuzz | asan | tsan) ;;
    *) echo "run-tests: unknown job '$job' (release fuzz asan tsan)"; exit 2 ;;
  esac
done

bash cmake/install-deps.sh
bash cmake/python-venv.sh "$build/venv"

# DDS traffic stays on loopback (see engine/publish/README.md).
export CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>'

release() {
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHAPTICD_WERROR="$werror" -DHAPTICD_PYTHON="$python"
  cmake --build "$build" -j "$jobs"
  ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 600
}

# Fuzz targets (tests/fuzz/README.md): a second build with clang, libFuzzer and ASan+UBSan, building
# only the fuzz targets, each run for a short bounded time on its seed corpus. A crash fails the script.
fuzz() {
  local dir="${build}-fuzz"
  CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHAPTICD_FUZZ=ON -DHAPTICD_BENCH=OFF -DHAPTICD_WERROR="$werror" -DHAPTICD_PYTHON="$python"
  cmake --build "$dir" --target fuzz_all -j "$jobs"
  ctest --test-dir "$dir" -L "^fuzz$" --no-tests=error --output-on-failure -j "$jobs" --timeout 600
}

# Sanitizer builds (cmake/Sanitizers.cmake): gcc, RelWithDebInfo, no benchmarks. The run-time options
# (leak detection, suppressions) are set on the tests by CMake, so plain ctest in the directory is the job.
asan() {
  local dir="${build}-asan"
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAPTICD_SANITIZE=address,undefined \
    -DHAPTICD_BENCH=OFF -DHAPTICD_WERROR="$werror" -DHAPTICD_PYTHON="$python"
  cmake --build "$dir" -j "$jobs"
  # Left to the release job:
  # - three tests that measure the wall clock: bench tracking through the CLI has a 60 s budget (two
  #   tests, 2-11 s in Release, over 60 s at ASan's 5-10x), and integration.dds_run holds the loop's p99
  #   with 50 clients churning. Under ASan they would measure the sanitizer, not the code.
  # - five whole simulated calibration sessions through the CLI binary (7-18 s in Release, 137-531 s here:
  #   together 18 of this job's 29 minutes). The code they run is run under ASan by the calibrator's and
  #   the simulator's own tests (tests/calibrate/hand_calibrator_test, tests/drivers sim tests).
  local release_only='Cli\.BenchTracking(CalibratesAndMeetsThePapersExp1Floor|AtTheFirmwaresRanges)|integration\.dds_run'
  release_only+='|CalibrateCli\.(TheScenesFilterParametersRunTheSession|SimulatedSessionWritesAFileThatRunLoads|HandPicksOneHandOfATwoHandScene)'
  release_only+='|hand_bench_tracking_exact|hand_calibrate_sim'
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 900 -E "^(${release_only})\$"
}

# TSan: only the threaded tests (label tsan: publisher over DDS, recorder, serial glove and device readers,
# the recording glove's writer, the SPSC ring, the runner) and what they need (target tsan_all).
tsan() {
  local dir="${build}-tsan"
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAPTICD_SANITIZE=thread \
    -DHAPTICD_BENCH=OFF -DHAPTICD_WERROR="$werror" -DHAPTICD_PYTHON="$python"
  cmake --build "$dir" --target tsan_all -j "$jobs"
  ctest --test-dir "$dir" -L "^tsan$" --no-tests=error --output-on-failure -j "$jobs" --timeout 900
}

for job in "${selected[@]}"; do
  start=$SECONDS
  "$job"
  echo "run-tests: $job took $((SECONDS - start)) s"
done
