#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_outputs.sh BUILD: every subcommand's outputs against its inputs
# and each other (cli_files_check): one that is an input or another output
# (the same file, through a path spelled otherwise, a hard link or a
# symlink) is refused before anything is computed, the inputs unchanged;
# every --outdir follows one rule ('' refused, made when missing); the
# outputs of one command are written together or not at all, the message
# saying which output failed; a file replaced keeps its mode. Each line
# says the class of hostile input in brackets.
set -u
build=${1:-build}
dltcal=$(cd "$build" && pwd)/dltcal
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
ok() { echo "ok   outputs: $1"; }
fail() { echo "FAIL outputs: $1"; failed=1; }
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
# same FILE COPY: FILE unchanged since COPY was made of it.
same() { cmp -s "$1" "$2" || fail "$1 changed"; }

# A cube's corners and their pixels for a camera at z = -5 (fx 1000),
# for two images.
awk 'BEGIN { print "# image X Y Z u v"
    for (c = 0; c < 2; c++) for (i = 0; i < 27; i++) { x = i % 3; y = int(i / 3) % 3; z = int(i / 9)
        printf "cam%d.pgm %d %d %d %.12f %.12f\n", c, x, y, z,
               1000 * (x + c) / (z + 5) + 640, 1000 * y / (z + 5) + 480 } }' > pts.vnl
cp pts.vnl pts.keep
awk 'NR == 1 || /^cam0/' pts.vnl > one.vnl
cp one.vnl one.keep

