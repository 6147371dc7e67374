#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# run_examples.sh BUILD: the documentation runs as written.
#   - the C program in the EXAMPLES of each section-3 page, and the README's
#     C example, compiled against BUILD's libraries and run; where the text
#     says what it prints ("It prints" and a .Dl line; the README's block
#     after "prints:") the output must be exactly that;
#   - the README's `make demo` output, from BUILD/dltcal-demo;
#   - the README's dltcal session, run line by line from the source tree,
#     each command's output compared with the README's;
#   - the session is the same in the README, `dltcal --help` and dltcal(1);
#   - every command in the EXAMPLES of each section-1 page exits 0.
# A command with pipes is run stage by stage through files (see run_line):
# every stage's exit status counts, as with pipefail, and none is killed by
# SIGPIPE because a later one (head) stopped reading.
# LIBS: what to link the C examples with.
set -u
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cc=${CC:-cc}
libs=${LIBS:-"$build/libdltcal_workflow.a $build/libdltcal.a -lmrcal -lapriltag -lapriltag-utils -lm -llapack"}
SAN=${SAN_FLAGS:-}
failed=0

say() { echo "$1 $2"; [ "$1" = FAIL ] && failed=1; return 0; }

# same GOT WANT: the same lines and fields; numbers may differ in their last
# digits (1e-9 relative: builds with and without LAPACK converge to the
# same camera, not to the same last bit). An empty WANT fails: it is a
# README block that was not found, not an output to agree with.
same() {
    [ -s "$2" ] || { echo "(the README's block is empty)" >&2; return 1; }
    awk 'FILENAME == ARGV[1] { want[FNR] = $0; n = FNR; next }
        { if (FNR > n) exit 1
          k = split(want[FNR], w); m = split($0, g)
          if (k != m) exit 1
          for (i = 1; i <= k; i++) {
              if (w[i] == g[i]) continue
              if (w[i] !~ /^[-+0-9.eE]+$/ || g[i] !~ /^[-+0-9.eE]+$/) exit 1
              a = w[i] + 0; b = g[i] + 0; d = a - b; if (d < 0) d = -d
              s = (a < 0 ? -a : a); if ((b < 0 ? -b : b) > s) s = (b < 0 ? -b : b)
              if (s < 1) s = 1
              if (d > 1e-9 * s) exit 1 } }
        END { if (FNR != n) exit 1 }' "$2" "$1"
}

# stages LINE: the commands of the pipeline LINE, one per line: split at
# each | outside quotes that is not part of ||.
stages() {
    printf '%s\n' "$1" | awk '{
        s = ""; q = ""
        for (i = 1; i <= length($0); i++) {
            c = substr($0, i, 1)
            if (q != "") { if (c == q) q = ""; s = s c; continue }
            if (c == "\047" || c == "\"") { q = c; s = s c; continue }
            if (c == "|" && substr($0, i + 1, 1) == "|") { s = s "||"; i++; continue }
            if (c == "|") { print s; s = ""; continue }
            s = s c
        }
        print s }'
}

# run_line LINE OUT ERR: LINE as sh would run it, but each stage of its
# pipeline in turn, its input the previous stage's output (a file); fails
# naming the first stage that exits non-zero. stdout in OUT, stderr in ERR.
run_line() {
    stages "$1" > "$tmp/stages"
    : > "$tmp/stage.in"
    : > "$3"
    k=0
    while IFS= read -r stage; do
        k=$((k + 1))
        if ! sh -c "$stage" < "$tmp/stage.in" > "$tmp/stage.out" 2>> "$3"; then
            echo "(stage $k of the pipeline exits non-zero: $stage)" >> "$3"
            return 1
        fi
        mv "$tmp/stage.out" "$tmp/stage.in"
    done < "$tmp/stages"
    mv "$tmp/stage.in" "$2"
}

nothing() { [ ! -s "$1" ]; } # nothing GOT WANT: GOT is empty

run_c() { # name source expected-output-file-or-empty
    name=$1 src=$2 want=$3
    # shellcheck disable=SC2086
    if ! $cc -std=c99 -Wall -Wextra -pedantic -Werror -Iinclude $SAN \
            "$src" -o "$tmp/prog" $libs 2> "$tmp/cc.err"; then
        say FAIL "$name: the example does not compile:"; cat "$tmp/cc.err"; return
    fi
    if ! "$tmp/prog" > "$tmp/out" 2> "$tmp/err"; then
        say FAIL "$name: the example exits non-zero:"; cat "$tmp/err"; return
    fi
    if [ -n "$want" ] && ! cmp -s "$want" "$tmp/out"; then
        say FAIL "$name: the example prints"; cat "$tmp/out"
        echo "but the text says"; cat "$want"; return
    fi
    say ok "$name"
}

