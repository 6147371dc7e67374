#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# run.sh LOGDIR NAME CMD...: one program of make bench. Runs CMD with its
# output shown and kept in LOGDIR/NAME.txt (what tools/bench/figures.py
# writes into FIGURES.md), the load average before and after on the
# file's first and last lines; exits with CMD's status.
set -u
dir=$1 name=$2
shift 2
log="$dir/$name.txt"
{ echo "## load before: $(cut -d' ' -f1-3 /proc/loadavg)"; } > "$log"
status=0
{ "$@" 2>&1 || echo "$?" > "$dir/$name.status"; } | tee -a "$log"
[ -f "$dir/$name.status" ] && status=$(cat "$dir/$name.status")
echo "## load after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$log"
exit "$status"
