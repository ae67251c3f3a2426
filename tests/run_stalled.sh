#!/usr/bin/env bash
# A job whose kinetic energy stops falling ends as `stalled` (engine/stall.hpp)
# instead of running to max_steps: the sweep ends (exit 0), the job is
# measured and its final state kept (export shows it), status says why, the
# figures leave it out, a second run leaves it alone, and --retry-stalled
# runs it again from step 0.
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*"; exit 1; }
# Job 1 settles on the bed. Job 2 has no gravity and no bed: its grains fly
# apart after a few collisions, and their kinetic energy then stays constant.
cat > stall.json <<'JSON'
{"name": "stall", "params": {"N": 12, "Lx": 3.5, "Ly": 3.5, "phi_i": 0.15, "ke_stop": 1e-3,
 "bulk_bottom": 0.5, "bulk_top": 0.5, "stall_time": 2, "max_steps": 10000000},
 "cases": [{"seed": 1}, {"seed": 2, "gravity": 0, "bed": false, "init_ke": 1}]}
JSON
q() { "$GS" query --db s.db "$1" --format csv | tail -n +2; }
out=$("$GS" run stall.json --db s.db --jobs 2 2>&1) || fail "run exited $?: $out"
grep -q "STALLED" <<< "$out" || fail "no STALLED line: $out"
grep -q "stall: 2 jobs: 1 done, 1 stalled, 0 failed, 0 not finished" <<< "$out" || fail "summary: $out"
[[ $(q "SELECT count(*) FROM jobs WHERE state = 'stalled' AND gravity = 0 AND reason LIKE 'stalled at step %most KE in grains id %'") == 1 ]] ||
  fail "the weightless job is not stalled with its reason: $(q "SELECT seed, state, reason FROM jobs")"
[[ $(q "SELECT count(*) FROM runs WHERE status = 'stalled'") == 1 ]] || fail "no stalled run"
# It stopped within one KE check of stall_time after its last progress, far from max_steps.
steps=$(q "SELECT r.steps FROM results r JOIN jobs j USING (job_id) WHERE j.state = 'stalled'")
[[ "$steps" -lt 1000000 ]] || fail "stalled only at step $steps"
# Measured and kept: export writes its 12 grains.
job=$(q "SELECT job_id FROM jobs WHERE state = 'stalled'")
"$GS" export "$job" --db s.db --out stalled.dump
[[ $(awk '/ITEM: NUMBER OF ATOMS/{getline; print}' stalled.dump) == 12 ]] || fail "export of the stalled job"
# status names it and says why.
"$GS" status --db s.db > status.txt
grep -q "stalled jobs:" status.txt && grep -qE "$job  \[[a-z]+\]  stalled at step" status.txt || { cat status.txt; fail "status"; }
# … and, given the study file, which of its jobs it is.
"$GS" status stall.json --db s.db > status_file.txt
grep -qE "$job  \[stall\]  bed=false gravity=0 init_ke=1 seed=2  stalled at step" status_file.txt ||
  { cat status_file.txt; fail "status STUDY.json does not name the stalled job's keys"; }
# A second run has nothing to do.
again=$("$GS" run stall.json --db s.db --dry-run)
grep -q "0 of 2 jobs would run" <<< "$again" || fail "a stalled job would run again: $again"
# --retry-stalled runs it again from step 0, its old results removed: the
# same engine stalls it at the same step, with the same measurements.
before=$(q "SELECT r.steps, r.coordination_number, r.phi_final FROM results r JOIN jobs j USING (job_id) WHERE j.state = 'stalled'")
grep -q "1 of 2 jobs would run" <<< "$("$GS" run stall.json --db s.db --dry-run --retry-stalled)" || fail "--retry-stalled --dry-run"
retry=$("$GS" run stall.json --db s.db --retry-stalled 2>&1) || fail "retry exited $?: $retry"
grep -q "stall: 1 stalled job made pending, to run again from step 0" <<< "$retry" || fail "retry message: $retry"
grep -q "stall: 2 jobs: 1 done, 1 stalled, 0 failed, 0 not finished" <<< "$retry" || fail "retry summary: $retry"
[[ $(q "SELECT count(*) FROM runs WHERE status = 'stalled'") == 2 ]] || fail "the retry left no second stalled run"
[[ $(q "SELECT count(*) FROM runs WHERE job_id = '$job' AND start_step = 0") == 2 ]] || fail "the retry did not start at step 0"
after=$(q "SELECT r.steps, r.coordination_number, r.phi_final FROM results r JOIN jobs j USING (job_id) WHERE j.state = 'stalled'")
[[ "$after" == "$before" ]] || fail "the retried job differs: $before against $after"
[[ $(q "SELECT count(*) FROM final_grains WHERE job_id = '$job'") == 12 ]] || fail "final state after the retry"
# Watched for longer (stall_time 4, a new job), the stalled job goes on from its final state, and ends
# with the bits of one run at stall_time 4 from step 0, its earlier attempts among its runs.
sed 's/"stall_time": 2/"stall_time": 4/; s/"name": "stall"/"name": "stall4"/' stall.json > stall4.json
"$GS" run stall4.json --db s.db --dry-run > dry4.txt
grep -qE "new +would continue from step $steps " dry4.txt || fail "the dry run does not say the job continues: $(cat dry4.txt)"
# The job that settled under stall_time 2 is the same run under 4: its record is the new job's, it does not run
# again. Under a shorter rule (1), or a budget under its steps, it might have ended otherwise: it runs.
done_job=$(q "SELECT job_id FROM jobs WHERE state = 'done'")
grep -qE "new +done as job $done_job \(the same run\) seed=1" dry4.txt || fail "the settled job is not carried: $(cat dry4.txt)"
settled_steps=$(q "SELECT steps FROM results WHERE job_id = '$done_job'")
sed 's/"stall_time": 2/"stall_time": 1/; s/"name": "stall"/"name": "stall1"/' stall.json > stall1.json
sed "s/\"max_steps\": 10000000/\"max_steps\": $(( settled_steps - 1000 ))/; s/\"name\": \"stall\"/\"name\": \"short\"/" stall.json > short.json
for f in stall1.json short.json; do
  "$GS" run $f --db s.db --dry-run | grep -qE "new +would run +seed=1" || fail "$f carries the settled job: $("$GS" run $f --db s.db --dry-run)"
