#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""check_mrcal_inputs.py BUILD: mrcal's own tools take dltcal's models as
their own: the optimization_inputs that dltcal calibrate --corners-cache
writes into the camera's model give, in mrcal, dltcal's RMS, outliers and
optimum. On two boards (mrcal's
synthetic OPENCV8 board, no outliers; OpenCV's left images, OPENCV5, with
outliers cut):

  1. the blob is base85 of a zip whose CRCs Python's zipfile checks, and
     mrcal.cameramodel reads it (icam_intrinsics 0, the model's
     intrinsics, every image a frame);
  2. mrcal.optimizer_callback on the stored inputs gives the RMS dltcal
     reported, like for like: dltcal's rms_px is per point,
     sqrt(sum(w^2 (du^2 + dv^2)) / n_used) over the points it kept; mrcal's
     x holds w du and w dv of every corner, 0 for the outliers and the
     missing corners (weight <= 0), so the same number is
     sqrt(sum(x^2) / n_used), per image and pooled (to 1e-6 relative:
     the summary prints 10 digits). mrcal's own rms_reproj_error__pixels
     (2.2) is per coordinate over every measurement, sqrt(sum(x^2) /
     len(x)): printed, not compared;
  3. the outliers dltcal cut are mrcal's outliers (weight <= 0), image by
     image;
  4. mrcal.optimize from the stored state moves the cost by less than 1e-6
     relative: dltcal's optimum is mrcal's;
  5. mrcal-show-residuals, mrcal-show-residuals-board-observation and
     mrcal-show-projection-uncertainty exit 0 and write a non-empty PNG
     with gnuplot's pngcairo terminal (--hardcopy);
then LENSMODEL_OPENCV8 on OpenCV's left images, whose fit has pole-zero
pairs inside the image and no proper optimum (rational_on_left_images:
issue 22, item 20); and
mrcal's C reader reads the model; --no-optimization-inputs leaves them out, the per-image models of
--outdir have none, nor the models of a 3D target or of a flat --points
board (mrcal 2.2 cannot represent them).
"""
import base64
import copy
import ctypes
import io
import os
import subprocess
import sys
import tempfile
import zipfile

import mrcal
import numpy as np

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
DLTCAL = os.path.join(BUILD, "dltcal")
BOARDS = [
    # name, corners, spacing, width_n, height_n, lens model, image size
    ("mrcal's synthetic board", "tests/data/mrcal-board/corners.vnl", 0.1, 10, 10,
     "LENSMODEL_OPENCV8", (4000, 2200)),
    ("OpenCV's left images", "tests/data/opencv-left/corners.vnl", 0.025, 9, 6,
     "LENSMODEL_OPENCV5", (640, 480)),
]
failed = False


def check(ok, what):
    global failed
    print(("ok  " if ok else "FAIL") + " mrcal inputs: " + what)
    failed |= not ok


def vnl_rows(text):
    lines = [l.split() for l in text.splitlines() if l.strip() and not l.startswith("##")]
    return [dict(zip(lines[0][1:], r)) for r in lines[1:]]


def calibrate(tmp, board, *extra):
    """dltcal calibrate --corners-cache of board: the summary's rows and the
    camera model's path."""
    _, corners, spacing, w, h, lens, size = board
    model = os.path.join(tmp, "camera.cameramodel")
    out = subprocess.run([DLTCAL, "calibrate", "--corners-cache", corners,
                          "--object-spacing", str(spacing), "--object-width-n", str(w),
                          "--object-height-n", str(h), "--lensmodel", lens,
                          "--imagersize", str(size[0]), str(size[1]), "-o", model] +
                         list(extra), check=True, capture_output=True, text=True).stdout
    return vnl_rows(out), model


def blob_ok(path):
    """The optimization_inputs bytes: base85 of a zip that Python reads
    with every CRC right, of stored .npy entries."""
    text = open(path).read()
    start = text.index("'optimization_inputs': b'") + len("'optimization_inputs': b'")
    raw = base64.b85decode(text[start:text.index("'", start)])
    z = zipfile.ZipFile(io.BytesIO(raw))
    return z.testzip() is None and all(i.compress_type == zipfile.ZIP_STORED and
                                       i.filename.endswith(".npy") for i in z.infolist())


def residuals(inputs):
    x = mrcal.optimizer_callback(**inputs, no_jacobian=True, no_factorization=True)[1]
    nf, h, w = inputs["observations_board"].shape[:3]
    return x[:nf * h * w * 2].reshape(nf, h * w * 2), x


