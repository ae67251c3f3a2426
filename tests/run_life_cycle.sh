#!/usr/bin/env bash
# A study's life cycle: an edited study says which jobs left it and which are
# new (dry run and run), keeps the old membership queryable; `studies` lists
# it; `forget` and `gc` delete what they say; a job that ran out of steps,
# given a larger max_steps, continues from its final state and ends with the
# bits, and the history, of one run with the larger budget; a killed owner's
# job is said to be taken over, and gc --expired removes it once of no study.
set -euo pipefail
GS=$1 DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
q() { "$GS" query --db "$1" "$2" --format csv | tail -n +2; }
base='"N": 250, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5'
echo "{\"name\": \"life\", \"params\": {$base}, \"grid\": {\"mu\": [0, 0.5], \"seed\": [1, 2]}}" > life.json
"$GS" run life.json --db l.db --jobs 2 --quiet > /dev/null
echo "{\"name\": \"life\", \"estimated_cpu_hours\": 0.5, \"params\": {$base}, \"grid\": {\"mu\": [0.5, 1], \"seed\": [1, 2]}}" > life.json
"$GS" run life.json --db l.db --dry-run > dry.txt
grep -q "study life changed since its last run: 2 jobs left it (kept in study_jobs_left; .*), 2 new" dry.txt ||
  fail "the dry run does not say what changed: $(head -3 dry.txt)"
# … and which parameter sets: those that differ among the changed jobs.
grep -qx "  left: mu=0 seed=1; mu=0 seed=2" dry.txt || grep -qx "  left: mu=0 seed=2; mu=0 seed=1" dry.txt ||
  fail "the dry run does not list the sets that left: $(cat dry.txt)"
grep -qx "  joined: mu=1 seed=1; mu=1 seed=2" dry.txt || grep -qx "  joined: mu=1 seed=2; mu=1 seed=1" dry.txt ||
  fail "the dry run does not list the sets that joined: $(cat dry.txt)"
"$GS" run life.json --db l.db --jobs 2 > run.txt 2>&1
grep -q "study life changed since its last run: 2 jobs left it" run.txt || fail "the run does not say what changed: $(head -3 run.txt)"
[[ $(q l.db "SELECT count(*) FROM study_jobs_left l JOIN jobs j USING (job_id) WHERE j.mu = 0") == 2 ]] ||
  fail "the jobs that left are not in study_jobs_left"
# Each attempt records its thread's CPU seconds beside its wall seconds: more than nothing, at most its
# wall time (a thread cannot run longer than the clock, to the clocks' resolution).
[[ $(q l.db "SELECT count(*) FROM runs WHERE status = 'converged'") -gt 0 ]] || fail "no converged runs"
[[ $(q l.db "SELECT count(*) FROM runs WHERE status = 'converged' AND NOT (cpu_s > 0 AND cpu_s <= wall_s + 0.01)") == 0 ]] ||
  fail "runs' CPU seconds: $(q l.db "SELECT status, wall_s, cpu_s FROM runs")"
"$GS" studies --db l.db > studies.txt
# (the estimate is the study file's as last run: the edited file's 0.5)
grep -qE '^life +4 +4 +0 +0 +0 +0 +[0-9.]+ +0\.5 +2 ' studies.txt || fail "studies: $(cat studies.txt)"
# The same cases in another order: said so (dry run and run), and the jobs then run in the file's order.
echo "{\"name\": \"life\", \"estimated_cpu_hours\": 0.5, \"params\": {$base}, \"grid\": {\"mu\": [1, 0.5], \"seed\": [1, 2]}}" > life.json
"$GS" run life.json --db l.db --dry-run > dry2.txt
grep -q "study life changed since its last run: the same jobs, in a new order: they run in the file's order" dry2.txt ||
  fail "the dry run does not say the order changed: $(head -3 dry2.txt)"
