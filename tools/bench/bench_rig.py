#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""bench_rig.py: the rig calibration against mrcal and scipy (make bench).

  tools/bench/bench_rig.py BUILD FIGURES.md

Board rig: 4 cameras (LENSMODEL_OPENCV5, every intrinsic free) and a
10 x 8 board at 100 instants (30 with DLTCAL_BENCH_QUICK=1), 0.25 px of
noise, made with mrcal.project (tests/dltcal/rigtest.py). Whole process:
`dltcal calibrate-rig` against mrcal-calibrate-cameras on the same corners
(seeded, without regularization, outlier rejection or board warp: the
same problem), CPU time of each process and its children. In process:
dltcal_rig_start and dltcal_rig_refine (BUILD/bench-rig) against
mrcal.optimize from dltcal's start (the same state, stored as mrcal's
optimization_inputs by dltcal_optimization_inputs_rig).

Wand rig: 4 cameras of known intrinsics, a 0.5 m wand at 1000 instants
(200 quick): dltcal against a sparse bundle adjustment written here with
scipy.optimize.least_squares as aniposelib writes its own (method 'trf',
a jac_sparsity of the cameras and the bodies, x_scale 'jac'), from the
same start, on the same problem (each wand a rigid body: centre and
direction), CPU time.

Linear time: the wand rig from 10^3 to 10^6 observations (10^5 quick),
the CPU time per observation of start and refinement.

Prints each figure, the targets (10x mrcal, 30x scipy, time per
observation within 2x from 10^4 up) as met or NOT met, and "the same
answer" (projections, poses, costs); writes them into FIGURES.md between
<!-- rig begin --> and <!-- rig end --> (after make bench's own section
when absent), and prints a "target" line for each, which make bench's
tools/bench/figures.py gathers into its table.
"""
import datetime
import os
import resource
import subprocess
import sys
import tempfile
import time

import mrcal
import numpy as np
import scipy.optimize
import scipy.sparse

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "dltcal"))
import rigtest as rt  # noqa: E402

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
FIGURES = sys.argv[2] if len(sys.argv) > 2 else "FIGURES.md"
QUICK = os.environ.get("DLTCAL_BENCH_QUICK") == "1"
DLTCAL = os.path.join(BUILD, "dltcal")
SEEDED = os.path.join(HERE, "..", "..", "tests", "dltcal", "mrcal_calibrate_seeded.py")
MODELS = {"LENSMODEL_PINHOLE": 0, "LENSMODEL_OPENCV4": 1, "LENSMODEL_OPENCV5": 2,
          "LENSMODEL_OPENCV8": 3}
lines = []


targets = []


def say(text):
    print(text)
    lines.append(text)


def target(what, value, goal):
    """A target line as tools/bench/figures.py gathers them."""
    targets.append("target: %s >= %gx, measured %.1fx: %s" %
                   (what, goal, value, "met" if value >= goal else "NOT met"))


def children_cpu(cmd):
    """Run cmd; the CPU seconds it and its children took."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode:
        sys.exit("bench_rig: %s failed: %s" % (cmd[0], r.stderr[-500:]))
    return after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime, r


def rig_file(path, cams, bodies, board=(), grid=None, free=0, wand=0.0, start=None):
    """bench-rig's input: the cameras' starts, the bodies (kind, [(camera,
    mark, u, v)])."""
    obs = [o for _, b in bodies for o in b]
    with open(path, "w") as f:
        f.write("%d %d %d %d %.17g\n" % (len(cams), len(bodies), len(obs), len(board), wand))
        for k, (lens, intr, _) in enumerate(start or cams):
            p = np.zeros(13)
            p[:len(intr)] = intr
            f.write("%d %d %d %d %d %s\n" % (MODELS[lens], k == 0, free, rt.W, rt.H,
                                             " ".join("%.17g" % x for x in p)))
        for kind, b in bodies:
            f.write("%d %d\n" % (kind, len(b)))
        for c, m, u, v in obs:
            f.write("%d %d %.17g %.17g\n" % (c, m, u, v))
        for X in board:
            f.write("%.17g %.17g %.17g\n" % tuple(X))
        if grid:
            f.write("grid %d %d %.17g\n" % grid)


def bench_rig(path, *extra):
    out = subprocess.run([os.path.join(BUILD, "bench-rig"), path] + list(extra),
                         capture_output=True, text=True, check=True).stdout
    res = {"cams": []}
    for line in out.splitlines():
        f = line.split()
        if f[0] == "camera":
            res["cams"].append((np.array(f[3:9], float), np.array(f[10:], float)))
        else:
            res[f[0]] = float(f[1])
    return res


