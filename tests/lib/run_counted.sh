#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# run_counted.sh NAME COMMAND...: runs a test script, shows its output, and
# with DLTCAL_CHECK_COUNTS naming a file appends "run N skip M NAME" to it
# for make check's closing count: N the lines the script printed starting
# with "ok" or "FAIL" (one per check), M those starting with "SKIP". Exits
# with the script's status (the output goes through a file, so that no pipe
# loses it). Its last line says the seconds it took ("== NAME: N s").
set -u
name=$1
shift
log=$(mktemp)
trap 'rm -f "$log"' EXIT
start=$(date +%s)
"$@" > "$log" 2>&1
status=$?
cat "$log"
echo "== $name: $(( $(date +%s) - start )) s"
if [ -n "${DLTCAL_CHECK_COUNTS:-}" ]; then
    run=$(grep -c -E '^(ok|FAIL)( |$)' "$log")
    skip=$(grep -c '^SKIP ' "$log")
    echo "run $run skip $skip $name" >> "$DLTCAL_CHECK_COUNTS" || exit 1
fi
exit $status
