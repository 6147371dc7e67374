#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
#
# mutants.sh [--fast | --check] [LIST]: the mutation harness (make mutants,
# make mutants-fast). Each mutant of LIST (default tests/tree/mutants.txt) is one
# deliberate bug: texts that must each occur exactly once in one file, and
# what replaces them. The tree is copied once into a scratch directory (the real
# tree is never touched); there each mutant is applied alone, the suites it
# names are built and run, and the file is put back before the next one.
# A mutant is KILLED when one of its suites fails, SURVIVES when all pass;
# a pattern that does not match exactly once, or a mutant that does not
# build, is a harness ERROR, never a kill. Before the mutants, the suites
# run once unmutated: if that fails, nothing can be judged (exit 2).
# --fast takes only the mutants marked "fast: yes". Exit 0 when every
# mutant was killed, 1 otherwise.
# --check (make check, a second): builds and runs nothing, only says that
# every mutant still applies: each pattern occurs exactly once in its file
# of the source tree and each suite named exists (a FAIL line each, or one
# ok line), so that the list cannot rot while the code moves under it.
#
# Suite names: check_NAME (build/tests/.../check_NAME), cli (check_cli.sh),
# examples (run_examples.sh), exports (check_exports.sh), hostile, outputs,
# triangulate (tests/dltcal/check_NAME.sh), rig (check_rig.py),
# calibrate-rig (tests/dltcal/check_calibrate_rig.py).
set -u
fast=0 check=0
case ${1:-} in
--fast) fast=1; shift ;;
--check) check=1; shift ;;
esac
src=$(pwd)
list=${1:-$src/tests/tree/mutants.txt}
PYTHON=${PYTHON:-/usr/bin/python3}
MAKE=${MAKE:-make}
JOBS=${JOBS:-2}
SUITE_TIMEOUT=${SUITE_TIMEOUT:-900}
[ -f "$list" ] || { echo "mutants: no list $list"; exit 2; }

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
tree=$scratch/tree
# The mutants, one per line: name, file, suites and the (from, to) pairs,
# separated by tabs, the pairs as a Python literal (read by apply).
parsed=$scratch/list
"$PYTHON" - "$list" "$fast" > "$parsed" <<'EOF' || exit 2
import sys
blocks, cur = [], {}
for n, line in enumerate(open(sys.argv[1]), 1):
    line = line.rstrip("\n")
    if line.startswith("#"):
        continue
    if not line.strip():
        if cur:
            blocks.append(cur)
        cur = {}
        continue
    key, sep, val = line.partition(": ")
    if not sep and line in ("from+:", "to+:"):
        key, sep, val = line[:-1], ":", ""
    if not sep or key not in ("name", "fast", "file", "suites", "why", "from", "to",
                              "from+", "to+"):
        sys.exit("%s:%d: not 'key: value' with a known key: %r" % (sys.argv[1], n, line))
    cur.setdefault("line", n)
    pairs = cur.setdefault("pairs", [])
    if key.endswith("+"):
        if not pairs or len(pairs[-1]) != (1 if key == "from+" else 2):
            sys.exit("%s:%d: %s without its %s" % (sys.argv[1], n, key, key[:-1]))
        pairs[-1][-1] += "\n" + val
    elif key == "from":
        if pairs and len(pairs[-1]) != 2:
            sys.exit("%s:%d: a from: before the last one's to:" % (sys.argv[1], n))
        pairs.append([val])
    elif key == "to":
        if not pairs or len(pairs[-1]) != 1:
            sys.exit("%s:%d: a to: without its from:" % (sys.argv[1], n))
        pairs[-1].append(val)
    else:
        cur[key] = val
if cur:
    blocks.append(cur)
