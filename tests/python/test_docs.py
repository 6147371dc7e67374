# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""The documentation runs as written: the README's Python session and the
module's example (doctest), the example script of dltcal-python(7) on
mrcal's corners (with and without its plot), and a docstring for every
public function."""
import doctest
import os
import re
import subprocess
import sys

import pytest

import dltcal

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def run_doctest(text, name):
    test = doctest.DocTestParser().get_doctest(text, {}, name, name, 0)
    assert test.examples, "%s: no examples" % name
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test, out=sys.stdout.write)
    assert runner.failures == 0, "%s: %d of %d examples failed" % (
        name, runner.failures, len(test.examples))


def test_readme_session():
    with open(os.path.join(ROOT, "README.md")) as f:
        readme = f.read()
    section = readme.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    run_doctest(block, "README.md, ## Python")


def test_module_example():
    run_doctest(dltcal.__doc__, "dltcal.__doc__")


def test_every_function_has_a_manual():
    for name in dltcal.__all__:
        obj = getattr(dltcal, name)
        doc = obj.__doc__ or ""
        assert len(doc) >= 40, "%s has no docstring" % name
        if callable(obj) and not isinstance(obj, type):
            assert "Example" in doc or name in ("lensmodels", "param_names"), name
    for fn in (dltcal.estimate, dltcal.calibrate_lens, dltcal.calibrate_planar,
               dltcal.triangulate, dltcal.project):
        assert "Raises" in fn.__doc__ and "Returns" in fn.__doc__


def man_example():
    """The script of dltcal-python(7)'s EXAMPLES, as its reader copies it."""
    with open(os.path.join(ROOT, "man", "man7", "dltcal-python.7")) as f:
        page = f.read()
    body = page.split(".Sh EXAMPLES", 1)[1]
    script = re.search(r"\.Bd -literal[^\n]*\n(.*?)\.Ed", body, re.S).group(1)
    return script.replace("\\e", "\\").replace("\\&", "")


def test_man_page_example(tmp_path):
    pytest.importorskip("mrcal")
    pytest.importorskip("gnuplotlib")
    script = tmp_path / "calibrate.py"
    script.write_text(man_example())
    corners = os.path.join(ROOT, "tests", "data", "mrcal-board", "corners.vnl")
    out = tmp_path / "camera.cameramodel"
    r = subprocess.run([sys.executable, str(script), corners, str(out),
                        str(tmp_path / "residuals.svg")],
                       capture_output=True, text=True, timeout=120)
    print(r.stdout, r.stderr)
    assert r.returncode == 0
    import mrcal
    m = mrcal.cameramodel(str(out))
    assert m.intrinsics()[0] == "LENSMODEL_OPENCV8" and tuple(m.imagersize()) == (4000, 2200)
    assert abs(m.intrinsics()[1][0] - 1761.2) <= 5
    assert (tmp_path / "residuals.svg").stat().st_size > 1000
    assert re.search(r"RMS [0-9.]+ px", r.stdout)


def test_man_page_example_without_a_plot(tmp_path):
    """Without its third argument the script draws nothing and exits 0 (it
    opened a window, and exited 1 where there is no display)."""
    pytest.importorskip("mrcal")
    pytest.importorskip("gnuplotlib")
    script = tmp_path / "calibrate.py"
    script.write_text(man_example())
    corners = os.path.join(ROOT, "tests", "data", "mrcal-board", "corners.vnl")
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    r = subprocess.run([sys.executable, str(script), corners, str(tmp_path / "c.cameramodel")],
                       capture_output=True, text=True, timeout=120, env=env)
    print(r.stdout, r.stderr)
    assert r.returncode == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.cameramodel", "calibrate.py"]
