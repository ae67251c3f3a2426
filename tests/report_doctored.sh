#!/usr/bin/env bash
# A claim turns "not reproduced" when the data say so: fig7_tall's committed
# results, their frictionless jobs given the seeds their claims plan (4: seeds
# 1 and 2 copied as 3 and 4, rows and distributions alike), then the same file
# with every frictionless z lowered by 0.05 (a doctored database). The
# frictionless z at k_n = 2e5 and the isostatic limit are reproduced by the
# first and not by the second; with the committed two seeds they are open.
#   tests/report_doctored.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1
DIR=$2
SRC=$(cd "$3" && pwd)
rm -rf "$DIR" && mkdir -p "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
verdict() { awk -v id="$1" '$1 == id { $1 = ""; sub(/^ +/, ""); print; exit }' "$2"; }
copy_seeds() {  # DB WHERE SEED_OFFSET SUFFIX DZ: the done jobs WHERE copied with their seed + SEED_OFFSET, z + DZ
  python3 "$SRC/tests/copy_jobs.py" "$1" --jobs "SELECT job_id FROM jobs WHERE state = 'done' AND $2" \
    --seed-offset "$3" --suffix "$4" --dz "$5" > /dev/null
}
four_seeds() {  # DB: every mu = 0 job of seeds 1 and 2 copied as seeds 3 and 4
  copy_seeds "$1" "mu = 0 AND seed = 1" 2 x 0
  copy_seeds "$1" "mu = 0 AND seed = 2" 2 y 0
}
cp "$SRC/studies/results/fig7_tall.db" "$DIR/two.db"
cp "$SRC/studies/results/fig7_tall.db" "$DIR/honest.db"
four_seeds "$DIR/honest.db"
cp "$DIR/honest.db" "$DIR/doctored.db"
sqlite3 "$DIR/doctored.db" "UPDATE results SET coordination_number = coordination_number - 0.05
  WHERE job_id IN (SELECT job_id FROM jobs WHERE mu = 0)"
"$GS" report --db "$DIR/two.db" --out "$DIR/two" > "$DIR/two.log"
"$GS" report --db "$DIR/honest.db" --out "$DIR/honest" > "$DIR/honest.log"
"$GS" report --db "$DIR/doctored.db" --out "$DIR/doctored" > "$DIR/doctored.log"
for id in fig2-z-frictionless-088 fig7a-isostatic; do
  [[ $(verdict $id "$DIR/two.log") == open* ]] || fail "$id on two seeds a point: $(verdict $id "$DIR/two.log")"
  [[ $(verdict $id "$DIR/honest.log") == reproduced* ]] || fail "$id on the honest file: $(verdict $id "$DIR/honest.log")"
  [[ $(verdict $id "$DIR/doctored.log") == "not reproduced"* ]] ||
    fail "$id on the doctored file: $(verdict $id "$DIR/doctored.log")"
  grep -q "id=\"$id\">$id — not reproduced (10 d)<" "$DIR/doctored/report.html" || fail "$id's verdict is not in the doctored report.html"
done
grep -q "the point of job .* has 2 of its 4 planned seeds done" "$DIR/two/report.md" || fail "an open claim does not say why"
grep -q "(the seeds done so far: shown, not judged)" "$DIR/two/report.md" || fail "an open claim does not show its seeds so far"
# A fifth seed done does not move a verdict: it is named, not counted.
cp "$DIR/doctored.db" "$DIR/five.db"
copy_seeds "$DIR/five.db" "mu = 0 AND kn = 200000 AND seed = 1" 4 z 0.1
"$GS" report --db "$DIR/five.db" --out "$DIR/five" > "$DIR/five.log"
[[ $(verdict fig2-z-frictionless-088 "$DIR/five.log") == "$(verdict fig2-z-frictionless-088 "$DIR/doctored.log")" ]] ||
  fail "a fifth seed moved a verdict: $(verdict fig2-z-frictionless-088 "$DIR/five.log")"
