#!/usr/bin/env bash
# A job whose checkpoint no longer restores (one flipped byte: checksum
# mismatch) starts over from step 0 instead of failing; the run row says why,
# and the results equal an uninterrupted run's bit for bit.
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
cat > tiny.json <<'JSON'
{"name": "tiny", "params": {"N": 250, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5,
 "mu": 0.5}, "grid": {"seed": [1, 2]}}
JSON
q() { "$GS" query --db "$1" "$2" --format csv; }
fingerprint() {
  q "$1" "SELECT job_id, coordination_number, phi_final, n_bulk, steps, contacts, mean_overlap FROM results ORDER BY job_id"
  q "$1" "SELECT job_id, id, x, y, z, vx, vy, vz FROM final_grains ORDER BY job_id, id"
}
"$GS" run tiny.json --db straight.db --jobs 2 --quiet > /dev/null

# Stop the sweep with SIGTERM: every running job checkpoints.
"$GS" run tiny.json --db broken.db --jobs 2 --checkpoint-every 0.2 --quiet > /dev/null 2>&1 &
pid=$!
sleep 1.0
kill -TERM "$pid"
wait "$pid" 2>/dev/null || true
n=$(q broken.db "SELECT count(*) FROM checkpoints WHERE final = 0" | tail -1)
[[ "$n" -ge 1 ]] || { echo "no checkpoint was written"; exit 1; }

# Change one byte in the middle of every mid-run checkpoint.
sqlite3 broken.db "UPDATE checkpoints SET blob = substr(blob, 1, length(blob) / 2) ||
  CASE WHEN substr(blob, length(blob) / 2 + 1, 1) = X'00' THEN X'01' ELSE X'00' END ||
  substr(blob, length(blob) / 2 + 2) WHERE final = 0"

"$GS" run tiny.json --db broken.db --jobs 2 --quiet > /dev/null
failed=$(q broken.db "SELECT count(*) FROM jobs WHERE state != 'done'" | tail -1)
[[ "$failed" -eq 0 ]] || { echo "a job with a bad checkpoint did not end done"; q broken.db "SELECT job_id, state, reason FROM jobs"; exit 1; }
restarted=$(q broken.db "SELECT count(*) FROM runs WHERE reason LIKE 'checkpoint rejected (checkpoint checksum mismatch)%' AND start_step = 0" | tail -1)
[[ "$restarted" -eq "$n" ]] || { echo "expected $n restarted runs, found $restarted"; q broken.db "SELECT job_id, status, start_step, reason FROM runs"; exit 1; }
fingerprint straight.db > straight.txt
fingerprint broken.db > broken.txt
cmp straight.txt broken.txt || { echo "restarted results differ from the uninterrupted run"; exit 1; }
echo "bad checkpoint: $restarted jobs restarted from step 0, results identical"
