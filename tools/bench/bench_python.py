#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""bench_python.py BUILD: the Python module against the C beneath it and
against mrcal from Python (make bench). It measures; it asserts nothing
(tests/python checks results, never times).

1. Per-call overhead: each function called once on a small input, against
   the same C work per slice when the module broadcasts it over 500
   slices (the call's fixed cost amortized away; small enough that
   estimate leaves its report for later, as the single call does), so that
   the difference is what the binding adds (converting and checking the
   arguments, making the outputs and the objects). dltcal.calibrate cannot
   broadcast: its C side is dltcal_calibrate without a report (the call the
   module makes) through ctypes, less a ctypes call of as many arguments
   that returns at once (dltcal_quote refusing a NULL string). Target: at
   most 5 us each.
2. Triangulation, 10^5 points, 2 and 4 cameras, 0.3 px noise: dltcal.triangulate
   (the report of statuses alone, and full=True) against
   dltcal_triangulate_batch without results (build/bench-triangulate, the
   same data), each round the best of 5 calls on either side (the C's
   best of 5 had been set against the mean of 3 Python calls). Target:
   the default call within 1.2x of the C batch's rate.
3. Pinhole calibration at n = 6 from Python: dltcal.calibrate (the DLT and
   its refinement; the report, computed when first read, read too in a
   second line) against mrcal.optimize started from dltcal's DLT, mrcal's
   inputs built outside the timed region: one fresh copy per call, since
   mrcal.optimize changes its intrinsics and extrinsics in place (timing
   calls on the same arrays times a converged optimization: 38 us here,
   against 100 from the DLT). The same answer is checked. Target: dltcal
   no slower than mrcal.
4. The GIL: 128 calls of dltcal.calibrate_lens on one thread, then 32 on
   each of 4 threads. Target (2 cores or more): the threads in at most
   0.85 of the serial time.

