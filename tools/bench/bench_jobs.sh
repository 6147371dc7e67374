#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# bench_jobs.sh DLTCAL DIR [IMAGES [FRAMES]]: --jobs 1 against --jobs 2 as
# whole processes: dltcal calibrate on IMAGES generated images (4000 by
# default, 64 points each, each its own camera, LENSMODEL_OPENCV4), with
# and without --outdir, and dltcal triangulate on FRAMES frames (20000) of
# 10 points seen by 2 cameras. Best of 3 each, the two alternating (wall
# time, and the CPU time user + sys); DIR holds the inputs and is removed
# at the end. It measures, asserts nothing.
set -u
dltcal=$1 dir=$2 images=${3:-4000} frames=${4:-20000}
mkdir -p "$dir" || exit 1
trap 'rm -rf "$dir"' EXIT
awk -v N="$images" 'BEGIN { srand(3); print "# image X Y Z u v"
    for (c = 0; c < N; c++) {
        f = 900 + 200 * rand(); cx = 600 + 80 * rand(); cy = 460 + 40 * rand(); dz = 5 + rand()
        for (i = 0; i < 64; i++) {
            x = i % 4; y = int(i / 4) % 4; z = int(i / 16); r = (x - 1.5)^2 + (y - 1.5)^2
            printf "img%05d.png %d %d %d %.6f %.6f\n", c, x, y, z,
                   f * (x - 1.5) / (z + dz) * (1 - 0.01 * r) + cx + 0.3 * (rand() - 0.5),
                   f * (y - 1.5) / (z + dz) * (1 - 0.01 * r) + cy + 0.3 * (rand() - 0.5) } } }' \
    > "$dir/points.vnl"
awk 'BEGIN { f = 1000; c = 640; d = 480; z = 5
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", f / z, f / z, 0, 0, c / z, c / z, c, (-f + 5 * c) / z
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", 0, 0, f / z, f / z, d / z, d / z, d, d
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", 0, 0, 0, 0, 1 / z, 1 / z }' > "$dir/rig.csv"
awk -v F="$frames" 'BEGIN { srand(5); print "# frame point camera u v"
    for (fr = 1; fr <= F; fr++) for (p = 1; p <= 10; p++) {
        X = rand() - 0.5; Y = rand() - 0.5; Z = rand()
        for (k = 1; k <= 2; k++)
            printf "%d %d %d %.6f %.6f\n", fr, p, k,
                   1000 * (X - (k - 1)) / (Z + 5) + 640 + 0.2 * (rand() - 0.5),
                   1000 * Y / (Z + 5) + 480 + 0.2 * (rand() - 0.5) } }' > "$dir/tracks.vnl"

now() { date +%s.%N; }
# cpu: the user + sys seconds of the shell's children so far, into $cpu
# (times in this shell: in $(...) it would be a subshell's).
cpu() {
    times > "$dir/times"
    cpu=$(awk 'NR == 2 { gsub(/[ms]/, " "); print $1 * 60 + $2 + $3 * 60 + $4 }' "$dir/times")
}
min() { awk -v t="$1" -v b="$2" 'BEGIN { print t < b ? t : b }'; }
# best NAME COMMAND...: the best of 3 wall times of COMMAND --jobs 1 and
# --jobs 2, alternating, and the least CPU time (user + sys) of each;
# prints a line and leaves the ratio of the wall times in $ratio.
best() {
    name=$1
    shift
    b1=999999 b2=999999 c1=999999 c2=999999
    for rep in 1 2 3; do
        for j in 1 2; do
            rm -rf "$dir/models"
            cpu
            t0=$(now) u0=$cpu
            "$@" --jobs $j > "$dir/out$j" 2> /dev/null
            t=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { print b - a }')
            cpu
            u=$(awk -v a="$u0" -v b="$cpu" 'BEGIN { print b - a }')
            if [ $j = 1 ]; then b1=$(min "$t" "$b1") c1=$(min "$u" "$c1")
            else b2=$(min "$t" "$b2") c2=$(min "$u" "$c2"); fi
        done
        cmp -s "$dir/out1" "$dir/out2" || echo "bench_jobs: $name: --jobs 2 printed other bytes"
    done
    ratio=$(awk -v a="$b1" -v b="$b2" 'BEGIN { printf "%.2f", a / b }')
    printf '%s: --jobs 1 %.3f s, --jobs 2 %.3f s: %.2f times faster (CPU %.2f s and %.2f s; load %s)\n' \
        "$name" "$b1" "$b2" "$ratio" "$c1" "$c2" "$(cut -d' ' -f1-3 /proc/loadavg)"
}
target() { # WHAT: met when ratio >= 1.5
    if awk -v r="$ratio" 'BEGIN { exit !(r >= 1.5) }'; then m=met; else m="NOT met"; fi
    echo "target: $1 with --jobs 2 at least 1.5 times faster than --jobs 1: $m"
}
echo "on $(getconf _NPROCESSORS_ONLN) online processors, load $(cut -d' ' -f1-3 /proc/loadavg)"
best "calibrate, $images images (OPENCV4)" \
    "$dltcal" calibrate --points "$dir/points.vnl" --imagersize 1280 960 \
    --lensmodel LENSMODEL_OPENCV4
target "calibrate"
best "calibrate --outdir, $images images (OPENCV4)" \
    "$dltcal" calibrate --points "$dir/points.vnl" --imagersize 1280 960 \
    --lensmodel LENSMODEL_OPENCV4 --outdir "$dir/models"
target "calibrate --outdir"
best "triangulate, $frames frames of 10 points, 2 cameras" \
    "$dltcal" triangulate --dlt "$dir/rig.csv" "$dir/tracks.vnl"
target "triangulate"
