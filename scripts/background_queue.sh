#!/usr/bin/env bash
# The reproduction's long studies (revision 2 at 10 d, the paper's scale at
# 20 d) as a queue that outlives a session: one list of studies, worked
# through in order by W workers (one core each, niced, their sessions' autogroups
# too, so that builds and tests keep their share), each running `granstudy run --jobs 1` on the list's
# studies in turn. Workers on one study share its jobs (a job is claimed by
# one process: db/README.md "Concurrency"), so no core idles at a study's
# tail; every run resumes its jobs from their checkpoints, so `start` after a
# reboot or a new session goes on where the workers stopped.
#
#   scripts/background_queue.sh start [--dry-run]   seed a missing database from its committed
#                                                   snapshot, copy the binary, start the workers not running
#   scripts/background_queue.sh stop                each worker checkpoints its job and exits (SIGTERM; waits for them)
#   scripts/background_queue.sh status              each database's studies, each worker's last lines
#   scripts/background_queue.sh snapshot            results-only copies into studies/results/ (to commit)
#
# DIR: $GRANSTUDY_QUEUE_DIR, else /var/tmp/granstudy. W: $GRANSTUDY_QUEUE_WORKERS, else the
# machine's cores (more is allowed, with a warning: a job's wall time, the cost the estimates read, then
# exceeds its CPU time). The workers run DIR/bin/granstudy-REV, a copy of build/granstudy taken at
# start, so a rebuild does not change what runs.
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=${GRANSTUDY_QUEUE_DIR:-/var/tmp/granstudy}
WORKERS=${GRANSTUDY_QUEUE_WORKERS:-$(nproc)}
# The list, in order (issue 51's data at 10 d, then issue 52's at 20 d, the fig 2 family first): DATABASE:STUDY.
QUEUE=(rev2.db:rev2_flow_arrest rev2.db:rev2_fig7_fig9 rev2.db:rev2_accuracy
       paper.db:paper_stalled_continued paper.db:paper_fig2 paper.db:paper_fig9 paper.db:paper_preparation
       paper.db:paper_flow_arrest)
# The committed files a missing database starts from (rev2_fig7_fig9 reuses fig7b_tall's jobs).
SEED_rev2=(studies/results/rev2.db studies/results/fig7b_tall.db)
SEED_paper=(studies/results/paper.db)

