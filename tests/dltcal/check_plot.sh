#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_plot.sh BUILD: dltcal plot residuals draws a picture that can be
# read and quoted: each image's panel framed to its imager (u, v in px,
# y down, equal scales, ticks that do not run together), its RMS in its
# title (the summary's rms_px; the histogram's sigma per axis is that over
# sqrt(2)), a reference arrow, short names, outliers that hide nothing
# (every vector cut at a tenth of the image, its length written); PNG and
# SVG written whole or not at all, image names that cannot run commands;
# without -o a text of 80 columns and at most 24 lines for a few images;
# and every refusal named.
set -u
dltcal=${1:-build}/dltcal
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
ok() { echo "ok   plot: $1"; }
fail() { echo "FAIL plot: $1"; failed=1; }

awk 'BEGIN { srand(3); print "# image point u v du dv error_px weight outlier"
    for (k = 0; k < 2; k++) for (i = 0; i < 100; i++) {
        du = rand() - 0.5; dv = rand() - 0.5; o = i == 7
        if (o) { du = 12; dv = -7 }
        printf "cam%d.pgm line%d %.3f %.3f %.6f %.6f %.6f 1 %d\n", k, i,
               1280 * rand(), 960 * rand(), du, dv, sqrt(du * du + dv * dv), o } }' \
    > "$tmp/res.vnl"

if $dltcal plot residuals "$tmp/res.vnl" -o "$tmp/r.png" 2> "$tmp/err" &&
        [ "$(head -c 8 "$tmp/r.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; then
    ok "a PNG of two images' residuals"
else
    fail "PNG: $(cat "$tmp/err")"
fi
if $dltcal plot residuals "$tmp/res.vnl" --scale 20 -o "$tmp/r.svg" 2> "$tmp/err" &&
        grep -q '<svg' "$tmp/r.svg" && grep -q 'vectors 20 times' "$tmp/r.svg" &&
        grep -q 'cam1.pgm' "$tmp/r.svg" && grep -q 'the Gaussian of sigma' "$tmp/r.svg"; then
    ok "an SVG with the scale, both images and the histogram's Gaussian"
else
    fail "SVG: $(cat "$tmp/err")"
fi
# The inliers' RMS of each image, sqrt(sum(du^2 + dv^2) / n), as the
# summary's rms_px: in the text and in the panels' titles.
rms=$(awk 'NR > 1 && $9 == 0 { s[$1] += $5 * $5 + $6 * $6; n[$1]++ }
    END { for (i in s) printf "%s %.3f\n", i, sqrt(s[i] / n[i]) }' "$tmp/res.vnl" | sort)
# Without -o: text for a terminal, and no gnuplot needed for it.
if env PATH=/nonexistent "$dltcal" plot residuals "$tmp/res.vnl" > "$tmp/text" 2> "$tmp/err" &&
        [ "$(wc -l < "$tmp/text")" -le 24 ] &&
        [ "$(awk '{ if (length > m) m = length } END { print m + 0 }' "$tmp/text")" -le 80 ] &&
        [ "$(awk '$2 == 100 && $3 == 1 { print $1, $4 }' "$tmp/text" | sort)" = "$rms" ]; then
    ok "without -o: $(wc -l < "$tmp/text") lines of at most 80 columns, each image's RMS, no gnuplot"
else
    fail "text: $(cat "$tmp/text" "$tmp/err")"
fi
# The picture's script (--script): each panel framed to its imager.
"$dltcal" plot residuals "$tmp/res.vnl" --imagersize 1280 960 --script > "$tmp/s.gp" 2> "$tmp/err"
if [ "$(grep -c -x -e 'set xrange \[0:1280\]' -e 'set yrange \[960:0\]' "$tmp/s.gp")" = 4 ] &&
        grep -q -x 'set size ratio -1' "$tmp/s.gp" &&
        [ "$(grep -c -x -e "set xlabel 'u (px)'" -e "set ylabel 'v (px)'" "$tmp/s.gp")" = 4 ] &&
        grep -q -x "set ylabel 'count'" "$tmp/s.gp" && ! grep -q 'size?' "$tmp/s.gp"; then
    ok "each panel is its imager, 0..W by H..0 (y down), equal scales, u and v in px; counts"
else
    fail "framing: $(grep -e range -e label -e ratio "$tmp/s.gp" | head) $(cat "$tmp/err")"
fi
# Ticks that do not run together: at most 7 labels along each axis.
if awk '/^set [xy]tics [0-9]/ { if ($3 < 1280 / 7) bad = 1; n++ } END { exit !(n == 4 && !bad) }' \
        "$tmp/s.gp"; then
    ok "at most 7 tick labels along each axis ($(sed -n 's/^set xtics //p' "$tmp/s.gp" | head -n 1) px apart)"
else
    fail "ticks: $(grep tics "$tmp/s.gp")"
fi
# The RMS in each title; the histogram's sigma is the RMS over sqrt(2).
titles=$(sed -n "s/^set title '\(.*\)'\.': RMS \([0-9.]*\) px.*/\1 \2/p" "$tmp/s.gp" |
    awk '{ printf "%s %.3f\n", $1, $2 }' | sort)
hist=$(sed -n 's/.*sigma \([0-9.]*\) px per axis = RMS \([0-9.]*\) .*/\1 \2/p' "$tmp/s.gp")
if [ "$titles" = "$rms" ] &&
        echo "$hist" | awk '{ d = $1 * sqrt(2) - $2; exit !(NF == 2 && d * d <= 1e-5 * $2 * $2) }'; then
    ok "each title gives its image's RMS; the histogram's sigma per axis is RMS / sqrt(2) ($hist)"
else
    fail "RMS: '$titles' against '$rms'; histogram '$hist'"
fi
# A reference arrow of a round length, and the outliers (13.9 px, some
# 35 times the noise) cut at a tenth of the image, circled, their length
# written: no vector reaches further, the frame stays the imager's.
if grep -q "^set arrow 1 from graph .* rto first [0-9.]*, first 0 " "$tmp/s.gp" &&
        grep -q "^set label 1 '[125]0*\.*[0-9]* px'\|^set label 1 '0\.0*[125] px'" "$tmp/s.gp" &&
        awk '/^\$img.* << EOD$/ { on = 1; next } /^EOD$/ { on = 0 }
             on { l = sqrt($3 * $3 + $4 * $4); if (l > 128 * (1 + 1e-9)) bad = 1; n++ }
             END { exit !(n == 200 && !bad) }' "$tmp/s.gp" &&
        [ "$(grep -c "^set label '13.9 px' .* tc rgb 'red'" "$tmp/s.gp")" = 2 ] &&
        grep -q 'with points pt 6' "$tmp/s.gp"; then
    ok "a reference arrow ($(sed -n "s/^set label 1 '\([^']*\)'.*/\1/p" "$tmp/s.gp" | head -n 1)); outliers circled, cut at a tenth of the image, their length written"
