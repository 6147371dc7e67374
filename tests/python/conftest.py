# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""Shared data and the C reference for the tests of the Python module.

The reference is the C library itself, called through ctypes on
$DLTCAL_BUILD/libdltcal.so (the tests only: the module uses numpy's C API):
the module's results must equal it bit for bit. Every random number comes
from a seeded numpy Generator."""
import ctypes
import os

import numpy as np
import pytest

import dltcal

BUILD = os.environ.get("DLTCAL_BUILD", "build")
K_TRUE = np.array([[1200.0, 0.0, 640.0], [0.0, 1190.0, 470.0], [0.0, 0.0, 1.0]])
MODELS_RIG = [("LENSMODEL_OPENCV8", [1000, 990, 640, 480, -0.1, 0.03, 0.001, 0.0005, -0.01,
                                     0.002, 0.001, -0.001]),
              ("LENSMODEL_PINHOLE", [1100, 1100, 640, 480]),
              ("LENSMODEL_OPENCV4", [900, 905, 650, 470, -0.2, 0.05, 0.0, 0.001]),
              ("LENSMODEL_OPENCV5", [1000, 1000, 640, 480, -0.1, 0.02, 0.0, 0.0, 0.001])]
OPENCV5 = np.array([1200.0, 1190.0, 640.0, 470.0, -0.12, 0.05, 0.001, -0.0007, -0.01])


def look_at(C, target=np.zeros(3)):
    z = (target - C) / np.linalg.norm(target - C)
    x = np.cross([0.1, 1.0, 0.05], z)
    x /= np.linalg.norm(x)
    R = np.array([x, np.cross(z, x), z])
    return R, -R @ C


def pinhole_view(rng, n=60, noise=0.3, C=None):
    """World points in a cube (not coplanar) and their noisy pixels."""
    X = rng.uniform(-0.5, 0.5, (n, 3))
    R, t = look_at(np.array([0.3, -0.2, -4.0]) if C is None else C)
    x = (X @ R.T + t) @ K_TRUE.T
    q = x[:, :2] / x[:, 2:] + rng.normal(0, noise, (n, 2))
    return X, q


def lens_views(rng, nviews=4, n=80, noise=0.2, outliers=0, lens=OPENCV5,
               model="LENSMODEL_OPENCV5"):
    """Views of a 3D target through a distorting lens (projected by dltcal's
    camera-frame projection, which equals mrcal.project: test_lens checks it)."""
    views = []
    for k in range(nviews):
        X = rng.uniform(-0.6, 0.6, (n, 3))
        C = np.array([np.cos(k) * 1.5, np.sin(k) * 1.0, -3.5 - 0.2 * k])
        R, t = look_at(C)
        q = dltcal.project((model, lens), X @ R.T + t) + rng.normal(0, noise, (n, 2))
        bad = rng.choice(n, outliers, replace=False)
        q[bad] += rng.uniform(30, 60, (outliers, 2)) * rng.choice([-1, 1], (outliers, 2))
        views.append((X, q))
    return views


@pytest.fixture
def rng():
    return np.random.default_rng(20261215)


# --- the C library through ctypes -----------------------------------------
# Every struct is an array of the module's own record dtype (python/records.h:
# the struct's layout, by offsetof and sizeof), so that the layout is
# declared once for the C, the Python and the tests.

DT = dltcal._tables.DTYPES


def _ptr(a):
    return a.ctypes.data_as(ctypes.c_void_p)


class Reference:
    """The C functions the tests compare with."""

    def __init__(self, path):
        self.lib = ctypes.CDLL(path)
        assert DT["lens_view"].itemsize == 1400, "dltcal_lens_view is not 1400 bytes"

    def estimate(self, X, q):
        P = np.zeros((3, 4))
        X, q = np.ascontiguousarray(X, float), np.ascontiguousarray(q, float)
        st = self.lib.dltcal_estimate(ctypes.c_size_t(len(X)), _ptr(X), _ptr(q), _ptr(P), None)
        return st, P

    def calibrate(self, X, q):
        """dltcal_calibrate: (status, the camera record)."""
        cam = np.zeros((), DT["camera"])
        X, q = np.ascontiguousarray(X, float), np.ascontiguousarray(q, float)
        st = self.lib.dltcal_calibrate(ctypes.c_size_t(len(X)), _ptr(X), _ptr(q), None,
                                       _ptr(cam), None)
        return st, cam

    def decompose(self, P):
        cam, twin = np.zeros((), DT["camera"]), np.zeros((), DT["camera"])
        P = np.ascontiguousarray(P, float)
        return self.lib.dltcal_decompose(_ptr(P), _ptr(cam), _ptr(twin)), cam, twin

    def project_camframe(self, model, intrinsics, p):
        q = np.zeros((len(p), 2))
        intrinsics, p = np.ascontiguousarray(intrinsics, float), np.ascontiguousarray(p, float)
        st = self.lib.dltcal_project_camframe(model, _ptr(intrinsics), ctypes.c_size_t(len(p)),
                                              _ptr(p), _ptr(q), None, None)
        return st, q

    def calibrate_lens(self, views, model, seed, planar=False):
        arrs, cviews = [], np.zeros(len(views), DT["lens_view"])
        for v, (X, q) in zip(cviews, views):
            X, q = np.ascontiguousarray(X, float), np.ascontiguousarray(q, float)
            out = np.zeros(len(X), np.uint8)
            arrs.append((X, q, out))
            v["n"], v["_world"], v["_image"], v["_outlier"] = (len(X), X.ctypes.data,
                                                               q.ctypes.data, out.ctypes.data)
        opt = np.zeros((), DT["lens_options"])
        opt["lensmodel"], opt["reject_outliers"], opt["seed"] = model, 1, seed
        lens = np.zeros((), DT["lens"])
        fn = self.lib.dltcal_calibrate_planar if planar else self.lib.dltcal_calibrate_lens
        st = fn(ctypes.c_size_t(len(views)), _ptr(cviews), _ptr(opt), _ptr(lens), None)
        poses = [(v["R"].copy(), v["t"].copy()) for v in cviews]
        return st, lens["p"].copy(), poses, [a[2].astype(bool) for a in arrs]


@pytest.fixture(scope="session")
def ref():
    return Reference(os.path.join(BUILD, "libdltcal.so"))


def rig_cameras(cams):
    """dltcal_rig_camera records of dltcal.Camera objects or P matrices."""
    rig = np.zeros(len(cams), DT["rig_camera"])
    for c, cam in zip(rig, cams):
        if isinstance(cam, dltcal.Camera):
            c["has_lens"] = 1
            c["lensmodel"] = list(dltcal.lensmodels()).index(cam.lensmodel)
            c["p"], c["R"], c["t"] = cam._params(), cam.R, cam.t
        else:
            c["P"] = cam
    return rig


def triangulate_c(ref, cams, q):
    """dltcal_triangulate, point by point; cams are dltcal.Camera or P.
    (X, the dltcal_triangulation records)."""
    rig = rig_cameras(cams)
    X = np.zeros((len(q), 3))
    res = np.zeros(len(q), DT["triangulation"])
    for i, qi in enumerate(q):
        qi = np.ascontiguousarray(qi, float)
        Xi = np.zeros(3)
        ri = np.zeros((), DT["triangulation"])
        ref.lib.dltcal_triangulate(ctypes.c_size_t(len(cams)), _ptr(rig), _ptr(qi), None,
                                   _ptr(Xi), _ptr(ri), None)
        X[i], res[i] = Xi, ri
    return X, res


def rig_c(ref, state, bodies, obs, wand_length=0.0, board=None, weight=None,
          reject_outliers=True, start=True):
    """dltcal_rig_calibrate (if start: the start, then the refinement in
    stages), else dltcal_rig_refine, through ctypes on the caller's record
    arrays (changed in place, as the library changes them). Returns
    (status, the report record, the outlier marks)."""
    lib = ref.lib
    lib.dltcal_rig_work_size.restype = ctypes.c_size_t
    outlier = np.zeros(len(obs), np.uint8)
    rig = np.zeros((), DT["rig"])
    board = None if board is None else np.ascontiguousarray(board, float)
    rig["ncams"], rig["_cams"] = len(state), state.ctypes.data
    rig["nbodies"], rig["_bodies"] = len(bodies), bodies.ctypes.data
    rig["nobs"], rig["_obs"] = len(obs), obs.ctypes.data
    rig["_outlier"] = outlier.ctypes.data
    if weight is not None:
        weight = np.ascontiguousarray(weight, float)
        rig["_weight"] = weight.ctypes.data
    rig["wand_length"] = wand_length
    if board is not None:
        rig["nboard"], rig["_board"] = len(board), board.ctypes.data
    nfree = 0
    for s in state:
        n = list(dltcal.lensmodels().values())[s["lensmodel"]]
        nfree += (0 if s["fix_pose"] else 6) + sum(
            (int(s["free"]) >> k) & 1 for k in range(13) if k < n or k == 12)
    nc, no = ctypes.c_size_t(len(state)), ctypes.c_size_t(len(obs))
    size = max(lib.dltcal_rig_work_size(nc, ctypes.c_size_t(6 * len(state)), no),
               lib.dltcal_rig_work_size(nc, ctypes.c_size_t(nfree), no))
    work = np.zeros(size, np.uint8)
    rep = np.zeros((), DT["rig_report"])
    opt = np.zeros((), DT["rig_options"])
    opt["reject_outliers"] = reject_outliers
    call = lib.dltcal_rig_calibrate if start else lib.dltcal_rig_refine
    st = call(_ptr(rig), _ptr(opt), _ptr(work), ctypes.c_size_t(size), _ptr(rep))
    return st, rep, outlier
