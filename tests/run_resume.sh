#!/usr/bin/env bash
# Kill a sweep with SIGKILL mid-run (twice), stop it with SIGTERM once, resume
# (also from a results-only file of it, which keeps the in-flight checkpoints),
# and check that the results (and each job's history) equal an uninterrupted
# run's bit for bit and that
# the database is intact.
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
cat > tiny.json <<'JSON'
{"name": "tiny", "params": {"N": 250, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5},
 "grid": {"mu": [0, 0.5], "seed": [1, 2]}}
JSON
q() { "$GS" query --db "$1" "$2" --format csv; }
fingerprint() {
  q "$1" "SELECT job_id, coordination_number, phi_final, n_bulk, steps, contacts, mean_overlap FROM results ORDER BY job_id"
  q "$1" "SELECT job_id, id, x, y, z, vx, vy, vz FROM final_grains ORDER BY job_id, id"
  q "$1" "SELECT job_id, kind, bin, value FROM distributions ORDER BY job_id, kind, bin"
  q "$1" "SELECT job_id, step, time, ke_per_grain, rotational_share, contacts_per_grain, neighbor_builds FROM job_history ORDER BY job_id, step"
}

"$GS" run tiny.json --db straight.db --jobs 2 --quiet > /dev/null

# SIGKILL twice while jobs are running, with checkpoints every 0.2 s.
for attempt in 1 2; do
  "$GS" run tiny.json --db killed.db --jobs 2 --checkpoint-every 0.2 --quiet > /dev/null 2>&1 &
  pid=$!
  sleep 1.2
  kill -9 "$pid"
  wait "$pid" 2>/dev/null || true
done
ckpts=$(q killed.db "SELECT count(*) FROM checkpoints WHERE final = 0" | tail -1)
[[ "$ckpts" -ge 1 ]] || { echo "no mid-run checkpoint was written before SIGKILL"; exit 1; }

# SIGTERM: checkpoint and exit 143 within seconds, everything committed.
"$GS" run tiny.json --db killed.db --jobs 2 --checkpoint-every 0.2 --quiet > /dev/null 2>&1 &
pid=$!
sleep 1.0
t0=$(date +%s.%N)
kill -TERM "$pid"
set +e
wait "$pid"
rc=$?
set -e
t1=$(date +%s.%N)
[[ $rc -eq 143 ]] || { echo "SIGTERM: exit $rc, expected 143"; exit 1; }
awk -v a="$t0" -v b="$t1" 'BEGIN { exit !(b - a < 5) }' || { echo "SIGTERM took more than 5 s"; exit 1; }
running=$(q killed.db "SELECT count(*) FROM jobs WHERE state = 'running'" | tail -1)
[[ "$running" -eq 0 ]] || { echo "jobs left running after SIGTERM"; exit 1; }

# A results-only file of the stopped sweep keeps the checkpoints of the jobs
# not ended (and no other state): the sweep continues from it, from those
# steps, to the same results.
in_flight=$(q killed.db "SELECT count(*) FROM checkpoints c JOIN jobs j USING (job_id) WHERE j.state IN ('pending', 'running')" | tail -1)
[[ "$in_flight" -ge 1 ]] || { echo "no job in flight with a checkpoint after SIGTERM"; exit 1; }
"$GS" merge killed.db --into slim.db --results-only > /dev/null 2>&1
[[ $(q slim.db "SELECT count(*) FROM checkpoints WHERE final = 0" | tail -1) == "$in_flight" ]] ||
  { echo "the results-only file did not keep the $in_flight checkpoints of the jobs in flight"; exit 1; }
[[ $(q slim.db "SELECT (SELECT count(*) FROM final_grains) + (SELECT count(*) FROM checkpoints WHERE final = 1)" | tail -1) == 0 ]] ||
  { echo "the results-only file holds an ended job's state"; exit 1; }
"$GS" merge slim.db --into continued.db > /dev/null 2>&1
continued_runs="SELECT count(*) FROM runs WHERE start_step > 0 AND status = 'converged'"
before=$(q continued.db "$continued_runs" | tail -1)
"$GS" run tiny.json --db continued.db --jobs 2 --quiet > /dev/null
[[ $(( $(q continued.db "$continued_runs" | tail -1) - before )) -ge "$in_flight" ]] ||
  { echo "the jobs in flight did not continue from the results-only file's checkpoints"; exit 1; }
results() { q "$1" "SELECT job_id, coordination_number, phi_final, n_bulk, steps, contacts, mean_overlap FROM results ORDER BY job_id"; }
cmp <(results straight.db) <(results continued.db) ||
  { echo "the sweep continued from the results-only file gives other results"; exit 1; }