grep -q "1 further seed done, beyond the plan: shown in the figures, not counted" "$DIR/five/report.md" ||
  fail "the fifth seed is not named"
# Two jobs of one point that differ in more than the seed (here stall_time)
# are two points, each short of its seeds: the claim is open, and the rest of
# the report stands.
cp "$DIR/honest.db" "$DIR/mixed.db"
sqlite3 "$DIR/mixed.db" "UPDATE jobs SET params_json = json_set(params_json, '\$.stall_time', 50.0)
  WHERE job_id = (SELECT job_id FROM jobs WHERE mu = 0 AND kn = 200000 AND seed = 2)"
"$GS" report --db "$DIR/mixed.db" --out "$DIR/mixed" > "$DIR/mixed.log"
[[ $(verdict fig2-z-frictionless-088 "$DIR/mixed.log") == open* ]] ||
  fail "a mixed point: $(verdict fig2-z-frictionless-088 "$DIR/mixed.log")"
grep -q "planned seeds done" "$DIR/mixed/report.md" || fail "the mixed point's note does not say why"
[[ $(verdict fig2-z-frictional "$DIR/mixed.log") == reproduced* ]] || fail "the rest of the report did not stand"
# Stalled jobs are left out and said to be: in the header, and in the scale of
# the claim whose point they belong to (fig7_tall has one, [0.5, 0.88] at
# k_n = 2e7 seed 2); a second one stalled in a copy is named too, and the same
# job done in a later file is done.
scale_of_claim() { awk -v id="$1" 'index($0, "id=\"" id "\"") { on = 1 } on && /^- \*\*Scale\*\*/ { print; exit }' "$2"; }
grep -q "; 1 stalled job left out (fig7_tall 1;" "$DIR/honest/report.md" || fail "the header does not count the stalled job"
[[ $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/honest/report.md") == *"left out, stalled: 1 job (seed 2);"* ]] ||
  fail "the stalled seed is not named: $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/honest/report.md")"
cp "$SRC/studies/results/fig7_tall.db" "$DIR/stalled.db"
sqlite3 "$DIR/stalled.db" "UPDATE jobs SET state = 'stalled' WHERE mu = 0.5 AND eps = 0.88 AND kn = 2e7 AND seed = 3"
"$GS" report --db "$DIR/stalled.db" --out "$DIR/stalled" > "$DIR/stalled.log"
grep -q "; 2 stalled jobs left out (fig7_tall 2;" "$DIR/stalled/report.md" || fail "the header does not count two stalled jobs"
[[ $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/stalled/report.md") == *"left out, stalled: 2 jobs (seeds 2, 3);"* ]] ||
  fail "two stalled seeds: $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/stalled/report.md")"
"$GS" report --db "$DIR/stalled.db" --db "$DIR/honest.db" --out "$DIR/stalled_then_done" > /dev/null
[[ $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/stalled_then_done/report.md") == *"left out, stalled: 1 job (seed 2);"* ]] ||
  fail "a job done in a later file is still counted stalled"
# A claim without its jobs is "not run", never a verdict.
[[ $(verdict arrest-z "$DIR/honest.log") == "not run"* ]] || fail "arrest-z without jobs: $(verdict arrest-z "$DIR/honest.log")"
# Claims of the text turn with their numbers too (revision 2's new claims): on
# the honest file without its k_n = 2e5 frictional jobs (marked failed: not
# read), the run length (~10^6 steps against the paper's 3-8 10^6) is not
# reproduced and the RCP proxy is; five times the steps, and phi_f lowered by
# 0.05, turn both.
cp "$DIR/honest.db" "$DIR/text.db"
sqlite3 "$DIR/text.db" "UPDATE jobs SET state = 'failed', reason = 'left out by the test' WHERE mu > 0 AND kn = 200000"
"$GS" report --db "$DIR/text.db" --out "$DIR/text" > "$DIR/text.log"
[[ $(verdict method-run-length "$DIR/text.log") == "not reproduced"* ]] ||
  fail "method-run-length at ~10^6 steps: $(verdict method-run-length "$DIR/text.log")"
[[ $(verdict fig5-rcp "$DIR/text.log") == reproduced* ]] || fail "fig5-rcp on the honest file: $(verdict fig5-rcp "$DIR/text.log")"
sqlite3 "$DIR/text.db" "UPDATE results SET steps = 5 * steps, phi_final = phi_final - 0.05
  WHERE job_id IN (SELECT job_id FROM jobs WHERE mu = 0 AND kn = 200000)"
"$GS" report --db "$DIR/text.db" --out "$DIR/text5" > "$DIR/text5.log"
# (its μ > 0 points left out: open, naming them — a claim over points judges all of them or none)
[[ $(verdict method-run-length "$DIR/text5.log") == open* ]] ||
  fail "method-run-length at ~5 10^6 steps, its mu > 0 points left out: $(verdict method-run-length "$DIR/text5.log")"
grep -A12 'id="method-run-length"' "$DIR/text5/report.md" | grep -q "not run yet at this scale: μ = 0.1, μ = 0.2, μ = 0.5, μ = 1, μ = 10" ||
  fail "method-run-length does not name the points left out"
# … and with every point back (the file holds μ = 0 and 0.5: its μ = 0.5 piles copied as fig 2's other μ),
# each at ~5 10^6 steps: reproduced.
sqlite3 "$DIR/text.db" "UPDATE jobs SET state = 'done', reason = NULL WHERE reason = 'left out by the test'"
for m in 0.1:g 0.2:h 1:i 10:j; do
  python3 "$SRC/tests/copy_jobs.py" "$DIR/text.db" --prefix "${m#*:}" --mu "${m%%:*}" \
    --jobs "SELECT job_id FROM jobs WHERE state = 'done' AND mu = 0.5 AND kn = 200000 AND eps = 0.88" > /dev/null
done
sqlite3 "$DIR/text.db" "UPDATE results SET steps = 5000000 + 100000 * (rowid % 5)
  WHERE job_id IN (SELECT job_id FROM jobs WHERE kn = 200000)"
"$GS" report --db "$DIR/text.db" --out "$DIR/text5all" > "$DIR/text5all.log"
[[ $(verdict method-run-length "$DIR/text5all.log") == reproduced* ]] ||
  fail "method-run-length at ~5 10^6 steps: $(verdict method-run-length "$DIR/text5all.log")"
[[ $(verdict fig5-rcp "$DIR/text5.log") == "not reproduced"* ]] || fail "fig5-rcp at phi_f 0.59: $(verdict fig5-rcp "$DIR/text5.log")"
# A flow that did not arrest is a seed of its point and fails arrest-arrests;
# z is judged on the seeds that arrested, saying so. Revision 1's flow-arrest
# file (schema 4: merged from a migrated copy, the file left as it is) with its
# jobs moved to revision 2's incline and its two stalled, still-flowing seeds
# marked did_not_arrest.
cp "$SRC/studies/results/flow_arrest.db" "$DIR/fa_v4.db"
"$GS" merge "$DIR/fa_v4.db" --into "$DIR/fa.db" > "$DIR/fa_merge.log" 2>&1
grep -q "(schema version 4, read from a migrated copy)" "$DIR/fa_merge.log" || fail "merge of a version-4 file: $(cat "$DIR/fa_merge.log")"
[[ $(sqlite3 "$DIR/fa_v4.db" "PRAGMA user_version") == 4 ]] || fail "merge migrated its input in place"
sqlite3 "$DIR/fa.db" "UPDATE jobs SET flow_tilt = 22, params_json = json_set(params_json, '\$.flow_tilt', 22.0);
  UPDATE jobs SET state = 'did_not_arrest' WHERE state = 'stalled'"
"$GS" report --db "$SRC/studies/results/fig2.db" --db "$DIR/fa.db" --out "$DIR/fa" > "$DIR/fa.log"
[[ $(verdict arrest-arrests "$DIR/fa.log") == "not reproduced"* ]] || fail "arrest-arrests: $(verdict arrest-arrests "$DIR/fa.log")"
grep -q "2 of 4 seeds arrested; seed 2 did not: KE per grain 4.07 mgd" "$DIR/fa/report.md" || fail "arrest-arrests does not name the seeds"
grep -q "2 of 4 planned seeds arrested; judged on those (seeds 2, 4 did not: arrest-arrests); fewer arrested" "$DIR/fa/report.md" ||
  fail "arrest-z does not count the seeds that arrested"
[[ $(verdict arrest-z "$DIR/fa.log") == open* ]] || fail "arrest-z on 2 arrested seeds of 4: $(verdict arrest-z "$DIR/fa.log")"
# `studies` counts them in a column of their own.
"$GS" studies --db "$DIR/fa.db" > "$DIR/fa_studies.txt"
grep -q "did not arrest" "$DIR/fa_studies.txt" && awk '$1 == "flow_arrest" && $5 == 2 && $6 == 0 { ok = 1 } END { exit !ok }' "$DIR/fa_studies.txt" ||
  fail "studies: no did-not-arrest column of 2: $(cat "$DIR/fa_studies.txt")"
# Both scales side by side (issue 52): the honest file's frictionless jobs
# copied as the paper's scale (N = 20000 in 20 d x 20 d, new identities), z
# raised by 0.05 there. The headline is the paper's scale once its seeds are
# done: not reproduced (20 d), today's reproduced beside it, and the finite-size
# line gives the 0.05; a claim with no 20 d jobs keeps its 10 d headline.
cp "$DIR/honest.db" "$DIR/paper.db"
python3 "$SRC/tests/copy_jobs.py" "$DIR/paper.db" --jobs "SELECT job_id FROM jobs WHERE state = 'done' AND mu = 0" \
  --prefix p --scale 20000 20 20 --dz 0.05 > /dev/null
python3 - "$DIR/paper.db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.execute("PRAGMA foreign_keys = OFF")
db.execute("DELETE FROM study_jobs WHERE job_id NOT IN (SELECT job_id FROM jobs WHERE N = 20000)")
db.execute("DELETE FROM results WHERE job_id NOT IN (SELECT job_id FROM jobs WHERE N = 20000)")
db.execute("DELETE FROM distributions WHERE job_id NOT IN (SELECT job_id FROM jobs WHERE N = 20000)")
for t in ("runs", "checkpoints", "final_grains", "job_history", "job_progress", "study_jobs_left"):
    db.execute(f"DELETE FROM {t} WHERE job_id NOT IN (SELECT job_id FROM jobs WHERE N = 20000)")
db.execute("DELETE FROM jobs WHERE N != 20000")
db.commit()
PY
"$GS" report --db "$DIR/honest.db" --db "$DIR/paper.db" --out "$DIR/scales" > "$DIR/scales.log"
[[ $(verdict fig2-z-frictionless-088 "$DIR/scales.log") == "not reproduced"* ]] ||
  fail "the paper's scale is not the headline: $(verdict fig2-z-frictionless-088 "$DIR/scales.log")"
grep -q "| reproduced | not reproduced | \*\*not reproduced\*\* (20 d) |" "$DIR/scales/report.md" || fail "the table lacks both scales"
grep -q "### <a id=\"fig2-z-frictionless-088\"></a>fig2-z-frictionless-088 — not reproduced (20 d)" "$DIR/scales/report.md" ||
  fail "the section's headline is not the paper's scale"
grep -qE "Finite-size line\*\*: ours at 20 d − at 10 d = 0\.050* ± " "$DIR/scales/report.md" ||
  fail "no finite-size line: $(grep 'Finite-size' "$DIR/scales/report.md" | head -2)"
grep -q "id=\"fig2-z-frictional\"></a>fig2-z-frictional — reproduced (10 d)" "$DIR/scales/report.md" ||
  fail "a claim without 20 d jobs lost its 10 d headline"
# A claim over several points with only some run at 20 d (the split peak "at every μ", μ = 0 alone) is open
# there, naming the points not run, and keeps its 10 d headline; claims of fig 7's stiff series, which the
# paper's scale has not run (its μ = 0 jobs are fig 2's k_n = 2·10⁵), are not run there, not judged from 2·10⁵.
grep -qE "\| open \| \*\*[a-z ]+\*\* \(10 d\) \|$" <(grep '(#fig5-split-peak)' "$DIR/scales/report.md") ||
  fail "fig5-split-peak at 20 d with μ = 0 alone: $(grep '(#fig5-split-peak)' "$DIR/scales/report.md" | tail -c 80)"
grep -A14 'id="fig5-split-peak"' "$DIR/scales/report.md" | grep -q "not run yet at this scale: μ = 0.1, μ = 0.2, μ = 0.5, μ = 1, μ = 10" ||
  fail "fig5-split-peak does not name the points not run at 20 d"
for c in fig7-overlaps fig6-alpha-stiff-frictionless; do
  grep "(#$c)" "$DIR/scales/report.md" | grep -q "| not run | \*\*" || fail "$c is judged at 20 d from k_n = 2·10⁵ alone"
done
grep -q "N = 20 000 in 20 d × 20 d, ε = 0.88" "$DIR/scales/figures/fig2.svg" && grep -q 'opacity="0.4"' "$DIR/scales/figures/fig2.svg" ||
  fail "figure 2 does not draw the paper's scale with today's lighter beside it"
# Speed against error (issue 51, item 7): rev2's six μ = 0.5 piles copied as
# each setting of rev2_accuracy.json, z offset per setting (dt_factor 0.01: 0,
# 0.02: +0.001, 0.1: +0.004, 0.2: +0.06 — outside ±0.02 —, the rest +0.002,
# with a ±0.001 jitter by seed) and the wall time as 1/dt_factor: the coarsest
# time step equal to the finest is 0.1, the table and the figure say so.
python3 - "$SRC/studies/results/rev2.db" "$DIR/acc.db" <<'PY'
import json, shutil, sqlite3, sys
shutil.copy(sys.argv[1], sys.argv[2])
db = sqlite3.connect(sys.argv[2])
db.execute("PRAGMA foreign_keys = OFF")
# The settings' own jobs, as far as the queue ran them, go: the made-up ones below take their places.
settings_sql = "dt_factor != 0.05 OR skin != 0.1 OR ke_check_every != 1000"
for table in ("results", "distributions", "study_jobs", "checkpoints", "job_progress", "job_history", "runs"):
    db.execute(f"DELETE FROM {table} WHERE job_id IN (SELECT job_id FROM jobs WHERE {settings_sql})")
db.execute(f"DELETE FROM jobs WHERE {settings_sql}")
base = db.execute("SELECT job_id, seed FROM jobs WHERE state = 'done' AND mu = 0.5 AND eps = 0.88 AND kn = 200000 AND "
                  "init_ke = 0 AND contact = 'hooke' AND flow_tilt = 0 AND phi_i = 0.13 AND seed <= 6").fetchall()
assert len(base) == 6, base
settings = [("dt_factor", 0.01, 0.0), ("dt_factor", 0.02, 0.001), ("dt_factor", 0.1, 0.004), ("dt_factor", 0.2, 0.06),
            ("skin", 0.05, 0.002), ("skin", 0.2, 0.002), ("skin", 0.3, 0.002), ("ke_check_every", 250, 0.002),
            ("ke_check_every", 4000, 0.002)]
for k, (knob, value, dz) in enumerate(settings):
    for job, seed in base:
        new = "a" + format(k, "x") + job[2:]
        for table in ("jobs", "results", "study_jobs"):
            cols = [r[1] for r in db.execute(f"PRAGMA table_info({table})")]
            for row in db.execute(f"SELECT * FROM {table} WHERE job_id = ?", (job,)).fetchall():
                r = dict(zip(cols, row)); r["job_id"] = new
                if table == "jobs":
                    r[knob] = value
                    p = json.loads(r["params_json"]); p[knob] = value; r["params_json"] = json.dumps(p)
                if table == "results":
                    r["coordination_number"] += dz + (0.001 if seed % 2 else -0.001)
                    r["wall_s"] = 10.0 / (value if knob == "dt_factor" else 0.05)
                    r["steps"] = int(30000 / (value if knob == "dt_factor" else 0.05))
                db.execute(f"INSERT INTO {table} ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})", [r[c] for c in cols])
db.commit()
PY
"$GS" report --db "$DIR/acc.db" --out "$DIR/acc" > "$DIR/acc.log"
# The settings' jobs are no jobs of the claims (the scene fixes the skin and the KE-check cadence too):
# the claims read the default setting's jobs as before.
[[ $(verdict fig2-z-frictional "$DIR/acc.log") == reproduced* && $(verdict fig1-phi "$DIR/acc.log") == "not reproduced"* ]] ||
  fail "the speed-against-error settings entered the claims: $(verdict fig2-z-frictional "$DIR/acc.log")"
grep -q "\*\*The coarsest time step whose z and φᶠ equal the finest's: dt_factor 0.1\*\*: a job takes 10.00 times fewer steps than at 0.01 (10.00 times less wall time, as the jobs ran)" "$DIR/acc/report.md" ||
  fail "speed against error: $(grep -A14 '## Speed against error' "$DIR/acc/report.md")"
grep -q "| dt_factor 0.2 | 6 | 0.060 .* | different, equal |" "$DIR/acc/report.md" || fail "dt_factor 0.2 is not different in z"
[[ -s "$DIR/acc/figures/accuracy.svg" && -s "$DIR/acc/figures/accuracy_phi.svg" ]] || fail "no speed-against-error figures"
grep -q "| dt_factor 0.01 (the finest) | 6 | — | — | — | 1000 | 3.00 | 1× |" "$DIR/acc/report.md" || fail "the finest setting's row"
# report.html: the same table as cells, none of them a stray bar or markdown
grep -q "<tr><td>dt_factor 0.2</td><td>6</td><td>0.060 " "$DIR/acc/report.html" || fail "report.html: dt_factor 0.2's row"
! grep -q "<td>|</td>\|<td>| \|\*\*The coarsest" "$DIR/acc/report.html" || fail "report.html: markdown left in the speed-against-error section"
grep -q "<strong>The coarsest time step" "$DIR/acc/report.html" || fail "report.html: the coarsest time step is not stated"
# A setting short of its seeds is a row that says so, in both pages.
cp "$DIR/acc.db" "$DIR/acc_short.db"
sqlite3 "$DIR/acc_short.db" "DELETE FROM results WHERE job_id IN (SELECT job_id FROM jobs WHERE dt_factor = 0.02);
  DELETE FROM study_jobs WHERE job_id IN (SELECT job_id FROM jobs WHERE dt_factor = 0.02);
  DELETE FROM jobs WHERE dt_factor = 0.02"
"$GS" report --db "$DIR/acc_short.db" --out "$DIR/acc_short" > /dev/null
grep -q "| dt_factor 0.02 | 0 | short of its seeds | — | — | — | — | —" "$DIR/acc_short/report.md" || fail "a setting short of its seeds"
grep -q "<tr><td>dt_factor 0.02</td><td>0</td><td>short of its seeds</td><td>—</td><td>—</td>" "$DIR/acc_short/report.html" ||
  fail "report.html: a setting short of its seeds"
echo "doctored database: two claims open on two seeds, reproduced on their four, not reproduced doctored; a fifth seed named, not counted; a mixed point is open, saying why; stalled jobs are counted and named; a claim without jobs is not run; two claims of the text turn with their numbers; flows that did not arrest are counted; both scales side by side; speed against error names the coarsest time step"
