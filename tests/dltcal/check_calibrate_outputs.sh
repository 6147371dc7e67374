#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_calibrate_outputs.sh BUILD: what dltcal calibrate writes besides
# its summary, and what it checks before computing anything: --residuals,
# an input with no correspondences, --mrcal-pixels without detections, a
# model without an image size, model names that repeat, and --imagersize
# over the image's own size.
set -u
dltcal=$(cd "$(dirname "${1:-build}/dltcal")" && pwd)/dltcal
data=$(cd "$(dirname "$0")/.." && pwd)/data
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
failed=0
ok() { echo "ok   calibrate outputs: $1"; }
fail() { echo "FAIL calibrate outputs: $1"; failed=1; }

# A cube's corners seen by a camera at z = -5; point 7 (line 9) moved 9 px.
cube() { # IMAGE
    awk -v img="$1" 'BEGIN { for (i = 0; i < 27; i++) {
        x = i % 3; y = int(i / 3) % 3; z = int(i / 9)
        printf "%s %d %d %d %.12f %.12f\n", img, x, y, z,
               1000 * x / (z + 5) + 640 + (i == 7) * 9, 1000 * y / (z + 5) + 480 } }'
}
{ echo "# image X Y Z u v"; cube cam0.pgm; } > pts.vnl

# 1. --residuals: every point, the outlier marked, du = model - observed.
if $dltcal calibrate --points pts.vnl --imagersize 1280 960 --residuals res.vnl \
        > sum.vnl 2> err &&
        [ "$(grep -vc '^#' res.vnl)" = 27 ] &&
        head -1 res.vnl | grep -qx '# image point u v du dv error_px weight outlier' &&
        awk '$2 == "line9" { exit !($9 == 1 && $5 + 9 < 1e-6 && $5 + 9 > -1e-6 &&
                                    $7 - 9 < 1e-6 && $7 - 9 > -1e-6) }' res.vnl &&
        awk '!/^#/ && $2 != "line9" { if ($9 != 0 || $7 > 1e-6) exit 1 }' res.vnl &&
        ! grep -q '^## pooled' sum.vnl res.vnl; then
    ok "--residuals: 27 rows, the moved point an outlier 9 px off, the others 0"
else
    fail "--residuals: $(cat err res.vnl)"
fi
if $dltcal plot residuals res.vnl -o res.svg 2> err && grep -q '<svg' res.svg; then
    ok "dltcal plot residuals draws what --residuals wrote"
else
    fail "plot of --residuals: $(cat err)"
fi

# --loo: the moved point's leave-one-out DLT residual is its whole 9 px,
# more than its residual in the fit of all points.
if $dltcal calibrate --points pts.vnl --imagersize 1280 960 --keep-outliers \
        --residuals loo.vnl --loo > /dev/null 2> err &&
        head -1 loo.vnl | grep -q 'outlier loo_dlt_px$' &&
        awk '$2 == "line9" { exit !($10 > 8.9 && $10 < 9.1 && $10 > $7) }' loo.vnl; then
    ok "--loo: the moved point stands out at 9 px (its own residual: $(awk '$2 == "line9" { print $7 }' loo.vnl))"
else
    fail "--loo: $(cat err; grep line9 loo.vnl)"
fi

refused() { # WHAT WORDS -- COMMAND...
    what=$1 words=$2
    shift 3
    "$@" > out 2> err
    st=$?
    if [ $st -eq 2 ] && grep -q -- "$words" err && [ ! -s out ] && [ ! -e m.cameramodel ]; then
        ok "$what: exit 2 before computing, named"
    else
        fail "$what: exit $st: $(cat err out)"
    fi
}
echo "# image X Y Z u v" > legend.vnl
refused "--loo without --residuals" "give it too" -- \
    $dltcal calibrate --points pts.vnl --loo
refused "a points file with only a legend" "legend.vnl: no correspondences" -- \
    $dltcal calibrate --points legend.vnl
refused "--mrcal-pixels with --points" "goes with --target" -- \
    $dltcal calibrate --points pts.vnl --mrcal-pixels
refused "-o without an image size" "cam0.pgm: no image size for its model" -- \
    $dltcal calibrate --points pts.vnl -o m.cameramodel

# 2. left/cam0.pgm and right/cam0.png: two models, named after the folders.
{ echo "# image X Y Z u v"; cube left/cam0.pgm; cube right/cam0.png; } > two.vnl
if $dltcal calibrate --points two.vnl --imagersize 1280 960 --outdir models > sum2.vnl \
        2> err && [ -f models/left_cam0.cameramodel ] &&
        [ -f models/right_cam0.cameramodel ] && [ "$(ls models | wc -l)" = 2 ]; then
    ok "--outdir: left/cam0 and right/cam0 get left_cam0 and right_cam0"
