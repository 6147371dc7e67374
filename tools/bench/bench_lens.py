#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""bench_lens.py: the lens refinement benchmarks (make bench): 3D targets,
the rational model's scenes, the pinhole at n = 6, flat boards.

  tools/bench/bench_lens.py BUILD

Every time is CPU time (the process's, or its children's for a command),
every peer is timed at its own defaults and, beside it, matched to what
dltcal does, on inputs built before the clock starts, and every answer is
compared with dltcal's (RMS, intrinsics). Each job runs in rounds that
alternate dltcal and the peers; a time is the least of its rounds, and the
spread (slowest round over fastest) is printed.

  3D targets: LENSMODEL_OPENCV5 and LENSMODEL_OPENCV8 from n = 1000 and
  10^5 3D-2D correspondences of a non-planar target in 1 and 5 views,
  0.3 px of noise. dltcal does the whole job (each view's DLT, the start,
  the refinement; BUILD/bench-lens); mrcal's optimizer (python3-mrcal,
  points fixed) and cv2.calibrateCamera (CALIB_USE_INTRINSIC_GUESS, which
  a non-planar target needs; CALIB_RATIONAL_MODEL for OPENCV8) refine from
  dltcal's start (OpenCV finds its own start poses).
    mrcal at its defaults: outlier rejection and regularization on (a
    different problem: its RMS is printed); matched: both off, the problem
    dltcal solves (libdogleg's stopping rules are not settable from
    Python).
    OpenCV at its defaults: criteria (COUNT + EPS, 30, DBL_EPSILON);
    matched: (COUNT + EPS, 100, 1e-15), dltcal's cap of 100 iterations and
    a tolerance below its relative gain of 1e-12.
  The rational model's target (issue 26): on the 16 scenes of seeds 1-4
  (10^3 and 10^5 points, 1 and 5 views), dltcal at least 10 times faster
  than cv2.calibrateCamera at its defaults, its RMS within 1e-5 px of
  OpenCV's (or below), and never at the iteration cap.
  The pinhole at n = 6: dltcal_calibrate whole (the DLT and the
  refinement) against mrcal's optimizer from dltcal's DLT, the Python call
  included (inputs built before).
  Flat boards: dltcal calibrate --corners-cache against
  mrcal-calibrate-cameras (defaults: regularization, board warp, outlier
  rejection; matched: --skip-regularization --skip-calobject-warp-solve
  --skip-outlier-rejection), both whole commands; the library's
  dltcal_calibrate_planar against cv2.calibrateCamera (no guess).

  tools/bench/bench_lens.py BUILD --seeds SEED... [--sizes N...]

