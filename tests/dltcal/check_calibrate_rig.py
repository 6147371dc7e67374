#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""check_calibrate_rig.py BUILD: dltcal calibrate-rig on rigs made
independently of dltcal (numpy and mrcal.project, rigtest.py): 2 to 8
cameras, pinhole and OPENCV5, wand and board.

  1. noise-free rigs come back to 1e-9 (intrinsics relative, poses);
  2. with 0.25 px of noise, the camera centres and rotations within 3 of
     their reported sigmas over 24 draws (at most 1 % beyond, as for a
     normal error, none beyond 4.5), the sigmas honest (the RMS of error /
     sigma within 15 % of 1: 432 errors, so 3.4 of its sigmas), and the
     wand score within 10 % of the score the true cameras give the same
     pixels;
  3. board mode on the same observations as mrcal-calibrate-cameras (run
     seeded, without regularization, outlier rejection or board warp: the
     same problem): projections within 0.01 px, extrinsics within their
     sigma; the models' optimization_inputs: icam_intrinsics their index,
     mrcal.optimize from the stored state moves the cost by less than 1e-6,
     mrcal-show-residuals and mrcal-show-projection-uncertainty --hardcopy;
  4. the outputs: --dlt's 11 coefficients are K [R t] of the models exactly
     (pixel conventions, the profile beside it), --export's files,
     --residuals (a row per observation, drawn by dltcal plot residuals);
  5. the frame: --axes, --plane, --gravity --fps, --reference;
  6. each failure named, nothing written: the camera graph in pieces, a
     camera that sees too little, a wand that never moves in depth, a y-up
     file read as y-down (mirrored), a divergent refinement, an output that
     is an input.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import mrcal
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rigtest as rt  # noqa: E402

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
DLTCAL = os.path.join(BUILD, "dltcal")
BOARD = ["--object-spacing", "0.05", "--object-width-n", "10", "--object-height-n", "8"]
failed = 0


def check(ok, what):
    global failed
    print(("ok  " if ok else "FAIL") + " calibrate-rig: " + what)
    failed += 0 if ok else 1


def globs(n):
    return ["frame*-cam%d.png" % k for k in range(n)]


def board_rig(tmp, rng, n, lens, sigma, frames=14):
    cams = rt.cameras(rng, n, lens)
    poses = rt.board_poses(rng, frames, 10, 8, 0.05)
    text, obs = rt.board_corners(cams, poses, 10, 8, 0.05, sigma, rng)
    path = os.path.join(tmp, "corners.vnl")
    open(path, "w").write(text)
    return cams, ["--corners-cache", path] + BOARD + globs(n)


def wand_rig(tmp, rng, n, lens, sigma, frames=200, pixels=None):
    cams = rt.cameras(rng, n, lens)
    ends = rt.wand_frames(rng, frames, 0.5)
    path = os.path.join(tmp, "wand.vnl")
    open(path, "w").write(rt.tracks_text(cams, ends, sigma, rng, pixels))
    return cams, ends, path


def model_args(tmp, cams):
    paths = [os.path.join(tmp, "start%d.cameramodel" % k) for k in range(len(cams))]
    rt.write_models(cams, paths)
    return ["--models", ",".join(paths)]


def errors(ms, cams, rows):
    """Each camera's error against the truth (in camera 0's frame): of
    the intrinsics (relative for fx..cy, absolute for the distortion), of
    the pose, and the rotation's and centre's errors over their sigmas."""
    ei = ee = 0
    z = []
    for m, c, r in zip(ms, cams, rows):
        got = m.intrinsics()[1]
        ei = max(ei, np.max(np.abs(got - c[1]) / np.r_[np.abs(c[1][:4]), np.ones(len(c[1]) - 4)]))
        rt_true = rt.relative(c[2], cams[0][2])
        rt_got = m.extrinsics_rt_fromref()
        ee = max(ee, np.max(np.abs(rt_got - rt_true)))
        if r["status"] != "ok" or float(r["sigma_Cx"]) == 0:
            continue
        R_true, R_got = mrcal.R_from_r(rt_true[:3]), mrcal.R_from_r(rt_got[:3])
        e = mrcal.r_from_R(R_true.T @ R_got)
        C_true, C_got = -R_true.T @ rt_true[3:], -R_got.T @ rt_got[3:]
        s = [float(r[k]) for k in ("sigma_rx", "sigma_ry", "sigma_rz", "sigma_Cx",
                                   "sigma_Cy", "sigma_Cz")]
        z += list(np.r_[e, C_got - C_true] / s)
    return ei, ee, z


def calibrate(tmp, args, expect=0):
    out = os.path.join(tmp, "out")
    shutil.rmtree(out, ignore_errors=True)
    r = rt.run(DLTCAL, args + ["--outdir", out], expect)
    return r, out


def test_exact(tmp):
    """Item 1."""
    for mode in ("board", "wand"):
        for lens in ("LENSMODEL_PINHOLE", "LENSMODEL_OPENCV5"):
            for n in (2, 3, 5, 8):
                rng = np.random.default_rng(1000 + n)
                if mode == "board":
                    cams, args = board_rig(tmp, rng, n, lens, 0)
                    args += ["--focal-px", "1150", "--imagersize", "1280", "1024",
                             "--lensmodel", lens]
                else:
                    cams, _, path = wand_rig(tmp, rng, n, lens, 0)
                    truth = [(l, i * np.r_[1.03, 0.98, 1, 1, np.ones(len(i) - 4)], x)
                             for l, i, x in cams]  # the start: focal lengths 3 % off
                    args = model_args(tmp, truth) + ["--wand-length", "0.5", path]
                r, out = calibrate(tmp, args)
                if r.returncode:
                    check(False, "%s, %s, %d cameras, noise-free: exit %d" %
                          (mode, lens, n, r.returncode))
                    continue
                rows, _ = rt.summary(r.stdout)
                ei, ee, _ = errors(rt.models(out, n), cams, rows)
                check(ei <= 1e-9 and ee <= 1e-9,
                      "%s, %s, %d cameras, noise-free: intrinsics back to %.1g, poses to "
                      "%.1g (1e-9)" % (mode, lens, n, ei, ee))


def true_score(cams, pixels_of):
    """The wand score the true cameras give the same pixels: each end
    triangulated linearly from its rays (mrcal.unproject), 100 sd / mean."""
    lengths = []
    for ends in pixels_of:
        X = []
        for obs in ends:
            if len(obs) < 2:
                break
            A = []
            for k, q in obs:
                lens, intr, rt_ = cams[k]
                v = mrcal.unproject(np.array(q), lens, intr)
                R, t = mrcal.R_from_r(rt_[:3]), rt_[3:]
                d = R.T @ (v / np.linalg.norm(v))
                C = -R.T @ t
                P = np.eye(3) - np.outer(d, d)
                A.append((P, P @ C))
            M = sum(a for a, _ in A)
            X.append(np.linalg.solve(M, sum(b for _, b in A)))
        if len(X) == 2:
            lengths.append(np.linalg.norm(X[1] - X[0]))
    lengths = np.array(lengths)
    return 100 * np.std(lengths, ddof=1) / np.mean(lengths)


def wand_pixels(path):
    """The tracks file as [frame][end] -> [(camera 0-based, (u, v))]."""
    frames = {}
    for line in open(path):
        if line.startswith("#"):
            continue
        f, p, c, u, v = line.split()
        frames.setdefault(int(f), [[], []])[int(p) - 1].append((int(c) - 1, (float(u),
                                                                              float(v))))
    return [frames[f] for f in sorted(frames)]


