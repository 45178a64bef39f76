"""`hapticd_client.py view`: the live state drawn in rerun (PyPI `rerun-sdk`), for users and debugging.

    hapticd_client.py view [--seconds S] [--save FILE.rrd | --connect URL] [--rate-hz R] [--force-scale M_PER_N]

Subscribes to hapticd/hand_state and hapticd/scene_state (any number of hands, keyed by hand_id) and
logs, on the timelines `tick` (sequence) and `scene_time` (s), every 1/R s of scene time (default 60 Hz):

    hands/<hand>/joints           Points3D: the 26 OpenXR joints in W (m), radius = the joint's radius
    hands/<hand>/bones            LineStrips3D: each joint to its parent (palm -> wrist, palm -> metacarpal -> ... -> tip)
    hands/<hand>/tips/tracked     Points3D: the tracked fingertips; red while in contact
    hands/<hand>/tips/proxy       Points3D: the proxies (where the fingertips are held on the surface)
    hands/<hand>/forces           Arrows3D: the rendered force on each finger from its proxy, force_scale m per N
    hands/<hand>/devices/device<k>/servo<i>_us  Scalars: the servo pulses sent (µs), device k in the scene's order
    hands/<hand>/devices/neutral  Scalars: 1 while the devices are held neutral
    objects/<name>                Transform3D + a labelled point: each scene object's pose in W
    events                        TextLog: hapticd/events as they come: "<hand> <finger> contact began: <entity>",
                                  "... contact ended: <entity>", "<hand> grasp began: <entity> (thumb, <finger>)",
                                  "<hand> grasp ended: <entity>"

Without --save or --connect it spawns the rerun viewer (needs a display). It ends after S seconds
(0: at Ctrl-C or when the server goes away) and prints one JSON line of counts.
"""
import json
import time

import rerun as rr
from cyclonedds.core import Listener, Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

import hapticd_types as ht
from hapticd_client import events_reader, hand_reader  # the same readers (topics, QoS) as watch and events

# the OpenXR joints' parents along the bones, as on rt/tf (engine/hand/kinematics.h xr_parent_joint)
XR_PARENT = [-1, 0, 0, 2, 3, 4] + [x for d in range(4) for x in [0] + [6 + 5 * d + k for k in range(4)]]
SERVOS_PER_DEVICE = 3


def _pose(a, i=0):  # [x y z qw qx qy qz] at 7*i
    return a[7 * i:7 * i + 3], a[7 * i + 3:7 * i + 7]


def view(args):
    rr.init("hapticd", spawn=False)
    if args.save:
        rr.save(args.save)
    elif args.connect:
        rr.connect_grpc(args.connect)
    else:
        rr.spawn()

    dp = DomainParticipant(args.domain)
    lost = {"n": 0}

    def on_liveliness(_reader, status):
        if status.alive_count_change < 0:
            lost["n"] += 1

    hands = hand_reader(dp, Listener(on_liveliness_changed=on_liveliness))
    scene = DataReader(dp, Topic(dp, ht.TOPIC_SCENE_STATE, ht.SceneState),
                       qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(8)))
    events = events_reader(dp)  # reliable, transient-local: the first events are not missed

    period_s = 1.0 / args.rate_hz
    next_log = {}  # per hand: the scene time of its next logged sample
    counts = {"hand_samples": 0, "logged": 0, "scene_samples": 0, "contact_events": 0}
    seen_hands, seen_objects = set(), set()
    end = time.monotonic() + args.seconds if args.seconds > 0 else float("inf")
    try:
        while time.monotonic() < end:
            samples = hands.take(N=64)
            for s in samples:
                if not s.sample_info.valid_data:
                    continue
                counts["hand_samples"] += 1
                hid = s.hand_id
                seen_hands.add(hid)
                if s.time_s + 1e-9 < next_log.get(hid, -1.0):
                    continue
                next_log[hid] = s.time_s + period_s
                _log_hand(s, args.force_scale)
                counts["logged"] += 1
            for e in events.take(N=64):
                if e.sample_info.valid_data:
                    _log_event(e)
                    counts["contact_events"] += 1
            for sc in scene.take(N=8):
                if not sc.sample_info.valid_data:
                    continue
                counts["scene_samples"] += 1
                _log_scene(sc)
                seen_objects.update(o.name for o in sc.objects)
            if not samples:
                if args.seconds <= 0 and lost["n"] > 0:
                    break
                time.sleep(0.002)
    except KeyboardInterrupt:
        pass
    rr.disconnect()  # flushes the .rrd
    counts.update({"hands": sorted(seen_hands), "objects": sorted(seen_objects), "saved": args.save or None,
                   "liveliness_lost": lost["n"]})
    print(json.dumps(counts), flush=True)
    return 0 if counts["logged"] else 1