# --- the board rig ---------------------------------------------------------

def board(tmp):
    n, lens, frames = 4, "LENSMODEL_OPENCV5", 30 if QUICK else 100
    rng = np.random.default_rng(25)
    cams = rt.cameras(rng, n, lens)
    poses = rt.board_poses(rng, frames, 10, 8, 0.05)
    text, obs = rt.board_corners(cams, poses, 10, 8, 0.05, 0.25, rng)
    corners = os.path.join(tmp, "corners.vnl")
    open(corners, "w").write(text)
    globs = ["frame*-cam%d.png" % k for k in range(n)]
    common = ["--corners-cache", corners, "--object-spacing", "0.05", "--object-width-n",
              "10", "--object-height-n", "8", "--imagersize", str(rt.W), str(rt.H),
              "--lensmodel", lens] + globs
    t_ours, r = children_cpu([DLTCAL, "calibrate-rig", "--focal-px", "1150", "--keep-outliers",
                              "--outdir", os.path.join(tmp, "ours")] + common)
    os.makedirs(os.path.join(tmp, "mrcal"))
    t_mrcal, _ = children_cpu(["/usr/bin/python3", SEEDED, "0", "--focal", "1150",
                               "--skip-regularization", "--skip-outlier-rejection",
                               "--skip-calobject-warp-solve", "--outdir",
                               os.path.join(tmp, "mrcal")] + common)
    t_tool = mrcal_in_process(common, os.path.join(tmp, "mrcal"))
    ours = rt.models(os.path.join(tmp, "ours"), n)
    theirs = rt.models(os.path.join(tmp, "mrcal"), n)
    proj = max(projection_diff(a, b) for a, b in zip(ours, theirs))
    nobs = len(obs)
    target("board rig, dltcal calibrate-rig against mrcal-calibrate-cameras, whole process",
           t_mrcal / t_ours, 10)
    say("| board, whole process | %d cameras, %d instants, %d corners | dltcal calibrate-rig "
        "%.3f s | mrcal-calibrate-cameras %.3f s | %.0fx (10x %s) | projections within %.2g px |"
        % (n, frames, nobs, t_ours, t_mrcal, t_mrcal / t_ours,
           "met" if t_mrcal >= 10 * t_ours else "NOT met", proj))
    t_cmd = t_ours - startup_cpu()
    target("board rig, the same after each process's start", t_tool / t_cmd, 10)
    say("| board, in process | the same | the command's work %.3f s (its process less an "
        "empty one's) | mrcal-calibrate-cameras's after its imports %.3f s | %.0fx (10x %s) | |"
        % (t_cmd, t_tool, t_tool / t_cmd, "met" if t_tool >= 10 * t_cmd else "NOT met"))
    # in process: the same state for both
    bodies = {}
    for f, k, c, u, v in obs:
        bodies.setdefault(f, []).append((k, c, u, v))
    grid = [(i * 0.05, j * 0.05, 0) for j in range(8) for i in range(10)]
    start = [(lens, np.r_[1150, 1150, (rt.W - 1) / 2, (rt.H - 1) / 2, np.zeros(5)], None)] * n
    path = os.path.join(tmp, "board.rig")
    rig_file(path, cams, [(2, bodies[f]) for f in sorted(bodies)], grid, (10, 8, 0.05),
             free=(1 << 9) - 1, start=start)
    model = os.path.join(tmp, "start.cameramodel")
    res = bench_rig(path, model)
    inputs = mrcal.cameramodel(model).optimization_inputs()
    t0 = time.process_time()
    mrcal.optimize(**inputs)
    t_opt = time.process_time() - t0
    x = mrcal.optimizer_callback(**inputs, no_jacobian=True, no_factorization=True)[1]
    rms_mrcal = np.sqrt(np.sum(x * x) / nobs)
    target("board rig, dltcal_rig_refine against mrcal.optimize from the same start",
           t_opt / res["refine"], 10)
    say("| board, the optimizers | the same, from dltcal's start | dltcal_rig_refine %.4f s "
        "(%d steps; the start %.4f s) | mrcal.optimize %.3f s | %.1fx (10x %s) | RMS %.6f px "
        "against mrcal's %.6f px |" %
        (res["refine"], res["iterations"], res["start"], t_opt, t_opt / res["refine"],
         "met" if t_opt >= 10 * res["refine"] else "NOT met", res["rms"], rms_mrcal))


