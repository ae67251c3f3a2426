#!/usr/bin/env bash
# A study as a Slurm job array, against a real Slurm: this script starts a
# single-node Slurm on localhost itself (slurmctld + slurmd from Debian's
# slurm-wlm, its own slurm.conf and ports in a temporary directory, auth/none,
# no systemd), submits a small study as a 3-task array with
# `granstudy slurm submit`, sends one running task Slurm's time-limit warning
# early (scancel --batch --signal=USR1), checks that the task checkpointed,
# requeued itself and resumed, waits for the array, merges the shard files and
# compares the science tables with a one-process run of the same study. It
# stops the daemons it started by their PIDs. It fails, never skips, when
# Slurm cannot start.
#   tests/slurm_array.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$(readlink -f "$1")
DIR=$2
SRC=$3
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
DIR=$(pwd)

fail() { echo "FAIL: $*" >&2; for f in slurmctld.log slurmd.log; do [[ -f $f ]] && { echo "--- $f (tail)"; tail -20 "$f"; }; done; exit 1; }
for p in slurmctld slurmd sbatch squeue scontrol scancel sinfo sqlite3; do
  command -v "$p" > /dev/null || fail "$p not found: scripts/setup.sh installs Slurm (slurmctld slurmd slurm-client)"
done

# Two free ports of our own (a cluster's Slurm, if any, keeps 6817/6818).
port_free() { ! (exec 3<> "/dev/tcp/127.0.0.1/$1") 2> /dev/null; }
for _ in $(seq 50); do
  CTLD_PORT=$((20000 + RANDOM % 30000)); SLURMD_PORT=$((CTLD_PORT + 1))
  port_free "$CTLD_PORT" && port_free "$SLURMD_PORT" && break
done
HOST=$(hostname -s)
CPUS=$(nproc)
USER_NAME=$(id -un)
mkdir -p state spool
cat > slurm.conf <<CONF
ClusterName=granstudytest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/none
CredType=cred/none
SlurmUser=$USER_NAME
SlurmdUser=$USER_NAME
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SchedulerParameters=sched_interval=2
NodeName=gsnode NodeHostname=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=test Nodes=gsnode Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$DIR/slurm.conf

CTLD_PID= SLURMD_PID=
stop_slurm() {
  for pid in $SLURMD_PID $CTLD_PID; do kill "$pid" 2> /dev/null || true; done
  for pid in $SLURMD_PID $CTLD_PID; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
  done
}
trap stop_slurm EXIT
slurmctld -D -c -f "$SLURM_CONF" > slurmctld.out 2>&1 &
CTLD_PID=$!
slurmd -D -N gsnode -f "$SLURM_CONF" > slurmd.out 2>&1 &
SLURMD_PID=$!
up=0
for _ in $(seq 60); do
  kill -0 "$CTLD_PID" 2> /dev/null || fail "slurmctld exited: $(tail -3 slurmctld.out slurmctld.log 2> /dev/null)"
  kill -0 "$SLURMD_PID" 2> /dev/null || fail "slurmd exited: $(tail -3 slurmd.out slurmd.log 2> /dev/null)"
  if [[ $(sinfo -h -n gsnode -o %t 2> /dev/null) == idle* ]]; then up=1; break; fi
  sleep 0.5
done
((up)) || fail "Slurm did not come up in 30 s (sinfo: $(sinfo 2>&1 | tail -1))"
echo "slurm up: slurmctld $CTLD_PID, slurmd $SLURMD_PID, ports $CTLD_PORT/$SLURMD_PORT"

cat > study.json <<'JSON'
{"name": "slurmtest", "params": {"N": 300, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1, "bulk_top": 1,
 "ke_stop": 1e-8}, "grid": {"mu": [0, 0.5], "seed": [1, 2, 3]}}
JSON
# The array's directory holds a space, quotes and a command a shell would run:
# the script quotes it (#SBATCH lines as sbatch splits them, the exec line as bash does).
D="$DIR/array dir 'q' \"\$(touch PWNED)\""
# Extra sbatch options: --account/--qos/--mem and --sbatch-arg become #SBATCH lines; one granstudy writes itself is refused.
"$GS" slurm submit study.json --dir "$DIR/dry" --shards 3 --account proj42 --qos long --mem 2G \
  --sbatch-arg=--constraint=avx512 --dry-run > dry.txt
