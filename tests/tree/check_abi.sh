#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_abi.sh [BUILD]: the shared libraries keep the ABI of 0.2.0, the
# first release packaged (SONAME .so.0): abidiff of each library built in
# BUILD against its baseline in abi/ reports nothing but additions. A
# removed or changed function, a public struct whose size or members
# changed, a changed SONAME: each fails (a later 0.y only adds; a break is
# 1.0). The comparison sees only what the ABI holds: no source locations,
# no build paths, only the types of include/ (abidw's options below).
# Functions that moved from the workflow library into the core (abi/moved)
# are compared with the core's. The comparison is first run on planted
# faults: an added function and a copy built elsewhere must pass, a
# removed function and a grown struct must fail. Last, every function of
# 0.2.0 that 0.3.0 renamed or reordered is called as a 0.2.0 program calls
# it (tests/tree/compat_0_2.c) and must give what its new form gives.
#   tests/tree/check_abi.sh --baseline REV   abi/*.abi from REV's tree
#                                             (built in a scratch folder)
set -u
ABIDW_OPTS="--exported-interfaces-only --drop-private-types --no-show-locs --no-elf-needed \
--no-corpus-path --no-comp-dir-path --type-id-style hash"
LIBS="libdltcal libdltcal_workflow"
src=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
say() { echo "$1 abi: $2"; [ "$1" = FAIL ] && failed=1; return 0; }

for tool in abidw abidiff; do
    command -v "$tool" > /dev/null 2>&1 && continue
    if [ "${DLTCAL_REQUIRE_DATA:-}" = 1 ]; then
        echo "FAIL abi: $tool not found (abigail-tools), and DLTCAL_REQUIRE_DATA=1"; exit 1
    fi
    echo "SKIP abi: $tool not found (tools/deps.sh installs abigail-tools)"; exit 0
done

# abi_of LIB HEADERS OUT: LIB's ABI, the types of the HEADERS folder only.
abi_of() { abidw $ABIDW_OPTS --headers-dir "$2" --out-file "$3" "$1"; }

# abi_compare OLD NEW [SUPPRESSIONS]: 0 when NEW holds everything of OLD
# unchanged (it may add); else the report is in $tmp/report. Both are read
# by abilint first: abidiff 2.2 compares a file it cannot parse as if it
# were empty, and finds nothing.
abi_compare() {
    for f in "$1" "$2"; do
        abilint --noout "$f" > "$tmp/report" 2>&1 || { echo "abilint cannot read $f" >> "$tmp/report"; return 2; }
    done
    abidiff --no-added-syms ${3:+--suppr "$3"} "$1" "$2" > "$tmp/report" 2>&1
}

if [ "${1:-}" = --baseline ]; then
    rev=${2:?check_abi.sh --baseline REV}
    mkdir -p "$tmp/tree" abi
    git archive "$rev" | tar -x -C "$tmp/tree" || exit 1
    ver=$(sed -n 's/^#define DLTCAL_VERSION_STRING "\(.*\)"/\1/p' "$tmp/tree/include/dltcal.h")
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -C "$tmp/tree" -s -j2 \
        "build/libdltcal.so.$ver" "build/libdltcal_workflow.so.$ver" > "$tmp/build.log" 2>&1 ||
        { cat "$tmp/build.log"; exit 1; }
    for l in $LIBS; do
        abi_of "$tmp/tree/build/$l.so.$ver" "$tmp/tree/include" "$tmp/$l.abi" || exit 1
        # (abidiff wants the root element first: the note goes inside it)
        note="<!-- $l.so.$ver built from $(git rev-parse --short "$rev") with its Makefile's defaults by tests/tree/check_abi.sh, baseline mode -->"
        sed "1a\\
  $note" "$tmp/$l.abi" > "abi/$l.abi"
        echo "abi/$l.abi: $(grep -c '<elf-symbol ' "abi/$l.abi") symbols of $l.so.$ver"
    done
    exit 0
fi
build=${1:-build}

