#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_layout.sh [BUILD]: the layout and the documentation keep their
# promises (make check runs it from the source tree).
#   - src/core/ includes no <stdio.h>, <stdlib.h> or <string.h> and calls no
#     heap or stdio function (freestanding.c, the memcpy family for builds
#     without libc, excepted); BUILD/libdltcal.a references none either;
#   - the firmware recipe of dltcal-firmware(7) and dltcal(3) is one command, the
#     same in both, and it compiles for the Cortex-M7 exactly the core's
#     files, which then link into the firmware programs;
#   - every exported function of both headers opens a manual page by its
#     own name: a page whose NAME lists it, or a `.so` stub to one; and the
#     SYNOPSIS lines declare what the headers declare;
#   - README.md's layout table and DEVELOPERS.md name every folder;
#   - no stale text: "the seed's" closed form, or DESIGN.md, in the headers,
#     the manuals, README.md or the command's strings (its help).
# The checks of the core, the pages and the SYNOPSIS lines also run once on
# a planted fault, to show that they can fail.
#
# For a new function, two helpers write what the manual check asks for:
#   tests/tree/check_layout.sh --synopsis FUNCTION...  the .Ft/.Fn lines of each,
#                                                 from the headers, for a
#                                                 page's SYNOPSIS
#   tests/tree/check_layout.sh --stub PAGE FUNCTION... man/man3/FUNCTION.3, a
#                                                 .so stub to man3/PAGE.3
#                                                 (add .Nm FUNCTION to PAGE's
#                                                 NAME too)
set -u
# header_sigs HEADER...: "name(arg,arg) -> ret" of each DLTCAL_API function.
header_sigs() {
    for h in "$@"; do ${CC:-cc} -fpreprocessed -dD -E -P -x c "$h"; done 2> /dev/null |
        tr '\n' ' ' | tr ';' '\n' | grep 'DLTCAL_API ' | sed 's/.*DLTCAL_API //' |
        sed -e 's/[[:space:]][[:space:]]*/ /g' -e 's/ *\([(),]\) */\1/g' -e 's/ $//' |
        sed -n 's/^\(.*[ *]\)\(dltcal_[a-z0-9_]*\)(\(.*\))$/\2(\3) -> \1/p' |
        sed 's/ *-> \(.*\) *$/ -> \1/; s/ $//' | sort -u
}
# man_sigs PAGE...: the same from the .Ft/.Fn lines of each SYNOPSIS.
man_sigs() {
    awk '/^\.Sh SYNOPSIS/{s=1; next} /^\.Sh/{s=0}
         s && /^\.Ft /{sub(/^\.Ft /, ""); ret=$0; next}
         s && /^\.Fn /{name=$2; line=$0; sub(/^\.Fn [^ ]* */, "", line);
             args=""; n=split(line, q, "\"");
             for (i = 2; i <= n; i += 2) args = args (args == "" ? "" : ",") q[i];
             if (line == "void") args = "void";
             print name "(" args ") -> " ret}' "$@" | sed 's/ \*/ */g' | sort -u
}

case ${1:-} in
--synopsis)
    shift
    header_sigs include/dltcal.h include/dltcal_workflow.h > "${TMPDIR:-/tmp}/sigs.$$"
    for fn in "$@"; do
        line=$(grep "^$fn(" "${TMPDIR:-/tmp}/sigs.$$") ||
            { echo "check_layout.sh: $fn is not declared DLTCAL_API" >&2; continue; }
        echo ".Ft ${line##* -> }"
        args=${line#*(}; args=${args%) -> *}
        if [ "$args" = void ]; then echo ".Fn $fn void"
        else printf '.Fn %s "%s"\n' "$fn" "$(echo "$args" | sed 's/,/" "/g')"; fi
    done
    rm -f "${TMPDIR:-/tmp}/sigs.$$"
    exit 0 ;;
--stub)
    shift; page=${1%.3}; shift
    for fn in "$@"; do
        printf '%s\n' '.\" SPDX-License-Identifier: BSD-2-Clause' \
            '.\" Copyright (c) 2026 The dltcal authors' ".so man3/$page.3" > "man/man3/$fn.3"
    done
    exit 0 ;;
esac
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
say() { echo "$1 $2"; [ "$1" = FAIL ] && failed=1; return 0; }

# --- the core's C: no heap, no stdio -------------------------------------
HEAP_STDIO='malloc|calloc|realloc|free|printf|fprintf|sprintf|snprintf|puts|fputs|putchar|fopen|fclose|fwrite|fread|exit|abort'