def test_noise(tmp):
    """Item 2."""
    for mode, lens, n, draws in (("board", "LENSMODEL_OPENCV5", 4, 24),
                                 ("wand", "LENSMODEL_PINHOLE", 4, 24)):
        z, scores = [], []
        for d in range(draws):
            rng = np.random.default_rng(2000 + d)
            if mode == "board":
                cams, args = board_rig(tmp, rng, n, lens, 0.25, frames=20)
                args += ["--focal-px", "1150", "--imagersize", "1280", "1024", "--lensmodel",
                         lens, "--keep-outliers"]
            else:
                cams, _, path = wand_rig(tmp, rng, n, lens, 0.25)
                args = ["--focal-px", "1150", "--imagersize", "1280", "1024",
                        "--wand-length", "0.5", path, "--keep-outliers"]
            r, out = calibrate(tmp, args)
            if r.returncode:
                check(False, "%s draw %d: exit %d" % (mode, d, r.returncode))
                continue
            rows, notes = rt.summary(r.stdout)
            z += errors(rt.models(out, n), cams, rows)[2]
            if mode == "wand":
                got = float([l for l in notes if l.startswith("## wand")][0].split()[7])
                scores.append((got, true_score(cams, wand_pixels(path))))
        z = np.abs(np.array(z))
        rms = np.sqrt(np.mean(z * z))
        beyond = np.mean(z > 3) if len(z) else 1
        check(len(z) and beyond <= 0.01 and np.max(z) <= 4.5 and 0.85 <= rms <= 1.15,
              "%s, %s, %d cameras, 0.25 px, %d draws: the centres and rotations within 3 "
              "sigma (%.2f %% beyond, 0.27 %% for a normal error; largest %.2f), the sigmas "
              "honest (RMS of error / sigma %.3f over %d)" % (mode, lens, n, draws,
                                                               100 * beyond, np.max(z), rms,
                                                               len(z)))
        if scores:
            worst = max(abs(a / b - 1) for a, b in scores)
            check(worst <= 0.10, "wand score within 10 %% of the true cameras' on the same "
                  "pixels (worst %.1f %%; e.g. %.4f %% vs %.4f %%)" %
                  (100 * worst, scores[0][0], scores[0][1]))


def mrcal_calibrate(tmp, args, outdir):
    """mrcal-calibrate-cameras through mrcal_calibrate_seeded.py, on the
    problem dltcal solves: no regularization, outlier rejection or board
    warp."""
    os.makedirs(outdir, exist_ok=True)
    seeded = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                          "mrcal_calibrate_seeded.py")
    return subprocess.run(["/usr/bin/python3", seeded, "0", "--skip-regularization",
                           "--skip-outlier-rejection", "--skip-calobject-warp-solve",
                           "--outdir", outdir] + args, capture_output=True, text=True)


def projection_diff(a, b):
    """The largest distance between the projections of two models, over a
    grid of directions in the middle 80 % of the image (a's pinhole rays)."""
    la, ia = a.intrinsics()
    lb, ib = b.intrinsics()
    u, v = np.meshgrid(np.linspace(0.1, 0.9, 9) * rt.W, np.linspace(0.1, 0.9, 9) * rt.H)
    p = np.stack([(u.ravel() - ia[2]) / ia[0], (v.ravel() - ia[3]) / ia[1],
                  np.ones(u.size)], axis=1) * 2
    return np.max(np.linalg.norm(mrcal.project(p, la, ia) - mrcal.project(p, lb, ib), axis=1))


def test_mrcal(tmp):
    """Item 3."""
    n, lens = 3, "LENSMODEL_OPENCV5"
    cams, args = board_rig(tmp, np.random.default_rng(3000), n, lens, 0.25, frames=20)
    start = ["--imagersize", "1280", "1024", "--lensmodel", lens]
    r, out = calibrate(tmp, args + start + ["--focal-px", "1150", "--keep-outliers"])
    m = mrcal_calibrate(tmp, args + start + ["--focal", "1150"], os.path.join(tmp, "mrcal"))
    if r.returncode or m.returncode:
        check(False, "dltcal exits %d, mrcal-calibrate-cameras %d: %s" %
              (r.returncode, m.returncode, (r.stderr + m.stderr)[-400:]))
        return
    rows, _ = rt.summary(r.stdout)
    ours = rt.models(out, n)
    theirs = rt.models(os.path.join(tmp, "mrcal"), n)
    proj = max(projection_diff(a, b) for a, b in zip(ours, theirs))
    within = []
    for a, b, row in zip(ours[1:], theirs[1:], rows[1:]):
        Ra, Rb = (mrcal.R_from_r(x.extrinsics_rt_fromref()[:3]) for x in (a, b))
        Ca, Cb = (-R.T @ x.extrinsics_rt_fromref()[3:] for R, x in ((Ra, a), (Rb, b)))
        e = np.r_[mrcal.r_from_R(Rb.T @ Ra), Ca - Cb]
        s = np.array([float(row[k]) for k in ("sigma_rx", "sigma_ry", "sigma_rz", "sigma_Cx",
                                              "sigma_Cy", "sigma_Cz")])
        within.append(np.max(np.abs(e) / s))
    check(proj <= 0.01 and max(within) <= 1,
          "the same minimum as mrcal-calibrate-cameras (3 cameras, OPENCV5, 0.25 px): "
          "projections within %.2g px (0.01), extrinsics within %.2g of their sigma (1)" %
          (proj, max(within)))
    check_inputs(tmp, out, n)


def check_inputs(tmp, out, n):
    """The models' optimization_inputs, by mrcal's own code."""
    paths = [os.path.join(out, "camera-%d.cameramodel" % k) for k in range(n)]
    ms = [mrcal.cameramodel(p) for p in paths]
    inputs = ms[0].optimization_inputs()
    same = all(np.array_equal(m.optimization_inputs()["frames_rt_toref"],
                              inputs["frames_rt_toref"]) for m in ms)
    check(same and [m.icam_intrinsics() for m in ms] == list(range(n)) and
          all(np.array_equal(inputs["intrinsics"][k], ms[k].intrinsics()[1]) for k in range(n)),
          "every model holds the rig's optimization_inputs, icam_intrinsics its index and "
          "its own intrinsics")
    x0 = mrcal.optimizer_callback(**inputs, no_jacobian=True, no_factorization=True)[1]
    moved = dict(inputs)
    for k in ("intrinsics", "extrinsics_rt_fromref", "frames_rt_toref"):
        moved[k] = np.array(inputs[k])
    mrcal.optimize(**moved)
    x1 = mrcal.optimizer_callback(**moved, no_jacobian=True, no_factorization=True)[1]
    c0, c1 = float(x0 @ x0), float(x1 @ x1)
    check(c1 <= c0 and c0 - c1 <= 1e-6 * c0, "mrcal.optimize from the stored state: cost "
          "%.6f -> %.6f (less than 1e-6 relative: dltcal's minimum is mrcal's)" % (c0, c1))
    for tool, extra in (("mrcal-show-residuals", ["--histogram"]),
                        ("mrcal-show-projection-uncertainty", [])):
        png = os.path.join(tmp, tool + ".png")
        r = subprocess.run([tool] + extra + ["--hardcopy", png, paths[1]],
                           capture_output=True, text=True, env=dict(os.environ, DISPLAY=""))
        size = os.path.getsize(png) if os.path.exists(png) else 0
        check(r.returncode == 0 and size > 0, "%s --hardcopy on camera 1's model: exit %d, "
              "%d bytes%s" % (tool, r.returncode, size, r.stderr.strip()[-200:]))


