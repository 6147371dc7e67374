#!/usr/bin/python3
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
"""budget.py: check and report the firmware budgets (make firmware).

For each target under build/firmware/<target>/:
  - each program's .text as linked (dltcal-pinhole.elf: the pinhole DLT
    only; dltcal-lens.elf: that and the lens calibration; dltcal-rig.elf:
    the pinhole DLT and triangulation). The budget is on
    the whole .text output section of the program, read from its linker map:
    code and constants of everything linked, i.e. the core's functions the
    program reaches, the libc, libm and libgcc parts they pull in (memcpy,
    software doubles on the Cortex-M4), the program's own code, start-up,
    vector table and points. It is what the flash holds. The programs are
    linked with -flto (the archive holds fat LTO objects): the core's share,
    reported beside it, is then the code of the functions defined in
    src/core/ (by the debug information; a core function inlined into one
    of the program's counts as the program's). Limits for cortex-m7 only
    (PROGRAM_BUDGET);
  - the archive libdltcal.a's .text, reported without a limit (a program
    links only what it reaches: -ffunction-sections, --gc-sections);
  - no writable .data or .bss in the core;
  - every stack frame at most 2 KiB (from GCC's -fstack-usage .su files),
    in the core's objects compiled without LTO (obj/) and in each program
    as its link-time optimization made it (dltcal-PROG.elf.ltrans*.su);
  - no recursion, and the deepest call chain from each API function with its
    stack (from GCC's -fcallgraph-info=su .ci files of obj/), and each
    program's deepest (from its link's .ci);
  - the linked programs: no malloc, free, printf, fopen or _sbrk, and no
    undefined symbol.
Exits non-zero when a budget is broken.
"""
import glob
import os
import re
import subprocess
import sys

PROGRAMS = ["pinhole", "lens", "rig"]
# Limits on the whole program's .text (bytes), cortex-m7: issue 10's 16 KiB
# for the pinhole program, 32 KiB for the lens and the rig programs.
PROGRAM_BUDGET = {"cortex-m7": {"pinhole": 16 * 1024, "lens": 32 * 1024,
                                "rig": 32 * 1024}}
FRAME_BUDGET = 2048
FORBIDDEN = ["malloc", "free", "calloc", "realloc", "printf", "fprintf",
             "puts", "fopen", "_sbrk", "sbrk"]
HEADER = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                      "..", "..", "include", "dltcal.h")


def api_functions(header):
    """The core's API: every DLTCAL_API function declared in dltcal.h, so
    that a new function has its stack reported without an edit here."""
    text = re.sub(r"/\*.*?\*/", " ", open(header).read(), flags=re.S)
    return sorted(set(re.findall(r"DLTCAL_API[^;(]*?\b(dltcal_\w+)\s*\(", text)))


def tool(target, name):
    prefix = "riscv64-unknown-elf-" if target.startswith("riscv") else "arm-none-eabi-"
    return prefix + name


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def section_sizes(target, archive):
    """Sum of text, writable data and bss over the archive's members."""
    text = data = bss = 0
    for line in run([tool(target, "size"), "-A", archive]).splitlines():
        parts = line.split()
        if len(parts) < 2 or not parts[1].isdigit():
            continue
        name, size = parts[0], int(parts[1])
        if name.startswith(".text"):
            text += size
        elif name.startswith((".data", ".sdata")):
            data += size
        elif name.startswith((".bss", ".sbss")):
            bss += size
    return text, data, bss


def core_lto_bytes(target, elf, lo, hi):
    """Bytes of .text ([lo, hi)) in functions and constants defined in
    src/core/, from the debug information (nm -l)."""
    total = 0
    for line in run([tool(target, "nm"), "-l", "-S", elf]).splitlines():
        f = line.split()
        if len(f) < 5 or f[2] not in "tTrR":
            continue
        addr, size = int(f[0], 16), int(f[1], 16)
        if lo <= addr < hi and "/src/core/" in f[4]:
            total += size
    return total


