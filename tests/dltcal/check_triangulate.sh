#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_triangulate.sh BUILD: dltcal triangulate on hostile tracks and
# cameras. A malformed track is refused at its line, never crashes; a
# point keeps its number and a frame its row; a camera the core refuses is
# named before anything is printed (exit 2); memory and output grow with
# the observations; no output destroys an input; the outputs are written
# all or none. Each line says the class of hostile input in brackets.
set -u
build=${1:-build}
dltcal=$(cd "$build" && pwd)/dltcal
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
ok() { echo "ok   triangulate: $1"; }
fail() { echo "FAIL triangulate: $1"; failed=1; }
cd "$tmp" || exit 1

# expect NAME STATUS PATTERN -- COMMAND...: the exit status and stderr
# (grep -E; EMPTY: nothing), stdout in out.
expect() {
    name=$1 want=$2 pattern=$3
    shift 4
    "$@" > out 2> err
    got=$?
    if [ "$pattern" = EMPTY ]; then
        [ -s err ] && matched=false || matched=true
    elif grep -Eq -- "$pattern" err; then
        matched=true
    else
        matched=false
    fi
    if [ "$got" -eq "$want" ] && $matched; then
        ok "$name"
    else
        fail "$name: exit $got (wanted $want): $(head -c 600 err)"
    fi
}

# Two cameras 1 apart, both 5 in front of the points (fx 1000): as DLT
# coefficients and as mrcal models.
awk 'BEGIN { f = 1000; c = 640; d = 480; z = 5
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", f / z, f / z, 0, 0, c / z, c / z, c, (-f + 5 * c) / z
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", 0, 0, f / z, f / z, d / z, d / z, d, d
    printf "%.17g,%.17g\n%.17g,%.17g\n%.17g,%.17g\n", 0, 0, 0, 0, 1 / z, 1 / z }' > rig.csv
for k in 1 2; do
    printf "{ 'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1000, 1000, 640, 480],\n" > cam$k.cameramodel
    printf "  'extrinsics': [0, 0, 0, %d, 0, 5], 'imagersize': [1280, 960] }\n" $((1 - k)) >> cam$k.cameramodel
done
# project FRAME POINT X Y Z: the vnlog rows of both cameras
project() {
    awk -v f="$1" -v p="$2" -v X="$3" -v Y="$4" -v Z="$5" 'BEGIN {
        for (k = 1; k <= 2; k++) printf "%d %d %d %.9f %.9f\n", f, p, k,
            1000 * (X - (k - 1)) / (Z + 5) + 640, 1000 * Y / (Z + 5) + 480 }'
}
{ echo "# frame point camera u v"; project 1 1 0.1 0.2 0.3; project 1 2 -0.2 0.1 0.5
  project 3 2 0.3 -0.1 0.2; } > t.vnl

# --- [tracks] issue 22, item 2: '-' crashed the reader ------------------
{ cat t.vnl; echo "3 1 1 - 480"; echo "3 1 2 700 490"; echo "3 3 1 - -"; } > dash.vnl
expect "[tracks] '-' in u or v is unseen (it crashed the reader)" 0 EMPTY -- \
    "$dltcal" triangulate --dlt rig.csv dash.vnl
if grep -q '^3 1 - - - 1 - - - - - - unseen$' out && [ "$(grep -c ' ok$' out)" = 3 ] &&
        ! grep -q '^3 3 ' out; then
    ok "[tracks] the point with a '-' is 'unseen' (1 camera), one '-' in both no row, the others ok"
else
    fail "[tracks] '-': $(cat out)"
fi
for c in 1 2 3; do
    awk -v c=$c 'NR == 3 { $c = "-" } { print }' t.vnl > dashcol.vnl
    expect "[tracks] '-' in column $c refused at its line" 2 'dashcol.vnl:3: .* is .-.: only u and v' -- \
        "$dltcal" triangulate --dlt rig.csv dashcol.vnl
done

