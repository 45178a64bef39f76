#!/usr/bin/env python3
"""`hapticd export RUN --mcap` read back with the ecosystem's own readers (PyPI mcap + mcap-ros2-support).

Run by ctest:  python mcap_roundtrip_test.py HAPTICD_EXE SOURCE_DIR
Records the demo scene offline, exports it, and compares every message with ticks.csv: counts per
topic, stamps, joint angles, forces, every tick column, and the tf chains rebuilt into the palm-frame
fingertips and the palm pose that the run recorded.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

HAPTICD = sys.argv[1] if len(sys.argv) > 1 else "build/hapticd"
SOURCE = sys.argv[2] if len(sys.argv) > 2 else "."
SCENE = os.path.join(SOURCE, "scenes", "demo.yaml")
FINGERS = ["thumb", "index", "middle", "ring", "little"]


def qmul(a, b):  # (w, x, y, z)
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def qrot(q, v):
    w, x, y, z = qmul(qmul(q, (0.0, *v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


def compose(a, b):  # poses (p, q): a * b
    p = qrot(a[1], b[0])
    return ((a[0][0] + p[0], a[0][1] + p[1], a[0][2] + p[2]), qmul(a[1], b[1]))


def run(*args):
    r = subprocess.run([HAPTICD, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"hapticd {' '.join(args)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r.stdout


class McapRoundTrip(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.run_dir = os.path.join(cls.tmp.name, "run")
        run("run", SCENE, "--offline", "--duration", "1.5", "--record", cls.run_dir)
        cls.mcap = os.path.join(cls.tmp.name, "run.mcap")
        cls.export_out = run("export", cls.run_dir, "--mcap", cls.mcap, "--rate-hz", "100")
        with open(os.path.join(cls.run_dir, "ticks.csv")) as f:
            cls.rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
        with open(os.path.join(cls.run_dir, "resolved.json")) as f:
            cls.palm_centre_P = json.load(f)["hand"]["geometry"]["palm_centre_m"]
        cls.exported = cls.rows[::10]  # 1 kHz loop, 100 Hz topics: ticks 0, 10, 20, ...
        cls.messages = {}
        with open(cls.mcap, "rb") as f:
            reader = make_reader(f)
            cls.summary = reader.get_summary()
            ros2 = DecoderFactory()
            for schema, channel, message in reader.iter_messages():
                # ROS 2 messages through mcap_ros2's CDR decoder; /hapticd/ticks is JSON, read in its test
                decode = ros2.decoder_for(channel.message_encoding, schema)
                decoded = decode(message.data) if decode is not None else None
                cls.messages.setdefault(channel.topic, []).append((schema, message, decoded))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_topic_has_one_message_per_exported_tick_and_the_summary_says_so(self):
        n = len(self.exported)
        self.assertEqual(n, 150)
        topics = ["/tf", "/hapticd/joint_states", "/hapticd/ticks"] + [f"/hapticd/{f}/wrench" for f in FINGERS[:3]]
        for t in topics:
            self.assertEqual(len(self.messages.get(t, [])), n, t)
        counts = {self.summary.channels[c].topic: k for c, k in self.summary.statistics.channel_message_counts.items()}
        for t in topics:
            self.assertEqual(counts[t], n, t)
        self.assertIn("/tf: 150 messages", self.export_out)

    def test_schemas_are_the_ros2_types(self):
        names = {t: m[0][0].name for t, m in self.messages.items()}
        self.assertEqual(names["/tf"], "tf2_msgs/msg/TFMessage")
        self.assertEqual(names["/hapticd/joint_states"], "sensor_msgs/msg/JointState")
        self.assertEqual(names["/hapticd/index/wrench"], "geometry_msgs/msg/WrenchStamped")

    def test_stamps_are_the_start_time_plus_scene_time(self):
        stamps = [m.log_time for _, m, _ in self.messages["/hapticd/joint_states"]]
        first = stamps[0]
        for (_, m, d), row in zip(self.messages["/hapticd/joint_states"], self.exported):
            self.assertEqual(m.log_time - first, round(row["t_s"] * 1e9))
            self.assertEqual(d.header.stamp.sec * 10**9 + d.header.stamp.nanosec, m.log_time)
        self.assertGreater(first, 1.6e18)  # since the epoch: the manifest's start time

    def test_joint_states_and_wrenches_are_the_recorded_values(self):
        for (_, _, d), row in zip(self.messages["/hapticd/joint_states"], self.exported):
            self.assertEqual(len(d.name), 20)
            self.assertIn("thumb_metacarpal_abduction", d.name)  # full names, none cut
            self.assertEqual(list(d.position), [row[n] for n in d.name])
            self.assertEqual(d.header.frame_id, "world")
        forces = 0
        for f in FINGERS[:3]:
            for (_, _, d), row in zip(self.messages[f"/hapticd/{f}/wrench"], self.exported):
                got = (d.wrench.force.x, d.wrench.force.y, d.wrench.force.z)
                self.assertEqual(got, tuple(row[f"f_W_{f}_{a}_N"] for a in "xyz"))
                forces += any(abs(v) > 0 for v in got)
        self.assertGreater(forces, 10)  # the demo presses: the comparison saw real forces

    def test_ticks_channel_holds_every_column(self):
        for (_, m, _), row in zip(self.messages["/hapticd/ticks"], self.exported):
            tick = json.loads(m.data)
            self.assertEqual(set(tick), set(row))
            for k, v in row.items():
                if math.isnan(v):
                    self.assertIsNone(tick[k], k)
                else:
                    self.assertEqual(tick[k], v, k)

    def test_tf_forms_chains_from_world_that_rebuild_the_recorded_hand(self):
        checked = 0
        first_q = None
        for (_, _, d), row in zip(self.messages["/tf"], self.exported):
            pose = {}
            parent = {}
            for t in d.transforms:
                parent[t.child_frame_id] = t.header.frame_id
                pose[t.child_frame_id] = ((t.transform.translation.x, t.transform.translation.y,
                                           t.transform.translation.z),
                                          (t.transform.rotation.w, t.transform.rotation.x, t.transform.rotation.y,
                                           t.transform.rotation.z))
            self.assertEqual(len(pose), 26)
            self.assertEqual([c for c, p in parent.items() if p == "world"], ["right_palm"])

            def in_frame(frame, root):  # pose of frame relative to root, along its chain
                chain = []
                while frame != root:
                    self.assertIn(frame, parent, f"{frame} does not chain to {root}")
                    chain.append(frame)
                    frame = parent[frame]
                x = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
                for c in reversed(chain):
                    x = compose(x, pose[c])
                return x

            # the OpenXR palm joint sits at the palm centre (resolved.json hand.geometry), fixed in the palm
            # frame P: take it into P with the recorded palm pose, then every fingertip's chain with it
            p_WP = tuple(row[f"p_W_palm_{a}_m"] for a in "xyz")
            q_WP = tuple(row[f"q_WP_{c}"] for c in "wxyz")
            q_PW = (q_WP[0], -q_WP[1], -q_WP[2], -q_WP[3])
            p, q = pose["right_palm"]
            X_P_xrpalm = (qrot(q_PW, tuple(p[k] - p_WP[k] for k in range(3))), qmul(q_PW, q))
            for k in range(3):
                self.assertAlmostEqual(X_P_xrpalm[0][k], self.palm_centre_P[k], delta=1e-12)
            if first_q is None:
                first_q = X_P_xrpalm[1]
            self.assertAlmostEqual(abs(sum(u * v for u, v in zip(X_P_xrpalm[1], first_q))), 1.0, delta=1e-12)
            for f in FINGERS:
                p_tip, _ = compose(X_P_xrpalm, in_frame(f"right_{f}_tip", "right_palm"))
                for k, a in enumerate("xyz"):
                    self.assertAlmostEqual(p_tip[k], row[f"p_P_tip_{f}_{a}_m"], delta=1e-9, msg=f)
            checked += 1
        self.assertEqual(checked, len(self.exported))

    def test_a_directory_without_a_recording_is_refused_with_its_path(self):
        r = subprocess.run([HAPTICD, "export", self.tmp.name, "--mcap", os.path.join(self.tmp.name, "x.mcap")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn(os.path.join(self.tmp.name, "ticks.bin"), r.stderr + r.stdout)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
