# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""The binding's shape (issue 23 item 4): each record declared once
(python/records.h) and used by the C, the Python and these tests; reports
that are the C records themselves; one broadcasting rule for every
function; no circular import among the package's files."""
import ast
import ctypes
import os
import re

import numpy as np
import pytest

import dltcal
from conftest import BUILD, DT, pinhole_view

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
PKG = os.path.join(ROOT, "python", "dltcal")


def test_each_record_is_its_struct():
    """Sizes the C library itself gives (dltcal_rig_work_size's formula, a
    struct copied whole by the library) and the fields' layout: no two
    fields overlap, all inside the struct."""
    assert DT["lens_view"].itemsize == 1400
    assert DT["camera"].itemsize == 17 * 8 and DT["rig_obs"].itemsize == 24
    for name, dt in DT.items():
        spans = sorted((off, off + f.itemsize) for f, off in dt.fields.values())
        assert spans[-1][1] <= dt.itemsize, name
        assert all(a[1] <= b[0] for a, b in zip(spans, spans[1:])), name
    lib = ctypes.CDLL(os.path.join(BUILD, "libdltcal.so"))
    # dltcal_lens_from_camera copies a whole dltcal_camera into a lens and a
    # pose: the records' fields land where the library puts them
    cam = np.zeros((), DT["camera"])
    cam["fx"], cam["fy"], cam["skew"], cam["cx"], cam["cy"] = 1000, 990, 3, 640, 480
    cam["R"], cam["t"] = np.eye(3)[[1, 2, 0]], [1, 2, 3]
    lens, pose = np.zeros((), DT["lens"]), np.zeros(12)
    assert lib.dltcal_lens_from_camera(cam.ctypes.data, lens.ctypes.data, pose.ctypes.data) == 0
    assert lens["lensmodel"] == 0 and list(lens["p"][:4]) == [1000, 990, 640, 480]
    assert lens["p"][dltcal.param_names().index("skew")] == 3
    assert np.array_equal(pose[:9].reshape(3, 3), cam["R"]) and list(pose[9:]) == [1, 2, 3]


def test_the_field_lists_are_written_once():
    """Outside records.h no C file names the reports' fields, no Python
    file keeps a list of them, and the tests build their ctypes structs on
    the module's dtypes (conftest.py's DT), not on their own lists."""
    with open(os.path.join(ROOT, "python", "records.h")) as f:
        records = f.read()
    for field in ("rms_dlt_px", "dltdv_res_px", "ransac_iterations", "sigma_centre"):
        assert field in records
        for d, names in ((os.path.join(ROOT, "python"), None), (PKG, None)):
            for name in os.listdir(d):
                if name.endswith((".c", ".py")) and name != "records.h":
                    with open(os.path.join(d, name)) as f:
                        code = f.read()
                    code = re.sub(r'"""(.*?)"""', "", code, flags=re.S)  # docstrings
                    code = re.sub(r"/\*.*?\*/", "", code, flags=re.S)     # comments
                    assert field not in code, (name, field)
    with open(os.path.join(os.path.dirname(__file__), "conftest.py")) as f:
        assert "_fields_" not in f.read()


def test_reports_are_the_records():
    X, q = pinhole_view(np.random.default_rng(1))
    _P, report = dltcal.estimate(X, q)
    assert list(report) == list(DT["report"].names) and report.record.dtype == DT["report"]
    assert isinstance(report["n"], int) and isinstance(report["rms_px"], float)
    assert report["singular"].shape == (12,) and dict(report)["n"] == 60
    assert "_anything" not in report and "nope" not in report
    with pytest.raises(KeyError):
        report["nope"]
    cal = dltcal.calibrate_lens([(X, q), pinhole_view(np.random.default_rng(2))],
                                lensmodel="LENSMODEL_PINHOLE")
    names = [n for n in DT["lens_view"].names if not n.startswith("_")]
    assert list(cal.report["views"][1]) == names
    assert set(cal.report) == set(DT["lens_report"].names) | {"views"}
    with pytest.raises(ValueError, match="read-only"):
        report.record["n"] = 5


def test_lazy_reports_are_the_eager_ones(rng):
    """The report computed when read is the one the C gives with the call
    (its answer checked to be the same bits), over many draws, thin and
    broadcast ones too."""
    for i in range(200):
        X, q = pinhole_view(rng, n=6 + i % 5, noise=0.5)
        if i % 7 == 0:
            X[:, 2] *= 0.02
        try:
            P, lazy = dltcal.estimate(X, q)
        except dltcal.Error:
            continue
        P2, eager, _k, _s, _b = dltcal._dltcal.estimate(X, q, 1)
        assert P.tobytes() == P2.tobytes() and lazy.record.tobytes() == eager.tobytes()
        cam = dltcal.calibrate(X, q)
        assert cam.report["rms_px"] == cam.report.record["rms_px"]
    big = np.broadcast_to(X, (400,) + X.shape)  # beyond what is kept: computed with the call
    _P, rep = dltcal.estimate(big, np.broadcast_to(q, (400,) + q.shape))
    assert rep._make is None and rep["rms_px"].shape == (400,)


def test_one_broadcasting_rule(rng):
    """Every broadcast function follows numpy's rule, an argument of length
    1 read in place; a mismatch is named."""
    X, q = pinhole_view(rng)
    qs = np.stack([q, q + 0.1, q - 0.1])
    P, rep = dltcal.estimate(X[None], qs[:, None])
    assert P.shape == (3, 1, 3, 4) and rep["n"].shape == (3, 1)
    with pytest.raises(ValueError, match="do not broadcast"):
        dltcal.estimate(np.stack([X, X]), qs)
    K, R, t = dltcal.decompose(P)
    lead = np.broadcast_shapes(K.shape[:-2], R[:, :, None].shape[:-2], t.shape[:-1])
    assert lead == (3, 3, 1) and dltcal.compose(K, R[:, :, None], t).shape == lead + (3, 4)
    with pytest.raises(ValueError, match="expected the same N"):
        dltcal.estimate(X, q[:-1])


def imports(path):
    """(names imported from the package root, submodules imported) of a file."""
    tree = ast.parse(open(path).read())
    root, subs = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module is None:
                for a in node.names:
                    (subs if a.name.startswith("_") and
                     os.path.exists(os.path.join(PKG, a.name + ".py")) or a.name == "_dltcal"
                     else root).add(a.name)
            else:
                subs.add(node.module)
    return root, subs


def test_no_circular_import():
    """No file of the package imports a name from the package itself (the
    cycle of 0.3.0's _camera.py and __init__.py), and the files import each
    other in one order."""
    graph = {}
    for name in os.listdir(PKG):
        if name.endswith(".py") and name != "__init__.py":
            root, subs = imports(os.path.join(PKG, name))
            assert not root, (name, root)
            graph[name[:-3]] = subs - {"_dltcal"}
    seen, done = set(), []

    def visit(m, path):
        assert m not in path, "import cycle: " + " -> ".join(path + [m])
        if m not in seen:
            seen.add(m)
            for d in graph.get(m, ()):
                visit(d, path + [m])
            done.append(m)
    for m in graph:
        visit(m, [])
    assert done.index("_errors") < done.index("_tables") < done.index("_camera")
