#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_hostile.sh BUILD: what the commands do with hostile outputs and
# inputs: a full standard output is an error; -o through a symlink writes
# its target; a FIFO, a device or a directory is refused, never replaced and
# never waited on; detect refuses images too small or too large for the
# detector, by name, and goes on with the rest; a NUL byte in any text input
# and a duplicate key after many others are errors that name file and line.
set -u
build=${1:-build}
dltcal=$build/dltcal
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
ok() { echo "ok   hostile: $1"; }
fail() { echo "FAIL hostile: $1"; failed=1; }

# A cube's corners and their pixels for a camera at z = -5 (fx 1000).
awk 'BEGIN { print "# image X Y Z u v"
    for (i = 0; i < 27; i++) { x = i % 3; y = int(i / 3) % 3; z = int(i / 9)
        printf "cam0.pgm %d %d %d %.12f %.12f\n", x, y, z,
               1000 * x / (z + 5) + 640, 1000 * y / (z + 5) + 480 } }' > "$tmp/pts.vnl"
echo '1000 0 320 0 0 1000 240 0 0 0 1 5' > "$tmp/p.txt"

# 1. A full standard output fails the command, with a message.
for cmd in "decompose $tmp/p.txt" "calibrate --points $tmp/pts.vnl --imagersize 1280 960" \
           "triangulate --help"; do
    # shellcheck disable=SC2086
    if $dltcal $cmd > /dev/full 2> "$tmp/err"; then
        fail "dltcal $cmd > /dev/full exits 0"
    elif grep -q 'cannot write the standard output' "$tmp/err"; then
        ok "dltcal ${cmd%% *} > /dev/full: non-zero exit, named"
    else
        fail "dltcal $cmd > /dev/full: $(cat "$tmp/err")"
    fi
done

# 2. -o through a symlink: the target is written, the link kept.
mkdir "$tmp/real"
ln -s real/m.cameramodel "$tmp/link.cameramodel"
if $dltcal calibrate --points "$tmp/pts.vnl" --imagersize 1280 960 \
        -o "$tmp/link.cameramodel" > /dev/null 2> "$tmp/err" &&
        [ -L "$tmp/link.cameramodel" ] && [ -f "$tmp/real/m.cameramodel" ] &&
        grep -q lensmodel "$tmp/real/m.cameramodel"; then
    ok "-o through a dangling symlink writes its target and keeps the link"
else
    fail "-o through a symlink: $(cat "$tmp/err"; ls -la "$tmp" "$tmp/real")"
fi
if ls -a "$tmp" "$tmp/real" | grep -q dltcal-tmp; then
    fail "a temporary file was left behind"
else
    ok "no temporary file left behind"
fi

# 3. A FIFO, a device, a directory: refused, unchanged, no waiting. The
#    device is a null device made here (never the system's /dev/null: a
#    broken build, or a mutant of make mutants, would replace it), when
#    mknod may make one.
mkfifo "$tmp/fifo"
dev=
if mknod "$tmp/null" c 1 3 2> /dev/null; then
    dev=$tmp/null
else
    echo "SKIP hostile: -o onto a device node: mknod is not allowed here (not root)"
fi
for target in "$tmp/fifo" $dev "$tmp/real"; do
    if timeout 20 $dltcal calibrate --points "$tmp/pts.vnl" --imagersize 1280 960 \
            -o "$target" > "$tmp/out" 2> "$tmp/err"; then
        fail "-o $target accepted"
    elif [ $? -eq 124 ]; then
        fail "-o $target hangs"
    elif grep -q 'replace it' "$tmp/err"; then
        ok "-o $target refused, named"
    else
        fail "-o $target: $(cat "$tmp/err")"
    fi
done
[ -p "$tmp/fifo" ] && { [ -z "$dev" ] || [ -c "$dev" ]; } && [ -d "$tmp/real" ] &&
    ok "the FIFO, the device node and the directory are still what they were" ||
    fail "an output replaced a FIFO, a device or a directory"

