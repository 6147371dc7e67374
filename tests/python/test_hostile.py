# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""What a hostile-input review of the module found (each test failed
before its fix): a result of more than numpy's 32 dimensions written past
its end; the kept inputs of a lazy report shared with an ndarray
subclass's buffer; rig indices of 1e300 wrapped to negative ones; a NaN
rotation read from mrcal as none; a start that is no camera refined into
a lens with fx 0; numpy's MemoryError re-made from a message and lost;
integer options wrapped at 2^32; a transform that overflowed into
infinite cameras."""
import numpy as np
import pytest

import dltcal
from conftest import lens_views, pinhole_view
from rigsynth import WAND, Rig


def test_too_many_dimensions_are_refused(rng):
    lead = (1,) * 31  # 31 leading + P's 2 > 32
    with pytest.raises(ValueError, match="too many dimensions"):
        dltcal.compose(np.eye(3), np.eye(3), np.zeros(lead + (3,)))
    with pytest.raises(ValueError, match="too many dimensions"):
        dltcal._camera.rodrigues(np.zeros(lead + (3,)))
    P = dltcal.compose(np.eye(3), np.eye(3), np.zeros((1,) * 29 + (3,)))
    assert P.shape == (1,) * 29 + (3, 4)


class Sub(np.ndarray):
    pass


@pytest.mark.parametrize("wrap", [np.asmatrix, lambda a: a.view(Sub)],
                         ids=["matrix", "subclass"])
def test_a_lazy_report_keeps_its_own_copy(rng, wrap):
    X, q = pinhole_view(rng)
    P0, rep0 = dltcal.estimate(X, q)
    Xs, qs = wrap(X.copy()), wrap(q.copy())
    P, rep = dltcal.estimate(Xs, qs)
    qs[:] += 5  # the caller's array changes after the call
    assert np.array_equal(P, P0)
    assert rep["rms_px"] == rep0["rms_px"]
    cam = dltcal.calibrate(wrap(X.copy()), qs)
    qs[:] = 0
    assert cam.report is not None and np.isfinite(cam.report["rms_px"])


def _wand():
    rng = np.random.default_rng(5)
    t = Rig(rng, 3, "LENSMODEL_PINHOLE", "wand", 30)
    cams = [dltcal.Camera(m, p, R, tt) if k == 0 else (m, p)
            for k, (m, p, R, tt) in enumerate(t.cams)]
    return t, cams


@pytest.mark.parametrize("col,value", [(1, 1e300), (2, 1e300), (1, 2.0 ** 63), (2, 2.0 ** 53)],
                         ids=["body-1e300", "mark-1e300", "body-2^63", "mark-2^53"])
def test_rig_indices_beyond_2_53_are_refused(col, value):
    t, cams = _wand()
    obs = t.obs.copy()
    row = int(np.flatnonzero(obs[:, 2] == 1)[0])
    obs[row, col] = value
    with pytest.raises(dltcal.InvalidError, match="below 2\\^53") as e:
        dltcal.calibrate_rig(cams, obs, bodies="wand", wand_length=WAND)
    assert e.value.observation == row


def test_from_mrcal_refuses_a_nan_rotation():
    mrcal = pytest.importorskip("mrcal")
    m = mrcal.cameramodel(intrinsics=("LENSMODEL_PINHOLE", np.array([1000., 1000, 640, 480])),
                          imagersize=(1280, 960),
                          extrinsics_rt_fromref=np.array([0.3, np.nan, 0.2, 1, 2, 3.]))
    with pytest.raises(dltcal.NonFiniteError, match="from_mrcal: a NaN"):
        dltcal.from_mrcal(m)
    # the C conversion gives NaN, not the identity, for such a vector
    assert np.isnan(dltcal._camera.rodrigues(np.array([0.3, np.nan, 0.2]))).all()


@pytest.mark.parametrize("start", [[0] * 9, [1000, 0, 640, 480, 0, 0, 0, 0, 0],
                                   [1000, 1000, 640, 480, np.nan, 0, 0, 0, 0]],
                         ids=["zeros", "fy-0", "k1-nan"])
def test_a_start_that_is_no_camera_is_refused(rng, start):
    views = lens_views(rng, nviews=3)
    with pytest.raises(ValueError, match="start: expected a camera"):
        dltcal.calibrate_lens(views, start=start)
    with pytest.raises(ValueError, match="start: expected a camera"):
        dltcal.calibrate_planar(views, start=start)


def test_a_view_too_large_keeps_numpy_s_memory_error():
    from numpy.lib.stride_tricks import as_strided
    x, u = np.zeros((1, 3)), np.zeros((1, 2))
    big = (as_strided(x, (2 ** 40, 3), (0, 8)), as_strided(u, (2 ** 40, 2), (0, 8)))
    with pytest.raises(MemoryError):
        dltcal.calibrate_lens([big])


@pytest.mark.parametrize("kw", [{"max_iterations": 2 ** 31}, {"max_iterations": 2 ** 32},
                                {"ransac_max_iterations": 2 ** 32}, {"seed": 2 ** 64},
                                {"ransac_px": float("nan")}, {"ransac_px": None},
                                {"confidence": 1.0}, {"k_sigma": -1.0}, {"k_sigma": "5"}],
                         ids=lambda kw: "-".join("%s=%r" % i for i in kw.items()))
def test_lens_options_out_of_range_are_named(rng, kw):
    views = lens_views(rng, nviews=2)
    name = next(iter(kw))
    with pytest.raises(ValueError, match="^%s: expected" % name):
        dltcal.calibrate_lens(views, **kw)


def test_integer_options_of_the_others_are_named(rng):
    X, q = pinhole_view(rng)
    with pytest.raises(ValueError, match="^max_iterations: expected"):
        dltcal.calibrate(X, q, max_iterations=2 ** 32)
    cam = dltcal.calibrate(X, q)
    with pytest.raises(ValueError, match="^max_iterations: expected"):
        dltcal.triangulate([cam, cam], np.zeros((1, 2, 2)), max_iterations=2 ** 31)
    t, cams = _wand()
    for kw, name in (({"max_iterations": 2 ** 32}, "max_iterations"),
                     ({"k_sigma": float("nan")}, "k_sigma"), ({"fix_pose": True}, "fix_pose"),
                     ({"fix_pose": None}, "fix_pose")):
        with pytest.raises(ValueError, match="^%s: expected" % name):
            dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND, **kw)
    w = np.ones(len(t.obs))
    w[7] = -1
    with pytest.raises(dltcal.InvalidError, match="weights") as e:
        dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND, weights=w)
    assert e.value.observation == 7


def test_a_transform_that_overflows_is_refused():
    t, cams = _wand()
    rig = dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND)
    with pytest.raises(dltcal.NonFiniteError, match="transform"):
        rig.transform(s=1e308)
    with pytest.raises(dltcal.NonFiniteError, match="transform"):
        rig.transform(t=[1e308, 0, 0])
    moved = rig.transform(s=2.0)
    assert np.isfinite(moved.centres).all()


def test_read_only_arrays_stay_read_only(rng):
    """numpy lets the owner of an array's data be made writeable again:
    Camera's R changed under project(), a rig's report changed its cameras.
    What the module hands out are views of read-only arrays."""
    c = dltcal.Camera(intrinsics=[1000, 1000, 640, 480])
    for a in (c.R, c.t, c.intrinsics):
        with pytest.raises(ValueError):
            a.flags.writeable = True
    t, cams = _wand()
    rig = dltcal.calibrate_rig(cams, t.obs, bodies="wand", wand_length=WAND)
    p = rig.cameras[1].report["p"]
    with pytest.raises(ValueError):
        p.flags.writeable = True
    with pytest.raises(ValueError):
        rig.bodies["x"][:] = 0
    X, q = pinhole_view(rng)
    _, rep = dltcal.estimate(X, q)
    with pytest.raises(ValueError):
        rep.record.flags.writeable = True
    assert np.isfinite(rig.wand_lengths()["mean"])  # still works on its own copies
