#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_exports.sh BUILD: each shared library exports the API (dltcal_*)
# and nothing else, under the right SONAME; each static library defines no
# global symbol outside dltcal_* and dltcal__* (the internal helpers, GCC's
# ifunc resolvers of the SIMD clones, and mrcal-image.h's crop helpers,
# renamed in src/workflow/detect.c).
set -eu
build="${1:-build}"
fail() { echo "FAIL $*"; exit 1; }

# The dynamic symbols of a shared library: the API, and the version nodes
# (DLTCAL_0; DLTCAL_0.3, of the functions whose arguments 0.3.0 put in order).
check_shared() {
    so="$build/$1.so"
    [ -f "$so" ] || fail "$so: not built"
    bad=$(nm -D --defined-only "$so" | awk '{print $3}' | sed 's/@.*//' |
          grep -v -e '^dltcal_[a-z]' -e '^DLTCAL_0$' -e '^DLTCAL_0\.3$' || true)
    [ -z "$bad" ] || fail "$so exports more than the API: $(echo $bad)"
    readelf -d "$so" | grep -q "SONAME.*\[$1\.so\.[0-9]*\]" ||
        fail "$so: no SONAME $1.so.MAJOR"
    echo "ok   $so exports only dltcal_* ($(nm -D --defined-only "$so" | grep -c ' T ')" \
         "functions)"
}

# The global symbols an archive defines (any kind: T, D, B, R, W, i, ...).
globals() { nm -g --defined-only "$1" | awk 'NF == 3 {print $3}'; }

check_static() {
    a="$build/$1.a"
    [ -f "$a" ] || fail "$a: not built"
    bad=$(globals "$a" | grep -v -e '^dltcal_' || true)
    [ -z "$bad" ] || fail "$a defines globals outside dltcal_* and dltcal__*: $(echo $bad)"
    echo "ok   $a defines only dltcal_* and dltcal__* globals" \
         "($(globals "$a" | grep -c '^dltcal__') internal)"
}

check_shared libdltcal
check_shared libdltcal_workflow
check_static libdltcal
check_static libdltcal_workflow

# mrcal-image.h defines its crop helpers in every file that includes it:
# they must be there under the internal prefix, and nowhere under mrcal's.
for lib in "$build/libdltcal_workflow.a" "$build/libdltcal_workflow.so"; do
    leaked=$(nm -g --defined-only "$lib" 2>/dev/null | awk '{print $NF}' |
             grep '^mrcal_image_.*_crop$' || true)
    [ -z "$leaked" ] || fail "$lib defines mrcal-image.h's crop helpers: $(echo $leaked)"
done
globals "$build/libdltcal_workflow.a" | grep -q '^dltcal__mrcal_image_uint8_crop$' ||
    fail "$build/libdltcal_workflow.a: the crop helpers are not renamed dltcal__mrcal_image_*_crop" \
         "(has src/workflow/detect.c's renaming gone, or does mrcal-image.h no longer define them?)"
echo "ok   mrcal-image.h's crop helpers are internal (dltcal__mrcal_image_*_crop)"

# The Debian symbols files list exactly what the shared libraries export,
# each function with its version node (a new function must be added there,
# with the release it came in; a function of 0.2.0 whose arguments 0.3.0
# put in order is there twice, @DLTCAL_0 and @DLTCAL_0.3).
src=$(dirname "$0")/../..
for pair in libdltcal:libdltcal0 libdltcal_workflow:libdltcal-workflow0; do
    lib=${pair%%:*} pkg=${pair#*:}
    exported=$(nm -D --defined-only "$build/$lib.so" | awk '$2 == "T" {print $3}' |
               sed 's/@@/@/' | sort)
    listed=$(sed -n 's/^ \(dltcal_[a-z0-9_]*@DLTCAL_0[.0-9]*\) .*/\1/p' \
             "$src/debian/$pkg.symbols" | sort)
    if [ "$exported" = "$listed" ]; then
        echo "ok   debian/$pkg.symbols lists the $(echo "$exported" | wc -l) functions of $lib.so"
    else
        fail "debian/$pkg.symbols and $lib.so differ: $(echo "$exported" "$listed" |
              tr ' ' '\n' | sort | uniq -u | tr '\n' ' ')"
    fi
done
