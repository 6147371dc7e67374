#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# run_examples.sh BUILD: every example of README.md and of the manuals runs
# as written and prints what the text shows.
#   - Every session ("$ " lines) of README.md and of the section 1, 5 and 7
#     pages (tests/tree/examples.py reads them), run line by line from the
#     top of a scratch copy of the tree (the source tree's files linked,
#     examples/ copied, so that nothing is written into the tree), with
#     BUILD/env.sh sourced (dltcal on PATH), Debian's python3 first, a
#     scratch HOME; `cd`, `.` and `export` lines hold for the rest of their
#     block. Each command's output must be what the text shows after it
#     (nothing, if it shows nothing): exactly in the LAPACK build
#     (EXAMPLES_EXACT=1), numbers to 1e-6 in the others (the built-in solver
#     converges to the same camera, not to the same last bit: residuals
#     differed by 5e-8).
#   - A block that names a file in its first lines ("/* example.c:",
#     "# calibrate.py") is written to that file first; `make install ...`
#     runs for real (into the scratch HOME), any other `make` line as
#     `make -n`; a command whose program is missing is a SKIP line.
#   - A block that nothing runs fails: a README.md block that is neither a
#     session, the C example, a Python doctest (tests/python) nor the
#     demo's output, and a page's literal block that starts with a command
#     but has no prompt.
#   - The C programs in the EXAMPLES of each section-3 page, and the
#     README's C example, compiled against BUILD's libraries and run; where
#     the page says what it prints ("It prints" and a .Dl line), exactly.
#   - The README's `make demo` output, from BUILD/dltcal-demo, exactly.
#   - The session is the same in the README, `dltcal --help` and dltcal(1).
# A command with pipes is run stage by stage through files (see run_line):
# every stage's exit status counts, as with pipefail, and none is killed by
# SIGPIPE because a later one (head) stopped reading.
# LIBS: what to link the C examples with; SAN_FLAGS: the sanitizers' flags;
# SANITIZE, WITH_LAPACK: make's, for the make lines.
set -u
build=${1:-build}
src=$(pwd)
abs_build=$(cd "$build" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cc=${CC:-cc}
libs=${LIBS:-"$build/libdltcal_workflow.a $build/libdltcal.a -lmrcal -lapriltag -lapriltag-utils -lm -llapack"}
SAN=${SAN_FLAGS:-}
exact=${EXAMPLES_EXACT:-0}
failed=0

say() { echo "$1 $2"; [ "$1" = FAIL ] && failed=1; return 0; }

# same GOT WANT: the same lines; with EXAMPLES_EXACT=1 the same bytes, else
# numbers may differ in their last digits (1e-6 relative, or absolute
# below 1).
same() {
    if [ "$exact" = 1 ]; then
        cmp -s "$1" "$2"
        return
    fi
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
              if (d > 1e-6 * s) exit 1 } }
        END { if (FNR != n) exit 1 }' "$2" "$1"
}

# stages LINE: the commands of the pipeline LINE, one per line: split at
# each | outside quotes and $( ) that is not part of ||.
stages() {
    printf '%s\n' "$1" | awk '{
        s = ""; q = ""; depth = 0
        for (i = 1; i <= length($0); i++) {
            c = substr($0, i, 1)
            if (q != "") { if (c == q) q = ""; s = s c; continue }
            if (c == "\047" || c == "\"") { q = c; s = s c; continue }
            if (c == "$" && substr($0, i + 1, 1) == "(") { depth++; s = s "$("; i++; continue }
            if (c == ")" && depth > 0) { depth--; s = s c; continue }
            if (c == "|" && substr($0, i + 1, 1) == "|") { s = s "||"; i++; continue }
            if (c == "|" && depth == 0) { print s; s = ""; continue }
            s = s c
        }
        print s }'
}

# run_line LINE OUT ERR: LINE as sh would run it after the block's prelude,
# but each stage of its pipeline in turn, its input the previous stage's
# output (a file); fails naming the first stage that exits non-zero.
run_line() {
    stages "$1" > "$tmp/stages"
    : > "$tmp/stage.in"
    : > "$3"
    k=0
    while IFS= read -r stage; do
        k=$((k + 1))
        if ! sh -c ". '$tmp/prelude'; $stage" < "$tmp/stage.in" > "$tmp/stage.out" 2>> "$3"; then
            echo "(stage $k of the pipeline exits non-zero: $stage)" >> "$3"
            return 1
        fi
        mv "$tmp/stage.out" "$tmp/stage.in"
    done < "$tmp/stages"
    mv "$tmp/stage.in" "$2"
}

