# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""Rigs made without dltcal, for the tests of dltcal.calibrate_rig: cameras
and bodies drawn with numpy, their pixels through mrcal.project (so that a
rig dltcal calibrates is compared with a truth it did not make).

A wand rig: cameras on a ring about the origin, 3.5 to 4.5 m away and 9 to
34 degrees up, looking near it; a 0.8 m wand at each instant, its centre in
a 1.2 m cube, its direction at random. A board rig: cameras side by side
along x looking along +z at boards 2 to 4 m ahead, each a 10 x 8 grid of
0.08 m, tilted up to 35 degrees. Pixels inside a 1280 x 960 image, in
dltcal's and mrcal's convention."""
import numpy as np

W, H = 1280, 960
WAND = 0.8
PITCH = 0.08


def look_at(C, target, roll):
    z = (target - C) / np.linalg.norm(target - C)
    up = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c, s = np.cos(roll), np.sin(roll)
    R = np.array([c * x + s * y, -s * x + c * y, z])
    return R, -R @ C


def rotvec_matrix(r):
    a = np.linalg.norm(r)
    if a == 0:
        return np.eye(3)
    k = r / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def intrinsics(rng, model):
    fx = rng.uniform(900, 1400)
    p = [fx, fx * rng.uniform(0.97, 1.03), rng.uniform(600, 680), rng.uniform(440, 520)]
    if model in ("LENSMODEL_OPENCV5",):
        p += [rng.uniform(-0.25, 0.05), rng.uniform(-0.05, 0.08), rng.uniform(-2e-3, 2e-3),
              rng.uniform(-2e-3, 2e-3), rng.uniform(-0.01, 0.01)]
    return np.array(p)


def board_points():
    g = np.stack(np.meshgrid(np.arange(10), np.arange(8)), -1).reshape(-1, 2) * PITCH
    return np.hstack([g, np.zeros((len(g), 1))])


class Rig:
    """A rig's truth: cams [(model, intrinsics, R, t)], bodies' kinds and
    marks' world points, and its noise-free observations (N, 5): camera,
    body, mark, u, v (by body, then camera, then mark)."""

    def __init__(self, rng, ncams, model, kind, nbodies):
        import mrcal
        self.model, self.kind = model, kind
        self.cams = []
        phase = rng.uniform(0, 2 * np.pi)
        for k in range(ncams):
            if kind == "board":
                span = 0.3 * max(ncams, 4)
                C = np.array([-span / 2 + span * k / max(ncams - 1, 1), rng.uniform(-0.3, 0.3),
                              rng.uniform(-0.2, 0.2)])
                target = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), 3.0])
            else:
                a = phase + 2 * np.pi * k / ncams + rng.uniform(-0.2, 0.2)
                e, d = rng.uniform(0.15, 0.6), rng.uniform(3.5, 4.5)
                C = d * np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
                target = rng.uniform(-0.15, 0.15, 3)
            R, t = look_at(C, target, rng.uniform(-0.1, 0.1))
            self.cams.append((model, intrinsics(rng, model), R, t))
        self.board = board_points() if kind == "board" else None
        self.marks = []  # per body, (nmarks, 3) world points
        for _ in range(nbodies):
            if kind == "board":
                Rb = np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]) @ rotvec_matrix(
                    rng.uniform([-0.6, -0.6, -0.5], [0.6, 0.6, 0.5]))
                centre = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-0.4, 0.4),
                                   rng.uniform(2, 4)])
                tb = centre - Rb @ self.board.mean(axis=0)
                self.marks.append(self.board @ Rb.T + tb)
            else:
                c = rng.uniform(-0.6, 0.6, 3)
                d = rng.normal(size=3)
                d /= np.linalg.norm(d)
                self.marks.append(np.array([c - WAND / 2 * d, c + WAND / 2 * d]))
        rows = []
        for b, X in enumerate(self.marks):
            for k, (m, p, R, t) in enumerate(self.cams):
                x = X @ R.T + t
                q = mrcal.project(x, m, p)
                for i in range(len(X)):
                    if x[i, 2] > 0.1 and 0 <= q[i, 0] <= W - 1 and 0 <= q[i, 1] <= H - 1:
                        rows.append((k, b, i, q[i, 0], q[i, 1]))
        self.obs = np.array(rows, float)

    def centre(self, k):
        _m, _p, R, t = self.cams[k]
        return -R.T @ t
