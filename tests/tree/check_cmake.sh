#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_cmake.sh BUILD: `make install` into a scratch DESTDIR (PREFIX=/usr,
# a multiarch LIBDIR), then the C++ program in cmake/example is configured
# with find_package(dltcal MAJOR.MINOR REQUIRED COMPONENTS workflow) against the
# staged tree, built with the shared and with the static libraries, and
# run. The version policy is the SONAME's (cmake/dltcalConfigVersion.cmake.in):
# a request for MAJOR.y is met by any later release of the same major, not
# below the ABI's first release (0.2). Checked on the installed file (the
# cases below) and on a copy that says 0.5.3 (0.2, 0.5 accepted; 0.1, 0.6,
# 1.0 refused); the baseline and the
# SONAME agree with debian/*.symbols; and a tree without the workflow
# library fails the workflow component by name.
set -u
build=${1:-build}
src=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
ver=$(sed -n 's/^#define DLTCAL_VERSION_STRING "\(.*\)"/\1/p' "$src/include/dltcal.h")
maj=${ver%%.*} pat=${ver##*.}
min=${ver#*.}; min=${min%.*}
ok() { echo "ok   cmake: $*"; }
bad() { echo "FAIL cmake: $*"; failed=1; }

for tool in cmake c++; do
    command -v "$tool" > /dev/null 2>&1 && continue
    if [ "${DLTCAL_REQUIRE_DATA:-}" = 1 ]; then
        echo "FAIL cmake: $tool not found, and DLTCAL_REQUIRE_DATA=1"; exit 1
    fi
    echo "SKIP cmake: $tool not found (tools/deps.sh installs it)"; exit 0
done

# The install runs outside make check's own make: its flags (the jobserver,
# check's variables) are not this make's.
arch=$(cc -print-multiarch 2>/dev/null)
libdir=/usr/lib/${arch:-multiarch}
stage=$tmp/stage
if env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make --no-print-directory -s install \
        BUILD="$build" PREFIX=/usr LIBDIR="$libdir" DESTDIR="$stage" \
        > "$tmp/install.log" 2>&1; then
    ok "make install DESTDIR=... PREFIX=/usr LIBDIR=$libdir"
else
    cat "$tmp/install.log"; bad "make install failed"; exit 1
fi
for f in dltcalConfig.cmake dltcalConfigVersion.cmake; do
    [ -f "$stage$libdir/cmake/dltcal/$f" ] && ok "installed $libdir/cmake/dltcal/$f" ||
        bad "$libdir/cmake/dltcal/$f not installed"
done

# configure NAME ARGS...: configure cmake/example against the stage.
# Under make check SANITIZE=1 the libraries are instrumented, so the
# example links the sanitizer runtimes (DLTCAL_SAN_FLAGS, from make).
configure() {
    name=$1; shift
    cmake -S "$src/cmake/example" -B "$tmp/$name" -DCMAKE_PREFIX_PATH="$stage/usr" \
          -DCMAKE_BUILD_TYPE=Release -DDLTCAL_WANT="$maj.$min" \
          -DCMAKE_EXE_LINKER_FLAGS="${DLTCAL_SAN_FLAGS:-}" "$@" > "$tmp/$name.log" 2>&1
}

# build_and_run NAME ENV ARGS...: configure, build, run; the output checked.
build_and_run() {
    name=$1 env=$2; shift 2
    if ! configure "$name" "$@" || ! cmake --build "$tmp/$name" >> "$tmp/$name.log" 2>&1; then
        cat "$tmp/$name.log"; bad "$name: the example did not configure or build"; return
    fi
    ok "$name: find_package(dltcal $maj.$min REQUIRED COMPONENTS workflow) and the build"
    env $env "$tmp/$name/dltcal_example" > "$tmp/$name.out" 2>&1
    status=$?
    if [ $status -eq 0 ] && grep -q '^example: ok$' "$tmp/$name.out" &&
       grep -qF "dltcal $ver (header $ver)" "$tmp/$name.out" &&
       grep -q '^fx 800\.000000 fy 780\.000000 cx 320\.000000 cy 240\.000000$' "$tmp/$name.out"; then
        ok "$name: the program ran: $(tr '\n' ' ' < "$tmp/$name.out")"
    else
        cat "$tmp/$name.out"; bad "$name: the program failed (status $status)"
    fi
}

build_and_run shared "LD_LIBRARY_PATH=$stage$libdir"
needed=$(readelf -d "$tmp/shared/dltcal_example" 2>/dev/null | grep NEEDED)
echo "$needed" | grep -q 'libdltcal\.so\.0' && echo "$needed" | grep -q 'libdltcal_workflow\.so\.0' &&
    ok "shared: links libdltcal.so.0 and libdltcal_workflow.so.0" ||
    bad "shared: the program does not need the shared libraries: $needed"

build_and_run static "" -DDLTCAL_STATIC=ON
needed=$(readelf -d "$tmp/static/dltcal_example" 2>/dev/null | grep NEEDED)
echo "$needed" | grep -q 'libdltcal' &&
    bad "static: the program needs a shared dltcal: $needed" ||
    ok "static: the libraries are linked in, their dependencies come from the package file"

# The version policy. A refusal counts only when it is the version's (not
# a broken configure).
# expect_version DIR WANT EXPECT: find_package(dltcal WANT) in a project
# that only finds the package at DIR, accepted or refused as EXPECT says.
expect_version() {
    d=$tmp/v$(echo "$1$2" | tr -c 'A-Za-z0-9.\n' _)
    mkdir -p "$d/src"
    printf 'cmake_minimum_required(VERSION 3.19)\nproject(v NONE)\nfind_package(dltcal %s REQUIRED)\n' \
        "$2" > "$d/src/CMakeLists.txt"
    if cmake -S "$d/src" -B "$d/b" -Ddltcal_DIR="$1" > "$d.log" 2>&1; then
        got=accepted
    elif grep -q 'requested version' "$d.log"; then
        got=refused
    else
        got="broken (not a version refusal)"
    fi
    if [ "$got" = "$3" ]; then
        ok "find_package(dltcal $2) $got by $(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")/\1/p' "$1/dltcalConfigVersion.cmake")"
    else
        cat "$d.log"; bad "find_package(dltcal $2) $got, expected $3"
    fi
}
cfg=$stage$libdir/cmake/dltcal
since=$(sed -n 's/^set(_dltcal_abi_since \(.*\))$/\1/p' "$cfg/dltcalConfigVersion.cmake")
# The installed version (for 0.3.0: 0.2, 0.2.0, 0.3, 0.3.0 and the ranges
# 0.2...<0.5, 0.1...0.3 accepted; 0.3.1, 0.1, 0.1.9, 0, 0.4, 1.0 and the
# ranges 0.4...0.5, 1...2 refused).
next=$maj.$((min + 1))
for want in "$since" "$since.0" "$maj.$min" "$ver" "$since...<$maj.$((min + 2))" "0.1...$maj.$min"; do
    expect_version "$cfg" "$want" accepted
done
for want in "$maj.$min.$((pat + 1))" 0.1 0.1.9 0 "$next" 1.0 "$next...$maj.$((min + 2))" 1...2; do
    expect_version "$cfg" "$want" refused
done
# A later release of the same ABI, 0.5.3, as a copy of the installed file.
later=$tmp/later
mkdir -p "$later"
: > "$later/dltcalConfig.cmake"
sed 's/^set(PACKAGE_VERSION "[^"]*")$/set(PACKAGE_VERSION "0.5.3")/' \
    "$cfg/dltcalConfigVersion.cmake" > "$later/dltcalConfigVersion.cmake"
for want in 0.2 0.2.7 0.5 0.5.3 0.4...0.6; do expect_version "$later" "$want" accepted; done
for want in 0.1 0.5.4 0.6 1.0; do expect_version "$later" "$want" refused; done
expect_version "$cfg" "$maj.$((min + 1))" refused
grep -qF "dltcalConfig.cmake, version: $ver" "$tmp/v$(echo "$cfg$maj.$((min + 1))" | tr -c 'A-Za-z0-9.\n' _).log" &&
    ok "the refusal names the version found" || bad "$maj.$((min + 1)): no version in the refusal"
# One policy: the SONAME is the major version, the symbols files' baseline
# is the version file's first release of that ABI.
for f in libdltcal0 libdltcal-workflow0; do
    sym=$src/debian/$f.symbols
    first=$(sed -n 's/^ [^ *#][^ ]* \([0-9.]*\)$/\1/p' "$sym" | sort -V | head -1)
    soname=$(sed -n 's/^\(lib[a-z_]*\.so\.[0-9]*\) .*/\1/p' "$sym")
    [ "${first%.*}" = "$since" ] && [ "${soname##*.so.}" = "$maj" ] && [ "${f%[0-9]}$maj" = "$f" ] &&
        ok "$f: $soname, the major version; its first symbols $first, the ABI's first release $since" ||
        bad "$f: SONAME ${soname:-?}, first symbols ${first:-?}, but major $maj and ABI since ${since:-?}"
done
readelf -d "$stage$libdir/libdltcal.so.$ver" 2>/dev/null | grep -q "SONAME.*\[libdltcal\.so\.$maj\]" &&
    ok "libdltcal.so.$ver has the SONAME libdltcal.so.$maj" || bad "libdltcal's SONAME is not libdltcal.so.$maj"

# Without the workflow library, its component is missing by name.
rm -f "$stage$libdir"/libdltcal_workflow.*
if configure noworkflow; then
    bad "noworkflow: COMPONENTS workflow accepted without libdltcal_workflow"
elif grep -q 'component workflow not found' "$tmp/noworkflow.log"; then
    ok "noworkflow: COMPONENTS workflow refused by name"
else
    cat "$tmp/noworkflow.log"; bad "noworkflow: refused, but not by the component's name"
fi
# The Debian packages carry the version of debian/changelog: it must be the
# header's, which the CMake and pkg-config files carry.
deb=$(sed -n '1s/^dltcal (\([^)-]*\).*/\1/p' "$src/debian/changelog" 2>/dev/null)
[ -n "$ver" ] && [ "$deb" = "$ver" ] && ok "debian/changelog's version is the header's ($deb)" ||
    bad "debian/changelog says ${deb:-nothing}, the header ${ver:-nothing}"
exit $failed