# --- [cameras] issue 22, item 3: a camera the core refuses printed garbage
awk -F, 'NR <= 12 { $2 = "0" } { print $1 "," $2 }' rig.csv > zero.csv
awk -F, 'NR == 5 || NR == 6 || NR == 7 { $2 = "0" } { print $1 "," $2 }' rig.csv > rank2.csv
awk -F, '{ printf "%s,%.17g\n", $1, $2 * 1e-300 }' rig.csv > tiny.csv
sed 's/\[1000, 1000,/[0, 1000,/' cam2.cameramodel > fx0.cameramodel
for case in "zero.csv:column 2" "rank2.csv:column 2" "tiny.csv:column 2"; do
    f=${case%%:*}
    expect "[cameras] --dlt $f: camera 2 named, exit 2" 2 "$f: camera 2 \\(column 2\\):" -- \
        "$dltcal" triangulate --dlt "$f" t.vnl
    [ -s out ] && fail "[cameras] --dlt $f: printed rows: $(head -3 out)"
done
expect "[cameras] --models with fx = 0: the model named, exit 2" 2 'fx0.cameramodel: not a camera' -- \
    "$dltcal" triangulate --models cam1.cameramodel,fx0.cameramodel t.vnl
[ -s out ] && fail "[cameras] fx = 0: printed rows: $(head -3 out)"
expect "[cameras] --models: the good rig triangulates" 0 EMPTY -- \
    "$dltcal" triangulate --models cam1.cameramodel,cam2.cameramodel t.vnl
[ "$(grep -c ' ok$' out)" = 3 ] || fail "[cameras] --models: $(cat out)"

# --- [tracks] issue 22, items 4, 5, 14: xypts.csv -------------------------
printf 'pt7_cam1_X,pt7_cam1_Y,pt7_cam2_X,pt7_cam2_Y\n' > pt7.csv
tail -n +2 t.vnl | awk '$1 == 1 && $2 == 1 { printf "%s%s,%s", $3 == 1 ? "" : ",", $4, $5 }
                         END { print "" }' >> pt7.csv
expect "[tracks] xypts.csv with only pt7" 0 EMPTY -- "$dltcal" triangulate --dlt rig.csv pt7.csv
if awk '$1 == 1 && $2 == 7 && ($3 - 0.1) ^ 2 < 1e-18 { f = 1 } END { exit !f }' out; then
    ok "[tracks] a file holding only pt7 gives point 7 (it gave point 1)"
else
    fail "[tracks] pt7: $(cat out)"
fi
printf 'pt1_cam1_X,pt1_cam1_X,pt1_cam2_X,pt1_cam2_Y\n1,2,3,4\n' > dup.csv
expect "[tracks] a column given twice refused by name (it was taken)" 2 \
    'dup.csv:1: columns 1 and 2 are both point 1 camera 1.s X' -- \
    "$dltcal" triangulate --dlt rig.csv dup.csv
{ head -1 pt7.csv; tail -1 pt7.csv; echo; tail -1 pt7.csv | sed 's/,[^,]*$/,oops/'; } > lines.csv
expect "[tracks] a row after a blank line named at its line" 2 'lines.csv:4: a row after the blank line 3' -- \
    "$dltcal" triangulate --dlt rig.csv lines.csv
{ head -1 pt7.csv; tail -1 pt7.csv; tail -1 pt7.csv | sed 's/,[^,]*$/,oops/'; } > lines.csv
expect "[tracks] a bad field named at its line (it was one off)" 2 'lines.csv:3: field 4' -- \
    "$dltcal" triangulate --dlt rig.csv lines.csv

# --- [outputs] issue 22, items 9, 11, 15 -----------------------------------
expect "[outputs] --xyzpts of frames 1 and 3" 0 EMPTY -- \
    "$dltcal" triangulate --dlt rig.csv --xyzpts xyzpts.csv t.vnl