for line in "--account=proj42" "--qos=long" "--mem=2G" "--constraint=avx512"; do
  grep -qx -- "#SBATCH $line" dry.txt || fail "the dry run's script lacks #SBATCH $line"
done
[[ ! -e $DIR/dry ]] || fail "a dry run wrote $DIR/dry"
# --binary: the tasks run that copy (a long study keeps its binary, docs/cluster.md).
cp "$GS" "$DIR/granstudy-copy"
"$GS" slurm submit study.json --dir "$DIR/dry" --shards 3 --binary "$DIR/granstudy-copy" --dry-run > bin.txt
grep -q "^exec '$DIR/granstudy-copy' run " bin.txt || fail "the script does not run the --binary copy: $(grep '^exec' bin.txt)"
set +e
"$GS" slurm submit study.json --dir "$DIR/dry" --shards 3 --binary "$DIR/no-such-binary" --dry-run > nobin.txt 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "option --binary = .*no-such-binary: no such file" nobin.txt || fail "--binary of no file: exit $rc, $(cat nobin.txt)"
# A study that states its CPU hours gets hours per shard in the dry run.
python3 -c "import json; s = json.load(open('study.json')); s['estimated_cpu_hours'] = 3; json.dump(s, open('hours.json', 'w'))"
"$GS" slurm submit hours.json --dir "$DIR/dry" --shards 3 --dry-run > hours.txt
grep -q "of its estimated 3 CPU h" hours.txt &&
  grep -qE "^  shard 0: 2 jobs, [0-9.]+%, ~[0-9.]+ CPU h \(~[0-9.]+ h wall on 1 core; its longest job ~[0-9.]+ h\)" hours.txt ||
  fail "no hours per shard: $(head -4 hours.txt)"
set +e
"$GS" slurm submit study.json --dir "$DIR/dry" --shards 3 --sbatch-arg=--array=0-9 > bad.txt 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "sets --array, which granstudy writes itself" bad.txt || fail "--sbatch-arg=--array=0-9: exit $rc, $(cat bad.txt)"
# A line break in --partition or --dir would end the #SBATCH block (sbatch reads
# no option after the first other line) and run the rest: refused, on the real
# cluster, before anything is written or submitted; the short forms too.
before=$(squeue -h | wc -l)
for bad in "--partition=debug"$'\n'"touch PWNED" "--dir=$DIR/evil"$'\n'"touch PWNED" "--sbatch-arg=-a 0-99" \
           "--sbatch-arg=-o out.txt" "--sbatch-arg=--no-requeue" "--sbatch-arg=--mem=1G -t 1"; do
  set +e
  dir_arg="--dir=$DIR/evil"
  [[ $bad == --dir=* ]] && dir_arg=$bad
  [[ $bad == --dir=* ]] && bad="--max-running=3"
  "$GS" slurm submit study.json "$dir_arg" --shards 3 "$bad" > bad.txt 2>&1
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "slurm submit $(printf %q "$bad"): exit $rc, $(cat bad.txt)"
  grep -qE "holds a line break|which granstudy writes itself" bad.txt || fail "$(printf %q "$bad"): $(cat bad.txt)"
done
[[ ! -e $DIR/evil && ! -e "$DIR/evil"$'\n'"touch PWNED" ]] || fail "a refused submit wrote its directory"
[[ $(squeue -h | wc -l) -eq $before ]] || fail "a refused submit reached the queue: $(squeue)"
"$GS" slurm submit study.json --dir "$D" --shards 3 --cpus-per-task 1 --max-running 2 --time 00:20:00 \
  --signal-lead 30 --checkpoint-every 1 --sbatch-arg=--comment=granstudy-test > submit.txt