# core_violations DIR: print each offending line of DIR/*.[ch] (comments
# removed by the preprocessor's -fpreprocessed pass, which expands nothing).
core_violations() {
    for f in "$1"/*.c "$1"/*.h; do
        [ "$(basename "$f")" = freestanding.c ] && continue
        ${CC:-cc} -fpreprocessed -dD -E -P -x c "$f" 2> /dev/null |
            grep -E -e '^[[:space:]]*#[[:space:]]*include[[:space:]]*<(stdio|stdlib|string)\.h>' \
                -e "(^|[^A-Za-z0-9_.>])($HEAP_STDIO)[[:space:]]*\\(" |
            sed "s|^|$f: |"
    done
}

bad=$(core_violations src/core)
if [ -n "$bad" ]; then
    say FAIL "src/core uses the heap or stdio:"; echo "$bad"
else
    say ok "src/core: no <stdio.h>, <stdlib.h>, <string.h>, heap or stdio calls"
fi
mkdir -p "$tmp/core"
cp src/core/*.h "$tmp/core/"
printf '#include <string.h>\nstatic void f(char *p) { free(p); }\n' > "$tmp/core/bad.h"
n=$(core_violations "$tmp/core" | wc -l)
[ "$n" -ge 2 ] || say FAIL "check_layout.sh: the heap/stdio check misses a planted include and free()"

if [ -f "$build/libdltcal.a" ]; then
    refs=$(nm -u "$build/libdltcal.a" | awk '{print $2}' |
           grep -E -x "($HEAP_STDIO|_sbrk|__printf_chk|__fprintf_chk)" | sort -u)
    if [ -n "$refs" ]; then
        say FAIL "$build/libdltcal.a calls $(echo "$refs" | tr '\n' ' ')"
    else
        say ok "$build/libdltcal.a: no heap or stdio symbol referenced"
    fi
fi

# --- the workflow's sub-layers: each uses only the ones below it ------------
# io/ (files, numbers, bytes, quoting) at the bottom; records/ (dltcal's own
# records) and mrcal/ (mrcal's files) on io/; image/ on io/ and records/;
# interop/ (other programs' camera files) on io/ and mrcal/; compat/
# (0.2.0's forms, for the shared library) on all of them. Checked on the
# includes ("L/name.h") and, when the library is built, on the symbols each
# object takes from the others (a prototype written by hand would pass the
# first check, not the second).
WF_LAYERS="io records mrcal image interop compat"
wf_allowed() {
    case $1 in
    io) echo "io" ;; records | mrcal) echo "io $1" ;;
    image) echo "io records image" ;; interop) echo "io mrcal interop" ;;
    compat) echo "io records mrcal image interop compat" ;;
    esac
}
# wf_include_violations DIR: each include of DIR/L/*.[ch] that names a
# sub-layer L may not use, or reaches outside by "../".
wf_include_violations() {
    for l in $WF_LAYERS; do
        for f in "$1/$l"/*.[ch]; do
            [ -f "$f" ] || continue
            grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f" |
                sed 's/^\([0-9]*\):.*include[[:space:]]*"\([^"]*\)".*/\1 \2/' |
                while read -r line inc; do
                    case $inc in
                    ../*) echo "$f:$line: includes $inc (outside its layer's folders)" ;;
                    */*) dep=${inc%%/*}
                         case " $(wf_allowed "$l") " in
                         *" $dep "*) ;;
                         *) echo "$f:$line: $l/ includes $inc ($l/ may use $(wf_allowed "$l"))" ;;
                         esac ;;
                    esac
                done
        done
    done
}
strays=$(ls src/workflow/*.[ch] 2> /dev/null)
bad=$(wf_include_violations src/workflow)
if [ -n "$strays" ]; then
    say FAIL "src/workflow: files outside the sub-layers' folders: $strays"
elif [ -n "$bad" ]; then
    say FAIL "src/workflow: a sub-layer includes a layer above it:"; echo "$bad"
else
    say ok "src/workflow: io < records, mrcal < image, interop < compat: every include goes down"
fi
mkdir -p "$tmp/wf"
cp -r src/workflow/. "$tmp/wf/"
printf '#include "interop/fmt.h"\n' >> "$tmp/wf/records/vnlog.c"
printf '#include "../core/dlt.h"\n' >> "$tmp/wf/io/util.c"
n=$(wf_include_violations "$tmp/wf" | wc -l)
[ "$n" -ge 2 ] || say FAIL "check_layout.sh: the sub-layer check misses a planted records -> interop include and a ../ include"
if [ -d "$build/obj/src/workflow/io" ]; then
    for l in $WF_LAYERS; do
        for o in "$build/obj/src/workflow/$l"/*.o; do
            nm --defined-only "$o" | awk -v l="$l" '$2 ~ /[TDBR]/ {print $3, l}'
        done
    done | sort -u > "$tmp/wf-defs"
    bad=$(for l in $WF_LAYERS; do
        for o in "$build/obj/src/workflow/$l"/*.o; do
            nm -u "$o" | awk '{print $2}' | sort -u | join - "$tmp/wf-defs" |
                while read -r sym dep; do
                    case " $(wf_allowed "$l") " in
                    *" $dep "*) ;;
                    *) echo "$o uses $sym of $dep/" ;;
                    esac
                done
        done
    done)
    if [ -n "$bad" ]; then
        say FAIL "src/workflow: an object calls a layer above its own:"; echo "$bad"
    else
        say ok "src/workflow: every call between objects goes down the sub-layers"
    fi
fi

# --- the firmware recipe, as written --------------------------------------
# The literal block of dltcal-firmware(7)'s "Your own firmware" (without
# its prompt) and that of dltcal(3)'s "Firmware", continuation lines joined.
awk '/^\.Ss Your own firmware/{s=1} s && /^\.Bd -literal/{on=1; next} on && /^\.Ed/{exit} on' \
    man/man7/dltcal-firmware.7 | sed 's/\\e/\\/g; s/^\$ //' |
    sed -e ':a' -e '/\\$/N; s/\\\n//; ta' > "$tmp/recipe.readme"
awk '/^\.Ss Firmware/{s=1} s && /^\.Bd -literal/{on=1; next} on && /^\.Ed/{exit} on' \
    man/man3/dltcal.3 | sed 's/\\e/\\/g' | sed -e ':a' -e '/\\$/N; s/\\\n//; ta' > "$tmp/recipe.man"
if [ "$(wc -l < "$tmp/recipe.readme")" -ne 1 ]; then
    say FAIL "dltcal-firmware(7): the firmware recipe is not one command in a literal block"
elif ! cmp -s "$tmp/recipe.readme" "$tmp/recipe.man"; then
    say FAIL "the firmware recipes differ: dltcal-firmware(7) / dltcal(3):"
    cat "$tmp/recipe.readme" "$tmp/recipe.man"
elif ! command -v arm-none-eabi-gcc > /dev/null 2>&1; then
    echo "SKIP the firmware recipe: arm-none-eabi-gcc is not installed (tools/deps.sh firmware)"
else
    recipe=$(cat "$tmp/recipe.readme")
    case $recipe in
        arm-none-eabi-gcc*-mcpu=cortex-m7*) ;;
        *) say FAIL "the firmware recipe is not an arm-none-eabi-gcc -mcpu=cortex-m7 command" ;;
    esac
    mkdir -p "$tmp/fw/src" "$tmp/fw/obj"
    cp -r include "$tmp/fw/"
    cp -r src/core "$tmp/fw/src/"
    if (cd "$tmp/fw" && sh -c "$recipe") > "$tmp/fw.log" 2>&1; then
        (cd "$tmp/fw" && ls ./*.o 2> /dev/null) | sed 's|^\./||; s|\.o$||' | sort > "$tmp/got"
        ls src/core/*.c | sed 's|.*/||; s|\.c$||' | grep -v -x freestanding | sort > "$tmp/want"
        if ! cmp -s "$tmp/got" "$tmp/want"; then
            say FAIL "the firmware recipe compiles other files than src/core/*.c but freestanding.c:"
            diff "$tmp/want" "$tmp/got"
        else
            # Linked as ordinary code and with -flto (the recipe's fat LTO
            # objects serve both).
            linked=0
            for lto in "" -flto; do
                # shellcheck disable=SC2086
                if arm-none-eabi-gcc -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb \
                        -std=c99 -Os -fno-math-errno $lto -Iinclude -nostartfiles \
                        -T tools/firmware/cortex-m.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
                        tools/firmware/app.c tools/firmware/start_cortexm.c "$tmp"/fw/*.o \
                        -o "$tmp/fw/app.elf" -lm -lc -lgcc > "$tmp/fw.log" 2>&1; then
                    linked=$((linked + 1))
                else
                    say FAIL "the objects of the firmware recipe do not link into tools/firmware/app.c (${lto:-without -flto}):"
                    cat "$tmp/fw.log"
                fi
            done
            [ "$linked" = 2 ] &&
                say ok "the firmware recipe of dltcal-firmware(7) and dltcal(3) builds the core for the Cortex-M7 ($(wc -l < "$tmp/got") files), linked with -flto and without"
        fi
    else
        say FAIL "the firmware recipe fails: $recipe"; cat "$tmp/fw.log"
    fi
fi

# --- a manual page per exported function -----------------------------------
# names_of PAGE: the .Nm of its NAME section.
names_of() {
    awk '/^\.Sh NAME/{n=1; next} /^\.Sh/{n=0} n && /^\.Nm /{print $2}' "$1"
}
# page_opens FUNCTION DIR: DIR/man3/FUNCTION.3 is a page naming FUNCTION, or
# a .so stub (comments and one .so line) to one.
page_opens() {
    p="$2/man3/$1.3"
    [ -f "$p" ] || { echo "no $p (tests/tree/check_layout.sh --stub PAGE $1, and $1 in PAGE's NAME and SYNOPSIS)"; return; }
    if grep -q '^\.so ' "$p"; then
        if grep -v -e '^\.\\"' -e '^\.so man3/[A-Za-z0-9_]*\.3$' "$p" | grep -q .; then
            echo "$p: a stub holds more than comments and one .so man3/PAGE.3"; return
        fi
        p="$2/$(sed -n 's/^\.so //p' "$p")"
        [ -f "$p" ] || { echo "$2/man3/$1.3: .so to a missing page"; return; }
    fi
    names_of "$p" | grep -q -x "$1" || echo "$p does not name $1 in its NAME section"
}
# exported HEADER...: the functions declared DLTCAL_API (comments removed,
# declarations joined across lines).
exported() {
    for h in "$@"; do ${CC:-cc} -fpreprocessed -dD -E -P -x c "$h"; done 2> /dev/null |
        tr '\n' ' ' | tr ';' '\n' | grep 'DLTCAL_API ' |
        sed 's/.*DLTCAL_API //; s/(.*//; s/.*[ *]//' | grep '^dltcal_' | sort -u
}
exported include/dltcal.h include/dltcal_workflow.h > "$tmp/api"
missing=$(while read -r fn; do page_opens "$fn" man; done < "$tmp/api")
if [ "$(wc -l < "$tmp/api")" -lt 40 ]; then
    say FAIL "check_layout.sh found only $(wc -l < "$tmp/api") exported functions in the headers"