Every time is CPU time (time.process_time: the machine is shared, and
waiting for a core is not work), the best of several rounds that alternate
the two sides, with the median beside it; the load average is stamped."""
import os
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

ROUNDS = 3 if os.environ.get("DLTCAL_BENCH_QUICK") == "1" else 7


def look_at(C, target=np.zeros(3)):
    z = (target - C) / np.linalg.norm(target - C)
    x = np.cross([0.1, 1.0, 0.05], z)
    x /= np.linalg.norm(x)
    R = np.stack([x, np.cross(z, x), z])
    return R, -R @ C


def per_call(f, reps):
    t0 = time.process_time()
    for _ in range(reps):
        f()
    return (time.process_time() - t0) / reps


def best_call(f, reps):
    """The least CPU time of reps calls of f (bench-triangulate's statistic:
    the best of its 5 calls)."""
    best = 1e300
    for _ in range(reps):
        t0 = time.process_time()
        f()
        best = min(best, time.process_time() - t0)
    return best


def alternate(*fns, rounds=ROUNDS):
    """Each fn (returning seconds) run once per round, in turn; (best,
    median) of each."""
    got = [[] for _ in fns]
    for _ in range(rounds):
        for g, f in zip(got, fns):
            g.append(f())
    return [(min(g), float(np.median(g))) for g in got]


def met(ok):
    return "met" if ok else "NOT met"


# --- 1. per-call overhead --------------------------------------------------

def overhead(dltcal, build, rng):
    B, reps = 500, 2000
    X = rng.uniform(-1, 1, (6, 3)) + [0, 0, 4]
    cam0 = dltcal.Camera(intrinsics=[1400, 1390, 960, 540])
    q = cam0.project(X) + rng.normal(0, 0.5, (6, 2))
    Xs, qs = np.broadcast_to(X, (B, 6, 3)).copy(), np.broadcast_to(q, (B, 6, 2)).copy()
    P, _ = dltcal.estimate(X, q)
    Ps = np.broadcast_to(P, (B, 3, 4)).copy()
    K, R, t = dltcal.decompose(P)
    Ks, Rs, ts = (np.broadcast_to(a, (B,) + a.shape).copy() for a in (K, R, t))
    cam = dltcal.calibrate(X, q)
    cams = [cam, cam.replace(t=cam.t + [0.4, 0, 0])]
    X1 = X[:1]
    XB = np.broadcast_to(X1, (B, 3)).copy()
    q1 = np.stack([c.project(X1) for c in cams], axis=1)
    qB = np.broadcast_to(q1, (B, 2, 2)).copy()
    rows = [("estimate, n = 6", lambda: dltcal.estimate(X, q), lambda: dltcal.estimate(Xs, qs)),
            ("decompose", lambda: dltcal.decompose(P), lambda: dltcal.decompose(Ps)),
            ("compose", lambda: dltcal.compose(K, R, t), lambda: dltcal.compose(Ks, Rs, ts)),
            ("project, 1 point", lambda: cam.project(X1), lambda: cam.project(XB)),
            ("triangulate, 1 point", lambda: dltcal.triangulate(cams, q1),
             lambda: dltcal.triangulate(cams, qB))]
    print("per-call overhead (us, CPU time): one call, the C per slice of %d "
          "broadcast, their difference (best of %d rounds; median in ())" % (B, ROUNDS))
    worst = 0.0
    for name, one, many in rows:
        (a, am), (b, bm) = alternate(lambda: per_call(one, reps),
                                     lambda: per_call(many, 10) / B)
        worst = max(worst, a - b)
        print("  %-22s %7.2f (%6.2f)  %7.3f (%6.3f)  %6.2f" % (name, 1e6 * a, 1e6 * am,
                                                              1e6 * b, 1e6 * bm, 1e6 * (a - b)))
    c_call, c_empty = calibrate_c(build, X, q, reps)
    (a, am), (c, cm), (e, em) = alternate(lambda: per_call(lambda: dltcal.calibrate(X, q), reps),
                                          c_call, c_empty)
    worst = max(worst, a - (c - e))
    print("  %-22s %7.2f (%6.2f)  %7.3f (%6.3f)  %6.2f   (the C through ctypes, %.2f us "
          "for ctypes itself)" % ("calibrate, n = 6", 1e6 * a, 1e6 * am, 1e6 * (c - e),
                                  1e6 * (cm - em), 1e6 * (a - (c - e)), 1e6 * e))
    print("  target: the per-call overhead at most 5 us: %.2f us: %s" % (1e6 * worst,
                                                                     met(worst <= 5e-6)))


def calibrate_c(build, X, q, reps):
    """Timers of dltcal_calibrate at n = 6 without a report through ctypes,
    and of a ctypes call of six arguments that returns at once."""
    import ctypes
    lib = ctypes.CDLL(os.path.join(build, "libdltcal.so"))
    wf = ctypes.CDLL(os.path.join(build, "libdltcal_workflow.so"))
    X, q = np.ascontiguousarray(X), np.ascontiguousarray(q)
    cam = np.zeros(17)
    args = [ctypes.c_size_t(len(X))] + [ctypes.c_void_p(a.ctypes.data) for a in (X, q)] + \
        [None, ctypes.c_void_p(cam.ctypes.data), None]
    empty = [ctypes.c_int(0), None, ctypes.c_size_t(0), None, ctypes.c_size_t(0), None]
    assert lib.dltcal_calibrate(*args) == 0 and wf.dltcal_quote(*empty) != 0
    return (lambda: per_call(lambda: lib.dltcal_calibrate(*args), reps),
            lambda: per_call(lambda: wf.dltcal_quote(*empty), reps))


# --- 2. triangulation ----------------------------------------------------------

def rig(rng, nc):
    Ps = []
    for _ in range(nc):
        C = rng.uniform([-3, -3, 1], [3, 3, 3])
        R, t = look_at(C)
        f = rng.uniform(900, 1500)
        K = np.array([[f, 0, 640], [0, f, 512], [0, 0, 1]])
        Ps.append(K @ np.hstack([R, t[:, None]]))
    return Ps


def triangulation(dltcal, build, rng):
    exe = os.path.join(build, "bench-triangulate")
    if not os.access(exe, os.X_OK):
        print("triangulation: %s not built (make %s): skipped" % (exe, exe))
        return
    n = 100000
    print("triangulation, %d points, 0.3 px noise (points per CPU second; best of %d rounds, "
          "median in ()):" % (n, ROUNDS))
    print("  %-5s %22s %22s %22s %7s" % ("cams", "C batch, no results", "dltcal.triangulate",
                                         "full=True", "ratio"))
    with tempfile.TemporaryDirectory() as tmp:
        for nc in (2, 4):
            Ps = rig(rng, nc)
            X = rng.uniform(-0.5, 0.5, (n, 3))
            h = np.stack([X @ P[:, :3].T + P[:, 3] for P in Ps], axis=1)
            q = h[..., :2] / h[..., 2:] + rng.normal(0, 0.3, (n, nc, 2))
            path = os.path.join(tmp, "rig%d" % nc)
            with open(path, "wb") as f:
                np.array([nc, n], float).tofile(f)
                np.array(Ps).tofile(f)
                q.astype(float).tofile(f)

            def c_batch():
                out = subprocess.run([exe, path], capture_output=True, text=True,
                                     check=True).stdout
                return float(dict(l.split() for l in out.splitlines())["refined"])
            (c, cm), (p, pm), (fu, fm) = alternate(
                c_batch, lambda: best_call(lambda: dltcal.triangulate(Ps, q), 5),
                lambda: best_call(lambda: dltcal.triangulate(Ps, q, full=True), 5))
            Xp, rep = dltcal.triangulate(Ps, q)
            ours = np.fromfile(path + ".out").reshape(n, 3)
            same = "same points" if Xp.tobytes() == ours.tobytes() else \
                "DIFFERENT points (%.2g)" % np.max(np.abs(Xp - ours))
            print("  %-5d %12.3g (%7.3g) %12.3g (%7.3g) %12.3g (%7.3g) %6.2fx  %s"
                  % (nc, n / c, n / cm, n / p, n / pm, n / fu, n / fm, p / c, same))
            if nc == 2:
                ratio2 = p / c
    print("  target: dltcal.triangulate within 1.2x of the C batch's rate (2 cameras): "
          "%.2fx: %s" % (ratio2, met(ratio2 <= 1.2)))


# --- 3. pinhole calibration at n = 6 against mrcal -------------------------------

def pinhole_mrcal(dltcal, rng):
    try:
        import mrcal
    except ImportError:
        print("pinhole calibration against mrcal: no python3-mrcal: skipped")
        return
    n, reps = 6, 2000
    X = rng.uniform(-1, 1, (n, 3)) + [0, 0, 4]
    q = mrcal.project(X, "LENSMODEL_PINHOLE", np.array([1400.0, 1390, 960, 540]))
    q += rng.normal(0, 0.5, (n, 2))
    K, R, t = dltcal.decompose(dltcal.estimate(X, q)[0])
    start = np.array([[K[0, 0], K[1, 1], K[0, 2], K[1, 2]]])
    rt = mrcal.rt_from_Rt(np.vstack([R, t]))
    obs = np.hstack([q, np.ones((n, 1))])
    idx = np.stack([np.arange(n), np.zeros(n), np.zeros(n)], 1).astype(np.int32)
    size = np.array([[1920, 1080]], np.int32)

    def mrcal_round():
        ins = [(start.copy(), rt[None].copy(), X.copy()) for _ in range(reps)]  # untimed
        t0 = time.process_time()
        for a, b, c in ins:
            mrcal.optimize(a, b, None, c, None, None, obs, idx, "LENSMODEL_PINHOLE",
                           imagersizes=size, Npoints_fixed=n, point_min_range=1e-3,
                           point_max_range=1e6, do_optimize_intrinsics_core=True,
                           do_optimize_intrinsics_distortions=False,
                           do_optimize_extrinsics=True, do_optimize_frames=False,
                           do_apply_outlier_rejection=False, do_apply_regularization=False,
                           verbose=False)
        mrcal_round.answer = ins[-1][0][0]
        return (time.process_time() - t0) / reps

    def dltcal_round(read):
        return per_call(lambda: dltcal.calibrate(X, q).report["rms_px"] if read
                        else dltcal.calibrate(X, q), reps)
    (m, mm), (d, dm), (r, rm) = alternate(mrcal_round, lambda: dltcal_round(False),
                                          lambda: dltcal_round(True))
    diff = np.max(np.abs(dltcal.calibrate(X, q).intrinsics - mrcal_round.answer)
                  / mrcal_round.answer)
    print("pinhole calibration at n = 6 from Python (us, CPU time; best of %d rounds, median "
          "in ()):" % ROUNDS)
    print("  mrcal.optimize from dltcal's DLT  %7.2f (%6.2f)" % (1e6 * m, 1e6 * mm))
    print("  dltcal.calibrate (DLT included)   %7.2f (%6.2f)   %.1fx mrcal's speed"
          % (1e6 * d, 1e6 * dm, m / d))
    print("  ... and its report read           %7.2f (%6.2f)   %.1fx" % (1e6 * r, 1e6 * rm,
                                                                       m / r))
    print("  the same answer: fx fy cx cy within %.1e of mrcal's (relative)" % diff)
    print("  target: pinhole at n = 6 from Python no slower than mrcal's optimizer: %.1fx: %s"
          % (m / d, met(d <= m)))


# --- 4. the GIL ------------------------------------------------------------------

def views(dltcal, rng, nviews=6, n=200, outliers=6):
    lens = [1000.0, 1003.0, 640.0, 480.0, -0.2, 0.08, 1e-4, -2e-4, -0.01]
    out = []
    for k in range(nviews):
        X = rng.uniform(-0.6, 0.6, (n, 3))
        R, t = look_at(np.array([np.cos(k) * 1.5, np.sin(k) * 1.0, -3.5 - 0.2 * k]))
        q = dltcal.project(("LENSMODEL_OPENCV5", lens), X @ R.T + t)
        q += rng.normal(0, 0.2, (n, 2))
        bad = rng.choice(n, outliers, replace=False)
        q[bad] += rng.uniform(30, 60, (outliers, 2))
        out.append((X, q))
    return out


def threads(dltcal, rng):
    v = views(dltcal, rng)

    def run(nthreads, per_thread):
        def work():
            for _ in range(per_thread):
                dltcal.calibrate_lens(v, seed=3)
        ts = [threading.Thread(target=work) for _ in range(nthreads)]
        t0 = time.perf_counter()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        return time.perf_counter() - t0
    best = None
    for _ in range(3):
        serial, parallel = run(1, 128), run(4, 32)
        best = parallel / serial if best is None else min(best, parallel / serial)
        print("python module, calibrate_lens x 128: one thread %.3f s, 4 threads %.3f s "
              "(%.2f), load average %.1f" % (serial, parallel, parallel / serial,
                                            os.getloadavg()[0]))
    cores = os.cpu_count() or 1
    print("  target (%d cores): 4 threads in <= 0.85 of the serial time: %.2f: %s"
          % (cores, best, met(cores >= 2 and best <= 0.85)))


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    sys.path.insert(0, os.path.join(build, "python"))
    import dltcal
    print("bench_python.py: load average %.2f %.2f %.2f, %d cores" % (os.getloadavg() +
                                                                    (os.cpu_count(),)))
    rng = np.random.default_rng(20261215)
    overhead(dltcal, build, rng)
    print()
    triangulation(dltcal, build, rng)
    print()
    pinhole_mrcal(dltcal, rng)
    print()
    threads(dltcal, rng)


if __name__ == "__main__":
    main()
