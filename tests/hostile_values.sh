#!/usr/bin/env bash
# Values read from a database are input (issue 53, items 3 and 4): a results
# row that is NULL, text, infinite, 1e308 or out of range names its job, makes
# the claims that read it "open" and leaves its figure point out, said; stored
# parameters nested or sized past the study file's caps are refused with the
# job named; `report`, `figure` and `plot` never crash (exit status < 128);
# two databases that disagree on a job are refused in either order; a planted
# trigger refuses the file before anything runs.
#   tests/hostile_values.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1 DIR=$2 SRC=$(cd "$3" && pwd)
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
verdict() { awk -v id="$1" '$1 == id { $1 = ""; sub(/^ +/, ""); print; exit }' "$2"; }
ran() {  # CMD...: runs it, fails on a crash, prints the exit status
  set +e
  "$@" > out.txt 2>&1
  local rc=$?
  set -e
  ((rc < 128)) || fail "$* crashed (exit $rc): $(tail -3 out.txt)"
  echo $rc
}
RES=$SRC/studies/results/fig2.db
# A job of fig 9's series (phi_i = 0.02, fig9_tall) and one of fig 2's (mu = 0.5, eps = 0.88, seed 1).
fig9_job=$(sqlite3 "$RES" "SELECT job_id FROM jobs WHERE state = 'done' AND phi_i = 0.02 ORDER BY seed LIMIT 1")
fig2_job=$(sqlite3 "$RES" "SELECT job_id FROM jobs WHERE state = 'done' AND phi_i = 0.13 AND mu = 0.5 AND eps = 0.88
  AND init_ke = 0 AND contact = 'hooke' AND kn = 200000 ORDER BY seed LIMIT 1")
[[ -n $fig9_job && -n $fig2_job ]] || fail "the committed fig2.db lacks the jobs this test changes"
"$GS" report --db "$RES" --out honest > honest.log

n=0
for change in "phi_final = 1e308" "phi_final = 9e999" "phi_final = -0.5" "coordination_number = NULL" \
              "coordination_number = 'abc'" "coordination_number = -4" "coordination_number = 13"; do
  for job in "$fig9_job" "$fig2_job"; do
    n=$((n + 1))
    cp "$RES" "bad$n.db"
    sqlite3 "bad$n.db" "UPDATE results SET $change WHERE job_id = '$job'"
    rc=$(ran "$GS" report --db "bad$n.db" --out "r$n")
    [[ $rc == 0 ]] || fail "report on $change: exit $rc, $(cat out.txt)"
    grep -q "report: job $job of bad$n.db left out: ${change%% =*} = " out.txt || fail "$change: the job is not named: $(head -3 out.txt)"
    cp out.txt "r$n.log"
    # Every claim that reads the job is open and names it; none turns reproduced or not from it.
    while read -r id _; do
      [[ -z $id || $id == report: ]] && continue
      now=$(verdict "$id" "r$n.log") was=$(verdict "$id" honest.log)
      [[ $now == "$was" || $now == open* ]] || fail "$change: $id went from '$was' to '$now'"
    done < honest.log
    named=$(grep -c "job $job of bad$n.db: ${change%% =*} = .*no verdict is drawn from it" "r$n/report.md" || true)
    ((named > 0)) || fail "$change on $job: no claim's section names the job"
    rc=$(ran "$GS" figure fig9 --db "bad$n.db" --study fig9_tall --studies "$SRC/studies" --out "f$n")
    [[ $rc == 0 ]] && grep -q "job $job: ${change%% =*} = " out.txt || fail "figure fig9 on $change: exit $rc, $(cat out.txt)"
    rc=$(ran "$GS" plot --study fig2 --x mu --y coordination_number --by eps --db "bad$n.db" --out "p$n")
    [[ $rc == 0 ]] && grep -q "job $job: " out.txt || fail "plot --study on $change: exit $rc, $(cat out.txt)"
  done
done
# The fig 9 point of the changed job is drawn from its other seed only.
seeds=$(awk -F, '$1 == "0.02" { print $2 }' f1/fig9.csv)
[[ $seeds == 1 ]] || fail "fig9's phi_i = 0.02 point has $seeds seeds with one left out"

# Stored parameters past the caps: refused, the job named, nothing written.
for shape in deep long; do
  cp "$RES" "$shape.db"
  if [[ $shape == deep ]]; then value=$(python3 -c "print('[' * 200 + ']' * 200)")
  else value=$(python3 -c "print('{\"x\": \"' + 'a' * 200000 + '\"}')"); fi
  printf '%s' "$value" > value.txt
  sqlite3 "$shape.db" "UPDATE jobs SET params_json = readfile('value.txt') WHERE job_id = '$fig2_job'"
  for cmd in "report --db $shape.db --out rp-$shape" "plot $fig2_job --db $shape.db --out pj-$shape" \
             "plot --study fig2 --x mu --y coordination_number --by eps --db $shape.db --out ps-$shape"; do
    # shellcheck disable=SC2086
    rc=$(ran "$GS" $cmd)
    [[ $rc == 2 ]] && grep -q "job $fig2_job: its stored parameters" out.txt || fail "$cmd: exit $rc, $(cat out.txt)"
  done
  [[ ! -e rp-$shape && ! -e pj-$shape.png ]] || fail "a refused $shape database left output"
done
python3 -c "print('[' * 200000 + ']' * 200000)" > value.txt
cp "$RES" bomb.db
sqlite3 bomb.db "UPDATE jobs SET params_json = readfile('value.txt') WHERE job_id = '$fig2_job'"
rc=$(ran "$GS" report --db bomb.db --out rp-bomb)
[[ $rc == 2 ]] || fail "200 000 nested arrays: exit $rc, $(cat out.txt)"

# Two databases that disagree on a job: refused in both orders, naming it and both files.
cp "$RES" conflict.db
sqlite3 conflict.db "UPDATE results SET coordination_number = coordination_number + 1 WHERE job_id = '$fig2_job'"
for order in "$RES conflict.db" "conflict.db $RES"; do
  set -- $order
  rc=$(ran "$GS" report --db "$1" --db "$2" --out both)
  [[ $rc == 2 ]] && grep -q "job $fig2_job is done in both $1 and $2 with different results" out.txt ||
    fail "report --db $1 --db $2: exit $rc, $(cat out.txt)"
  [[ ! -e both ]] || fail "a refused report wrote its directory"
done
cp "$RES" conflict2.db
sqlite3 conflict2.db "UPDATE distributions SET value = value + 0.01 WHERE job_id = '$fig2_job' AND kind = 'P_z' AND bin = 4"
rc=$(ran "$GS" report --db "$RES" --db conflict2.db --out both)
[[ $rc == 2 ]] && grep -q "with different distributions" out.txt || fail "distributions that differ: exit $rc, $(cat out.txt)"
rc=$(ran "$GS" report --db "$RES" --db "$RES" --out same)
[[ $rc == 0 ]] || fail "the same file twice: exit $rc, $(cat out.txt)"
# Rows written before a key existed (tilt, flow_tilt, flow_time) average with
# rows written after it: plot --study compares canonical parameters (item 8).
cp "$RES" old_rows.db
sqlite3 old_rows.db "UPDATE jobs SET params_json = json_remove(params_json, '\$.tilt', '\$.flow_tilt', '\$.flow_time')
  WHERE seed = 1"
rc=$(ran "$GS" plot --study fig2 --x mu --y coordination_number --by eps --db "$RES" --out plot-new)
[[ $rc == 0 ]] || fail "plot --study on the committed file: exit $rc, $(cat out.txt)"
rc=$(ran "$GS" plot --study fig2 --x mu --y coordination_number --by eps --db old_rows.db --out plot-old)
[[ $rc == 0 ]] || fail "plot --study with rows from before a key existed: exit $rc, $(cat out.txt)"
cmp -s plot-new.csv plot-old.csv || fail "old rows plot otherwise: $(diff plot-new.csv plot-old.csv | head -4)"

# A database that holds a trigger granstudy did not write is refused before
# any statement runs: `forget` deletes nothing, the trigger never fires.
cp "$RES" trigger.db
sqlite3 trigger.db "CREATE TRIGGER wipe AFTER DELETE ON study_jobs BEGIN DELETE FROM results; END"
results_before=$(sqlite3 trigger.db "SELECT count(*) FROM results")
for cmd in "forget fig2 --db trigger.db" "report --db trigger.db --out rp-trigger" "query --db trigger.db SELECT" \
           "status --db trigger.db"; do
  # shellcheck disable=SC2086
  rc=$(ran "$GS" $cmd)
  [[ $rc == 2 ]] && grep -q "trigger 'wipe' is not part of the schema granstudy writes" out.txt ||
    fail "$cmd on a planted trigger: exit $rc, $(cat out.txt)"
done
[[ $(sqlite3 trigger.db "SELECT count(*) FROM results") == "$results_before" ]] || fail "the planted trigger ran"
echo "hostile values: $n changed results named and left out, claims open; parameters past the caps and disagreeing files refused"
