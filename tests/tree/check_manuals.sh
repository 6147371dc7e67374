#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
# check_manuals.sh: every manual page reads the same under mandoc and
# under groff (man-db's formatter), at 80 columns: the same words, no
# warning of groff's (-ww: a line it cannot break, an unknown macro), no
# prose line wider than 80 columns (literal blocks may be), and no word
# turned into a flag (".Fl --dlt : 11 rows" renders "-11 -rows"); and
# dltcal(1) names every page: each subcommand's in its SYNOPSIS and SEE
# ALSO, the section 5 and 7 pages in SEE ALSO, as README.md's command
# table names every subcommand.
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
say() { echo "$1 $2"; [ "$1" = FAIL ] && failed=1; return 0; }
export LC_ALL=C.UTF-8

# render.py TOOL PAGE: the checks on one rendering, printed as problems,
# and the normalized words into $tmp/words.TOOL.
cat > "$tmp/render.py" <<'EOF'
import re, sys
tool, page, text = sys.argv[1], sys.argv[2], sys.stdin.read()
src = open(page).read()
text = re.sub(".\b", "", text)                     # overstrike (bold, underline)
lines = [l.rstrip() for l in text.expandtabs().split("\n")]
lines = lines[1:-2] if len(lines) > 3 else lines   # the header and the footer
literal = set()
for block in re.findall(r"^\.Bd -literal[^\n]*\n(.*?)^\.Ed", src, re.S | re.M):
    literal.update(l.replace("\\e", "\\").strip() for l in block.split("\n"))
bad = []
for l in lines:
    if len(l) > 80 and l.strip() not in literal:
        bad.append("a line of %d columns: %s" % (len(l), l.strip()[:60]))
# Hyphenations and breaks after a hyphen joined; the dashes of NAME alike.
joined = re.sub(r"(\w)[\u2010-]\n\s*(?=\w)", lambda m: m.group(1) + ("" if "\u2010" in m.group(0) else "-"), "\n".join(lines))
joined = joined.replace("\u2014", "\u2013")
words = joined.split()
for w in sorted(set(words)):
    m = re.match(r"^\(?-([A-Za-z0-9][A-Za-z0-9]+)", w)
    if not m:
        continue
    b = re.escape(m.group(1))
    if not re.search(r"(\\-|[^\\]-|^-)%s|Fl %s\b|Fl \S+ %s\b" % (b, b, b), src, re.M):
        bad.append("a word rendered as a flag: %s" % w)
open(sys.argv[3], "w").write("\n".join(words) + "\n")
print("\n".join("%s (%s): %s" % (page, tool, b) for b in bad))
EOF

pages=$(for p in man/man*/*.[1-9]; do grep -q '^\.so ' "$p" || echo "$p"; done)
n=0
for p in $pages; do
    n=$((n + 1))
    mandoc -Tutf8 -O width=80 "$p" 2> "$tmp/mandoc.err" |
        python3 "$tmp/render.py" mandoc "$p" "$tmp/words.mandoc" > "$tmp/problems"
    groff -mdoc -Tutf8 -rLL=80n -ww "$p" 2> "$tmp/groff.err" |
        python3 "$tmp/render.py" groff "$p" "$tmp/words.groff" >> "$tmp/problems"
    sed "s|^|$p (groff): |" "$tmp/groff.err" >> "$tmp/problems"
    if ! cmp -s "$tmp/words.mandoc" "$tmp/words.groff"; then
        echo "$p: mandoc's and groff's words differ (< mandoc, > groff):" >> "$tmp/problems"
        diff "$tmp/words.mandoc" "$tmp/words.groff" | head -20 >> "$tmp/problems"
    fi
    if grep -q . "$tmp/problems"; then
        say FAIL "manuals: $p"; cat "$tmp/problems"
    fi
done
[ $failed = 0 ] && say ok "manuals: $n pages the same under mandoc and groff at 80 columns, no warning, no stray flag, no wide line"

# The checks find what they look for: a word after .Fl, a wide column.
printf '.Dd December 24, 2026\n.Dt X 1\n.Os\n.Sh NAME\n.Nm x\n.Nd y\n.Sh DESCRIPTION\n.Pq Fl \\-dlt : 11 rows\n.Bl -column "a rather long first column of text" "and a second one, long too"\n.It one Ta a rather long first column of text and more Ta and a second one, long too, longer\n.El\n' > "$tmp/planted.1"
groff -mdoc -Tutf8 -rLL=80n "$tmp/planted.1" 2> /dev/null |
    python3 "$tmp/render.py" groff "$tmp/planted.1" "$tmp/words.planted" > "$tmp/planted.out"
grep -q 'flag: -rows' "$tmp/planted.out" && grep -q 'a line of' "$tmp/planted.out" ||
    say FAIL "check_manuals.sh: the checks miss a planted stray flag or a wide table: $(cat "$tmp/planted.out")"

# dltcal(1) names every page; README.md's table every subcommand.
subs=$(ls man/man1/dltcal-*.1 | sed 's|man/man1/dltcal-||; s|\.1$||' | grep -v render)
others=$(ls man/man5/*.5 man/man7/*.7 | sed 's|.*/||; s|\.\([57]\)$| \1|')
synopsis=$(awk '/^\.Sh SYNOPSIS/{s=1; next} /^\.Sh/{s=0} s' man/man1/dltcal.1)
seealso=$(awk '/^\.Sh SEE ALSO/{s=1; next} /^\.Sh/{s=0} s' man/man1/dltcal.1)
table=$(awk '/^\| command \| what it does/{s=1} s && /^$/{exit} s' README.md)
missing=
for s in $subs; do
    echo "$synopsis" | grep '^\.Cm ' | tr ' ' '\n' | grep -q -x "$s" || missing="$missing $s(SYNOPSIS)"
    echo "$seealso" | grep -q "^\.Xr dltcal-$s 1" || missing="$missing dltcal-$s(1)(SEE ALSO)"
    echo "$table" | grep -q "dltcal $s\b" || missing="$missing $s(README.md)"
done
echo "$others" | while read -r page sect; do
    echo "$seealso" | grep -q "^\.Xr $page $sect" || echo "$page($sect)"
done > "$tmp/others"
missing="$missing $(tr '\n' ' ' < "$tmp/others")"
missing=$(echo "$missing" | sed 's/^ *//; s/ *$//')
if [ -n "$missing" ]; then
    say FAIL "dltcal(1) or README.md's command table leaves out: $missing"
else
    say ok "dltcal(1)'s SYNOPSIS and SEE ALSO and README.md's table name every subcommand ($(echo $subs)) and dltcal(1) the section 5 and 7 pages"
fi
exit $failed