def check_rms(name, rows, inputs):
    """Items 2 and 3."""
    xb, x = residuals(inputs)
    weights = inputs["observations_board"][..., 2].reshape(len(rows), -1)
    used = np.array([int(r["n"]) - int(r["outliers"]) for r in rows])
    rms = np.array([float(r["rms_px"]) for r in rows])
    mine = np.sqrt(np.sum(xb * xb, axis=1) / used)
    rel = np.max(np.abs(mine - rms) / rms)
    check(rel <= 1e-6, "%s: each image's RMS from mrcal's residuals, sqrt(sum(x^2) / "
          "n_used), is dltcal's rms_px (worst relative difference %.2g)" % (name, rel))
    pooled = np.sqrt(np.sum(rms * rms * used) / np.sum(used))
    mrcal_pooled = np.sqrt(np.sum(xb * xb) / np.sum(used))
    rel = abs(mrcal_pooled - pooled) / pooled
    check(rel <= 1e-6, "%s: pooled RMS %.6f px (dltcal) vs %.6f px (mrcal's residuals); "
          "mrcal 2.2's own per-coordinate rms_reproj_error__pixels sqrt(sum(x^2)/len(x)) "
          "= %.6f px" % (name, pooled, mrcal_pooled, np.sqrt(np.sum(x * x) / len(x))))
    outliers = [int(r["outliers"]) for r in rows]
    # weight <= 0: the outliers and the corners the image lacks (len(w) - n)
    mrcal_out = [int(np.sum(w <= 0)) - (len(w) - int(r["n"])) for w, r in zip(weights, rows)]
    check(outliers == mrcal_out and np.all(xb[weights.repeat(2, axis=1) <= 0] == 0),
          "%s: dltcal's %d outliers are mrcal's (weight <= 0, residual 0), image by image"
          % (name, sum(outliers)))


def check_optimum(name, inputs):
    """Item 4."""
    _, x0 = residuals(inputs)
    moved = copy.deepcopy(inputs)
    mrcal.optimize(**moved)
    _, x1 = residuals(moved)
    c0, c1 = float(np.sum(x0 * x0)), float(np.sum(x1 * x1))
    check(c1 <= c0 and (c0 - c1) <= 1e-6 * c0,
          "%s: mrcal.optimize from the stored state: cost %.6f -> %.6f (less than 1e-6 "
          "relative: dltcal's optimum is mrcal's)" % (name, c0, c1))


def check_tools(tmp, name, model):
    """Item 5."""
    runs = [("mrcal-show-residuals", ["--histogram"]),
            ("mrcal-show-residuals-board-observation", ["--from-worst"]),
            ("mrcal-show-projection-uncertainty", [])]
    for tool, args in runs:
        png = os.path.join(tmp, tool + ".png")
        cmd = [tool] + args + ["--hardcopy", png, model]
        if tool.endswith("observation"):
            cmd.append("0")
        r = subprocess.run(cmd, capture_output=True, text=True,
                           env=dict(os.environ, DISPLAY=""))
        size = os.path.getsize(png) if os.path.exists(png) else 0
        check(r.returncode == 0 and size > 0, "%s: %s exits %d, %s is %d bytes%s" %
              (name, tool, r.returncode, os.path.basename(png), size,
               "" if r.returncode == 0 else ": " + r.stderr.strip()[-300:]))


def check_board(tmp, board, tools):
    name = board[0]
    rows, path = calibrate(tmp, board)
    check(all(r["status"] == "ok" and r["method"] == "planar" for r in rows),
          "%s: %d images calibrated together by the planar method" % (name, len(rows)))
    check(blob_ok(path), "%s: base85 of a zip of stored .npy entries, every CRC right"
          % name)
    model = mrcal.cameramodel(path)
    inputs = model.optimization_inputs()
    check(model.icam_intrinsics() == 0 and
          np.array_equal(inputs["intrinsics"][0], model.intrinsics()[1]) and
          inputs["lensmodel"] == board[5] and
          inputs["observations_board"].shape == (len(rows), board[4], board[3], 3) and
          inputs["calibration_object_spacing"] == board[2],
          "%s: mrcal.cameramodel reads it: icam_intrinsics 0, the model's intrinsics, "
          "%d frames of %d x %d corners" % (name, len(rows), board[3], board[4]))
    lib = ctypes.CDLL("libmrcal.so.2")
    lib.mrcal_read_cameramodel_file.restype = ctypes.c_void_p
    lib.mrcal_read_cameramodel_file.argtypes = [ctypes.c_char_p]
    check(lib.mrcal_read_cameramodel_file(path.encode()) is not None,
          "%s: mrcal's C reader (mrcal_read_cameramodel_file) reads the model too" % name)
    check_rms(name, rows, inputs)
    check_optimum(name, inputs)
    if tools:
        check_tools(tmp, name, path)
    rows, path = calibrate(tmp, board, "--no-optimization-inputs")
    check("optimization_inputs" not in open(path).read() and
          mrcal.cameramodel(path).optimization_inputs() is None,
          "%s: --no-optimization-inputs leaves them out" % name)


