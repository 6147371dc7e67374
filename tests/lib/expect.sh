# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# expect.sh: sourced by the command's test scripts that judge a command by
# its exit status and its standard error (tests/dltcal/check_outputs.sh,
# check_triangulate.sh). The script sets suite (the word its lines start
# with) and failed=0 first, and runs in a scratch directory.
#
# ok TEXT, fail TEXT: one check's line ("ok   SUITE: TEXT", "FAIL ...");
# fail also sets failed=1.
ok() { echo "ok   $suite: $1"; }
fail() { echo "FAIL $suite: $1"; failed=1; }

# expect NAME STATUS PATTERN -- COMMAND...: runs COMMAND with its standard
# output in ./out and its standard error in ./err; one check, passed when
# the exit status is STATUS and err matches PATTERN (grep -E; EMPTY: err
# must be empty).
expect() {
    name=$1 want=$2 pattern=$3
    shift 4
    "$@" > out 2> err
    got=$?
    if [ "$pattern" = EMPTY ]; then
        [ -s err ] && matched=false || matched=true
    elif grep -Eq -- "$pattern" err; then
        matched=true
    else
        matched=false
    fi
    if [ "$got" -eq "$want" ] && $matched; then
        ok "$name"
    else
        fail "$name: exit $got (wanted $want): $(head -c 600 err)"
    fi
}