if [ "$(wc -l < xyzpts.csv)" = 4 ] && sed -n 3p xyzpts.csv | grep -qx 'NaN,NaN,NaN,NaN,NaN,NaN' &&
        [ "$(wc -l < xyzres.csv)" = 4 ]; then
    ok "[outputs] xyzpts.csv and xyzres.csv: frame 2 a row of NaN (frames 1 and 3 were rows 1 and 2)"
else
    fail "[outputs] xyzpts.csv rows: $(cat xyzpts.csv)"
fi
expect "[outputs] --xyzpts - refused (it wrote CSV into the vnlog and a file '--xyzres.csv')" 2 \
    'xyzpts -: standard output holds the vnlog' -- "$dltcal" triangulate --dlt rig.csv --xyzpts - t.vnl
[ -e ./--xyzres.csv ] && fail "[outputs] --xyzpts - made ./--xyzres.csv"
rm -f a_xyzpts.csv
mkdir ro && ln -s ro/missing/x a_xyzres.csv
expect "[outputs] xyzres.csv that cannot be written" 2 'a_xyzres.csv' -- \
    "$dltcal" triangulate --dlt rig.csv --xyzpts a_xyzpts.csv t.vnl
if [ ! -e a_xyzpts.csv ] && [ ! -s out ]; then
    ok "[outputs] ... leaves no xyzpts.csv and prints no rows (xyzpts.csv was written, exit 2)"
else
    fail "[outputs] xyzres failed, yet: $(ls; head -2 out)"
fi
expect "[outputs] a full standard output" 2 'standard output' -- \
    sh -c "'$dltcal' triangulate --dlt rig.csv --xyzpts full_xyzpts.csv t.vnl > /dev/full"
[ -e full_xyzpts.csv ] && fail "[outputs] stdout full, yet xyzpts.csv written"

# --- [outputs] issue 22, item 7: an output naming an input ----------------
cp t.vnl keep.vnl
ln keep.vnl hard.vnl
for o in keep.vnl ./keep.vnl hard.vnl rig.csv; do
    expect "[outputs] --xyzpts $o (an input) refused before anything" 2 'are the same file' -- \
        "$dltcal" triangulate --dlt rig.csv --xyzpts "$o" keep.vnl
    cmp -s keep.vnl t.vnl || fail "[outputs] --xyzpts $o changed the tracks"
done
cp t.vnl keep_xyzres.csv
expect "[outputs] --xyzpts whose xyzres.csv is the tracks refused" 2 'are the same file' -- \
    "$dltcal" triangulate --dlt rig.csv --xyzpts keep_xyzpts.csv keep_xyzres.csv
cmp -s keep_xyzres.csv t.vnl || fail "[outputs] the xyzres.csv that was the tracks changed"
expect "[outputs] --xyzpts naming a model" 2 'are the same file' -- \
    "$dltcal" triangulate --models cam1.cameramodel,cam2.cameramodel --xyzpts cam2.cameramodel t.vnl

# --- [resources] issue 22, item 10: 5000 (frame i, point i) pairs ---------
awk 'BEGIN { print "# frame point camera u v"
    for (i = 1; i <= 5000; i++) { X = (i % 7) / 10; Y = (i % 5) / 10; Z = (i % 3) / 10
        for (k = 1; k <= 2; k++) printf "%d %d %d %.9f %.9f\n", i, i, k,
            1000 * (X - (k - 1)) / (Z + 5) + 640, 1000 * Y / (Z + 5) + 480 } }' > diag.vnl
limit="ulimit -v 1000000"
ldd "$dltcal" 2>/dev/null | grep -q 'lib[at]san' && limit=:
($limit; "$dltcal" triangulate --dlt rig.csv --jobs 2 diag.vnl > out 2> err)
st=$?
if [ $st = 0 ] && [ "$(grep -c ' ok$' out)" = 5000 ] && [ "$(wc -l < out)" = 5001 ]; then
    ok "[resources] 5000 (frame i, point i) pairs: 5000 rows in under 1 GB (6.7 GB and 25 M rows)"
else
    fail "[resources] 5000 pairs (exit $st): $(head -c 300 err) $(wc -l < out) rows"