# 4. An image name that is a FIFO: calibrate --outdir does not wait on it.
cp "$tmp/pts.vnl" "$tmp/fifo_pts.vnl"
sed -i "s|cam0.pgm|$tmp/fifo|" "$tmp/fifo_pts.vnl"
timeout 20 $dltcal calibrate --points "$tmp/fifo_pts.vnl" --outdir "$tmp/models" \
    > /dev/null 2> "$tmp/err"
st=$?
if [ $st -ne 124 ] && grep -q 'not a regular file' "$tmp/err"; then
    ok "calibrate --outdir: an image that is a FIFO is named, not waited on (exit $st)"
else
    fail "calibrate with a FIFO image (exit $st): $(cat "$tmp/err")"
fi

# 5. detect: too small, too large (refused from the header: no 10 GB
#    allocation under a 2 GB limit), a FIFO; the good image still done.
printf 'P5\n1 1\n255\n\200' > "$tmp/one.pgm"
printf 'P5\n100000 100000\n255\n' > "$tmp/huge.pgm"
awk 'BEGIN { printf "P5\n64 64\n255\n"; for (i = 0; i < 4096; i++) printf "%c", 128 }' \
    > "$tmp/grey.pgm"
# (the sanitizers' allocators need far more address space than the limit)
limit="ulimit -v 2000000"
ldd "$dltcal" 2>/dev/null | grep -q 'lib[at]san' && limit=:
($limit; timeout 60 $dltcal detect "$tmp/one.pgm" "$tmp/huge.pgm" "$tmp/fifo" \
    "$tmp/grey.pgm" > "$tmp/out" 2> "$tmp/err")
st=$?
if [ $st -eq 1 ] && grep -q 'one.pgm: 1 x 1 pixels: too small' "$tmp/err" &&
        grep -q 'huge.pgm: 100000 x 100000 pixels: more than' "$tmp/err" &&
        grep -q 'fifo: not a regular file' "$tmp/err" &&
        grep -q "grey.pgm 0 " "$tmp/out"; then
    ok "detect: too small, too large and FIFO images named, the others detected (exit 1)"
else
    fail "detect on bad images (exit $st): $(cat "$tmp/err" "$tmp/out")"
fi
for d in 480 4.5; do
    $dltcal detect --decimate $d "$tmp/grey.pgm" > /dev/null 2> "$tmp/err"
    st=$?
    if [ $st -eq 1 ] && grep -q 'after the decimation' "$tmp/err"; then
        ok "detect --decimate $d on a 64 px image: too small, named"
    else
        fail "detect --decimate $d (exit $st): $(cat "$tmp/err")"
    fi
done
if $dltcal detect --threads 100000 "$tmp/grey.pgm" > /dev/null 2> "$tmp/err"; then
    fail "detect --threads 100000 accepted"
elif grep -q 'threads must be 0 to 256' "$tmp/err"; then
    ok "detect --threads 100000 refused with the range"
else
    fail "detect --threads 100000: $(cat "$tmp/err")"
fi
# 6. A NUL byte in a number, in every reader; a duplicate key after 70.
model="{ 'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1000, 1000, 320, 240],
 'extrinsics': [0, 0, 0, 0, 0, 0], 'imagersize': [640, 480] }"
printf '%s\n' "$model" > "$tmp/good.cameramodel"
printf '%s\n' "$model" | sed 's/1000, 320/106\x007, 320/' > "$tmp/nul.cameramodel"
printf '# X Y Z\n0 0 5\0001\n' > "$tmp/nul.vnl"
{ echo "{ 'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1000, 1000, 320, 240],"
  i=0; while [ $i -lt 70 ]; do echo "'k$i': $i,"; i=$((i + 1)); done
  echo "'extrinsics': [0, 0, 0, 0, 0, 0], 'imagersize': [640, 480],"
  echo "'lensmodel': 'LENSMODEL_OPENCV4' }"; } > "$tmp/dup.cameramodel"
