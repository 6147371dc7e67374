#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_deps.sh: each goal of the Makefile installs only what it needs
# (tools/deps.sh GOAL), every package it names exists in Debian 12, and
# DLTCAL_NO_DEPS=1 keeps make from running it. make demo's share stays
# small: its packages are the build's and gnuplot's, and on a clean Debian
# 12 they come to fewer than 200 packages (128 when measured; 516 when
# make demo installed what make check needs).
set -u
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
failed=0
say() { echo "$1 $2"; [ "$1" = FAIL ] && failed=1; return 0; }

for goal in demo build check firmware bench deb; do
    list=$(tools/deps.sh --list "$goal") || { say FAIL "deps: tools/deps.sh --list $goal fails"; continue; }
    [ -n "$list" ] || say FAIL "deps: $goal names no package"
done
tools/deps.sh --list nonsense > /dev/null 2>&1 && say FAIL "deps: an unknown goal is accepted"

demo=$(tools/deps.sh --list demo)
want=$( (tools/deps.sh --list build | tr ' ' '\n'; echo gnuplot-nox) | sort -u | tr '\n' ' ' | sed 's/ $//')
if [ "$demo" = "$want" ]; then
    say ok "deps: make demo's packages are the build's and gnuplot's ($demo)"
else
    say FAIL "deps: make demo installs '$demo', not the build's and gnuplot's ($want)"
fi

# Every package is one apt knows (a name mistyped would stop a fresh
# machine's make); without package lists (apt-get update never ran) apt
# knows none, and the rest is left out.
if ! apt-cache policy make 2> /dev/null | grep -q 'Candidate: [0-9]'; then
    echo "SKIP deps: apt has no package lists here (apt-get update): the names and the measure"
    exit $failed
fi
# shellcheck disable=SC2046
known=$(apt-cache policy $(tools/deps.sh --list deb bench) 2> /dev/null |
    awk '/^[^ ]/ { p = $1; sub(/:$/, "", p) } /Candidate: [0-9]/ { print p }' | sort -u)
unknown=$(tools/deps.sh --list deb bench | tr ' ' '\n' | sort -u | comm -23 - "$(echo "$known" > "$tmp"; echo "$tmp")" |
    tr '\n' ' ')
if [ -n "$unknown" ]; then
    say FAIL "deps: packages apt does not know:$unknown"
else
    say ok "deps: every package of every goal is one apt knows"
fi
measure=$(tools/deps.sh --measure demo 2> /dev/null)
n=$(echo "$measure" | sed -n 's/.*: \([0-9]*\) packages.*/\1/p')
if [ -n "$n" ] && [ "$n" -lt 200 ]; then
    say ok "deps: $measure"
else
    say FAIL "deps: make demo would install too much: ${measure:-tools/deps.sh --measure demo fails}"
fi

# make runs tools/deps.sh GOAL before each goal, and not with DLTCAL_NO_DEPS=1.
for goal in demo check firmware bench; do
    make -n --no-print-directory "deps-$goal" DLTCAL_NO_DEPS=0 | grep -q "tools/deps.sh $goal" ||
        say FAIL "deps: make $goal does not run tools/deps.sh $goal"
    make -n --no-print-directory "deps-$goal" DLTCAL_NO_DEPS=1 | grep -q "tools/deps.sh" &&
        say FAIL "deps: make $goal runs tools/deps.sh despite DLTCAL_NO_DEPS=1"
done
for goal in demo check firmware bench; do
    grep -q "^$goal: deps-$goal" Makefile || say FAIL "deps: make $goal does not depend on deps-$goal"
done
[ $failed = 0 ] && say ok "deps: make runs tools/deps.sh GOAL before each goal, never with DLTCAL_NO_DEPS=1"
exit $failed