instead runs the OPENCV8 job alone on other scenes, made the same way from
each seed (numpy's default_rng(SEED)), against cv2.calibrateCamera at its
defaults once each.

DLTCAL_BENCH_QUICK=1 (make bench BENCH_QUICK=1, which CI runs to keep the
benchmark working): n = 1000 only, as mrcal's OPENCV8 refinement at 10^5
points takes minutes.
"""
import copy
import os
import resource
import subprocess
import sys
import tempfile
import time

import cv2
import mrcal
import numpy as np

W, H = 1280, 960
QUICK = os.environ.get("DLTCAL_BENCH_QUICK") == "1"
SIZES = (1000,) if QUICK else (1000, 100000)
TRUTH = np.array([1000.0, 1003.0, 645.0, 478.0, -0.21, 0.08, 4e-4, -3e-4, -0.01])
NDIST = {"LENSMODEL_PINHOLE": 0, "LENSMODEL_OPENCV5": 5, "LENSMODEL_OPENCV8": 8}
CAP = 100  # dltcal's iteration cap (DLTCAL_MAX_ITER)
CV_DEFAULTS = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 30, np.finfo(float).eps)
CV_MATCHED = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, CAP, 1e-15)


def look_at(C, target, rng):
    z = target - C
    z /= np.linalg.norm(z)
    a = rng.normal(size=3)
    x = a - a.dot(z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.stack([x, y, z])
    return R, -R @ C


def make_data(n, nviews, rng):
    """Points in a 2.4 m box seen from about 3 m, each view's points inside the
    image."""
    per = n // nviews
    rows = []
    for j in range(nviews):
        C = np.array([0, 0, -3.2]) + rng.uniform(-0.5, 0.5, 3)
        R, t = look_at(C, rng.uniform(-0.2, 0.2, 3), rng)
        got = []
        while sum(len(g) for g in got) < per:
            X = rng.uniform(-1.2, 1.2, (2 * per, 3))
            pc = X @ R.T + t
            q = mrcal.project(pc, "LENSMODEL_OPENCV5", TRUTH)
            ok = (pc[:, 2] > 0) & (q[:, 0] >= 0) & (q[:, 0] <= W - 1) & \
                 (q[:, 1] >= 0) & (q[:, 1] <= H - 1)
            got.append(np.hstack([X[ok], q[ok]]))
        v = np.vstack(got)[:per]
        v[:, 3:5] += rng.normal(scale=0.3, size=(per, 2))
        rows.append(np.hstack([np.full((per, 1), j), v]))
    return np.vstack(rows)


def cpu_of(f):
    """(CPU seconds of this process and its children, f's value)."""
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.process_time()
    out = f()
    t = time.process_time() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return t + (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime), out


class Rounds:
    """Jobs timed in alternating rounds: each round calls every job once
    (a job returns (seconds, answer)); least and largest time per job."""

    def __init__(self):
        self.jobs, self.best, self.worst, self.out = [], {}, {}, {}

    def add(self, name, job):
        self.jobs.append((name, job))
        return self

    def run(self, rounds):
        for _ in range(rounds):
            for name, job in self.jobs:
                t, out = job()
                self.best[name] = min(self.best.get(name, 1e300), t)
                self.worst[name] = max(self.worst.get(name, 0), t)
                self.out[name] = out
        return self

    def spread(self):
        return max(self.worst[n] / self.best[n] for n, _ in self.jobs)


def best_of(k, f):
    """The least CPU time of k calls of f before the clock is read again
    (for calls too short to time one by one: f repeats itself)."""
    best, out = 1e300, None
    for _ in range(k):
        t, out = cpu_of(f)
        best = min(best, t)
    return best, out


def run_dltcal(build, path, nviews, repeats, model="LENSMODEL_OPENCV5", extra=()):
    """bench-lens: the least CPU time of `repeats` calibrations in its own
    process, its answer, its start."""
    out = subprocess.run([os.path.join(build, "bench-lens"), path, str(nviews),
                          model, str(repeats)] + list(extra),
                         check=True, capture_output=True, text=True).stdout
    res = {"poses": []}
    for line in out.splitlines():
        w = line.split()
        if w[0] == "pose":
            v = np.array([float(x) for x in w[2:]])
            res["poses"].append((v[:9].reshape(3, 3), v[9:]))
        elif w[0] == "start":
            res["start"] = np.array([float(x) for x in w[1:]])
        elif w[0] == "time":
            res["time"] = float(w[1])
        elif w[0] == "result":
            res["p"] = np.array([float(x) for x in w[1:]])
        elif w[0] == "rms":
            res["rms"] = float(w[1])
            res["iterations"] = int(w[3])
    return res


def dltcal_job(build, path, nviews, repeats, model, extra=()):
    def job():
        d = run_dltcal(build, path, nviews, repeats, model, extra)
        return d["time"], d
    return job


class quiet_stderr:
    """fd 2 to /dev/null: libdogleg prints CHOLMOD's warnings on the
    OPENCV8 valley's nearly singular steps."""

    def __enter__(self):
        self.saved = os.dup(2)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 2)
        os.close(null)

    def __exit__(self, *args):
        os.dup2(self.saved, 2)
        os.close(self.saved)


def rms_of(data, model, intrinsics, extrinsics):
    """The RMS over every point, sqrt(sum(du^2 + dv^2) / n) (dltcal's and
    OpenCV's), of mrcal's answer, by projecting the points again."""
    e2 = 0.0
    for j, rt in enumerate(extrinsics):
        v = data[data[:, 0] == j]
        q = mrcal.project(mrcal.transform_point_rt(rt, v[:, 1:4]), model, intrinsics)
        e2 += np.sum((q - v[:, 4:6]) ** 2)
    return np.sqrt(e2 / len(data))


def mrcal_job(data, d, model, matched, calls=1):
    """mrcal.optimize from dltcal's start: the arrays built here, copied
    before the clock starts; each timed call refines a fresh copy."""
    n = len(data)
    base = dict(
        intrinsics=np.array([np.r_[d["start"], np.zeros(NDIST[model])]]),
        extrinsics=np.array([mrcal.rt_from_Rt(np.vstack([R, t])) for R, t in d["poses"]]),
        points=data[:, 1:4].copy(),
        obs=np.hstack([data[:, 4:6], np.ones((n, 1))]),
        idx=np.stack([np.arange(n), np.zeros(n), data[:, 0]], 1).astype(np.int32))
    flags = {} if not matched else dict(do_apply_outlier_rejection=False,
                                        do_apply_regularization=False)

    def job():
        copies = [copy.deepcopy(base) for _ in range(calls)]
        with quiet_stderr():
            def work():
                for c in copies:
                    mrcal.optimize(
                        c["intrinsics"], c["extrinsics"], None, c["points"], None, None,
                        c["obs"], c["idx"], model,
                        imagersizes=np.array([[W, H]], dtype=np.int32), Npoints_fixed=n,
                        point_min_range=1e-3, point_max_range=1e6,
                        do_optimize_intrinsics_core=True,
                        do_optimize_intrinsics_distortions=NDIST[model] > 0,
                        do_optimize_extrinsics=True, do_optimize_frames=False,
                        verbose=False, **flags)
                return c
            t, c = cpu_of(work)
        return t / calls, (c["intrinsics"][0], rms_of(data, model, c["intrinsics"][0],
                                                      c["extrinsics"]))
    return job


def opencv_job(data, nviews, d, model, criteria):
    obj = [data[data[:, 0] == j][:, 1:4].astype(np.float32).reshape(-1, 1, 3)
           for j in range(nviews)]
    img = [data[data[:, 0] == j][:, 4:6].astype(np.float32).reshape(-1, 1, 2)
           for j in range(nviews)]
    fx, fy, cx, cy = d["start"]
    nd = NDIST[model]
    flags = cv2.CALIB_USE_INTRINSIC_GUESS | (cv2.CALIB_RATIONAL_MODEL if nd == 8 else 0)

    def job():
        K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]])
        dist = np.zeros(nd)

        def work():
            rms, K2, d2, _, _ = cv2.calibrateCamera(obj, img, (W, H), K, dist, flags=flags,
                                                    criteria=criteria)
            return np.r_[K2[0, 0], K2[1, 1], K2[0, 2], K2[1, 2], d2.ravel()[:nd]], rms
        return cpu_of(work)
    return job


