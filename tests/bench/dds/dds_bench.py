#!/usr/bin/env python3
"""DDS benchmark: latency from the tick's stamp to an external Python subscriber, and the loop's tick time
with 0 and with 4 subscribers attached, side by side in one run (alternating, so machine noise hits both).

    python tests/bench/dds/dds_bench.py [--hapticd build/hapticd] [--seconds 10] [--rounds 2]

Prints one JSON line per run and a summary line. Uses the real server (`hapticd run --realtime --dds`) and
the project's client (engine/publish/python/hapticd_client.py). DDS is pinned to loopback.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
CLIENT = os.path.join(SOURCE, "engine", "publish", "python", "hapticd_client.py")
os.environ["CYCLONEDDS_URI"] = '<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>'


def run(hapticd, scene, seconds, subscribers, domain):
    server = subprocess.Popen([hapticd, "run", scene, "--realtime", "--duration", str(seconds), "--dds",
                               "--dds-domain", str(domain)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    clients = [subprocess.Popen([sys.executable, CLIENT, "--domain", str(domain), "watch", "--json",
                                 "--seconds", str(seconds - 2)], stdout=subprocess.PIPE, text=True)
               for _ in range(subscribers)]
    summary, _ = server.communicate()
    stats = [json.loads(c.communicate()[0].splitlines()[-1]) for c in clients]
    m = re.search(r"tick timing\s+mean ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us, deadline misses (\d+)", summary)
    if not m:
        raise SystemExit("could not read the server's summary:\n" + summary)
    row = {"subscribers": subscribers, "tick_mean_us": float(m[1]), "tick_p99_us": float(m[2]),
           "tick_max_us": float(m[3]), "deadline_misses": int(m[4])}
    if stats:
        row["latency_p50_us"] = statistics.median(s["latency_p50_us"] for s in stats)
        row["latency_p99_us"] = max(s["latency_p99_us"] for s in stats)
        row["client_rate_hz"] = min(s["rate_hz"] for s in stats)
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hapticd", default=os.path.join(SOURCE, "build", "hapticd"))
    ap.add_argument("--scene", default=os.path.join(SOURCE, "scenes", "demo.yaml"))
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--rounds", type=int, default=2)
    a = ap.parse_args()
    rows = {0: [], 4: []}
    domain = 150
    for _ in range(a.rounds):
        for n in (0, 4):
            domain += 1
            r = run(a.hapticd, a.scene, a.seconds, n, domain)
            rows[n].append(r)
            print(json.dumps(r), flush=True)
    p99_0 = statistics.median(r["tick_p99_us"] for r in rows[0])
    p99_4 = statistics.median(r["tick_p99_us"] for r in rows[4])
    print(json.dumps({"summary": "dds", "tick_p99_us_0_subscribers": p99_0, "tick_p99_us_4_subscribers": p99_4,
                      "ratio_4_to_0": p99_4 / p99_0 if p99_0 > 0 else None,
                      "latency_p50_us": statistics.median(r["latency_p50_us"] for r in rows[4]),
                      "latency_p99_us": statistics.median(r["latency_p99_us"] for r in rows[4]),
                      "client_rate_hz": min(r["client_rate_hz"] for r in rows[4])}), flush=True)


if __name__ == "__main__":
    main()
