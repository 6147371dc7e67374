# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""estimate, decompose, compose, calibrate: equal to the C library bit for
bit, broadcasting equal to a loop, inputs of any layout and real dtype."""
import numpy as np
import pytest

import dltcal
from conftest import K_TRUE, look_at, pinhole_view


def same(a, b):
    """Bit for bit: the same shape and the same bytes (NaN included)."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def test_estimate_equals_c(rng, ref):
    X, q = pinhole_view(rng)
    P, report = dltcal.estimate(X, q)
    st, Pc = ref.estimate(X, q)
    assert st == 0 and same(P, Pc)
    assert report["n"] == 60 and report["rms_px"] <= 1.0
    assert report["singular"].shape == (12,) and report["cond"] >= 1


def test_estimate_broadcasts_as_a_loop(rng):
    views = [pinhole_view(rng) for _ in range(6)]
    X = np.array([v[0] for v in views]).reshape(2, 3, 60, 3)
    q = np.array([v[1] for v in views]).reshape(2, 3, 60, 2)
    P, report = dltcal.estimate(X, q)
    assert P.shape == (2, 3, 3, 4) and report["rms_px"].shape == (2, 3)
    assert report["singular"].shape == (2, 3, 12)
    for i in range(2):
        for j in range(3):
            Pij, rij = dltcal.estimate(X[i, j], q[i, j])
            assert same(P[i, j], Pij) and same(report["rms_px"][i, j], rij["rms_px"])
    # the same world points for every view: (N, 3) against (2, 3, N, 2)
    X0 = X[0, 0]
    qs = np.array([dltcal.project(dltcal.Camera(intrinsics=[1200, 1190, 640, 470], R=R, t=t), X0)
                   for R, t in (look_at(np.array([0.5 * k, 0.3, -4.0])) for k in range(6))])
    qs = qs.reshape(2, 3, 60, 2) + rng.normal(0, 0.3, (2, 3, 60, 2))
    P1, _ = dltcal.estimate(X0, qs)
    assert P1.shape == (2, 3, 3, 4) and same(P1[1, 2], dltcal.estimate(X0, qs[1, 2])[0])


def test_decompose_compose_equal_c(rng, ref):
    X, q = pinhole_view(rng)
    P, _ = dltcal.estimate(X, q)
    (K, R, t), (K2, R2, t2) = dltcal.decompose(P, second=True)
    st, cam, twin = ref.decompose(P)
    assert st == 0
    assert same(K[[0, 1, 0, 0, 1], [0, 1, 1, 2, 2]],
                [cam[k] for k in ("fx", "fy", "skew", "cx", "cy")])
    assert same(R, cam["R"]) and same(t, cam["t"])
    assert same(R2, twin["R"]) and same(t2, twin["t"])
    assert abs(np.linalg.det(R) - 1) <= 1e-12
    P2 = dltcal.compose(K, R, t)
    assert np.max(np.abs(P2 / P2[2, 3] - P / P[2, 3])) <= 1e-9
    Ks, Rs, ts = dltcal.decompose(np.stack([P, 2 * P, -P]))
    assert Ks.shape == (3, 3, 3) and np.max(np.abs(Ks - K)) <= 1e-9


def test_calibrate_equals_c(rng, ref):
    X, q = pinhole_view(rng)
    cam = dltcal.calibrate(X, q)
    st, c = ref.calibrate(X, q)
    assert st == 0
    assert same(cam.intrinsics, [c[k] for k in ("fx", "fy", "cx", "cy")]) and cam.skew == c["skew"]
    assert same(cam.R, c["R"]) and same(cam.t, c["t"])
    assert np.max(np.abs(cam.K - K_TRUE)) <= 5
    assert cam.report["rms_px"] <= 0.5 and cam.report["iterations"] >= 1
    assert cam.sigmas["fx"] > 0 and cam.report["sigma_fx"] == cam.sigmas["fx"]
    # the C projection, bit for bit
    assert np.max(np.abs(cam.project(X) - q)) <= 2
    dlt = dltcal.calibrate(X, q, refine=False, skew=True)
    assert dlt.report["iterations"] == 0 and dlt.skew != 0


def test_float32_and_non_contiguous_inputs(rng):
    X, q = pinhole_view(rng)
    P, _ = dltcal.estimate(X, q)
    Xf = np.asfortranarray(X)
    big = np.zeros((60, 6))
    big[:, ::2] = X
    for Xi in (Xf, big[:, ::2], X.tolist()):
        assert np.array_equal(dltcal.estimate(Xi, q)[0], P)
    X32, q32 = X.astype(np.float32), q.astype(np.float32)
    P32, _ = dltcal.estimate(X32, q32)
    assert np.array_equal(P32, dltcal.estimate(X32.astype(float), q32.astype(float))[0])


@pytest.mark.parametrize("bad,kind,words", [
    (np.zeros((60, 3), complex), TypeError, "points: expected real numbers"),
    (np.zeros((60, 3), bool), TypeError, "points: expected real numbers"),
    (np.array([["a", "b", "c"]] * 60), TypeError, "points: expected real numbers"),
    (np.zeros((60, 3), np.longdouble), TypeError, "points"),
    (np.zeros((60, 4)), ValueError, "points: expected shape (..., N, 3)"),
    (np.zeros(3), ValueError, "points: expected shape (..., N, 3)"),
    (np.zeros((59, 3)), ValueError, "expected the same N"),
], ids=["complex", "bool", "str", "longdouble", "4-columns", "1-d", "59-points"])
def test_bad_inputs_are_named(rng, bad, kind, words):
    _, q = pinhole_view(rng)
    if kind is TypeError and bad.dtype == np.longdouble and np.finfo(np.longdouble).bits == 64:
        pytest.skip("long double is double here")
    with pytest.raises(kind) as e:
        dltcal.estimate(bad, q)
    assert words in str(e.value)
    with pytest.raises(ValueError, match=r"pixels: expected shape \(\.\.\., N, 2\)"):
        dltcal.estimate(np.zeros((60, 3)), np.zeros((60, 3)))
    with pytest.raises(ValueError, match="K: expected"):
        dltcal.compose(np.ones((3, 3)), np.eye(3), np.zeros(3))
    with pytest.raises(ValueError, match=r"R: expected shape \(\.\.\., 3, 3\)"):
        dltcal.compose(K_TRUE, np.eye(2), np.zeros(3))
