#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# deps.sh: the one list of the Debian 12 packages that each goal of the
# Makefile needs, and the one step that installs them.
#   tools/deps.sh GOAL...            install what GOAL... needs and is missing
#   tools/deps.sh --list GOAL...     print the packages of GOAL...
#   tools/deps.sh --measure GOAL...  what they would add to a clean Debian 12
#                                    (its required packages and apt): number
#                                    of packages, download and installed MB
# Goals (none: check):
#   demo      make demo: a C compiler, LAPACK, mrcal's and AprilTag's
#             libraries, libyaml, gnuplot (the residual plot)
#   build     make: the libraries and the commands (and the Python module
#             when python3-dev and numpy are there: `check` brings them)
#   check     make check: the build, Check, Python with numpy, mrcal, OpenCV
#             and pytest, mandoc and groff, clang's libFuzzer, the apriltag
#             and vnlog commands, locales, gnuplot, CMake and g++, and
#             abigail-tools (the ABI check)
#   firmware  make firmware: the cross compilers, newlib and QEMU
#   bench     make bench: the build, python3-mrcal, OpenCV and SciPy (the
#             peers it times), the Python module, and the firmware's
#   deb       dpkg-buildpackage and lintian: check's and debhelper's
#   coverage  make coverage: check's and gcovr
# As root it shows what apt-get would install or upgrade and, when its input
# is a terminal, asks first (DLTCAL_DEPS_YES=1: does not ask); as another
# user it prints the apt-get line to run as root and fails. The Makefile
# runs it before demo, check, firmware and bench; DLTCAL_NO_DEPS=1 (in make's
# command line or the environment) keeps it from running at all.
set -eu

BUILD="make gcc libc6-dev pkg-config liblapack-dev libmrcal-dev libapriltag-dev libyaml-dev"
DEMO="$BUILD gnuplot-nox"
CHECK="$BUILD check python3 python3-dev python3-numpy python3-mrcal mrcal \
python3-numpysane python3-gnuplotlib python3-pytest python3-yaml python3-opencv \
mandoc groff-base man-db clang libclang-rt-14-dev apriltag vnlog locales gnuplot-nox cmake g++ \
abigail-tools"
FIRMWARE="make python3 gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-riscv64-unknown-elf \
qemu-system-arm qemu-system-misc"
BENCH="$BUILD python3 python3-dev python3-numpy python3-mrcal mrcal python3-opencv python3-scipy $FIRMWARE"
COVERAGE="$CHECK gcovr"
DEB="$CHECK debhelper dh-python dpkg-dev lintian"

mode=install
case ${1:-} in
--list) mode=list; shift ;;
--measure) mode=measure; shift ;;
esac
[ $# -eq 0 ] && set -- check
packages=
for goal in "$@"; do
    case $goal in
    demo) packages="$packages $DEMO" ;;
    build) packages="$packages $BUILD" ;;
    check) packages="$packages $CHECK" ;;
    firmware) packages="$packages $FIRMWARE" ;;
    bench) packages="$packages $BENCH" ;;
    deb) packages="$packages $DEB" ;;
    coverage) packages="$packages $COVERAGE" ;;
    *) echo "deps.sh: unknown goal '$goal' (demo, build, check, firmware, bench, deb, coverage)" >&2
       exit 2 ;;
    esac
done
# shellcheck disable=SC2086
packages=$(printf '%s\n' $packages | sort -u | tr '\n' ' ' | sed 's/ $//')

if [ $mode = list ]; then
    echo "$packages"
    exit 0
fi

if [ $mode = measure ]; then
    # apt-get's simulation against an empty package database: the closure
    # of Debian's required packages and apt (a clean Debian 12), then of
    # those and the goal's; the difference is what the goal installs.
    st=$(mktemp)
    trap 'rm -f "$st" "$st".*' EXIT
    sim() {
        # shellcheck disable=SC2068
        apt-get -s -q -o Dir::State::status="$st" -o Debug::NoLocking=1 \
            install --no-install-recommends $@ 2> /dev/null | awk '/^Inst /{print $2}' | sort -u
    }
    base=$(apt-cache dumpavail | awk '/^Package:/ {p = $2}
        /^Priority: required/ || /^Essential: yes/ {print p}' | sort -u | tr '\n' ' ')
    # shellcheck disable=SC2086
    sim $base apt > "$st.base"
    # shellcheck disable=SC2086
    sim $base apt $packages > "$st.all"
    [ -s "$st.all" ] || { echo "deps.sh: apt-get cannot resolve: $packages" >&2; exit 1; }
    comm -13 "$st.base" "$st.all" > "$st.new"
    apt-cache dumpavail | awk -v list="$st.new" -v goals="$*" '
        BEGIN { while ((getline l < list) > 0) want[l] = 1 }
        /^Package:/ { p = $2; on = (p in want) && !(p in done) }
        on && /^Size:/ { s += $2 }
        on && /^Installed-Size:/ { i += $2; done[p] = 1; n++ }
        END { printf "deps.sh %s: %d packages on a clean Debian 12, %.0f MB to download, " \
                     "%.0f MB installed\n", goals, n, s / 1e6, i / 1e3 }'
    exit 0
fi

missing=
for p in $packages; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    case "$status" in
        *"install ok installed"*) ;;
        *) missing="$missing $p" ;;
    esac
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
    echo "deps.sh $*: missing Debian packages. As root, run:" >&2
    echo "  apt-get install --no-install-recommends$missing" >&2
    echo "(or DLTCAL_NO_DEPS=1 to go on without them)" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >&2
# What apt-get would do, before it does it: new packages, and upgrades of
# installed ones that the new ones need.
# shellcheck disable=SC2086
plan=$(apt-get -s -q install --no-install-recommends $missing)
new=$(echo "$plan" | awk '/^Inst / && $3 !~ /^\[/ {print $2}' | tr '\n' ' ')
up=$(echo "$plan" | awk '/^Inst / && $3 ~ /^\[/ {print $2}' | tr '\n' ' ')
echo "deps.sh $*: installs $(echo "$new" | wc -w) packages: $new" >&2
[ -n "$up" ] && echo "deps.sh $*: and upgrades $(echo "$up" | wc -w): $up" >&2
if [ -t 0 ] && [ "${DLTCAL_DEPS_YES:-}" != 1 ]; then
    printf 'Go on? [y/N] ' >&2
    read -r answer
    case $answer in y | Y | yes) ;; *) echo "deps.sh: nothing installed" >&2; exit 1 ;; esac
fi
# shellcheck disable=SC2086
apt-get install -y -q --no-install-recommends $missing >&2
