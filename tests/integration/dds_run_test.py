#!/usr/bin/env python3
"""hapticd run --dds against external Python clients (PyPI cyclonedds), on loopback.

Run by ctest:  python dds_run_test.py HAPTICD_EXE SOURCE_DIR
Each test starts the real server on a DDS domain of its own, as a user would, and talks to it with the
project's client (engine/publish/python).
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
import unittest

HAPTICD = sys.argv[1] if len(sys.argv) > 1 else "build/hapticd"
SOURCE = sys.argv[2] if len(sys.argv) > 2 else "."
sys.path.insert(0, os.path.join(SOURCE, "engine", "publish", "python"))
os.environ["CYCLONEDDS_URI"] = '<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>'

from cyclonedds.core import InstanceState, Policy, Qos, ReadCondition, SampleState, ViewState, WaitSet  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402

import hapticd_types as ht  # noqa: E402

CLIENT = os.path.join(SOURCE, "engine", "publish", "python", "hapticd_client.py")
SCENE = os.path.join(SOURCE, "scenes", "demo.yaml")
TWO_HANDS = os.path.join(SOURCE, "scenes", "two_hands.yaml")
_next_domain = [100 + os.getpid() % 100]


def new_domain():
    _next_domain[0] += 1
    return _next_domain[0]


def start_server(domain, seconds, record=None, extra=(), scene=SCENE):
    cmd = [HAPTICD, "run", scene, "--realtime", "--duration", str(seconds), "--dds", "--dds-domain", str(domain)]
    if record:
        cmd += ["--record", record]
    return subprocess.Popen(cmd + list(extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def hand_reader(dp):
    topic = Topic(dp, ht.TOPIC_HAND_STATE, ht.HandState)
    return DataReader(dp, topic, qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(64)))


def collect(reader, seconds):
    ws = WaitSet(reader.participant)
    ws.attach(ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any))
    out, end = [], time.monotonic() + seconds
    while time.monotonic() < end:
        ws.wait(duration(milliseconds=50))
        out += [s for s in reader.take(N=64) if s.sample_info.valid_data]
    return out


def client(domain, *args):
    r = subprocess.run([sys.executable, CLIENT, "--domain", str(domain), *args], capture_output=True, text=True,
                       timeout=60)
    return r.returncode, r.stdout + r.stderr


class DdsRunTest(unittest.TestCase):
    def test_typed_reader_matches_the_runs_own_recording(self):
        domain = new_domain()
        with tempfile.TemporaryDirectory() as rec:
            server = start_server(domain, 5, record=rec)
            dp = DomainParticipant(domain)
            samples = collect(hand_reader(dp), 4.0)
            out, _ = server.communicate(timeout=60)
            self.assertEqual(server.returncode, 0, out)
            self.assertIn("dds           domain %d" % domain, out)
            self.assertGreater(len(samples), 1000, "received %d samples\n%s" % (len(samples), out))
            with open(os.path.join(rec, "ticks.csv")) as f:
                rows = {int(float(r["tick"])): r for r in csv.DictReader(f)}
            checked = 0
            for s in samples[:: max(1, len(samples) // 200)]:
                self.assertEqual(s.hand_id, "right")
                row = rows[s.tick]
                self.assertAlmostEqual(s.time_s, float(row["t_s"]), places=9)
                for name in row:  # every recorded column that the hand state also carries must agree
                    if name in ("tick", "t_s"):
                        continue
                    value = sample_value(s, name)
                    if value is not None:
                        self.assertAlmostEqual(value, float(row[name]), places=6, msg=name)
                checked += 1
            self.assertGreater(checked, 50)

    def test_contact_events_are_the_recordings_contact_edges_one_for_one(self):
        domain = new_domain()
        with tempfile.TemporaryDirectory() as rec:
            dp = DomainParticipant(domain)
            qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.History.KeepLast(256),
                      Policy.Durability.TransientLocal)
            reader = DataReader(dp, Topic(dp, ht.TOPIC_EVENTS, ht.ContactEvent, qos=qos), qos=qos)
            server = start_server(domain, 4, record=rec)
            events = collect(reader, 6.0)  # transient-local: the first ones reach us even if we matched late
            out, _ = server.communicate(timeout=60)
            self.assertEqual(server.returncode, 0, out)
            with open(os.path.join(rec, "ticks.csv")) as f:
                rows = list(csv.DictReader(f))
            recorded = []
            for r in rows:
                for finger in ht.FINGERS:
                    bits = int(float(r.get(f"contact_event_{finger}", "0")))
                    if bits & 2:
                        recorded.append((int(float(r["tick"])), "CONTACT_ENDED", finger))
                    if bits & 1:
                        recorded.append((int(float(r["tick"])), "CONTACT_BEGAN", finger))
            got = [(e.tick, e.kind.name, e.finger) for e in events if e.kind.name.startswith("CONTACT")]
            self.assertGreater(len(recorded), 5, "the demo presses: it has contact edges")
            self.assertEqual(sorted(got), sorted(recorded))
            self.assertIn(f"{len(events)} contact events", out)
            names = {"floor", "table", "ball", "can", "blob", "crate", "pointer"}
            for e in events:
                self.assertEqual(e.hand_id, "right")
                self.assertIn(e.entity, names)

    def test_commands_move_an_object_and_the_wrist(self):
        domain = new_domain()
        server = start_server(domain, 25)  # outlives the eight clients, one after another
        dp = DomainParticipant(domain)
        hands = hand_reader(dp)
        scene = DataReader(dp, Topic(dp, ht.TOPIC_SCENE_STATE, ht.SceneState),
                           qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(8)))
        time.sleep(1.0)
        code, out = client(domain, "send", "object", "pointer", "0.2", "0.1", "0.9", "--command-id", "1")
        self.assertEqual(code, 0, out)
        self.assertEqual(json.loads(out.splitlines()[-1])["reason"], "applied", out)
        code, out = client(domain, "send", "wrist", "-0.1", "0.05", "0.95", "--command-id", "2")
        self.assertEqual(code, 0, out)
        applied_at = json.loads(out.splitlines()[-1])["applied_at_tick"]
        code, out = client(domain, "send", "material", "ball", "metal", "--command-id", "3")
        self.assertEqual(code, 0, out)
        self.assertEqual(json.loads(out.splitlines()[-1])["reason"], "applied", out)
        time.sleep(0.3)
        objects = {o.name: o for st in scene.take(N=8) for o in st.objects}
        self.assertIn("pointer", objects)
        self.assertEqual(list(objects["pointer"].pose_W[:3]), [0.2, 0.1, 0.9])
        # scene_state lists every entity (demo.yaml has eight, one a pure frame), each with its material now
        self.assertEqual(sorted(objects), ["ball", "blob", "can", "crate", "floor", "hand_start", "pointer", "table"])
        self.assertEqual(list(objects["hand_start"].pose_W), [-0.15, 0, 0.86, 1, 0, 0, 0])
        self.assertEqual(objects["hand_start"].material, "")
        self.assertEqual(objects["ball"].material, "metal")  # was rubber
        self.assertEqual(objects["table"].material, "wood")
        # a client's own entity: spawned, listed, moved like a scene entity, removed
        code, out = client(domain, "send", "spawn", "paddle", "box", "0.05", "0.02", "0.005", "0.3", "0", "0.9",
                           "--kinematic", "--material", "foam", "--command-id", "4")
        self.assertEqual(code, 0, out)
        code, out = client(domain, "send", "object", "paddle", "0.3", "0.1", "0.9", "--command-id", "5")
        self.assertEqual(code, 0, out)
        time.sleep(0.3)
        objects = {o.name: o for st in scene.take(N=8) for o in st.objects}
        self.assertIn("paddle", objects)
        self.assertEqual(objects["paddle"].material, "foam")
        self.assertEqual(list(objects["paddle"].pose_W[:3]), [0.3, 0.1, 0.9])
        code, out = client(domain, "send", "remove", "paddle", "--command-id", "6")
        self.assertEqual(code, 0, out)
        # a mesh by a file the server reads (relative to the scene's directory), built off the loop thread
        code, out = client(domain, "send", "spawn", "rock", "mesh", "meshes/blob.obj", "1", "0.3", "-0.2", "0.8",
                           "--command-id", "7")
        self.assertEqual(code, 0, out)
        code, out = client(domain, "send", "spawn", "pebble", "mesh", "meshes/no_such.obj", "1", "0", "0", "0.8",
                           "--command-id", "8")
        self.assertEqual(code, 3, out)
        self.assertIn("mesh: ", out)
        self.assertIn("no_such.obj", out)
        time.sleep(0.3)
        last = scene.take(N=8)[-1]
        self.assertNotIn("paddle", [o.name for o in last.objects])
        self.assertIn("rock", [o.name for o in last.objects])
        later = [s for s in collect(hands, 0.3) if s.tick > applied_at and s.hand_valid]
        self.assertTrue(later, "no tracked hand state after the wrist command")
        for k, v in enumerate([-0.1, 0.05, 0.95]):
            self.assertAlmostEqual(later[-1].palm_pose_W[k], v, places=9)
        server.communicate(timeout=60)
        self.assertEqual(server.returncode, 0)

    def test_a_two_hand_scene_publishes_both_hands_and_each_takes_its_own_wrist_pose(self):
        domain = new_domain()
        with tempfile.TemporaryDirectory() as rec:
            server = start_server(domain, 8, record=rec, scene=TWO_HANDS)
            dp = DomainParticipant(domain)
            hands = hand_reader(dp)
            sys.path.insert(0, os.path.dirname(CLIENT))
            import hapticd_client  # noqa: E402
            events = hapticd_client.events_reader(dp)
            time.sleep(1.0)
            before = collect(hands, 0.5)
            code, out = client(domain, "send", "wrist", "-0.1", "0.3", "0.9", "--hand", "left", "--command-id", "1")
            self.assertEqual(code, 0, out)
            applied_at = json.loads(out.splitlines()[-1])["applied_at_tick"]
            code, out = client(domain, "send", "wrist", "0", "0", "1", "--hand", "up", "--command-id", "2")
            self.assertNotEqual(code, 0, out)
            self.assertIn("wrong hand 'up': this server tracks 'right' and 'left'", out)
            after = collect(hands, 0.5)
            seen_events = collect(events, 1.0)  # transient-local: the first ones reach us though we matched late
            out, _ = server.communicate(timeout=60)
            self.assertEqual(server.returncode, 0, out)
            by_hand = {}
            for s in before + after:
                by_hand.setdefault(s.hand_id, []).append(s)
            self.assertEqual(sorted(by_hand), ["left", "right"], out)
            # before the command both hands press the tray (thumb and index of each, as in the recordings)
            for hand in ("left", "right"):
                early = [s for s in before if s.hand_id == hand and s.hand_valid]
                self.assertTrue(early, hand)
                self.assertTrue(early[-1].in_contact[1], hand)
            # the wrist pose moved the left palm only
            left = [s for s in after if s.hand_id == "left" and s.tick > applied_at and s.hand_valid]
            right = [s for s in after if s.hand_id == "right" and s.tick > applied_at and s.hand_valid]
            self.assertTrue(left and right)
            for k, v in enumerate([-0.1, 0.3, 0.9]):
                self.assertAlmostEqual(left[-1].palm_pose_W[k], v, places=9)
            for k, v in enumerate([-0.10, -0.12, 0.772]):
                self.assertAlmostEqual(right[-1].palm_pose_W[k], v, places=9)
            # contact events name their hand; both hands touched the one tray
            began = {(e.hand_id, e.entity) for e in seen_events if e.kind.name == "CONTACT_BEGAN"}
            self.assertIn(("right", "tray"), began)
            self.assertIn(("left", "tray"), began)
            # each hand recorded: the first into the directory, the second into its side's subdirectory
            for d in (rec, os.path.join(rec, "left")):
                with open(os.path.join(d, "ticks.csv")) as f:
                    self.assertGreater(sum(1 for _ in f), 7000, d)

    def test_malformed_commands_are_rejected_with_reasons(self):
        domain = new_domain()
        # eight clients one after another: each starts Python and discovers the server (seconds on a
        # loaded 2-core machine); the server must outlive the last one
        server = start_server(domain, 20)
        time.sleep(1.0)
        code, out = client(domain, "send", "wrist", "0.05", "0.1", "0.3", "--command-id", "1")
        self.assertEqual(code, 0, out)
        # the demo scene has no hand.tracker: the pose's orientation is not used, and the answer says so
        self.assertEqual(json.loads(out.splitlines()[-1])["reason"],
                         "applied: position only (the scene has no hand.tracker)", out)
        code, out = client(domain, "send", "object", "table", "0", "0", "0", "--command-id", "6")
        self.assertEqual(code, 3, out)
        self.assertIn("'table' is not kinematic", out)
        code, out = client(domain, "send", "object", "no_such_object", "0", "0", "0", "--command-id", "2")
        self.assertEqual(code, 3, out)
        self.assertIn("unknown object 'no_such_object'", out)
        code, out = client(domain, "send", "material", "ball", "glass", "--command-id", "7")
        self.assertEqual(code, 3, out)
        self.assertIn("unknown material 'glass' (the scene's materials: default, foam, metal, rubber, wood)", out)
        code, out = client(domain, "send", "spawn", "ball", "sphere", "0.02", "0", "0", "0.9", "--command-id", "8")
        self.assertEqual(code, 3, out)
        self.assertIn("an entity named 'ball' exists already", out)
        code, out = client(domain, "send", "wrist", "0", "0", "nan", "--command-id", "3")
        self.assertEqual(code, 3, out)
        self.assertIn("NaN", out)
        code, out = client(domain, "send", "wrist", "0", "0", "0", "2", "0", "0", "0", "--command-id", "4")
        self.assertEqual(code, 3, out)
        self.assertIn("not a unit quaternion", out)
        code, out = client(domain, "send", "wrist", "0", "0", "0", "--hand", "left", "--command-id", "5")
        self.assertEqual(code, 3, out)
        self.assertIn("wrong hand 'left'", out)
        summary, _ = server.communicate(timeout=60)
        self.assertEqual(server.returncode, 0, summary)
        self.assertIn("8 commands (7 rejected)", summary)

    def test_fifty_clients_joining_and_leaving_do_not_disturb_the_loop(self):
        domain = new_domain()
        server = start_server(domain, 8)
        time.sleep(1.0)
        joined = 0
        for _ in range(50):
            dp = DomainParticipant(domain)
            reader = hand_reader(dp)
            collect(reader, 0.05)
            del reader
            del dp
            joined += 1
        summary, _ = server.communicate(timeout=60)
        self.assertEqual(server.returncode, 0, summary)
        self.assertEqual(joined, 50)
        self.assertIn("ticks         8000 ", summary)
        # a miss streak can trip the watchdog on a loaded 2-core CI machine whatever the clients do (the
        # loop's timing under churn is measured by tests/bench/dds, not asserted here); the devices must
        # come back, so it may trip and recover but never latch
        self.assertIn("watchdog      ", summary)
        self.assertNotIn("LATCHED", summary)
        print("\n50 clients joined and left; server summary:\n" + summary)

    def test_clients_see_liveliness_lost_when_the_server_stops(self):
        domain = new_domain()
        server = start_server(domain, 3)
        code, out = client(domain, "watch", "--seconds", "20", "--json", "--until-lost")
        server.communicate(timeout=60)
        self.assertEqual(code, 0, out)
        stats = json.loads(out.splitlines()[-1])
        self.assertEqual(stats["liveliness_lost"], 1, out)
        self.assertGreater(stats["samples"], 500, out)


def sample_value(s, column):
    """The hand-state value that a recorded column holds, or None when the state does not carry it."""
    if column.startswith("servo_") and column.endswith("_us"):
        try:
            channel = int(column[len("servo_"):-len("_us")])
        except ValueError:
            return None
        return float(s.servo_pulse_us[channel]) if 0 <= channel < 15 else None
    if column in list(s.joint_names):
        return s.joint_angles_rad[list(s.joint_names).index(column)]
    return None


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
