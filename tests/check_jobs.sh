#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_jobs.sh BUILD: --jobs N changes nothing but the speed: dltcal
# calibrate (each image its own camera, failing images among them) and
# dltcal triangulate print the same bytes, write the same files and exit
# the same for N = 1, 2, 3 and more jobs than items; a bad N is named. And
# calibrate's models are written together or not at all: a model that
# cannot be written (halfway through the images) leaves no new model, no
# temporary file, and an older model as it was.
set -u
dltcal=$(cd "$(dirname "${1:-build}/dltcal")" && pwd)/dltcal
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
failed=0
ok() { echo "ok   jobs: $1"; }
fail() { echo "FAIL jobs: $1"; failed=1; }

# 30 images of a 4x4x4 grid, each its own camera (seeded noise); img07 has
# 5 points (too few), img19 a flat grid (coplanar), img23 a moved point.
awk 'BEGIN { srand(11); print "# image X Y Z u v"
    for (c = 0; c < 30; c++) {
        f = 900 + 200 * rand(); cx = 600 + 80 * rand(); cy = 460 + 40 * rand(); dz = 5 + rand()
        for (i = 0; i < 64; i++) {
            if (c == 7 && i >= 5) break
            x = c == 19 ? i % 8 : i % 4; y = c == 19 ? int(i / 8) : int(i / 4) % 4
            z = c == 19 ? 0 : int(i / 16)
            u = f * (x - 1.5) / (z + dz) + cx + 0.3 * (rand() - 0.5) + (c == 23 && i == 9) * 12
            printf "img%02d.pgm %d %d %d %.6f %.6f\n", c, x, y, z, u,
                   f * (y - 1.5) / (z + dz) + cy + 0.3 * (rand() - 0.5) } } }' > pts.vnl

calib() { # JOBS DIR EXTRA...
    j=$1 d=$2
    shift 2
    mkdir -p "$d"
    "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 --jobs "$j" \
        --outliers "$d/outliers.vnl" --residuals "$d/res.vnl" --loo "$@" \
        > "$d/stdout" 2> "$d/stderr"
    echo $? > "$d/exit"
}
calib 1 c1 --outdir c1/models --lensmodel LENSMODEL_OPENCV4
if [ "$(cat c1/exit)" = 1 ] && [ "$(ls c1/models | wc -l)" = 28 ] &&
        grep -q 'img07.pgm: 5 points' c1/stderr && grep -q 'img19.pgm.*coplanar' c1/stderr &&
        grep -q '^img23.pgm 64 1 ' c1/stdout; then
    ok "calibrate --jobs 1: 28 models, img07 too few, img19 coplanar, exit 1"
else
    fail "calibrate --jobs 1: exit $(cat c1/exit): $(cat c1/stderr)"
fi
for j in 2 3 64; do
    calib $j c$j --outdir c$j/models --lensmodel LENSMODEL_OPENCV4
    if diff -r c1 c$j > /dev/null; then
        ok "calibrate --jobs $j: stdout, stderr, exit, models, --outliers, --residuals as --jobs 1"
    else
        fail "calibrate --jobs $j differs from --jobs 1: $(diff -r c1 c$j | head -5)"
    fi
done
calib 1 n1 --no-refine
calib 2 n2 --no-refine
if diff -r n1 n2 > /dev/null && [ "$(cat n1/exit)" = 1 ]; then
    ok "calibrate --no-refine --jobs 2 as --jobs 1"
else
    fail "calibrate --no-refine --jobs 2 differs: $(diff -r n1 n2 | head -5)"
fi
calib 1 s1 --shared-intrinsics
calib 2 s2 --shared-intrinsics
if diff -r s1 s2 > /dev/null; then
    ok "calibrate --shared-intrinsics (one joint calibration) --jobs 2 as --jobs 1"
else
    fail "calibrate --shared-intrinsics --jobs 2 differs: $(diff -r s1 s2 | head -5)"
fi

# Bad N: named, exit 2, nothing written.
for bad in 0 -1 257 x 1.5 ''; do
    "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 --outdir bad.d --jobs "$bad" \
        > out 2> err
    st=$?
    if [ $st = 2 ] && grep -q -- "--jobs needs an integer from 1 to 256, not '$bad'" err &&
            [ ! -s out ] && [ ! -e bad.d ]; then
        ok "calibrate --jobs '$bad': exit 2, named"
    else
        fail "calibrate --jobs '$bad': exit $st: $(cat err out)"
    fi
done

