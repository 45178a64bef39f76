#!/usr/bin/env bash
# Before/after speed of two hapticd binaries, side by side in one run (engine/bench/README.md "Before and
# after"): the binaries take turns, pinned to one CPU, on
#   tick  the issue's whole tick: scenes/bench_render.yaml (5 fingertips, 12 colliders with the 5,120-
#         triangle mesh, 5 devices) with `filter: robust`, its hand tracked from a replayed 12-sensor glove
#         stream (no simulator cost): the run summary's tick mean and p99;
#   demo  the offline demo with its simulated glove (scenes/demo.yaml, gn-cf): × real time, tick mean, p99.
# The glove stream is recorded once by the first binary (an old binary reads only its own glove log
# version; newer ones read the older versions too).
#
#   bash cmake/bench-before-after.sh OLD_HAPTICD NEW_HAPTICD [ROUNDS] [CPU]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: $0 OLD_HAPTICD NEW_HAPTICD [ROUNDS=3] [CPU=1]" >&2; exit 2; }
old=$1 new=$2 rounds=${3:-3} cpu=${4:-1}
for b in "$old" "$new"; do [ -x "$b" ] || { echo "$0: not an executable: $b" >&2; exit 2; }; done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# the scenes with absolute mesh paths (they are copied out of scenes/)
here=$(pwd)
sed "s|file: meshes/|file: $here/scenes/meshes/|" scenes/bench_render.yaml > "$tmp/tick.yaml"
echo "filter: {name: robust}" >> "$tmp/tick.yaml"
"$old" run scenes/demo.yaml --offline --duration 12 --record "$tmp/rec" > /dev/null 2>&1

summary() {  # binary, args...: "x mean p99" from the run summary (x: × real time)
  local b=$1
  shift
  taskset -c "$cpu" "$b" run "$@" --offline --duration 10 2>&1 |
    sed -nE 's/.*\(([0-9]+)x real time\).*/x \1/p; s/.*tick timing +mean ([0-9.]+) us, p99 ([0-9.]+) us.*/mean \1 p99 \2/p' |
    tr '\n' ' '
}
printf '%-6s %-4s %-40s %s\n' round bin "tick (replayed glove, robust)" "offline demo (simulated glove)"
for i in $(seq "$rounds"); do
  for k in old new; do
    b=$old
    [ "$k" = new ] && b=$new
    t=$(summary "$b" "$tmp/tick.yaml" --glove "replay:$tmp/rec/glove.raw")
    d=$(summary "$b" scenes/demo.yaml)
    printf '%-6s %-4s %-40s %s\n' "$i" "$k" "$t" "$d"
  done
done
