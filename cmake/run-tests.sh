#!/usr/bin/env bash
# Installs what the tests need, builds hapticd with its tests, and runs every test with ctest.
# Exits non-zero when any step or any test fails. Used as-is by .ci/run.
#   BUILD_DIR (default build)    HAPTICD_WERROR=ON to treat warnings as errors (CI sets it)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

bash cmake/install-deps.sh
bash cmake/python-venv.sh "$build/venv"

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DHAPTICD_WERROR="${HAPTICD_WERROR:-OFF}" -DHAPTICD_PYTHON="$PWD/$build/venv/bin/python"
cmake --build "$build" -j "$jobs"

# DDS traffic stays on loopback (see engine/publish/README.md).
export CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>'
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 600

# Fuzz targets (tests/fuzz/README.md): a second build with clang, libFuzzer and ASan+UBSan, building
# only the fuzz targets, each run for a short bounded time on its seed corpus. A crash fails the script.
fuzz_build="${build}-fuzz"
CC=clang CXX=clang++ cmake -S . -B "$fuzz_build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHAPTICD_FUZZ=ON -DHAPTICD_BENCH=OFF -DHAPTICD_WERROR="${HAPTICD_WERROR:-OFF}" -DHAPTICD_PYTHON="$PWD/$build/venv/bin/python"
cmake --build "$fuzz_build" --target fuzz_all -j "$jobs"
ctest --test-dir "$fuzz_build" -L "^fuzz$" --no-tests=error --output-on-failure -j "$jobs" --timeout 600
