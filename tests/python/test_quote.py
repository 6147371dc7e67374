# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""The rule that text from outside stays text: what dltcal_quote() writes
for YAML, TOML, XML and CSV is read back by each language's own reader
(PyYAML, tomllib, ElementTree, csv) as the very string that went in, for
names built to break out (quotes, backquotes, line breaks, NUL, escape
sequences, separators, comments). The C suite check_quote.c checks the
exact bytes; this checks what the readers make of them."""
import csv
import ctypes
import io
import os
import tomllib
import xml.etree.ElementTree as ET

import pytest
import yaml

BUILD = os.environ.get("DLTCAL_BUILD", "build")
LIB = ctypes.CDLL(os.path.join(BUILD, "libdltcal_workflow.so"))
LIB.dltcal_quote.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_size_t,
                             ctypes.c_char_p, ctypes.c_size_t,
                             ctypes.POINTER(ctypes.c_size_t)]
GNUPLOT, TERMINAL, YAML, XML, TOML, CSV = range(6)

HOSTILE = ["cam0", "a\"b", "a'b", "a`id`b", "x\";system(\"id\");\"", "back\\slash",
           "line\nbreak", "tab\there", "cr\rlf", "nul\0byte", "\x1b[2J", "del\x7f",
           "nel\u0085", "ls\u2028ps\u2029", "bom\ufeff", "# comment", "key: value",
           "- item", "{flow: [1]}", "&anchor *alias !tag", "%YAML 1.1", "---",
           "a,b", "  padded  ", "caf\u00e9 \U0001F4F7", "@GPVAL_TERM", "${HOME}",
           "<tag attr=\"1\">&amp;</tag>", "]]>", "[table]", "x = 1"]


def quote(lang, s):
    raw = s.encode("utf-8")
    need = ctypes.c_size_t()
    LIB.dltcal_quote(lang, raw, len(raw), None, 0, ctypes.byref(need))
    out = ctypes.create_string_buffer(need.value + 1)
    st = LIB.dltcal_quote(lang, raw, len(raw), out, need.value + 1, ctypes.byref(need))
    return st, out.value.decode("utf-8")


@pytest.mark.parametrize("s", HOSTILE)
def test_yaml_reads_back(s):
    st, q = quote(YAML, s)
    assert st == 0
    assert yaml.safe_load("name: " + q + "\n") == {"name": s}


@pytest.mark.parametrize("s", HOSTILE)
def test_toml_reads_back(s):
    st, q = quote(TOML, s)
    assert st == 0
    assert tomllib.loads("name = " + q + "\n") == {"name": s}


@pytest.mark.parametrize("s", [h for h in HOSTILE if not any(
    ord(c) < 0x20 and c not in "\t\n\r" for c in h)])
def test_xml_reads_back(s):
    st, q = quote(XML, s)
    assert st == 0
    e = ET.fromstring('<camera name="' + q + '">' + q + "</camera>")
    assert e.get("name") == s and e.text == s


@pytest.mark.parametrize("s", ["nul\0byte", "\x1b[2J", "a\x01"])
def test_xml_refuses_what_it_cannot_hold(s):
    assert quote(XML, s)[0] != 0


@pytest.mark.parametrize("s", [h for h in HOSTILE if "\0" not in h])
def test_csv_reads_back(s):
    st, q = quote(CSV, s)
    assert st == 0
    rows = list(csv.reader(io.StringIO("first," + q + ",last\r\n", newline="")))
    assert rows == [["first", s, "last"]]