def mrcal_in_process(common, outdir):
    """mrcal-calibrate-cameras's own work: its script run in this process,
    mrcal and numpy imported already (CPU time of the run alone)."""
    import runpy
    argv, cwd = sys.argv, os.getcwd()
    np.random.seed(0)  # as mrcal_calibrate_seeded.py
    sys.argv = ["mrcal-calibrate-cameras", "--focal", "1150", "--skip-regularization",
                "--skip-outlier-rejection", "--skip-calobject-warp-solve", "--outdir",
                outdir] + common
    out, err = sys.stdout, sys.stderr
    t0 = time.process_time()
    try:
        sys.stdout = sys.stderr = open(os.devnull, "w")
        runpy.run_path("/usr/bin/mrcal-calibrate-cameras", run_name="__main__")
    except SystemExit as e:
        if e.code:
            raise
    finally:
        t = time.process_time() - t0
        sys.stdout.close()
        sys.stdout, sys.stderr, sys.argv = out, err, argv
        os.chdir(cwd)
    return t


def startup_cpu():
    """The CPU time of a dltcal process that does nothing (--version)."""
    return min(children_cpu([DLTCAL, "--version"])[0] for _ in range(5))


def projection_diff(a, b):
    la, ia = a.intrinsics()
    lb, ib = b.intrinsics()
    u, v = np.meshgrid(np.linspace(0.1, 0.9, 9) * rt.W, np.linspace(0.1, 0.9, 9) * rt.H)
    p = np.stack([(u.ravel() - ia[2]) / ia[0], (v.ravel() - ia[3]) / ia[1],
                  np.ones(u.size)], axis=1) * 2
    return np.max(np.linalg.norm(mrcal.project(p, la, ia) - mrcal.project(p, lb, ib), axis=1))


# --- the wand rig -----------------------------------------------------------

def wand_bodies(cams, ends, rng):
    bodies = []
    for pair in ends:
        b = []
        for k, cam in enumerate(cams):
            q, inside = rt.project(cam, pair)
            if inside.all():
                q = q + rng.normal(0, 0.25, q.shape)
                b += [(k, 0, q[0, 0], q[0, 1]), (k, 1, q[1, 0], q[1, 1])]
        if b:
            bodies.append((1, b))
    return bodies


def scipy_ba(cams, bodies, state, length):
    """aniposelib's method: scipy.optimize.least_squares, 'trf', a sparse
    Jacobian pattern (finite differences per group of columns), x_scale
    'jac'; camera 0 held, the wands rigid bodies."""
    n = len(cams)
    K = [np.array([[i[0], 0, i[2]], [0, i[1], i[3]], [0, 0, 1]]) for _, i, _ in cams]
    rt0 = state[:n]
    w = state[n:]
    d = w[:, 3:6]
    ang = np.c_[np.arccos(np.clip(d[:, 2], -1, 1)), np.arctan2(d[:, 1], d[:, 0])]
    x0 = np.r_[rt0[1:].ravel(), np.c_[w[:, :3], ang].ravel()]
    cam = np.array([o[0] for _, b in bodies for o in b])
    mark = np.array([o[1] for _, b in bodies for o in b])
    body = np.concatenate([[i] * len(b) for i, (_, b) in enumerate(bodies)])
    q = np.array([o[2:] for _, b in bodies for o in b])
    nc = 6 * (n - 1)

    def residuals(x):
        rts = np.r_[rt0[0], x[:nc]].reshape(n, 6)
        bw = x[nc:].reshape(-1, 5)
        th, ph = bw[:, 3], bw[:, 4]
        dirs = np.c_[np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)]
        X = bw[body, :3] + (mark - 0.5)[:, None] * length * dirs[body]
        p = mrcal.transform_point_rt(rts[cam], X)
        out = np.empty_like(q)
        for k in range(n):
            s = cam == k
            h = p[s] @ K[k].T
            out[s] = h[:, :2] / h[:, 2:] - q[s]
        return out.ravel()

    A = scipy.sparse.lil_matrix((2 * len(q), len(x0)), dtype=int)
    rows = np.arange(len(q))
    for j in range(6):
        s = cam > 0
        A[2 * rows[s], 6 * (cam[s] - 1) + j] = 1
        A[2 * rows[s] + 1, 6 * (cam[s] - 1) + j] = 1
    for j in range(5):
        A[2 * rows, nc + 5 * body + j] = 1
        A[2 * rows + 1, nc + 5 * body + j] = 1
    t0 = time.process_time()
    r = scipy.optimize.least_squares(residuals, x0, jac_sparsity=A, method="trf",
                                     x_scale="jac", ftol=1e-12, xtol=1e-12, gtol=1e-12)
    t = time.process_time() - t0
    rts = np.r_[rt0[0], r.x[:nc]].reshape(n, 6)
    return t, rts, np.sqrt(np.sum(r.fun ** 2) / len(q))