elif [ -n "$missing" ]; then
    say FAIL "exported functions without their own manual page:"; echo "$missing"
else
    say ok "every exported function opens a manual page by its name ($(wc -l < "$tmp/api") functions)"
fi
cp -r man "$tmp/man"
rm -f "$tmp/man/man3/dltcal_decompose.3"
printf '.so man3/dltcal.3\n' > "$tmp/man/man3/dltcal_version.3"
n=$(while read -r fn; do page_opens "$fn" "$tmp/man"; done < "$tmp/api" | wc -l)
[ "$n" -ge 2 ] || say FAIL "check_layout.sh: the manual page check misses a removed page and a wrong stub"
# Each SYNOPSIS says what the header declares, and names every function.
header_sigs include/dltcal.h include/dltcal_workflow.h > "$tmp/header.sig"
man_sigs man/man3/*.3 > "$tmp/man.sig"
wrong=$(comm -13 "$tmp/header.sig" "$tmp/man.sig")
unlisted=$(sed 's/(.*//' "$tmp/man.sig" | sort -u | comm -13 - "$tmp/api")
if [ -n "$wrong" ] || [ -n "$unlisted" ]; then
    say FAIL "SYNOPSIS lines that differ from the headers, or functions in no SYNOPSIS:"
    echo "$wrong"; echo "$unlisted"