for b in blocks:
    for k in ("name", "file", "suites", "pairs"):
        if k not in b:
            sys.exit("%s:%d: mutant without '%s'" % (sys.argv[1], b["line"], k))
    if len(b["pairs"][-1]) != 2:
        sys.exit("%s:%d: a from: without its to:" % (sys.argv[1], b["line"]))
    if sys.argv[2] == "1" and b.get("fast") != "yes":
        continue
    print("\t".join([b["name"], b["file"], b["suites"],
                     repr([tuple(p) for p in b["pairs"]])]))
EOF

# --check: each pattern counted in the source tree itself.
if [ $check = 1 ]; then
    tab=$(printf '\t')
    bad=0 n=0
    while IFS=$tab read -r name file suites pairs; do
        n=$((n + 1))
        msg=$("$PYTHON" - "$src/$file" "$pairs" "$file" 2>&1 <<'EOF'
import ast, os, sys
path, pairs = sys.argv[1], ast.literal_eval(sys.argv[2])
if not os.path.isfile(path):
    sys.exit("no file %s" % sys.argv[3])
text = open(path).read()
for old, new in pairs:
    if text.count(old) != 1:
        sys.exit("pattern found %d times in %s: %r" % (text.count(old), sys.argv[3], old))
EOF
        ) || { echo "FAIL mutants: $name: $msg"; bad=1; }
        for s in $suites; do
            case $s in
            check_*) [ -n "$(ls "$src"/tests/*/"$s".c "$src"/tests/*/*/"$s".c 2>/dev/null)" ] ||
                     { echo "FAIL mutants: $name: no suite $s (tests/*/$s.c)"; bad=1; } ;;
            cli | exports | hostile | rig | calibrate-rig | outputs | triangulate | examples) ;;
            *) echo "FAIL mutants: $name: unknown suite $s"; bad=1 ;;
            esac
        done
    done < "$parsed"
    [ $bad = 0 ] && echo "ok   mutants: the $n mutants of $(basename "$list") apply (each pattern once, each suite there)"
    exit $bad
fi

mkdir -p "$tree"
# The sources as they are in the working tree, and the build outputs (so
# that each mutant rebuilds only what depends on its file).
tar -C "$src" --exclude=./build --exclude=./.git -cf - . | tar -C "$tree" -xf -
if [ -d "$src/build" ]; then
    tar -C "$src" --exclude=./build/asan --exclude=./build/nolapack \
        --exclude=./build/fuzz --exclude=./build/firmware --exclude=./build/demo \
        -cf - build | tar -C "$tree" -xf -
fi
# The tests find the third-party data at ../shared/data.
[ -d "$src/../shared" ] && ln -s "$(cd "$src/../shared" && pwd)" "$scratch/shared"

# apply FILE PAIRS: replace the one occurrence of each pair's from by its
# to, in turn. Fails, naming the count, unless each occurs exactly once.
apply() {
    "$PYTHON" - "$tree/$1" "$2" "$1" <<'EOF'
import ast, sys
path, pairs = sys.argv[1], ast.literal_eval(sys.argv[2])
text = open(path).read()
for old, new in pairs:
    count = text.count(old)
    if count != 1:
        sys.exit("pattern found %d times in %s: %r" % (count, sys.argv[3], old))
    text = text.replace(old, new)
open(path, "w").write(text)
EOF
}

suite_binary() { # check_NAME: its build/tests/... path (tests mirror the sources)
    f=$(ls tests/*/"$1".c tests/*/*/"$1".c 2>/dev/null | head -n 1)
    [ -n "$f" ] && echo "build/${f%.c}" || echo "build/tests/$1"
}

targets() { # the make targets of a suite list
    for s in $1; do
        case $s in
        check_rules | check_summary) echo "$(suite_binary "$s")" all ;; # they run the command
        check_*) suite_binary "$s" ;;
        cli | exports | hostile | rig | calibrate-rig | outputs | triangulate) echo all ;;
        examples) echo all build/dltcal-demo build/dltcal-render ;;
        esac
    done
}

