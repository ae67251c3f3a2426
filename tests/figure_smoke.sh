#!/usr/bin/env bash
# Run the quick study (studies/quick.json) and draw the figures that read it:
# each writes a non-empty CSV, PNG and SVG.
set -euo pipefail
GS=$1
DIR=$2
SRC=$3
rm -rf "$DIR" && mkdir -p "$DIR/studies" && cd "$DIR"
cp "$SRC/studies/quick.json" studies/
"$GS" run studies/quick.json --db tiny.db --quiet > /dev/null
for f in fig1 fig2 fig3 fig4 fig5 fig6 fig8; do
  "$GS" figure $f --db tiny.db --study quick --studies studies --out out
  [[ -s out/$f.csv && -s out/$f.png && -s out/$f.svg ]] || { echo "$f: missing or empty output"; exit 1; }
  [[ $(wc -l < out/$f.csv) -ge 2 ]] || { echo "$f: CSV has no rows"; exit 1; }
  head -c 8 out/$f.png | od -An -c | grep -q "P   N   G" || { echo "$f: not a PNG"; exit 1; }
done
# `all` with the paper's studies absent names what is missing and draws nothing.
set +e
"$GS" figure all --db tiny.db --studies studies --out out-all > all.txt
rc=$?
set -e
[[ $rc -eq 1 ]] && grep -q "fig7: not drawn, missing jobs" all.txt || { echo "figure all: rc $rc"; cat all.txt; exit 1; }
echo "figures drawn from a tiny study"