def text_parts(mapfile):
    """(size of the .text output section, {origin: bytes}) from a GNU ld map;
    origin is the archive's name (libdltcal.a, libc.a, libm.a, libgcc.a),
    "program" for the program's own objects, "fill" for alignment."""
    parts, total, inside, pending = {}, 0, False, False
    archive = re.compile(r"([^/\s]+\.a)\(")

    def add(key, size):
        parts[key] = parts.get(key, 0) + size

    for line in open(mapfile):
        if re.match(r"^\.text\s", line):
            start, total = int(line.split()[1], 16), int(line.split()[2], 16)
            inside = True
            continue
        if not inside:
            continue
        if re.match(r"^\S", line):
            break
        f = line.split()
        if not f:
            continue
        if f[0] == "*fill*":
            add("fill", int(f[2], 16))
            continue
        if len(f) == 1 and f[0].startswith("."):
            pending = True  # the name alone; address, size, file follow
            continue
        if pending and len(f) >= 3 and f[0].startswith("0x") and f[1].startswith("0x"):
            size, origin = int(f[1], 16), " ".join(f[2:])
        elif f[0].startswith(".") and len(f) >= 4 and f[1].startswith("0x"):
            size, origin = int(f[2], 16), " ".join(f[3:])
        else:
            pending = False
            continue
        pending = False
        m = archive.search(origin)
        add(m.group(1) if m else "lto" if ".ltrans" in origin else "program", size)
    return start, total, parts


def check_program(t, d, prog, notes):
    """One linked program: its .text against the budget, forbidden and
    undefined symbols. Returns (ok, the report line)."""
    ok = True
    elf = os.path.join(d, f"dltcal-{prog}.elf")
    start, total, parts = text_parts(os.path.join(d, f"dltcal-{prog}.map"))
    if parts.get("lto"):
        core = core_lto_bytes(t, elf, start, start + total)
        parts["libdltcal.a"] = parts.get("libdltcal.a", 0) + core
        parts["program"] = parts.get("program", 0) + parts.pop("lto") - core
    budget = PROGRAM_BUDGET.get(t, {}).get(prog)
    if budget and not total <= budget:
        ok = False
        notes.append(f"{t}: dltcal-{prog}.elf .text {total} B is over its {budget} B budget")
    syms = run([tool(t, "nm"), elf]).split()
    bad = [s for s in FORBIDDEN if s in syms]
    if bad:
        ok = False
        notes.append(f"{t}: dltcal-{prog}.elf links {', '.join(bad)}")
    undefined = run([tool(t, "nm"), "-u", elf]).split()
    if undefined:
        ok = False
        notes.append(f"{t}: undefined symbols in dltcal-{prog}.elf: {undefined}")
    libs = sum(v for k, v in parts.items() if k in ("libc.a", "libm.a", "libgcc.a"))
    limit = f"<= {budget // 1024} KiB" if budget else "no limit"
    frame, where = program_frames(t, d, prog, notes)
    ok = ok and frame <= FRAME_BUDGET
    frames, edges = call_graph(glob.glob(os.path.join(d, f"dltcal-{prog}.elf.ltrans*.ci")))
    stack = 0
    for node in frames:
        try:
            stack = max(stack, deepest(node, frames, edges)[0])
        except RecursionError as e:
            ok = False
            notes.append(f"{t}: dltcal-{prog}.elf: recursion: {e}")
    line = (f"    {prog:8s} .text {total:6d} B ({total / 1024:4.1f} KiB, {limit:9s}): "
            f"core {parts.get('libdltcal.a', 0)} B, libc/libm/libgcc {libs} B, "
            f"program {parts.get('program', 0) + parts.get('fill', 0)} B; "
            f"stack {stack} B, largest frame {frame} B ({where})")
    return ok, line


def program_frames(t, d, prog, notes):
    """The largest frame of a program as linked (its link's .su files);
    a frame over FRAME_BUDGET or a dynamic one is noted."""
    worst, where = 0, ""
    for su in glob.glob(os.path.join(d, f"dltcal-{prog}.elf.ltrans*.su")):
        for line in open(su):
            loc, size, kind = line.rstrip("\n").split("\t")
            if int(size) > worst:
                worst, where = int(size), short(loc)
            if int(size) > FRAME_BUDGET or "dynamic" in kind:
                worst = max(worst, FRAME_BUDGET + 1)
                notes.append(f"{t}: dltcal-{prog}.elf: {loc} has a {kind} frame of {size} B")
    return worst, where