else
    fail "arrow or outliers: $(grep -e arrow -e label "$tmp/s.gp")"
fi
# Short names: the folder all images share is left out; a long name keeps
# its end, whole UTF-8 characters.
d=/data/lab/2026-03-14/session_017/rig_b
long="rear_camera_of_the_rig_\303\251t\303\251_\303\251t\303\251_\303\251t\303\251.png"
awk -v d=$d -v l="$long" 'NR == 1 { print; next }
    { $1 = d "/" ($1 == "cam0.pgm" ? "front.png" : l); print }' "$tmp/res.vnl" > "$tmp/long.vnl"
"$dltcal" plot residuals "$tmp/long.vnl" --script > "$tmp/long.gp" 2> "$tmp/err"
if grep -q "^set title 'front.png'" "$tmp/long.gp" && ! grep -q "session_017" "$tmp/long.gp" &&
        grep "^set title '\.\.\." "$tmp/long.gp" | iconv -f UTF-8 -t UTF-8 > /dev/null 2>&1 &&
        grep -q "^set title '\.\.\..*\.png'" "$tmp/long.gp"; then
    ok "short names: $(sed -n "s/^set title '\([^']*\)'\..*/\1/p" "$tmp/long.gp" | tr '\n' ' ')"
else
    fail "names: $(grep title "$tmp/long.gp")"
fi
# The size from the image file when it can be read; the points' extent,
# said so, when not.
{ printf 'P5\n640 480\n255\n'; head -c 307200 /dev/zero; } > "$tmp/small.pgm"
awk -v f="$tmp/small.pgm" 'NR == 1 || $1 == "cam0.pgm" { if (NR > 1) { $1 = f; $3 /= 2; $4 /= 2 }
    print }' "$tmp/res.vnl" > "$tmp/small.vnl"