run_suite() { # NAME LOG: 0 if the suite passes
    case $1 in
    check_*) timeout "$SUITE_TIMEOUT" "$(suite_binary "$1")" ;;
    cli) timeout "$SUITE_TIMEOUT" tests/dltcal/check_cli.sh build ;;
    exports) timeout "$SUITE_TIMEOUT" tests/tree/check_exports.sh build ;;
    hostile) timeout "$SUITE_TIMEOUT" tests/dltcal/check_hostile.sh build ;;
    outputs) timeout "$SUITE_TIMEOUT" tests/dltcal/check_outputs.sh build ;;
    triangulate) timeout "$SUITE_TIMEOUT" tests/dltcal/check_triangulate.sh build ;;
    rig) timeout "$SUITE_TIMEOUT" "${PYTHON:-/usr/bin/python3}" tests/dltcal/check_rig.py build ;;
    calibrate-rig) timeout "$SUITE_TIMEOUT" "${PYTHON:-/usr/bin/python3}" \
        tests/dltcal/check_calibrate_rig.py build ;;
    examples)
        SAN_FLAGS="" LIBS="build/libdltcal_workflow.a build/libdltcal.a -lmrcal \
            -lapriltag -lapriltag-utils -lm -llapack" \
            timeout "$SUITE_TIMEOUT" tests/tree/run_examples.sh build ;;
    *) echo "unknown suite $1"; return 2 ;;
    esac > "$2" 2>&1
}

# The first line of a log that says what failed.
why() {
    grep -m1 -E ':F:|:E:|FAIL|Assertion|differ|error' "$1" | cut -c1-150
}

cd "$tree" || exit 2
all_suites=$(cut -f3 "$parsed" | tr ' ' '\n' | sort -u | tr '\n' ' ')
echo "== mutants: the suites unmutated first ($all_suites)"
if ! nice $MAKE -s -j"$JOBS" $(targets "$all_suites" | sort -u) > "$scratch/build.log" 2>&1; then
    tail -20 "$scratch/build.log"; echo "mutants: the unmutated tree does not build"; exit 2
fi
for s in $all_suites; do
    if ! run_suite "$s" "$scratch/base-$s.log"; then
        tail -20 "$scratch/base-$s.log"
        echo "mutants: suite $s fails unmutated; nothing can be judged"; exit 2
    fi
done

killed=0 survived=0 errors=0 total=0
surviving=
tab=$(printf '\t')
while IFS=$tab read -r name file suites pairs; do
    total=$((total + 1))
    start=$(date +%s)
    if ! msg=$(apply "$file" "$pairs" 2>&1); then
        echo "ERROR    $name: $msg"
        errors=$((errors + 1))
        continue
    fi
    verdict=SURVIVED
    detail=
    if ! nice $MAKE -s -j"$JOBS" $(targets "$suites" | sort -u) > "$scratch/m.log" 2>&1; then
        verdict=ERROR
        detail="does not build: $(grep -m1 -E 'error' "$scratch/m.log" | cut -c1-120)"
    else
        for s in $suites; do
            if ! run_suite "$s" "$scratch/run.log"; then
                verdict=KILLED
                detail="by $s: $(why "$scratch/run.log")"
                break
            fi
        done
    fi
    cp "$src/$file" "$tree/$file" # back, newer than its objects: rebuilt next
    secs=$(($(date +%s) - start))
    case $verdict in
    KILLED) killed=$((killed + 1)) ;;
    SURVIVED) survived=$((survived + 1)); surviving="$surviving $name"
              detail="($suites all pass)" ;;
    ERROR) errors=$((errors + 1)) ;;
    esac
    printf '%-8s %s [%ss] %s\n' "$verdict" "$name" "$secs" "$detail"
done < "$parsed"

echo "mutation score: $killed of $total killed, $survived survived, $errors harness errors"
[ -n "$surviving" ] && echo "surviving:$surviving"
[ "$killed" -eq "$total" ]
