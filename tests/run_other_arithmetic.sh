#!/usr/bin/env bash
# A checkpoint written by another engine arithmetic revision is never
# continued: `run --dry-run` and `run` say which jobs have one and which build
# last ran them, the job restarts from step 0 and its attempt says why, each
# attempt records its revision, and the job ends as one uninterrupted run does.
set -euo pipefail
GS=$1 DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
q() { "$GS" query --db a.db "$1" --format csv | tail -n +2; }
cat > arith.json <<'JSON'
{"name": "arith", "params": {"N": 400, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5, "mu": 0.5}}
JSON
"$GS" run arith.json --db a.db --jobs 1 --checkpoint-every 0.3 --quiet > run1.txt 2>&1 &
pid=$!
for _ in $(seq 150); do
  sleep 0.2
  [[ $(q "SELECT count(*) FROM checkpoints WHERE final = 0" 2>/dev/null || echo 0) == 1 ]] && break
done
kill -TERM "$pid" 2>/dev/null || true
wait "$pid" || true
[[ $(q "SELECT count(*) FROM checkpoints WHERE final = 0") == 1 ]] || fail "no checkpoint to test with"
ours=$(q "SELECT arithmetic_revision FROM runs")
[[ $ours =~ ^[0-9]+$ && $ours -ge 2 ]] || fail "the attempt did not record its revision: $ours"
other=$((ours + 1))
# The same checkpoint as revision $other wrote it (header field, checksum renewed).
python3 - a.db "$ours" "$other" <<'PY'
import sqlite3, struct, sys
con = sqlite3.connect(sys.argv[1])
job, blob = con.execute("SELECT job_id, blob FROM checkpoints WHERE final = 0").fetchone()
b = bytearray(blob)
assert b[:8] == b"GRANSTCK" and struct.unpack_from("<I", b, 8)[0] == 3
assert struct.unpack_from("<I", b, 12)[0] == int(sys.argv[2])
struct.pack_into("<I", b, 12, int(sys.argv[3]))
h = 0xcbf29ce484222325
for x in b[:-8]:
    h = ((h ^ x) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
struct.pack_into("<Q", b, len(b) - 8, h)
con.execute("UPDATE checkpoints SET blob = ? WHERE job_id = ?", (bytes(b), job))
con.commit()
PY
"$GS" run arith.json --db a.db --dry-run > dry.txt
grep -q "1 job has a checkpoint of engine arithmetic revision $other (last run by git " dry.txt ||
  fail "the dry run does not say so: $(cat dry.txt)"
"$GS" run arith.json --db a.db --jobs 1 --quiet > run2.txt 2>&1
grep -q "has a checkpoint of engine arithmetic revision $other" run2.txt || fail "the run does not say so: $(cat run2.txt)"
reason=$(q "SELECT reason FROM runs ORDER BY run_id DESC LIMIT 1")
[[ $reason == *"engine arithmetic revision $other, this engine's is $ours"*"restarted from step 0"* ]] ||
  fail "the restarted attempt's reason: $reason"
[[ $(q "SELECT start_step FROM runs ORDER BY run_id DESC LIMIT 1") == 0 ]] || fail "it did not start from step 0"
[[ $(q "SELECT state FROM jobs") == done ]] || fail "the job is $(q "SELECT state FROM jobs")"
# The same result as one uninterrupted run.
"$GS" run arith.json --db b.db --jobs 1 --quiet > run3.txt 2>&1
a=$(q "SELECT steps, coordination_number FROM results")
b=$("$GS" query --db b.db "SELECT steps, coordination_number FROM results" --format csv | tail -n +2)
[[ $a == "$b" ]] || fail "restarted: $a, uninterrupted: $b"
echo "another arithmetic's checkpoint: named by the dry run and the run, restarted from step 0, the same result ($a)"
