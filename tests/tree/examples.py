# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""examples.py DOCUMENT...: the examples of README.md and of the manual
pages (sections 1, 5 and 7), as tests/tree/run_examples.sh runs them.

Prints a plan, a line each: "B NAME" starts a block; "F FILE" a file
whose lines follow as "|LINE"; "C COMMAND" a command whose output, as the
document shows it, follows as ">LINE"; "E WHY" a block that nothing would
run. A block is a fenced block of README.md or a literal block (.Bd
-literal) of a page. Its lines that start with "$ " are commands (a line
ending in a backslash or a pipe goes on), the lines after each its
output. A block
whose first or second line is a comment naming a file ("/* example.c:",
"# calibrate.py ARGS") is that file, written before the sessions that
follow it. README.md's ```python blocks are doctests (tests/python), its
```c block the C example, and the block after "beside its truth:" the
demo's output (run_examples.sh runs both); any other block of README.md
without a command, and any literal block of a page that starts with a
command but has no "$ " prompt, is an "E" line.
"""
import re
import sys

COMMANDS = re.compile(r"^(dltcal|build/|mrcal-|make|cc|vnl-|python3|arm-none-eabi|feedgnuplot|"
                      r"gnuplot|tools/|\./|<|printf|echo|awk|mkdir)\b")
FILE = re.compile(r"^(?:/\*|#) ([A-Za-z0-9_.-]+\.(?:c|py|sh))(?::| |$)")


def readme_blocks(text):
    """(info, lines, preceding text) of each fenced block."""
    out, pos = [], 0
    for m in re.finditer(r"^```(\w*)\n(.*?)^```$", text, re.S | re.M):
        out.append((m.group(1), m.group(2).split("\n")[:-1], text[pos:m.start()]))
        pos = m.end()
    return out


def page_blocks(text):
    return [("", [l.replace("\\e", "\\").replace("\\&", "") for l in m.group(1).split("\n")[:-1]], "")
            for m in re.finditer(r"^\.Bd -literal[^\n]*\n(.*?)^\.Ed", text, re.S | re.M)]


def session(lines):
    """The commands of a block, each with the output shown after it."""
    cmds, i = [], 0
    while i < len(lines):
        if not lines[i].startswith("$ "):
            i += 1
            continue
        cmd = lines[i][2:]
        while (cmd.endswith("\\") or cmd.endswith("|")) and i + 1 < len(lines):
            i += 1
            cmd = (cmd[:-1] if cmd.endswith("\\") else cmd) + " " + lines[i].strip()
        out = []
        i += 1
        while i < len(lines) and not lines[i].startswith("$ "):
            out.append(lines[i])
            i += 1
        cmds.append((cmd, out))
    return cmds


def plan(doc):
    text = open(doc).read()
    readme = doc.endswith(".md")
    for k, (info, lines, before) in enumerate(readme_blocks(text) if readme else page_blocks(text)):
        name = "%s block %d" % (doc, k + 1)
        if readme and "beside its truth:" in before[-200:]:
            continue  # the demo's output, commands and all: run_examples.sh runs the demo
        head = [l for l in lines[:2] if FILE.match(l)]
        if head and not any(l.startswith("$ ") for l in lines):
            print("B " + name)
            print("F " + FILE.match(head[0]).group(1))
            for l in lines:
                print("|" + l)
            continue
        cmds = session(lines)
        if cmds:
            print("B " + name)
            for cmd, out in cmds:
                print("C " + cmd)
                for l in out:
                    print(">" + l)
        elif readme and info not in ("python", "c"):
            print("E %s: a block without a command (\"$ \") that nothing runs" % name)
        elif not readme and lines and COMMANDS.match(lines[0].strip()):
            print("E %s: a command without its \"$ \" prompt, which nothing runs: %s"
                  % (name, lines[0].strip()[:60]))


for d in sys.argv[1:]:
    plan(d)
