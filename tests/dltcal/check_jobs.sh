#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_jobs.sh BUILD: --jobs N changes nothing but the speed: dltcal
# calibrate (each image its own camera, failing images among them) and
# dltcal triangulate print the same bytes, write the same files and exit
# the same for N = 1, 2, 3 and more jobs than items; a bad N is named. And
# calibrate's models are written together or not at all: a model that
# cannot be written (halfway through the images) leaves no new model, no
# temporary file, and an older model as it was, and the first failing one
# is the one named, whatever N; an image whose size cannot be read halfway
# loses its model only. triangulate's rows: X Y Z as --xyzpts writes them,
# blocks of one frame (256 points) as blocks of many.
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
for j in 2 3 7 64 256; do # 256: more jobs than the 5 blocks of 256 sightings
    tri $j t$j
    if diff -r t1 t$j > /dev/null; then
        ok "triangulate --jobs $j: stdout, stderr, exit, xyzpts as --jobs 1"
    else
        fail "triangulate --jobs $j differs from --jobs 1: $(diff -r t1 t$j | head -5)"
    fi
done
# X Y Z of each row as xyzpts.csv has them (%.17g there too; "-" is NaN)
if awk -F, 'NR == FNR { if (FNR > 1) for (k = 1; k <= NF; k++) x[FNR - 1, k] = $k; next }
        /^#/ { next }
        { split($0, c, " "); for (k = 0; k < 3; k++) {
              w = x[c[1], 3 * (c[2] - 1) + k + 1]; v = c[3 + k] == "-" ? "NaN" : c[3 + k]
              if (w != v) { print "frame " c[1] " point " c[2] ": " v " against " w; bad = 1 } }
          n++ }
        END { exit bad || n != 1200 }' t1/xyzpts.csv FS=' ' t1/stdout > xyzcmp; then
    ok "triangulate: the rows' X Y Z are xyzpts.csv's"
else
    fail "triangulate: the rows' X Y Z differ from xyzpts.csv's: $(head -3 xyzcmp)"
fi

# The rows in any order give the same table: the frames backwards (the
# frames sorted), the points of each frame backwards (each new one put
# in its place).
{ head -1 tracks.vnl; tail -n +2 tracks.vnl | sort -k1,1nr -k2,2n -k3,3n; } > back.vnl
{ head -1 tracks.vnl; tail -n +2 tracks.vnl | sort -k1,1n -k2,2nr -k3,3n; } > pback.vnl
for f in back pback; do
    "$dltcal" triangulate --dlt rig.csv --jobs 2 --wand 1,2,1 $f.vnl > $f.out 2> $f.err
    if cmp -s $f.out t1/stdout && cmp -s $f.err t1/stderr; then
        ok "triangulate: $f.vnl (the rows reordered) as tracks.vnl"
    else
        fail "triangulate: $f.vnl differs: $(diff $f.out t1/stdout | head -3; cat $f.err)"
    fi
done

# 300 points a frame (blocks of one frame), every 7th point of frame 5 to
# 30 unseen; and a middle line that is wrong: the same message and exit.
awk 'BEGIN { srand(9); print "# frame point camera u v"
    for (fr = 1; fr <= 40; fr++) for (p = 1; p <= 300; p++) {
        X = rand() - 0.5; Y = rand() - 0.5; Z = rand()
        for (k = 1; k <= 2; k++) {
            if (k == 2 && p % 7 == 0 && fr >= 5 && fr <= 30) continue
            printf "%d %d %d %.6f %.6f\n", fr, p, k,
                   1000 * (X - (k - 1)) / (Z + 5) + 640 + 0.2 * (rand() - 0.5),
                   1000 * Y / (Z + 5) + 480 + 0.2 * (rand() - 0.5) } } }' > wide.vnl
awk 'NR == 9000 { print "17 3 3 600 400"; next } { print }' wide.vnl > badline.vnl
for j in 1 2 3 64; do
    mkdir -p wide$j bad$j
    "$dltcal" triangulate --dlt rig.csv --jobs $j wide.vnl > wide$j/stdout 2> wide$j/stderr
    echo $? > wide$j/exit
    "$dltcal" triangulate --dlt rig.csv --jobs $j badline.vnl > bad$j/stdout 2> bad$j/stderr
    echo $? > bad$j/exit
