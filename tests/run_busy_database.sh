#!/usr/bin/env bash
# A database that another process keeps locked past the 30 s busy timeout is
# busy, not broken: the sweep stops (exit 1) saying the database was busy, no
# job is marked failed, and the next run resumes to the same results. The
# file is a shard (rollback journal), where a reader's lock would block the
# writer; the lock here is a writer's (an exclusive transaction held open).
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*"; exit 1; }
cat > busy.json <<'JSON'
{"name": "busy", "params": {"N": 300, "Lx": 5, "Ly": 5, "phi_i": 0.3, "ke_stop": 1e-7,
 "bulk_bottom": 1, "bulk_top": 1}, "grid": {"seed": [1, 2]}}
JSON
"$GS" run busy.json --db sh.db --shard 0/1 --jobs 1 --checkpoint-every 0.2 --quiet > out.txt 2> err.txt &
pid=$!
for _ in $(seq 1 300); do
  [[ $(sqlite3 sh.db "SELECT count(*) FROM checkpoints" 2> /dev/null || echo 0) -ge 1 ]] && break
  sleep 0.1
done
# Hold the file's exclusive lock for 40 s: the run's next checkpoint waits 30 s, then gives up.
python3 - <<'PY' &
import sqlite3, time
c = sqlite3.connect("sh.db", timeout=60, isolation_level=None)
c.execute("BEGIN EXCLUSIVE")
time.sleep(40)
c.execute("ROLLBACK")
PY
holder=$!
rc=0
wait $pid || rc=$?
wait $holder
[[ $rc -eq 1 ]] || fail "run exited $rc, expected 1: $(cat out.txt err.txt)"
grep -q "stopped: the database was busy (another process held a lock on it for 30 s)" out.txt ||
  fail "not reported as busy: $(cat out.txt err.txt)"
grep -q "database is locked" err.txt || fail "the error line: $(cat err.txt)"
[[ $(sqlite3 sh.db "SELECT count(*) FROM jobs WHERE state = 'failed'") == 0 ]] || fail "a job was marked failed"
"$GS" run busy.json --db sh.db --shard 0/1 --jobs 1 --quiet > /dev/null || fail "the rerun failed"
[[ $(sqlite3 sh.db "SELECT count(*) FROM jobs WHERE state = 'done'") == 2 ]] || fail "the rerun did not finish the jobs"
echo "a busy database stops the sweep as busy; the rerun finishes it"
