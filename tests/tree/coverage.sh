#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# coverage.sh BUILD: what the suites of make check reach of src/, measured
# by gcovr on BUILD (a tree built with --coverage, the suites run): line
# and branch coverage per file and in all, into BUILD/coverage.txt and the
# coverage section of FIGURES.md (between its markers; the file is made
# when missing). Fails when a file of src/ is not reached at all.
set -eu
command -v gcovr > /dev/null 2>&1 || { echo "coverage: gcovr is not installed (as root: apt-get install -y gcovr)" >&2; exit 1; }
build=${1:-build/coverage}
out=$build/coverage.txt
gc() { gcovr -r . --object-directory "$build/obj" --filter 'src/' \
           --exclude-unreachable-branches "$@"; }
{
    echo "Lines, per file (gcovr $(gcovr --version | sed -n '1s/^gcovr //p')):"
    gc --txt
    echo
    echo "Branches, per file:"
    gc --txt --branches
} > "$out"
cat "$out"
lines=$(awk '/^TOTAL/ {print $4; exit}' "$out")
branches=$(awk '/^Branches/ {b = 1} b && /^TOTAL/ {print $4; exit}' "$out")
# A file of src/ that no suite reached: in the report with 0 lines run,
# or missing from it (gcovr lists only files some object was built from).
unreached=$(for f in $(git ls-files 'src/*.c' 2> /dev/null || find src -name '*.c'); do
    row=$(awk -v f="$f" '$1 == f {print $3; exit}' "$out")
    [ -n "$row" ] && [ "$row" != 0 ] || echo "$f"
done | grep -v -x 'src/core/freestanding.c' || true)
figures=FIGURES.md
[ -f "$figures" ] || printf '# dltcal: measured figures\n\nWritten by `make bench` and `make coverage`; each section says when and where.\n' > "$figures"
section=$(mktemp)
{
    echo "<!-- coverage begin: written by make coverage -->"
    echo "## Test coverage"
    echo
    echo "What \`make check\`'s suites (the LAPACK pass) reach of \`src/\`, measured by"
    echo "gcovr on a build with \`--coverage\` (\`make coverage\`), commit"
    echo "$(git rev-parse --short HEAD 2> /dev/null || echo unknown), $(date -u +%Y-%m-%d)."
    echo "Lines $lines, branches $branches in all; per file in \`build/coverage/coverage.txt\`:"
    echo
    echo '| file | lines | covered | branches | covered |'
    echo '|---|---:|---:|---:|---:|'
    awk '/^Lines, per file/ {t = "l"; next} /^Branches, per file/ {t = "b"; next}
         t && /^(src|TOTAL)/ { if (!($1 in seen)) { seen[$1] = 1; order[++n] = $1 }
                               v[$1, t] = $2; c[$1, t] = $4 }
         END { for (i = 1; i <= n; i++) { f = order[i]
                   printf "| %s | %s | %s | %s | %s |\n", f, v[f, "l"], c[f, "l"],
                          v[f, "b"], c[f, "b"] } }' "$out"
    echo "<!-- coverage end -->"
} > "$section"
awk -v sec="$section" '
    /<!-- coverage begin/ { while ((getline l < sec) > 0) print l; skip = 1; done = 1; next }
    /<!-- coverage end -->/ { skip = 0; next }
    !skip { print }
    END { if (!done) { print ""; while ((getline l < sec) > 0) print l } }' "$figures" > "$figures.tmp"
mv "$figures.tmp" "$figures"
rm -f "$section"
echo "coverage: lines $lines, branches $branches (FIGURES.md, $out)"
if [ -n "$unreached" ]; then
    echo "FAIL coverage: files of src/ that no suite reaches: $(echo $unreached)"
    exit 1
fi