"$GS" run life.json --db l.db --jobs 1 > run2.txt 2>&1
grep -q "the same jobs, in a new order" run2.txt || fail "the run does not say the order changed: $(head -3 run2.txt)"
[[ $(q l.db "SELECT j.mu FROM study_jobs s JOIN jobs j USING (job_id) ORDER BY s.rowid LIMIT 1") == 1.0 ]] ||
  fail "the first job to run is not the file's first: $(q l.db "SELECT j.mu FROM study_jobs s JOIN jobs j USING (job_id) ORDER BY s.rowid")"

# forget and gc: say what they delete, and delete only that.
"$GS" forget life --db l.db > forget.txt
grep -q "forgot study life: 4 jobs unlinked" forget.txt || fail "forget: $(cat forget.txt)"
"$GS" status --db l.db > orphans.txt
grep -qx "(jobs of no study: \`granstudy gc\` removes them)" orphans.txt && grep -qE "^  done +6$" orphans.txt ||
  fail "status does not show the jobs of no study as their own block: $(cat orphans.txt)"
"$GS" gc --db l.db --dry-run > gcdry.txt
grep -qE "would delete 6 jobs of no study: 6 runs, 6 results, [0-9]+ distribution rows, [0-9]+ final grains, 6 checkpoints, [0-9]+ history rows, 0 progress rows" gcdry.txt || fail "gc --dry-run: $(cat gcdry.txt)"
[[ $(q l.db "SELECT count(*) FROM jobs") == 6 ]] || fail "gc --dry-run deleted something"
sqlite3 l.db "PRAGMA journal_mode = delete" > /dev/null  # as a shard file has it
"$GS" gc --db l.db > gc.txt
grep -q "deleted 6 jobs of no study" gc.txt || fail "gc: $(cat gc.txt)"
[[ $(sqlite3 l.db "PRAGMA journal_mode") == delete ]] || fail "gc changed the file's journal"
for t in jobs runs results distributions final_grains checkpoints job_history study_jobs study_jobs_left studies; do
  [[ $(q l.db "SELECT count(*) FROM $t") == 0 ]] || fail "gc left rows in $t"
done
set +e
"$GS" forget nosuch --db l.db > bad.txt 2>&1
rc=$?
set -e
[[ $rc == 2 ]] && grep -q "no study nosuch" bad.txt || fail "forget of an unknown study: exit $rc, $(cat bad.txt)"
echo "life cycle: changes said, old membership kept, studies listed, forget and gc delete what they say"

# Out of steps, then continued with a larger budget: the bits of one long run.
echo "{\"name\": \"short\", \"params\": {$base, \"mu\": 0.5, \"max_steps\": 60000}}" > short.json
echo "{\"name\": \"long\", \"params\": {$base, \"mu\": 0.5}}" > long.json
set +e
"$GS" run short.json --db c.db --quiet > short.txt 2>&1
set -e
[[ $(q c.db "SELECT state || ' ' || substr(reason, 1, 13) FROM jobs") == "failed not_converged" ]] || fail "the short job did not run out of steps"
grep -q "goes on from its final state instead when its study raises max_steps" short.txt ||
  fail "the run does not say how an exhausted job goes on: $(tail -3 short.txt)"
"$GS" run long.json --db c.db --dry-run > longdry.txt
grep -qE "new +would continue from step 60000 " longdry.txt || fail "the dry run does not say the job continues: $(cat longdry.txt)"
"$GS" run long.json --db c.db > long.txt 2>&1
grep -q "resuming at step 60000" long.txt || fail "the longer job did not continue from step 60000: $(cat long.txt)"
"$GS" run long.json --db straight.db --quiet > /dev/null
fp() { q "$1" "SELECT r.steps, r.coordination_number, r.phi_final, r.contacts FROM results r JOIN study_jobs USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'long'"; q "$1" "SELECT g.id, g.x, g.y, g.z, g.vx FROM final_grains g JOIN study_jobs USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'long' ORDER BY g.id"; }
diff <(fp c.db) <(fp straight.db) > /dev/null || fail "the continued job's results differ from one long run's"
# It carries its start (item 7 of issue 53): the same history as one long
# run from step 0, the earlier attempt among its runs, and gc of the earlier
# job (now of no study, as the run's message suggests) takes none of it.
long_id=$(q c.db "SELECT job_id FROM study_jobs JOIN studies s USING (study_id) WHERE s.name = 'long'")
hist() { q "$1" "SELECT h.step, h.time, h.ke_per_grain, h.contacts_per_grain FROM job_history h JOIN study_jobs USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'long' ORDER BY h.step"; }
diff <(hist c.db) <(hist straight.db) > /dev/null ||
  fail "the continued job's history is not one long run's (it starts at step $(hist c.db | head -1 | cut -d, -f1))"