fi
expect "[resources] ... and their xyzpts.csv (25 M cells of NaN) refused by name" 2 \
    'frames 1 to 5000 x 5000 points.*mostly empty' -- \
    "$dltcal" triangulate --dlt rig.csv --xyzpts diag_xyzpts.csv diag.vnl
[ -e diag_xyzpts.csv ] || [ -s out ] && fail "[resources] the refused xyzpts.csv: $(ls diag*; head -2 out)"
# --- [tracks] DeepLabCut's CSV, a file per camera ------------------------
# dlc K: camera K's file: nose (likelihood 0.9, 0.3 in frame 1) and a
# tail whose name holds an escape sequence (for the ## lines).
dlc() {
    printf 'scorer,s,s,s,s,s,s\nbodyparts,nose,nose,nose,"t\033[2Jail","t\033[2Jail","t\033[2Jail"\n'
    printf 'coords,x,y,likelihood,x,y,likelihood\n'
    awk -v k="$1" 'BEGIN { for (f = 0; f < 3; f++) {
        X = 0.1 * f; Y = 0.2; Z = 0.3
        printf "%d,%.9f,%.9f,%s", f, 1000 * (X - (k - 1)) / (Z + 5) + 640, 1000 * Y / (Z + 5) + 480,
               f == 1 ? "0.3" : "0.9"
        X = -0.2; Y = 0.1 * f; Z = 0.5
        printf ",%.9f,%.9f,0.95\n", 1000 * (X - (k - 1)) / (Z + 5) + 640, 1000 * Y / (Z + 5) + 480 } }'
}
dlc 1 > c1.csv
dlc 2 > c2.csv
expect "[tracks] DeepLabCut's CSV of two cameras" 0 EMPTY -- \
    "$dltcal" triangulate --dlt rig.csv --min-likelihood 0.5 c1.csv c2.csv
if [ "$(grep -c ' ok$' out)" = 5 ] && ! grep -q '^1 1 ' out && grep -qx '## point 1: nose' out &&
        grep -qx '## point 2: t\\x1b\[2Jail' out; then
    ok "[tracks] ... 5 points ok, nose below 0.5 unseen, the names in ## lines, controls shown as \\xNN"
else
    fail "[tracks] DeepLabCut: $(cat out)"
fi
expect "[tracks] DeepLabCut: a file per camera, counted" 2 '1 TRACKS files for 2|3 TRACKS files for 2' -- \
    "$dltcal" triangulate --dlt rig.csv c1.csv c2.csv c1.csv
expect "[tracks] DeepLabCut: one file alone says what it is" 2 "c1.csv:1: DeepLabCut's CSV holds one camera's" -- \
    "$dltcal" triangulate --dlt rig.csv c1.csv
expect "[tracks] --min-likelihood without DeepLabCut's files" 2 'min-likelihood is for DeepLabCut' -- \
    "$dltcal" triangulate --dlt rig.csv --min-likelihood 0.5 t.vnl
expect "[tracks] --min-likelihood 2 refused" 2 'a likelihood is 0 to 1' -- \
    "$dltcal" triangulate --dlt rig.csv --min-likelihood 2 c1.csv c2.csv
expect "[tracks] DeepLabCut: standard input twice" 2 "both '-'" -- \
    "$dltcal" triangulate --dlt rig.csv - - < c1.csv
sed '2s/"t/"t\
/g' c1.csv > newline.csv
expect "[tracks] DeepLabCut: a line break inside a name refused at its line" 2 'newline.csv:2: a quoted field does not close' -- \
    "$dltcal" triangulate --dlt rig.csv newline.csv c2.csv
sed '4s/^0,/labeled-data\/v\/img0.png,/' c1.csv > lab.csv
expect "[tracks] DeepLabCut's labelled data (by image) refused at the row" 2 'lab.csv:4: the frame .labeled-data' -- \
    "$dltcal" triangulate --dlt rig.csv lab.csv c2.csv
exit $failed