for page in man/man3/*.3; do
    base=$(basename "$page")
    awk '/^\.Sh EXAMPLES/{ex=1} ex && /^\.Bd -literal/{on=1; next}
         on && /^\.Ed/{exit} on' "$page" | sed 's/\\e/\\/g' > "$tmp/$base.c"
    grep -q 'int main' "$tmp/$base.c" || continue
    awk '/^\.Sh EXAMPLES/{ex=1} ex && /^It prints/{p=1; next}
         p && /^\.Dl /{sub(/^\.Dl /, ""); print; exit}' "$page" > "$tmp/$base.want"
    want=""; [ -s "$tmp/$base.want" ] && want="$tmp/$base.want"
    run_c "$page EXAMPLES" "$tmp/$base.c" "$want"
done

# The fenced block of README.md after the first line matching $1 (a C
# example's block starts with ```c).
readme_block() {
    awk -v start="$1" 'index($0, start) {s=1; next}
        s && /^```/ {if (on) exit; on=1; next} s && on' README.md
}

awk '/^## Use it from C/{s=1} s && /^```c$/{on=1; next} on && /^```$/{exit} on' \
    README.md > "$tmp/readme.c"
awk '/^## Use it from C/{s=1} s && /prints:$/{p=1; next}
     p && /^```$/{if (on) exit; on=1; next} p && on' README.md > "$tmp/readme.want"
if [ -s "$tmp/readme.c" ]; then
    run_c "README.md C example" "$tmp/readme.c" "$tmp/readme.want"
else
    say FAIL "README.md: no C example under '## Use it from C'"
fi

# The README's paths are those of the default build, build/; for another
# BUILD (build/asan, build/nolapack) they are moved there.
here() { sed "s|build/|$build/|g"; }

# The demo prints what the README says it prints.
readme_block "beside its truth:" | here > "$tmp/demo.want"
[ -s "$tmp/demo.want" ] || say FAIL "README.md: no block after 'beside its truth:'"
if [ -s "$tmp/demo.want" ] && "$build/dltcal-demo" "$build/dltcal" "$build/demo" > "$tmp/demo.out" 2>&1 &&
        cmp -s "$tmp/demo.out" "$tmp/demo.want"; then
    say ok "README.md make demo"
else
    say FAIL "README.md: make demo prints"; cat "$tmp/demo.out"
    echo "but the README says"; cat "$tmp/demo.want"
fi

# The README's session, run as written (its paths are the source tree's).
readme_block "A session, in" > "$tmp/session.as-written"
grep -q '^\$ ' "$tmp/session.as-written" ||
    say FAIL "README.md: no session (no \$ lines in the block after 'A session, in')"
here < "$tmp/session.as-written" > "$tmp/session"
grep '^\$ ' "$tmp/session.as-written" | sed 's/^\$ //' > "$tmp/session.cmds"
grep '^\$ ' "$tmp/session" | sed 's/^\$ //' > "$tmp/session.run"
n=0
ok=1
while IFS= read -r line; do
    n=$((n + 1))
    # What the README shows after this command, up to the next one.
    awk -v k="$n" '/^\$ /{c++; next} c == k' "$tmp/session" > "$tmp/want.$n"
    # A command the README shows without output must print nothing.
    if [ -s "$tmp/want.$n" ]; then agree=same; else agree=nothing; fi
    if ! run_line "$line" "$tmp/got.$n" "$tmp/err.$n" ||
            ! $agree "$tmp/got.$n" "$tmp/want.$n" 2>> "$tmp/err.$n"; then
        say FAIL "README.md session: \$ $line"
        echo "prints:"; cat "$tmp/got.$n" "$tmp/err.$n"; echo "the README says:"; cat "$tmp/want.$n"
        ok=0
    fi
done < "$tmp/session.run"
[ $ok = 1 ] && [ $n -gt 0 ] && say ok "README.md session ($n commands)"

# The same session in dltcal --help and dltcal(1).
"$build/dltcal" --help | grep '^  \$ ' | sed 's/^  \$ //' > "$tmp/help.cmds"
awk '/^\.Sh DESCRIPTION/{d=1} d && /^\.Bd -literal/{on=1; next} on && /^\.Ed/{exit} on' \
    man/man1/dltcal.1 | sed 's/^\$ //' > "$tmp/man.cmds"
if cmp -s "$tmp/session.cmds" "$tmp/help.cmds" && cmp -s "$tmp/session.cmds" "$tmp/man.cmds"; then
    say ok "the session is the same in README.md, dltcal --help and dltcal(1)"
else
    say FAIL "the sessions differ: README / --help / dltcal(1):"
    cat "$tmp/session.cmds"; echo --; cat "$tmp/help.cmds"; echo --; cat "$tmp/man.cmds"
fi

# Every command of the section-1 pages' EXAMPLES runs.
for page in man/man1/*.1; do
    awk '/^\.Sh EXAMPLES/{ex=1} ex && /^\.Bd -literal/{on=1; next}
         on && /^\.Ed/{on=0} on && /^\$ /{sub(/^\$ /, ""); print}' "$page" |
        sed 's/\\e/\\/g' | here > "$tmp/cmds"
    [ -s "$tmp/cmds" ] || { say FAIL "$page: no EXAMPLES"; continue; }
    bad=0
    while IFS= read -r line; do
        if ! run_line "$line" "$tmp/out" "$tmp/err"; then
            say FAIL "$page EXAMPLES: \$ $line"; cat "$tmp/err"; bad=1
        fi
    done < "$tmp/cmds"
    [ $bad = 0 ] && say ok "$page EXAMPLES"
done
exit $failed