def test_outputs(tmp):
    """Item 4: --dlt, --export, --residuals, dltcal plot residuals."""
    n = 3
    cams, args = board_rig(tmp, np.random.default_rng(4000), n, "LENSMODEL_PINHOLE", 0.25)
    dlt, res = os.path.join(tmp, "rig.csv"), os.path.join(tmp, "residuals.vnl")
    exports = ["anipose", "kalibr", "colmap", "opencv", "opencv-xml", "ros"]
    r, out = calibrate(tmp, args + ["--focal-px", "1150", "--imagersize", "1280", "1024",
                                    "--world", "board", "--dlt", dlt, "--pixels", "matlab",
                                    "--residuals", res] +
                       sum((["--export", e] for e in exports), []))
    check(r.returncode == 0, "board rig with --dlt, --export, --residuals: exit %d" %
          r.returncode)
    if r.returncode:
        return
    ms = rt.models(out, n)
    L = np.loadtxt(dlt, delimiter=",")
    worst = 0
    for k, m in enumerate(ms):
        fx, fy, cx, cy = m.intrinsics()[1]
        K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]])
        Rt = mrcal.Rt_from_rt(m.extrinsics_rt_fromref())
        P = np.array([[1, 0, 1], [0, 1, 1], [0, 0, 1]]) @ K @ np.hstack([Rt[:3], Rt[3:].T])
        want = (P / P[2, 3]).ravel()[:11]
        worst = max(worst, np.max(np.abs(L[:, k] - want) / np.max(np.abs(want))))
    check(worst <= 1e-12, "--dlt --pixels matlab: each column is K [R t] of its model, "
          "1-based, over P34 (worst %.1g relative)" % worst)
    names = ["calibration.toml", "camchain.yaml", "cameras.txt", "images.txt",
             "camera-0.yaml", "camera-2.xml", "camera-1-camera_info.yaml"]
    check(all(os.path.getsize(os.path.join(out, f)) > 0 for f in names),
          "--export: " + ", ".join(names))
    imported = os.path.join(tmp, "imported")
    os.makedirs(imported, exist_ok=True)
    i = subprocess.run([DLTCAL, "import", "--format", "anipose",
                        os.path.join(out, "calibration.toml"), "--outdir", imported],
                       capture_output=True, text=True)
    back = [mrcal.cameramodel(os.path.join(imported, f)) for f in sorted(os.listdir(imported))]
    check(i.returncode == 0 and len(back) == n and
          all(np.allclose(b.intrinsics()[1], m.intrinsics()[1], rtol=1e-15) and
              np.allclose(b.extrinsics_rt_fromref(), m.extrinsics_rt_fromref(), atol=1e-15)
              for b, m in zip(back, ms)),
          "--export anipose read back by dltcal import: the models' numbers exactly")
    rows, _ = rt.summary(r.stdout)
    lines = [l.split() for l in open(res) if not l.startswith("#")]
    rms = []
    for k in range(n):
        mine = np.array([[float(x[4]), float(x[5])] for x in lines
                         if x[0] == "camera-%d" % k and x[8] == "0"])
        rms.append(abs(np.sqrt(np.mean(np.sum(mine * mine, axis=1))) /
                       float(rows[k]["rms_px"]) - 1))
    nobs = sum(int(x["n"]) + int(x["outliers"]) for x in rows)
    check(len(lines) == nobs and max(rms) <= 1e-6,
          "--residuals: a row per observation (%d), each camera's rows give its rms_px "
          "(to %.1g)" % (len(lines), max(rms)))
    png = os.path.join(tmp, "residuals.png")
    p = subprocess.run([DLTCAL, "plot", "residuals", res, "-o", png], capture_output=True,
                       text=True)
    check(p.returncode == 0 and os.path.getsize(png) > 0,
          "dltcal plot residuals draws them (a panel per camera): exit %d" % p.returncode)
    # An --export file that cannot be put in place (a folder stands where
    # camchain.yaml goes): nothing of the rig is written, the models and
    # --residuals included (one batch).
    out = os.path.join(tmp, "out-blocked")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(os.path.join(out, "camchain.yaml"))
    p = rt.run(DLTCAL, args + ["--focal-px", "1150", "--imagersize", "1280", "1024",
                               "--residuals", os.path.join(tmp, "blocked.vnl"),
                               "--export", "kalibr", "--outdir", out], 2)
    left = sorted(set(os.listdir(out)) - {"camchain.yaml"})
    check(p.returncode == 2 and not left and "camchain.yaml" in p.stderr and
          not os.path.exists(os.path.join(tmp, "blocked.vnl")),
          "an --export file that cannot be written: exit %d, nothing else written (%s), "
          "says: %s" % (p.returncode, left or "nothing", p.stderr.strip()))
    full = os.path.join(tmp, "full.vnl")
    os.symlink("/dev/full", full)
    expect_failure(tmp, "--residuals that cannot be written (a link to /dev/full), refused "
                   "before the rig", args + ["--focal-px", "1150", "--imagersize", "1280",
                                            "1024", "--residuals", full], 2,
                   ["full.vnl: a character device"])


def frame_rig(tmp, rng, n=4):
    """A noise-free wand rig of known intrinsics (fx = fy), and its start."""
    cams = rt.cameras(rng, n, "LENSMODEL_OPENCV5")
    cams = [(l, np.r_[i[0], i[0], i[2:]], x) for l, i, x in cams]
    _, _, path = None, None, os.path.join(tmp, "wand.vnl")
    ends = rt.wand_frames(rng, 150, 0.5)
    open(path, "w").write(rt.tracks_text(cams, ends, 0, rng))
    return cams, model_args(tmp, cams) + ["--free", "none", "--wand-length", "0.5", path]


def tracks_file(tmp, name, cams, points, rng, pixels=None):
    path = os.path.join(tmp, name)
    open(path, "w").write(rt.tracks_text(cams, points, 0, rng, pixels))
    return path