else
    say ok "every SYNOPSIS agrees with the headers, and lists every function"
fi
man_sigs man/man3/dltcal_project_camframe.3 | sed 's/dltcal_lensmodel model/int model/' |
    comm -13 "$tmp/header.sig" - | grep -q . ||
    say FAIL "check_layout.sh: the SYNOPSIS check misses a wrong parameter type"

# The stubs' targets lint clean; the stubs themselves only need .so to work
# (mandoc calls .so "fragile" at its warning level).
for p in man/man3/*.3; do
    grep -q '^\.so ' "$p" || continue
    (cd man && mandoc -Tlint -W error "man3/$(basename "$p")") ||
        say FAIL "$p: mandoc cannot follow its .so"
done

# --- every folder in DEVELOPERS.md's layout table -------------------------
# One table, in DEVELOPERS.md (README.md links to it): every folder of the
# tree down to three levels (src/workflow/io, tests/workflow/io), but the
# data and corpus folders, which their parents' rows describe.
git ls-files 2> /dev/null | grep '/' | grep -v '^\.' |
    awk -F/ '{ d = $1; print d; for (i = 2; i < NF && i <= 3; i++) { d = d "/" $i; print d } }' |
    grep -v -e '^include/' -e '^tests/data/' -e '^tests/fuzz/corpus' -e '^man/man' -e '^debian/' -e '^cmake/' \
        -e '^tools/[a-z]*/' -e '^python/dltcal' | sort -u > "$tmp/dirs"