for case in "nul.cameramodel $tmp/pts.vnl:nul.cameramodel:1: a NUL byte" \
            "good.cameramodel $tmp/nul.vnl:nul.vnl:2: a NUL byte" \
            "dup.cameramodel $tmp/pts.vnl:dup.cameramodel:73: a duplicate key: lensmodel"; do
    args=${case%%:*} want=${case#*:}
    # shellcheck disable=SC2086
    set -- $args
    $dltcal project "$tmp/$1" "$2" > "$tmp/out" 2> "$tmp/err"
    st=$?
    if [ $st -eq 2 ] && grep -q "$want" "$tmp/err" && [ ! -s "$tmp/out" ]; then
        ok "project: $want (exit 2, nothing printed)"
    else
        fail "project $args (exit $st): $(cat "$tmp/err")"
    fi
done
# 7. What mrcal's reader reads, dltcal reads: string prefixes, adjacent
#    strings, triple quotes, 1_000, backslash continuations.
cat > "$tmp/python.cameramodel" <<'M'
{
    u'lensmodel': r"LENSMODEL_" 'OPENCV4',
    'intrinsics': [1_000, 1_000.5, 3_20, 240, -0.1, 0.0_1, 0, 0],
    '''extrinsics''': [0, 0, 0, \
                     0.5, 0, 1],
    "imagersize": [640, 480],
}
M
printf '# X Y Z\n0.25 0.5 4\n' > "$tmp/one.vnl"
got=$($dltcal project "$tmp/python.cameramodel" "$tmp/one.vnl" 2> "$tmp/err" | tail -1)
want=$(/usr/bin/python3 -c "
import mrcal, numpy as np
m = mrcal.cameramodel('$tmp/python.cameramodel')
q = mrcal.project(mrcal.transform_point_rt(m.extrinsics_rt_fromref(), np.array([0.25, 0.5, 4.])),
                  *m.intrinsics())
print('%.9f %.9f' % tuple(q))" 2>&1)
got=$(echo "$got" | awk '{ printf "%.9f %.9f", $4, $5 }')
if [ -n "$got" ] && [ "$got" = "$want" ]; then
    ok "a model with Python's string prefixes, triple quotes, 1_000, \\: $got as mrcal"
else
    fail "the Python-style model: dltcal '$got', mrcal '$want' $(cat "$tmp/err")"
fi
printf "{ 'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1_, 1, 1, 1],\n 'extrinsics': [0,0,0,0,0,0], 'imagersize': [1, 1] }" > "$tmp/under.cameramodel"
$dltcal project "$tmp/under.cameramodel" "$tmp/one.vnl" > /dev/null 2> "$tmp/err"
if grep -q 'under.cameramodel:1: an underscore not between two digits' "$tmp/err"; then
    ok "1_ (an underscore at the end) is named"
else
    fail "1_: $(cat "$tmp/err")"
fi
# 8. Splined models mrcal would abort on (or count with an int overflow)
#    are refused by name before mrcal sees them.
for cfg in "order=3_Nx=3_Ny=10_fov_x_deg=100:64:order 2 or 3, Nx and Ny of 4" \
           "order=4_Nx=10_Ny=10_fov_x_deg=100:204:order 2 or 3, Nx and Ny of 4" \
           "order=3_Nx=65535_Ny=65535_fov_x_deg=100:8:needs 8589672454 intrinsics"; do
    c=${cfg%%:*} rest=${cfg#*:}; n=${rest%%:*} want=${rest#*:}
    ones=$(awk -v n="$n" 'BEGIN { for (i = 0; i < n; i++) printf "%s1", i ? "," : "" }')
    printf "{'lensmodel': 'LENSMODEL_SPLINED_STEREOGRAPHIC_%s', 'intrinsics': [%s],\n 'extrinsics': [0,0,0,0,0,0], 'imagersize': [640,480]}\n" "$c" "$ones" > "$tmp/sp.cameramodel"
    $dltcal project "$tmp/sp.cameramodel" "$tmp/one.vnl" > /dev/null 2> "$tmp/err"
    st=$?
    if [ $st -eq 2 ] && grep -q "$want" "$tmp/err"; then
        ok "project: a splined $c model refused: $want"
    else
        fail "project with splined $c (exit $st): $(cat "$tmp/err")"
    fi
done
# 9. The core refuses: each command that calls it says why, prints no
#    number it did not compute, and exits as its manual says (issue 22,
#    rule 2; triangulate's cameras are in check_triangulate.sh).
#    Mismatched correspondences: the cube's pixels in reverse order.
awk 'NR == 1 { print; next } { l[NR] = $0 } END { for (i = 2; i <= NR; i++) {
        split(l[i], a, " "); split(l[NR + 2 - i], b, " ")
        print a[1], a[2], a[3], a[4], b[5], b[6] } }' "$tmp/pts.vnl" > "$tmp/mismatched.vnl"
for extra in "" "--no-refine"; do
    # shellcheck disable=SC2086
    $dltcal calibrate --points "$tmp/mismatched.vnl" --imagersize 1280 960 $extra \
        > "$tmp/out" 2> "$tmp/err"
    st=$?
    row=$(tail -1 "$tmp/out")
    if [ $st = 1 ] && ! echo "$row" | grep -q ' ok$' &&
            [ "$(echo "$row" | awk '{ for (k = 4; k < NF - 1; k++) if ($k != "-") n++; print n + 0 }')" = 0 ] &&
            ! grep -q 'too few points\| 0 of [0-9]* points behind' "$tmp/err"; then
        ok "calibrate $extra on mismatched correspondences: exit 1, '$(echo "$row" | awk '{ print $NF }')', no number, a true message"
    else
        fail "calibrate $extra on mismatched correspondences (exit $st): $row $(cat "$tmp/err")"
    fi
done
printf '0 0 0 0 0 0 0 0 0 0 0 0\n' > "$tmp/zero.txt"
$dltcal decompose "$tmp/zero.txt" > "$tmp/out" 2> "$tmp/err"
st=$?
if [ $st = 2 ] && [ ! -s "$tmp/out" ] && grep -q 'zero.txt: the left 3x3 block of P is singular' "$tmp/err"; then
    ok "decompose of a singular P: named, nothing printed, exit 2"
else
    fail "decompose of a singular P (exit $st): $(cat "$tmp/out" "$tmp/err")"
fi
printf '1,0\n0,0\n0,0\n0,0\n0,0\n1,0\n0,0\n0,0\n0,0\n0,0\n0.1,0\n' > "$tmp/dz.csv"
$dltcal decompose --dlt "$tmp/dz.csv" --imagersize 1280 960 --outdir "$tmp/dz" > "$tmp/out" 2> "$tmp/err"
st=$?
if [ $st = 1 ] && grep -q '^2 - - - - - - - singular$' "$tmp/out" && [ ! -e "$tmp/dz/camera2.cameramodel" ] &&
        [ -f "$tmp/dz/camera1.cameramodel" ] && grep -q 'camera 2: the left 3x3 block' "$tmp/err"; then
    ok "decompose --dlt with an all-zero column: camera 2 singular, no model, no number, exit 1"
else
    fail "decompose --dlt with a zero column (exit $st): $(cat "$tmp/out" "$tmp/err")"
fi
printf '# X Y Z\n0 0 1\n0 0 -6\n' | $dltcal project "$tmp/good.cameramodel" - > "$tmp/out" 2> "$tmp/err"
if grep -q '^0 0 -6 - -$' "$tmp/out" && grep -q '1 point on or behind the camera' "$tmp/err"; then
    ok "project: a point behind the camera is '-', said"
else
    fail "project behind the camera: $(cat "$tmp/out" "$tmp/err")"
fi
# 10. What the command prints of argv reaches the terminal quoted.
$dltcal "$(printf 'cmd\033[2J')" 2> "$tmp/err"
if grep -q "unknown command 'cmd\\\\x1b\[2J'" "$tmp/err" && ! grep -q "$(printf '\033')" "$tmp/err"; then
    ok "an unknown command with an escape sequence is shown as \\x1b"
else
    fail "an unknown command's name: $(od -c "$tmp/err" | head -3)"
fi
exit $failed
