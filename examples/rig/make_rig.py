#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""make_rig.py: the example rig's inputs, made once (seeded) from two known
cameras of 1280 x 1024 pixels looking at a 3D calibration frame:

  frame.vnl           the frame's 30 control points (metres) and their
                      pixels in both cameras, '# image X Y Z u v' (image:
                      cam1, cam2), in dltcal's convention (0-based pixel
                      centres, y down), 0.2 px of noise, 2 decimals
  trial01_xypts.csv   a marker pair 0.5 m apart (a wand) in 12 frames, as
                      DLTdv 5-7 writes it: 1-based pixels, y up
                      (--pixels bottom-left), NaN where a camera missed one
  wand_xypts.csv      the same wand in 8 other frames

Run from examples/rig: ./make_rig.py (numpy only). The truth is printed.
"""
import numpy as np

W, H = 1280, 1024
rng = np.random.default_rng(24)


def camera(centre, target, f):
    z = np.subtract(target, centre); z /= np.linalg.norm(z)
    x = np.cross(z, [0, 0, 1.0]); x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.array([x, y, z])
    K = np.array([[f, 0, W / 2 - 0.5 + 8], [0, f, H / 2 - 0.5 - 5], [0, 0, 1]])
    return K, R, -R @ np.asarray(centre, float)


def project(cam, X):
    K, R, t = cam
    p = (K @ (R @ X.T + t[:, None])).T
    return p[:, :2] / p[:, 2:]


cams = [camera([-0.6, -1.5, 1.0], [0.25, 0.25, 0.25], 1500),
        camera([-1.4, -0.5, 1.1], [0.25, 0.25, 0.25], 1650)]

# The frame: three faces of a box corner, 0.5 m, a 4 x 3 grid on each wall
# and 2 x 3 on the floor.
pts = []
for a in np.linspace(0.05, 0.45, 4):
    for b in np.linspace(0.1, 0.5, 3):
        pts.append((a, 0.5, b))
        pts.append((0.5, a, b))
for a in (0.1, 0.3):
    for b in np.linspace(0.1, 0.4, 3):
        pts.append((a, b, 0.0))
X = np.array(pts)
with open("frame.vnl", "w") as f:
    f.write("# image X Y Z u v\n")
    for k, cam in enumerate(cams):
        q = project(cam, X) + rng.normal(0, 0.2, (len(X), 2))
        for Xi, qi in zip(X, q):
            f.write("cam%d %g %g %g %.2f %.2f\n" % (k + 1, *Xi, *qi))


def wand_track(name, frames, missing):
    """Two ends 0.5 m apart, moving through the volume; DLTdv 5-7's pixels."""
    rows = ["pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X,pt1_cam2_Y,"
            "pt2_cam1_X,pt2_cam1_Y,pt2_cam2_X,pt2_cam2_Y"]
    for i in range(frames):
        c = np.array([0.25, 0.25, 0.3]) + rng.normal(0, 0.08, 3)
        d = rng.normal(0, 1, 3); d /= np.linalg.norm(d)
        ends = np.array([c - 0.25 * d, c + 0.25 * d])
        row = []
        for p in range(2):
            for k, cam in enumerate(cams):
                q = project(cam, ends[p:p + 1])[0] + rng.normal(0, 0.2, 2)
                if (i, p, k) in missing:
                    row += ["NaN", "NaN"]
                else:
                    row += ["%.2f" % (q[0] + 1), "%.2f" % (H - q[1])]
        rows.append(",".join(row))
    open(name, "w").write("\n".join(rows) + "\n")


wand_track("trial01_xypts.csv", 12, {(4, 1, 1), (9, 0, 0)})
wand_track("wand_xypts.csv", 8, set())
for k, (K, R, t) in enumerate(cams):
    print("cam%d fx %.1f fy %.1f cx %.1f cy %.1f centre %s"
          % (k + 1, K[0, 0], K[1, 1], K[0, 2], K[1, 2], np.round(-R.T @ t, 3)))
