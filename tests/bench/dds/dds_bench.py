#!/usr/bin/env python3
"""DDS benchmark: latency from the tick's stamp to an external Python subscriber, and the loop's tick time
with 0 and with 4 subscribers attached, side by side in one run (alternating, so machine noise hits both).
With --flood: the tick time without and with a client flooding 10,000 commands (issue 14's must-show:
every command gets a status, tick p99 within 10 % of the same run without the flood), alternating too.

With --shutdown: how long after SIGINT (clean stop) and after SIGKILL (a crash) a client's hand_state
reader sees the server's instances disposed / its writer gone (issue 14: within 0.5 s and 2 s).

    python tests/bench/dds/dds_bench.py [--hapticd build/hapticd] [--seconds 10] [--rounds 2] [--flood | --shutdown]
                                        [--server-args "--rt --cpu 1"]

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


def flood_client(domain, count, object_name):
    """Writes `count` SET_OBJECT_POSE commands as fast as it can, resends those without a status every 0.5 s
    (the protocol: delivery is at least once), and prints one JSON line: how many got which status."""
    sys.path.insert(0, os.path.dirname(CLIENT))
    import time
    import hapticd_types as ht
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration
    dp = DomainParticipant(domain)
    rel = Qos(Policy.Reliability.Reliable(duration(milliseconds=10)), Policy.History.KeepAll)
    writer = DataWriter(dp, Topic(dp, ht.TOPIC_COMMAND, ht.Command, qos=rel), qos=rel)
    reader = DataReader(dp, Topic(dp, ht.TOPIC_COMMAND_STATUS, ht.CommandStatus, qos=rel), qos=rel)
    end = time.monotonic() + 5.0
    while time.monotonic() < end and (not writer.get_matched_subscriptions() or not reader.get_matched_publications()):
        time.sleep(0.02)
    client_id = f"flood-{os.getpid()}"
    status = {}
    t0 = time.monotonic()

    def take():
        for st in reader.take(N=256):
            if st.client_id == client_id and 1 <= st.command_id <= count and st.command_id not in status:
                status[st.command_id] = st.reason

    def send(cid):
        writer.write(ht.Command(client_id=client_id, command_id=cid, kind=ht.CommandKind.SET_OBJECT_POSE,
                                object_name=object_name, pose_W=[0.3, 0.25, 0.8, 1.0, 0.0, 0.0, 0.0]))

    for cid in range(1, count + 1):
        send(cid)
        if cid % 256 == 0:
            take()
    sent_s = time.monotonic() - t0
    end = time.monotonic() + 20.0
    last_resend = time.monotonic()
    while len(status) < count and time.monotonic() < end:
        take()
        if time.monotonic() - last_resend > 0.5:
            last_resend = time.monotonic()
            for cid in range(1, count + 1):
                if cid not in status:
                    send(cid)
        time.sleep(0.005)
    applied = sum(1 for r in status.values() if r.startswith("applied"))
    limited = sum(1 for r in status.values() if r.startswith("dropped: rate limit"))
    print(json.dumps({"flood_commands": count, "answered": len(status), "applied": applied, "rate_limited": limited,
                      "other": len(status) - applied - limited, "sent_in_s": round(sent_s, 3)}), flush=True)


def run(hapticd, scene, seconds, subscribers, domain, flood=0, server_args=()):
    server = subprocess.Popen([hapticd, "run", scene, "--realtime", "--duration", str(seconds), "--dds",
                               "--dds-domain", str(domain), *server_args], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    clients = [subprocess.Popen([sys.executable, CLIENT, "--domain", str(domain), "watch", "--json",
                                 "--seconds", str(seconds - 2)], stdout=subprocess.PIPE, text=True)
               for _ in range(subscribers)]
    flooder = None
    if flood:
        flooder = subprocess.Popen([sys.executable, os.path.abspath(__file__), "--flood-client", str(domain),
                                    str(flood)], stdout=subprocess.PIPE, text=True)
    summary, _ = server.communicate()
    stats = [json.loads(c.communicate()[0].splitlines()[-1]) for c in clients]
    flood_stats = json.loads(flooder.communicate()[0].splitlines()[-1]) if flooder else None
    m = re.search(r"tick timing\s+mean ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us, deadline misses (\d+)", summary)
    if not m:
        raise SystemExit("could not read the server's summary:\n" + summary)
    row = {"subscribers": subscribers, "tick_mean_us": float(m[1]), "tick_p99_us": float(m[2]),
           "tick_max_us": float(m[3]), "deadline_misses": int(m[4])}
    if flood_stats:
        row.update(flood_stats)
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
    ap.add_argument("--flood", action="store_true", help="without and with a 10,000-command flood (no subscribers)")
    ap.add_argument("--server-args", default="", help="more `hapticd run` flags for --flood, e.g. \"--rt --cpu 1\"")
    ap.add_argument("--shutdown", action="store_true", help="time from SIGINT / SIGKILL to a reader noticing")
    ap.add_argument("--flood-client", nargs=2, metavar=("DOMAIN", "COUNT"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.flood_client:
        flood_client(int(a.flood_client[0]), int(a.flood_client[1]), "pointer")  # the demo's kinematic object
        return
    if a.flood:
        return flood_main(a)
    if a.shutdown:
        return shutdown_main(a)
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


def shutdown_once(hapticd, scene, domain, sig):
    """Seconds from `sig` to the reader seeing every hand_state instance not alive (disposed, or its writer
    gone), with the instance states seen."""
    import signal
    import time
    sys.path.insert(0, os.path.dirname(CLIENT))
    import hapticd_types as ht
    from cyclonedds.core import InstanceState, Policy, Qos, ReadCondition, SampleState, ViewState
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    server = subprocess.Popen([hapticd, "run", scene, "--realtime", "--duration", "0", "--dds", "--dds-domain",
                               str(domain)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    dp = DomainParticipant(domain)
    reader = DataReader(dp, Topic(dp, ht.TOPIC_HAND_STATE, ht.HandState),
                        qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1)))
    cond = ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any)
    alive = {}  # instance handle -> hand_id (a dispose or a lost writer arrives as an invalid sample)
    end = time.monotonic() + 20.0
    while time.monotonic() < end and len(alive) < 2:
        for s in reader.take(N=64, condition=cond):
            if s.sample_info.valid_data:
                alive[s.sample_info.instance_handle] = s.hand_id
        time.sleep(0.01)
        if alive and time.monotonic() > end - 17.0:
            break  # 3 s after start: every hand the scene has is seen by now
    reader.take(N=1024, condition=cond)
    t0 = time.monotonic()
    server.send_signal(sig)
    names = {int(InstanceState.NotAliveDisposed): "disposed", int(InstanceState.NotAliveNoWriters): "no writers"}
    noticed = {}  # hand_id -> (seconds, state)
    while time.monotonic() < t0 + 15.0 and len(noticed) < len(alive):
        for s in reader.take(N=64, condition=cond):
            st = int(s.sample_info.instance_state)
            hand = alive.get(s.sample_info.instance_handle)
            if st in names and hand is not None and hand not in noticed:
                noticed[hand] = (round(time.monotonic() - t0, 4), names[st])
        time.sleep(0.001)
    server.wait(timeout=30)
    return {"signal": signal.Signals(sig).name, "hands": sorted(alive.values()),
            "noticed_after_s": {h: noticed[h][0] for h in sorted(noticed)},
            "instance_state": {h: noticed[h][1] for h in sorted(noticed)},
            "all_noticed_after_s": max(v[0] for v in noticed.values()) if len(noticed) == len(alive) else None}


def shutdown_main(a):
    import signal
    domain = 190
    for _ in range(a.rounds):
        for sig in (signal.SIGINT, signal.SIGKILL):
            domain += 1
            print(json.dumps(shutdown_once(a.hapticd, a.scene, domain, sig)), flush=True)


def flood_main(a):
    rows = {0: [], 10000: []}
    domain = 170
    for _ in range(a.rounds):
        for n in (0, 10000):
            domain += 1
            r = run(a.hapticd, a.scene, a.seconds, 0, domain, flood=n, server_args=a.server_args.split())
            rows[n].append(r)
            print(json.dumps(r), flush=True)
    p99_0 = statistics.median(r["tick_p99_us"] for r in rows[0])
    p99_f = statistics.median(r["tick_p99_us"] for r in rows[10000])
    print(json.dumps({"summary": "flood", "tick_p99_us_without": p99_0, "tick_p99_us_flood": p99_f,
                      "ratio_flood_to_without": p99_f / p99_0 if p99_0 > 0 else None,
                      "every_command_answered": all(r["answered"] == r["flood_commands"] for r in rows[10000])}),
          flush=True)


if __name__ == "__main__":
    main()