"$dltcal" plot residuals "$tmp/small.vnl" --script > "$tmp/small.gp" 2> "$tmp/err"
"$dltcal" plot residuals "$tmp/res.vnl" --script > "$tmp/nosize.gp" 2>> "$tmp/err"
if grep -q -x 'set xrange \[0:640\]' "$tmp/small.gp" && grep -q -x 'set yrange \[480:0\]' "$tmp/small.gp" &&
        ! grep -q 'size?' "$tmp/small.gp" && [ "$(grep -c 'outliers (size?)' "$tmp/nosize.gp")" = 2 ]; then
    ok "the imager's size from the image file; without it the points' extent, titled 'size?'"
else
    fail "sizes: $(grep -e range -e title "$tmp/small.gp" "$tmp/nosize.gp") $(cat "$tmp/err")"
fi
check_refused() { # what status words -- command...
    what=$1 want=$2 words=$3
    shift 4
    "$@" > "$tmp/out" 2> "$tmp/err"
    st=$?
    if [ $st -eq "$want" ] && grep -q -- "$words" "$tmp/err" && [ ! -e "$tmp/x.png" ]; then
        ok "$what: exit $st, named, nothing written"
    else
        fail "$what: exit $st: $(cat "$tmp/err")"
    fi
}
check_refused "-o with another extension" 2 "give a .png or .svg" -- \
    $dltcal plot residuals "$tmp/res.vnl" -o "$tmp/x.jpg"
printf '# image u v du\na 1 2 3\n' > "$tmp/bad.vnl"
check_refused "a file without dv" 2 "bad.vnl: no column 'dv'" -- \
    $dltcal plot residuals "$tmp/bad.vnl" -o "$tmp/x.png"
printf '# image u v du dv\n' > "$tmp/empty.vnl"
check_refused "no residuals" 2 "empty.vnl: no residuals" -- \
    $dltcal plot residuals "$tmp/empty.vnl" -o "$tmp/x.png"
check_refused "gnuplot missing" 2 "gnuplot is not installed" -- \
    env PATH=/nonexistent "$dltcal" plot residuals "$tmp/res.vnl" -o "$tmp/x.png"
check_refused "plot what?" 2 "dltcal plot residuals FILE" -- \
    $dltcal plot corners "$tmp/res.vnl"
# Image names reach the gnuplot script (calibrate --residuals writes the
# images' file names): none may run a command. Each would have touched a
# file pw-* in the folder gnuplot runs in, $tmp (the names are short, so
# that the titles keep them whole).
dltcal_abs=$(cd "$(dirname "$dltcal")" && pwd)/dltcal
{ echo "# image point u v du dv error_px weight outlier"
  for n in "a\`touch\${IFS}pw-bq\`b" "x\";system(\"touch\${IFS}pw-s\");\"" \
           "s'.system('touch\${IFS}pw-q').'" "@GPVAL_TERM" \
           "\`touch\${IFS}pw-bare\`" "\"\`touch\${IFS}pw-dq\`\""; do
      echo "$n 1 100 100 0.1 -0.1 0.14 1 0"; done; } > "$tmp/hostile.vnl"
if (cd "$tmp" && "$dltcal_abs" plot residuals hostile.vnl -o hostile.svg) 2> "$tmp/err" &&
        ! ls "$tmp"/pw-* > /dev/null 2>&1 &&
        [ "$(grep -c 'points, 0 outliers' "$tmp/hostile.svg")" -eq 6 ] &&
        grep -q 'system(&quot;touch\|system("touch' "$tmp/hostile.svg" &&
        grep -q "s'.system('touch" "$tmp/hostile.svg" && grep -q 'a`touch${IFS}pw-bq`b' "$tmp/hostile.svg"; then
    ok "image names with backquotes, quotes and system(): drawn as text, nothing run"
else
    fail "hostile names: $(ls "$tmp") $(cat "$tmp/err")"
fi
# An output path with a quote in it is quoted too.
if $dltcal plot residuals "$tmp/res.vnl" -o "$tmp/it's \`x\`.png" 2> "$tmp/err" &&
        [ -s "$tmp/it's \`x\`.png" ]; then
    ok "an output named with a quote and backquotes"
else
    fail "quoted output: $(cat "$tmp/err")"
