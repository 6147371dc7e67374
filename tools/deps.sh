#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# deps.sh: the one step that installs the Debian packages dltcal's build,
# tests, demo and benchmark need. As root it installs what is missing with
# apt-get; as another user it prints the exact command and fails.
#   tools/deps.sh [firmware|bench|deb]          check, install if root
#   tools/deps.sh --list [firmware|bench|deb]   print the package list
# "firmware" adds the cross compilers and the emulators that make firmware
# needs; "bench" adds those and OpenCV's Python module, which make bench
# runs beside dltcal and mrcal; "deb" adds what dpkg-buildpackage and lintian
# need to build and check the Debian packages (debian/).
set -eu

PACKAGES="make gcc pkg-config liblapack-dev check libmrcal-dev mrcal \
python3-mrcal python3-numpy mandoc clang libclang-rt-14-dev libapriltag-dev \
apriltag vnlog locales gnuplot-nox python3-dev python3-pytest python3-numpysane \
python3-gnuplotlib libyaml-dev python3-yaml python3-opencv cmake g++ \
abigail-tools"
FIRMWARE="gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-riscv64-unknown-elf \
qemu-system-arm qemu-system-misc"

list=false
[ "${1:-}" = "--list" ] && { list=true; shift; }
BENCH="python3-opencv"
DEB="debhelper dh-python dpkg-dev lintian"
[ "${1:-}" = "firmware" ] && PACKAGES="$PACKAGES $FIRMWARE"
[ "${1:-}" = "bench" ] && PACKAGES="$PACKAGES $FIRMWARE $BENCH"
[ "${1:-}" = "deb" ] && PACKAGES="$PACKAGES $DEB"
if $list; then
    echo $PACKAGES
    exit 0
fi

missing=""
for p in $PACKAGES; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    case "$status" in
        *"install ok installed"*) ;;
        *) missing="$missing $p" ;;
    esac
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
    echo "deps: installing:$missing" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q >&2
    # shellcheck disable=SC2086
    apt-get install -y -q --no-install-recommends $missing >&2
else
    echo "deps: missing Debian packages. As root, run:" >&2
    echo "  apt-get install -y$missing" >&2
    exit 1
fi
