#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# run.sh FUZZ_DIR SECONDS JOBS TARGET...: fuzz each TARGET for SECONDS
# from a copy of its corpus, JOBS targets at a time (so that 16 targets
# take the time 8 did on two cores), one ok/FAIL line each in the
# targets' order; fails when a target does (its log's end printed).
set -u
dir=$1 seconds=$2 jobs=$3
shift 3
one() { # TARGET
    t=$1
    rm -rf "$dir/work/$t" && mkdir -p "$dir/work/$t" && cp tests/fuzz/corpus/"$t"/* "$dir/work/$t/"
    "$dir/fuzz_$t" -max_total_time="$seconds" -max_len=4096 -artifact_prefix="$dir/$t-" \
        "$dir/work/$t" > "$dir/$t.log" 2>&1
    echo $? > "$dir/$t.status"
}
if [ "${1:-}" = --one ]; then
    one "$2"
    exit 0
fi
printf '%s\n' "$@" | xargs -P "$jobs" -I{} "$0" "$dir" "$seconds" "$jobs" --one {}
failed=0
for t in "$@"; do
    if [ "$(cat "$dir/$t.status" 2> /dev/null)" = 0 ]; then
        echo "ok   fuzz: $t, $seconds s: $(grep -o 'DONE.*' "$dir/$t.log")"
    else
        tail -40 "$dir/$t.log"
        echo "FAIL fuzz: $t"
        failed=1
    fi
done
exit $failed
