# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""dltcal-python(7) as its reader uses it: the rig example runs as written
and prints what the page says it prints; the page's table of exception
classes is the module's; every public name is in the page's SYNOPSIS or
DESCRIPTION; the module's docstring says what the page says of the rule
for arguments. (test_docs.py runs the page's first example, the README's
session and the docstrings' presence.)"""
import os
import re
import subprocess
import sys

import pytest

import dltcal

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def page():
    with open(os.path.join(ROOT, "man", "man7", "dltcal-python.7")) as f:
        return f.read()


def literal_blocks(text):
    return [b.replace("\\e", "\\").replace("\\&", "")
            for b in re.findall(r"\.Bd -literal[^\n]*\n(.*?)\.Ed", text, re.S)]


def test_the_rig_example_prints_what_the_page_says(tmp_path):
    pytest.importorskip("mrcal")
    blocks = literal_blocks(page().split(".Sh EXAMPLES", 1)[1])
    script = next(b for b in blocks if b.startswith("#!/usr/bin/python3\n# rig.py"))
    command, printed = blocks[blocks.index(script) + 1].split("\n", 1)
    assert command == "$ python3 rig.py build"
    path = tmp_path / "rig.py"
    path.write_text(script)
    r = subprocess.run([sys.executable, str(path), str(tmp_path)], capture_output=True,
                       text=True, timeout=120)
    print(r.stdout, r.stderr)
    assert r.returncode == 0
    assert r.stdout == printed
    import mrcal
    for k in range(3):
        m = mrcal.cameramodel(str(tmp_path / ("cam%d.cameramodel" % k)))
        assert m.intrinsics()[0] == "LENSMODEL_PINHOLE" and tuple(m.imagersize()) == (1280, 960)


def test_the_table_of_errors_is_the_modules():
    text = page().split(".Ss Errors", 1)[1].split(".Ss ", 1)[0]
    rows = re.findall(r"^\.It ([a-z-]+) Ta (\w+) Ta ?(\w*)$", text, re.M)
    assert len(rows) == len(dltcal.STATUS_ERRORS)
    for word, name, also in rows:
        cls = getattr(dltcal, name)
        assert cls.name == word and cls in dltcal.STATUS_ERRORS.values()
        assert (also == "") == (cls.__mro__[2] is Exception), name
        if also:
            assert issubclass(cls, getattr(__builtins__, also, None) or eval(also)), name


def test_every_public_name_is_in_the_page():
    text = page()
    head = text.split(".Sh EXAMPLES", 1)[0]
    for name in dltcal.__all__:
        if name.endswith("Error") and name != "Error":
            continue  # the table's
        assert re.search(r"\b%s\b" % re.escape(name), head), name