else
    fail "--outdir with repeated base names: $(cat err; ls models)"
fi

# 3. --imagersize wins over the image's own size.
printf 'P5\n64 48\n255\n' > cam0.pgm
head -c 3072 /dev/zero >> cam0.pgm
if $dltcal calibrate --points pts.vnl --imagersize 1280 960 -o m2.cameramodel > /dev/null \
        2> err && grep -A1 imagersize m2.cameramodel | tr -d ' \n' | grep -q '1280,960'; then
    ok "--imagersize wins over the 64 x 48 image file"
else
    fail "--imagersize over the image: $(cat err; grep -A1 imagersize m2.cameramodel)"
fi
# A BMP image gives its model its size (a 1280 x 960 OS/2 BMP header).
printf 'BM\042\000\000\000\000\000\000\000\032\000\000\000\014\000\000\000\000\005\300\003\001\000\030\000' \
    > cam1.bmp
head -c 8 /dev/zero >> cam1.bmp
{ echo "# image X Y Z u v"; cube cam1.bmp; } > bmp.vnl
if $dltcal calibrate --points bmp.vnl -o m3.cameramodel > /dev/null 2> err &&
        grep -A1 imagersize m3.cameramodel | tr -d ' \n' | grep -q '1280,960'; then
    ok "a BMP image's size goes into its model"
else
    fail "the size of a BMP image: $(cat err)"
fi
# An image whose size cannot be read (a GIF) is there: the messages say
# why, never that the file is not there.
printf 'GIF89a\020\000\040\000\000\000\000;' > cam2.gif
{ echo "# image X Y Z u v"; cube cam2.gif; } > gif.vnl
$dltcal calibrate --points gif.vnl --outdir gifmodels > /dev/null 2> err
if grep -q 'cam2.gif: not a PNG, JPEG, PGM, BMP or TIFF' err &&
        grep -q 'cam2.gif: no image size: its size could not be read.*--imagersize' err &&
        ! grep -q 'not there' err && [ -z "$(ls gifmodels 2>/dev/null)" ]; then
    ok "an image whose size cannot be read: named, not 'not there'"
else
    fail "an unreadable image's size: $(cat err)"
fi

# 3. The pooled RMS line, in the summary and at the end of --residuals:
# recomputed from the residual rows (weight^2 (du^2 + dv^2) over the points
# kept), for a shared calibration of noisy cubes and the planar method on
# corners whose levels differ (weights 1, 1/4, 1/16).
pooled() { # WHAT -- COMMAND...
    what=$1
    shift 2
    if "$@" --residuals pool.vnl > pool_sum.vnl 2> err &&
            [ "$(grep -c '^## pooled rms_px' pool_sum.vnl)" = 1 ] &&
            [ "$(tail -1 pool.vnl | cut -d: -f1)" = "$(grep '^## pooled' pool_sum.vnl | cut -d: -f1)" ] &&
            awk '/^## pooled rms_px/ { p = $4; pn = $6; pm = $8 + 0 }
                 !/^#/ && $9 == 0 { s += $8 * $8 * ($5 * $5 + $6 * $6); n++; img[$1] = 1 }
                 END { for (k in img) m++; r = sqrt(s / n)
                       exit !(pn == n && pm == m && p - r <= 1e-8 * r && r - p <= 1e-8 * r && r > 0.05) }' \
                pool.vnl; then
        ok "$what: the pooled RMS $(grep '^## pooled' pool.vnl | cut -d' ' -f4) equals the residual file's"
    else
        fail "$what: $(cat err; grep '^## pooled' pool_sum.vnl pool.vnl)"
    fi
}
{ echo "# image X Y Z u v"
  for k in 0 1 2; do cube cam$k.pgm; done |
      awk 'BEGIN { srand(5) } { $5 += rand() - 0.5; $6 += rand() - 0.5; print }'; } > noisy.vnl
pooled "--shared-intrinsics" -- $dltcal calibrate --points noisy.vnl --shared-intrinsics
awk 'NR > 2 && $4 != "-" { $4 = NR % 3 * 2 } NR <= 1002' "$data/mrcal-board/corners.vnl" \
    > levels.vnl
pooled "planar, weighted by level" -- $dltcal calibrate --corners-cache levels.vnl \
    --object-spacing 0.1 --object-width-n 10 --lensmodel LENSMODEL_OPENCV4

exit $failed
