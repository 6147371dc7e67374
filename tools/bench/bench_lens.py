#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""bench_lens.py: the lens refinement benchmarks (make bench): 3D targets,
then flat boards.

  tools/bench/bench_lens.py BUILD

One job, three solvers, in one run: calibrate a LENSMODEL_OPENCV5 camera
(OpenCV's default five coefficients), then a LENSMODEL_OPENCV8 one
(OpenCV's CALIB_RATIONAL_MODEL), from n = 1000 and 10^5 3D-2D
correspondences of a non-planar target seen in 1 and in 5 views, 0.3 px
noise. dltcal does the whole job (each view's DLT, the start, the
refinement); mrcal's optimizer (python3-mrcal, points fixed, no
regularization, no outlier rejection) and OpenCV's calibrateCamera
(python3-opencv, CALIB_USE_INTRINSIC_GUESS, which a non-planar target
needs) are timed on their refinement alone, started from dltcal's start
(OpenCV finds its own start poses). Each is timed as the best of a few runs.
Printed: the time per calibration, dltcal's speed-up over each, and the
largest relative difference of fx fy cx cy and the largest difference of
the distortion coefficients between dltcal's answer and theirs; with
OPENCV8 also each one's RMS error, and the target (at least 10 times
faster than OpenCV) as met or NOT met. Then the pinhole calibration at
n = 6 (dltcal_calibrate whole, DLT included) against mrcal's optimizer
started from dltcal's DLT (its time includes the Python call).

  tools/bench/bench_lens.py BUILD --seeds SEED... [--sizes N...]