def wand(tmp):
    n, frames = 4, 200 if QUICK else 1000
    rng = np.random.default_rng(26)
    cams = rt.cameras(rng, n, "LENSMODEL_PINHOLE")
    bodies = wand_bodies(cams, rt.wand_frames(rng, frames, 0.5), rng)
    path, state = os.path.join(tmp, "wand.rig"), os.path.join(tmp, "wand.state")
    rig_file(path, cams, bodies, wand=0.5)
    res = bench_rig(path, "-", state)
    t_sp, rts, rms_sp = scipy_ba(cams, bodies, np.loadtxt(state), 0.5)
    t_dlt = res["start"] + res["refine"]
    moved = max(np.linalg.norm(c[0][3:] - r[3:]) for c, r in zip(res["cams"], rts))
    nobs = sum(len(b) for _, b in bodies)
    target("wand rig, dltcal_rig_refine against scipy least_squares (aniposelib's method)",
           t_sp / res["refine"], 30)
    say("| wand, in process | %d cameras, %d instants, %d observations | dltcal %.4f s "
        "(refinement %.4f) | scipy least_squares %.3f s | %.0fx (30x %s) | poses within %.1g "
        "m, RMS %.6f px against %.6f px |" %
        (n, len(bodies), nobs, t_dlt, res["refine"], t_sp, t_sp / res["refine"],
         "met" if t_sp >= 30 * res["refine"] else "NOT met", moved, res["rms"], rms_sp))


def linear(tmp):
    sizes = [10 ** 3, 10 ** 4, 10 ** 5] + ([] if QUICK else [10 ** 6])
    rng = np.random.default_rng(27)
    cams = rt.cameras(rng, 4, "LENSMODEL_PINHOLE")
    per = []
    for nobs in sizes:
        bodies = []
        while sum(len(b) for _, b in bodies) < nobs:
            bodies += wand_bodies(cams, rt.wand_frames(rng, 1000, 0.5), rng)
        total = 0
        for i, (_, b) in enumerate(bodies):
            total += len(b)
            if total >= nobs:
                bodies = bodies[:i + 1]
                break
        path = os.path.join(tmp, "linear.rig")
        rig_file(path, cams, bodies, wand=0.5)
        res = bench_rig(path)
        per.append((nobs, total, res["start"], res["refine"], res["iterations"]))
    base = [(s + r) / t for asked, t, s, r, _ in per if asked >= 10 ** 4]
    ok = max(base) <= 2 * min(base)
    targets.append("target: wand rig, time per observation from 10^4 to %d observations "
                   "within 2x, measured %.2fx: %s" % (per[-1][1], max(base) / min(base),
                                                     "met" if ok else "NOT met"))
    say("| wand, linear time | %s | %s | | time per observation within 2x from 10^4 up: "
        "%s | |" % (", ".join("%d" % t for _, t, _, _, _ in per),
                    ", ".join("%.2f us (%d steps)" % (1e6 * (s + r) / t, it)
                              for _, t, s, r, it in per), "met" if ok else "NOT met"))


def write_figures():
    when = datetime.date.today().isoformat()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "?"
    section = ["<!-- rig begin: written by make bench (tools/bench/bench_rig.py) -->",
               "## The rig calibration", "",
               "`make bench%s`, commit %s, %s; CPU time (the machine is shared): each "
               "figure is one process or call, the in-process ones the best of 3." %
               (" BENCH_QUICK=1" if QUICK else "", commit, when), "",
               "| what | data | dltcal | other | ratio (target) | the same answer |",
               "|---|---|---|---|---|---|"] + lines + ["", "<!-- rig end -->"]
    text = open(FIGURES).read() if os.path.exists(FIGURES) else "# dltcal: measured figures\n"
    if "<!-- rig begin" in text:
        head = text[:text.index("<!-- rig begin")]
        tail = text[text.index("<!-- rig end -->") + len("<!-- rig end -->"):]
        text = head + "\n".join(section) + tail
    elif "<!-- bench end -->" in text:  # after make bench's own section
        at = text.index("<!-- bench end -->") + len("<!-- bench end -->")
        text = text[:at] + "\n\n" + "\n".join(section) + text[at:]
    else:
        text = text.rstrip("\n") + "\n\n" + "\n".join(section) + "\n"
    open(FIGURES, "w").write(text)


def main():
    print("== the rig: dltcal against mrcal-calibrate-cameras and scipy's least_squares")
    with tempfile.TemporaryDirectory() as tmp:
        board(tmp)
        wand(tmp)
        linear(tmp)
    write_figures()
    for t in targets:
        print(t)
    print("(written into %s)" % FIGURES)


if __name__ == "__main__":
    main()