def _log_hand(s, force_scale):
    rr.set_time("tick", sequence=s.tick)
    rr.set_time("scene_time", duration=s.time_s)
    base = f"hands/{s.hand_id}"
    if s.hand_valid:
        joints = [list(_pose(s.openxr_pose_W, i)[0]) for i in range(26)]
        rr.log(f"{base}/joints", rr.Points3D(joints, radii=list(s.openxr_radius_m)))
        rr.log(f"{base}/bones", rr.LineStrips3D([[joints[XR_PARENT[i]], joints[i]] for i in range(1, 26)]))
    if s.contact_valid:
        tracked = [s.tip_tracked_W[3 * f:3 * f + 3] for f in range(5)]
        proxy = [s.tip_proxy_W[3 * f:3 * f + 3] for f in range(5)]
        colors = [[230, 40, 40] if s.in_contact[f] else [200, 200, 200] for f in range(5)]
        rr.log(f"{base}/tips/tracked", rr.Points3D(tracked, colors=colors, radii=0.004, labels=list(ht.FINGERS)))
        rr.log(f"{base}/tips/proxy", rr.Points3D(proxy, radii=0.005))
        vectors = [[force_scale * v for v in s.force_W_n[3 * f:3 * f + 3]] for f in range(5)]
        rr.log(f"{base}/forces", rr.Arrows3D(origins=proxy, vectors=vectors))
    if s.device_valid:
        for c, pulse in enumerate(s.servo_pulse_us):
            if pulse:  # 0: no such device (channel 3k+i is servo i of the scene's k-th device)
                k, i = divmod(c, SERVOS_PER_DEVICE)
                rr.log(f"{base}/devices/device{k}/servo{i}_us", rr.Scalars(float(pulse)))
        rr.log(f"{base}/devices/neutral", rr.Scalars(1.0 if s.devices_neutral else 0.0))


def _log_event(e):
    rr.set_time("tick", sequence=e.tick)
    rr.set_time("scene_time", duration=e.time_s)
    kind = e.kind.name
    if kind.startswith("CONTACT"):
        text = f"{e.hand_id} {e.finger} contact {'began' if kind == 'CONTACT_BEGAN' else 'ended'}: {e.entity}"
    elif kind == "GRASP_BEGAN":
        text = f"{e.hand_id} grasp began: {e.entity} ({e.finger}, {e.other_finger})"
    else:
        text = f"{e.hand_id} grasp ended: {e.entity}"
    rr.log("events", rr.TextLog(text, level="INFO"))


def _log_scene(sc):
    rr.set_time("tick", sequence=sc.tick)
    rr.set_time("scene_time", duration=sc.time_s)
    for o in sc.objects:
        p, q = _pose(o.pose_W)
        rr.log(f"objects/{o.name}", rr.Transform3D(translation=list(p), quaternion=rr.Quaternion(xyzw=[q[1], q[2], q[3], q[0]])),
               rr.Points3D([[0.0, 0.0, 0.0]], labels=[o.name], radii=0.003))
