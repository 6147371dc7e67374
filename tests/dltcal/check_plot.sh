#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_plot.sh BUILD: dltcal plot residuals draws PNG and SVG files with
# gnuplot, whole or not at all, names what is wrong, and says so when
# gnuplot is missing.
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
        grep -q 'cam1.pgm' "$tmp/r.svg" && grep -q 'Gaussian of sigma' "$tmp/r.svg"; then
    ok "an SVG with the scale, both images and the histogram's Gaussian"
else
    fail "SVG: $(cat "$tmp/err")"
fi
if $dltcal plot residuals "$tmp/res.vnl" > "$tmp/text" 2> "$tmp/err" &&
        grep -q 'residuals: vectors' "$tmp/text"; then
    ok "without -o: drawn as text on the standard output"
else
    fail "text: $(cat "$tmp/err")"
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
# file in $tmp/pwned-* when gnuplot expanded it.
p="$tmp/pwned"
{ echo "# image point u v du dv error_px weight outlier"
  for n in "a\`touch\${IFS}$p-backquote\`b" "x\";system(\"touch\${IFS}$p-system\");\"" \
           "it's'.system('touch\${IFS}$p-quote').'" "@GPVAL_TERM" \
           "\`touch\${IFS}$p-bare\`" "\"\`touch\${IFS}$p-dq\`\""; do
      echo "$n 1 100 100 0.1 -0.1 0.14 1 0"; done; } > "$tmp/hostile.vnl"
if $dltcal plot residuals "$tmp/hostile.vnl" -o "$tmp/hostile.svg" 2> "$tmp/err" &&
        ! ls "$tmp"/pwned-* > /dev/null 2>&1 &&
        [ "$(grep -c 'points, 0 outliers' "$tmp/hostile.svg")" -eq 6 ] &&
        grep -q 'system(&quot;touch\|system("touch' "$tmp/hostile.svg" &&
        grep -q "it's'.system" "$tmp/hostile.svg"; then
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
exit $failed