[[ $(q c.db "SELECT count(*) FROM runs WHERE job_id = '$long_id' AND start_step = 0") == 1 ]] ||
  fail "the continued job does not carry its first attempt"
"$GS" forget short --db c.db > /dev/null
"$GS" gc --db c.db > /dev/null
[[ $(q c.db "SELECT min(step) FROM job_history WHERE job_id = '$long_id'") == "$(hist straight.db | head -1 | cut -d, -f1)" ]] ||
  fail "gc took the continued job's early history"
"$GS" plot "$long_id" --db c.db --out cont > /dev/null
[[ $(sed -n 2p cont.csv | cut -d, -f1) == "$(hist straight.db | head -1 | cut -d, -f1)" ]] || fail "plot of the continued job misses its start"
echo "continued from its final state at step 60000: the same results and final grains as one run of the larger budget"
# A report on a database of other scenes says so in one line, naming what it holds.
"$GS" report --db c.db --out rep > rep.txt
grep -q "^report: None of these databases' done jobs is of the scene the claims read .*they hold N = 250 in 5 d × 5 d" rep.txt ||
  fail "report does not say on its output that its scenes are not the claims': $(tail -3 rep.txt)"
grep -q "None of these databases' done jobs is of the scene the claims read (N = 5000 grains in 10 d × 10 d" rep/report.md &&
  grep -q "they hold N = 250 in 5 d × 5 d, φⁱ = 0.3 (1 job)" rep/report.md || fail "the report does not say its scenes are not the claims': $(sed -n 5,7p rep/report.md)"

# A killed owner (item 9 of issue 53): `status` says the job's owner is gone
# and that the next run takes it over (no ETA from a dead process); once its
# study is forgotten, `gc` lists the job and keeps it, `gc --expired` deletes it.
echo "{\"name\": \"killed\", \"params\": {\"N\": 3000, \"Lx\": 10, \"Ly\": 10, \"phi_i\": 0.3, \"mu\": 0.5}}" > killed.json
"$GS" run killed.json --db k.db --checkpoint-every 0.3 --quiet > killed.txt 2>&1 &
pid=$!
for _ in $(seq 100); do
  sleep 0.2
  [[ $(q k.db "SELECT count(*) FROM job_progress" 2> /dev/null) == 1 ]] && break
done
kill -KILL "$pid"
wait "$pid" 2> /dev/null || true
"$GS" status --db k.db > dead.txt
grep -qE "^  [0-9a-f]{16}  owner on $(hostname) gone \(its process \(pid $pid\) is gone\), last at step [0-9]+ .*: the next run takes it over$" dead.txt ||
  fail "status of a killed owner's job: $(cat dead.txt)"
grep -q "ETA" dead.txt && fail "status gives a dead owner's job an ETA: $(cat dead.txt)"
"$GS" forget killed --db k.db > /dev/null
"$GS" gc --db k.db > gc1.txt
grep -q "1 job of no study left running by an owner that is gone (kept; gc --expired deletes them)" gc1.txt ||
  fail "gc does not list the abandoned job: $(cat gc1.txt)"
[[ $(q k.db "SELECT count(*) FROM jobs") == 1 ]] || fail "gc without --expired deleted the abandoned job"
"$GS" gc --db k.db --expired > gc2.txt
grep -q "deleted 1 job of no study" gc2.txt || fail "gc --expired: $(cat gc2.txt)"
[[ $(q k.db "SELECT count(*) FROM jobs") == 0 ]] || fail "gc --expired left the abandoned job"
echo "a killed owner: status says so, gc lists its job and --expired deletes it"
