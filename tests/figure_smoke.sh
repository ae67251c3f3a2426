#!/usr/bin/env bash
# Run a tiny study and draw the figures that read it: each writes a non-empty CSV and PNG.
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR/studies" && cd "$DIR"
cat > studies/tiny.json <<'JSON'
{"name": "tiny", "params": {"N": 150, "Lx": 4, "Ly": 4, "phi_i": 0.3, "ke_stop": 1e-6, "bulk_bottom": 1,
 "bulk_top": 1}, "grid": {"seed": [1, 2], "mu": [0, 0.5]}}
JSON
"$GS" run studies/tiny.json --db tiny.db --quiet > /dev/null
for f in fig1 fig2 fig3 fig4 fig5 fig8; do
  "$GS" figure $f --db tiny.db --study tiny --studies studies --out out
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