def test_frame(tmp):
    """Item 5: each frame from its points, triangulated with the rig."""
    rng = np.random.default_rng(5000)
    cams, args = frame_rig(tmp, rng)
    n = len(cams)
    axes = tracks_file(tmp, "axes.vnl", cams, [[(0, 0, 0), (0.4, 0, 0), (0.1, 0.3, 0),
                                                (0.05, 0, 0.3)]], rng)
    dlt = os.path.join(tmp, "axes-dlt.csv")
    r, out = calibrate(tmp, args + ["--axes", axes, "--dlt", dlt])
    ee = max(np.max(np.abs(m.extrinsics_rt_fromref() - c[2]))
             for m, c in zip(rt.models(out, n), cams)) if r.returncode == 0 else -1
    check(r.returncode == 0 and 0 <= ee <= 1e-9, "--axes (4 axis points): the rig in the "
          "points' frame, the truth's, to %.1g (1e-9)" % ee)
    prof = np.loadtxt(os.path.join(tmp, "axes-dlt-profile.txt")) if r.returncode == 0 else []
    check(len(prof) == n and all(abs(p[1] - c[1][0]) <= 1e-9 * c[1][0] and
                                 abs(p[4] - c[1][2]) <= 1e-9 and abs(p[7] - c[1][4]) <= 1e-12
                                 for p, c in zip(prof, cams)),
          "--dlt with OPENCV5: the camera profile beside it (f, cx, k1 of each camera)")
    fewer_axes(tmp, rng, cams, args)
    floor = [[(x, 0.45, z) for x in (-0.5, 0, 0.5) for z in (-0.4, 0, 0.4)]]
    plane = tracks_file(tmp, "floor.vnl", cams, floor, rng)
    r, out = calibrate(tmp, args + ["--plane", plane])
    rows, notes = rt.summary(r.stdout) if r.returncode == 0 else ([], [])
    Cz = [float(x["Cz"]) for x in rows]
    line = [l for l in notes if l.startswith("## alignment plane")]
    check(r.returncode == 0 and len(Cz) == n and len(line) == 1 and
          float(line[0].split()[6]) <= 1e-9 and
          all(abs(z - (0.45 - rt_centre_y(c))) <= 1e-9 for z, c in zip(Cz, cams)),
          "--plane: z up from the floor towards the cameras, each camera's height above it "
          "(the floor's residual %s)" % (line[0].split()[6] if line else "-"))
    t = np.arange(0, 0.4, 0.01)
    fall = [[np.array([0.1, -0.3, 0.2]) + np.array([0.5, -1.0, 0.2]) * s +
             np.array([0, 9.81, 0]) * s * s / 2] for s in t]
    grav = tracks_file(tmp, "fall.vnl", cams, fall, rng)
    r, out = calibrate(tmp, args + ["--gravity", grav, "--fps", "100"])
    line = [l for l in r.stdout.splitlines() if l.startswith("## alignment gravity")]
    g = float(line[0].split()[14]) if line else -1
    rows, _ = rt.summary(r.stdout) if r.returncode == 0 else ([], [])
    up = all(abs(float(x["Cz"]) + rt_centre_y(c) - rt_centre_y(cams[0])) <= 1e-9
             for x, c in zip(rows, cams))
    check(r.returncode == 0 and abs(g - 9.81) <= 1e-6 and up and len(rows) == n,
          "--gravity --fps 100: z up against the fall, |g| %.6f m/s^2 (9.81)" % g)
    survey = [(0.3, 0.2, 0.1), (-0.3, 0.1, 0.2), (0.1, -0.3, -0.2), (-0.2, -0.2, 0.3),
              (0.25, 0.3, -0.3)]
    xyz = os.path.join(tmp, "survey.vnl")
    open(xyz, "w").write("# point X Y Z\n" + "".join("%d %.17g %.17g %.17g\n" % (i + 1, *p)
                                                    for i, p in enumerate(survey)))
    ref = tracks_file(tmp, "ref.vnl", cams, [survey], rng)
    r, out = calibrate(tmp, args + ["--reference", xyz, "--reference-tracks", ref])
    ee = max(np.max(np.abs(m.extrinsics_rt_fromref() - c[2]))
             for m, c in zip(rt.models(out, n), cams)) if r.returncode == 0 else -1
    line = [l for l in r.stdout.splitlines() if l.startswith("## alignment reference")]
    check(r.returncode == 0 and 0 <= ee <= 1e-9 and line and float(line[0].split()[6]) <= 1e-9,
          "--reference: the rig in the survey's frame to %.1g, the similarity's residual %s"
          % (ee, line[0].split()[6] if line else "-"))
    # point numbers that are none (1e30 was cast to a long: UBSan; 4.7 read
    # as 4), one surveyed twice, none at all: refused up front, by line
    for rows, says in ((["1e30 0 0 0.3"], "survey.vnl:7: point 1e+30"),
                       (["4.7 0 0 0.3"], "survey.vnl:7: point 4.7"),
                       (["4 0 0 0.3"], "point 4 is surveyed twice"), (None, "no surveyed")):
        text = "# point X Y Z\n" + ("".join("%d %.17g %.17g %.17g\n" % (i + 1, *p)
                                             for i, p in enumerate(survey)) +
                                     "".join(l + "\n" for l in rows) if rows else "")
        open(xyz, "w").write(text)
        expect_failure(tmp, "--reference, %s" % says, args + ["--reference", xyz,
                                                              "--reference-tracks", ref],
                       2, [says])


def fewer_axes(tmp, rng, cams, args):
    """--axes with 3 points (z = x cross y: the truth's frame) and with 1
    (the origin moved, camera 0's axes kept)."""
    n = len(cams)
    three = tracks_file(tmp, "axes3.vnl", cams, [[(0, 0, 0), (0.4, 0, 0), (0.1, 0.3, 0)]], rng)
    r, out = calibrate(tmp, args + ["--axes", three])
    ee = max(np.max(np.abs(m.extrinsics_rt_fromref() - c[2]))
             for m, c in zip(rt.models(out, n), cams)) if r.returncode == 0 else -1
    check(r.returncode == 0 and 0 <= ee <= 1e-9, "--axes (3 axis points: origin, +x, +y "
          "side): the truth's frame, right-handed, to %.1g (1e-9)" % ee)
    origin = np.array([0.1, -0.2, 0.3])
    one = tracks_file(tmp, "axes1.vnl", cams, [[origin]], rng)
    r, out = calibrate(tmp, args + ["--axes", one])
    R0 = mrcal.R_from_r(cams[0][2][:3])
    C0 = -R0.T @ cams[0][2][3:]
    ee = -1
    if r.returncode == 0:  # world = camera 0's axes, from the origin point
        ms = rt.models(out, n)
        ee = max(np.max(np.abs(mrcal.R_from_r(m.extrinsics_rt_fromref()[:3]) -
                               mrcal.R_from_r(c[2][:3]) @ R0.T)) +
                 np.max(np.abs(-mrcal.R_from_r(m.extrinsics_rt_fromref()[:3]).T @
                               m.extrinsics_rt_fromref()[3:] - R0 @ (-mrcal.R_from_r(
                                   c[2][:3]).T @ c[2][3:] - origin)))
                 for m, c in zip(ms, cams))
    check(r.returncode == 0 and 0 <= ee <= 1e-9, "--axes (1 point, the origin): camera 0's "
          "axes kept, the origin moved, to %.1g (1e-9)" % ee)
    # 2 points, the origin and +x: the truth's origin and x axis, turned
    # about x by some Q (the old y kept as near as it can be): each camera's
    # R is the truth's R Q and its t the truth's t.
    two = tracks_file(tmp, "axes2.vnl", cams, [[(0, 0, 0), (0.4, 0, 0)]], rng)
    r, out = calibrate(tmp, args + ["--axes", two])
    ee = -1
    if r.returncode == 0:
        ms = rt.models(out, n)
        Q = mrcal.R_from_r(cams[0][2][:3]).T @ mrcal.R_from_r(ms[0].extrinsics_rt_fromref()[:3])
        ee = np.max(np.abs(Q[:, 0] - [1, 0, 0])) + np.max(np.abs(Q[0, :] - [1, 0, 0]))
        for m, c in zip(ms, cams):
            rtm = m.extrinsics_rt_fromref()
            ee = max(ee, np.max(np.abs(mrcal.R_from_r(rtm[:3]) - mrcal.R_from_r(c[2][:3]) @ Q)),
                     np.max(np.abs(rtm[3:] - c[2][3:])))
    check(r.returncode == 0 and 0 <= ee <= 1e-9, "--axes (2 points, origin and +x): the "
          "truth's origin and x axis, one turn about x for every camera, to %.1g (1e-9)" % ee)
    # a fifth point was called "not triangulated"; points 7 to 9 of a
    # survey that the tracks lack, "too few points: the DLT needs ..."
    five = tracks_file(tmp, "axes5.vnl", cams, [[(0, 0, 0), (0.4, 0, 0), (0.1, 0.3, 0),
                                                 (0.05, 0, 0.3), (0.2, 0.2, 0.2)]], rng)
    expect_failure(tmp, "--axes with a fifth point", args + ["--axes", five], 1,
                   ["point 5 is none of the axis points"])
    xyz = os.path.join(tmp, "survey789.vnl")
    open(xyz, "w").write("# point X Y Z\n7 0 0 0\n8 0.4 0 0\n9 0 0.3 0\n")
    expect_failure(tmp, "--reference of points the tracks lack", args +
                   ["--reference", xyz, "--reference-tracks", three], 1,
                   ["0 of its 3 points are in the tracks and triangulated"])