# Triangulate: two cameras (DLT coefficients), 400 frames of 3 points,
# the third point unseen by camera 2 in every 10th frame.
awk 'BEGIN { f = 1000; c = 640; d = 480; z = 5
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", f / z, f / z, 0, 0, c / z, c / z, c, (-f + 5 * c) / z
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", 0, 0, f / z, f / z, d / z, d / z, d, d
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", 0, 0, 0, 0, 1 / z, 1 / z }' > rig.csv
awk 'BEGIN { srand(5); print "# frame point camera u v"
    for (fr = 1; fr <= 400; fr++) for (p = 1; p <= 3; p++) {
        X = rand() - 0.5; Y = rand() - 0.5; Z = rand()
        for (k = 1; k <= 2; k++) {
            if (k == 2 && p == 3 && fr % 10 == 0) continue
            printf "%d %d %d %.6f %.6f\n", fr, p, k,
                   1000 * (X - (k - 1)) / (Z + 5) + 640 + 0.2 * (rand() - 0.5),
                   1000 * Y / (Z + 5) + 480 + 0.2 * (rand() - 0.5) } } }' > tracks.vnl
tri() { # JOBS DIR
    mkdir -p "$2"
    "$dltcal" triangulate --dlt rig.csv --jobs "$1" --xyzpts "$2/xyzpts.csv" --wand 1,2,1 \
        tracks.vnl > "$2/stdout" 2> "$2/stderr"
    echo $? > "$2/exit"
}
tri 1 t1
if [ "$(cat t1/exit)" = 0 ] && [ "$(grep -c ' ok$' t1/stdout)" = 1160 ] &&
        [ "$(grep -c ' unseen$' t1/stdout)" = 40 ]; then
    ok "triangulate --jobs 1: 1160 points ok, 40 unseen"
else
    fail "triangulate --jobs 1: exit $(cat t1/exit): $(cat t1/stderr; head -3 t1/stdout)"
fi
for j in 2 7 256; do # 256: more jobs than the 5 chunks of 85 frames
    tri $j t$j
    if diff -r t1 t$j > /dev/null; then
        ok "triangulate --jobs $j: stdout, stderr, exit, xyzpts as --jobs 1"
    else
        fail "triangulate --jobs $j differs from --jobs 1: $(diff -r t1 t$j | head -5)"
    fi
done
"$dltcal" triangulate --dlt rig.csv --jobs 0 tracks.vnl > out 2> err
st=$?
if [ $st = 2 ] && grep -q -- "--jobs needs an integer from 1 to 256, not '0'" err && [ ! -s out ]; then
    ok "triangulate --jobs 0: exit 2, named"
else
    fail "triangulate --jobs 0: exit $st: $(cat err)"
fi

# Whole or nothing: an older model of img03 and a model path halfway
# (img15) that cannot be written: no new model, no temporary, the old
# model unchanged, every calibrated image 'io', exit 1; the same for
# every N.
nothing_new() { # WHAT DIR
    if [ "$(cat "$2/exit")" = 1 ] && [ "$(ls -A "$2/models" | wc -l)" = 2 ] &&
            [ "$(cat "$2/models/img03.cameramodel")" = "an old model" ] &&
            grep -q '^dltcal calibrate: no model written: the models are written together or not at all (28 images without one)$' "$2/stderr" &&
            [ "$(grep -c ' dlt io-error$' "$2/stdout")" = 28 ]; then
        ok "$1: no new model, no temporary left, the old model kept, 28 images io-error, exit 1"
    else
        fail "$1: exit $(cat "$2/exit"): $(cat "$2/stderr"; ls -A "$2/models")"
    fi
}
for j in 1 2; do
    mkdir -p w$j/models && echo "an old model" > w$j/models/img03.cameramodel
    ln -s /nonexistent-dir/x w$j/models/img15.cameramodel
    calib $j w$j --outdir w$j/models
    nothing_new "a model into a missing folder (--jobs $j)" w$j
    grep -q 'img15.cameramodel: cannot create a file beside it' w$j/stderr ||
        fail "the failing model is not named: $(cat w$j/stderr)"
done
mkdir -p f1/models && echo "an old model" > f1/models/img03.cameramodel
ln -s /dev/full f1/models/img15.cameramodel
calib 1 f1 --outdir f1/models
nothing_new "a model that is a symlink to /dev/full" f1
if diff c1/stdout c2/stdout > /dev/null && [ -z "$(ls -A c1/models | grep dltcal-tmp)" ]; then
    ok "no temporary left beside the models written"
else
    fail "temporaries left: $(ls -A c1/models | grep dltcal-tmp)"
fi
exit $failed