fi
# A gnuplot that draws nothing (here one that reads the script and exits 0)
# must not leave an empty picture behind with exit 0.
mkdir "$tmp/bin"
printf '#!/bin/sh
cat > /dev/null
exit 0
' > "$tmp/bin/gnuplot"
chmod +x "$tmp/bin/gnuplot"
check_refused "gnuplot that draws nothing" 2 "gnuplot drew nothing" -- \
    env PATH="$tmp/bin:$PATH" "$dltcal" plot residuals "$tmp/res.vnl" -o "$tmp/x.png"
# plot rig: two cameras whose poses are known: camera a at the origin
# looking along +z, camera b rotated a quarter turn about x (r = (pi/2,
# 0, 0): its optical axis is the world's +y) with t = (0, 0, 2), its
# centre -R^T t = (0, -2, 0).
model() { # FILE R... T...: a pinhole model of 1000 px, 640 x 480
    f=$1; shift
    printf "{ 'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1000, 1000, 319.5, 239.5],\n" > "$f"
    printf "  'extrinsics': [%s, %s, %s, %s, %s, %s], 'imagersize': [640, 480] }\n" "$@" >> "$f"
}
mkdir "$tmp/rig"
model "$tmp/rig/a.cameramodel" 0 0 0 0 0 0
model "$tmp/rig/b.cameramodel" 1.5707963267948966 0 0 0 0 2
printf '# frame point X Y Z status\n1 1 0 0 1 ok\n1 2 - - - failed\n2 1 0.5 0.5 1 ok\n' > "$tmp/rig/xyz.vnl"
if env PATH=/nonexistent "$dltcal" plot rig "$tmp/rig/a.cameramodel" "$tmp/rig/b.cameramodel" \
        --points "$tmp/rig/xyz.vnl" > "$tmp/rig.txt" 2> "$tmp/err" &&
        awk '$1 == "a" { a = ($2 == 0 && $3 == 0 && $4 == 0 && $5 == 0 && $8 == 1 && $9 == 0) }
             $1 == "b" { d = $3 + 2; b = ($2 == 0 && d * d < 1e-20 && $4 * $4 < 1e-20 &&
                         $5 == 2 && $7 == 1 && $9 == 90) }
             END { exit !(a && b) }' "$tmp/rig.txt" && grep -q '^## 2 cameras, 2 points' "$tmp/rig.txt"; then
    ok "plot rig as text: each centre -R^T t, the optical axis, 90 degrees between them, the '-' row left out"
else
    fail "plot rig text: $(cat "$tmp/rig.txt" "$tmp/err")"
fi
if "$dltcal" plot rig "$tmp/rig/a.cameramodel" "$tmp/rig/b.cameramodel" --points "$tmp/rig/xyz.vnl" \
        --depth 0.5 --script > "$tmp/rig.gp" 2> "$tmp/err" &&
        grep -q "frustum 0.5 deep" "$tmp/rig.gp" &&
        grep -q -x '0 0 0 0.5 0 0' "$tmp/rig.gp" && grep -q -x '0.5 0.5 1' "$tmp/rig.gp" &&
        grep -q "^set label 2 'b' at 0, -2, " "$tmp/rig.gp" &&
        grep -q -x -- '-0.16 -0.12 0.5' "$tmp/rig.gp"; then
    ok "plot rig's script: frustum corners through fx fy cx cy at --depth, the world's axes, points, names"
else
    fail "plot rig script: $(head -c 2000 "$tmp/rig.gp") $(cat "$tmp/err")"
fi
if "$dltcal" plot rig "$tmp/rig/a.cameramodel" "$tmp/rig/b.cameramodel" -o "$tmp/rig.svg" 2> "$tmp/err" &&
        grep -q '<svg' "$tmp/rig.svg" && grep -q '>b<' "$tmp/rig.svg"; then
    ok "plot rig -o: an SVG with the cameras' names"
else
    fail "plot rig SVG: $(cat "$tmp/err")"
