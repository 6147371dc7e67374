#!/bin/sh
# check_cli.sh BUILD: the dltcal command on bad input: each is named (file,
# line, point), exits non-zero, and leaves no half-written output.
set -u
build=${1:-build}
dltcal=$(cd "$build" && pwd)/dltcal
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0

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
expect "a P with 11 numbers" 2 "p11.txt: 11 numbers: a 3x4 P has 12" -- \
    "$dltcal" decompose p11.txt
printf '1 0 0 0\n0 1 0 0\n1 1 0 5\n' > singular.txt
expect "a singular P" 2 "singular" -- "$dltcal" decompose singular.txt

# Correspondences of a cube seen by a camera, one image with no file.
awk 'BEGIN { print "# image X Y Z u v";
  for (i = 0; i < 27; i++) { x = i % 3; y = int(i / 3) % 3; z = int(i / 9);
    zc = z + 4; printf "cam.png %d %d %d %.12f %.12f\n", x, y, z,
      800 * (x - 1) / zc + 320, 800 * (y - 1) / zc + 240 } }' > cube.vnl
expect "no image size" 1 "cam.png: no image size.*--imagersize" -- \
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
expect "an output that cannot be written" 1 "cannot" -- \
    "$dltcal" calibrate --points cube.vnl --imagersize 640 480 -o blocked/sub/m.cameramodel
cmp -s model.cameramodel before.cameramodel || { echo "FAIL cli: a model changed"; failed=1; }

# project: a bad row later on leaves nothing on stdout.
printf '# X Y Z\n0 0 0\n1 1 oops\n' > badpts.vnl
expect "project: a bad row" 2 "badpts.vnl:3: column 'Z'" -- \
    "$dltcal" project model.cameramodel badpts.vnl
[ -s out ] && { echo "FAIL cli: project printed part of its output"; failed=1; }
expect "an unknown option" 2 "unknown" -- "$dltcal" calibrate --frobnicate
expect "an unknown command" 2 "unknown command" -- "$dltcal" frobnicate
for sub in detect points calibrate decompose project; do
    expect "$sub --help" 0 EMPTY -- "$dltcal" "$sub" --help
    grep -q "^usage: dltcal $sub" out || { echo "FAIL cli: $sub --help"; failed=1; }
done
exit $failed
