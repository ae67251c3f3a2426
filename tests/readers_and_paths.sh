#!/usr/bin/env bash
# Readers never stop a writer, `query` only reads, and paths are what they
# say: a long query on a shard file (rollback journal) takes no lock a writer
# waits on; every writing form of SQL is refused with exit 2 and writes
# nothing; a FIFO given as a database is refused at once with its type named;
# merge --into a symbolic link writes the link's target; a WAL database in a
# directory that cannot be written is still readable; export from a
# results-only file says so.
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*"; exit 1; }
cat > tiny.json <<'JSON'
{"name": "tiny", "params": {"N": 12, "Lx": 3.5, "Ly": 3.5, "phi_i": 0.15, "ke_stop": 1e-3,
 "bulk_bottom": 0.5, "bulk_top": 0.5}, "grid": {"seed": [1, 2]}}
JSON
"$GS" run tiny.json --db w.db --quiet > /dev/null
"$GS" run tiny.json --db sh.db --shard 0/1 --quiet > /dev/null
[[ $(head -c 19 sh.db | tail -c 1 | od -An -tu1 | tr -d ' ') == 1 ]] || fail "the shard file is not in rollback-journal mode"

# 1. `query` reads, one statement, nothing else (exit 2, nothing written).
refuse() {  # SQL, expected text
  local rc=0
  "$GS" query --db sh.db "$1" > out.txt 2> err.txt || rc=$?
  [[ $rc -eq 2 ]] || fail "query '$1': exit $rc, expected 2: $(cat out.txt err.txt)"
  grep -q -- "$2" err.txt || fail "query '$1': error lacks '$2': $(cat err.txt)"
}
refuse "VACUUM INTO 'copy.db'" "only reads"
refuse "VACUUM INTO 'sh.db-journal'" "only reads"
refuse "SELECT 1; DELETE FROM results" "one SQL statement"
refuse "DELETE FROM results" "DELETE from results"
refuse "INSERT INTO studies(name, spec_json, created_at, updated_at) VALUES ('a', '{}', '', '')" "INSERT into studies"
refuse "ATTACH 'other.db' AS o" "ATTACH"
refuse "PRAGMA journal_mode = wal" "PRAGMA journal_mode = wal is not a read-only pragma"
refuse "PRAGMA user_version = 9" "not a read-only pragma"
refuse "SELECT load_extension('x')" "load_extension() touches files"
refuse "BEGIN" "a transaction statement"
refuse "CREATE TEMP TABLE t(x)" "only reads"
[[ ! -e copy.db && ! -e sh.db-journal && ! -e other.db ]] || fail "a refused query wrote a file: $(ls)"
[[ $("$GS" query --db sh.db "SELECT count(*) FROM results" --format csv | tail -1) == 2 ]] || fail "results changed"
[[ $("$GS" query --db sh.db "PRAGMA user_version" --format csv | tail -1) == 6 ]] || fail "a read-only pragma"
"$GS" query --db sh.db "PRAGMA table_info(jobs)" --format csv | grep -q "^0,job_id" || fail "PRAGMA table_info"
"$GS" query --db sh.db "SELECT 1; -- a comment after the one statement" --format csv > /dev/null || fail "a trailing comment"

# 2. A long query on the shard file holds no lock: a writer takes the file's
# exclusive lock at once (busy timeout 0) while the query still runs.
# (It reads a table, jobs: a query that reads none takes no lock anyway.)
"$GS" query --db sh.db "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x+1 FROM c WHERE x < 20000000) SELECT count(*) FROM c, jobs" \
  --format csv > long.txt &
qpid=$!
sleep 0.5
kill -0 $qpid 2> /dev/null || fail "the long query ended too soon to test anything"
sqlite3 -cmd ".timeout 0" sh.db "BEGIN EXCLUSIVE; UPDATE studies SET title = 'written beside a reader'; COMMIT;" ||
  fail "a writer could not lock the shard file while a query ran"
kill -0 $qpid 2> /dev/null || fail "the query ended before the writer: nothing was tested"
wait $qpid || fail "the long query failed"
[[ $(tail -1 long.txt) == 40000000 ]] || fail "the long query's answer: $(cat long.txt)"
"$GS" status --db sh.db > /dev/null || fail "status on the shard"

# 3. A FIFO as the database: refused at once, its type named, by every reader and writer.
mkfifo pipe.db
for cmd in "status --db pipe.db" "query --db pipe.db 'SELECT 1'" "run tiny.json --db pipe.db --dry-run" \
           "run tiny.json --db pipe.db" "merge w.db --into pipe.db" "merge pipe.db --into out.db" "export 00 --db pipe.db"; do
  rc=0
  eval timeout 10 "$GS" $cmd > /dev/null 2> err.txt || rc=$?
  [[ $rc -eq 2 ]] || fail "$cmd: exit $rc (124: it hung): $(cat err.txt)"
  grep -q "pipe.db: is a FIFO, not a database file" err.txt || fail "$cmd: $(cat err.txt)"
done

# 4. merge --into a symbolic link writes through to its target.
mkdir -p real && cp w.db real/target.db
ln -s real/target.db link.db
"$GS" merge sh.db --into link.db > /dev/null
[[ -L link.db ]] || fail "merge replaced the link with a file"
[[ $(readlink link.db) == real/target.db ]] || fail "the link points elsewhere now"
[[ $("$GS" query --db real/target.db "SELECT count(*) FROM jobs WHERE state = 'done'" --format csv | tail -1) == 2 ]] ||
  fail "the target lacks the merged jobs"

# 5. export from a results-only file: exit 2, and why.
"$GS" merge w.db --into results.db --results-only > /dev/null
job=$("$GS" query --db results.db "SELECT job_id FROM jobs LIMIT 1" --format csv | tail -1)
rc=0
"$GS" export "$job" --db results.db --out x.dump 2> err.txt || rc=$?
[[ $rc -eq 2 ]] && grep -q "this database holds results only" err.txt || fail "export from results only: exit $rc: $(cat err.txt)"
[[ ! -e x.dump ]] || fail "export wrote a dump"

# 6. A WAL database in a directory that cannot be written (chattr +i: for
# root too) is read as it is, without the -shm file it cannot create.
mkdir -p ro && cp w.db ro/w.db
if chattr +i ro 2> /dev/null; then
  trap 'chattr -i "$DIR/ro" 2> /dev/null || true' EXIT
  out=$("$GS" query --db ro/w.db "SELECT count(*) FROM jobs WHERE state = 'done'" --format csv 2>&1) ||
    fail "query in a read-only directory: $out"
  [[ $(tail -1 <<< "$out") == 2 ]] || fail "query in a read-only directory: $out"
  "$GS" status --db ro/w.db > /dev/null 2>&1 || fail "status in a read-only directory: $("$GS" status --db ro/w.db 2>&1)"
  chattr -i ro
else
  echo "note: chattr +i not supported here; the read-only directory case was not run"
fi
echo "readers take no lock, query only reads, paths are what they say"
