#!/usr/bin/env bash
# The house style, checked: clang-format (.clang-format) on every tracked C/C++ file, and clang-tidy
# (.clang-tidy) on every engine/ and drivers/ source of the build's compile_commands.json.
# Exits non-zero on the first kind of finding. Used by .ci/run after cmake/run-tests.sh has built.
#   BUILD_DIR (default build)    STYLE_ONLY=format|tidy to run one half
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

if [ "${STYLE_ONLY:-format}" != tidy ]; then
  mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.c')
  echo "check-style: clang-format on ${#files[@]} files"
  clang-format --dry-run --Werror "${files[@]}"
fi

if [ "${STYLE_ONLY:-tidy}" != format ]; then
  [ -f "$build/compile_commands.json" ] || { echo "check-style: no $build/compile_commands.json (build first)"; exit 2; }
  root="$(pwd)"
  echo "check-style: clang-tidy on engine/ and drivers/ sources ($jobs jobs)"
  run-clang-tidy -quiet -p "$build" -j "$jobs" "^${root}/(engine|drivers)/.*\.cpp$" > "$build/clang-tidy.log" 2>&1 || {
    grep -E "(warning|error):" "$build/clang-tidy.log" | sort -u | head -50
    echo "check-style: clang-tidy found problems (all of them: $build/clang-tidy.log)"
    exit 1
  }
fi
echo "check-style: ok"
