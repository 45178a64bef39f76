#!/usr/bin/env bash
# The 1-hour soak (not in CI): runs the demo scene in real time with a recording, samples the server's
# resident memory every 10 s, and reports at the end RSS start/end/max, deadline misses, p99 tick
# duration and lateness, watchdog trips, the real-time options obtained and the drivers' health (from
# the run's manifest.json). Documented in README.md ("Soak").
#
#   bash cmake/soak.sh [OUT_DIR] [extra hapticd run flags, e.g. --rt --cpu 1]
#
# Environment: BUILD_DIR (default build), DURATION_S (default 3600), SCENE (default scenes/demo.yaml),
# SAMPLE_S (default 10). OUT_DIR (default $BUILD_DIR/soak) receives the recording (OUT_DIR/run),
# rss.csv (t_s, rss_kib), summary.txt (hapticd's own summary) and report.txt (the figures below).
# Exit status: hapticd's; 3 when the report finds the watchdog latched or RSS grew by more than 10 %
# from the first sample after start-up (60 s) to the end.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
duration="${DURATION_S:-3600}"
scene="${SCENE:-scenes/demo.yaml}"
sample_s="${SAMPLE_S:-10}"
out="${1:-$build/soak}"
[ $# -gt 0 ] && shift
exe="./$build/hapticd"
[ -x "$exe" ] || { echo "soak: $exe not built (cmake --build $build --target hapticd)" >&2; exit 2; }
rm -rf "$out/run"
mkdir -p "$out"
rss_csv="$out/rss.csv"
echo "t_s,rss_kib" >"$rss_csv"

echo "soak: $exe run $scene --realtime --duration $duration --record $out/run $* (started $(date -u +%FT%TZ))"
"$exe" run "$scene" --realtime --duration "$duration" --record "$out/run" "$@" >"$out/summary.txt" 2>"$out/stderr.txt" &
pid=$!
trap 'kill -INT "$pid" 2>/dev/null || true' INT TERM  # Ctrl-C: hapticd stops cleanly and still reports
start=$(date +%s)
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  [ -n "$rss" ] && echo "$(($(date +%s) - start)),$rss" >>"$rss_csv"
  sleep "$sample_s" &
  wait $! 2>/dev/null || true
done
set +e
wait "$pid"
rc=$?
set -e

python3 - "$out" "$rc" <<'PY' | tee "$out/report.txt"
import csv, json, sys
out, rc = sys.argv[1], int(sys.argv[2])
rows = [(int(r["t_s"]), int(r["rss_kib"])) for r in csv.DictReader(open(f"{out}/rss.csv"))]
try:
    m = json.load(open(f"{out}/run/manifest.json"))
except (OSError, ValueError) as e:
    print(f"soak: no manifest ({e}); hapticd exit {rc}; see {out}/stderr.txt")
    sys.exit(rc or 1)
mib = lambda kib: kib / 1024.0
print(f"soak report: {m['scene']} for {m.get('wall_time_s', 0):.0f} s wall, {m.get('ticks', 0)} ticks, "
      f"status {m['status']}, hapticd exit {rc}")
# the sample at t = 0 is taken before the scene is loaded: "start" is the first one after it
started = [r for r in rows if r[0] > 0] or rows
steady = [r for r in rows if r[0] >= 60]  # after start-up: what a leak would show in
if rows:
    print(f"  RSS           start {mib(started[0][1]):.1f} MiB (t = {started[0][0]} s), "
          + (f"after start-up (60 s) {mib(steady[0][1]):.1f} MiB, " if steady else "")
          + f"end {mib(rows[-1][1]):.1f} MiB, max {mib(max(r[1] for r in rows)):.1f} MiB ({len(rows)} samples)")
t = m.get("timing_us", {})
d, l = t.get("tick_duration", {}), t.get("lateness", {})
print(f"  deadline misses {m.get('deadline_misses')} of {m.get('ticks')} (longest streak "
      f"{m.get('longest_miss_streak')}, skipped periods {m.get('skipped_periods')})")
print(f"  tick duration mean {d.get('mean', 0):.2f} us, p99 {d.get('p99', 0):.2f} us, max {d.get('max', 0):.1f} us")
print(f"  lateness      mean {l.get('mean', 0):.1f} us, p99 {l.get('p99', 0):.1f} us, max {l.get('max', 0):.1f} us")
w = m.get("watchdog", {})
print(f"  watchdog      {w.get('trips', 0)} trips at ticks {w.get('trip_ticks', [])}, recovered at ticks "
      f"{w.get('recovered_ticks', [])}, latched {w.get('latched', False)} (policy {w.get('policy')})")
print(f"  real time     {m.get('realtime', {}).get('obtained', '?')}")
h = m.get("driver_health", {})
print(f"  glove health  {h.get('glove')}")
print(f"  device health {h.get('devices')}")
print(f"  rows          {m.get('rows_written')} written, {m.get('rows_dropped')} dropped")
bad = w.get("latched", False)
if len(steady) >= 2:
    if steady[-1][1] > 1.10 * steady[0][1]:
        print("  RSS GREW by more than 10 % after start-up")
        bad = True
sys.exit(rc if rc != 0 else (3 if bad else 0))
PY