def rt_centre_y(cam):
    """The y of a true camera's centre (the truth's y points down)."""
    R, t = mrcal.R_from_r(cam[2][:3]), cam[2][3:]
    return (-R.T @ t)[1]


def expect_failure(tmp, what, args, status, says):
    """A run that must fail with status, say each of says on stderr, and
    write no model."""
    r, out = calibrate(tmp, args, status)
    # nothing written: not even the --outdir the run made (it was left
    # behind empty)
    written = os.path.exists(out)
    missing = [x for x in says if x not in r.stderr]
    check(r.returncode == status and not missing and not written,
          "%s: exit %d, no model written, says: %s" %
          (what, r.returncode, r.stderr.strip().replace("\n", " / ")
           if not missing else "MISSING %s in %r" % (missing, r.stderr)))


def rows_where(text, keep):
    lines = text.splitlines()
    return "\n".join([lines[0]] + [l for l in lines[1:] if keep(l.split())]) + "\n"


def test_failures(tmp):
    """Item 6: each failure named; nothing written."""
    rng = np.random.default_rng(6000)
    n = 4
    cams = rt.cameras(rng, n, "LENSMODEL_PINHOLE")
    start = ["--focal-px", "1150", "--imagersize", "1280", "1024"]
    text, _ = rt.board_corners(cams, rt.board_poses(rng, 16, 10, 8, 0.05), 10, 8, 0.05, 0, rng)
    apart = os.path.join(tmp, "apart.vnl")
    open(apart, "w").write(rows_where(text, lambda f: (int(f[0][5:8]) < 8) ==
                                      (int(f[0].split("cam")[1][0]) < 2)))
    expect_failure(tmp, "boards: two groups of cameras", start + ["--corners-cache", apart] +
                   BOARD + globs(n), 1,
                   ["the cameras form 2 groups", "group 0: camera-0 camera-1; group 1: "
                    "camera-2 camera-3", "see 0 board instants together (1 with 4 corners "
                    "each joins them)"])
    ends = rt.wand_frames(rng, 200, 0.5)
    wand = rt.tracks_text(cams, ends, 0, rng)

    def tracks(name, keep):
        path = os.path.join(tmp, name)
        open(path, "w").write(rows_where(wand, keep))
        return path
    split = tracks("apart-wand.vnl", lambda f: (int(f[0]) <= 100) == (int(f[2]) <= 2))
    expect_failure(tmp, "wand: two groups of cameras", start + ["--wand-length", "0.5", split],
                   1, ["the cameras form 2 groups", "share 0 wand ends and points (a pair "
                       "needs 8"])
    few = tracks("few.vnl", lambda f: int(f[2]) != 3 or int(f[0]) <= 2)
    expect_failure(tmp, "a camera that sees the wand twice", start +
                   ["--wand-length", "0.5", few], 1,
                   ["camera-2 sees too few wand ends and points to be placed: at most 4 shared"])
    c = rng.uniform(-0.5, 0.5, (200, 3)) * (1, 1, 0)
    d = rng.normal(size=(200, 3)) * (1, 1, 0)
    d /= np.linalg.norm(d, axis=1)[:, None]
    flat = os.path.join(tmp, "flat.vnl")
    open(flat, "w").write(rt.tracks_text(cams, np.stack([c - d / 4, c + d / 4], axis=1), 0,
                                         rng))
    expect_failure(tmp, "a wand that never moves in depth", start +
                   ["--wand-length", "0.5", flat], 1,
                   ["camera-0 and camera-1: the 400 wand ends they share never move in depth"])
    expect_failure(tmp, "--wand-free: points all in one plane", start +
                   ["--wand-length", "0.5", flat, "--wand-free"], 1,
                   ["are all in a plane or on a line, and no other pair nor a resection "
                    "places them"])
    y_up = lambda q: (q[0] + 1, rt.H - q[1])  # noqa: E731  bottom-left, 1-based
    mirrored = tracks_file(tmp, "y-up.vnl", cams, ends, rng, y_up)
    axes = tracks_file(tmp, "y-up-axes.vnl", cams, [[(0, 0, 0), (0.4, 0, 0), (0.1, 0.3, 0),
                                                     (0.05, 0, 0.3)]], rng, y_up)
    expect_failure(tmp, "a y-up file read as y-down", start +
                   ["--wand-length", "0.5", mirrored, "--axes", axes], 1,
                   ["the +z point (4) is on the -z side", "the rig is mirrored, as a y-up "
                    "pixel file read as y-down makes it (--pixels bottom-left"])
    r, _ = calibrate(tmp, start + ["--wand-length", "0.5", mirrored, "--axes", axes,
                                   "--pixels", "bottom-left"])
    check(r.returncode == 0, "the same files with --pixels bottom-left: exit %d" % r.returncode)
    one = tracks("one-flipped.vnl", lambda f: True)
    lines = open(one).read().splitlines()
    open(one, "w").write("\n".join([lines[0]] + [
        " ".join(f[:4] + ["%.17g" % (rt.H - 1 - float(f[4]))]) if f[2] == "3" else l
        for l, f in ((l, l.split()) for l in lines[1:])]) + "\n")
    expect_failure(tmp, "one camera's pixels flipped", start + ["--wand-length", "0.5", one],
                   1, ["camera-2: its pixels are mirrored top to bottom against the "
                       "others': read as v' = H - 1 - v the rig fits", "no model written"])
    mirrored_boards(tmp, cams, text)
    noisy = tracks_file(tmp, "noisy.vnl", cams, ends, np.random.default_rng(1))
    open(noisy, "w").write(rt.tracks_text(cams, ends, 0.3, rng))
    expect_failure(tmp, "a refinement cut short (--max-iterations 2)", start +
                   ["--wand-length", "0.5", noisy, "--max-iterations", "2"], 1,
                   ["the bundle adjustment did not converge (2 steps", "no model written"])
    cli_failures(tmp, start, noisy, apart)
    # image names whose '*' matches more than 512 bytes: they matched no
    # camera's glob ('16 of 16 images match no camera's glob'), and each
    # step of '*' copied its whole run (quadratic; found by a hostile-input
    # review). The same cameras as with the short names.
    board = start + ["--corners-cache"]
    short = os.path.join(tmp, "short.vnl")
    open(short, "w").write(text)
    stem = "a" * 5000
    long_ = os.path.join(tmp, "long.vnl")
    open(long_, "w").write("\n".join(l if l.startswith("#") else "frame" + stem + l[5:]
                                     for l in text.splitlines()) + "\n")
    r1, out1 = calibrate(tmp, board + [short] + BOARD + globs(n))
    got1 = [m.extrinsics_rt_fromref() for m in rt.models(out1, n)] if r1.returncode == 0 else []
    r2, out2 = calibrate(tmp, board + [long_] + BOARD + globs(n))
    got2 = [m.extrinsics_rt_fromref() for m in rt.models(out2, n)] if r2.returncode == 0 else []
    check(r1.returncode == 0 and r2.returncode == 0 and len(got2) == n and
          all(np.array_equal(a, b) for a, b in zip(got1, got2)),
          "names of 5000 bytes and more matched by the globs: exit %d, the same %d cameras"
          % (r2.returncode, len(got2)))