done
if [ "$(cat wide1/exit)" = 0 ] && [ "$(grep -c ' unseen$' wide1/stdout)" = 1092 ] &&
        [ "$(grep -c ' ok$' wide1/stdout)" = 10908 ] && [ "$(cat bad1/exit)" = 2 ] &&
        grep -q 'badline.vnl:9000: camera 3: the cameras are 1 to 2' bad1/stderr &&
        [ ! -s bad1/stdout ]; then
    ok "triangulate, 300 points a frame --jobs 1: 10908 ok, 1092 unseen; a bad line 9000 named, exit 2"
else
    fail "triangulate, 300 points a frame --jobs 1: exit $(cat wide1/exit) $(cat bad1/exit): $(cat wide1/stderr bad1/stderr)"
fi
for j in 2 3 64; do
    if diff -r wide1 wide$j > /dev/null && diff -r bad1 bad$j > /dev/null; then
        ok "triangulate, 300 points a frame and a bad line --jobs $j as --jobs 1"
    else
        fail "triangulate, 300 points a frame --jobs $j differs: $(diff -r wide1 wide$j | head -3; diff -r bad1 bad$j | head -3)"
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
# model unchanged, every calibrated image 'io', exit 2 (no output at all:
# issue 22, item 15); the same for every N.
nothing_new() { # WHAT DIR
    if [ "$(cat "$2/exit")" = 2 ] && [ "$(ls -A "$2/models" | wc -l)" = 2 ] &&
            [ "$(cat "$2/models/img03.cameramodel")" = "an old model" ] &&
            grep -q '^dltcal calibrate: no output written: the models, --dlt, --outliers and --residuals are written together or not at all (28 images without a model)$' "$2/stderr" &&
            grep -q '^dltcal calibrate: 2 of 30 images failed$' "$2/stderr" &&
            [ "$(grep -c ' dlt io-error$' "$2/stdout")" = 28 ]; then
        ok "$1: no new model, no temporary left, the old model kept, 28 images io-error, exit 2"
    else
        fail "$1: exit $(cat "$2/exit"): $(cat "$2/stderr"; ls -A "$2/models")"
    fi
}
same_as() { # WHAT DIR1 DIRJ: the same stdout, stderr, exit and models
    if diff -r --no-dereference "$2" "$3" > /dev/null; then
        ok "$1 as --jobs 1"
    else
        fail "$1 differs from --jobs 1: $(diff -r --no-dereference "$2" "$3" | head -5)"
    fi
}
# run_in DIR JOBS LINKS...: calib in the folder run (the messages name
# it), an old model of img03, each LINKS pair NAME TARGET a symlink in
# the models' folder; then run is renamed DIR.
run_in() {
    rd=$1 rj=$2
    shift 2
    rm -rf run && mkdir -p run/models && echo "an old model" > run/models/img03.cameramodel
    while [ $# -ge 2 ]; do ln -s "$2" "run/models/$1.cameramodel"; shift 2; done
    calib "$rj" run --outdir run/models
    rm -rf "$rd" && mv run "$rd"
}
for j in 1 2 3 64; do
    run_in w$j $j img15 /nonexistent-dir/x
    nothing_new "a model into a missing folder (--jobs $j)" w$j
    grep -q 'img15.cameramodel: cannot create a file beside it' w$j/stderr ||
        fail "the failing model is not named: $(cat w$j/stderr)"
    [ $j = 1 ] || same_as "a model into a missing folder, --jobs $j," w1 w$j
    run_in f$j $j img15 /dev/full
    nothing_new "a model that is a symlink to /dev/full (--jobs $j)" f$j
    [ $j = 1 ] || same_as "a model that is a symlink to /dev/full, --jobs $j," f1 f$j
    # two that cannot be written: the first is named, the second never tried
    run_in d$j $j img11 /nonexistent-dir/x img25 /dev/full
    if [ "$(cat d$j/exit)" = 2 ] && [ "$(ls -A d$j/models | wc -l)" = 3 ] &&
            grep -q 'img11.cameramodel: cannot create a file beside it' d$j/stderr &&
            ! grep -q 'img25' d$j/stderr &&
            [ "$(cat d$j/models/img03.cameramodel)" = "an old model" ]; then
        ok "two models that cannot be written (--jobs $j): the first named, nothing new"
    else
        fail "two models that cannot be written (--jobs $j): $(cat d$j/stderr; ls -A d$j/models)"
    fi
    [ $j = 1 ] || same_as "two models that cannot be written, --jobs $j," d1 d$j
done

# The sizes from the images' files (no --imagersize), img11's header
# broken: its model alone is missing (no-imagersize), the size's reason
# said first; the other 27 written.
mkdir -p imgs
for c in $(seq -w 0 29); do printf 'P5\n1280 960\n255\n' > imgs/img$c.pgm; done
printf 'P5\n12x0 960\n255\n' > imgs/img11.pgm
sed 's|^img|imgs/img|' pts.vnl > ipts.vnl
for j in 1 2 3 64; do
    rm -rf run && mkdir -p run
    "$dltcal" calibrate --points ipts.vnl --jobs $j --outdir run/models > run/stdout 2> run/stderr
    echo $? > run/exit
    mv run z$j
done
if [ "$(cat z1/exit)" = 1 ] && [ "$(ls z1/models | wc -l)" = 27 ] &&
        [ ! -e z1/models/img11.cameramodel ] &&
        grep -q '^imgs/img11.pgm .* dlt no-imagersize$' z1/stdout &&
        [ "$(grep -n 'img11' z1/stderr | cut -d: -f1 | tr '\n' ' ')" = "2 3 " ] &&
        grep -q 'img11.pgm: a broken image header' z1/stderr &&
        grep -q 'imgs/img11.pgm: no image size: its size could not be read (above)' z1/stderr; then
    ok "a broken image size halfway (--jobs 1): its model alone missing, said in order"
else
    fail "a broken image size halfway (--jobs 1): exit $(cat z1/exit): $(cat z1/stderr)"
fi
for j in 2 3 64; do
    same_as "a broken image size halfway, --jobs $j," z1 z$j
done
# No lock can be made (pthread_mutex_init fails, through LD_PRELOAD): the
# calling thread does every item alone, and the batch's syncs too; the
# same output.
cat > nolock.c <<'EOF'
#include <errno.h>
#include <pthread.h>
int pthread_mutex_init(pthread_mutex_t *m, const pthread_mutexattr_t *a)
{
    (void)m;
    (void)a;
    return EAGAIN;
}
EOF
# Under AddressSanitizer the preloaded library comes before ASan's runtime,
# which ASan refuses unless told that the order is wanted.
asan=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0
if ${CC:-cc} -shared -fPIC -o nolock.so nolock.c 2> /dev/null; then
    rm -rf run && mkdir -p run
    ASAN_OPTIONS=$asan LD_PRELOAD=$PWD/nolock.so "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 \
        --jobs 3 --outliers run/outliers.vnl --residuals run/res.vnl --loo --outdir run/models \
        --lensmodel LENSMODEL_OPENCV4 > run/stdout 2> run/stderr
    echo $? > run/exit
    mv run l3
    rm -rf run && mkdir -p run
    ASAN_OPTIONS=$asan LD_PRELOAD=$PWD/nolock.so "$dltcal" triangulate --dlt rig.csv --jobs 3 \
        --xyzpts run/xyzpts.csv --wand 1,2,1 tracks.vnl > run/stdout 2> run/stderr
    echo $? > run/exit
    mv run lt3
    same_as "no lock: calibrate --outdir --jobs 3 on one thread" c1 l3
    same_as "no lock: triangulate --jobs 3 on one thread" t1 lt3
else
    echo "SKIP jobs: no C compiler for the LD_PRELOAD library"
fi

if diff c1/stdout c2/stdout > /dev/null && [ -z "$(ls -A c1/models | grep dltcal-tmp)" ]; then
    ok "no temporary left beside the models written"
else
    fail "temporaries left: $(ls -A c1/models | grep dltcal-tmp)"
fi
exit $failed
