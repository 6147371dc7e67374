# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""Every status of the C library has its exception class, and each status
the module can meet is raised, with the C message and, where the report
names one, the point or the view."""
import inspect
import re

import numpy as np
import pytest

import dltcal
from dltcal import _dltcal
from conftest import lens_views, look_at, pinhole_view

STATUSES = [s for s in _dltcal.statuses() if s[0] != 0]


def class_name(word):
    """The rule of dltcal/_errors.py: each part capitalized, then Error
    (unless the word already ends in "error")."""
    name = "".join(w.capitalize() for w in word.split("-"))
    return name if name.endswith("Error") else name + "Error"


def test_a_class_per_status():
    """The classes are written out in dltcal/_errors.py (not made at import
    from the C list), one per status of DLTCAL_STATUS_LIST, named by the
    rule, documented, and nothing else."""
    assert len(STATUSES) >= 22
    assert set(dltcal.STATUS_ERRORS) == {s[0] for s in STATUSES}
    for code, enum, word, _message in STATUSES:
        cls = dltcal.STATUS_ERRORS[code]
        assert issubclass(cls, dltcal.Error) and cls.status == code and cls.name == word
        assert cls.__name__ == class_name(word), (cls.__name__, word)
        assert getattr(dltcal, cls.__name__) is cls and cls.__name__ in dltcal.__all__
        assert cls.__doc__.startswith("%s (%s, %d): " % (word, enum, code)), cls.__doc__
        assert len(cls.__doc__) >= 60 and cls.__module__ == "dltcal"
    source = inspect.getsource(dltcal._errors)
    assert "globals()" not in source and "type(" not in source
    for cls in dltcal.STATUS_ERRORS.values():
        assert re.search(r"^class %s\(Error\b" % cls.__name__, source, re.M), cls.__name__
    defined = {c for c in vars(dltcal._errors).values()
               if isinstance(c, type) and issubclass(c, dltcal.Error) and c is not dltcal.Error}
    assert len(defined) == len(STATUSES)
    assert dltcal.TooFewError is dltcal.TooFewPointsError
    for cls in (dltcal.InvalidError, dltcal.NonFiniteError, dltcal.BadInputError):
        assert issubclass(cls, ValueError)
    assert issubclass(dltcal.IoError, OSError) and issubclass(dltcal.OutOfMemoryError, MemoryError)


@pytest.mark.parametrize("code", [s[0] for s in STATUSES])
def test_each_status_raises_its_class(code):
    """What the module raises for a status, the statuses it cannot meet
    (the workflow's files, the solver's failure) included."""
    with pytest.raises(dltcal.STATUS_ERRORS[code]) as e:
        dltcal._errors.raise_status(code, "what", index=3, pair=(1, 2))
    assert e.value.status == code and e.value.message.startswith("what: ")
    assert dict((s[0], s[3]) for s in STATUSES)[code] in str(e.value)
    assert e.value.index == 3 and e.value.pair == (1, 2) and e.value.view is None
    assert "point 3" in str(e.value) and "cameras 1 and 2" in str(e.value)


def expect(cls, fn, *args, **kw):
    with pytest.raises(cls) as e:
        fn(*args, **kw)
    assert isinstance(e.value, dltcal.Error) and e.value.status == cls.status
    return e.value


def test_pinhole_statuses(rng):
    X, q = pinhole_view(rng)
    expect(dltcal.TooFewPointsError, dltcal.estimate, X[:5], q[:5])
    Xn = X.copy()
    Xn[7, 1] = np.nan
    e = expect(dltcal.NonFiniteError, dltcal.estimate, Xn, q)
    assert e.index == 7 and "point 7" in str(e)
    assert expect(dltcal.NonFiniteError, dltcal.calibrate, Xn, q).index == 7
    Xs = np.stack([X, Xn, X])
    e = expect(dltcal.NonFiniteError, dltcal.estimate, Xs, np.stack([q, q, q]))
    assert e.where == (1,) and e.index == 7
    Xp = X.copy()
    Xp[:, 2] = 0
    expect(dltcal.CoplanarError, dltcal.estimate, Xp, q)
    qm = q.copy()
    qm[:, 0] = 1280 - qm[:, 0]
    expect(dltcal.MirroredError, dltcal.estimate, X, qm)
    expect(dltcal.SingularError, dltcal.decompose, np.hstack([np.ones((3, 3)), np.ones((3, 1))]))
    expect(dltcal.NonFiniteError, dltcal.decompose, np.full((3, 4), np.inf))


def board(n=8, s=0.05):
    g = np.stack(np.meshgrid(np.arange(n), np.arange(n)), -1).reshape(-1, 2) * s
    return np.hstack([g - g.mean(0), np.zeros((len(g), 1))])


def board_view(rng, tilt, t):
    a = np.radians(tilt)
    R = np.array([[1, 0, 0], [0, np.cos(a[0]), -np.sin(a[0])], [0, np.sin(a[0]), np.cos(a[0])]])
    R = R @ np.array([[np.cos(a[1]), 0, np.sin(a[1])], [0, 1, 0],
                      [-np.sin(a[1]), 0, np.cos(a[1])]])
    X = board()
    cam = dltcal.Camera(intrinsics=[1000, 1000, 640, 480], R=R, t=t)
    return X, cam.project(X) + rng.normal(0, 0.1, (len(X), 2))


def test_planar_statuses(rng):
    views = [board_view(rng, (20 * np.cos(k), 25 * np.sin(k)), (0.02 * k, 0, 1.0 + 0.1 * k))
             for k in range(4)]
    assert dltcal.calibrate_planar(views, lensmodel="LENSMODEL_PINHOLE").rms <= 0.5
    expect(dltcal.TooFewViewsError, dltcal.calibrate_planar, views[:2], skew=True)
    par = [board_view(rng, (20, 10), (0.05 * k, 0, 1.0 + 0.1 * k)) for k in range(3)]
    expect(dltcal.ParallelBoardsError, dltcal.calibrate_planar, par)
    edge = list(views)
    edge[2] = (views[2][0], np.array([[100 + 3.0 * i, 200 + 1.5 * i] for i in range(64)]))
    e = expect(dltcal.EdgeOnError, dltcal.calibrate_planar, edge)
    assert e.view == 2 and "view 2" in str(e)
    cal = dltcal.calibrate_planar(edge, skip_bad_views=True, lensmodel="LENSMODEL_PINHOLE")
    assert cal.report["views"][2]["status"] == dltcal.EdgeOnError.status
    line = list(views)
    Xl = views[1][0].copy()
    Xl[:, 1] = 0
    line[1] = (Xl, views[1][1])
    expect(dltcal.DegenerateError, dltcal.calibrate_planar, line)
    off = list(views)
    Xo = views[0][0].copy()
    Xo[5, 2] = 1e-3
    off[0] = (Xo, views[0][1])
    expect(dltcal.InvalidError, dltcal.calibrate_planar, off)
    expect(dltcal.TooFewPointsError, dltcal.calibrate_planar,
           views[:3] + [(views[3][0][:3], views[3][1][:3])])


def test_lens_statuses(rng):
    views = lens_views(rng, nviews=2)
    expect(dltcal.InvalidError, dltcal.calibrate_lens, views, confidence=2.0)
    expect(dltcal.InvalidError, dltcal.calibrate_lens, [])
    e = expect(dltcal.TooFewPointsError, dltcal.calibrate_lens,
               [views[0], (views[1][0][:5], views[1][1][:5])])
    assert e.view == 1
    expect(dltcal.UnsupportedError, dltcal.project, ("LENSMODEL_CAHVOR", np.ones(9)),
           np.ones((1, 3)))


def test_rig_statuses(rng):
    cams = []
    for C in ([-1.0, 0, -4], [1.0, 0, -4], [0, 1.0, -4]):
        R, t = look_at(np.array(C))
        cams.append(dltcal.Camera(intrinsics=[1000, 1000, 640, 480], R=R, t=t))
    X = rng.uniform(-0.5, 0.5, (5, 3))
    q = np.stack([c.project(X) for c in cams], axis=1)
    q[2, 1:] = np.nan
    Xt, rep = dltcal.triangulate(cams, q)
    assert rep["status"][2] == dltcal.UnseenError.status and np.all(np.isnan(Xt[2]))
    e = expect(dltcal.UnseenError, dltcal.triangulate, cams, q, strict=True)
    assert e.index == 2 and e.where == (2,)
    same = [cams[0], cams[0]]
    _, rep = dltcal.triangulate(same, q[:, :1].repeat(2, axis=1))
    assert np.all(rep["status"] == dltcal.ParallelRaysError.status)
    expect(dltcal.ParallelRaysError, dltcal.triangulate, same, q[:, :1].repeat(2, axis=1),
           strict=True)
    behind = dltcal.Camera(intrinsics=[1000, 1000, 640, 480], R=np.diag([1.0, -1, -1]),
                           t=[0, 0, -4.0])
    qb = np.stack([cams[0].project(X), cams[1].project(X), behind.project(X)], axis=1)
    e = expect(dltcal.BehindCameraError, dltcal.triangulate, cams[:2] + [behind], qb,
               strict=True)
    assert e.camera == 2 and e.index == 0 and "camera 2" in str(e)
    # dltcal_triangulate_batch reports a singular P per point (its header
    # says it returns ESINGULAR for the call): strict raises it either way
    expect(dltcal.SingularError, dltcal.triangulate, [np.ones((3, 4)), cams[0]], q[:, :2],
           strict=True)
    expect(dltcal.NonFiniteError, dltcal.triangulate, [np.full((3, 4), np.nan), cams[0]],
           q[:, :2])