# The stopped sweep's study edited to watch for longer (stall_time 300): its
# jobs are new jobs, but the same runs. Those done take their records (none
# runs again), those paused go on from their checkpoints, those not started
# start; all end with the bits of the uninterrupted run at the default rule.
cp killed.db edited.db
sed 's/"bulk_top": 1.5}/"bulk_top": 1.5, "stall_time": 300}/' tiny.json > tiny300.json
grep -q '"stall_time": 300' tiny300.json || { echo "tiny300.json has no stall_time"; exit 1; }
ended=$(q edited.db "SELECT count(*) FROM jobs WHERE state = 'done'" | tail -1)
unstarted=$(q edited.db "SELECT count(*) FROM jobs j WHERE state = 'pending' AND NOT EXISTS (SELECT 1 FROM checkpoints c WHERE c.job_id = j.job_id)" | tail -1)
"$GS" run tiny300.json --db edited.db --dry-run > dry300.txt
[[ $(grep -c 'done as job [0-9a-f]* (the same run)' dry300.txt) == "$ended" ]] ||
  { echo "the dry run does not carry the $ended done jobs:"; cat dry300.txt; exit 1; }
[[ $(grep -c 'would continue from step [1-9]' dry300.txt) == "$in_flight" ]] ||
  { echo "the dry run does not continue the $in_flight paused jobs:"; cat dry300.txt; exit 1; }
[[ $(grep -cE '^  [0-9a-f]{16} +[a-z]+ +would run ' dry300.txt) == "$unstarted" ]] || { echo "the dry run runs more than the $unstarted jobs not started:"; cat dry300.txt; exit 1; }
grep -q "$(( in_flight + unstarted )) of 4 jobs would run" dry300.txt || { cat dry300.txt; exit 1; }
run300=$("$GS" run tiny300.json --db edited.db --jobs 2 2>&1)
grep -q "repeat done jobs under a longer stall rule or another budget" <<< "$run300" ||
  grep -q "repeats a done job under a longer stall rule" <<< "$run300" || { echo "the run does not say what it carried: $run300"; exit 1; }
[[ $(grep -c "^start " <<< "$run300") == $(( in_flight + unstarted )) ]] || { echo "the edited study ran a done job again: $run300"; exit 1; }
[[ $(grep -c "resuming at step" <<< "$run300") == "$in_flight" ]] || { echo "the paused jobs did not resume: $run300"; exit 1; }
by_params() {
  q "$1" "SELECT j.mu, j.seed, j.state, r.coordination_number, r.phi_final, r.n_bulk, r.steps, r.contacts, r.mean_overlap
    FROM results r JOIN jobs j USING (job_id) JOIN study_jobs USING (job_id) JOIN studies s USING (study_id)
    WHERE s.name = 'tiny' ORDER BY j.mu, j.seed"
  q "$1" "SELECT j.mu, j.seed, g.id, g.x, g.z, g.vx FROM final_grains g JOIN jobs j USING (job_id) JOIN study_jobs
    USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'tiny' ORDER BY j.mu, j.seed, g.id"
  q "$1" "SELECT j.mu, j.seed, h.step, h.ke_per_grain FROM job_history h JOIN jobs j USING (job_id) JOIN study_jobs
    USING (job_id) JOIN studies s USING (study_id) WHERE s.name = 'tiny' ORDER BY j.mu, j.seed, h.step"
}
cmp <(by_params straight.db) <(by_params edited.db) > /dev/null ||
  { echo "the edited study's jobs differ from the uninterrupted run:"; diff <(by_params straight.db) <(by_params edited.db) | head; exit 1; }
[[ $(q edited.db "SELECT count(*) FROM jobs j JOIN study_jobs USING (job_id) WHERE j.stall_time = 300 AND j.state = 'done'" | tail -1) == 4 ]] ||
  { echo "the edited study's jobs are not all done at stall_time 300"; exit 1; }
# The paused jobs the edit left behind (of no study now) keep their checkpoints in the database, but a
# results-only file, which keeps the checkpoints a sweep can resume from, has no place for them.
[[ $(q edited.db "SELECT count(*) FROM checkpoints c WHERE c.final = 0 AND c.job_id NOT IN (SELECT job_id FROM study_jobs)" | tail -1) == "$in_flight" ]] ||
  { echo "the jobs the edit left behind lost their checkpoints"; exit 1; }
"$GS" merge edited.db --into edited_slim.db --results-only > /dev/null 2>&1
[[ $(q edited_slim.db "SELECT count(*) FROM checkpoints" | tail -1) == 0 ]] ||
  { echo "the results-only file keeps the checkpoints of jobs of no study"; exit 1; }

"$GS" run tiny.json --db killed.db --jobs 2 --quiet > /dev/null
resumed=$(q killed.db "SELECT count(*) FROM runs WHERE start_step > 0" | tail -1)
[[ "$resumed" -ge 1 ]] || { echo "no job was resumed from a checkpoint"; exit 1; }

fingerprint straight.db > straight.txt
fingerprint killed.db > killed.txt
cmp straight.txt killed.txt || { echo "resumed results differ from the uninterrupted run"; diff straight.txt killed.txt | head; exit 1; }
[[ $(q killed.db "PRAGMA integrity_check" | tail -1) == ok ]] || { echo "integrity_check failed"; exit 1; }
echo "resume after SIGKILL x2 and SIGTERM: $(wc -l < killed.txt) rows identical, $resumed resumed attempts"
