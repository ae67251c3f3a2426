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
# Captions state the jobs' own grains: the quick study pours from phi_i = 0.3.
grep -q "set title 'N = 1000 in 8 d × 8 d, 2 seeds a point, k_n = 2·10^{5}, {/Symbol f}^i = 0.3'" out/fig2.gp ||
  { echo "fig2's caption is not the quick study's: $(grep 'set title' out/fig2.gp | head -1)"; exit 1; }
# --beside: a second study drawn lighter beside (issue 52, item 4). A copy of
# the quick study's jobs under new identities as a study of 4000 grains in
# 16 d x 16 d, z raised by 0.1: its series are in NAME-beside.csv, drawn thin
# and dashed, its scale in the caption; a figure that draws nothing beside, or
# a study that does not exist, is refused (exit 2).
cp tiny.db beside.db
python3 "$SRC/tests/copy_jobs.py" beside.db --jobs "SELECT job_id FROM study_results WHERE study = 'quick'" \
  --prefix w --scale 4000 16 16 --dz 0.1 --study quick_wide > /dev/null
for f in fig2 fig3 fig4 fig5 fig8; do
  "$GS" figure $f --db beside.db --study quick --beside quick_wide --studies studies --out beside > beside-$f.txt
  grep -q "beside it, lighter: quick_wide (0 of 0 jobs done)\|beside it, lighter: quick_wide" beside-$f.txt || { echo "$f --beside: $(cat beside-$f.txt)"; exit 1; }
  [[ $(wc -l < beside/$f-beside.csv) -ge 2 ]] || { echo "$f: no beside rows"; exit 1; }
  grep -q "lighter: N = 4000 in 16 d × 16 d" beside/$f.gp || { echo "$f: the caption does not state the beside scale"; exit 1; }
  grep -q "beside.dat' index 0 using .* lw 1 dt 2 .*title 'N = 4000 in 16 d × 16 d: " beside/$f.gp ||
    { echo "$f: the beside series are not drawn lighter"; grep beside beside/$f.gp; exit 1; }
  [[ -s beside/$f.png && -s beside/$f.svg ]] || { echo "$f --beside: no PNG or SVG"; exit 1; }
done
z_beside=$(awk -F, 'NR == 2 { print $4 }' beside/fig2-beside.csv)
z_ours=$(awk -F, 'NR == 2 { print $4 }' beside/fig2.csv)
python3 -c "import sys; sys.exit(abs($z_beside - $z_ours - 0.1) > 1e-9)" || { echo "fig2-beside.csv z $z_beside, ours $z_ours: not +0.1"; exit 1; }
set +e
"$GS" figure fig7 --db beside.db --beside quick_wide --studies studies --out beside 2> refused7.txt; rc7=$?
"$GS" figure fig2 --db beside.db --study quick --beside no_such --studies studies --out beside 2> refused.txt; rc=$?
set -e
[[ $rc7 -eq 2 ]] && grep -q "fig7 draws no second study" refused7.txt || { echo "fig7 --beside: rc $rc7 $(cat refused7.txt)"; exit 1; }
[[ $rc -eq 2 ]] && grep -q "the database holds no study no_such" refused.txt || { echo "--beside no_such: rc $rc $(cat refused.txt)"; exit 1; }
# A study of frictionless piles only: figure 2 draws its points (no curve to draw).
python3 "$SRC/tests/copy_jobs.py" beside.db --jobs "SELECT job_id FROM study_results WHERE study = 'quick' AND mu = 0" \
  --prefix v --study quick_mu0 > /dev/null
"$GS" figure fig2 --db beside.db --study quick_mu0 --studies studies --out mu0 > /dev/null ||
  { echo "fig2 of a frictionless study failed: $(cat mu0/fig2.gnuplot.log 2>/dev/null)"; exit 1; }
[[ -s mu0/fig2.png ]] || { echo "fig2 of a frictionless study: no PNG"; exit 1; }
# --study A,B: a point's seeds from the union of two studies' jobs (figure 9's run in
# fig9_tall and rev2_fig7_fig9). The quick jobs copied as seeds 11-12 of a study
# quick_more: figure 2 from both has 4 seeds a point; an empty name is refused.
python3 "$SRC/tests/copy_jobs.py" beside.db --jobs "SELECT job_id FROM study_results WHERE study = 'quick'" \
  --prefix u --seed-offset 10 --study quick_more > /dev/null
"$GS" figure fig2 --db beside.db --study quick,quick_more --studies studies --out union > union.txt
[[ $(awk -F, 'NR > 1 { print $3 }' union/fig2.csv | sort -u) == 4 ]] ||
  { echo "fig2 --study quick,quick_more: seeds $(awk -F, 'NR > 1 { print $3 }' union/fig2.csv | sort -u | tr '\n' ' ')"; exit 1; }
grep -q "4 seeds a point" union/fig2.gp || { echo "fig2 of two studies: caption $(grep 'set title' union/fig2.gp | head -1)"; exit 1; }
set +e
"$GS" figure fig2 --db beside.db --study quick,,quick_more --studies studies --out union 2> union-bad.txt; rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "an empty study name in the list" union-bad.txt || { echo "--study quick,,quick_more: rc $rc $(cat union-bad.txt)"; exit 1; }
# A study's preparation cases (init_ke, Hertz, an incline) are not points of
# figures 2-5 and 8: a quick job copied as each, z 100, changes no CSV.
cp beside/fig2.csv fig2-before.csv
python3 - beside.db <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.execute("PRAGMA foreign_keys = OFF")
job = db.execute("SELECT job_id FROM study_results WHERE study = 'quick' ORDER BY job_id LIMIT 1").fetchone()[0]
for k, change in enumerate(["init_ke = 20", "contact = 'hertz'", "tilt = 15, flow_tilt = 22"]):
    new = "xyz"[k] + job[1:]
    for table in ("jobs", "results", "distributions", "study_jobs"):
        cols = [r[1] for r in db.execute(f"PRAGMA table_info({table})")]
        db.execute(f"INSERT INTO {table} ({', '.join(cols)}) SELECT {', '.join('?' if c == 'job_id' else c for c in cols)} "
                   f"FROM {table} WHERE job_id = ?", (new, job))
    db.execute(f"UPDATE jobs SET {change} WHERE job_id = ?", (new,))
    db.execute("UPDATE results SET coordination_number = 100 WHERE job_id = ?", (new,))
db.commit()
PY
"$GS" figure fig2 --db beside.db --study quick --beside quick_wide --studies studies --out beside > /dev/null
cmp -s fig2-before.csv beside/fig2.csv || { echo "fig2 took a preparation case as a point: $(diff fig2-before.csv beside/fig2.csv)"; exit 1; }
# `all` with the paper's studies absent names what is missing and draws nothing.
set +e
"$GS" figure all --db tiny.db --studies studies --out out-all > all.txt
rc=$?
set -e
[[ $rc -eq 1 ]] && grep -q "fig7: not drawn, missing jobs" all.txt || { echo "figure all: rc $rc"; cat all.txt; exit 1; }
echo "figures drawn from a tiny study"
