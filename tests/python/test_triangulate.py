# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""triangulate: equal to dltcal_triangulate point by point (every field of
the report with full=True, the statuses alone by default), broadcasting
over points, NaN for the unseen (and for masked pixels); cameras as
dltcal.Camera (lens models), P matrices and mrcal models."""
import numpy as np
import pytest

import dltcal
from conftest import MODELS_RIG, look_at, triangulate_c


def rig():
    cams = []
    for k, C in enumerate(([-1.2, 0.1, -4], [1.1, -0.2, -4.2], [0.1, 1.3, -3.8], [0.2, -1.0, -4])):
        R, t = look_at(np.array(C))
        model, intr = MODELS_RIG[k % len(MODELS_RIG)]
        cams.append(dltcal.Camera(model, intr, R=R, t=t))
    return cams


def test_triangulate_equals_c_and_truth(rng, ref):
    cams = rig()
    X = rng.uniform(-0.5, 0.5, (40, 3))
    q = np.stack([c.project(X) for c in cams], axis=1)
    q += rng.normal(0, 0.2, q.shape)
    q[3, 2] = np.nan
    q[5, 1:] = np.nan
    Xt, rep = dltcal.triangulate(cams, q, full=True)
    Xc, res = triangulate_c(ref, cams, q)
    assert Xt.tobytes() == Xc.tobytes()
    for name in res.dtype.names:
        assert rep[name].tobytes() == res[name].tobytes(), name
    X2, rep2 = dltcal.triangulate(cams, q)
    assert X2.tobytes() == Xc.tobytes() and list(rep2) == ["status"]
    assert np.array_equal(rep2["status"], res["status"])
    assert rep["status"][5] == dltcal.UnseenError.status and np.all(np.isnan(Xt[5]))
    assert rep["ncams"][3] == 3 and rep["ncams"][0] == 4
    ok = rep["status"] == 0
    assert np.max(np.abs(Xt[ok] - X[ok])) <= 5e-3
    assert rep["sigma"].shape == (40, 3) and rep["cov"].shape == (40, 3, 3)
    assert np.all(rep["rms_px"][ok] <= 1.0)


def test_triangulate_broadcasts_as_a_loop(rng):
    cams = rig()
    X = rng.uniform(-0.5, 0.5, (3, 5, 3))
    q = np.stack([c.project(X) for c in cams], axis=-2)
    assert q.shape == (3, 5, 4, 2)
    Xt, rep = dltcal.triangulate(cams, q)
    assert Xt.shape == (3, 5, 3) and rep["status"].shape == (3, 5)
    for i in range(3):
        for j in range(5):
            Xij, rij = dltcal.triangulate(cams, q[i, j])
            assert Xij.shape == (3,) and Xij.tobytes() == Xt[i, j].tobytes()


def test_projection_matrices_and_mrcal_models(rng):
    mrcal = pytest.importorskip("mrcal")
    pin = [dltcal.Camera("LENSMODEL_PINHOLE", [1000, 990, 640, 480], R=c.R, t=c.t)
           for c in rig()]
    X = rng.uniform(-0.5, 0.5, (10, 3))
    q = np.stack([c.project(X) for c in pin], axis=1)
    X1, _ = dltcal.triangulate([c.P * (-2.5) for c in pin], q)
    assert np.max(np.abs(X1 - X)) <= 1e-9
    X2, _ = dltcal.triangulate([c.to_mrcal((1280, 960)) for c in rig()],
                               np.stack([c.project(X) for c in rig()], axis=1))
    assert np.max(np.abs(X2 - X)) <= 1e-9
    assert isinstance(rig()[0].to_mrcal((1280, 960)), mrcal.cameramodel)
    with pytest.raises(ValueError, match=r"pixels: expected shape \(\.\.\., 4, 2\)"):
        dltcal.triangulate(pin, q[:, :3])
    with pytest.raises(TypeError, match=r"cameras\[1\]: expected real numbers"):
        dltcal.triangulate([pin[0], "camera"], q[:, :2])
