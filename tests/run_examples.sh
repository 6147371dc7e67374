#!/bin/sh
# run_examples.sh BUILD: the documentation runs as written.
# (BUILD/demo_core must be built: the Makefile's check target does it.)
# Compiles and runs the C program in the EXAMPLES section of each section-3
# manual page and the C example of README.md, against BUILD/libdltcal.a;
# where the text says what it prints ("It prints" and a .Dl line in a page,
# the block after "prints:" in the README), the output must be exactly that.
set -eu
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cc=${CC:-cc}
libs="$build/libdltcal.a -llapack -lm"
failed=0

run_c() { # name source expected-output-file-or-empty
    name=$1 src=$2 want=$3
    if ! $cc -std=c99 -Wall -Wextra -pedantic -Werror -Iinclude $SAN \
            "$src" -o "$tmp/prog" $libs 2> "$tmp/cc.err"; then
        echo "FAIL $name: the example does not compile:"; cat "$tmp/cc.err"
        failed=1; return
    fi
    if ! "$tmp/prog" > "$tmp/out" 2> "$tmp/err"; then
        echo "FAIL $name: the example exits non-zero:"; cat "$tmp/err"
        failed=1; return
    fi
    if [ -n "$want" ] && ! cmp -s "$want" "$tmp/out"; then
        echo "FAIL $name: the example prints"; cat "$tmp/out"
        echo "but the text says"; cat "$want"
        failed=1; return
    fi
    echo "ok   $name"
}

SAN=${SAN_FLAGS:-}
for page in man/man3/*.3; do
    base=$(basename "$page")
    # The first literal display after .Sh EXAMPLES, mdoc escapes undone.
    awk '/^\.Sh EXAMPLES/{ex=1} ex && /^\.Bd -literal/{on=1; next}
         on && /^\.Ed/{exit} on' "$page" | sed 's/\\e/\\/g' > "$tmp/$base.c"
    [ -s "$tmp/$base.c" ] || continue
    grep -q 'int main' "$tmp/$base.c" || continue
    awk '/^\.Sh EXAMPLES/{ex=1} ex && /^It prints/{p=1; next}
         p && /^\.Dl /{sub(/^\.Dl /, ""); print; exit}' "$page" > "$tmp/$base.want"
    want=""; [ -s "$tmp/$base.want" ] && want="$tmp/$base.want"
    run_c "$page EXAMPLES" "$tmp/$base.c" "$want"
done

# README.md: the block after the line "```c" in the section "Use it from C".
awk '/^## Use it from C/{s=1} s && /^```c$/{on=1; next} on && /^```$/{exit} on' \
    README.md > "$tmp/readme.c"
awk '/^## Use it from C/{s=1} s && /prints:$/{p=1; next}
     p && /^```$/{if (on) exit; on=1; next} p && on' README.md > "$tmp/readme.want"
if [ -s "$tmp/readme.c" ]; then
    run_c "README.md C example" "$tmp/readme.c" "$tmp/readme.want"
else
    echo "FAIL README.md: no C example under '## Use it from C'"; failed=1
fi
# README.md: the demo prints what the session says.
awk '/`make demo` prints:$/{p=1; next} p && /^```$/{if (on) exit; on=1; next}
     p && on' README.md > "$tmp/demo.want"
if [ -x "$build/demo_core" ] && "$build/demo_core" > "$tmp/demo.out" 2>&1 &&
        cmp -s "$tmp/demo.out" "$tmp/demo.want"; then
    echo "ok   README.md make demo session"
else
    echo "FAIL README.md: make demo prints"; cat "$tmp/demo.out" 2>/dev/null
    echo "but the README says"; cat "$tmp/demo.want"
    failed=1
fi
exit $failed
