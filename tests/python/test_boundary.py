# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""What the module takes at its boundary, by rule (issue 22, items 12 and
21): a camera is checked when it is made (finite, fx and fy > 0, R a
rotation to 1e-9, a whole positive imager size) and never changes after;
for every function and every array argument, a masked array is refused
(its mask would be ignored) unless the argument has a missing value
(triangulate's pixels: a masked value is NaN, an unseen camera), and
8-bit integers are refused (a pixel past 255 wrapped before it came
here). Each case failed before the rule: a reflection or ones((3, 3))
became the identity, zeros a rotation of pi, (1.5, 2) was truncated,
t = inf was kept, masks were ignored and uint8 pixels accepted."""
import numpy as np
import pytest

import dltcal
from conftest import K_TRUE, lens_views, look_at, pinhole_view

INTR = [1000.0, 1000.0, 640.0, 480.0]
R0, T0 = look_at(np.array([0.3, -0.2, -4.0]))


def rot(axis, angle):
    """The rotation about axis by angle (Rodrigues' formula)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * Kx + (1 - np.cos(angle)) * Kx @ Kx


@pytest.mark.parametrize("R,why", [
    (np.diag([1.0, 1.0, -1.0]), "a reflection"),
    (-np.eye(3), "a reflection"),
    (np.ones((3, 3)), "not a rotation"),
    (np.zeros((3, 3)), "not a rotation"),
    (2 * np.eye(3), "not a rotation"),
    (np.round(rot([1, 2, 3], 0.7), 6), "not a rotation"),
], ids=["flip-z", "minus-identity", "ones", "zeros", "scaled", "rounded-1e-6"])
def test_camera_refuses_what_is_no_rotation(R, why):
    with pytest.raises(dltcal.InvalidError, match="R is not a rotation") as e:
        dltcal.Camera(intrinsics=INTR, R=R)
    assert isinstance(e.value, ValueError)
    if why == "a reflection":
        assert "reflection" in str(e.value)


def test_camera_takes_a_rotation_to_1e_9():
    R = rot([1, 2, 3], 0.7)
    for eps in (0, 1e-12, 3e-11):
        cam = dltcal.Camera(intrinsics=INTR, R=R + eps)
        assert np.array_equal(cam.R, R + eps)
    with pytest.raises(dltcal.InvalidError):
        dltcal.Camera(intrinsics=INTR, R=R + 1e-9)


@pytest.mark.parametrize("kw,cls,words", [
    (dict(t=[0, 0, np.inf]), dltcal.NonFiniteError, "t"),
    (dict(t=[np.nan, 0, 4]), dltcal.NonFiniteError, "t"),
    (dict(R=np.full((3, 3), np.nan)), dltcal.NonFiniteError, "R"),
    (dict(intrinsics=[1000, np.inf, 640, 480]), dltcal.NonFiniteError, "fy"),
    (dict(intrinsics=[0, 1000, 640, 480]), dltcal.InvalidError, "fx and fy must be > 0"),
    (dict(intrinsics=[1000, -5, 640, 480]), dltcal.InvalidError, "fx and fy must be > 0"),
    (dict(skew=np.nan), dltcal.NonFiniteError, "skew"),
    (dict(imagersize=(1.5, 2)), dltcal.InvalidError, "whole numbers"),
    (dict(imagersize=(0, 480)), dltcal.InvalidError, "whole numbers"),
    (dict(imagersize=(-640, 480)), dltcal.InvalidError, "whole numbers"),
    (dict(imagersize=(np.nan, 480)), dltcal.InvalidError, "whole numbers"),
    (dict(imagersize=(2 ** 31, 480)), dltcal.InvalidError, "whole numbers"),
    (dict(imagersize=(True, 480)), TypeError, "imagersize"),
    (dict(imagersize=640), TypeError, "imagersize"),
    (dict(imagersize=("640", 480)), TypeError, "imagersize"),
], ids=["t-inf", "t-nan", "R-nan", "fy-inf", "fx-0", "fy-negative", "skew-nan",
        "size-1.5", "size-0", "size-negative", "size-nan", "size-2^31", "size-bool",
        "size-scalar", "size-string"])
def test_camera_refuses_what_is_no_camera(kw, cls, words):
    args = dict(intrinsics=INTR, R=R0, t=T0)
    args.update(kw)
    with pytest.raises(cls, match=words):
        dltcal.Camera(**args)


def test_camera_keeps_whole_sizes_of_any_type():
    for size in ((640, 480), (640.0, 480.0), np.array([640, 480], np.int32),
                 (np.int64(640), np.float32(480))):
        assert dltcal.Camera(intrinsics=INTR, imagersize=size).imagersize == (640, 480)


def test_camera_cannot_change():
    cam = dltcal.Camera(intrinsics=INTR, R=R0, t=T0)
    for name, value in (("R", np.ones((3, 3))), ("t", [0, 0, np.inf]), ("intrinsics", INTR),
                        ("imagersize", (1.5, 2))):
        with pytest.raises(AttributeError, match="replace"):
            setattr(cam, name, value)
    for a in (cam.R, cam.t, cam.intrinsics):
        with pytest.raises(ValueError, match="read-only"):
            a[0] = 5
    with pytest.raises(dltcal.InvalidError, match="R is not a rotation"):
        cam.replace(R=np.ones((3, 3)))
    moved = cam.replace(t=[0, 0, 5.0])
    assert np.array_equal(moved.R, cam.R) and np.array_equal(moved.t, [0, 0, 5])


def test_lens_pairs_are_checked_too():
    with pytest.raises(dltcal.InvalidError, match="fx and fy"):
        dltcal.project(("LENSMODEL_PINHOLE", [0, 1000, 640, 480]), np.ones((2, 3)))
    with pytest.raises(dltcal.NonFiniteError):
        dltcal.project(("LENSMODEL_OPENCV4", [1000, 1000, 640, 480, np.nan, 0, 0, 0]),
                       np.ones((2, 3)))


# --- every function, every array argument ---------------------------------

def calls(rng):
    """(name, function, arguments, array arguments, arguments whose mask is
    a missing value) for every function of the module that takes arrays."""
    X, q = pinhole_view(rng, n=20, noise=0.1)
    P, _ = dltcal.estimate(X, q)
    cams = [dltcal.Camera(intrinsics=INTR, R=R, t=t) for R, t in
            (look_at(np.array(C)) for C in ([-1.0, 0, -4], [1.0, 0, -4]))]
    Xt = rng.uniform(-0.5, 0.5, (5, 3))
    qt = np.stack([c.project(Xt) for c in cams], axis=1)
    views = lens_views(rng, nviews=3, n=40, noise=0.1)
    board = np.stack(np.meshgrid(np.arange(6), np.arange(6)), -1).reshape(-1, 2) * 0.05
    bviews = []
    for k in range(3):
        R = rot([1, 0.2 * k, 0], 0.3 + 0.2 * k)
        c = dltcal.Camera(intrinsics=INTR, R=R, t=[0, 0, 1.0])
        bviews.append((board, c.project(np.hstack([board, np.zeros((36, 1))]))))
    Ps = [c.P for c in cams]
    return [
        ("estimate", dltcal.estimate, dict(points=X, pixels=q), ("points", "pixels"), ()),
        ("calibrate", dltcal.calibrate, dict(points=X, pixels=q), ("points", "pixels"), ()),
        ("decompose", dltcal.decompose, dict(P=P), ("P",), ()),
        ("compose", dltcal.compose, dict(K=K_TRUE, R=R0, t=T0), ("K", "R", "t"), ()),
        ("project", dltcal.project, dict(camera_or_lens=cams[0], points=Xt), ("points",), ()),
        ("project-lens", dltcal.project, dict(camera_or_lens=("LENSMODEL_PINHOLE", INTR),
                                              points=Xt), ("camera_or_lens",), ()),
        ("triangulate", dltcal.triangulate, dict(cameras=Ps, pixels=qt),
         ("cameras", "pixels"), ("pixels",)),
        ("Camera", dltcal.Camera, dict(intrinsics=INTR, R=R0, t=T0), ("intrinsics", "R", "t"),
         ()),
        ("calibrate_lens", lambda views: dltcal.calibrate_lens(views, reject_outliers=False),
         dict(views=views), ("views",), ()),
        ("calibrate_planar", lambda views: dltcal.calibrate_planar(
            views, lensmodel="LENSMODEL_PINHOLE", reject_outliers=False),
         dict(views=bviews), ("views",), ()),
    ], (cams, qt)


def masked(a):
    a = np.asarray(a, float)
    return np.ma.masked_array(a, mask=np.zeros(a.shape, bool))


def replaced(args, name, how):
    """args with argument name replaced (each array of a list of views or
    cameras, the intrinsics of a lens pair)."""
    out = dict(args)
    if name == "views":
        out[name] = [tuple(how(x) for x in v) for v in args[name]]
    elif name == "cameras":
        out[name] = [how(x) for x in args[name]]
    elif name == "camera_or_lens":
        out[name] = (args[name][0], how(args[name][1]))
    else:
        out[name] = how(args[name])
    return out


def cases(refused_only):
    rng = np.random.default_rng(5)
    table, _ = calls(rng)
    return [(c[0], a) for c in table for a in c[3] if not (refused_only and a in c[4])]


def call_of(rng, fname):
    table, _ = calls(rng)
    return next(c for c in table if c[0] == fname)[1:3]


@pytest.mark.parametrize("fname,arg", cases(True))
def test_every_array_argument_refuses_a_mask(rng, fname, arg):
    fn, args = call_of(rng, fname)
    fn(**args)
    with pytest.raises(TypeError, match="masked array"):
        fn(**replaced(args, arg, masked))


@pytest.mark.parametrize("fname,arg", cases(False))
@pytest.mark.parametrize("dtype", [np.uint8, np.int8])
def test_every_array_argument_refuses_8_bit_integers(rng, fname, arg, dtype):
    fn, args = call_of(rng, fname)
    with pytest.raises(TypeError, match="8-bit integers"):
        fn(**replaced(args, arg, lambda a: np.clip(np.round(np.asarray(a, float)),
                                                   0, 127).astype(dtype)))


def test_16_bit_integer_pixels_are_exact(rng):
    X, q = pinhole_view(rng, n=30, noise=0.0)
    qi = np.round(q)
    P1, _ = dltcal.estimate(X, qi.astype(np.int16))
    P2, _ = dltcal.estimate(X, qi)
    assert P1.tobytes() == P2.tobytes()


def test_triangulate_honours_a_mask_as_nan(rng):
    _, (cams, qt) = calls(rng)
    cams = cams + [dltcal.Camera(intrinsics=INTR, R=R, t=t)
                   for R, t in [look_at(np.array([0, 1.0, -4]))]]
    X = rng.uniform(-0.5, 0.5, (6, 3))
    q = np.stack([c.project(X) for c in cams], axis=1)
    mask = np.zeros(q.shape, bool)
    mask[1, 2, 0] = True      # camera 2 does not see point 1 (u masked)
    mask[3, 1:, :] = True     # point 3 seen by camera 0 alone
    qm = np.ma.masked_array(q + 1e6 * mask, mask=mask)
    qn = np.where(mask, np.nan, q)
    Xm, rm = dltcal.triangulate(cams, qm, full=True)
    Xn, rn = dltcal.triangulate(cams, qn, full=True)
    assert Xm.tobytes() == Xn.tobytes() and np.array_equal(rm["ncams"], rn["ncams"])
    assert rm["ncams"][1] == 2 and rm["status"][3] == dltcal.UnseenError.status
    with pytest.raises(TypeError, match="8-bit"):
        dltcal.triangulate(cams, np.ma.masked_array(q.astype(np.uint8), mask=mask))