def no_inputs(tmp):
    """3D targets and flat --points boards: no optimization_inputs."""
    rng = np.random.default_rng(13)
    truth = ("LENSMODEL_OPENCV4", np.array([800., 790, 320, 240, -0.1, 0.02, 0, 0]))
    world = {"3d": rng.uniform(-1, 1, (60, 3)), "flat": np.array(
        [(i * 0.2, j * 0.2, 0.0) for j in range(6) for i in range(8)]) - (0.7, 0.5, 0)}
    for kind, pts in world.items():
        path = os.path.join(tmp, kind + ".vnl")
        with open(path, "w") as f:
            f.write("# image X Y Z u v\n")
            for k, r in enumerate([(0.1, 0.2, 0.0), (-0.2, 0.1, 0.3), (0.3, -0.25, -0.2)]):
                rt = np.array(r + (0.1 * k, -0.1, 5.0))
                X = pts + (0, 0, 0.5) if kind == "flat" else pts
                q = mrcal.project(mrcal.transform_point_rt(rt, X), *truth)
                for P, p in zip(pts, q):
                    f.write("img%d.png %.17g %.17g %.17g %.17g %.17g\n" % (k, *P, *p))
        out = os.path.join(tmp, kind)
        subprocess.run([DLTCAL, "calibrate", "--points", path, "--shared-intrinsics",
                        "--lensmodel", "LENSMODEL_OPENCV4", "--imagersize", "640", "480",
                        "--outdir", out], check=True, capture_output=True)
        models = sorted(os.listdir(out))
        check(len(models) == 3 and not any("optimization_inputs" in
                                            open(os.path.join(out, m)).read()
                                            for m in models),
              "a %s target's %d models hold no optimization_inputs" %
              ("3D" if kind == "3d" else "flat --points", len(models)))


def shared_roots(p, s_max):
    """The roots in s = r^2 (0 < s < s_max: inside the image) that the
    rational model's numerator 1 + k1 s + k2 s^2 + k3 s^3 and denominator
    1 + k4 s + k5 s^2 + k6 s^3 share to 1e-2 of themselves: pole-zero
    pairs."""
    num = np.roots([p[8], p[5], p[4], 1.0])
    den = np.roots([p[11], p[10], p[9], 1.0])
    inside = [r.real for r in den if abs(r.imag) < 1e-9 and 0 < r.real < s_max]
    return [r for r in inside if np.min(np.abs(num - r)) <= 1e-2 * r]


def rational_on_left_images(tmp):
    """Issue 22, item 20: LENSMODEL_OPENCV8 on OpenCV's left images, where
    mrcal.optimize from dltcal's stored state lowered the cost by 2.1 %
    against the README's "under 1e-6". Which was wrong: that claim, where
    the rational model has no proper optimum. Its fit on these 13 images
    has two pole-zero pairs inside the image (numerator and denominator
    share roots at r^2 of 0.002 to 0.105; the image's corners are at
    0.56): the model is a lower-order one with cancelling factors that the
    data barely place, flat along them and steep at the points near the
    poles. Where a fit ends there depends on the path (the solver, the
    damping, the bits of the start: 22.39 to 23.97 px^2 across dltcal's
    builds, mrcal from each lowering it by 2e-4 to 2e-2 relative, and
    stopping there). So the check here is the pairs, in dltcal's fit and in
    mrcal's from it; the 1e-6 of check 4 holds on the proper optima of the
    boards above."""
    board = ("OpenCV's left images, LENSMODEL_OPENCV8", "tests/data/opencv-left/corners.vnl",
             0.025, 9, 6, "LENSMODEL_OPENCV8", (640, 480))
    name = board[0]
    rows, path = calibrate(tmp, board)
    inputs = mrcal.cameramodel(path).optimization_inputs()
    p = inputs["intrinsics"][0]
    s_max = ((320 / p[0]) ** 2 + (240 / p[1]) ** 2)
    _, x0 = residuals(inputs)
    moved = copy.deepcopy(inputs)
    mrcal.optimize(**moved)
    _, x1 = residuals(moved)
    c0, c1 = float(np.sum(x0 * x0)), float(np.sum(x1 * x1))
    pairs, pairs_mrcal = shared_roots(p, s_max), shared_roots(moved["intrinsics"][0], s_max)
    check(len(pairs) >= 1 and len(pairs_mrcal) >= 1 and c1 <= c0,
          "%s: numerator and denominator share roots inside the image at r^2 = %s "
          "(dltcal) and %s (mrcal.optimize from its state, the cost %.6f -> %.6f): "
          "pole-zero pairs, no proper optimum" %
          (name, ", ".join("%.4f" % r for r in sorted(pairs)),
           ", ".join("%.4f" % r for r in sorted(pairs_mrcal)), c0, c1))


def per_image_models(tmp, board):
    """--outdir: camera.cameramodel holds them, the per-image models not."""
    _, corners, spacing, w, h, lens, size = board
    out = os.path.join(tmp, "outdir")
    subprocess.run([DLTCAL, "calibrate", "--corners-cache", corners, "--object-spacing",
                    str(spacing), "--object-width-n", str(w), "--object-height-n", str(h),
                    "--lensmodel", lens, "--imagersize", str(size[0]), str(size[1]),
                    "--outdir", out], check=True, capture_output=True)
    has = {m: "optimization_inputs" in open(os.path.join(out, m)).read()
           for m in os.listdir(out)}
    check(has.pop("camera.cameramodel") and has and not any(has.values()),
          "--outdir: camera.cameramodel holds the inputs, the %d per-image models not"
          % len(has))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for k, board in enumerate(BOARDS):
            check_board(tmp, board, tools=k == 1)  # the tools once, on real data
        per_image_models(tmp, BOARDS[1])
        rational_on_left_images(tmp)
        no_inputs(tmp)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
