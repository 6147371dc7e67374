#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""make_reference.py: the reference of check_essential's comparison with
the textbook two-view and resection methods.

Run once, by hand, with Debian's python3 (python3-opencv, python3-scipy):
    tests/data/essential/make_reference.py tests/data/essential

Writes, from a seeded numpy generator (scenes drawn independently of
dltcal, as check_essential draws its own):
  pairs.txt   'draw u1 v1 u2 v2': the normalized rays of both views;
  poses.txt   'draw n noise_px R_truth(3) t_truth(3) then R and t for each
              of: numpy8 cvransac cvlmeds gold': rotation vectors, unit t;
  views.txt   'draw X Y Z u v': world points and their rays, one camera;
  resect.txt  'draw n noise_px R_truth(3) t_truth(3) then epnp iterative'.
numpy8 is Hartley and Zisserman's normalized 8-point algorithm (the
method dltcal implements) with cv2.recoverPose's cheirality; cvransac and
cvlmeds are cv2.findEssentialMat (5-point, RANSAC with cv2.setRNGSeed and
a 3 px threshold, and LMedS) with cv2.recoverPose; gold is a two-view
bundle adjustment (scipy least_squares, Levenberg-Marquardt on the rays'
reprojection error, started at the truth). epnp and iterative are
cv2.solvePnP with SOLVEPNP_EPNP and SOLVEPNP_ITERATIVE (Levenberg-
Marquardt from EPnP's start is OpenCV's default; K the identity). The rays
are written with 12 digits and every method reads them back, so that all
see the same numbers dltcal does.
"""
import os
import sys

import cv2
import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

F_PX = 1000.0
rng = np.random.default_rng(20261224)


def two_view(n, relief, noise):
    r = rng.normal(size=3)
    R = Rotation.from_rotvec(r / np.linalg.norm(r) * rng.uniform(0, 0.5)).as_matrix()
    C2 = np.array([rng.uniform(-1, 1), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)])
    t = -R @ (C2 / np.linalg.norm(C2))
    X = []
    while len(X) < n:
        z = 4.5 + relief * rng.uniform(-1.5, 1.5)
        x = np.array([z * rng.uniform(-0.4, 0.4), z * rng.uniform(-0.3, 0.3), z])
        y = R @ x + t
        if y[2] > 0.5 and abs(y[0] / y[2]) < 0.6 and abs(y[1] / y[2]) < 0.45:
            X.append(x)
    X = np.array(X)
    Y = X @ R.T + t
    x1 = X[:, :2] / X[:, 2:] + noise / F_PX * rng.normal(size=(n, 2))
    x2 = Y[:, :2] / Y[:, 2:] + noise / F_PX * rng.normal(size=(n, 2))
    return R, t, X, x1, x2


def one_view(n, noise):
    R = Rotation.random(random_state=rng.integers(1 << 31)).as_matrix()
    C = rng.uniform(-20, 20, 3)
    t = -R @ C
    depth = rng.uniform(2, 10)
    x = np.c_[rng.uniform(-0.5, 0.5, n), rng.uniform(-0.4, 0.4, n)]
    z = depth * rng.uniform(0.6, 1.6, n)
    c = np.c_[x * z[:, None], z]
    X = (c - t) @ R  # R^T (c - t), row by row
    return R, t, X, x + noise / F_PX * rng.normal(size=(n, 2))


def eight_point(x1, x2):
    def frame(x):
        c = x.mean(0)
        s = np.sqrt(2) / np.sqrt(((x - c) ** 2).sum(1).mean())
        return np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1]])
    T1, T2 = frame(x1), frame(x2)
    h1 = np.c_[x1, np.ones(len(x1))] @ T1.T
    h2 = np.c_[x2, np.ones(len(x2))] @ T2.T
    A = np.einsum("ni,nj->nij", h2, h1).reshape(-1, 9)
    E = T2.T @ np.linalg.svd(A)[2][-1].reshape(3, 3) @ T1
    U, _, Vt = np.linalg.svd(E)
    return U @ np.diag([1.0, 1.0, 0.0]) @ Vt


def recover(E, x1, x2):
    _, R, t, _ = cv2.recoverPose(E, x1, x2, np.eye(3))
    return R, t.ravel()


def gold(R, t, X, x1, x2):
    def residuals(p):
        Rr = Rotation.from_rotvec(p[:3]).as_matrix()
        tt = p[3:6] / np.linalg.norm(p[3:6])
        P = p[6:].reshape(-1, 3)
        Q = P @ Rr.T + tt
        return np.r_[(P[:, :2] / P[:, 2:] - x1).ravel(), (Q[:, :2] / Q[:, 2:] - x2).ravel()]
    p = least_squares(residuals, np.r_[Rotation.from_matrix(R).as_rotvec(), t, X.ravel()],
                      method="lm", xtol=1e-15, ftol=1e-15).x
    return Rotation.from_rotvec(p[:3]).as_matrix(), p[3:6] / np.linalg.norm(p[3:6])


def row(R, t, unit=True):
    return list(Rotation.from_matrix(R).as_rotvec()) + list(t / (np.linalg.norm(t) if unit else 1))


def fmt(v):
    return " ".join("%.12g" % x for x in v)


def reread(a):
    return np.array([[float("%.12g" % x) for x in r] for r in a])


def main(out):
    pairs, poses = [], []
    sizes = [12, 25, 50, 100]
    for d in range(40):
        n, noise = sizes[d % 4], (0.5, 1.0)[(d // 4) % 2]
        R, t, X, x1, x2 = two_view(n, 1.0, noise)
        x1, x2 = reread(x1), reread(x2)
        pairs += ["%d %s" % (d, fmt(np.r_[a, b])) for a, b in zip(x1, x2)]
        cv2.setRNGSeed(d)
        Er, _ = cv2.findEssentialMat(x1, x2, np.eye(3), method=cv2.RANSAC, prob=0.999,
                                     threshold=3 / F_PX)
        El, _ = cv2.findEssentialMat(x1, x2, np.eye(3), method=cv2.LMEDS, prob=0.999)
        rows = row(R, t)
        for E in (eight_point(x1, x2), Er[:3], El[:3]):
            rows += row(*recover(E, x1, x2))
        rows += row(*gold(R, t, X, x1, x2))
        poses.append("%d %d %g %s" % (d, n, noise, fmt(rows)))
    views, resects = [], []
    sizes = [6, 10, 20, 40]
    for d in range(30):
        n, noise = sizes[d % 4], (0.5, 1.0)[(d // 4) % 2]
        R, t, X, x = one_view(n, noise)
        X, x = reread(X), reread(x)
        views += ["%d %s" % (d, fmt(np.r_[a, b])) for a, b in zip(X, x)]
        rows = row(R, t, unit=False)
        for flag in (cv2.SOLVEPNP_EPNP, cv2.SOLVEPNP_ITERATIVE):
            _, rv, tv = cv2.solvePnP(X, x, np.eye(3), None, flags=flag)
            rows += list(rv.ravel()) + list(tv.ravel())
        resects.append("%d %d %g %s" % (d, n, noise, fmt(rows)))
    heads = {"pairs.txt": "# draw u1 v1 u2 v2", "views.txt": "# draw X Y Z u v",
             "poses.txt": "# draw n noise_px truth(r t) numpy8 cvransac cvlmeds gold",
             "resect.txt": "# draw n noise_px truth(r t) epnp iterative (t not unit)"}
    for name, lines in (("pairs.txt", pairs), ("poses.txt", poses), ("views.txt", views),
                        ("resect.txt", resects)):
        with open(os.path.join(out, name), "w") as f:
            f.write("## made by make_reference.py (OpenCV %s)\n%s\n" % (cv2.__version__,
                                                                       heads[name]))
            f.write("\n".join(lines) + "\n")


main(sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__)))