instead runs the OPENCV8 job alone on other scenes, made the same way from
each seed (numpy's default_rng(SEED)), in 1 and 5 views at each size
(default 1000 and 10^5), against cv2.calibrateCamera once each: dltcal's
time, iterations and RMS, OpenCV's time and RMS, and the speed-up. The
rational model's valley makes the iteration count depend on the scene.
"""
import os
import subprocess
import sys
import tempfile
import time

import cv2
import mrcal
import numpy as np

W, H = 1280, 960
# DLTCAL_BENCH_QUICK=1 (make bench BENCH_QUICK=1, which CI runs to keep the
# benchmark working): n = 1000 only, as mrcal's OPENCV8 refinement at 10^5
# points takes minutes.
SIZES = (1000,) if os.environ.get("DLTCAL_BENCH_QUICK") == "1" else (1000, 100000)
TRUTH = np.array([1000.0, 1003.0, 645.0, 478.0, -0.21, 0.08, 4e-4, -3e-4, -0.01])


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
    rows, poses = [], []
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
        poses.append((R, t))
    return np.vstack(rows)


def best_of(k, f):
    best, out = 1e30, None
    for _ in range(k):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


NDIST = {"LENSMODEL_PINHOLE": 0, "LENSMODEL_OPENCV5": 5, "LENSMODEL_OPENCV8": 8}


def run_dltcal(build, path, nviews, repeats, model="LENSMODEL_OPENCV5", extra=()):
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


def run_mrcal(data, nviews, d, repeats, model="LENSMODEL_OPENCV5"):
    n = len(data)

    def job():
        intrinsics = np.array([np.r_[d["start"], np.zeros(NDIST[model])]])
        extrinsics = np.array([mrcal.rt_from_Rt(np.vstack([R, t])) for R, t in d["poses"]])
        obs = np.hstack([data[:, 4:6], np.ones((n, 1))])
        idx = np.stack([np.arange(n), np.zeros(n), data[:, 0]], 1).astype(np.int32)
        stats = mrcal.optimize(intrinsics, extrinsics, None, data[:, 1:4].copy(),
                       None, None, obs, idx, model,
                       imagersizes=np.array([[W, H]], dtype=np.int32),
                       Npoints_fixed=n, point_min_range=1e-3, point_max_range=1e6,
                       do_optimize_intrinsics_core=True,
                       do_optimize_intrinsics_distortions=NDIST[model] > 0,
                       do_optimize_extrinsics=True, do_optimize_frames=False,
                       do_apply_outlier_rejection=False,
                       do_apply_regularization=False, verbose=False)
        return intrinsics[0], stats["rms_reproj_error__pixels"]
    with quiet_stderr():
        t, (p, rms) = best_of(repeats, job)
    return t, p, rms


def run_opencv(data, nviews, d, repeats, model="LENSMODEL_OPENCV5"):
    obj = [data[data[:, 0] == j][:, 1:4].astype(np.float32).reshape(-1, 1, 3)
           for j in range(nviews)]
    img = [data[data[:, 0] == j][:, 4:6].astype(np.float32).reshape(-1, 1, 2)
           for j in range(nviews)]
    fx, fy, cx, cy = d["start"]
    crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 100, 1e-15)

    nd = NDIST[model]
    flags = cv2.CALIB_USE_INTRINSIC_GUESS | (cv2.CALIB_RATIONAL_MODEL if nd == 8 else 0)

    def job():
        K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]])
        rms, K, dist, _, _ = cv2.calibrateCamera(obj, img, (W, H), K, np.zeros(nd),
                                                 flags=flags, criteria=crit)
        return np.r_[K[0, 0], K[1, 1], K[0, 2], K[1, 2], dist.ravel()[:nd]], rms
    t, (p, rms) = best_of(repeats, job)
    return t, p, rms


def diff(a, b):
    core = np.max(np.abs(a[:4] - b[:4]) / np.abs(b[:4]))
    dist = np.max(np.abs(a[4:] - b[4:]))
    return core, dist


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
    """dltcal calibrate --corners-cache against mrcal-calibrate-cameras
    (--skip-regularization, and without the board warp and the outlier
    rejection, so that both solve the same problem) and OpenCV's
    calibrateCamera, on the same corners; and the library call against
    calibrateCamera, both in-process."""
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
        out = subprocess.run([os.path.join(build, "dltcal"), "calibrate", "--corners-cache",
                              corners, "--lensmodel", "LENSMODEL_OPENCV5", "--keep-outliers",
                              "-o", os.path.join(tmp, "dltcal.cameramodel")] + board_args,
                             check=True, capture_output=True, text=True).stdout
        return mrcal.cameramodel(os.path.join(tmp, "dltcal.cameramodel")).intrinsics()[1]
    t_cmd, p_cmd = best_of(5, dltcal_cmd)

    def mrcal_cmd():
        out = os.path.join(tmp, "mrcal")
        os.makedirs(out, exist_ok=True)
        subprocess.run(["mrcal-calibrate-cameras", "--corners-cache", corners, "--lensmodel",
                        "LENSMODEL_OPENCV5", "--focal", "%.1f" % p_cmd[0],
                        "--skip-regularization", "--skip-calobject-warp-solve",
                        "--skip-outlier-rejection", "--outdir", out] + board_args +
                       ["frame*.png"], check=True, capture_output=True, text=True)
        return mrcal.cameramodel(os.path.join(out, "camera-0.cameramodel")).intrinsics()[1]
    t_mrcal, p_mrcal = best_of(3, mrcal_cmd)

    obj = [board.astype(np.float32).reshape(-1, 1, 3)] * q.shape[0]
    img = [v.astype(np.float32).reshape(-1, 1, 2) for v in q]
    crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 100, 1e-15)

    def opencv():
        _, K, dist, _, _ = cv2.calibrateCamera(obj, img, (W, H), None, None, criteria=crit)
        return np.r_[K[0, 0], K[1, 1], K[0, 2], K[1, 2], dist.ravel()[:5]]
    t_cv, p_cv = best_of(3, opencv)

    pts = os.path.join(tmp, "board.bin")
    rows = np.vstack([np.hstack([np.full((100, 1), i), board, q[i]]) for i in range(q.shape[0])])
    rows.astype(np.float64).tofile(pts)
    out = subprocess.run([os.path.join(build, "bench-lens"), pts, str(q.shape[0]),
                          "LENSMODEL_OPENCV5", "20", "planar"],
                         check=True, capture_output=True, text=True).stdout
    t_lib = float([l for l in out.splitlines() if l.startswith("time")][0].split()[1])
    p_lib = np.array([float(x) for x in
                      [l for l in out.splitlines() if l.startswith("result")][0].split()[1:]])

    print("planar calibration, 20 views x 100 corners, LENSMODEL_OPENCV5 (best of several):")
    dm = diff(p_cmd, p_mrcal)
    dc = diff(p_lib, p_cv)
    print("  dltcal calibrate --corners-cache %8.2f ms   mrcal-calibrate-cameras %8.2f ms  "
          "%6.1fx   diff %.1e, %.1e" % (1e3 * t_cmd, 1e3 * t_mrcal, t_mrcal / t_cmd, *dm))
    print("  dltcal_calibrate_planar          %8.2f ms   cv2.calibrateCamera     %8.2f ms  "
          "%6.1fx   diff %.1e, %.1e" % (1e3 * t_lib, 1e3 * t_cv, t_cv / t_lib, *dc))
    print("  (the commands timed whole, start-up and file reading included; diff: the largest "
          "relative\n   difference of fx fy cx cy, and the largest of the distortion "
          "coefficients)")


def lens_bench(build, rng, model, targets):
    """The 3D-target job for one lens model: a row per size and view count."""
    print("lens refinement, %s (make bench; best of several runs each):" % model)
    print("  %-17s %10s %10s %10s %9s %9s  %-25s %-25s" %
          ("job", "dltcal", "mrcal", "OpenCV", "vs mrcal", "vs OpenCV",
           "diff mrcal (fx..cy, k)", "diff OpenCV (fx..cy, k)"))
    rms_rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in SIZES:
            for nviews in (1, 5):
                data = make_data(n, nviews, rng)
                path = os.path.join(tmp, "points.bin")
                data.astype(np.float64).tofile(path)
                rep = 20 if n <= 1000 else 3
                d = run_dltcal(build, path, nviews, rep, model)
                # The peers take seconds to minutes per OPENCV8 call at 10^5: once.
                peer = 1 if n > 1000 and model == "LENSMODEL_OPENCV8" else max(3, rep // 4)
                tm, pm, rms_m = run_mrcal(data, nviews, d, peer, model)
                to, po, rms_cv = run_opencv(data, nviews, d, peer, model)
                dm, dmk = diff(d["p"], pm)
                do, dok = diff(d["p"], po)
                print("  n=%-6d %d view%s %8.2f ms %7.2f ms %7.2f ms %8.1fx %8.1fx"
                      "  %.1e, %.1e           %.1e, %.1e" %
                      (n, nviews, "s" if nviews > 1 else " ", 1e3 * d["time"], 1e3 * tm,
                       1e3 * to, tm / d["time"], to / d["time"], dm, dmk, do, dok))
                rms_rows.append((n, nviews, d["rms"], rms_m, rms_cv, d["iterations"]))
                if targets is not None:
                    targets.append(("%s, n = %d, %d view%s: %.1fx faster than "
                                    "cv2.calibrateCamera (target >= 10x)" %
                                    (model, n, nviews, "s" if nviews > 1 else "",
                                     to / d["time"]), to / d["time"] >= 10))
    print("  (dltcal's time is the whole calibration; mrcal's and OpenCV's their "
          "refinement from dltcal's start.")
    print("   OpenCV reads float32 points, so it agrees to about 1e-7 at best.)")
    if model == "LENSMODEL_OPENCV8":
        print("  RMS (px) at each one's answer, and dltcal's iterations (the rational "
              "model's near-flat valley):")
        for n, nv, r_d, r_m, r_c, it in rms_rows:
            print("    n=%-6d %d view%s dltcal %.9f  mrcal %.9f  OpenCV %.9f  %3d iterations" %
                  (n, nv, "s" if nv > 1 else " ", r_d, r_m, r_c, it))
    print()


def pinhole_small(build, rng, targets):
    """n = 6: dltcal_calibrate (the DLT and the pinhole refinement, no report)
    against mrcal's optimizer started from dltcal's DLT."""
    fx, fy, cx, cy = 1400.0, 1390.0, 960.0, 540.0
    n = 6
    X = rng.uniform(-1, 1, (n, 3)) + [0, 0, 4]
    q = mrcal.project(X, "LENSMODEL_PINHOLE", np.array([fx, fy, cx, cy]))
    q += rng.normal(scale=0.5, size=(n, 2))
    data = np.hstack([np.zeros((n, 1)), X, q])
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "six.bin")
        data.astype(np.float64).tofile(path)
        d = run_dltcal(build, path, 1, 20000, "LENSMODEL_PINHOLE", ["pinhole"])
    tm, pm, _ = run_mrcal(data, 1, d, 300, "LENSMODEL_PINHOLE")
    print("pinhole calibration at n = 6 (dltcal_calibrate whole, DLT included; mrcal's "
          "optimizer from its DLT,\nthe Python call included):")
    print("  dltcal %8.2f us (%d iterations)   mrcal %8.2f us   %.1fx   diff %.1e" %
          (1e6 * d["time"], d["iterations"], 1e6 * tm, tm / d["time"],
           np.max(np.abs(d["p"] - pm) / np.abs(pm))))
    print()
    targets.append(("pinhole at n = 6: %.1fx mrcal's optimizer's speed (target >= 1x)" %
                    (tm / d["time"]), tm >= d["time"]))


def seed_scenes(build, seeds, sizes):
    """The OPENCV8 job on the scenes of other seeds, against OpenCV."""
    model = "LENSMODEL_OPENCV8"
    print("LENSMODEL_OPENCV8 on the scenes of other seeds (dltcal best of 3, OpenCV once):")
    print("  %-5s %-17s %10s %5s %12s %11s %12s %9s" %
          ("seed", "job", "dltcal", "iter", "RMS dltcal", "OpenCV", "RMS OpenCV", "speed-up"))
    with tempfile.TemporaryDirectory() as tmp:
        for seed in seeds:
            rng = np.random.default_rng(seed)
            for n in sizes:
                for nviews in (1, 5):
                    data = make_data(n, nviews, rng)
                    path = os.path.join(tmp, "points.bin")
                    data.astype(np.float64).tofile(path)
                    d = run_dltcal(build, path, nviews, 3, model)
                    to, _, rms_cv = run_opencv(data, nviews, d, 1, model)
                    print("  %-5d n=%-6d %d view%s %8.2f ms %5d %12.9f %8.1f ms %12.9f %8.1fx" %
                          (seed, n, nviews, "s" if nviews > 1 else " ", 1e3 * d["time"],
                           d["iterations"], d["rms"], 1e3 * to, rms_cv, to / d["time"]),
                          flush=True)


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
    lens_bench(build, rng, "LENSMODEL_OPENCV5", None)
    lens_bench(build, rng, "LENSMODEL_OPENCV8", targets)
    pinhole_small(build, rng, targets)
    with tempfile.TemporaryDirectory() as tmp:
        planar_bench(build, tmp, rng)
    print()
    print("targets (lens refinement):")
    for text, ok in targets:
        print("  %s: %s" % (text, "met" if ok else "NOT met"))


if __name__ == "__main__":
    main()
