#!/usr/bin/env python3
"""`hapticd_client.py view --save FILE.rrd` against the real server, read back with rerun's own reader.

Run by ctest:  python rerun_view_test.py HAPTICD_EXE SOURCE_DIR
Starts `hapticd run scenes/demo.yaml --realtime --dds` on a DDS domain of its own (loopback), draws it
headless into a .rrd for a few seconds, and reads the file back with rerun.chunk.RrdReader: every
entity the client documents is there, with the shapes and values the server sent.
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest
from collections import defaultdict

from rerun.chunk import RrdReader

HAPTICD = sys.argv[1] if len(sys.argv) > 1 else "build/hapticd"
SOURCE = sys.argv[2] if len(sys.argv) > 2 else "."
CLIENT = os.path.join(SOURCE, "engine", "publish", "python", "hapticd_client.py")
SCENE = os.path.join(SOURCE, "scenes", "demo.yaml")
os.environ["CYCLONEDDS_URI"] = '<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>'
DOMAIN = 150 + os.getpid() % 50


def column(chunk, name):
    rb = chunk.to_record_batch()
    return rb.column(name).to_pylist() if name in rb.schema.names else []


class RerunView(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.rrd = os.path.join(cls.tmp.name, "view.rrd")
        server = subprocess.Popen([HAPTICD, "run", SCENE, "--realtime", "--duration", "5", "--dds", "--dds-domain",
                                   str(DOMAIN)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            time.sleep(0.5)
            view = subprocess.run([sys.executable, CLIENT, "--domain", str(DOMAIN), "view", "--seconds", "3.5",
                                   "--save", cls.rrd], capture_output=True, text=True, timeout=120)
        finally:
            server.communicate(timeout=60)
        if view.returncode != 0:
            raise AssertionError(f"view exited {view.returncode}:\n{view.stdout}\n{view.stderr}")
        cls.counts = json.loads(view.stdout.strip().splitlines()[-1])
        cls.chunks = defaultdict(list)
        for c in RrdReader(cls.rrd).stream():
            cls.chunks[c.entity_path].append(c)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def rows(self, entity, name):
        out = []
        for c in self.chunks.get(entity, []):
            out += column(c, name)
        return out

    def test_the_hand_is_drawn_as_26_joints_and_25_bones_that_meet_them(self):
        joints = self.rows("/hands/right/joints", "Points3D:positions")
        bones = self.rows("/hands/right/bones", "LineStrips3D:strips")
        self.assertGreater(len(joints), 50)  # ~60 Hz of scene time for ~3 s
        self.assertEqual(len(joints), self.counts["logged"])
        self.assertEqual(len(bones), len(joints))
        for pts, strips in zip(joints, bones):
            self.assertEqual(len(pts), 26)
            self.assertEqual(len(strips), 25)
            ends = {tuple(round(v, 9) for v in s[1]) for s in strips}
            self.assertEqual(ends, {tuple(round(v, 9) for v in p) for p in pts[1:]})  # every joint but the palm
            palm = pts[0]
            for p in pts:
                self.assertLess(sum((a - b) ** 2 for a, b in zip(p, palm)) ** 0.5, 0.25)  # a hand, not noise

    def test_fingertips_forces_and_servo_pulses_are_drawn(self):
        tracked = self.rows("/hands/right/tips/tracked", "Points3D:positions")
        proxy = self.rows("/hands/right/tips/proxy", "Points3D:positions")
        arrows = self.rows("/hands/right/forces", "Arrows3D:vectors")
        origins = self.rows("/hands/right/forces", "Arrows3D:origins")
        self.assertEqual(len(tracked), len(proxy))
        self.assertTrue(all(len(t) == 5 for t in tracked))
        self.assertEqual(origins, proxy)  # arrows start at the proxies
        longest = max(sum(v * v for v in a) ** 0.5 for row in arrows for a in row)
        self.assertGreater(longest, 0.002)  # the demo presses: > 0.1 N at 0.02 m/N
        servo = [k for k in self.chunks if re.fullmatch(r"/hands/right/devices/device\d/servo[012]_us", k)]
        self.assertGreaterEqual(len(servo), 3)
        for k in servo:
            pulses = [v[0] for v in self.rows(k, "Scalars:scalars")]
            self.assertTrue(pulses)
            self.assertTrue(all(500 <= p <= 2500 for p in pulses), k)

    def test_every_scene_object_is_drawn_with_its_pose(self):
        with open(SCENE) as f:
            names = set(re.findall(r"^  - name: (\w+)", f.read(), flags=re.M))
        self.assertEqual(set(self.counts["objects"]), names)
        for n in names:
            translation = self.rows(f"/objects/{n}", "Transform3D:translation")
            self.assertTrue(translation, n)
            self.assertTrue(self.rows(f"/objects/{n}", "Transform3D:quaternion"), n)

    def test_contact_events_are_logged_as_they_happen(self):
        texts = [t[0] for t in self.rows("/events", "TextLog:text")]
        self.assertEqual(len(texts), self.counts["contact_events"])
        self.assertGreater(len(texts), 0)
        for t in texts:
            self.assertRegex(t, r"^right ((thumb|index|middle|ring|little) contact (began|ended)|grasp (began|ended)): "
                                r"(floor|table|ball|can|blob|crate|pointer)\b")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
