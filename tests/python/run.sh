#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# run.sh PYTHON BUILD BUILT SANITIZE: the pytest suites of the Python
# module (tests/python/test_*.py) on the module in BUILD/python, linked
# against BUILD's libraries. BUILT is make's PY_ALL: empty when the module
# was not built (no python3-dev or numpy, or a sanitizer build); SANITIZE
# make's. Prints pytest's report, then one line per test for
# tests/lib/run_counted.sh: "ok   python: TEST", "FAIL python: TEST" or
# "SKIP python: TEST (why)". A module that was not built, or a missing
# pytest, is a SKIP line, and a FAIL with DLTCAL_REQUIRE_DATA=1 (as CI
# runs); under the sanitizers (python3 is not instrumented) always a SKIP.
set -u
python=$1
build=$2
built=${3:-}
sanitize=${4:-0}
here=$(dirname "$0")

missing() {
    if [ "${DLTCAL_REQUIRE_DATA:-}" = 1 ]; then
        echo "FAIL python: $1, and DLTCAL_REQUIRE_DATA=1"; exit 1
    fi
    echo "SKIP python: $1"; exit 0
}
if [ "$sanitize" != 0 ]; then
    echo "SKIP python: not built under SANITIZE=$sanitize (python3 is not instrumented)"; exit 0
fi
[ -n "$built" ] || missing "the module was not built (python3-dev, python3-numpy; not under SANITIZE)"
"$python" -c 'import pytest' 2>/dev/null || missing "no pytest for $python (python3-pytest)"

log=$(mktemp)
trap 'rm -f "$log"' EXIT
DLTCAL_BUILD=$build PYTHONPATH="$build/python:$here${PYTHONPATH:+:$PYTHONPATH}" \
LD_LIBRARY_PATH="$build${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
    "$python" -m pytest -p no:cacheprovider -q -rA "$here" > "$log" 2>&1
status=$?
sed 's/^\(ok\|FAIL\|SKIP\)/  \1/' "$log"
# pytest's short summary: "PASSED file::test", "FAILED file::test - why",
# "ERROR file::test", "SKIPPED [1] file:line: why"
awk '/^PASSED /  { sub(/^[^:]*::/, "", $2); print "ok   python: " $2 }
     /^(FAILED|ERROR) / { t = $2; sub(/^[^:]*::/, "", t); print "FAIL python: " t }
     /^SKIPPED / { $1 = ""; $2 = ""; sub(/^ +/, ""); print "SKIP python: " $0 }' "$log"
if [ $status -ne 0 ] && ! grep -q '^\(FAILED\|ERROR\) ' "$log"; then
    echo "FAIL python: pytest exited with status $status"
fi
exit $status