# The README's paths are those of the default build, build/; for another
# BUILD (build/asan, build/nolapack) they are moved there.
here() { sed "s|build/|$build/|g"; }

# The scratch tree: the source tree's entries linked, examples/ copied.
mkdir -p "$tmp/tree" "$tmp/home"
for f in "$src"/* "$src"/.[!.]*; do
    [ -e "$f" ] || continue
    case ${f##*/} in examples | .git) ;; *) ln -s "$f" "$tmp/tree/${f##*/}" ;; esac
done
cp -r "$src/examples" "$tmp/tree/examples"
module_built=0
ls "$build"/python/dltcal/_dltcal*.so > /dev/null 2>&1 && module_built=1

new_block() {
    cat > "$tmp/prelude" <<EOF
HOME='$tmp/home'; export HOME
PATH='$abs_build':/usr/local/bin:/usr/bin:/bin; export PATH
. '$abs_build/env.sh'
cd '$tmp/tree'
EOF
    block_skip=
}

# needs COMMAND: why the command cannot run here, or nothing; "always:"
# first when it is a skip whatever DLTCAL_REQUIRE_DATA says (the module is
# not built under the sanitizers: python3 is not instrumented).
needs() {
    first=${1%% *}
    case $first in
    python3)
        [ "$module_built" = 1 ] && return
        [ "${SANITIZE:-0}" != 0 ] && { echo "always: the Python module is not built under SANITIZE"; return; }
        echo "the Python module is not built in $build"; return ;;
    make | cd | . | export | "$build"/*) return ;;
    esac
    sh -c ". '$tmp/prelude'; command -v '$first'" < /dev/null > /dev/null 2>&1 ||
        echo "$first is not installed"
}

# one_command COMMAND WANT: run it as the text says; 0 if it prints WANT.
one_command() {
    : > "$tmp/got"
    : > "$tmp/err"
    case $1 in
    "cd "* | ". "* | "export "*)
        printf '%s\n' "$1" >> "$tmp/prelude"
        sh -c ". '$tmp/prelude'" < /dev/null > "$tmp/got" 2> "$tmp/err" ;;
    "make "*install*)
        run_line "make -C '$src' --no-print-directory -s BUILD='$build' SANITIZE='${SANITIZE:-0}' WITH_LAPACK='${WITH_LAPACK:-1}' ${1#make }" \
            "$tmp/got" "$tmp/err" ;;
    "make"*)
        run_line "make -n -C '$src' BUILD='$build' ${1#make} > /dev/null" "$tmp/got" "$tmp/err" ;;
    "cc "*)
        run_line "$cc $SAN ${1#cc }" "$tmp/got" "$tmp/err" ;;
    *)
        run_line "$1" "$tmp/got" "$tmp/err" ;;
    esac || return 1
    if [ -s "$2" ]; then same "$tmp/got" "$2"; else [ ! -s "$tmp/got" ]; fi
}

# The fenced block of README.md after the first line matching $1.
readme_block() {
    awk -v start="$1" 'index($0, start) {s=1; next}
        s && /^```/ {if (on) exit; on=1; next} s && on' README.md
}

# The demo first (the sessions read its files): it prints what the README
# says it prints.
readme_block "beside its truth:" | here > "$tmp/demo.want"
[ -s "$tmp/demo.want" ] || say FAIL "README.md: no block after 'beside its truth:'"
if [ -s "$tmp/demo.want" ] && "$build/dltcal-demo" "$build/dltcal" "$build/demo" > "$tmp/demo.out" 2>&1 &&
        cmp -s "$tmp/demo.out" "$tmp/demo.want"; then
    say ok "README.md make demo"
else
    say FAIL "README.md: make demo prints"; cat "$tmp/demo.out"
    echo "but the README says"; cat "$tmp/demo.want"
fi

# Run the plan of tests/tree/examples.py.
python3 tests/tree/examples.py README.md man/man1/*.1 man/man5/*.5 man/man7/*.7 > "$tmp/plan" ||
    say FAIL "tests/tree/examples.py cannot read the documents"
printf 'B (end)\n' >> "$tmp/plan"
block='' ncmd=0 bad=0 file='' cmd=''
finish_command() {
    [ -n "$cmd" ] || return 0
    ncmd=$((ncmd + 1))
    if [ -n "$block_skip" ]; then
        :
    elif why=$(needs "$cmd") && [ -n "$why" ]; then
        if [ "${DLTCAL_REQUIRE_DATA:-}" = 1 ] && [ "${why#always: }" = "$why" ]; then
            say FAIL "$block: \$ $cmd: $why, and DLTCAL_REQUIRE_DATA=1"; bad=1
        else
            echo "SKIP $block: ${why#always: } (\$ $cmd, and the rest of its block)"
        fi
        block_skip=1
    elif ! one_command "$cmd" "$tmp/want"; then
        say FAIL "$block: \$ $cmd"
        echo "prints:"; cat "$tmp/got" "$tmp/err" 2> /dev/null; echo "the text says:"; cat "$tmp/want"
        bad=1
    fi
    cmd=
}
finish_block() {
    finish_command
    [ -n "$block" ] && [ $bad = 0 ] && [ -z "$block_skip" ] && [ $ncmd -gt 0 ] &&
        say ok "$block ($ncmd commands)"
    block=$1 ncmd=0 bad=0 file=
    new_block
}
while IFS= read -r line; do
    case $line in
    "B "*) finish_block "${line#B }" ;;
    "E "*) say FAIL "${line#E }" ;;
    "F "*) finish_command
           file=$(sh -c ". '$tmp/prelude'; pwd" < /dev/null)/${line#F }; : > "$file" ;;
    "|"*) printf '%s\n' "${line#|}" >> "$file" ;;
    "C "*) finish_command
           cmd=$(printf '%s\n' "${line#C }" | here); : > "$tmp/want" ;;
    ">"*) printf '%s\n' "${line#>}" | here >> "$tmp/want" ;;
    esac
done < "$tmp/plan"

run_c() { # name source expected-output-file-or-empty
    name=$1 c_src=$2 want=$3
    # shellcheck disable=SC2086
    if ! $cc -std=c99 -Wall -Wextra -pedantic -Werror -Iinclude $SAN \
            "$c_src" -o "$tmp/prog" $libs 2> "$tmp/cc.err"; then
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

# The README's C example, against the static libraries (the session above
# builds it with pkg-config).
awk '/^## Use it from C/{s=1} s && /^```c$/{on=1; next} on && /^```$/{exit} on' \
    README.md > "$tmp/readme.c"
awk '/^## Use it from C/{s=1} s && /^\$ build\/example$/{p=1; next}
     p && /^```$/{exit} p' README.md > "$tmp/readme.want"
if [ -s "$tmp/readme.c" ] && [ -s "$tmp/readme.want" ]; then
    run_c "README.md C example (static)" "$tmp/readme.c" "$tmp/readme.want"
else
    say FAIL "README.md: no C example and its output under '## Use it from C'"
fi

# The same session in the README, dltcal --help and dltcal(1).
readme_block "A session, in" | grep '^\$ ' | sed 's/^\$ //' > "$tmp/session.cmds"
"$build/dltcal" --help | grep '^  \$ ' | sed 's/^  \$ //' > "$tmp/help.cmds"
awk '/^\.Sh DESCRIPTION/{d=1} d && /^\.Bd -literal/{on=1; next} on && /^\.Ed/{exit} on' \
    man/man1/dltcal.1 | grep '^\$ ' | sed 's/^\$ //' > "$tmp/man.cmds"
if [ -s "$tmp/session.cmds" ] && cmp -s "$tmp/session.cmds" "$tmp/help.cmds" &&
        cmp -s "$tmp/session.cmds" "$tmp/man.cmds"; then
    say ok "the session is the same in README.md, dltcal --help and dltcal(1)"
else
    say FAIL "the sessions differ: README / --help / dltcal(1):"
    cat "$tmp/session.cmds"; echo --; cat "$tmp/help.cmds"; echo --; cat "$tmp/man.cmds"
fi

# README.md stays short: what it is, the demo, install, an example each.
[ "$(wc -l < README.md)" -lt 300 ] || say FAIL "README.md has $(wc -l < README.md) lines (under 300)"
exit $failed