# --- planted faults ----------------------------------------------------------
# A small library like the real one (hidden visibility, the version
# script), from decompose.c (dltcal_decompose, dltcal_compose) and status.c
# (dltcal_strerror, dltcal_status_name), of a copy of the tree at DIR.
# tiny DIR OUT FILE...: compile FILEs (of DIR/src/core) and link OUT.
tiny() {
    dir=$1 out=$2; shift 2
    objs=
    for f in "$@"; do
        ${CC:-cc} -std=c99 -O2 -g -fPIC -fvisibility=hidden -DDLTCAL_BUILD \
            -I"$dir/include" -c "$dir/src/core/$f.c" -o "$dir/$f.o" || return 1
        objs="$objs $dir/$f.o"
    done
    # shellcheck disable=SC2086
    ${CC:-cc} -shared -Wl,-soname,libtiny.so.0 -Wl,--version-script,"$dir/src/core/libdltcal.map" \
        -o "$out" $objs -lm || return 1
    abi_of "$out" "$dir/include" "$out.abi"
}
copy_tree() {
    mkdir -p "$1/src"
    cp -r "$src/include" "$1/"
    cp -r "$src/src/core" "$1/src/"
}
planted=0
copy_tree "$tmp/a"
# the same sources elsewhere, every line of the header moved down
copy_tree "$tmp/elsewhere/x/y"
{ printf '/* a line */\n/* and another */\n'; cat "$src/include/dltcal.h"; } \
    > "$tmp/elsewhere/x/y/include/dltcal.h"
# dltcal_camera grows by a member
copy_tree "$tmp/grown"
sed 's|^    double t\[3\];                 /\* x_cam = R X + t (world unit) \*/$|&\n    int flags;|' \
    "$src/include/dltcal.h" > "$tmp/grown/include/dltcal.h"
if ! grep -q '^    int flags;$' "$tmp/grown/include/dltcal.h"; then
    say FAIL "check_abi.sh: dltcal_camera's t[3] line is gone from dltcal.h; plant the grown struct elsewhere"
elif tiny "$tmp/a" "$tmp/a/one.so" decompose && tiny "$tmp/a" "$tmp/a/two.so" decompose status &&
     tiny "$tmp/elsewhere/x/y" "$tmp/elsewhere/one.so" decompose &&
     tiny "$tmp/grown" "$tmp/grown/one.so" decompose; then
    abi_compare "$tmp/a/one.so.abi" "$tmp/a/two.so.abi" ||
        { cat "$tmp/report"; say FAIL "check_abi.sh: an added function fails the comparison"; }
    abi_compare "$tmp/a/one.so.abi" "$tmp/elsewhere/one.so.abi" ||
        { cat "$tmp/report"; say FAIL "check_abi.sh: the same sources built elsewhere fail the comparison"; }
    abi_compare "$tmp/a/two.so.abi" "$tmp/a/one.so.abi" &&
        say FAIL "check_abi.sh: a removed function (dltcal_strerror) passes the comparison"
    grep -q 'dltcal_strerror' "$tmp/report" || planted=1
    abi_compare "$tmp/a/one.so.abi" "$tmp/grown/one.so.abi" &&
        say FAIL "check_abi.sh: a grown dltcal_camera passes the comparison"
    grep -q 'dltcal_camera' "$tmp/report" || planted=1
    sed '2s/-->/-- -->/' "$tmp/a/two.so.abi" > "$tmp/a/unreadable.abi"
    abi_compare "$tmp/a/unreadable.abi" "$tmp/a/one.so.abi" &&
        say FAIL "check_abi.sh: a baseline that cannot be read passes the comparison"
    [ "$planted" = 0 ] || say FAIL "check_abi.sh: a planted fault failed without being named"
    [ "$failed" = 0 ] && say ok "the comparison passes an added function and a build elsewhere, fails a removed function, a grown struct and an unreadable baseline"
else
    say FAIL "check_abi.sh: the planted libraries did not build"
fi