[ -s "$tmp/dirs" ] || find include man src tests tools -maxdepth 1 -type d | sort > "$tmp/dirs"
awk '/^## Layout/{s=1; next} s && /^## /{exit} s' DEVELOPERS.md > "$tmp/layout"
unnamed=$(while read -r d; do
    grep -q "\`$d/" "$tmp/layout" || printf ' %s/' "$d"
done < "$tmp/dirs")
if [ -n "$unnamed" ]; then
    say FAIL "folders that DEVELOPERS.md's layout table does not name:$unnamed"
else
    say ok "DEVELOPERS.md's layout table names every folder ($(tr '\n' ' ' < "$tmp/dirs"| sed 's/ $//'))"
fi

# --- the stored data sets, and skips ----------------------------------------
# Each folder of tests/data with a SHA256SUMS (another project's data set)
# has its bytes and a licence file; and no test reports a skip but as a SKIP
# line (tu_need or tu_skip in C, "SKIP ..." in scripts), never as a pass.
bad=
for sums in tests/data/*/SHA256SUMS; do
    d=${sums%/SHA256SUMS}
    (cd "$d" && sha256sum --quiet -c SHA256SUMS > /dev/null 2>&1) || bad="$bad $d (SHA256SUMS)"
    ls "$d"/LICENSE* > /dev/null 2>&1 || bad="$bad $d (no LICENSE file)"
done
if [ -n "$bad" ]; then
    say FAIL "tests/data:$bad"
else
    say ok "tests/data: $(ls tests/data/*/SHA256SUMS | wc -l) data sets of other projects, each with its licence, match their SHA256SUMS"
fi
# skips_as_passes FILE...: lines that print a skip otherwise.
skips_as_passes() {
    { grep -n -E 'printf *\(" *SKIP' "$@"; grep -n -i -E '(echo|print)[ (]*"ok[^"]*skip' "$@"; } \
        2> /dev/null | grep -v -e '^tests/lib/testutil\.c:' -e '^tests/tree/check_layout\.sh:'
}
bad=$(skips_as_passes $(git ls-files 'tests/*.c' 'tests/*.sh' 'tests/*.py' 2> /dev/null | grep -v '^tests/fuzz/corpus/'))
printf '    printf("  SKIPPED: no data\\n");\n' > "$tmp/planted.c"
printf 'echo "ok   cli: (skipped: no data)"\n' > "$tmp/planted.sh"
[ "$(skips_as_passes "$tmp/planted.c" "$tmp/planted.sh" | wc -l)" = 2 ] ||
    say FAIL "check_layout.sh: the skip check misses a planted printf and echo"
if [ -n "$bad" ]; then
    say FAIL "a skip reported as a pass (use tu_need or tu_skip, or a SKIP line):"
    printf '%s\n' "$bad"
else
    say ok "every skip of the tests is a SKIP line"
fi

# --- scripts that say how to run them are executable -------------------------
# (tools/bench/*.py were written as commands in the README and were not.)
bad=$(git ls-files -s 2> /dev/null | while read -r mode _ _ path; do
    [ -f "$path" ] && [ "$mode" != 100755 ] && head -c 2 "$path" | grep -q '^#!' && printf ' %s' "$path"
done)
if [ -n "$bad" ]; then
    say FAIL "scripts with a #! line that are not executable:$bad"
else
    say ok "every script with a #! line is executable"
fi

# --- stale text --------------------------------------------------------------
stale=$( (grep -n -i -e "seed's" -e 'DESIGN\.md' include/*.h man/man*/* README.md
          grep -n -i -e "seed's" -e 'DESIGN\.md' tools/dltcal/*.c | grep '"'
          grep -n -i -E '(each|every|per) parser' README.md DEVELOPERS.md Makefile \
              tests/fuzz/README.md man/man*/*) 2> /dev/null)
if [ -n "$stale" ]; then
    say FAIL "stale text (the seed's closed form, DESIGN.md, fuzzing 'each parser'):"; echo "$stale"
else
    say ok "no \"the seed's\" closed form, no DESIGN.md, no 'each parser' fuzzed (8 of 15 are) in the documents"
fi
exit $failed
