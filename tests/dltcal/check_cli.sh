#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_cli.sh BUILD: the dltcal command on bad input: each is named (file,
# line, point), exits non-zero, and leaves no half-written output.
set -u
build=${1:-build}
dltcal=$(cd "$build" && pwd)/dltcal
src=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
# The shared data (DLTCAL_DATA, relative to the source tree, as make sets it).
data=${DLTCAL_DATA:-../shared/data}
case $data in /*) ;; *) data=$src/$data ;; esac

# skip WHAT PATH: a block left out because PATH is missing: SKIP, or FAIL
# with DLTCAL_REQUIRE_DATA=1.
skip() {
    if [ "${DLTCAL_REQUIRE_DATA:-}" = 1 ]; then
        echo "FAIL cli: $2 not found ($1), and DLTCAL_REQUIRE_DATA=1"; failed=1
    else
        echo "SKIP cli: $2 not found ($1)"
    fi
}

# expect NAME STATUS PATTERN -- COMMAND...: the command exits with STATUS
# and its stderr matches PATTERN (grep -E; EMPTY: no stderr at all).
expect() {
    name=$1 want=$2 pattern=$3
    shift 4
    "$@" > "$tmp/out" 2> "$tmp/err"
    got=$?
    if [ "$pattern" = EMPTY ]; then
        [ -s "$tmp/err" ] && matched=false || matched=true
    elif grep -Eq -- "$pattern" "$tmp/err"; then
        matched=true
    else
        matched=false
    fi
    if [ "$got" -ne "$want" ] || ! $matched; then
        echo "FAIL cli: $name: exit $got (wanted $want), stderr:"; cat "$tmp/err"
        echo "  (wanted /$pattern/)"
        failed=1
    else
        echo "ok   cli: $name"
    fi
}

cd "$tmp" || exit 1
D="# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt"
printf '# tag_id corner X Y Z\n' > layout.vnl
for t in 0 1 2 3; do
    for c in 0 1 2 3; do
        echo "$t $c $((t % 2)).$c $((t / 2)).$c 0.$t" >> layout.vnl
    done
done

expect "missing points file" 2 "nonexistent.vnl: cannot open" -- \
    "$dltcal" calibrate --points nonexistent.vnl
expect "missing layout" 2 "nolayout.vnl: cannot open" -- \
    "$dltcal" points --target nolayout.vnl det.vnl
mkdir adir
expect "a directory for a file" 2 "adir: cannot read" -- \
    "$dltcal" calibrate --points adir
expect "missing image" 1 "nonexistent.png: cannot open" -- \
    "$dltcal" detect nonexistent.png
# The path column is opened again by later stages: a path vnlog cannot
# hold as one field is refused by name, not written as two fields.
expect "an image path with a blank" 1 "IMG 1.png: a vnlog field cannot hold this path" -- \
    "$dltcal" detect "IMG 1.png"

printf '%s\nimg.png - 0 100 0 1 1 1 1 2 1 2 2 1 2\nimg.png - 0 100 7 1 1 1 1 2 1 2 2 1 2\n' "$D" > unknown.vnl
expect "tag ids the layout lacks (reported, not fatal)" 0 "tag 7 \(line 3\) is not in the layout" -- \
    "$dltcal" points --target layout.vnl unknown.vnl
printf '%s\nimg.png - 0 100 1 1 1 1 1 2 1 2 2 1 2\nimg.png - 0 100 1 5 1 1 1 2 1 2 2 1 2\n' "$D" > twice.vnl
expect "the same tag twice in one image" 0 "tag 1 is detected twice \(lines 2 and 3\)" -- \
    "$dltcal" points --target layout.vnl twice.vnl
printf '%s\nimg.png - 0 100 1 1 1 1 1 2 1 2 2 1\n' "$D" > short.vnl
expect "a malformed vnlog row" 2 "short.vnl:2: 14 fields, but the legend has 15" -- \
    "$dltcal" points --target layout.vnl short.vnl
printf '# tag_id corner X Y Z\n0 0 0 0 0\n0 0 1 1 1\n' > duplayout.vnl
expect "a layout corner given twice" 2 "duplayout.vnl:3: tag 0 corner 0 is given twice" -- \
    "$dltcal" points --target duplayout.vnl unknown.vnl
printf '1 0 0 0\n0 1 0 0\n0 0 1\n' > p11.txt
printf '1 0 0 0\n0 1 0 0\n0 0\n' > p10.txt
expect "a P with 10 numbers" 2 "p10.txt: 10 numbers: a 3x4 P has 12" -- \
    "$dltcal" decompose p10.txt
printf '1000 0 32\0000 0 0 1000 240 0 0 0 1 5' > pnul.txt
expect "a NUL byte inside a number of a P" 2 "pnul.txt:1: a NUL byte" -- \
    "$dltcal" decompose pnul.txt
printf '1 0 0 0\n0 1 0 0\n1 1 0 5\n' > singular.txt
expect "a singular P" 2 "singular" -- "$dltcal" decompose singular.txt

# Correspondences of a cube seen by a camera, one image with no file.
awk 'BEGIN { print "# image X Y Z u v";
  for (i = 0; i < 27; i++) { x = i % 3; y = int(i / 3) % 3; z = int(i / 9);
    zc = z + 4; printf "cam.png %d %d %d %.12f %.12f\n", x, y, z,
      800 * (x - 1) / zc + 320, 800 * (y - 1) / zc + 240 } }' > cube.vnl
expect "no image size (checked before computing)" 2 "cam.png: no image size.*--imagersize" -- \
    "$dltcal" calibrate --points cube.vnl -o model.cameramodel
[ -e model.cameramodel ] && { echo "FAIL cli: a model was written without a size"; failed=1; }
# The library refuses NaN while reading: points give a parse error with the line.
sed '6s/^cam.png 1 1 0/cam.png 1 nan 0/' cube.vnl > nan2.vnl
expect "NaN in a points file" 2 "nan2.vnl:6: column 'Y': 'nan' is not finite" -- \
    "$dltcal" calibrate --points nan2.vnl
head -5 cube.vnl > few.vnl
expect "too few points" 1 "4 points: too few points" -- \
    "$dltcal" calibrate --points few.vnl
expect "a good calibration" 0 EMPTY -- \
    "$dltcal" calibrate --points cube.vnl --imagersize 640 480 -o model.cameramodel
ls -a | grep -q 'tmp' && { echo "FAIL cli: a temporary file was left"; ls -a; failed=1; }
grep -q "'imagersize': \[ 640, 480, \]" model.cameramodel ||
    { echo "FAIL cli: the model lacks its image size"; failed=1; }
cp model.cameramodel before.cameramodel
mkdir blocked
expect "an output that cannot be written" 2 "no output written" -- \
    "$dltcal" calibrate --points cube.vnl --imagersize 640 480 -o blocked/sub/m.cameramodel
cmp -s model.cameramodel before.cameramodel || { echo "FAIL cli: a model changed"; failed=1; }

# The lens options.
expect "an unknown lens model" 2 "--lensmodel LENSMODEL_FOO: not one of" -- \
    "$dltcal" calibrate --points cube.vnl --lensmodel LENSMODEL_FOO
expect "--fix names a parameter the model lacks" 2 "'k3' is not a parameter of LENSMODEL_OPENCV4" -- \
    "$dltcal" calibrate --points cube.vnl --lensmodel LENSMODEL_OPENCV4 --fix fx,k3
expect "--fix with an empty name" 2 "--fix: bad list" -- \
    "$dltcal" calibrate --points cube.vnl --fix fx,,fy
expect "--no-refine with a lens model" 2 "--no-refine keeps" -- \
    "$dltcal" calibrate --points cube.vnl --no-refine --lensmodel LENSMODEL_OPENCV5
expect "a negative seed" 2 "--seed needs a non-negative integer" -- \
    "$dltcal" calibrate --points cube.vnl --seed -3
expect "a zero k-sigma" 2 "--k-sigma needs a positive number" -- \
    "$dltcal" calibrate --points cube.vnl --k-sigma 0

# A 4x4x4 lattice seen by a distorting camera (k1 = -0.1 by hand), one
# point (line 11) moved 40 px: rejected, listed in the summary and in
# --outliers; the others all kept.
awk 'BEGIN { print "# image X Y Z u v";
  for (i = 0; i < 64; i++) { x = i % 4; y = int(i / 4) % 4; z = int(i / 16);
    xn = (x - 1.5) / (z + 4); yn = (y - 1.5) / (z + 4); r2 = xn * xn + yn * yn;
    d = 1 - 0.1 * r2; u = 800 * xn * d + 320; v = 800 * yn * d + 240;
    if (i == 9) u += 40;
    printf "cam.png %d %d %d %.12f %.12f\n", x, y, z, u, v } }' > lattice.vnl
expect "an outlier rejected" 0 EMPTY -- \
    "$dltcal" calibrate --points lattice.vnl --lensmodel LENSMODEL_OPENCV4 \
    --outliers outliers.vnl
row=$(grep -v '^#' out)
case "$row" in
    "cam.png 64 1 "*" line11 dlt ok") echo "ok   cli: the outlier is listed in the summary" ;;
    *) echo "FAIL cli: summary row: $row"; failed=1 ;;
esac
[ "$(grep -vc '^#' outliers.vnl)" = 1 ] && grep -q '^cam.png -1 -1 11 ' outliers.vnl &&
    echo "ok   cli: --outliers lists it" ||
    { echo "FAIL cli: --outliers:"; cat outliers.vnl; failed=1; }
k1=$(vnl-filter -p k1 < out | grep -v '^#')
awk -v k="$k1" 'BEGIN { exit !(k > -0.1000001 && k < -0.0999999) }' &&
    echo "ok   cli: k1 recovered ($k1)" || { echo "FAIL cli: k1 $k1"; failed=1; }
expect "--keep-outliers keeps it" 0 EMPTY -- \
    "$dltcal" calibrate --points lattice.vnl --lensmodel LENSMODEL_OPENCV4 --keep-outliers
grep -q "^cam.png 64 0 .* - dlt ok$" out || { echo "FAIL cli: --keep-outliers row"; failed=1; }

# Zhang's flat board (../shared/data), as a points file: the planar method
# runs by itself and reproduces his published result.
zhang=$data/zhang-msr
if [ -f "$zhang/Model.txt" ]; then
    tr -d '\r' < "$zhang/Model.txt" > model.txt
    for j in 1 2 3 4 5; do
        awk -v img="img$j.png" 'NR == FNR { for (k = 1; k <= 8; k++) m[NR, k] = $k; next }
            { for (k = 0; k < 4; k++) printf "%s %s %s 0 %s %s\n", img,
                  m[FNR, 2 * k + 1], m[FNR, 2 * k + 2], $(2 * k + 1), $(2 * k + 2) }' \
            model.txt "$zhang/data$j.txt"
    done | { echo "# image X Y Z u v"; cat; } > zhang.vnl
    expect "Zhang's board: the planar method" 0 EMPTY -- \
        "$dltcal" calibrate --points zhang.vnl --lensmodel LENSMODEL_OPENCV4 --fix p1,p2 --skew
    vnl-filter -p fx,fy,skew,cx,cy,k1,k2,method < out | grep -v '^#' | sort -u > zhang.got
    if [ "$(wc -l < zhang.got)" = 1 ] && awk '{ exit !($8 == "planar" &&
            ($1 - 832.5)^2 < 0.25 && ($2 - 832.53)^2 < 0.25 && ($3 - 0.204494)^2 < 0.01 &&
            ($4 - 303.959)^2 < 0.25 && ($5 - 206.585)^2 < 0.25 &&
            ($6 + 0.228601)^2 < 4e-6 && ($7 - 0.190353)^2 < 2.5e-5) }' zhang.got; then
        echo "ok   cli: Zhang's published result ($(cat zhang.got))"
    else
        echo "FAIL cli: Zhang's board: $(cat zhang.got)"; failed=1
    fi
    grep -v '^img[123]\.png' zhang.vnl > zhang2.vnl
    expect "a flat board in too few images" 1 "too few views for the planar method" -- \
        "$dltcal" calibrate --points zhang2.vnl --skew
    grep -q ' too-few-views$' out || { echo "FAIL cli: too-few-views row"; failed=1; }
    grep -v '^img[2345]\.png' zhang.vnl > zhang1.vnl
    expect "a flat board in one image: the DLT refuses it, naming the planar path" 1 \
        "coplanar.*give 2 or more images" -- "$dltcal" calibrate --points zhang1.vnl
else
    skip "Zhang's board" "$zhang/Model.txt"
fi

# Real chessboards (planar issue, test 2; tests issue, item 6): OpenCV's
# left01..14 from their stored corners (tests/data/opencv-left, mrcal's
# format) and Bouguet's 20 views from the dataset's corners, each against
# OpenCV's calibrateCamera on exactly the same corners (the rows of
# tests/data/opencv-left/opencv_calibrateCamera.txt, made by its script):
# measured within 6e-8 relative and 4e-5 px, so 1e-5 and 0.005 px. The
# default run rejects corners (14 of OpenCV's, 28 of Bouguet's), so it is
# compared with OpenCV on the corners that remain ("-cut"), and
# --keep-outliers with OpenCV on all of them ("-all"). The cut is the
# whole 0.48 % between the default run and left_intrinsics.yml: OpenCV's
# own fit on the 688 corners the cut keeps (of 702) gives dltcal's answer
# to 5e-8, and with all 702 corners both are within 0.03 % of the yml.
# Then the published answers, within what is understood:
# - left_intrinsics.yml (fx = fy held, its own corners): --keep-outliers
#   measured 0.029 % and 0.087 px from it (OpenCV itself with the aspect
#   held on our corners: 0.036 % and 0.09 px: the corner finders' versions
#   differ), so 0.1 % and 0.25 px.
# - Bouguet's fc, cc (his toolbox's own corners): --keep-outliers measured
#   0.20 % (fx 1.32 px) and 1.40 px (cy) from them, as OpenCV on these
#   corners is; the 1.64 px of the default run is that plus 0.23 px of the
#   cut. So 0.25 % and 1.5 px, for --keep-outliers only.
near() { # SUMMARY REL PX FX FY CX CY: fx fy within REL, cx cy within PX
    vnl-filter -p fx,fy,cx,cy,method,status < "$1" | grep -v '^#' | head -1 |
        awk -v r="$2" -v px="$3" -v fx="$4" -v fy="$5" -v cx="$6" -v cy="$7" '{
            printf "%s (vs %s %s %s %s)\n", $0, fx, fy, cx, cy
            exit !($5 == "planar" && $6 == "ok" && ($1 / fx - 1)^2 <= r * r &&
                   ($2 / fy - 1)^2 <= r * r && ($3 - cx)^2 <= px * px &&
                   ($4 - cy)^2 <= px * px) }'
}
ref() { # SET: fx fy cx cy of that row of OpenCV's reference
    awk -v s="$1" '$1 == s { print $2, $3, $4, $5 }' \
        "$src/tests/data/opencv-left/opencv_calibrateCamera.txt"
}
board() { # NAME SUMMARY REL PX FX FY CX CY
    name=$1
    shift
    if got=$(near "$@"); then
        echo "ok   cli: $name: $got"
    else
        echo "FAIL cli: $name: $got"; failed=1
    fi
}
for keep in "" --keep-outliers; do
    "$dltcal" calibrate --corners-cache "$src/tests/data/opencv-left/corners.vnl" \
        --object-spacing 0.025 --object-width-n 9 --object-height-n 6 \
        --lensmodel LENSMODEL_OPENCV5 --imagersize 640 480 $keep > left.vnl 2> left.err ||
        { cat left.err; failed=1; }
    set=left-cut
    [ -n "$keep" ] && set=left-all
    board "OpenCV's left images ${keep:-(cut)}, OpenCV on the same corners" left.vnl \
        1e-5 0.005 $(ref $set)
done
board "OpenCV's left images --keep-outliers, left_intrinsics.yml" left.vnl \
    1e-3 0.25 535.9157 535.9157 342.2832 235.5708
bouguet=$data/bouguet-calib-example/corners_opencv_sb.txt
if [ -f "$bouguet" ]; then
    awk 'BEGIN { print "# image X Y Z u v" }
         !/^#/ { print "Image" $1 ".png", $5, $6, 0, $3, $4 }' "$bouguet" > bouguet.vnl
    for keep in "" --keep-outliers; do
        "$dltcal" calibrate --points bouguet.vnl --lensmodel LENSMODEL_OPENCV5 \
            --imagersize 640 480 $keep > bouguet.out 2> bouguet.err ||
            { cat bouguet.err; failed=1; }
        set=bouguet-cut
        [ -n "$keep" ] && set=bouguet-all
        board "Bouguet's 20 views ${keep:-(cut)}, OpenCV on the same corners" bouguet.out \
            1e-5 0.005 $(ref $set)
    done
    board "Bouguet's 20 views --keep-outliers, his published fc, cc" bouguet.out \
        2.5e-3 1.5 657.46290 657.94673 303.13665 242.56935
else
    skip "Bouguet's views" "$bouguet"
fi

# mrcal's corners: the board's size is required; a wrong row count is named.
printf '# filename x y level\na.png 1 1 0\na.png 2 1 0\na.png 3 1 0\n' > corners3.vnl
expect "--corners-cache without the board" 2 "needs --object-spacing and --object-width-n" -- \
    "$dltcal" calibrate --corners-cache corners3.vnl
expect "a corners file with the wrong grid" 2 "corners3.vnl:2: image 'a.png' has 3 corner rows, but the board has 4" -- \
    "$dltcal" calibrate --corners-cache corners3.vnl --object-spacing 0.1 --object-width-n 2
printf '# filename x y level\na.png 1 1 0\na.png 2 1 x\n' > cornersbad.vnl
expect "a corners file with a bad level" 2 "cornersbad.vnl:3: column 'level'" -- \
    "$dltcal" calibrate --corners-cache cornersbad.vnl --object-spacing 0.1 --object-width-n 2

# dltcal corners: a layout that is not a flat grid is refused.
expect "corners: a board off z = 0" 2 "the board must be flat, on z = 0" -- \
    "$dltcal" corners --board layout.vnl unknown.vnl
printf '# tag_id corner X Y Z\n0 0 0 0 0\n1 0 1 0 0\n2 0 0 1 0\n3 0 1 2 0\n' > skewgrid.vnl
expect "corners: tags not on a regular grid" 2 "not a regular grid" -- \
    "$dltcal" corners --board skewgrid.vnl unknown.vnl

# project: a bad row later on leaves nothing on stdout.
printf '# X Y Z\n0 0 0\n1 1 oops\n' > badpts.vnl
expect "project: a bad row" 2 "badpts.vnl:3: column 'Z'" -- \
    "$dltcal" project model.cameramodel badpts.vnl
[ -s out ] && { echo "FAIL cli: project printed part of its output"; failed=1; }
expect "an unknown option" 2 "unknown" -- "$dltcal" calibrate --frobnicate

# The option loop (getopt_long): --opt=value and --opt value, abbreviations,
# options and operands in any order. A rig of 12 tags on three faces seen
# by a pinhole camera (fx = fy = 1000, cx = 640, cy = 480; AprilTag's
# pixels, +0.5), one image with no file: the size must come from
# --imagersize.
awk 'BEGIN { print "# tag_id corner X Y Z" > "rig.vnl";
  print "# path Ndetections hamming margin id xc yc xlb ylb xrb yrb xrt yrt xlt ylt";
  print "rig.png 12 - - - - - - - - - - - - -";
  for (t = 0; t < 12; t++) { f = int(t / 4); a = (t % 2) * 0.3 + 0.05; b = int(t % 4 / 2) * 0.3 + 0.05;
    row = "rig.png - 0 100 " t " 0 0";
    for (c = 0; c < 4; c++) { da = (c == 1 || c == 2) * 0.2; db = (c >= 2) * 0.2;
      if (f == 0) { X = a + da; Y = b + db; Z = 0 }
      else if (f == 1) { X = 0; Y = a + da; Z = b + db }
      else { X = a + da; Y = 0; Z = b + db }
      print t, c, X, Y, Z > "rig.vnl";
      # the camera at C = 2.5 (0.6, 0.48, 0.56), looking at the origin:
      # r3 = -C/|C|, r1 = (0.48, -0.6, 0)/n1, r2 = r3 x r1
      x = X - 1.5; y = Y - 1.2; z = Z - 1.4;
      n1 = sqrt(0.48^2 + 0.6^2); n3 = sqrt(0.6^2 + 0.48^2 + 0.56^2);
      xc = (0.48 * x - 0.6 * y) / n1;
      yc = (-0.336 * x - 0.2688 * y + 0.5904 * z) / (n1 * n3);
      zc = -(0.6 * x + 0.48 * y + 0.56 * z) / n3;
      row = row sprintf(" %.9f %.9f", 1000 * xc / zc + 640.5, 1000 * yc / zc + 480.5) }
    print row } }' > rigdet.vnl
expect "calibrate: options after the DETECTIONS operand" 0 EMPTY -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl --imagersize 1280 960 -o order1.cameramodel
grep -q "'imagersize': \[ 1280, 960, \]" order1.cameramodel 2>/dev/null &&
    echo "ok   cli: --imagersize W H after the operand" ||
    { echo "FAIL cli: the any-order model lacks its image size"; failed=1; }
got=$(vnl-filter -p fx,fy,cx,cy < out | grep -v '^#')
echo "$got" | awk '{ exit !(($1 - 1000)^2 < 1e-6 && ($2 - 1000)^2 < 1e-6 &&
                           ($3 - 640)^2 < 1e-6 && ($4 - 480)^2 < 1e-6) }' &&
    echo "ok   cli: the rig's camera ($got)" || { echo "FAIL cli: the rig's camera: $got"; failed=1; }
expect "calibrate: --opt=value, WxH, the operand first" 0 EMPTY -- \
    "$dltcal" calibrate rigdet.vnl -oorder2.cameramodel --imagersize=1280x960 --target=rig.vnl
cmp -s order1.cameramodel order2.cameramodel && echo "ok   cli: the same model in any order" ||
    { echo "FAIL cli: the model depends on the order of the arguments"; failed=1; }
expect "calibrate: abbreviations (--tar, --imager, --lens=)" 0 EMPTY -- \
    "$dltcal" calibrate --tar rig.vnl --imager 1280x960 --lens=LENSMODEL_PINHOLE \
    --outd order3 rigdet.vnl
cmp -s order1.cameramodel order3/rig.cameramodel && echo "ok   cli: abbreviations give the same model" ||
    { echo "FAIL cli: abbreviations gave another model"; failed=1; }
expect "points: the operand before the options" 0 EMPTY -- \
    "$dltcal" points rigdet.vnl --mrcal --target rig.vnl
[ "$(grep -vc '^#' out)" = 48 ] || { echo "FAIL cli: points in any order:"; cat out; failed=1; }
printf '1 0 0 0\n0 1 0 0\n0 0 1 1\n' > ./-p.txt
expect "-- ends the options: a file named -p.txt" 0 EMPTY -- "$dltcal" decompose -- -p.txt
grep -q '^chosen ' out || { echo "FAIL cli: decompose -- -p.txt:"; cat out; failed=1; }
expect "the order holds with POSIXLY_CORRECT set" 0 EMPTY -- \
    env POSIXLY_CORRECT=1 "$dltcal" points rigdet.vnl --target rig.vnl

# refused NAME PATTERN -- COMMAND...: exit 2, the message (naming the
# option) matches PATTERN, nothing on stdout and no file written.
refused() {
    name=$1 pattern=$2
    shift 3
    rm -rf refused.cameramodel refused.d
    expect "$name" 2 "$pattern" -- "$@"
    if [ -s "$tmp/out" ] || [ -e refused.cameramodel ] || [ -e refused.d ]; then
        echo "FAIL cli: $name: something was written"; failed=1
    fi
}
refused "an unknown option is named" "unknown option '--frobnicate'" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl --frobnicate=3 -o refused.cameramodel
refused "an unknown short option is named" "unknown option '-q'" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl -q -o refused.cameramodel
refused "an ambiguous abbreviation names its options" \
    "option '--out' is ambiguous: .*--outdir.*--outliers" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl --imagersize 1280 960 --out refused.d
refused "a missing argument is named" "option '--lensmodel' needs an argument" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl -o refused.cameramodel --lensmodel
refused "an abbreviation's missing argument names the option" \
    "option '--outliers' needs an argument" -- \
    "$dltcal" calibrate -o refused.cameramodel --target rig.vnl rigdet.vnl --outl
refused "a missing -o argument" "option '-o' needs an argument" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl -o
refused "--imagersize with one number" "'--imagersize' needs two numbers" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl -o refused.cameramodel --imagersize 1280
refused "--imagersize=W without H" "--imagersize=1280: give --imagersize=WxH" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl -o refused.cameramodel --imagersize=1280
refused "a flag with a value" "option '--skew' takes no argument" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl -o refused.cameramodel --skew=yes
refused "two DETECTIONS files" "one DETECTIONS file only: 'rigdet.vnl', then 'x.vnl'" -- \
    "$dltcal" calibrate --target rig.vnl rigdet.vnl x.vnl -o refused.cameramodel
refused "--target without DETECTIONS" "--target LAYOUT needs a DETECTIONS file" -- \
    "$dltcal" calibrate --target rig.vnl -o refused.cameramodel
refused "an operand without --target" "'x.vnl': only --target LAYOUT takes" -- \
    "$dltcal" calibrate --points cube.vnl x.vnl -o refused.cameramodel
refused "points: an unknown option" "dltcal points: unknown option '--board'" -- \
    "$dltcal" points --board rig.vnl rigdet.vnl
refused "corners: a missing argument" "dltcal corners: option '--board' needs an argument" -- \
    "$dltcal" corners rigdet.vnl --board
refused "detect: an unknown option" "dltcal detect: unknown option '--famly'" -- \
    "$dltcal" detect --famly=tag36h11 x.png
refused "detect: a bad value" "--threads needs an integer" -- \
    "$dltcal" detect --threads=many x.png
refused "project: an unknown option" "dltcal project: unknown option '--lensmodel'" -- \
    "$dltcal" project --lensmodel=x order1.cameramodel
refused "decompose: two files" "one FILE only" -- "$dltcal" decompose p11.txt singular.txt
refused "dltcal: an unknown option" "dltcal: unknown option '--frobnicate'" -- \
    "$dltcal" --frobnicate calibrate
expect "an unknown command" 2 "unknown command" -- "$dltcal" frobnicate
for sub in detect points corners calibrate decompose project; do
    expect "$sub --help" 0 EMPTY -- "$dltcal" "$sub" --help
    grep -q "^usage: dltcal $sub" out || { echo "FAIL cli: $sub --help"; failed=1; }
done

# ---------------------------------------------------------------------------
# Issue 11 (honest answers), items 1, 2, 3, 7, 17, 18, 20: the calibration
# paths of the command. Each of these failed before the fix.
# ---------------------------------------------------------------------------

# check NAME CONDITION-COMMAND...: a test that is a shell condition.
check() {
    name=$1
    shift
    if "$@"; then echo "ok   cli: $name"; else echo "FAIL cli: $name"; failed=1; fi
}
# all_status FILE WORD: every row of a summary has status WORD.
all_status() {
    awk -v w="$2" '!/^#/ { n++; if ($NF != w) bad++ } END { exit !(n > 0 && !bad) }' "$1"
}

# A synthetic rig of 300 points (deterministic: no generator), its y-flipped
# copy (v -> H - 1 - v, H = 480) and a copy with one gross world outlier.
awk 'BEGIN {
    print "# image X Y Z u v"
    for (i = 0; i < 300; i++) {
        X = sin(i * 1.7) ; Y = cos(i * 2.3); Z = 0.5 * sin(i * 0.37 + 1)
        x = 0.98 * X - 0.2 * Z + 0.1; y = Y - 0.2; z = 0.2 * X + 0.98 * Z + 4
        u = 800 * x / z + 320 + 0.3 * sin(i * 12.9898); v = 810 * y / z + 240 + 0.3 * cos(i * 78.233)
        printf "syn %.17g %.17g %.17g %.17g %.17g\n", X, Y, Z, u, v
    } }' > honest-syn.vnl
awk 'NR > 1 { $6 = 479 - $6 } 1' honest-syn.vnl > honest-synm.vnl
# The real rigs (Heikkila's, the Georgia Tech photographs) are optional
# (../shared/data: no licence lets us store them); without them the rig
# with a bad field below is the synthetic one.
if [ -f "$data/heikkila-oulu/data3d.txt" ] && [ -f "$data/gatech-ps3-dlt/pts3d.txt" ]; then
    g=$data/gatech-ps3-dlt
    { echo "# image X Y Z u v"
      awk '!/^#/ { printf "heikkila %s %s %s %s %.17g\n", $1, $2, $3, $4, 575 - $5 }' \
          "$data/heikkila-oulu/data3d.txt"
      for pic in a b; do
          paste "$g/pts3d.txt" "$g/pts2d-pic_$pic.txt" |
              awk -v p="pic_$pic" '{ printf "%s %s %s %s %s %s\n", p, $1, $2, $3, $4, 711 - $5 }'
      done; } > honest-mirror.vnl
    awk '!/^#/ { n++; if (n == 5) $1 = "XX"; printf "heikkila %s %s %s %s %s\n", $1, $2, $3, $4, $5 }
         BEGIN { print "# image X Y Z u v" }' "$data/heikkila-oulu/data3d.txt" > honest-rig.vnl
    mirrored="honest-mirror.vnl honest-synm.vnl"
else
    missing=$data/heikkila-oulu/data3d.txt
    [ -f "$missing" ] && missing=$data/gatech-ps3-dlt/pts3d.txt
    skip "the real mirrored rigs" "$missing"
    awk 'NR != 6' honest-syn.vnl | sed 's/^syn/heikkila/' > honest-rig.vnl
    mirrored=honest-synm.vnl
fi

# Item 1: mirrored rigs are 'mirrored', exit 1, under every option.
for f in $mirrored; do
    for opts in "" "--keep-outliers" "--no-refine" "--lensmodel LENSMODEL_OPENCV4" \
                "--shared-intrinsics" "--shared-intrinsics --keep-outliers" \
                "--lensmodel LENSMODEL_OPENCV4 --keep-outliers"; do
        # shellcheck disable=SC2086
        expect "$f mirrored with '$opts'" 1 "points behind the camera|shared calibration .* mirrored" -- \
            "$dltcal" calibrate --points "$f" $opts
        check "$f: every image mirrored with '$opts'" all_status out mirrored
    done
done
expect "the unflipped synthetic rig is fine" 0 EMPTY -- "$dltcal" calibrate --points honest-syn.vnl
awk 'NR == 1 || NR > 171 { print; next } { $5 = (NR * 7919) % 640; $6 = (NR * 104729) % 480; print }' \
    honest-syn.vnl > honest-half.vnl
expect "a consensus of less than half is too-many-outliers" 1 "fewer than half the points" -- \
    "$dltcal" calibrate --points honest-half.vnl
check "too-many-outliers in the summary" all_status out too-many-outliers
# A lens the pinhole model cannot follow: frame041 of the synthetic OPENCV8
# board (tests/data/mrcal-board) fails the consensus; the message says
# that a lens model may be what is missing, and with one it passes.
board="$src/tests/data/mrcal-board/corners.vnl"
expect "a distorted frame under the pinhole model: too-many-outliers, --lensmodel named" 1 \
    "frame041.png: fewer than half.*pinhole model.*--lensmodel LENSMODEL_OPENCV5" -- \
    "$dltcal" calibrate --corners-cache "$board" --object-spacing 0.1 --object-width-n 10 \
    --imagersize 4000 2200
expect "the same frames with OPENCV5: every one calibrated" 0 EMPTY -- \
    "$dltcal" calibrate --corners-cache "$board" --object-spacing 0.1 --object-width-n 10 \
    --imagersize 4000 2200 --lensmodel LENSMODEL_OPENCV5
expect "with OPENCV5 the message has no pinhole hint" 1 "fewer than half the points" -- \
    "$dltcal" calibrate --points honest-half.vnl --lensmodel LENSMODEL_OPENCV5
if grep -q "pinhole model" "$tmp/err"; then
    echo "FAIL cli: the pinhole hint under --lensmodel LENSMODEL_OPENCV5"; failed=1
fi

# Item 2: no model file without the skew of the summary's camera.
for opts in "--skew" "--no-refine"; do
    # shellcheck disable=SC2086
    refused "-o with $opts" "-o with $opts: the camera has a skew.*3x4 P.*--dlt FILE" -- \
        "$dltcal" calibrate --points honest-syn.vnl --imagersize 640 480 $opts -o refused.cameramodel
    # shellcheck disable=SC2086
    refused "--outdir with $opts" "--outdir with $opts: the camera has a skew" -- \
        "$dltcal" calibrate --points honest-syn.vnl --imagersize 640 480 $opts --outdir refused.d
done
# The summary's rms_px and max_px are the written model's, recomputed with
# dltcal project on the points kept.
for opts in "" "--lensmodel LENSMODEL_OPENCV4" "--keep-outliers"; do
    rm -f honest.cameramodel
    # shellcheck disable=SC2086
    "$dltcal" calibrate --points honest-syn.vnl --imagersize 640 480 $opts \
        -o honest.cameramodel > honest-sum.vnl 2> /dev/null
    awk 'NR > 1 { print $2, $3, $4 }' honest-syn.vnl | { echo "# X Y Z"; cat; } > honest-xyz.vnl
    "$dltcal" project honest.cameramodel honest-xyz.vnl > honest-uv.vnl 2> /dev/null
    check "the model reprojects at the summary's rms and max ('$opts')" awk '
        FNR == 1 { f++ }
        f == 1 && !/^#/ { u[FNR] = $5; v[FNR] = $6 }
        f == 2 && !/^#/ { du = $4 - u[FNR]; dv = $5 - v[FNR]; e = du * du + dv * dv
                          s += e; n++; if (e > m) m = e }
        f == 3 && !/^#/ { for (k = 1; k <= NF; k++) if (col[k] == "rms_px") r = $k; else if (col[k] == "max_px") x = $k }
        f == 3 && /^# / { for (k = 2; k <= NF; k++) col[k - 1] = $k }
        END { rms = sqrt(s / n); mx = sqrt(m)
              exit !(n == 300 && (rms - r) ^ 2 <= (1e-6 * r) ^ 2 && (mx - x) ^ 2 <= (1e-6 * x) ^ 2) }' \
        honest-syn.vnl honest-uv.vnl honest-sum.vnl
done

# Item 3: one gross world outlier: the answer of the rig without that row,
# its sigmas printed.
awk 'NR != 6' honest-rig.vnl | grep -v XX > honest-drop.vnl
"$dltcal" calibrate --points honest-drop.vnl > honest-drop.sum 2> /dev/null
for big in 1e10 1e15 1e300; do
    awk -v b=$big 'NR == 6 { $2 = b } 1' honest-rig.vnl | sed 's/XX/15.0/' > honest-big.vnl
    "$dltcal" calibrate --points honest-big.vnl > honest-big.sum 2> /dev/null
    check "a world outlier X = $big does not move the answer" awk '
        FNR == 1 { f++ } !/^#/ { for (k = 4; k <= 15; k++) a[f, k] = $k; st[f] = $NF }
        END { for (k = 4; k <= 15; k++) { if (a[2, k] == "-") exit 1
                  d = a[1, k] - a[2, k]; if (d * d > (1e-7 * (a[1, k] + 1e-3)) ^ 2) exit 1 }
              exit !(st[1] == "ok" && st[2] == "ok") }' honest-drop.sum honest-big.sum
done

# Item 17: thresholds outside their sane range are refused up front.
refused "--k-sigma 1e-300" "--k-sigma 1e-300 is outside the sane range 1 to 1000" -- \
    "$dltcal" calibrate --points honest-syn.vnl --k-sigma 1e-300
refused "--ransac-px 1e-300" "--ransac-px 1e-300 is outside the sane range 0.001 to 100000" -- \
    "$dltcal" calibrate --points honest-syn.vnl --ransac-px 1e-300

# Item 18: corner levels and missing corners.
awk 'BEGIN { print "# filename x y level"
    for (im = 0; im < 3; im++) for (r = 0; r < 4; r++) for (c = 0; c < 5; c++) {
        X = c * 0.1; Y = r * 0.1; t = 0.3 * (im - 1)
        x = X * cos(t) - 0.2; y = Y - 0.15; z = 1.5 + X * sin(t) + 0.2 * im * Y
        printf "im%d.png %.6f %.6f %s\n", im, 600 * x / z + 320, 600 * y / z + 240, LEVEL } }' \
    LEVEL=1075 > honest-deep.vnl 2> /dev/null || true
awk 'BEGIN { print "# filename x y level" } !/^#/ { print $1, $2, $3, 1075 }' honest-deep.vnl > honest-l1075.vnl
expect "a level of 1075 is refused by line" 2 "honest-l1075.vnl:2: level 1075 is above 100" -- \
    "$dltcal" calibrate --corners-cache honest-l1075.vnl --object-spacing 0.1 --object-width-n 5 \
    --object-height-n 4 --imagersize 640 480
awk '!/^#/ { print $1, "-", "-", 0; next } 1' honest-l1075.vnl > honest-missing.vnl
expect "every corner missing is named" 2 "every corner is missing" -- \
    "$dltcal" calibrate --corners-cache honest-missing.vnl --object-spacing 0.1 --object-width-n 5 \
    --object-height-n 4 --imagersize 640 480
check "every corner missing does not say 'NULL pointer'" sh -c "! grep -q NULL '$tmp/err'"
awk '!/^#/ { $4 = ($1 == "im0.png") ? 0 : 8 } 1' honest-l1075.vnl > honest-l08.vnl
"$dltcal" calibrate --corners-cache honest-l08.vnl --object-spacing 0.1 --object-width-n 5 \
    --object-height-n 4 --imagersize 640 480 > /dev/null 2> "$tmp/err"
check "levels 0 and 8 do not say 'too few points'" sh -c "! grep -q 'too few points' '$tmp/err'"

# Item 20: decompose at any scale, calibrate over the world's documented range.
for s in 1e-300 1e-110 1e110 1e300; do
    echo "1000 0 320 100 0 1000 240 200 0 0 1 5" |
        awk -v s=$s '{ for (k = 1; k <= 12; k++) printf "%.17g ", $k * s; print "" }' > honest-p.txt
    expect "decompose P times $s" 0 EMPTY -- "$dltcal" decompose honest-p.txt
    check "decompose P times $s: fx 1000" awk '$1 == "chosen" { ok = ($2 - 1000) ^ 2 <= 1e-18 * 1e6 }
        END { exit !ok }' out
done
for s in 1e-135 1e135; do
    awk -v s=$s 'NR > 1 { $2 *= s; $3 *= s; $4 *= s; $2 = sprintf("%.17g", $2) } 1' \
        honest-syn.vnl > honest-scaled.vnl
    for opts in "" "--keep-outliers" "--no-refine" "--lensmodel LENSMODEL_OPENCV4"; do
        # shellcheck disable=SC2086
        expect "calibrate a world scaled by $s ('$opts')" 0 EMPTY -- \
            "$dltcal" calibrate --points honest-scaled.vnl $opts
    done
done
awk 'NR > 1 { $2 *= 1e-145; $3 *= 1e-145; $4 *= 1e-145 } 1' honest-syn.vnl > honest-tiny.vnl
expect "a world of spread 1e-145 is refused, not solved wrongly" 1 "out of range" -- \
    "$dltcal" calibrate --points honest-tiny.vnl
check "a world of spread 1e-145: status invalid" all_status out invalid
# export into a folder that is not there names it and how to make it
# (COLMAP's sparse/cameras.txt); import makes its --outdir.
"$dltcal" calibrate --points honest-syn.vnl --imagersize 640 480 -o honest-x.cameramodel \
    > /dev/null 2>&1
expect "export -o into a missing folder names it" 2 \
    "there is no folder nosuch/sparse \(make it first: mkdir -p nosuch/sparse\)" -- \
    "$dltcal" export --format colmap honest-x.cameramodel -o nosuch/sparse/cameras.txt
check "export into a missing folder makes nothing" sh -c '! [ -e nosuch ]'
"$dltcal" export --format opencv honest-x.cameramodel -o honest-x.yml 2> /dev/null
expect "import makes its --outdir" 0 EMPTY -- \
    "$dltcal" import --format opencv honest-x.yml --outdir new-dir
check "import wrote into the folder it made" test -s new-dir/honest-x.cameramodel
exit $failed
