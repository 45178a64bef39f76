#!/usr/bin/env python3
"""A small hapticd client over DDS (PyPI `cyclonedds`): watch the hand state live, send commands.

    hapticd_client.py watch [--seconds S] [--json]        print the hand state live; stats at the end
    hapticd_client.py send wrist X Y Z [QW QX QY QZ] [--hand left]   move the palm (a VR tracker's wrist pose)
    hapticd_client.py send object NAME X Y Z [QW QX QY QZ] move a kinematic object
    hapticd_client.py send material NAME MATERIAL          NAME feels like MATERIAL (of the scene's materials:)
    hapticd_client.py send spawn NAME SHAPE SIZE.. X Y Z [QW QX QY QZ] [--kinematic] [--material M]
                                                           a new entity: sphere R | box HX HY HZ | capsule R H (m)
                                                           | mesh FILE SCALE (FILE relative to the scene's directory)
    hapticd_client.py send remove NAME                     an entity (the scene's or a spawned one) leaves
    hapticd_client.py send calibrate STEP                  still | zero-pose | pinch
    hapticd_client.py send reset | reload
    hapticd_client.py events [--seconds S]                 print contact and grasp events, one JSON line each
    hapticd_client.py view [--seconds S] [--save FILE.rrd]    draw it live in rerun (hapticd_view.py)

It is also the pattern for Unity and other clients: the same topics and types (hapticd_types.py,
engine/publish/idl/) from any DDS implementation. Keep CYCLONEDDS_URI pinned to loopback when testing.
"""
import argparse
import json
import os
import sys
import time

from cyclonedds.core import InstanceState, Listener, Policy, Qos, ReadCondition, SampleState, ViewState, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hapticd_types as ht  # noqa: E402


def percentile(sorted_values, p):
    if not sorted_values:
        return float("nan")
    i = min(len(sorted_values) - 1, max(0, int(round(p / 100.0 * (len(sorted_values) - 1)))))
    return sorted_values[i]


def hand_reader(dp, listener=None):
    topic = Topic(dp, ht.TOPIC_HAND_STATE, ht.HandState,
                  qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1),
                          Policy.Deadline(duration(seconds=0.1)),
                          Policy.Liveliness.Automatic(duration(milliseconds=500))))
    qos = Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(64))
    return DataReader(dp, topic, qos=qos, listener=listener)


def watch(args):
    dp = DomainParticipant(args.domain)
    state = {"alive": 0, "lost": 0}

    def on_liveliness(_reader, status):
        state["alive"] = status.alive_count
        if status.alive_count_change < 0:
            state["lost"] += 1

    reader = hand_reader(dp, Listener(on_liveliness_changed=on_liveliness))
    waitset = WaitSet(dp)  # wake as soon as a sample arrives: the latency figure must not include polling
    waitset.attach(ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any))
    latencies_us, ticks, last_print = [], [], 0.0
    first = None
    deadline = time.monotonic() + args.seconds
    last_sample = None
    while time.monotonic() < deadline:
        waitset.wait(duration(milliseconds=50))
        samples = reader.take(N=64)
        now_ns = time.time_ns()
        if not samples:
            if args.until_lost and state["lost"] > 0:
                break
            continue
        for s in samples:
            info = s.sample_info
            if not info.valid_data:
                continue
            latencies_us.append((now_ns - info.source_timestamp) / 1000.0)
            ticks.append(s.tick)
            last_sample = s
            if first is None:
                first = time.monotonic()
        if not args.json and time.monotonic() - last_print > 0.1 and last_sample is not None:
            s = last_sample
            f = s.force_W_n
            tips = " ".join(f"{ht.FINGERS[i]}={'C' if s.in_contact[i] else '-'}"
                            f"{(f[3*i]**2 + f[3*i+1]**2 + f[3*i+2]**2) ** 0.5:.2f}N" for i in range(5))
            p = s.palm_pose_W
            print(f"t={s.time_s:8.3f}s tick={s.tick} palm=({p[0]:+.3f},{p[1]:+.3f},{p[2]:+.3f}) "
                  f"hand={'ok' if s.hand_valid else 'not tracked'} {tips}", flush=True)
            last_print = time.monotonic()
    elapsed = (time.monotonic() - first) if first is not None else 0.0
    lat = sorted(latencies_us)
    result = {
        "samples": len(ticks),
        "rate_hz": (len(ticks) - 1) / elapsed if elapsed > 0 and len(ticks) > 1 else 0.0,
        "ticks_missed": (max(ticks) - min(ticks) + 1 - len(set(ticks))) if ticks else 0,
        "latency_p50_us": percentile(lat, 50),
        "latency_p99_us": percentile(lat, 99),
        "latency_max_us": lat[-1] if lat else float("nan"),
        "liveliness_lost": state["lost"],
        "last": None if last_sample is None else {
            "hand_id": last_sample.hand_id, "tick": last_sample.tick, "time_s": last_sample.time_s,
            "hand_valid": last_sample.hand_valid, "contact_valid": last_sample.contact_valid,
            "palm": list(last_sample.palm_pose_W[:3]),
            "joint_names": list(last_sample.joint_names),
            "joint_angles_rad": list(last_sample.joint_angles_rad),
            "servo_pulse_us": list(last_sample.servo_pulse_us),
            "health": {k: getattr(last_sample, k) for k in HEALTH_FIELDS},
        },
    }
    print(json.dumps(result), flush=True)
    return 0 if ticks else 1


