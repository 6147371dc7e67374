#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""bench_triangulate.py: triangulation in points per second (make bench).

  tools/bench/bench_triangulate.py BUILD

Rigs of 2, 4 and 8 cameras around a 1 m volume, 10^5 points with 0.3 px
noise, all cameras seeing every point. dltcal_triangulate_batch, linear and
refined (BUILD/bench-triangulate), against OpenCV's cv2.triangulatePoints
(2 cameras, linear only: what OpenCV has) and a per-point
numpy.linalg.lstsq of the 2n x 3 system (the DLTdv and Argus method), in one
run on the same data. Every time is CPU time of its process (the machine
is shared: waiting for a core is not work), the best of several runs taken
in rounds that alternate dltcal and OpenCV. Prints points per CPU second,
the ratios, the targets (refined with 2 cameras >= 3x
cv2.triangulatePoints, >= 50x numpy) as met or NOT met, and the largest
distance between dltcal's points and the others'.
"""
import os
import subprocess
import sys
import tempfile
import time

import cv2
import numpy as np

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"


def rig(rng, n):
    Ps = []
    for _ in range(n):
        C = rng.uniform([-3, -3, 1], [3, 3, 3])
        z = -C / np.linalg.norm(C)
        x = np.cross([0.3, 0.1, 1.0], z)
        x /= np.linalg.norm(x)
        R = np.array([x, np.cross(z, x), z])
        f = rng.uniform(900, 1500)
        K = np.array([[f, 0, 640], [0, f, 512], [0, 0, 1]])
        Ps.append(K @ np.hstack([R, (-R @ C)[:, None]]))
    return Ps


def pixels(Ps, X, rng):
    h = np.stack([X @ P[:, :3].T + P[:, 3] for P in Ps], axis=1)  # np x nc x 3
    return h[..., :2] / h[..., 2:] + rng.normal(0, 0.3, h[..., :2].shape)


def best(f, reps=3):
    t = 1e300
    for _ in range(reps):
        t0 = time.process_time()
        out = f()
        t = min(t, time.process_time() - t0)
    return t, out


def numpy_lstsq(Ps, q):
    """The DLTdv/Argus linear method, every camera's two rows (2k, 2k + 1)."""
    out = np.empty((len(q), 3))
    for i, qi in enumerate(q):
        A = np.empty((2 * len(Ps), 3))
        b = np.empty(2 * len(Ps))
        for k, P in enumerate(Ps):
            L = P / P[2, 3]
            A[2 * k] = qi[k, 0] * L[2, :3] - L[0, :3]
            A[2 * k + 1] = qi[k, 1] * L[2, :3] - L[1, :3]
            b[2 * k] = L[0, 3] - qi[k, 0]
            b[2 * k + 1] = L[1, 3] - qi[k, 1]
        out[i] = np.linalg.lstsq(A, b, rcond=None)[0]
    return out


def run(nc, n, rng, tmp):
    Ps = rig(rng, nc)
    X = rng.uniform(-0.5, 0.5, (n, 3))
    q = pixels(Ps, X, rng)
    path = os.path.join(tmp, "rig%d" % nc)
    with open(path, "wb") as f:
        np.array([nc, n], float).tofile(f)
        np.array(Ps).tofile(f)
        q.astype(float).tofile(f)
    res = {"linear": 0, "refined": 0, "opencv": 0}
    a, b = np.ascontiguousarray(q[:, 0].T), np.ascontiguousarray(q[:, 1].T)
    for _ in range(3 if nc == 2 else 1):  # rounds: dltcal, then OpenCV
        r = subprocess.run([os.path.join(BUILD, "bench-triangulate"), path],
                           capture_output=True, text=True, check=True)
        t = dict(l.split() for l in r.stdout.splitlines())
        res["linear"] = max(res["linear"], n / float(t["linear"]))
        res["refined"] = max(res["refined"], n / float(t["refined"]))
        if nc == 2:
            tc, h = best(lambda: cv2.triangulatePoints(Ps[0], Ps[1], a, b))
            res["opencv"] = max(res["opencv"], n / tc)
    ours = np.fromfile(path + ".out").reshape(n, 3)
    m = 5000  # numpy's per-point loop is slow: time a part, scale the rate
    tn, xn = best(lambda: numpy_lstsq(Ps, q[:m]), reps=1)
    res["numpy"] = m / tn
    res["numpy_diff"] = np.max(np.linalg.norm(xn - ours[:m], axis=1))
    if nc == 2:
        xc = (h[:3] / h[3]).T
        res["opencv_diff"] = np.max(np.linalg.norm(xc - ours, axis=1))
    else:
        del res["opencv"]
    return res


def main():
    rng = np.random.default_rng(1)
    n = 100000
    print("triangulation, %d points, 0.3 px noise (points per CPU second, best of runs):" % n)
    print("%-6s %14s %14s %14s %14s" % ("cams", "dltcal linear", "dltcal refined",
                                         "cv2 (linear)", "numpy lstsq"))
    with tempfile.TemporaryDirectory() as tmp:
        results = {nc: run(nc, n, rng, tmp) for nc in (2, 4, 8)}
    for nc, r in results.items():
        print("%-6d %14.3g %14.3g %14s %14.3g" % (
            nc, r["linear"], r["refined"],
            "%.3g" % r["opencv"] if "opencv" in r else "-", r["numpy"]))
    r2 = results[2]
    for name, ratio, target in (("cv2.triangulatePoints", r2["refined"] / r2["opencv"], 3),
                                ("numpy lstsq", r2["refined"] / r2["numpy"], 50)):
        print("target: refined, 2 cameras, >= %gx %s: %.1fx %s" %
              (target, name, ratio, "met" if ratio >= target else "NOT met"))
    print("largest distance to dltcal's refined points: cv2 %.2g, numpy %.2g (linear "
          "methods, 0.3 px noise)" % (r2["opencv_diff"],
                                      max(r["numpy_diff"] for r in results.values())))


main()