def call_graph(files):
    """Frames (bytes) and edges from .ci files."""
    frames, edges = {}, {}
    node = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
    edge = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    for ci in files:
        for line in open(ci):
            m = node.search(line)
            if m:
                title = m.group(1)
                size = re.search(r"(\d+) bytes", m.group(2))
                if size:
                    frames[title] = int(size.group(1))
                else:
                    frames.setdefault(title, None)  # defined elsewhere
                continue
            m = edge.search(line)
            if m:
                edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, edges


def short(title):
    return title.rsplit(":", 1)[-1]


def resolve(title, frames):
    """An external reference to a function defined in another object."""
    if frames.get(title) is not None or ":" in title:
        return title
    for t in frames:
        if short(t) == title and frames[t] is not None and t.count(":") == 0:
            return t
    return title


def deepest(start, frames, edges):
    """(stack bytes, chain) of the deepest path from start; raises on a cycle."""
    memo = {}

    def visit(t, path):
        t = resolve(t, frames)
        if t in path:
            raise RecursionError(" -> ".join(short(x) for x in path + [t]))
        if t in memo:
            return memo[t]
        best = (0, [])
        for c in edges.get(t, ()):
            best = max(best, visit(c, path + [t]), key=lambda x: x[0])
        own = frames.get(t) or 0
        memo[t] = (own + best[0], [t] + best[1])
        return memo[t]

    return visit(start, [])


def main():
    root, targets = sys.argv[1], sys.argv[2:]
    ok = True
    print("firmware budgets (the core built without LAPACK, -Os; a program's .text is")
    print("everything it links: the core's part, libc/libm/libgcc, its own code and data):")
    print(f"{'target':10s} {'archive .text':>14s} {'.data+.bss':>10s} {'max frame':>10s} "
          f"{'deepest stack':>14s}")
    notes = []
    for t in targets:
        d = os.path.join(root, t)
        text, data, bss = section_sizes(t, os.path.join(d, "libdltcal.a"))
        if data or bss:
            ok = False
            notes.append(f"{t}: the core has writable data: .data {data} B, .bss {bss} B")

        worst_frame, worst_fn = 0, ""
        for su in glob.glob(os.path.join(d, "obj", "*.su")):
            for line in open(su):
                loc, size, kind = line.rstrip("\n").split("\t")
                if int(size) > worst_frame:
                    worst_frame, worst_fn = int(size), short(loc)
                if int(size) > FRAME_BUDGET or "dynamic" in kind:
                    ok = False
                    notes.append(f"{t}: {loc} has a {kind} frame of {size} B")

        frames, edges = call_graph(glob.glob(os.path.join(d, "obj", "*.ci")))
        chains = {}
        for fn in api_functions(HEADER):
            try:
                chains[fn] = deepest(fn, frames, edges)
            except RecursionError as e:
                ok = False
                notes.append(f"{t}: recursion: {e}")
                chains[fn] = (0, [])
        top = max(chains.items(), key=lambda kv: kv[1][0])

        lines = []
        for prog in PROGRAMS:
            prog_ok, line = check_program(t, d, prog, notes)
            ok = ok and prog_ok
            lines.append(line)

        print(f"{t:10s} {text:12d} B {data + bss:8d} B {worst_frame:8d} B "
              f"{top[1][0]:12d} B")
        for line in lines:
            print(line)
        for fn, (bytes_, chain) in sorted(chains.items()):
            notes_chain = " > ".join(short(c) for c in chain)
            print(f"    {fn:26s} {bytes_:6d} B  {notes_chain}")
        print(f"    largest frame: {worst_fn} ({worst_frame} B)")
    for n in notes:
        print("BUDGET BROKEN: " + n)
    if ok:
        limits = ", ".join(f"{p} <= {b // 1024} KiB"
                           for p, b in PROGRAM_BUDGET["cortex-m7"].items())
        print("all firmware budgets met (frames <= 2 KiB, no recursion, no writable "
              f"data in the core, no malloc/free/printf/fopen/_sbrk in the programs, "
              f"cortex-m7 .text: {limits})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