# HandState's driver-health fields (counters since the run started), reported in the "last" sample
HEALTH_FIELDS = ("glove_connected", "glove_frames_received", "glove_frames_dropped", "glove_frames_corrupt",
                 "glove_bytes_discarded", "glove_frames_overrun", "glove_reconnects", "device_connected",
                 "device_commands_dropped", "device_write_errors", "device_reconnects", "device_ack_timeouts",
                 "device_rx_corrupt", "device_board_watchdog_trips")


def events_reader(dp):
    """hapticd/events: reliable and transient-local, as the server writes it (a late reader gets the last 256)."""
    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.History.KeepLast(256),
              Policy.Durability.TransientLocal)
    return DataReader(dp, Topic(dp, ht.TOPIC_EVENTS, ht.ContactEvent, qos=qos), qos=qos)


def events(args):
    dp = DomainParticipant(args.domain)
    reader = events_reader(dp)
    waitset = WaitSet(dp)
    waitset.attach(ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any))
    n = 0
    deadline = time.monotonic() + args.seconds
    while time.monotonic() < deadline:
        waitset.wait(duration(milliseconds=50))
        for e in reader.take(N=64):
            if not e.sample_info.valid_data:
                continue
            n += 1
            print(json.dumps({"hand_id": e.hand_id, "tick": e.tick, "time_s": e.time_s, "kind": e.kind.name,
                              "finger": e.finger, "other_finger": e.other_finger, "entity": e.entity}), flush=True)
    return 0 if n else 1


RESEND_S = 0.5      # a command without a status is sent again after this long
MATCH_WAIT_S = 2.0  # how long the first send waits for discovery to match the server's reader and writer