done
"$GS" run stall4.json --db s.db > run4.txt 2>&1 || true
grep -q "resuming at step $steps" run4.txt || fail "the longer-watched job did not continue from step $steps: $(cat run4.txt)"
"$GS" run stall4.json --db fresh4.db --quiet > /dev/null 2>&1 || true
fp() { "$GS" query --db "$1" "SELECT j.state, r.steps, r.ke_per_grain, r.contacts FROM results r JOIN jobs j USING (job_id)
  JOIN study_jobs USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'stall4' AND j.gravity = 0" --format csv
  "$GS" query --db "$1" "SELECT g.id, g.x, g.y, g.z, g.vx FROM final_grains g JOIN jobs j USING (job_id) JOIN study_jobs
  USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'stall4' AND j.gravity = 0 ORDER BY g.id" --format csv; }
grep -q "1 of them repeats a done job under a longer stall rule or another budget" run4.txt ||
  fail "the run does not say it carried the settled job: $(cat run4.txt)"
grep -q "^start  $done_job\|seed=1 .*resuming\|^start .* seed=1" run4.txt && fail "the settled job ran again: $(cat run4.txt)"
fps() { "$GS" query --db "$1" "SELECT j.state, r.steps, r.coordination_number, r.contacts, h.n FROM results r JOIN jobs j
  USING (job_id) JOIN study_jobs USING (job_id) JOIN studies s USING (study_id) JOIN (SELECT job_id, count(*) AS n FROM
  job_history GROUP BY job_id) h USING (job_id) WHERE s.name = 'stall4' AND j.gravity != 0" --format csv; }
[[ $(fps s.db) == "$(fps fresh4.db)" && $(fps s.db | sed -n 2p) == done,* ]] ||
  fail "the carried job differs from one run at stall_time 4: $(fps s.db) against $(fps fresh4.db)"
[[ $(fp fresh4.db | sed -n 2p) == stalled,* ]] || fail "at stall_time 4 the weightless job does not stall: $(fp fresh4.db | head -2)"
diff <(fp s.db) <(fp fresh4.db) > /dev/null || fail "the continued job differs from one run at stall_time 4: $(diff <(fp s.db) <(fp fresh4.db) | head -4)"
[[ $(q "SELECT count(*) FROM runs r JOIN jobs j USING (job_id) JOIN study_jobs USING (job_id) JOIN studies s USING (study_id)
  WHERE s.name = 'stall4' AND j.gravity = 0 AND r.status = 'stalled'") == 3 ]] ||
  fail "the continued job does not carry its earlier attempts (the run and the retry above) beside its own"
# The figures leave it out, and say so: figure 7's query over this study sees one job.
fig=$("$GS" figure fig7 --db s.db --study stall --studies . --out figs 2>&1) || fail "figure: $fig"
grep -q "1 stalled job left out" <<< "$fig" || fail "figure does not mention the stalled job: $fig"
[[ $(awk -F, 'NR == 2 {print $4}' figs/fig7.csv) == 1 ]] || { cat figs/fig7.csv; fail "fig7.csv counts the stalled job"; }
echo "stalled job: $job at step $steps"