fi
# Camera names come from file names, and reach the script: quoted.
cp "$tmp/rig/b.cameramodel" "$tmp/rig/x\";system(\"touch\${IFS}pw-rig\");\".cameramodel"
cp "$tmp/rig/b.cameramodel" "$tmp/rig/\`touch\${IFS}pw-rbq\`.cameramodel"
if (cd "$tmp/rig" && "$dltcal_abs" plot rig a.cameramodel x*.cameramodel \`*.cameramodel \
        -o hostile.svg) 2> "$tmp/err" && ! ls "$tmp/rig"/pw-* > /dev/null 2>&1 &&
        grep -q 'system(&quot;touch\|system("touch' "$tmp/rig/hostile.svg"; then
    ok "plot rig: camera names with quotes, backquotes and system(): drawn as text, nothing run"
else
    fail "plot rig hostile names: $(ls "$tmp/rig") $(cat "$tmp/err")"
fi
cp "$tmp/rig/a.cameramodel" "$tmp/rig/a.keep"
ln -s a.cameramodel "$tmp/rig/a.svg"
check_refused "plot rig -o naming a model through a symlink" 2 "a.svg" -- \
    "$dltcal" plot rig "$tmp/rig/a.cameramodel" -o "$tmp/rig/a.svg"
if cmp -s "$tmp/rig/a.cameramodel" "$tmp/rig/a.keep"; then
    ok "plot rig: the model named by -o is left as it was"
else
    fail "plot rig: -o replaced its input"
fi
printf '# frame point x y\n1 1 0 0\n' > "$tmp/rig/noz.vnl"
check_refused "plot rig --points without X Y Z" 2 "noz.vnl: --points needs the columns X Y Z" -- \
    "$dltcal" plot rig "$tmp/rig/a.cameramodel" --points "$tmp/rig/noz.vnl"
printf "{ 'lensmodel': 'LENSMODEL_PINHOLE', 'intrinsics': [1000, 1000, 1, 1] }\n" > "$tmp/rig/bad.cameramodel"
check_refused "plot rig, a model without extrinsics" 2 "bad.cameramodel" -- \
    "$dltcal" plot rig "$tmp/rig/bad.cameramodel"
check_refused "plot rig without models" 2 "give the cameras' .cameramodel files" -- \
    "$dltcal" plot rig
check_refused "plot rig --depth 0" 2 "depth" -- \
    "$dltcal" plot rig "$tmp/rig/a.cameramodel" --depth 0
check_refused "--points is plot rig's" 2 "--points is an option of plot rig" -- \
    "$dltcal" plot residuals "$tmp/res.vnl" --points "$tmp/rig/xyz.vnl"
check_refused "--scale is plot residuals'" 2 "--scale is an option of plot residuals" -- \
    "$dltcal" plot rig "$tmp/rig/a.cameramodel" --scale 2
if "$dltcal" plot --depth 2 rig "$tmp/rig/a.cameramodel" --script > "$tmp/d.gp" 2> "$tmp/err" &&
        grep -q "frustum 2 deep" "$tmp/d.gp"; then
    ok "plot rig: an option before the kind is taken (--depth 2 rig ...)"
else
    fail "option before the kind: $(cat "$tmp/err")"
fi
# Names that a vnlog would read as a comment or as its empty field.
cp "$tmp/rig/a.cameramodel" "$tmp/rig/#c.cameramodel"
cp "$tmp/rig/a.cameramodel" "$tmp/rig/-.cameramodel"
if "$dltcal" plot rig "$tmp/rig/#c.cameramodel" "$tmp/rig/-.cameramodel" > "$tmp/n.txt" 2> "$tmp/err" &&
        [ "$(grep -v '^#' "$tmp/n.txt" | awk '{print $1}' | tr '\n' ' ')" = "?c ? " ]; then
    ok "plot rig: a name starting with '#' or a lone '-' printed with '?' (still a row)"
else
    fail "vnlog names: $(cat "$tmp/n.txt" "$tmp/err")"
fi
# A gnuplot that stops reading at an error early in a long script: exit
# 2 and said, not dltcal killed by SIGPIPE (141).
printf '#!/bin/sh\nread line\necho "gnuplot: an error" >&2\nexit 1\n' > "$tmp/bin/gnuplot"
{ echo '# X Y Z'; awk 'BEGIN { for (i = 0; i < 20000; i++) print i, 2 * i, 3 * i }'; } > "$tmp/rig/big.vnl"
check_refused "a gnuplot that stops reading a long script" 2 "gnuplot failed" -- \
    env PATH="$tmp/bin:$PATH" "$dltcal" plot rig "$tmp/rig/a.cameramodel" \
    --points "$tmp/rig/big.vnl" -o "$tmp/x.png"
exit $failed