def send(args):
    dp = DomainParticipant(args.domain)
    rel = Qos(Policy.Reliability.Reliable(duration(milliseconds=10)), Policy.History.KeepLast(32))
    writer = DataWriter(dp, Topic(dp, ht.TOPIC_COMMAND, ht.Command, qos=rel), qos=rel)
    # keep all: statuses of other clients (the topic has every client's) must not push ours out
    all_statuses = Qos(Policy.Reliability.Reliable(duration(milliseconds=10)), Policy.History.KeepAll)
    status_reader = DataReader(dp, Topic(dp, ht.TOPIC_COMMAND_STATUS, ht.CommandStatus, qos=rel), qos=all_statuses)
    kinds = {"wrist": ht.CommandKind.SET_WRIST_POSE, "object": ht.CommandKind.SET_OBJECT_POSE,
             "calibrate": ht.CommandKind.CALIBRATION_STEP, "reset": ht.CommandKind.RESET,
             "reload": ht.CommandKind.RELOAD_SCENE, "material": ht.CommandKind.SET_MATERIAL,
             "spawn": ht.CommandKind.SPAWN_ENTITY, "remove": ht.CommandKind.REMOVE_ENTITY}
    a = list(args.values)
    cmd = ht.Command(client_id=args.client_id, command_id=args.command_id, kind=kinds[args.what], hand_id=args.hand)
    if args.what in ("object", "material", "spawn", "remove"):
        if not a:
            print(f"send {args.what}: name the entity first", file=sys.stderr)
            return 2
        cmd.object_name, a = a[0], a[1:]
    if args.what == "material":
        if len(a) != 1:
            print("send material: ENTITY MATERIAL (a name in the scene's materials:)", file=sys.stderr)
            return 2
        cmd.material = a[0]
    if args.what == "spawn":
        sizes = {"sphere": 1, "box": 3, "capsule": 2, "mesh": 1}
        if not a or a[0] not in sizes or (a[0] == "mesh" and len(a) < 2):
            print("send spawn: NAME SHAPE SIZE.. X Y Z [QW QX QY QZ]; SHAPE is sphere R | box HX HY HZ | "
                  "capsule R H (m) | mesh FILE SCALE", file=sys.stderr)
            return 2
        if a[0] == "mesh":
            cmd.mesh_file, a = a[1], [a[0]] + a[2:]
        n = sizes[a[0]]
        cmd.shape, size, a = a[0], [float(x) for x in a[1:1 + n]], a[1 + n:]
        cmd.size_m = size + [0.0] * (3 - len(size))
        cmd.kinematic = args.kinematic
        cmd.material = args.material
    if args.what in ("wrist", "object", "spawn"):
        v = [float(x) for x in a]
        if len(v) not in (3, 7):
            print("send: a pose is X Y Z [QW QX QY QZ]", file=sys.stderr)
            return 2
        q = v[3:] if len(v) == 7 else [1.0, 0.0, 0.0, 0.0]
        cmd.pose_W = v[:3] + q
    if args.what == "calibrate":
        cmd.calibration_step = a[0] if a else ""
    # Delivery is at least once (engine/publish/README.md, "Commands"): for a moment discovery is one-sided,
    # so the server's reader may not know our writer yet (the command is dropped) or its volatile status
    # writer may not know our reader (the status is lost). So resend the same (client_id, command_id) every
    # RESEND_S until a status comes: the server applies it once and answers every resend.
    deadline = time.monotonic() + args.timeout
    matched_by = min(deadline, time.monotonic() + MATCH_WAIT_S)  # waiting for the match saves a resend
    while time.monotonic() < matched_by and (writer.get_matched_subscriptions() == [] or
                                             status_reader.get_matched_publications() == []):
        time.sleep(0.02)
    sends, next_send = 0, 0.0
    while time.monotonic() < deadline:
        if time.monotonic() >= next_send:
            writer.write(cmd)
            sends += 1
            next_send = time.monotonic() + RESEND_S
        for st in status_reader.take(N=16):
            if st.client_id == args.client_id and st.command_id == args.command_id:
                print(json.dumps({"command_id": st.command_id, "accepted": st.accepted, "reason": st.reason,
                                  "applied_at_tick": st.applied_at_tick, "sends": sends}), flush=True)
                return 0 if st.accepted else 3
        time.sleep(0.005)
    print(json.dumps({"command_id": args.command_id, "accepted": False, "reason": "no status from the server (timeout)",
                      "sends": sends}))
    return 4


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", "0")))
    sub = ap.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("watch", help="print the hand state live")
    w.add_argument("--seconds", type=float, default=10.0)
    w.add_argument("--json", action="store_true", help="print only the final statistics line (JSON)")
    w.add_argument("--until-lost", action="store_true", help="stop when the server's liveliness is lost")
    s = sub.add_parser("send", help="send a command and print the server's status reply")
    s.add_argument("what", choices=["wrist", "object", "material", "spawn", "remove", "calibrate", "reset", "reload"])
    s.add_argument("--kinematic", action="store_true", help="spawn: clients may move it (send object)")
    s.add_argument("--material", default="", help="spawn: one of the scene's materials (default: its 'default')")
    s.add_argument("values", nargs="*")
    s.add_argument("--hand", default="right", help="wrist, calibrate: which hand (a two-hand scene has both)")
    s.add_argument("--client-id", default=f"py-{os.getpid()}")
    s.add_argument("--command-id", type=int, default=1)
    s.add_argument("--timeout", type=float, default=10.0)
    e = sub.add_parser("events", help="print contact and grasp events as they happen, one JSON line each")
    e.add_argument("--seconds", type=float, default=10.0)
    v = sub.add_parser("view", help="draw the hands, fingertips, forces, objects and servo pulses live in rerun")
    v.add_argument("--seconds", type=float, default=0.0, help="stop after this long (0: at Ctrl-C or server gone)")
    v.add_argument("--save", metavar="FILE.rrd", help="write a .rrd file instead of opening the viewer (headless)")
    v.add_argument("--connect", metavar="URL", help="send to a running viewer, e.g. rerun+http://127.0.0.1:9876/proxy")
    v.add_argument("--rate-hz", type=float, default=60.0, help="samples drawn per second of scene time per hand")
    v.add_argument("--force-scale", type=float, default=0.02, help="force arrow length, m per N")
    args = ap.parse_args()
    if args.cmd == "view":
        import hapticd_view  # rerun is needed only here
        return hapticd_view.view(args)
    if args.cmd == "events":
        return events(args)
    return watch(args) if args.cmd == "watch" else send(args)


if __name__ == "__main__":
    sys.exit(main())
