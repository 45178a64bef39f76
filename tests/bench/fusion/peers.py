#!/usr/bin/env python3
"""Runs the peer filters (VQF from PyPI `vqf`, x-io Fusion from PyPI `imufusion`) on every BROAD trial CSV
and prints one JSON line per trial and filter: {"trial", "filter", "total", "heading", "inclination"} (deg).

Settings are the ones stated in data/broad/README.md: VQF default parameters, online 9D via updateBatch;
Fusion gain 0.5, ENU, gyroscope range 2000 deg/s, acceleration and magnetic rejection 10 deg, rejection
timeout 5 s. The metric is BROAD's: d = q * r^-1, total = 2 acos|w|, heading = 2 atan|z/w|,
inclination = 2 acos sqrt(w^2 + z^2), RMSE over movement samples that have a reference.
Usage: peers.py DATA_DIR [--vqf-param key=value ...]
"""
import glob
import gzip
import json
import os
import sys

import numpy as np


def load(path):
    with gzip.open(path, "rt") as f:
        header = f.readline().strip().split(",")
        data = np.genfromtxt(f, delimiter=",", missing_values="", filling_values=np.nan)
    col = {name: i for i, name in enumerate(header)}
    g = lambda *names: np.ascontiguousarray(data[:, [col[n] for n in names]])
    return (data[:, col["t"]], g("gyr_x", "gyr_y", "gyr_z"), g("acc_x", "acc_y", "acc_z"),
            g("mag_x", "mag_y", "mag_z"), g("ref_qw", "ref_qx", "ref_qy", "ref_qz"), data[:, col["movement"]] > 0.5)


def qmul(a, b):
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=1)


def metric(q, ref, movement):
    rinv = ref * np.array([1, -1, -1, -1])
    d = qmul(q, rinv)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    w, z = d[:, 0], d[:, 3]
    total = 2 * np.arccos(np.clip(np.abs(w), 0, 1))
    heading = 2 * np.arctan(np.abs(z / w))
    incl = 2 * np.arccos(np.clip(np.sqrt(w ** 2 + z ** 2), 0, 1))
    m = movement & np.all(np.isfinite(ref), axis=1)
    rmse = lambda e: float(np.rad2deg(np.sqrt(np.mean(e[m] ** 2))))
    return rmse(total), rmse(heading), rmse(incl)


def run_vqf(t, gyr, acc, mag, params):
    from vqf import VQF
    ts = float(np.median(np.diff(t)))
    out = VQF(ts, **params).updateBatch(gyr, acc, mag)
    return out["quat9D"]


def run_fusion(t, gyr, acc, mag):
    import imufusion
    ts = float(np.median(np.diff(t)))
    ahrs = imufusion.Ahrs()
    # set every field explicitly: imufusion 1.3.3 ignores the `convention` keyword of the constructor
    settings = imufusion.AhrsSettings()
    settings.sample_rate = 1.0 / ts
    settings.convention = imufusion.CONVENTION_ENU
    settings.gain = 0.5
    settings.gyroscope_range = 2000.0
    settings.acceleration_rejection = 10.0
    settings.magnetic_rejection = 10.0
    settings.rejection_timeout = 5.0
    if settings.convention != imufusion.CONVENTION_ENU:
        sys.exit("imufusion: could not set the ENU convention")
    ahrs.set_settings(settings)
    g_dps = np.rad2deg(gyr)
    a_g = acc / 9.81
    q = np.empty((len(t), 4))
    for i in range(len(t)):
        ahrs.update(g_dps[i], a_g[i], mag[i])
        q[i] = ahrs.get_quaternion()
    return q


def main():
    data_dir = sys.argv[1]
    params = {}
    args = sys.argv[2:]
    while args:
        if args[0] == "--vqf-param":
            k, v = args[1].split("=")
            params[k] = float(v)
            args = args[2:]
        else:
            sys.exit("unknown argument " + args[0])
    only = os.environ.get("PEERS_ONLY", "vqf,fusion").split(",")
    for path in sorted(glob.glob(os.path.join(data_dir, "*.csv.gz"))):
        trial = os.path.basename(path)[:-len(".csv.gz")]
        t, gyr, acc, mag, ref, mov = load(path)
        if "vqf" in only:
            tot, hd, inc = metric(run_vqf(t, gyr, acc, mag, params), ref, mov)
            print(json.dumps({"trial": trial, "filter": "vqf", "total": tot, "heading": hd, "inclination": inc}), flush=True)
        if "fusion" in only:
            tot, hd, inc = metric(run_fusion(t, gyr, acc, mag), ref, mov)
            print(json.dumps({"trial": trial, "filter": "fusion", "total": tot, "heading": hd, "inclination": inc}), flush=True)


if __name__ == "__main__":
    main()
