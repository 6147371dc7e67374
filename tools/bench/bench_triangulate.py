#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""bench_triangulate.py: triangulation in points per second (make bench).

  tools/bench/bench_triangulate.py BUILD

Rigs of 2, 4 and 8 cameras around a 1 m volume, 10^5 points with 0.3 px
noise, all cameras seeing every point. dltcal_triangulate_batch, linear and
refined (BUILD/bench-triangulate), against OpenCV's cv2.triangulatePoints
(2 cameras, linear only: what OpenCV has), a per-point numpy.linalg.lstsq
of the 2n x 3 system (the DLTdv and Argus method) and, refined, a per-point
scipy.optimize.least_squares of the reprojection error from numpy's
linear point: at its defaults (method 'trf', a finite-difference
Jacobian, tolerances 1e-8) and matched to dltcal (method 'lm', the
analytic Jacobian, xtol 1e-9: dltcal's last step is below 1e-9 of the
rig's size). cv2 and numpy have no stopping criterion: their defaults are
their matched. Every time is CPU time of its process (the machine is
shared: waiting is not work), inputs built before the clock starts, the
least of rounds that alternate dltcal and the peers (bench-triangulate
itself takes the least of 5 calls). Prints points per CPU second, the
ratios, the targets as met or NOT met (issue 26: 2 cameras linear >= 20
and refined >= 10 million points/s, 4 cameras >= 8 and 4; refined with 2
cameras >= 3x cv2.triangulatePoints and >= 50x numpy), and the largest
distance between dltcal's points and the others'.
"""
import os
import subprocess
import sys
import tempfile
import time

import cv2
import numpy as np
from scipy.optimize import least_squares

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


def scipy_refine(Ps, q, X0, matched):
    """scipy.optimize.least_squares per point from X0 (numpy's linear
    points): defaults, or matched (see the module's comment)."""
    out = np.empty_like(X0)
    M = np.array(Ps)

    def res(X, qi):
        h = M[:, :, :3] @ X + M[:, :, 3]
        return (h[:, :2] / h[:, 2:] - qi).ravel()

    def jac(X, qi):
        h = M[:, :, :3] @ X + M[:, :, 3]
        u = h[:, :2] / h[:, 2:]
        J = (M[:, :2, :3] - u[:, :, None] * M[:, 2:3, :3]) / h[:, 2:, None]
        return J.reshape(-1, 3)
    for i, qi in enumerate(q):
        if matched:
            out[i] = least_squares(res, X0[i], jac=jac, method="lm", xtol=1e-9,
                                   args=(qi,)).x
        else:
            out[i] = least_squares(res, X0[i], args=(qi,)).x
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
    lo, hi = 1e300, 0
    for _ in range(3 if nc <= 4 else 1):  # rounds: dltcal, then OpenCV
        r = subprocess.run([os.path.join(BUILD, "bench-triangulate"), path],
                           capture_output=True, text=True, check=True)
        t = dict(l.split() for l in r.stdout.splitlines())
        res["linear"] = max(res["linear"], n / float(t["linear"]))
        res["refined"] = max(res["refined"], n / float(t["refined"]))
        lo, hi = min(lo, float(t["refined"])), max(hi, float(t["refined"]))
        if nc == 2:
            tc, h = best(lambda: cv2.triangulatePoints(Ps[0], Ps[1], a, b))
            res["opencv"] = max(res["opencv"], n / tc)
    res["spread"] = hi / lo
    ours = np.fromfile(path + ".out").reshape(n, 3)
    m = 5000  # numpy's per-point loop is slow: time a part, scale the rate
    tn, xn = best(lambda: numpy_lstsq(Ps, q[:m]), reps=1)
    res["numpy"] = m / tn
    res["numpy_diff"] = np.max(np.linalg.norm(xn - ours[:m], axis=1))
    k = 300 if nc <= 4 else 100  # scipy's, slower still
    for tag, matched in (("scipy_def", False), ("scipy", True)):
        ts, xs = best(lambda: scipy_refine(Ps, q[:k], xn[:k], matched), reps=1)
        res[tag] = k / ts
        res[tag + "_diff"] = np.max(np.linalg.norm(xs - ours[:k], axis=1))
    if nc == 2:
        xc = (h[:3] / h[3]).T
        res["opencv_diff"] = np.max(np.linalg.norm(xc - ours, axis=1))
    else:
        del res["opencv"]
    return res


def main():
    rng = np.random.default_rng(1)
    n = 100000
    print("triangulation, %d points, 0.3 px noise (points per CPU second, best of alternating "
          "runs):" % n)
    print("%-6s %14s %14s %14s %14s %14s %14s %7s" % (
        "cams", "dltcal linear", "dltcal refined", "cv2 (linear)", "numpy lstsq",
        "scipy def", "scipy matched", "spread"))
    with tempfile.TemporaryDirectory() as tmp:
        results = {nc: run(nc, n, rng, tmp) for nc in (2, 4, 8)}
    for nc, r in results.items():
        print("%-6d %14.3g %14.3g %14s %14.3g %14.3g %14.3g %7.2f" % (
            nc, r["linear"], r["refined"],
            "%.3g" % r["opencv"] if "opencv" in r else "-", r["numpy"], r["scipy_def"],
            r["scipy"], r["spread"]))
    r2, r4 = results[2], results[4]
    print("refined, 2 cameras: %.1fx scipy.optimize.least_squares at its defaults, %.1fx "
          "matched" % (r2["refined"] / r2["scipy_def"], r2["refined"] / r2["scipy"]))
    for text, value, target in (
            ("linear, 2 cameras, million points/s", r2["linear"] / 1e6, 20),
            ("refined, 2 cameras, million points/s", r2["refined"] / 1e6, 10),
            ("linear, 4 cameras, million points/s", r4["linear"] / 1e6, 8),
            ("refined, 4 cameras, million points/s", r4["refined"] / 1e6, 4),
            ("refined, 2 cameras, x cv2.triangulatePoints", r2["refined"] / r2["opencv"], 3),
            ("refined, 2 cameras, x numpy lstsq", r2["refined"] / r2["numpy"], 50)):
        print("target: %s >= %g, measured %.1f: %s" % (text, target, value,
                                                        "met" if value >= target else "NOT met"))
    print("largest distance to dltcal's refined points: cv2 %.2g, numpy %.2g (linear methods, "
          "0.3 px noise); scipy %.2g at its defaults, %.2g matched (the same minimum)" %
          (r2["opencv_diff"], max(r["numpy_diff"] for r in results.values()),
           max(r["scipy_def_diff"] for r in results.values()),
           max(r["scipy_diff"] for r in results.values())))


main()
