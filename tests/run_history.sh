#!/usr/bin/env bash
# A job's history and progress: `status` shows a running job's step, KE, rate
# and ETA as its owner wrote them, and a checkpointed job as paused at its
# step; the history kept is bounded, ends at the job's last step, and is the
# one `simulate --log` writes for the same parameters; `plot JOB` draws it;
# `plot --study` draws a study's means over seeds and names a wrong column.
set -euo pipefail
GS=$1 DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
q() { "$GS" query --db h.db "$1" --format csv | tail -n +2; }
cat > hist.json <<'JSON'
{"name": "hist", "params": {"N": 400, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5},
 "grid": {"mu": [0.5], "seed": [1, 2]}}
JSON

"$GS" run hist.json --db h.db --jobs 2 --checkpoint-every 0.3 --quiet > run1.txt 2>&1 &
pid=$!
seen=""
for _ in $(seq 100); do
  sleep 0.2
  "$GS" status --db h.db > st.txt 2>&1 || true
  if grep -qE '^  [0-9a-f]{16}  step [0-9]+ +KE/grain [0-9.e+-]+ -> 1e-08 +[0-9]+ steps/s  ETA ~' st.txt; then seen=1; break; fi
done
[[ -n $seen ]] || { kill "$pid"; fail "status never showed a running job's progress: $(cat st.txt)"; }
grep -q "running jobs (as their owners last wrote them" st.txt || fail "no running-jobs heading: $(cat st.txt)"
kill -TERM "$pid"
wait "$pid" || true
"$GS" status --db h.db > paused.txt
grep -qE '^  [0-9a-f]{16}  paused at step [0-9]+$' paused.txt || fail "a checkpointed job is not shown as paused: $(cat paused.txt)"
paused_step=$(sed -n 's/^  \([0-9a-f]\{16\}\)  paused at step \([0-9]*\)$/\2/p' paused.txt | head -1)
[[ $(q "SELECT count(*) FROM job_progress") == 0 ]] || fail "a paused job kept its progress row"

# With the default checkpoint cadence (60 s) a starting job's step, KE and ETA
# show within ~5 s: progress has a cadence of its own (--progress-every, 2 s).
echo '{"name": "slow", "params": {"N": 3000, "Lx": 10, "Ly": 10, "phi_i": 0.3, "mu": 0.5}}' > slow.json
start=$(date +%s.%N)
"$GS" run slow.json --db s.db --jobs 1 --quiet > slow.txt 2>&1 &
spid=$!
seen=""
for _ in $(seq 40); do
  sleep 0.25
  "$GS" status --db s.db > sst.txt 2>&1 || true
  if grep -qE '^  [0-9a-f]{16}  step [0-9]+ +KE/grain' sst.txt; then seen=$(date +%s.%N); break; fi
done
kill -TERM "$spid"; wait "$spid" || true
[[ -n $seen ]] || fail "no progress within 10 s of the start at the default checkpoint cadence: $(cat sst.txt)"
python3 -c "import sys; d = float(sys.argv[2]) - float(sys.argv[1]); sys.exit(0 if d < 5.0 else 1)" "$start" "$seen" ||
  fail "progress showed only after 5 s"
"$GS" run hist.json --db h.db --jobs 2 --quiet > run2.txt
grep -q "2 done" run2.txt || fail "the resumed run: $(cat run2.txt)"
for job in $(q "SELECT job_id FROM jobs ORDER BY job_id"); do
  steps=$(q "SELECT steps FROM results WHERE job_id = '$job'")
  rows=$(q "SELECT count(*) FROM job_history WHERE job_id = '$job'")
  last=$(q "SELECT max(step) FROM job_history WHERE job_id = '$job'")
  [[ $last == "$steps" ]] || fail "$job: history ends at step $last, the job at $steps"
  checks=$((steps / 1000))
  bound=$(python3 -c "import math; k=$checks; print(256 + (128 * math.ceil(math.log2(k / 256)) if k > 256 else 0) + 1)")
  [[ $rows -le $bound ]] || fail "$job: $rows history rows for $checks KE checks (bound $bound)"
  [[ $(q "SELECT count(*) FROM job_history WHERE job_id = '$job' AND step <= 256000") == $(( checks < 256 ? checks : 256 )) ]] ||
    fail "$job: the first 256 checks are not all kept"
done
echo "history: bounded, complete at the start, ends at each job's last step (paused at step $paused_step on the way)"

# simulate --log with the same parameters writes the same rows (to its 10 digits).
job=$(q "SELECT job_id FROM jobs WHERE seed = 1")
"$GS" simulate --set N=400 --set Lx=5 --set Ly=5 --set phi_i=0.3 --set bulk_bottom=1.5 --set bulk_top=1.5 \
  --set mu=0.5 --set seed=1 --quiet --log sim.log > sim.txt
q "SELECT step, printf('%.10g', time), printf('%.10g', ke_per_grain), neighbor_builds FROM job_history WHERE job_id = '$job' ORDER BY step" > db_rows.txt
[[ $(head -1 sim.log) == "step time ke_per_grain rotational_share contacts_per_grain neighbor_builds" ]] ||
  fail "simulate --log's header: $(head -1 sim.log)"
python3 -c "import csv,sys; r = next(csv.reader(open('sim.log'), delimiter=' ')); sys.exit(r[0] != 'step')" ||
  fail "the header does not name the first column step"
tail -n +2 sim.log | awk '{print $1 "," $2 "," $3 "," $6}' > log_rows.txt
diff -q db_rows.txt log_rows.txt > /dev/null || fail "simulate --log differs from the job's history: $(diff db_rows.txt log_rows.txt | head -5)"
echo "simulate --log = the job's history ($(wc -l < log_rows.txt) rows)"

# plot JOB and plot --study.
"$GS" plot "${job:0:8}" --db h.db --out out/ke > plot.txt
for f in out/ke.csv out/ke.png out/ke.svg; do [[ -s $f ]] || fail "plot JOB wrote no $f"; done
[[ $(( $(wc -l < out/ke.csv) - 1 )) == $(wc -l < db_rows.txt) ]] || fail "plot's CSV holds other rows than the history"
grep -q "ke_stop" out/ke.gp || fail "the plot marks no ke_stop"
"$GS" plot --db h.db --study hist --x mu --y coordination_number --out out/z > plotz.txt
for f in out/z.csv out/z.png out/z.svg; do [[ -s $f ]] || fail "plot --study wrote no $f"; done
want=$(q "SELECT printf('%.6f', avg(coordination_number)) FROM study_results WHERE study = 'hist'")
got=$(python3 -c "import csv; r = list(csv.DictReader(open('out/z.csv'))); print('%.6f' % float(r[0]['coordination_number_mean']), r[0]['seeds'])")
[[ $got == "$want 2" ]] || fail "plot --study's mean: $got, the view's $want over 2 seeds"
set +e
"$GS" plot --db h.db --study hist --x mu --y coordnation_number > bad.txt 2>&1
rc=$?
set -e
[[ $rc == 2 ]] && grep -q "did you mean coordination_number" bad.txt || fail "a misspelled column: exit $rc, $(cat bad.txt)"
echo "plot JOB and plot --study: files written, means as the study_results view gives them"
