# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""rigtest.py: rigs made independently of dltcal, with numpy and
mrcal.project, for the tests of dltcal calibrate-rig (check_calibrate_rig.py)
and its benchmark: cameras on an arc looking at a volume, a board or a wand
moved through it, the pixels in mrcal's convention; running the command and
reading its summary and models."""
import os
import subprocess

import mrcal
import numpy as np

W, H = 1280, 1024


def look_at(C, target, up=(0.0, -1.0, 0.0)):
    """R, t (world to camera) of a camera at C looking at target, y down."""
    z = np.asarray(target, float) - C
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    R = np.array([x, np.cross(z, x), z])
    return R, -R @ C


def rt_of(R, t):
    return np.concatenate([mrcal.r_from_R(R), t])


def cameras(rng, n, lensmodel, radius=2.5, spread_deg=50):
    """n cameras on an arc about the origin, each (lensmodel, intrinsics,
    rt_cam_ref); camera 0 in the middle."""
    out = []
    angles = np.radians(np.linspace(-spread_deg, spread_deg, n)) if n > 1 else [0.0]
    order = np.argsort(np.abs(angles), kind="stable")
    for k in order:
        a = angles[k]
        C = np.array([radius * np.sin(a), rng.uniform(-0.3, 0.3), -radius * np.cos(a)])
        R, t = look_at(C, rng.uniform(-0.1, 0.1, 3))
        f = rng.uniform(1000, 1300)
        intr = [f, f * rng.uniform(0.99, 1.01), W / 2 + rng.uniform(-20, 20),
                H / 2 + rng.uniform(-20, 20)]
        if lensmodel == "LENSMODEL_OPENCV5":
            intr += [rng.uniform(-0.15, -0.05), rng.uniform(0.0, 0.05),
                     rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3),
                     rng.uniform(-0.01, 0.01)]
        out.append((lensmodel, np.array(intr), rt_of(R, t)))
    return out


def project(cam, X):
    """mrcal's pixels of world points X (..., 3) in camera cam, and whether
    each is in front and inside the image."""
    lens, intr, rt = cam
    p = mrcal.transform_point_rt(rt, X)
    q = mrcal.project(p, lens, intr)
    inside = (p[..., 2] > 0.1) & np.all(q >= 5, axis=-1) & (q[..., 0] < W - 5) & \
        (q[..., 1] < H - 5)
    return q, inside


def board_poses(rng, n, width_n, height_n, spacing):
    """n board poses rt_ref_board, the board centred near the origin,
    facing the cameras (which look along +z), tilted up to 35 degrees."""
    out = []
    centre = np.array([(width_n - 1) * spacing / 2, (height_n - 1) * spacing / 2, 0])
    for _ in range(n):
        r = np.radians(rng.uniform(-35, 35, 3)) * np.array([1, 1, 0.5])
        R = mrcal.R_from_r(r)
        t = rng.uniform([-0.3, -0.25, -0.3], [0.3, 0.25, 0.3]) - R @ centre
        out.append(rt_of(R, t))
    return out


def board_corners(cams, poses, width_n, height_n, spacing, sigma, rng, min_seen=12):
    """mrcal's corners.vnl text (filename frameNNN-camK.png), and the
    observations as (frame, camera, corner, u, v)."""
    grid = np.array([(i * spacing, j * spacing, 0.0)
                     for j in range(height_n) for i in range(width_n)])
    lines, obs = ["# filename x y level"], []
    for f, rt in enumerate(poses):
        X = mrcal.transform_point_rt(rt, grid)
        for k, cam in enumerate(cams):
            q, inside = project(cam, X)
            q = q + rng.normal(0, sigma, q.shape) if sigma else q
            name = "frame%03d-cam%d.png" % (f, k)
            if inside.sum() < min_seen:
                lines.append("%s - - -" % name)
                continue
            for c in range(len(grid)):
                if inside[c]:
                    lines.append("%s %.17g %.17g 0" % (name, q[c, 0], q[c, 1]))
                    obs.append((f, k, c, q[c, 0], q[c, 1]))
                else:
                    lines.append("%s - - -" % name)
    return "\n".join(lines) + "\n", obs


def run(dltcal, args, expect=None):
    r = subprocess.run([dltcal, "calibrate-rig"] + list(args), capture_output=True, text=True)
    if expect is not None and r.returncode != expect:
        print(r.stderr)
    return r


def summary(text):
    """The rows of the summary as dicts, and its '##' lines."""
    lines = text.splitlines()
    legend = [l for l in lines if l.startswith("# ")][0][2:].split()
    rows = [dict(zip(legend, l.split())) for l in lines if l and not l.startswith("#")]
    return rows, [l for l in lines if l.startswith("##")]


def relative(rt, rt0):
    """Camera rt's pose from camera rt0's: rt_cam_cam0."""
    return mrcal.compose_rt(rt, mrcal.invert_rt(rt0))


def models(outdir, n):
    return [mrcal.cameramodel(os.path.join(outdir, "camera-%d.cameramodel" % k))
            for k in range(n)]


def wand_frames(rng, n, length, extent=0.6):
    """n wand instants in the volume: the two ends (n, 2, 3)."""
    c = rng.uniform(-extent, extent, (n, 3)) * (1, 0.7, 1)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    return np.stack([c - d * length / 2, c + d * length / 2], axis=1)


def tracks_text(cams, points, sigma, rng, pixels=None, first_frame=1):
    """A vnlog '# frame point camera u v' of the points (frames, points,
    3) seen by every camera that has them in view; pixels (u, v) -> (u',
    v') moves them into another convention."""
    lines = ["# frame point camera u v"]
    for f, pts in enumerate(points):
        for p, X in enumerate(pts):
            X = np.asarray(X, float)
            for k, cam in enumerate(cams):
                q, inside = project(cam, X)
                if not inside:
                    continue
                q = q + rng.normal(0, sigma, 2) if sigma else q
                u, v = pixels(q) if pixels else q
                lines.append("%d %d %d %.17g %.17g" % (f + first_frame, p + 1, k + 1, u, v))
    return "\n".join(lines) + "\n"


def write_models(cams, paths, sizes=(W, H)):
    """The cameras as mrcal models, every number at 17 digits (mrcal 2.2's
    own writer rounds the intrinsics to 6 decimals)."""
    for (lens, intr, rt), path in zip(cams, paths):
        with open(path, "w") as f:
            f.write("{'lensmodel': '%s', 'intrinsics': [%s], 'extrinsics': [%s], "
                    "'imagersize': [%d, %d]}\n" % (lens, ", ".join("%.17g" % x for x in intr),
                                                  ", ".join("%.17g" % x for x in rt), *sizes))
