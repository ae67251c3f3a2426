#!/usr/bin/env bash
# The reproduction's long studies (revision 2 at 10 d, the paper's scale at
# 20 d) as a queue that outlives a session: two lanes of one core each, niced
# so that builds and tests keep their share, each running its studies in turn
# into a database outside the work tree. Every run resumes its jobs from their
# checkpoints, so `start` after a reboot or a new session goes on where the
# lanes stopped.
#
#   scripts/background_queue.sh start [--dry-run]   seed a missing database from its committed
#                                                   snapshot, copy the binary, start the lanes not running
#   scripts/background_queue.sh status              each database's studies, each lane's last lines
#   scripts/background_queue.sh snapshot            results-only copies into studies/results/ (to commit)
#
# DIR: $GRANSTUDY_QUEUE_DIR, else /var/tmp/granstudy. The lanes run DIR/bin/granstudy-REV,
# a copy of build/granstudy taken at start, so a rebuild does not change what runs.
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=${GRANSTUDY_QUEUE_DIR:-/var/tmp/granstudy}
# lane: database, then its studies in order (issue 51's data first, then issue 52's, fig 2 family first).
LANE_A=(rev2.db rev2_flow_arrest rev2_fig7_fig9 rev2_accuracy)
LANE_B=(paper.db paper_fig2 paper_fig9 paper_preparation paper_flow_arrest)
# the committed files a missing database starts from (rev2_fig7_fig9 reuses fig7b_tall's jobs)
SEED_rev2=(studies/results/rev2.db studies/results/fig7b_tall.db)
SEED_paper=(studies/results/paper.db)

usage() { grep -E '^#   scripts/background_queue|^#   +[a-z]' "$0" | sed 's/^#   //' >&2; exit 2; }
[[ $# -ge 1 ]] || usage
cmd=$1
dry=0
[[ ${2:-} == --dry-run ]] && dry=1
GS=build/granstudy

running() {  # DB: the pid of a `granstudy run` on it, if any
  pgrep -f "granstudy[^ ]* run studies/[^ ]*\.json --db $DIR/$1" | head -1 || true
}

lane_script() {  # NAME DB BINARY STUDY...: the lane's loop, as a script of its own
  local name=$1 db=$2 bin=$3
  shift 3
  echo "#!/usr/bin/env bash"
  echo "# lane $name (written by scripts/background_queue.sh): its studies in turn into $DIR/$db"
  echo "cd '$PWD'"
  for s in "$@"; do
    echo "echo \"=== $s \$(date -u +%FT%TZ)\""
    echo "nice -n 10 '$bin' run studies/$s.json --db '$DIR/$db' --jobs 1 --checkpoint-every 60"
    echo "echo \"=== $s ended \$? \$(date -u +%FT%TZ)\""
  done
}

start_lane() {  # NAME DB STUDY...
  local name=$1 db=$2
  shift 2
  local pid
  pid=$(running "$db")
  if [[ -n $pid ]]; then
    echo "lane $name: running (pid $pid) on $DIR/$db"
    return
  fi
  local base=${db%.db} seeds
  eval "seeds=(\"\${SEED_$base[@]}\")"
  if [[ ! -f $DIR/$db ]]; then
    local have=()
    for f in "${seeds[@]}"; do [[ -f $f ]] && have+=("$f"); done
    if (( ${#have[@]} > 0 )); then
      echo "lane $name: $DIR/$db from ${have[*]}"
      (( dry )) || "$GS" merge "${have[@]}" --into "$DIR/$db" > /dev/null
    else
      echo "lane $name: $DIR/$db new (no committed snapshot)"
    fi
  fi
  echo "lane $name: $* into $DIR/$db (log $DIR/lane-$name.log)"
  (( dry )) && return
  lane_script "$name" "$db" "$BIN" "$@" > "$DIR/lane-$name.sh"
  nohup setsid bash "$DIR/lane-$name.sh" >> "$DIR/lane-$name.log" 2>&1 < /dev/null &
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
    start_lane A "${LANE_A[@]}"
    start_lane B "${LANE_B[@]}"
    ;;
  status)
    for db in "${LANE_A[0]}" "${LANE_B[0]}"; do
      [[ -f $DIR/$db ]] || { echo "$DIR/$db: none yet"; continue; }
      pid=$(running "$db")
      if [[ -n $pid ]]; then echo "== $DIR/$db (a lane runs on it, pid $pid)"; else echo "== $DIR/$db (no lane runs on it)"; fi
      "$GS" studies --db "$DIR/$db"
    done
    for log in "$DIR"/lane-*.log; do
      [[ -f $log ]] && { echo "== $log"; tail -n 2 "$log"; }
    done
    ;;
  snapshot)
    for db in "${LANE_A[0]}" "${LANE_B[0]}"; do
      [[ -f $DIR/$db ]] || continue
      echo "studies/results/$db from $DIR/$db (results only; running jobs keep their checkpoint)"
      (( dry )) || "$GS" merge "$DIR/$db" --into "studies/results/$db" --results-only > /dev/null
    done
    ;;
  *) usage ;;
esac
