#!/usr/bin/env python3
"""Writes scenes/meshes/blob.obj: a bumpy icosphere (5120 triangles, radius ~5 cm, metres).

A closed, outward-wound, non-convex triangle mesh for the demo scene and the contact benchmark
(which wants >= 5000 triangles). Deterministic: re-running gives the same file.
    python3 cmake/make-blob-mesh.py [OUT.obj] [SUBDIVISIONS]
"""
import math
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "scenes/meshes/blob.obj"
levels = int(sys.argv[2]) if len(sys.argv) > 2 else 4

t = (1.0 + math.sqrt(5.0)) / 2.0
verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
verts = [tuple(c / math.sqrt(sum(x * x for x in v)) for c in v) for v in verts]
faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
         (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]

for _ in range(levels):
    cache = {}

    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in cache:
            m = [(verts[a][i] + verts[b][i]) / 2 for i in range(3)]
            n = math.sqrt(sum(x * x for x in m))
            verts.append(tuple(x / n for x in m))
            cache[key] = len(verts) - 1
        return cache[key]

    new = []
    for a, b, c in faces:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    faces = new

radius_m = 0.05
with open(out, "w") as f:
    f.write(f"# bumpy icosphere, {len(faces)} triangles, metres; made by cmake/make-blob-mesh.py\n")
    for x, y, z in verts:
        # radial bumps: smooth, star-shaped, so the surface stays closed and outward-wound
        r = radius_m * (1.0 + 0.12 * math.sin(3 * x + 1) * math.cos(4 * y) + 0.08 * math.sin(5 * z))
        f.write(f"v {x * r:.6f} {y * r:.6f} {z * r:.6f}\n")
    for a, b, c in faces:
        f.write(f"f {a + 1} {b + 1} {c + 1}\n")
print(f"{out}: {len(verts)} vertices, {len(faces)} triangles")
