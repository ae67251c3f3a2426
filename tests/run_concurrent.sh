#!/usr/bin/env bash
# Two granstudy run processes on one database run every job exactly once.
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
cat > four.json <<'JSON'
{"name": "four", "params": {"N": 120, "Lx": 4, "Ly": 4, "phi_i": 0.3, "ke_stop": 1e-6,
 "bulk_bottom": 1, "bulk_top": 1}, "grid": {"mu": [0, 0.3, 0.6], "seed": [1, 2]}}
JSON
"$GS" run four.json --db shared.db --jobs 1 --quiet > a.out 2>&1 &
a=$!
"$GS" run four.json --db shared.db --jobs 1 --quiet > b.out 2>&1 &
b=$!
# Whichever finishes first may see the other's last job still running (exit 1).
wait $a || true
wait $b || true
q() { "$GS" query --db shared.db "$1" --format csv | tail -1; }
[[ $(q "SELECT count(*) FROM jobs WHERE state = 'done'") -eq 6 ]] || { echo "not every job done"; exit 1; }
[[ $(q "SELECT count(*) FROM runs") -eq 6 ]] || { echo "some job ran twice:"; "$GS" query --db shared.db "SELECT job_id, count(*) FROM runs GROUP BY job_id"; exit 1; }
[[ $(q "SELECT count(DISTINCT host || granstudy_version) FROM runs") -ge 1 ]]
echo "two processes, 6 jobs, 6 runs"
