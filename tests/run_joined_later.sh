#!/usr/bin/env bash
# A run whose study file was edited and run again by another process meanwhile
# claims the jobs that joined the study in the database too: it names them by
# their parameters and counts them in its summary, instead of labelling them
# by identity and reporting its own file's jobs as the whole study.
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
base='"params": {"N": 120, "Lx": 4, "Ly": 4, "phi_i": 0.3, "ke_stop": 1e-6, "bulk_bottom": 1, "bulk_top": 1}'
echo "{\"name\": \"grow\", $base, \"grid\": {\"mu\": [0, 0.3], \"seed\": [1]}}" > grow.json
echo "{\"name\": \"grow\", $base, \"grid\": {\"mu\": [0, 0.3], \"seed\": [1, 2]}}" > grown.json
q() { "$GS" query --db shared.db "$1" --format csv | tail -1; }
# A reads grow.json (2 jobs) and is held while its first job runs.
"$GS" run grow.json --db shared.db --jobs 1 > a.out 2>&1 &
a=$!
for _ in $(seq 600); do
  [[ -f shared.db && $(q "SELECT count(*) FROM jobs WHERE state = 'running'" 2>/dev/null || echo 0) -ge 1 ]] && break
  sleep 0.05
done
kill -STOP $a
# B registers the edited file (4 jobs) and is stopped at once: its job goes back to pending.
"$GS" run grown.json --db shared.db --jobs 1 > b.out 2>&1 &
b=$!
for _ in $(seq 600); do
  [[ $(q "SELECT count(*) FROM runs WHERE status = 'running'") -ge 2 ]] && break
  sleep 0.05
done
kill -TERM $b
wait $b || true
grep -q "changed since its last run: 2 new" b.out || { echo "B did not add the two jobs:"; cat b.out; exit 1; }
kill -CONT $a
wait $a || { echo "A failed:"; cat a.out; exit 1; }
[[ $(q "SELECT count(*) FROM jobs WHERE state = 'done'") -eq 4 ]] || { echo "not every job done:"; cat a.out; exit 1; }
grep -q "seed=2 (joined the study later)" a.out || { echo "A did not name a joined job by its parameters:"; cat a.out; exit 1; }
if grep -E "^start +[0-9a-f]{16} +[0-9a-f]{16}" a.out; then echo "A labelled a job by its identity"; exit 1; fi
grep -q "study grow: 4 jobs: 4 done, 0 failed, 0 not finished" a.out || { echo "A's summary is not the study's:"; cat a.out; exit 1; }
grep -q "(2 of them joined the study in the database after this run read grow.json" a.out || { echo "A did not say so:"; cat a.out; exit 1; }
echo "a run claimed and counted the 2 jobs that joined its study meanwhile"