cat submit.txt
grep -qx -- "#SBATCH --comment=granstudy-test" "$D/array.sbatch" || fail "array.sbatch lacks the --sbatch-arg line"
ARRAY=$(sed -n 's/^submitted array job \([0-9]*\) .*/\1/p' submit.txt)
[[ -n "$ARRAY" ]] || fail "no array job id in the output of slurm submit"

# Task 0, once a job of its shard runs: Slurm's time-limit warning, early.
SHARD0=$D/shards/shard-0.db
for _ in $(seq 600); do
  [[ -f $SHARD0 ]] && [[ $(sqlite3 "$SHARD0" "SELECT count(*) FROM jobs WHERE state = 'running'" 2> /dev/null || echo 0) -ge 1 ]] && break
  sleep 0.1
done
[[ -f $SHARD0 ]] || fail "task 0 did not start in 60 s ($(squeue 2>&1 | tail -3))"
sleep 1
scancel --batch --signal=USR1 "${ARRAY}_0"
echo "sent USR1 to ${ARRAY}_0"

# The task requeues itself; Slurm holds a requeued task ~2 minutes (its begin
# time): release it as soon as it is pending again.
released=0
for _ in $(seq 300); do
  st=$(squeue -h -r -j "${ARRAY}_0" -o %T 2> /dev/null || true)
  restarts=$(scontrol show job "${ARRAY}_0" 2> /dev/null | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p')
  if [[ "${restarts:-0}" -ge 1 ]]; then
    [[ $st == PENDING ]] && scontrol update JobId="${ARRAY}_0" StartTime=now > /dev/null 2>&1 || true
    released=1
    break
  fi
  sleep 0.2
done
((released)) || fail "task ${ARRAY}_0 was not requeued after USR1 (log: $(tail -5 "$D/logs/shard-0.log"))"

# Wait for the whole array (at most 5 minutes).
for _ in $(seq 300); do
  [[ -z $(squeue -h -r -j "$ARRAY" -o %i 2> /dev/null) ]] && break
  st=$(squeue -h -r -j "${ARRAY}_0" -o %T 2> /dev/null || true)
  [[ $st == PENDING ]] && scontrol update JobId="${ARRAY}_0" StartTime=now > /dev/null 2>&1 || true
  sleep 1
done
[[ -z $(squeue -h -r -j "$ARRAY" -o %i 2> /dev/null) ]] || fail "the array did not finish in 5 minutes: $(squeue -r)"

grep -q "checkpointed and requeued ${ARRAY}_0" "$D/logs/shard-0.log" || fail "shard 0's log does not say it requeued itself"
paused=$(sqlite3 "$SHARD0" "SELECT count(*) FROM runs WHERE status = 'interrupted' AND reason = 'stopped by signal 10'")
resumed=$(sqlite3 "$SHARD0" "SELECT count(*) FROM runs WHERE status = 'converged' AND start_step > 0")
[[ $paused -ge 1 && $resumed -ge 1 ]] || fail "shard 0: $paused runs stopped by USR1, $resumed resumed from a checkpoint"
"$GS" slurm status "$D" | tee status.txt
grep -q "3 of 3 shards finished" status.txt || fail "slurm status does not see every shard finished"
"$GS" slurm resubmit "$D" | grep -q "nothing to resubmit" || fail "resubmit of a finished array submitted something"

"$GS" merge "$D"/shards/shard-*.db --into merged.db | tee merge.txt
grep -q "all 6 jobs of .*manifest.json ended" merge.txt || fail "merge did not find every manifest job done"
"$GS" run study.json --db single.db --jobs 2 --quiet > /dev/null
bash "$SRC/tests/science_tables.sh" single.db > single.txt
bash "$SRC/tests/science_tables.sh" merged.db > merged.txt
cmp single.txt merged.txt || fail "the merged database's science tables differ from a one-process run"
[[ -z $(find "$DIR" -name PWNED) ]] || fail "a shell ran on the array's directory name: $(find "$DIR" -name PWNED)"
echo "slurm array: 3 tasks, task 0 requeued itself at USR1 and resumed ($paused paused, $resumed resumed runs);" \
  "merged science tables equal a one-process run ($(wc -l < single.txt) rows)"