def mirrored_boards(tmp, cams, text):
    """Known intrinsics (--free none) and one camera's corners mirrored
    top to bottom: the rig converges, far from the pixels (5 to 15 px),
    and the camera is named; of two, either."""
    lines = text.splitlines()
    for n, flip in ((4, 3), (2, 1)):
        path = os.path.join(tmp, "mirrored-%d.vnl" % n)
        rows = [l.split() for l in lines[1:]]
        open(path, "w").write("\n".join([lines[0]] + [
            " ".join([f[0], f[1], "%.17g" % (rt.H - 1 - float(f[2])), f[3]])
            if f[0].endswith("cam%d.png" % flip) else " ".join(f)
            for f in rows if int(f[0].split("cam")[1][0]) < n]) + "\n")
        who = ("camera-3 (%s): its" % os.path.join(tmp, "start3.cameramodel")
               if n == 4 else "camera-0 (")
        expect_failure(tmp, "%d cameras, known intrinsics, camera %d's corners mirrored" %
                       (n, flip), model_args(tmp, cams[:n]) +
                       ["--free", "none", "--corners-cache", path] + BOARD + globs(n), 1,
                       [who, "pixels are mirrored top to bottom against the others'"] +
                       (["or camera-1 (", "one's pixels"] if n == 2 else []))


def cli_failures(tmp, start, tracks, corners):
    """Arguments and files refused before anything is computed (exit 2)."""
    board = ["--corners-cache", corners] + BOARD
    expect_failure(tmp, "an output that is an input", start +
                   ["--wand-length", "0.5", tracks, "--residuals", tracks], 2,
                   [tracks, "WANDTRACKS"])
    # outputs that cannot be written, refused before the solve (they ran it
    # first, and --residuals - wrote the residuals to standard output
    # before a later failure; found by a hostile-input review)
    folder = os.path.join(tmp, "a-folder")
    os.makedirs(folder, exist_ok=True)
    r = rt.run(DLTCAL, start + ["--wand-length", "0.5", tracks, "--outdir", tracks], 2)
    check(r.returncode == 2 and "not a folder" in r.stderr,
          "--outdir a file: exit %d, says: %s" % (r.returncode, r.stderr.strip()))
    for what, extra, says in (
            ("--residuals a folder", ["--residuals", folder], "a directory: dltcal writes"),
            ("--residuals in no folder", ["--residuals", os.path.join(tmp, "no", "r.vnl")],
             "there is no folder"),
            ("--residuals /dev/null", ["--residuals", "/dev/null"], "a character device"),
            ("--residuals -", ["--residuals", "-"], "standard output holds the summary")):
        expect_failure(tmp, what, start + ["--wand-length", "0.5", tracks] + extra, 2, [says])
    expect_failure(tmp, "two globs that match one image", start + board +
                   ["frame*-cam0.png", "frame*.png"], 2,
                   ["matches the globs of camera 0 ('frame*-cam0.png') and camera 1"])
    expect_failure(tmp, "--models naming fewer cameras than the globs",
                   ["--models", os.path.join(tmp, "start0.cameramodel")] + board + globs(4), 2,
                   ["--models names 1 cameras, the globs 4"])
    expect_failure(tmp, "no starting intrinsics", board + globs(4), 2,
                   ["give the starting intrinsics"])
    expect_failure(tmp, "--kalibr of a lens it lacks", start + board + globs(4) +
                   ["--lensmodel", "LENSMODEL_OPENCV5", "--export", "kalibr"], 2,
                   ["kalibr", "LENSMODEL_OPENCV5"])
    expect_failure(tmp, "--dlt in camera 0's frame", start + board + globs(4) +
                   ["--dlt", os.path.join(tmp, "x.csv")], 2,
                   ["the world's origin would be camera 0's centre", "give --world board"])


def board_observations(rng, cams):
    """A noise-free board rig: the corners' text, the observations (frame,
    camera, corner, u, v) and the board's poses rt_ref_board."""
    poses = rt.board_poses(rng, 12, 10, 8, 0.05)
    text, obs = rt.board_corners(cams, poses, 10, 8, 0.05, 0, rng)
    return text, obs, poses


def exact(tmp, what, args, cams):
    """The run gives the true rig back (1e-9)."""
    r, out = calibrate(tmp, args)
    if r.returncode:
        check(False, "%s: exit %d: %s" % (what, r.returncode, r.stderr[-300:]))
        return
    rows, _ = rt.summary(r.stdout)
    ei, ee, _ = errors(rt.models(out, len(cams)), cams, rows)
    check(ei <= 1e-9 and ee <= 1e-9, "%s: the rig back to %.1g (intrinsics), %.1g (poses)" %
          (what, ei, ee))