# --- [outputs] issue 22, item 7: an output naming an input ----------------
ln pts.vnl hard.vnl
ln -s pts.vnl soft.vnl
for o in "-o ./one.vnl:one.vnl" "--residuals pts.vnl:pts.vnl" "--outliers hard.vnl:pts.vnl" \
         "--dlt soft.vnl:pts.vnl"; do
    opt=${o%:*} in=${o##*:}
    # shellcheck disable=SC2086
    expect "[outputs] calibrate $opt (the points) refused" 2 'are the same file' -- \
        "$dltcal" calibrate --points "$in" --imagersize 1280 960 $opt
done
same pts.vnl pts.keep
same one.vnl one.keep
expect "[outputs] calibrate --residuals and --outliers one file refused" 2 \
    'r.vnl and --[a-z]* r.vnl are the same file' -- \
    "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 --outliers r.vnl --residuals r.vnl
[ -e r.vnl ] && fail "[outputs] r.vnl was written"
mkdir models
cp pts.vnl models/cam0.cameramodel
expect "[outputs] calibrate --outdir whose model is the points refused" 2 'same file' -- \
    "$dltcal" calibrate --points models/cam0.cameramodel --imagersize 1280 960 --outdir models
same models/cam0.cameramodel pts.keep
expect "[outputs] calibrate -o - beside the summary refused" 2 "both '-'" -- \
    "$dltcal" calibrate --points one.vnl --imagersize 1280 960 -o -
expect "[outputs] calibrate writes its models" 0 EMPTY -- \
    "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 --outdir m
cp m/cam0.cameramodel cam0.keep
for fmt in opencv ros anipose; do
    expect "[outputs] export --format $fmt -o MODEL refused" 2 'are the same file' -- \
        "$dltcal" export --format $fmt m/cam0.cameramodel -o m/cam0.cameramodel
done
same m/cam0.cameramodel cam0.keep
"$dltcal" export --format opencv m/cam0.cameramodel -o cam.cameramodel > /dev/null 2>&1
cp cam.cameramodel cam.keep
expect "[outputs] import of cam.cameramodel (an OpenCV file) onto itself refused" 2 'same file' -- \
    "$dltcal" import --format opencv cam.cameramodel
same cam.cameramodel cam.keep
printf '1000 0 640 0 0 1000 480 0 0 0 1 5\n' > p.txt
"$dltcal" calibrate --points one.vnl --imagersize 1280 960 --dlt rig.csv > /dev/null 2>&1
cp rig.csv rig.keep
expect "[outputs] decompose --dlt whose model is the coefficients refused" 2 'same file' -- \
    sh -c "cp rig.csv camera1.cameramodel && '$dltcal' decompose --dlt camera1.cameramodel --imagersize 1280 960 --outdir ."
printf '# image point u v du dv error_px weight outlier\ncam0 1 1 1 0.1 0.1 0.1 1 0\n' > res.vnl
ln -s res.vnl res.png
expect "[outputs] plot -o RESIDUALS (through a symlink) refused" 2 'same file' -- \
    "$dltcal" plot residuals res.vnl -o res.png
expect "[outputs] project: standard input twice refused" 2 "both '-'" -- \
    "$dltcal" project - - < m/cam0.cameramodel

# --- [outputs] issue 22, item 8: one rule for every --outdir --------------
expect "[outputs] import --outdir '' refused (it wrote into /)" 2 "outdir '': give a folder" -- \
    "$dltcal" import --format opencv cam.cameramodel --outdir ''
expect "[outputs] calibrate --outdir '' refused" 2 "outdir '': give a folder" -- \
    "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 --outdir ''
expect "[outputs] decompose --outdir '' refused" 2 "outdir '': give a folder" -- \
    "$dltcal" decompose --dlt rig.csv --imagersize 1280 960 --outdir ''
expect "[outputs] import --outdir NEW makes it (it did not)" 0 EMPTY -- \
    "$dltcal" import --format opencv cam.cameramodel --outdir newdir
[ -f newdir/cam.cameramodel ] || fail "[outputs] import --outdir newdir: $(ls newdir)"
expect "[outputs] --outdir a file refused" 2 'outdir p.txt: not a folder' -- \
    "$dltcal" import --format opencv cam.cameramodel --outdir p.txt

# --- [outputs] issue 22, item 15: all or nothing, the message true --------
mkdir blocked
expect "[outputs] calibrate --residuals into a missing folder" 2 \
    'blocked/no/r.vnl: cannot create a file beside it' -- \
    "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 --outdir m2 \
    --residuals blocked/no/r.vnl
if [ -z "$(ls -A m2 2> /dev/null)" ] && ! grep -q 'images* failed' err &&
        grep -q 'no output written' err; then
    ok "[outputs] ... no model written, and no image said to have failed (\"1 of 3 images failed\")"
else
    fail "[outputs] --residuals failed: $(ls m2; cat err)"
fi
ln -s /dev/full full.csv
expect "[outputs] calibrate --dlt a device (/dev/full) refused" 2 'full.csv.*replace it' -- \
    "$dltcal" calibrate --points pts.vnl --imagersize 1280 960 --outdir m3 --dlt full.csv
[ -z "$(ls -A m3 2> /dev/null)" ] || fail "[outputs] --dlt /dev/full, yet models: $(ls m3)"
mkdir colmap && ln -s /nonexistent/x colmap/images.txt
expect "[outputs] export --format colmap, images.txt cannot be written" 2 'images.txt' -- \
    "$dltcal" export --format colmap m/cam0.cameramodel m/cam1.cameramodel -o colmap/cameras.txt
[ -e colmap/cameras.txt ] && fail "[outputs] colmap: cameras.txt written without images.txt"
awk -F, '{ print $1 "," $1 }' rig.csv > two.csv
mkdir dd && ln -s /dev/full dd/camera2.cameramodel
expect "[outputs] decompose --dlt, camera 2's model cannot be written" 2 'no model written' -- \
    "$dltcal" decompose --dlt two.csv --imagersize 1280 960 --outdir dd
[ -e dd/camera1.cameramodel ] && fail "[outputs] decompose: camera1 written alone"
grep -q ' io-error$' out || fail "[outputs] decompose: the rows do not say io-error: $(cat out)"

# --- [outputs] issue 22, item 22: a file replaced keeps its mode ----------
cp cam0.keep private.cameramodel
chmod 600 private.cameramodel
"$dltcal" calibrate --points one.vnl --imagersize 1280 960 -o private.cameramodel > /dev/null 2>&1
mode=$(stat -c %a private.cameramodel)
if [ "$mode" = 600 ] && ! cmp -s private.cameramodel cam0.keep; then
    ok "[outputs] a model replaced keeps its mode 600 (it became 644)"
else
    fail "[outputs] the replaced model's mode: $mode"
fi
exit $failed