def diff(a, b):
    core = np.max(np.abs(a[:4] - b[:4]) / np.abs(b[:4]))
    dist = np.max(np.abs(a[4:] - b[4:])) if len(a) > 4 else 0.0
    return core, dist


def lens_bench(build, rng, model):
    """The 3D-target job for one lens model: a row per size and view count."""
    print("lens refinement, %s (CPU time, least of alternating rounds):" % model)
    print("  %-15s %9s | %9s %9s %7s %7s | %9s %9s %7s %7s | %6s" %
          ("job", "dltcal", "mrcal def", "matched", "x def", "x match",
           "cv2 def", "matched", "x def", "x match", "spread"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in SIZES:
            for nviews in (1, 5):
                data = make_data(n, nviews, rng)
                path = os.path.join(tmp, "points.bin")
                data.astype(np.float64).tofile(path)
                big = n > 1000
                rep = 3 if big else 20
                d = run_dltcal(build, path, nviews, 1, model)  # the start
                slow = big and model == "LENSMODEL_OPENCV8"  # minutes per mrcal call
                r = Rounds().add("dltcal", dltcal_job(build, path, nviews, rep, model))
                r.add("mrcal def", mrcal_job(data, d, model, False))
                r.add("mrcal", mrcal_job(data, d, model, True))
                r.add("cv def", opencv_job(data, nviews, d, model, CV_DEFAULTS))
                r.add("cv", opencv_job(data, nviews, d, model, CV_MATCHED))
                r.run(1 if slow else 2 if big else 3)
                t = r.best
                print("  n=%-6d %d view%s %6.2f ms | %6.1f ms %6.1f ms %6.1fx %6.1fx | "
                      "%6.1f ms %6.1f ms %6.1fx %6.1fx | %6.2f" %
                      (n, nviews, "s" if nviews > 1 else " ", 1e3 * t["dltcal"],
                       1e3 * t["mrcal def"], 1e3 * t["mrcal"],
                       t["mrcal def"] / t["dltcal"], t["mrcal"] / t["dltcal"],
                       1e3 * t["cv def"], 1e3 * t["cv"], t["cv def"] / t["dltcal"],
                       t["cv"] / t["dltcal"], r.spread()), flush=True)
                rows.append((n, nviews, r.out))
    print("  the answers: RMS (px) and, against dltcal's, the largest relative difference "
          "of fx fy cx cy and of the distortion:")
    for n, nviews, o in rows:
        dl = o["dltcal"]
        line = "    n=%-6d %d view%s dltcal %.7f (%d iter)" % (
            n, nviews, "s" if nviews > 1 else " ", dl["rms"], dl["iterations"])
        for name in ("mrcal def", "mrcal", "cv def", "cv"):
            p, rms = o[name]
            c, k = diff(dl["p"], p)
            line += " | %s %.7f %.0e %.0e" % (name.replace(" def", "-def"), rms, c, k)
        print(line)
    print("  (mrcal-def and cv-def: each peer at its defaults; mrcal, cv: matched. dltcal "
          "times the whole\n   calibration, the peers their refinement from its start; "
          "OpenCV reads float32 points)")
    print()


def opencv8_scenes(build, sizes, seeds):
    """Issue 26's OPENCV8 target on the scenes of seeds: against
    cv2.calibrateCamera at its defaults. Returns the target lines."""
    model = "LENSMODEL_OPENCV8"
    print("LENSMODEL_OPENCV8 on the scenes of seeds %s, against cv2.calibrateCamera at its "
          "defaults\n(CPU time, least of alternating rounds: 3 at 10^3, 1 at 10^5):" %
          ", ".join(str(s) for s in seeds))
    print("  %-5s %-15s %10s %5s %12s %10s %12s %+10s %8s" %
          ("seed", "job", "dltcal", "iter", "RMS dltcal", "cv2 def", "RMS cv2", "dRMS",
           "speed-up"))
    worst, bad, scenes = 1e300, [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for seed in seeds:
            rng = np.random.default_rng(seed)
            for n in (1000, 100000):
                for nviews in (1, 5):
                    data = make_data(n, nviews, rng)  # every size drawn: the same scenes
                    if n not in sizes:
                        continue
                    path = os.path.join(tmp, "points.bin")
                    data.astype(np.float64).tofile(path)
                    d = run_dltcal(build, path, nviews, 1, model)
                    r = Rounds().add("dltcal", dltcal_job(build, path, nviews, 3, model))
                    r.add("cv", opencv_job(data, nviews, d, model, CV_DEFAULTS))
                    r.run(1 if n > 1000 else 3)
                    dl, (_, rms_cv) = r.out["dltcal"], r.out["cv"]
                    ratio = r.best["cv"] / r.best["dltcal"]
                    drms = dl["rms"] - rms_cv
                    ok = ratio >= 10 and drms <= 1e-5 and dl["iterations"] < CAP
                    scenes += 1
                    worst = min(worst, ratio)
                    if not ok:
                        bad.append("seed %d n=%d %d view%s" % (seed, n, nviews,
                                                               "s" if nviews > 1 else ""))
                    print("  %-5d n=%-6d %d view%s %7.2f ms %5d %12.9f %7.1f ms %12.9f "
                          "%+10.1e %7.1fx%s" %
                          (seed, n, nviews, "s" if nviews > 1 else " ", 1e3 * r.best["dltcal"],
                           dl["iterations"], dl["rms"], 1e3 * r.best["cv"], rms_cv, drms, ratio,
                           "" if ok else "  <-"), flush=True)
    print()
    return ["OPENCV8 against cv2.calibrateCamera at its defaults on %d scenes: at least %.1fx; "
            "%d scene%s short of 10x, an RMS within 1e-5 px or below the cap of %d "
            "iterations%s (target: every scene)" %
            (scenes, worst, len(bad), "" if len(bad) == 1 else "s", CAP,
             (" (" + ", ".join(bad) + ")") if bad else ""), not bad]


def pinhole_small(build, rng):
    """n = 6: dltcal_calibrate (the DLT and the pinhole refinement, no report)
    against mrcal's optimizer started from dltcal's DLT."""
    fx, fy, cx, cy = 1400.0, 1390.0, 960.0, 540.0
    n = 6
    X = rng.uniform(-1, 1, (n, 3)) + [0, 0, 4]
    q = mrcal.project(X, "LENSMODEL_PINHOLE", np.array([fx, fy, cx, cy]))
    q += rng.normal(scale=0.5, size=(n, 2))
    data = np.hstack([np.zeros((n, 1)), X, q])
    model = "LENSMODEL_PINHOLE"
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "six.bin")
        data.astype(np.float64).tofile(path)
        d = run_dltcal(build, path, 1, 1, model, ["pinhole"])
        r = Rounds().add("dltcal", dltcal_job(build, path, 1, 20000, model, ["pinhole"]))
        r.add("mrcal def", mrcal_job(data, d, model, False, calls=300))
        r.add("mrcal", mrcal_job(data, d, model, True, calls=300))
        r.run(3)
    t, o = r.best, r.out
    print("pinhole calibration at n = 6 (dltcal_calibrate whole, DLT included; mrcal's "
          "optimizer from its DLT,\nthe Python call included, its inputs built before; CPU "
          "time, least of 3 alternating rounds):")
    for name, what in (("mrcal def", "at its defaults"), ("mrcal", "matched")):
        p, rms = o[name]
        print("  dltcal %7.2f us (%d iterations)   mrcal %s %7.2f us   %.1fx   RMS %.6f vs "
              "%.6f, fx..cy %.1e apart" %
              (1e6 * t["dltcal"], o["dltcal"]["iterations"], what, 1e6 * t[name],
               t[name] / t["dltcal"], o["dltcal"]["rms"], rms,
               np.max(np.abs(o["dltcal"]["p"] - p) / np.abs(p))))
    print("  (rounds within %.2f)" % r.spread())
    print()
    ratio = t["mrcal"] / t["dltcal"]
    return ["pinhole at n = 6: %.1fx mrcal's optimizer matched, %.1fx at its defaults (target "
            ">= 1x matched)" % (ratio, t["mrcal def"] / t["dltcal"]), ratio >= 1]


def planar_data(rng):
    """20 views of a 10 x 10 board (spacing 0.1), mrcal's synthesizer, the
    OPENCV5 camera above, 0.3 px noise, every corner in view."""
    model = mrcal.cameramodel(intrinsics=("LENSMODEL_OPENCV5", TRUTH),
                              extrinsics_rt_fromref=np.zeros(6), imagersize=(W, H))
    np.random.seed(20261213)
    q, _ = mrcal.synthesize_board_observations(
        [model], object_width_n=10, object_height_n=10, object_spacing=0.1,
        calobject_warp=None, rt_ref_boardcenter=np.array([0, 0, 0, 0, 0, 1.6]),
        rt_ref_boardcenter__noiseradius=np.array([np.pi / 180 * 35] * 3 + [0.4, 0.3, 0.3]),
        Nframes=20, which="all-cameras-must-see-full-board")
    q = q[:, 0].reshape(20, 100, 2) + rng.normal(scale=0.3, size=(20, 100, 2))
    board = np.array([[0.1 * (i % 10), 0.1 * (i // 10), 0] for i in range(100)])
    return q, board


def planar_bench(build, tmp, rng):
    """dltcal calibrate --corners-cache against mrcal-calibrate-cameras, both
    whole commands; the library call against cv2.calibrateCamera."""
    q, board = planar_data(rng)
    corners = os.path.join(tmp, "corners.vnl")
    with open(corners, "w") as f:
        f.write("# filename x y level\n")
        for i in range(q.shape[0]):
            for p in q[i]:
                f.write("frame%03d.png %.9f %.9f 0\n" % (i, p[0], p[1]))
    board_args = ["--object-spacing", "0.1", "--object-width-n", "10",
                  "--imagersize", str(W), str(H)]

    def dltcal_cmd():
        def work():
            subprocess.run([os.path.join(build, "dltcal"), "calibrate", "--corners-cache",
                            corners, "--lensmodel", "LENSMODEL_OPENCV5", "--keep-outliers",
                            "-o", os.path.join(tmp, "dltcal.cameramodel")] + board_args,
                           check=True, capture_output=True, text=True)
        t, _ = cpu_of(work)
        return t, mrcal.cameramodel(os.path.join(tmp, "dltcal.cameramodel")).intrinsics()[1]
    focal = "%.1f" % dltcal_cmd()[1][0]

    def mrcal_cmd(matched):
        skips = ["--skip-regularization", "--skip-calobject-warp-solve",
                 "--skip-outlier-rejection"] if matched else []

        def job():
            out = os.path.join(tmp, "mrcal")
            os.makedirs(out, exist_ok=True)

            def work():
                subprocess.run(["mrcal-calibrate-cameras", "--corners-cache", corners,
                                "--lensmodel", "LENSMODEL_OPENCV5", "--focal", focal,
                                "--outdir", out] + skips + board_args + ["frame*.png"],
                               check=True, capture_output=True, text=True)
            t, _ = cpu_of(work)
            return t, mrcal.cameramodel(os.path.join(out, "camera-0.cameramodel")).intrinsics()[1]
        return job

    obj = [board.astype(np.float32).reshape(-1, 1, 3)] * q.shape[0]
    img = [v.astype(np.float32).reshape(-1, 1, 2) for v in q]

    def opencv(criteria):
        def job():
            def work():
                _, K, dist, _, _ = cv2.calibrateCamera(obj, img, (W, H), None, None,
                                                       criteria=criteria)
                return np.r_[K[0, 0], K[1, 1], K[0, 2], K[1, 2], dist.ravel()[:5]]
            return cpu_of(work)
        return job

    pts = os.path.join(tmp, "board.bin")
    rows = np.vstack([np.hstack([np.full((100, 1), i), board, q[i]]) for i in range(q.shape[0])])
    rows.astype(np.float64).tofile(pts)

    def library():
        d = run_dltcal(build, pts, q.shape[0], 20, "LENSMODEL_OPENCV5", ["planar"])
        return d["time"], d["p"]

    r = Rounds().add("cmd", dltcal_cmd).add("mrcal def", mrcal_cmd(False))
    r.add("mrcal", mrcal_cmd(True)).add("lib", library)
    r.add("cv def", opencv(None)).add("cv", opencv(CV_MATCHED)).run(3)
    t, o = r.best, r.out
    print("planar calibration, 20 views x 100 corners, LENSMODEL_OPENCV5 (CPU time, least "
          "of 3 alternating rounds):")
    for a, b, what in (("cmd", "mrcal def", "mrcal-calibrate-cameras, defaults"),
                       ("cmd", "mrcal", "mrcal-calibrate-cameras, matched "),
                       ("lib", "cv def", "cv2.calibrateCamera, defaults     "),
                       ("lib", "cv", "cv2.calibrateCamera, matched      ")):
        c, k = diff(o[a], o[b])
        print("  %s %8.2f ms   %s %8.2f ms  %6.1fx   diff %.1e, %.1e" %
              ("dltcal calibrate --corners-cache" if a == "cmd" else
               "dltcal_calibrate_planar         ", 1e3 * t[a], what, 1e3 * t[b],
               t[b] / t[a], c, k))
    print("  (the commands timed whole, start-up and file reading included, the CPU of the "
          "process;\n   diff: the largest relative difference of fx fy cx cy, and the largest "
          "of the distortion\n   coefficients; mrcal's defaults solve the board's warp and "
          "regularize; rounds within %.2f)" % r.spread())


def seed_scenes(build, seeds, sizes):
    """The OPENCV8 job on the scenes of other seeds, against OpenCV."""
    opencv8_scenes(build, sizes, seeds)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    if "--seeds" in sys.argv:
        args = sys.argv[2:]
        seeds, sizes, cur = [], [], None
        for a in args:
            if a in ("--seeds", "--sizes"):
                cur = seeds if a == "--seeds" else sizes
            else:
                cur.append(int(a))
        seed_scenes(build, seeds, sizes or [1000, 100000])
        return
    rng = np.random.default_rng(20261213)
    targets = []
    lens_bench(build, rng, "LENSMODEL_OPENCV5")
    lens_bench(build, rng, "LENSMODEL_OPENCV8")
    targets.append(opencv8_scenes(build, SIZES, (1, 2, 3, 4)))
    targets.append(pinhole_small(build, rng))
    with tempfile.TemporaryDirectory() as tmp:
        planar_bench(build, tmp, rng)
    print()
    print("targets (lens refinement):")
    for text, ok in targets:
        print("  %s: %s" % (text, "met" if ok else "NOT met"))


if __name__ == "__main__":
    main()