usage() { grep -E '^#   scripts/background_queue|^#   +[a-z]' "$0" | sed 's/^#   //' >&2; exit 2; }
[[ $# -ge 1 ]] || usage
cmd=$1
dry=0
[[ ${2:-} == --dry-run ]] && dry=1
GS=build/granstudy

databases() { for q in "${QUEUE[@]}"; do echo "${q%%:*}"; done | awk '!seen[$0]++'; }

worker_pid() {  # K: the pid of worker K, if it runs
  local f=$DIR/worker-$1.pid
  [[ -f $f ]] && kill -0 "$(cat "$f")" 2> /dev/null && cat "$f" || true
}

worker_script() {  # BINARY: the list's loop, as a script of its own
  echo "#!/usr/bin/env bash"
  echo "# a worker of scripts/background_queue.sh: the list's studies in turn, one job at a time"
  echo "cd '$PWD'"
  # (setsid gives the worker a session of its own, and with the kernel's autogroups a session's
  # processes share one CPU weight whatever their nice: the group is niced too, or a worker takes
  # as much CPU as a build in the foreground.)
  echo "echo 19 > /proc/self/autogroup 2> /dev/null || true"
  echo "trap 'kill -TERM \$child 2> /dev/null; wait \$child; exit 143' TERM INT"
  for q in "${QUEUE[@]}"; do
    local db=${q%%:*} s=${q#*:}
    echo "echo \"=== $s \$(date -u +%FT%TZ)\""
    echo "nice -n 10 '$1' run studies/$s.json --db '$DIR/$db' --jobs 1 --checkpoint-every 60 & child=\$!; wait \$child"
    echo "echo \"=== $s ended \$? \$(date -u +%FT%TZ)\""
  done
}

seed_database() {  # DB: from its committed snapshot when it is missing
  local db=$1 base=${1%.db} seeds have=()
  [[ -f $DIR/$db ]] && return
  eval "seeds=(\"\${SEED_$base[@]}\")"
  for f in "${seeds[@]}"; do [[ -f $f ]] && have+=("$f"); done
  if (( ${#have[@]} > 0 )); then
    echo "$DIR/$db from ${have[*]}"
    (( dry )) || "$GS" merge "${have[@]}" --into "$DIR/$db" > /dev/null
  else
    echo "$DIR/$db new (no committed snapshot)"
  fi
}

case $cmd in
  start)
    (( dry )) || [[ -x $GS ]] || { echo "no $GS: run scripts/setup.sh first" >&2; exit 2; }
    rev=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
    BIN=$DIR/bin/granstudy-$rev
    echo "binary: $BIN (build/granstudy at $rev)"
    if (( ! dry )); then
      mkdir -p "$DIR/bin"
      [[ -x $BIN ]] || cp "$GS" "$BIN"
    fi
    for db in $(databases); do seed_database "$db"; done
    echo "queue: ${QUEUE[*]}"
    # (A job's cost is its wall time, one core each: more workers than cores and it is more than its CPU time,
    # which the study files' estimates and measured CPU hours are taken to be.)
    (( WORKERS <= $(nproc) )) ||
      echo "warning: $WORKERS workers on $(nproc) cores: each job's wall time, its measured cost, will exceed its CPU time" >&2
    (( dry )) || worker_script "$BIN" > "$DIR/worker.sh"
    for ((k = 1; k <= WORKERS; ++k)); do
      pid=$(worker_pid "$k")
      if [[ -n $pid ]]; then
        echo "worker $k: running (pid $pid)"
        continue
      fi
      (( dry )) && { echo "worker $k: would start (log $DIR/worker-$k.log)"; continue; }
      echo "worker $k: started (log $DIR/worker-$k.log)"
      nohup setsid bash "$DIR/worker.sh" >> "$DIR/worker-$k.log" 2>&1 < /dev/null &
      echo $! > "$DIR/worker-$k.pid"
    done
    ;;
  stop)
    stopping=()
    for f in "$DIR"/worker-*.pid; do
      [[ -f $f ]] || continue
      pid=$(cat "$f")
      if kill -0 "$pid" 2> /dev/null; then
        k=${f##*/worker-}
        echo "worker ${k%.pid}: stopping (pid $pid)"
        kill -TERM "$pid"
        stopping+=("$pid")
      fi
    done
    # Until each has checkpointed its job and exited (a `start` right after would otherwise find
    # it still running, start nothing, and leave no worker once it exits).
    for pid in "${stopping[@]}"; do
      for _ in $(seq 1 120); do kill -0 "$pid" 2> /dev/null || break; sleep 1; done
      kill -0 "$pid" 2> /dev/null && echo "worker pid $pid: still running after 120 s" >&2
    done
    if [[ ${#stopping[@]} -gt 0 ]]; then echo "stopped: ${#stopping[@]} worker(s), their jobs checkpointed"; fi
    ;;
  status)
    for db in $(databases); do
      [[ -f $DIR/$db ]] || { echo "$DIR/$db: none yet"; continue; }
      echo "== $DIR/$db"
      "$GS" studies --db "$DIR/$db"
      # The paper's scale reads its piles under stall_time 300 (docs/reproduction.md rule b): a study's pile
      # stalled under a shorter rule has no outcome there until its continuation runs.
      waiting=$("$GS" query --db "$DIR/$db" --format tsv "SELECT j.mu, j.eps, j.seed, j.stall_time FROM jobs j
        WHERE j.N = 20000 AND j.Lx = 20 AND j.Ly = 20 AND j.state = 'stalled' AND j.stall_time > 0 AND j.stall_time < 300
        AND EXISTS (SELECT 1 FROM study_jobs sj WHERE sj.job_id = j.job_id)
        AND NOT EXISTS (SELECT 1 FROM jobs k WHERE k.stall_time = 300
                        AND json_remove(k.params_json, '\$.stall_time') = json_remove(j.params_json, '\$.stall_time'))
        ORDER BY j.mu, j.eps, j.seed" | tail -n +2)
      if [[ -n $waiting ]]; then
        echo "stalled under stall_time < 300 at the paper's scale, no continuation yet (a point that needs one waits:"
        echo "the report names it; raise its study's stall_time to 300, and the run continues it and keeps its done jobs):"
        echo "$waiting" | awk -F'\t' '{printf "  mu=%s eps=%s seed=%s (stall_time %s)\n", $1, $2, $3, $4}'
      fi
    done
    for log in "$DIR"/worker-*.log; do
      [[ -f $log ]] || continue
      k=${log##*/worker-}
      k=${k%.log}
      pid=$(worker_pid "$k")
      echo "== worker $k (${pid:+pid }${pid:-not running})"
      tail -n 2 "$log"
    done
    ;;
  snapshot)
    for db in $(databases); do
      [[ -f $DIR/$db ]] || continue
      echo "studies/results/$db from $DIR/$db (results only; running jobs keep their checkpoint)"
      (( dry )) || "$GS" merge "$DIR/$db" --into "studies/results/$db" --results-only > /dev/null
    done
    ;;
  *) usage ;;
esac
