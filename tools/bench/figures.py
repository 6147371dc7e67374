#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""figures.py: make bench's figures into FIGURES.md.

  tools/bench/figures.py start LOGDIR
  tools/bench/figures.py write LOGDIR FIGURES

start empties LOGDIR and stamps it (date, commit, machine, load); write
puts make bench's section into FIGURES (the committed FIGURES.md at the
top of the tree, or a scratch copy for make bench BENCH_QUICK=1): between
the lines <!-- bench begin: written by make bench --> and
<!-- bench end -->, replacing what was there and keeping every other
section of the file (the coverage section, the prose that follows the
tables); when the markers are absent the section goes before the first
other section (the tables first), and the file is made when absent. The
section holds
the stamp, a table of every target line the programs printed (a line
that says "target" and ends in "met" or "NOT met"), and each program's
output as it printed it (tools/bench/run.sh keeps it in LOGDIR/NAME.txt,
named in the order the programs ran).
"""
import datetime
import os
import platform
import re
import shutil
import subprocess
import sys

BEGIN, END = "<!-- bench begin: written by make bench -->", "<!-- bench end -->"
PREAMBLE = """# Figures

What dltcal measures of itself. `make bench` writes its tables into this
file, stamped with the machine, the commit and the load (see
DEVELOPERS.md, "Benchmark").
"""
TITLES = {
    "dlt": "The DLT (build/bench): dltcal_estimate, dltcal_calibrate and the full dgesvd",
    "lens": "Lens refinement (tools/bench/bench_lens.py): mrcal's optimizer, "
            "mrcal-calibrate-cameras, cv2.calibrateCamera",
    "python": "The Python module on several threads (tools/bench/bench_python.py)",
    "triangulate": "Triangulation (tools/bench/bench_triangulate.py): cv2, numpy, scipy",
    "rig": "The rig calibration (tools/bench/bench_rig.py): mrcal-calibrate-cameras, "
           "mrcal.optimize, scipy's least_squares",
    "firmware": "Firmware: sizes and instructions (make firmware, tools/firmware/run.sh)",
    "parse": "Reading files (build/bench-parse, check_numbers)",
    "write": "Writing models (build/bench-write) and --jobs (tools/bench/bench_jobs.sh)",
}


def run(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def machine():
    model = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = "?"
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = "%.1f GiB" % (int(line.split()[1]) / 2 ** 20)
    except OSError:
        pass
    flags = run(["sh", "-c", "grep -o -w -m1 -E 'avx512f' /proc/cpuinfo | head -1"])
    return "%s, %d cores%s, %s of memory, Linux %s" % (
        model, os.cpu_count() or 0, ", AVX-512" if flags == "avx512f" else "", mem,
        platform.release())


def start(logdir):
    shutil.rmtree(logdir, ignore_errors=True)
    os.makedirs(logdir)
    commit = run(["git", "describe", "--always", "--dirty", "--abbrev=12"])
    quick = os.environ.get("DLTCAL_BENCH_QUICK") == "1"
    with open(os.path.join(logdir, "stamp"), "w") as f:
        f.write("- run: make bench%s, %s UTC\n" % (
            " BENCH_QUICK=1 (CI's small jobs: not the figures to quote)" if quick else "",
            datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M")))
        f.write("- commit: %s\n" % commit)
        f.write("- machine: %s\n" % machine())
        f.write("- load average at the start: %s\n" % " ".join(open("/proc/loadavg")
                                                               .read().split()[:3]))


def target_lines(text):
    out = []
    for line in text.splitlines():
        s = line.strip()
        if "target" in s and re.search(r"(NOT met|met)$", s):
            what, _, result = s.rpartition(": ")
            out.append((what.replace("|", "/"), result))
    return out


def section(logdir):
    names = sorted(f[:-4] for f in os.listdir(logdir) if f.endswith(".txt"))
    parts = [BEGIN, "## Benchmark (make bench)", ""]
    parts.append(open(os.path.join(logdir, "stamp")).read().rstrip())
    parts.append("- load average at the end: %s" % " ".join(open("/proc/loadavg")
                                                           .read().split()[:3]))
    parts.append("")
    parts.append("### Targets")
    parts.append("")
    parts.append("| program | target and measurement | result |")
    parts.append("|---|---|---|")
    order = sorted(names, key=lambda n: n.split("-", 1)[0])
    for name in order:
        key = name.split("-", 1)[1] if "-" in name else name
        text = open(os.path.join(logdir, name + ".txt")).read()
        for what, result in target_lines(text):
            parts.append("| %s | %s | %s |" % (key, what, result))
    for name in order:
        key = name.split("-", 1)[1] if "-" in name else name
        text = open(os.path.join(logdir, name + ".txt")).read().rstrip()
        parts += ["", "### " + TITLES.get(key, key), "", "```", text, "```"]
    parts.append(END)
    return "\n".join(parts) + "\n"


def write(logdir, figures):
    old = open(figures).read() if os.path.exists(figures) else PREAMBLE
    new = section(logdir).rstrip("\n")
    lines = old.split("\n")
    begin = [i for i, l in enumerate(lines) if l.startswith("<!-- bench begin")]
    end = [i for i, l in enumerate(lines) if l.startswith(END)]
    if begin and end and end[0] > begin[0]:
        lines[begin[0]:end[0] + 1] = [new]
    else:
        # before the first other section: a marker or a heading after the title
        at = next((i for i, l in enumerate(lines)
                   if i > 0 and (l.startswith("<!-- ") or l.startswith("## "))), len(lines))
        lines[at:at] = [new, ""]
    text = "\n".join(lines)
    if not text.endswith("\n"):
        text += "\n"
    tmp = figures + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, figures)
    print("make bench: the figures are in %s" % figures)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "start":
        start(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "write":
        write(sys.argv[2], sys.argv[3])
    else:
        sys.exit("usage: figures.py start LOGDIR | write LOGDIR FIGURES")


if __name__ == "__main__":
    main()