# --- the built libraries against 0.2.0 ---------------------------------------
# abi/moved: "FUNCTION FROM TO", a function that left library FROM for
# library TO; its 0.2.0 callers still find it (one version node, DLTCAL_0,
# in both libraries, and TO is a dependency of FROM).
moved_suppr() { # LIB: the suppressions of the functions that left LIB
    grep -v '^#' "$src/abi/moved" | while read -r fn from to; do
        [ "$from" = "$1" ] && printf '[suppress_function]\n  name = %s\n  change_kind = deleted-function\n' "$fn"
    done
}
for l in $LIBS; do
    [ -f "$build/$l.so" ] || { say FAIL "$build/$l.so: not built"; continue; }
    abi_of "$build/$l.so" "$src/include" "$tmp/$l.abi" || { say FAIL "abidw failed on $build/$l.so"; continue; }
    moved_suppr "$l" > "$tmp/$l.suppr"
    if abi_compare "$src/abi/$l.abi" "$tmp/$l.abi" "$tmp/$l.suppr"; then
        say ok "$build/$l.so holds the ABI of 0.2.0 ($(grep -c '<elf-symbol ' "$src/abi/$l.abi") symbols of abi/$l.abi; $(grep -c '<elf-symbol ' "$tmp/$l.abi") now)"
    else
        cat "$tmp/report"; say FAIL "$build/$l.so breaks the ABI of 0.2.0 (abi/$l.abi)"
    fi
done
grep -v '^#' "$src/abi/moved" | while read -r fn from to; do
    [ -f "$tmp/$to.abi" ] || continue
    # only fn compared, the SONAMEs made alike
    printf '[suppress_function]\n  name_not_regexp = ^%s$\n' "$fn" > "$tmp/one.suppr"
    sed "s/soname='$to\.so\.\([0-9]*\)'/soname='$from.so.\1'/" "$tmp/$to.abi" > "$tmp/as-from.abi"
    if abi_compare "$src/abi/$from.abi" "$tmp/as-from.abi" "$tmp/one.suppr"; then
        echo "ok abi: $fn, moved from $from to $to, keeps its 0.2.0 signature"
    else
        cat "$tmp/report"; echo "FAIL abi: $fn moved from $from to $to and changed"; exit 1
    fi
done || failed=1

# --- 0.2.0's calls, as a program linked against 0.2.0 makes them -----------
# tests/tree/compat_0_2.c binds the kept names to their DLTCAL_0 version
# (as 0.2.0's programs are bound) and calls the renamed by their old
# names: each must give what its 0.3.0 form gives.
if [ -f "$build/libdltcal_workflow.so" ] && [ -f "$build/libdltcal.so" ]; then
    if ${CC:-cc} -std=c99 -Wall -Wextra -Werror -I"$src/include" -I"$src/src/core" \
            -I"$src/src/workflow" "$src/tests/tree/compat_0_2.c" -o "$tmp/compat" \
            -L"$build" -Wl,-rpath,"$(cd "$build" && pwd)" -ldltcal_workflow -ldltcal -lm \
            > "$tmp/compat.log" 2>&1; then
        readelf -V "$tmp/compat" | awk '/File: libdltcal_workflow/ {f = 1; next}
                /File:/ {f = 0} f && /Name:/ {print $3}' | sort > "$tmp/needs"
        if [ "$(tr '\n' ' ' < "$tmp/needs")" = "DLTCAL_0 DLTCAL_0.3 " ]; then
            echo "ok abi: compat_0_2 needs DLTCAL_0 (0.2.0's forms) and DLTCAL_0.3 (the new) of libdltcal_workflow.so.0"
        else
            say FAIL "compat_0_2 needs the versions $(tr '\n' ' ' < "$tmp/needs")of libdltcal_workflow.so.0, not DLTCAL_0 and DLTCAL_0.3"
        fi
        mkdir -p "$tmp/run"
        "$tmp/compat" "$tmp/run" || failed=1
    else
        cat "$tmp/compat.log"; say FAIL "tests/tree/compat_0_2.c does not build against $build"
    fi
fi
exit $failed