def test_inputs(tmp):
    """Each input kind, noise-free: the profile, globs with ? and [ ], a
    points file, AprilTag detections of a tag grid, an xypts.csv in a y-up
    convention, background points."""
    rng = np.random.default_rng(7000)
    n = 3
    cams = rt.cameras(rng, n, "LENSMODEL_OPENCV5")
    text, obs, poses = board_observations(rng, cams)
    corners = os.path.join(tmp, "corners.vnl")
    open(corners, "w").write(text)
    prof = os.path.join(tmp, "profile.txt")
    with open(prof, "w") as f:  # cam# f w h cx cy AR k1 k2 t1 t2 k3, matlab's pixels
        for k, (_, i, _) in enumerate(cams):
            f.write("%d %.17g %d %d %.17g %.17g %.17g %s\n" % (
                k + 1, i[0], rt.W, rt.H, i[2] + 1, i[3] + 1, i[1] / i[0],
                " ".join("%.17g" % x for x in i[4:])))
    board = ["--corners-cache", corners] + BOARD
    exact(tmp, "--profile (easyWand's rows, --pixels matlab), globs with ? and [ ]",
          ["--profile", prof, "--pixels", "matlab"] + board +
          ["frame???-cam[0].png", "frame*-cam1.png", "frame*-cam[2-2].png"], cams)
    points = os.path.join(tmp, "points.vnl")
    with open(points, "w") as f:
        f.write("# image X Y Z u v\n")
        for fr, k, c, u, v in obs:
            f.write("frame%03d-cam%d.png %.17g %.17g 0 %.17g %.17g\n" %
                    (fr, k, 0.05 * (c % 10) + 1, 0.05 * (c // 10) - 2, u, v))
    start = ["--focal-px", "1150", "--imagersize", "1280", "1024", "--lensmodel",
             "LENSMODEL_OPENCV5"]
    exact(tmp, "--points (a board's points, off the origin)", start + ["--points", points] +
          globs(n), cams)
    first = min(f for f, _, _, _, _ in obs)
    Rb, tb = mrcal.R_from_r(poses[first][:3]), poses[first][3:]
    o = np.array([1.0, -2.0, 0])
    in_board = [(l, i, np.r_[mrcal.r_from_R(mrcal.R_from_r(x[:3]) @ Rb),
                             mrcal.R_from_r(x[:3]) @ (tb - Rb @ o) + x[3:]])
                for l, i, x in cams]
    r, out = calibrate(tmp, start + ["--points", points, "--world", "board"] + globs(n))
    ee = max(np.max(np.abs(m.extrinsics_rt_fromref() - c[2]))
             for m, c in zip(rt.models(out, n), in_board)) if r.returncode == 0 else -1
    check(r.returncode == 0 and 0 <= ee <= 1e-9, "--world board: the rig in the points "
          "file's own board frame at the first instant, to %.1g" % ee)
    layout, dets = os.path.join(tmp, "layout.vnl"), os.path.join(tmp, "detections.vnl")
    with open(layout, "w") as f:
        f.write("# tag_id corner X Y Z\n")
        for c in range(80):
            x, y = 0.05 * (c % 10), 0.05 * (c // 10)
            for j, (dx, dy) in enumerate(((0, 0), (0.02, 0), (0.02, 0.02), (0, 0.02))):
                f.write("%d %d %.17g %.17g 0\n" % (c, j, x + dx, y + dy))
    by_image = {}
    for fr, k, c, u, v in obs:
        by_image.setdefault("frame%03d-cam%d.png" % (fr, k), []).append((c, u, v))
    with open(dets, "w") as f:
        f.write("# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt\n")
        for name, tags in sorted(by_image.items()):
            f.write("%s %d" % (name, len(tags)) + " -" * 13 + "\n")
            for c, u, v in tags:  # corner 0 where the board's corner is; the others near
                f.write("%s - 0 100 %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g "
                        "%.17g\n" % (name, c, u + 5, v + 5, u, v, u + 10, v, u + 10, v + 10,
                                     u, v + 10))
    exact(tmp, "--target with --detections (a tag grid's corners 0, --mrcal-pixels)",
          start + ["--target", layout, "--detections", dets, "--mrcal-pixels"] + globs(n), cams)
    wcams = rt.cameras(rng, 4, "LENSMODEL_PINHOLE")
    ends = rt.wand_frames(rng, 150, 0.5)
    xypts = os.path.join(tmp, "wand_xypts.csv")
    with open(xypts, "w") as f:  # DLTdv 5-7: 1-based, origin bottom-left
        f.write(",".join("pt%d_cam%d_%s" % (p + 1, k + 1, a) for p in range(2)
                         for k in range(4) for a in "XY") + "\n")
        for pair in ends:
            row = []
            for p in range(2):
                for cam in wcams:
                    q, inside = rt.project(cam, pair[p])
                    row += ["%.17g" % (q[0] + 1), "%.17g" % (rt.H - q[1])] if inside \
                        else ["NaN", "NaN"]
            f.write(",".join(row) + "\n")
    background = tracks_file(tmp, "background.vnl", wcams,
                             [rng.uniform(-0.5, 0.5, (5, 3)) for _ in range(3)], rng,
                             lambda q: (q[0] + 1, rt.H - q[1]))
    wfree = tracks_file(tmp, "wand-free.vnl", wcams, ends, rng)
    r, out = calibrate(tmp, model_args(tmp, wcams) + ["--free", "none", "--wand-free",
                                                      "--wand-length", "0.5", wfree])
    ee = max(np.max(np.abs(m.extrinsics_rt_fromref() - rt.relative(c[2], wcams[0][2])))
             for m, c in zip(rt.models(out, 4), wcams)) if r.returncode == 0 else -1
    scale = [l for l in r.stdout.splitlines() if l.startswith("## scale")]
    check(r.returncode == 0 and 0 <= ee <= 1e-9 and len(scale) == 1,
          "--wand-free: the ends as points, the rig scaled by the median wand length "
          "afterwards (%s), back to %.1g" % (scale[0].split()[2].rstrip(":") if scale else "-", ee))
    exact(tmp, "wand in an xypts.csv (--pixels bottom-left, DLTdv 5-7), --background points, "
          "one --focal-px per camera", ["--focal-px", "1100,1150,1200,1250", "--imagersize",
                                        "1280", "1024", "--pixels", "bottom-left",
                                        "--wand-length", "0.5", xypts, "--background",
                                        background], wcams)
    dlc = deeplabcut_files(tmp, wcams, ends, rng)
    exact(tmp, "wand in DeepLabCut's CSV (a file per camera, frames from 0), "
          "--min-likelihood 0.5 leaving out the wrong points of likelihood 0.1",
          model_args(tmp, wcams) + ["--free", "none", "--wand-length", "0.5", ",".join(dlc),
                                    "--min-likelihood", "0.5"], wcams)
    exact(tmp, "wand in DeepLabCut's CSV without --min-likelihood: the start passes over "
          "the wrong points of every 7th frame (robust pairs and resections), the cut takes "
          "them", model_args(tmp, wcams) + ["--free", "none", "--wand-length", "0.5",
                                             ",".join(dlc)], wcams)
    expect_failure(tmp, "DeepLabCut's CSV of 3 cameras for 4", model_args(tmp, wcams) +
                   ["--wand-length", "0.5", ",".join(dlc[:3])], 2,
                   ["3 files for 4 cameras: DeepLabCut's CSV is a file per camera"])


def deeplabcut_files(tmp, cams, ends, rng, every=7):
    """The wand's ends as DeepLabCut's CSV of each camera (frames from 0,
    body parts end1 and end2); every 7th (every) frame's end1 a wrong point
    of likelihood 0.1."""
    paths = []
    for k, cam in enumerate(cams):
        rows = ["scorer" + ",dlc" * 6, "bodyparts,end1,end1,end1,end2,end2,end2",
                "coords" + ",x,y,likelihood" * 2]
        for f, pair in enumerate(ends):
            row = [str(f)]
            for p in range(2):
                q, inside = rt.project(cam, pair[p])
                if f % every == 3 and p == 0:
                    row += ["%.17g" % x for x in rng.uniform(0, 1000, 2)] + ["0.1"]
                else:
                    row += ["%.17g" % q[0], "%.17g" % q[1], "0.95"] if inside else ["", "", ""]
            rows.append(",".join(row))
        paths.append(os.path.join(tmp, "cam%d-DLC.csv" % k))
        open(paths[-1], "w").write("\n".join(rows) + "\n")
    return paths


def test_wrong_points(tmp):
    """A tracker's wrong points, not left out: one end of every 10th frame a
    random pixel in each camera (4 pinhole cameras, 150 frames, noise-free).
    The start poses the pairs robustly and resects again without the marks
    far off; the cut takes the rest: the true rig back. (With the
    resections taking every mark this one did not converge.)"""
    rng = np.random.default_rng(7)
    cams = rt.cameras(rng, 4, "LENSMODEL_PINHOLE")
    ends = rt.wand_frames(rng, 150, 0.5)
    dlc = deeplabcut_files(tmp, cams, ends, rng, every=10)
    exact(tmp, "a wrong end in every 10th frame, not left out", model_args(tmp, cams) +
          ["--free", "none", "--wand-length", "0.5", ",".join(dlc)], cams)


def test_rendered(tmp):
    """--target without --detections: the tags detected in images that
    dltcal-render draws of a tag board at 5 instants, seen by 2 cameras
    (the image sizes from the images): within 3 sigma of the truth."""
    rng = np.random.default_rng(8)
    cams = rt.cameras(rng, 2, "LENSMODEL_PINHOLE", spread_deg=20)
    layout = os.path.join(tmp, "tags.vnl")
    with open(layout, "w") as f:  # as printed: x right, y up; corner 0 bottom-left
        f.write("# tag_id corner X Y Z\n")
        for c in range(30):
            x, y = 0.06 * (c % 6), 0.06 * (c // 6)
            for j, (dx, dy) in enumerate(((0, 0), (1, 0), (1, 1), (0, 1))):
                f.write("%d %d %.17g %.17g 0\n" % (c, j, x + 0.045 * dx, y + 0.045 * dy))
    face = mrcal.R_from_r(np.array([np.pi, 0, 0]))  # the printed face towards the cameras
    centre = np.array([0.1725, 0.1425, 0])
    model = os.path.join(tmp, "render.cameramodel")
    for fr in range(5):
        R = mrcal.R_from_r(np.radians(rng.uniform(-25, 25, 3)) * (1, 1, 0.3)) @ face
        t = rng.uniform([-0.2, -0.15, -0.2], [0.2, 0.15, 0.2]) - R @ centre
        for k, (lens, intr, x) in enumerate(cams):
            rt.write_models([(lens, intr, mrcal.compose_rt(x, np.r_[mrcal.r_from_R(R), t]))],
                            [model])
            subprocess.run([os.path.join(BUILD, "dltcal-render"), "--layout", layout,
                            "--model", model, "-o",
                            os.path.join(tmp, "frame%03d-cam%d.pgm" % (fr, k))], check=True)
    r, out = calibrate(tmp, ["--focal-px", "1150", "--target", layout] +
                       [os.path.join(tmp, "frame*-cam%d.pgm" % k) for k in range(2)])
    if r.returncode:
        check(False, "rendered tag board, --target: exit %d: %s" % (r.returncode, r.stderr))
        return
    rows, _ = rt.summary(r.stdout)
    ms = rt.models(out, 2)
    z = []
    for m, c, row in zip(ms, cams, rows):
        z += [abs(m.intrinsics()[1][j] - c[1][j]) / float(row[k])
              for j, k in enumerate(("sigma_fx", "sigma_fy", "sigma_cx", "sigma_cy"))]
    _, _, zp = errors(ms, cams, rows)
    z += [abs(x) for x in zp]
    check(max(z) <= 3 and all(list(m.imagersize()) == [rt.W, rt.H] for m in ms),
          "rendered tag board, --target detecting the images: intrinsics and pose within "
          "%.2f sigma of the truth (3), the image sizes the images' (RMS %s px)" %
          (max(z), rows[0]["rms_px"]))


DATA = os.environ.get("DLTCAL_DATA", "../shared/data")


def data(rel):
    """A data set's folder: its copy in tests/data when the tree has one
    (licensed sets are copied there), else in the data directory."""
    here = os.path.join("tests", "data", rel)
    return here if os.path.exists(here) else os.path.join(DATA, rel)


def have(rel, what):
    """Whether the data set is there; else a SKIP line (a FAIL with
    DLTCAL_REQUIRE_DATA=1)."""
    if os.path.exists(data(rel)):
        return True
    if os.environ.get("DLTCAL_REQUIRE_DATA") == "1":
        check(False, "%s: %s not found" % (what, os.path.join(DATA, rel)))
    else:
        print("SKIP calibrate-rig: %s not found (%s)" % (os.path.join(DATA, rel), what))
    return False


def per_camera_rms(inputs, n):
    """Each camera's RMS, sqrt(sum(x^2) / used), from mrcal's residuals."""
    x = mrcal.optimizer_callback(**inputs, no_jacobian=True, no_factorization=True)[1]
    nobs, h, w = inputs["observations_board"].shape[:3]
    xb = x[:nobs * h * w * 2].reshape(nobs, h * w * 2)
    used = inputs["observations_board"][..., 2].reshape(nobs, h * w) > 0
    cam = inputs["indices_frame_camintrinsics_camextrinsics"][:, 1]
    return np.array([np.sqrt(np.sum(xb[cam == k] ** 2) / np.sum(used[cam == k]))
                     for k in range(n)])


def reference_rms(inputs, refs):
    """The reference cameras' residuals on the same observations: their
    intrinsics and poses (from camera 0's) held, the boards refitted by
    mrcal.optimize."""
    ref = dict(inputs)
    r0 = refs[0].extrinsics_rt_fromref()
    ref["extrinsics_rt_fromref"] = np.array([mrcal.compose_rt(r.extrinsics_rt_fromref(),
                                                              mrcal.invert_rt(r0))
                                             for r in refs[1:]])
    ref["intrinsics"] = np.array([r.intrinsics()[1] for r in refs])
    ref["frames_rt_toref"] = np.array(inputs["frames_rt_toref"])
    for k in ("do_optimize_intrinsics_core", "do_optimize_intrinsics_distortions",
              "do_optimize_extrinsics"):
        ref[k] = False
    mrcal.optimize(**ref)
    return per_camera_rms(ref, len(refs)), ref["extrinsics_rt_fromref"]


def pose_diff(a, b):
    """Degrees and distance between two poses rt_cam_cam0."""
    Ra, Rb = mrcal.R_from_r(a[:3]), mrcal.R_from_r(b[:3])
    return (np.degrees(np.linalg.norm(mrcal.r_from_R(Ra @ Rb.T))),
            np.linalg.norm(Ra.T @ a[3:] - Rb.T @ b[3:]))


def compare_real(tmp, name, args, refs):
    n = len(refs)
    r, out = calibrate(tmp, args + ["--keep-outliers"])
    if r.returncode:
        check(False, "%s: exit %d: %s" % (name, r.returncode, r.stderr[-300:]))
        return
    ms = rt.models(out, n)
    ours = per_camera_rms(ms[0].optimization_inputs(), n)
    theirs, ext = reference_rms(ms[0].optimization_inputs(), refs)
    diffs = [pose_diff(m.extrinsics_rt_fromref(), e) for m, e in zip(ms[1:], ext)]
    check(np.all(ours <= theirs * (1 + 1e-9)),
          "%s: each camera's RMS no worse than the reference's on the same observations "
          "(%s px against %s px); poses %s from the reference's" %
          (name, " ".join("%.4f" % x for x in ours), " ".join("%.4f" % x for x in theirs),
           ", ".join("%.3f deg %.4f" % d for d in diffs)))


def test_real(tmp):
    """Real data: mrcal's 2-camera board set, caliscope's 4-camera session."""
    if have("mrcal-2cam-board", "mrcal's 2-camera test set"):
        d = data("mrcal-2cam-board")
        models = [os.path.join(d, "cam%d.opencv8.cameramodel" % k) for k in range(2)]
        compare_real(tmp, "mrcal-2cam-board (OPENCV8, 3 frames)",
                     ["--models", ",".join(models), "--corners-cache",
                      os.path.join(d, "synthetic-board-observations.vnl"), "--object-spacing",
                      "0.1", "--object-width-n", "10", "frame*-cam0.xxx", "frame*-cam1.xxx"],
                     [mrcal.cameramodel(m) for m in models])
    if have("caliscope-4cam", "caliscope's 4-camera session"):
        import tomllib
        d = data("caliscope-4cam")
        cams = tomllib.load(open(os.path.join(d, "camera_array.toml"), "rb"))["cameras"]
        refs, paths = [], []
        for k in range(4):
            c = cams[str(k)]
            K = np.array(c["matrix"])
            refs.append(("LENSMODEL_OPENCV5", np.r_[K[0, 0], K[1, 1], K[0, 2], K[1, 2],
                                                   c["distortions"]],
                         np.r_[mrcal.r_from_R(np.array(c["rotation"])), c["translation"]]))
            paths.append(os.path.join(tmp, "caliscope%d.cameramodel" % k))
        rt.write_models(refs, paths, sizes=cams["0"]["size"])
        compare_real(tmp, "caliscope-4cam (its intrinsics held: --free none)",
                     ["--models", ",".join(paths), "--free", "none", "--caliscope",
                      os.path.join(d, "calibration/extrinsic/xy.csv")],
                     [mrcal.cameramodel(p) for p in paths])
        # a row given twice: named by file and line (it was by the image
        # and line alone; found by a hostile-input review)
        rows = open(os.path.join(d, "calibration/extrinsic/xy.csv")).read().splitlines()
        dup = os.path.join(tmp, "xy.csv")
        open(dup, "w").write("\n".join(rows[:3] + [rows[2]] + rows[3:]) + "\n")
        expect_failure(tmp, "a caliscope row given twice", ["--models", ",".join(paths),
                                                            "--free", "none", "--caliscope",
                                                            dup], 2,
                       ["xy.csv:4: a board point seen before in this image"])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        test_exact(tmp)
        test_noise(tmp)
        test_mrcal(tmp)
        test_outputs(tmp)
        test_frame(tmp)
        test_failures(tmp)
        test_inputs(tmp)
        test_wrong_points(tmp)
        test_rendered(tmp)
        test_real(tmp)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
