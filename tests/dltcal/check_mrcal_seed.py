#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""check_mrcal_seed.py BUILD: dltcal's calibration is a start from which
mrcal's calibration reaches the true camera, on synthetic chessboard corners of a known
LENSMODEL_OPENCV8 camera made by mrcal's synthesizer
(tests/data/mrcal-board/make_board.py):

  1. dltcal calibrate --corners-cache: its model is within 1 px of the truth
     over the observed corners;
  2. mrcal-calibrate-cameras --focal F, F from dltcal's summary (the recipe
     for mrcal 2.2, whose --seed does not work): close to the truth;
  3. mrcal's optimizer started from dltcal's model and board poses (what
     --seed does in newer mrcal; no preliminary stages): close to the
     truth, and at a minimum at least as low as 2's.

Every result is compared with the truth only, never with another
optimizer's result, and nothing here draws unseeded random numbers:
mrcal-calibrate-cameras starts its extra distortion terms from numpy's
global generator, so it runs through mrcal_calibrate_seeded.py; mrcal's
projection_diff starts its fit from it too, so it is seeded here.

Measured (Debian's mrcal 2.2): mrcal-calibrate-cameras reaches one of two
minima depending on that start: A (k1 -0.050; vs the truth RMS 0.151 px,
worst 1.037 px; cost 468.4) in 99 of 100 seeds, B (k1 -0.563; RMS 0.161 px,
worst 1.903 px; cost 487.1) in 1 (seed 3). Its bounds below hold at either
minimum; mrcal's optimizer from dltcal's seed reaches A, deterministically.
"""
import os
import subprocess
import sys
import tempfile

import mrcal
import numpy as np

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
PYTHON = "/usr/bin/python3"  # Debian's, with mrcal (another may come first on PATH)
DATA = "tests/data/mrcal-board"
SEEDED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mrcal_calibrate_seeded.py")
W, H, N, SPACING = 4000, 2200, 10, 0.1
MRCAL_RNG_SEED = 0  # any: both minima pass the bounds on m2
failed = False


def check(ok, what):
    global failed
    print(("ok  " if ok else "FAIL") + " mrcal seed: " + what)
    failed |= not ok


def cost(optimization_inputs):
    """mrcal's cost (sum of squared residuals, regularization included) at
    the state in optimization_inputs."""
    x = mrcal.optimizer_callback(**optimization_inputs, no_jacobian=True,
                                 no_factorization=True)[1]
    return float(np.sum(x * x))


def vnl_rows(path):
    with open(path) as f:
        lines = [l.split() for l in f if l.strip() and not l.startswith("##")]
    legend = lines[0][1:]
    return [dict(zip(legend, r)) for r in lines[1:]]


def observations():
    """corners.vnl as mrcal's (Nframes, H, W, 3) array, weight -1 if missing."""
    frames = {}
    for r in vnl_rows(os.path.join(DATA, "corners.vnl")):
        w = -1.0 if r["x"] == "-" else 2.0 ** -float(r["level"])
        x = -1.0 if r["x"] == "-" else float(r["x"])
        y = -1.0 if r["y"] == "-" else float(r["y"])
        frames.setdefault(r["filename"], []).append((x, y, w))
    names = sorted(frames)
    return names, np.array([frames[n] for n in names]).reshape(len(names), N, N, 3)


def error_px(model, truth, obs):
    """How far model projects the observed corners from where truth does:
    the rays of the observed pixels under truth, moved by the rotation
    between the two camera frames that mrcal's projection_diff fits (a small
    rotation and a shift of the principal point are nearly the same thing,
    so mrcal compares calibrations this way), projected by model.
    Returns the RMS and the largest distance (px)."""
    q = obs[..., :2][obs[..., 2] > 0]
    _, _, _, Rt10 = mrcal.projection_diff((truth, model), gridn_width=60,
                                          use_uncertainties=False,
                                          focus_center=q.mean(axis=0),
                                          focus_radius=800)
    v = mrcal.transform_point_Rt(Rt10, mrcal.unproject(q, *truth.intrinsics()))
    d = np.linalg.norm(mrcal.project(v, *model.intrinsics()) - q, axis=-1)
    return np.sqrt(np.mean(d * d)), np.max(d)


def dltcal_seed(tmp):
    """Test 1: dltcal calibrate's summary rows and its camera model."""
    seed_dir = os.path.join(tmp, "seed")
    cmd = [os.path.join(BUILD, "dltcal"), "calibrate", "--corners-cache",
           os.path.join(DATA, "corners.vnl"), "--object-spacing", str(SPACING),
           "--object-width-n", str(N), "--lensmodel", "LENSMODEL_OPENCV8",
           "--imagersize", str(W), str(H), "--outdir", seed_dir]
    summary = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    with open(os.path.join(tmp, "summary.vnl"), "w") as f:
        f.write(summary)
    return seed_dir, vnl_rows(os.path.join(tmp, "summary.vnl"))


def mrcal_calibrate(tmp, focal, name):
    """mrcal-calibrate-cameras --focal focal, numpy seeded: its model."""
    out = os.path.join(tmp, name)
    os.mkdir(out)
    subprocess.run([PYTHON, SEEDED, str(MRCAL_RNG_SEED), "--corners-cache",
                    os.path.join(DATA, "corners.vnl"), "--lensmodel", "LENSMODEL_OPENCV8",
                    "--focal", "%.3f" % focal, "--object-spacing", str(SPACING),
                    "--object-width-n", str(N), "--imagersize", str(W), str(H),
                    "--skip-outlier-rejection", "--outdir", out, "frame*.png"],
                   check=True, capture_output=True, text=True)
    return mrcal.cameramodel(os.path.join(out, "camera-0.cameramodel"))


def mrcal_from_seed(seed_dir, seed, names, obs):
    """Test 3: mrcal.optimize from dltcal's intrinsics and board poses, the
    problem mrcal-calibrate-cameras solves. Returns the model and the
    optimization inputs at the solution."""
    frames = np.array([mrcal.cameramodel(os.path.join(seed_dir, n[:-4] + ".cameramodel"))
                       .extrinsics_rt_fromref() for n in names])
    inputs = dict(
        intrinsics=np.array([seed.intrinsics()[1]]), extrinsics_rt_fromref=np.zeros((0, 6)),
        frames_rt_toref=frames, points=None, observations_board=obs.copy(),
        indices_frame_camintrinsics_camextrinsics=np.array(
            [[i, 0, -1] for i in range(len(names))], dtype=np.int32),
        observations_point=None, indices_point_camintrinsics_camextrinsics=None,
        lensmodel="LENSMODEL_OPENCV8", imagersizes=np.array([[W, H]], dtype=np.int32),
        calobject_warp=np.zeros(2), calibration_object_spacing=SPACING,
        do_optimize_intrinsics_core=True, do_optimize_intrinsics_distortions=True,
        do_optimize_extrinsics=False, do_optimize_frames=True,
        do_optimize_calobject_warp=True, do_apply_outlier_rejection=False,
        do_apply_regularization=True, verbose=False)
    mrcal.optimize(**inputs)
    m3 = mrcal.cameramodel(intrinsics=("LENSMODEL_OPENCV8", inputs["intrinsics"][0]),
                           extrinsics_rt_fromref=np.zeros(6), imagersize=(W, H))
    return m3, inputs


def main():
    np.random.seed(20261215)  # projection_diff's fit starts from numpy's generator
    truth = mrcal.cameramodel(os.path.join(DATA, "truth.cameramodel"))
    names, obs = observations()
    with tempfile.TemporaryDirectory() as tmp:
        seed_dir, rows = dltcal_seed(tmp)
        check(len(rows) == len(names) and all(r["status"] == "ok" and r["method"] == "planar"
                                               for r in rows),
              "dltcal calibrated every view by the planar method")
        seed = mrcal.cameramodel(os.path.join(seed_dir, "camera.cameramodel"))
        check(np.allclose(seed.extrinsics_rt_fromref(), 0),
              "the camera model is the reference frame (identity extrinsics)")
        rms, worst = error_px(seed, truth, obs)
        check(worst <= 1.0, "dltcal's model vs the truth: RMS %.3f px, worst %.3f px "
              "(<= 1 px)" % (rms, worst))

        # 2. mrcal-calibrate-cameras, its focal length from the summary; run
        # twice to show that the seeded run is deterministic.
        focal = 0.5 * (float(rows[0]["fx"]) + float(rows[0]["fy"]))
        m2 = mrcal_calibrate(tmp, focal, "mrcal")
        m2b = mrcal_calibrate(tmp, focal, "mrcal-again")
        check(np.array_equal(m2.intrinsics()[1], m2b.intrinsics()[1]),
              "mrcal-calibrate-cameras, numpy seeded, gives the same bits twice")
        rms2, worst2 = error_px(m2, truth, obs)
        cost2 = cost(m2.optimization_inputs())
        # Bounds that hold at both minima (A 0.151 / 1.037 px, B 0.161 / 1.903 px).
        check(rms2 <= 0.2 and worst2 <= 2.5, "mrcal-calibrate-cameras --focal %.1f vs the "
              "truth: RMS %.3f px (<= 0.2), worst %.3f px (<= 2.5), k1 %.3f, cost %.1f" %
              (focal, rms2, worst2, m2.intrinsics()[1][4], cost2))

        # 3. mrcal's optimizer from dltcal's model and board poses.
        m3, inputs = mrcal_from_seed(seed_dir, seed, names, obs)
        m3b, _ = mrcal_from_seed(seed_dir, seed, names, obs)
        check(np.array_equal(m3.intrinsics()[1], m3b.intrinsics()[1]),
              "mrcal's optimizer from dltcal's seed gives the same bits twice")
        rms3, worst3 = error_px(m3, truth, obs)
        cost3 = cost(inputs)
        # Deterministic: minimum A (0.151 / 1.037 px); 1.5 px is above A and
        # below B's 1.903 px.
        check(rms3 <= 0.2 and worst3 <= 1.5,
              "mrcal's optimizer from dltcal's seed vs the truth: RMS %.3f px (<= 0.2), "
              "worst %.3f px (<= 1.5), k1 %.3f" % (rms3, worst3, m3.intrinsics()[1][4]))
        check(cost3 <= cost2 * (1 + 1e-6),
              "from dltcal's seed a minimum at least as low as mrcal-calibrate-cameras': "
              "cost %.4f vs %.4f" % (cost3, cost2))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
