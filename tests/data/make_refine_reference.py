#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# make_refine_reference.py: the reference for tests/check_refine.c.
#
# Draws noisy pinhole data sets (seeded), then refines each with mrcal's own
# optimizer (Debian's python3-mrcal): the points held fixed, one camera with
# its own extrinsics, no regularization, no outlier rejection, started near
# the truth. Writes tests/data/refine/setN.vnl (the data) and setN.ref
# (mrcal's answer). dltcal must find the same camera from its own DLT start.
#
#   /usr/bin/python3 tests/data/make_refine_reference.py [outdir]
import sys
import numpy as np
import mrcal

out = sys.argv[1] if len(sys.argv) > 1 else "tests/data/refine"
rng = np.random.default_rng(20261212)

def random_rotation():
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1-2*(y*y+z*z), 2*(x*y-w*z), 2*(x*z+w*y)],
                     [2*(x*y+w*z), 1-2*(x*x+z*z), 2*(y*z-w*x)],
                     [2*(x*z-w*y), 2*(y*z+w*x), 1-2*(x*x+y*y)]])

sets = [  # n, fx, aspect, width, height, noise (px)
    (30, 800.0, 1.00, 1280, 960, 0.5),
    (100, 1500.0, 1.03, 1920, 1080, 0.3),
    (250, 2800.0, 0.98, 4000, 3000, 1.0),
    (60, 450.0, 1.00, 640, 480, 0.2),
    (500, 1200.0, 1.01, 2048, 1536, 2.0),
]

for k, (n, fx, aspect, W, H, noise) in enumerate(sets):
    fy = fx * aspect
    cx = W / 2 + rng.uniform(-0.05, 0.05) * W
    cy = H / 2 + rng.uniform(-0.05, 0.05) * H
    R = random_rotation()
    C = rng.uniform(-5, 5, 3)
    t = -R @ C
    # Points in view, 3 to 9 units deep.
    u = rng.uniform(0, W - 1, n)
    v = rng.uniform(0, H - 1, n)
    z = rng.uniform(3, 9, n)
    pc = np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z], 1)
    X = (pc - t) @ R           # R^T (pc - t)
    intr = np.array([fx, fy, cx, cy])
    q = mrcal.project(pc, "LENSMODEL_PINHOLE", intr)
    q = q + rng.normal(scale=noise, size=q.shape)

    # mrcal's optimizer, started off the truth.
    intrinsics = np.array([intr * (1 + rng.uniform(-0.02, 0.02, 4))])
    rt = mrcal.rt_from_Rt(np.vstack([R, t]))
    extrinsics = np.array([rt + rng.uniform(-0.01, 0.01, 6)])
    points = X.copy()
    observations = np.hstack([q, np.ones((n, 1))])
    indices = np.array([[i, 0, 0] for i in range(n)], dtype=np.int32)
    mrcal.optimize(intrinsics, extrinsics, None, points,
                   None, None, observations, indices,
                   "LENSMODEL_PINHOLE",
                   imagersizes=np.array([[W, H]], dtype=np.int32),
                   Npoints_fixed=n,
                   point_min_range=1e-3, point_max_range=1e6,
                   do_optimize_intrinsics_core=True,
                   do_optimize_intrinsics_distortions=False,
                   do_optimize_extrinsics=True,
                   do_optimize_frames=False,
                   do_apply_outlier_rejection=False,
                   do_apply_regularization=False,
                   verbose=False)
    Rm = mrcal.R_from_r(extrinsics[0, :3])
    tm = extrinsics[0, 3:]

    with open(f"{out}/set{k}.vnl", "w") as f:
        f.write(f"## pinhole data set {k}: {n} points, noise {noise} px, "
                f"made by make_refine_reference.py\n")
        f.write("# X Y Z u v\n")
        for i in range(n):
            f.write("%.17g %.17g %.17g %.17g %.17g\n" %
                    (X[i, 0], X[i, 1], X[i, 2], q[i, 0], q[i, 1]))
    with open(f"{out}/set{k}.ref", "w") as f:
        f.write("## mrcal.optimize on set%d.vnl: fx fy cx cy, R (row-major), t\n" % k)
        f.write("# fx fy cx cy r00 r01 r02 r10 r11 r12 r20 r21 r22 t0 t1 t2\n")
        f.write(" ".join("%.17g" % x for x in
                         list(intrinsics[0]) + list(Rm.ravel()) + list(tm)) + "\n")
    print(f"set{k}: n {n} mrcal fx {intrinsics[0,0]:.6f} fy {intrinsics[0,1]:.6f} "
          f"cx {intrinsics[0,2]:.6f} cy {intrinsics[0,3]:.6f} "
          f"(truth {fx:.3f} {fy:.3f} {cx:.3f} {cy:.3f})")
