#!/usr/bin/env bash
# A study's life cycle: an edited study says which jobs left it and which are
# new (dry run and run), keeps the old membership queryable; `studies` lists
# it; `forget` and `gc` delete what they say; a job that ran out of steps,
# given a larger max_steps, continues from its final state and ends with the
# bits of one run with the larger budget.
set -euo pipefail
GS=$1 DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
q() { "$GS" query --db "$1" "$2" --format csv | tail -n +2; }
base='"N": 250, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5'
echo "{\"name\": \"life\", \"params\": {$base}, \"grid\": {\"mu\": [0, 0.5], \"seed\": [1, 2]}}" > life.json
"$GS" run life.json --db l.db --jobs 2 --quiet > /dev/null
echo "{\"name\": \"life\", \"params\": {$base}, \"grid\": {\"mu\": [0.5, 1], \"seed\": [1, 2]}}" > life.json
"$GS" run life.json --db l.db --dry-run > dry.txt
grep -q "study life changed since its last run: 2 jobs left it (kept in study_jobs_left; .*), 2 new" dry.txt ||
  fail "the dry run does not say what changed: $(head -3 dry.txt)"
"$GS" run life.json --db l.db --jobs 2 > run.txt 2>&1
grep -q "study life changed since its last run: 2 jobs left it" run.txt || fail "the run does not say what changed: $(head -3 run.txt)"
[[ $(q l.db "SELECT count(*) FROM study_jobs_left l JOIN jobs j USING (job_id) WHERE j.mu = 0") == 2 ]] ||
  fail "the jobs that left are not in study_jobs_left"
"$GS" studies --db l.db > studies.txt
grep -qE '^life +4 +4 +0 +0 +0 +[0-9.]+ +2 ' studies.txt || fail "studies: $(cat studies.txt)"

# forget and gc: say what they delete, and delete only that.
"$GS" forget life --db l.db > forget.txt
grep -q "forgot study life: 4 jobs unlinked" forget.txt || fail "forget: $(cat forget.txt)"
"$GS" gc --db l.db --dry-run > gcdry.txt
grep -q "would delete 6 jobs of no study: 6 runs, 6 results, 6 checkpoints" gcdry.txt || fail "gc --dry-run: $(cat gcdry.txt)"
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
"$GS" run long.json --db c.db > long.txt 2>&1
grep -q "resuming at step 60000" long.txt || fail "the longer job did not continue from step 60000: $(cat long.txt)"
"$GS" run long.json --db straight.db --quiet > /dev/null
fp() { q "$1" "SELECT r.steps, r.coordination_number, r.phi_final, r.contacts FROM results r JOIN study_jobs USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'long'"; q "$1" "SELECT g.id, g.x, g.y, g.z, g.vx FROM final_grains g JOIN study_jobs USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'long' ORDER BY g.id"; }
diff <(fp c.db) <(fp straight.db) > /dev/null || fail "the continued job's results differ from one long run's"
echo "continued from its final state at step 60000: the same results and final grains as one run of the larger budget"
