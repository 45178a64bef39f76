#!/usr/bin/env python3
"""Writes a large hostile scene file, for measuring `hapticd check` memory against the file's size.

  make_big_scene.py OUT.yaml --kind entities   # ~50 MB: 500k valid entities (over the entity limit)
  make_big_scene.py OUT.yaml --kind errors     # ~50 MB: 500k entities, each with 4 errors (2M errors)
  make_big_scene.py OUT.yaml --kind keys       # ~50 MB: one map with ~2.5M unknown keys (over the node limit)
  /usr/bin/time -v build/hapticd check OUT.yaml   # "Maximum resident set size"
"""
import argparse


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--kind", choices=["entities", "errors", "keys"], default="entities")
    ap.add_argument("--mb", type=float, default=50.0, help="approximate size in MB (default 50)")
    a = ap.parse_args()
    target = int(a.mb * 1e6)
    size = 0
    with open(a.out, "w") as f:
        def put(s):
            nonlocal size
            f.write(s)
            size += len(s)

        put("format: hapticd-scene/1\n")
        if a.kind == "keys":
            put("loop:\n")
            i = 0
            while size < target:
                put(f"  unknown_key_{i}: {i}\n")
                i += 1
            return
        put("entities:\n")
        i = 0
        while size < target:
            if a.kind == "entities":
                put(f"  - {{name: e{i}, transform: {{position: [{i % 100 * 0.01}, 0, 0.5]}}, "
                    f"collider: {{type: sphere, radius: 0.01}}}}\n")
            else:  # four errors each: unknown key, bad radius, bad type, negative mass
                put(f"  - {{name: e{i}, colider: 1, collider: {{type: sphere, radius: big}}, "
                    f"rigid_body: {{type: dynamik, mass: -1}}}}\n")
            i += 1


if __name__ == "__main__":
    main()
