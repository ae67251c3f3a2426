#!/usr/bin/env bash
# Shards and merge without a cluster: the shards of a study, run one after
# the other, merge into a database whose science tables equal a one-process
# run; merging twice changes nothing; a job computed differently in two
# inputs is an error naming it and leaves the output as it was; a job of the
# manifest that no input has done is reported; bad inputs are refused; a
# results-only file (--results-only) holds the results without the states.
#   tests/run_shards_merge.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1
DIR=$2
SRC=$3
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
cat > tiny.json <<'JSON'
{"name": "tiny", "params": {"N": 150, "Lx": 4, "Ly": 4, "phi_i": 0.3, "bulk_bottom": 1, "bulk_top": 1,
 "ke_stop": 1e-6}, "grid": {"mu": [0, 0.5], "kn": [2e5, 2e6], "seed": [1, 2]}}
JSON
# Every job in exactly one shard, whatever has run.
for i in 0 1 2; do "$GS" run tiny.json --shard $i/3 --dry-run --db none.db | grep -o '^  [0-9a-f]\{16\}' ; done | sort > listed.txt
[[ $(wc -l < listed.txt) -eq 8 && $(sort -u listed.txt | wc -l) -eq 8 ]] || fail "shards do not partition the 8 jobs: $(cat listed.txt)"
"$GS" run tiny.json --shard 3/3 --dry-run > /dev/null 2>&1 && fail "--shard 3/3 was accepted"

"$GS" run tiny.json --db single.db --jobs 2 --quiet > /dev/null
for i in 0 1 2; do "$GS" run tiny.json --shard $i/3 --db s$i.db --jobs 2 --quiet > /dev/null; done
[[ $(sqlite3 s0.db "PRAGMA journal_mode") == delete ]] || fail "a shard file is not in rollback-journal mode"
# The dry run after the fact: the same shard, all done.
"$GS" run tiny.json --shard 1/3 --dry-run --db s1.db | grep -q "0 of 2 jobs would run" || fail "shard 1's dry run changed"

"$GS" merge s0.db s1.db s2.db --into merged.db > /dev/null 2>&1 || fail "merge failed"
bash "$SRC/tests/science_tables.sh" single.db > single.txt
bash "$SRC/tests/science_tables.sh" merged.db > merged.txt
cmp -s single.txt merged.txt || fail "merged science tables differ from a one-process run"
before=$(sqlite3 merged.db .dump | md5sum)
"$GS" merge s0.db s1.db s2.db --into merged.db > /dev/null 2>&1 || fail "second merge failed"
[[ $(sqlite3 merged.db .dump | md5sum) == "$before" ]] || fail "merging twice changed the database"
# The one-process database merges too: the same jobs, identical.
"$GS" merge single.db --into merged.db 2>&1 | grep -q "0 jobs new, 0 replaced, 8 already there" || fail "merging the one-process run"
before=$(sqlite3 merged.db .dump | md5sum)  # (with the one-process run's runs added)

# A results-only file: no states, the same results and distributions; it
# merges back into the full database as the same jobs (nothing changes), the
# full one brings the states back into it, and a study on it has nothing to run.
"$GS" merge merged.db --into slim.db --results-only > /dev/null 2>&1 || fail "results-only merge failed"
[[ $(sqlite3 slim.db "SELECT (SELECT count(*) FROM checkpoints) + (SELECT count(*) FROM final_grains)") == 0 ]] ||
  fail "a results-only file holds states"
# (It keeps results, distributions and each job's history: 0.55 of the full
# file for these 300-grain jobs, whose states are small; ~0.1 for the paper's.)
[[ $(stat -c %s slim.db) -lt $(( $(stat -c %s merged.db) * 6 / 10 )) ]] || fail "the results-only file is not smaller"
[[ $(sqlite3 slim.db "SELECT count(*) FROM job_history") == $(sqlite3 merged.db "SELECT count(*) FROM job_history") ]] ||
  fail "the results-only file lost the jobs' history"
bash "$SRC/tests/science_tables.sh" slim.db | grep -v '^grain|\|^final_state|' > slim.txt
grep -v '^grain|\|^final_state|' single.txt > single_results.txt
cmp -s slim.txt single_results.txt || fail "the results-only file's results differ from a one-process run"
out=$("$GS" merge slim.db --into merged.db 2>&1)
grep -q "into merged.db: 0 jobs new, 0 replaced, 8 already there" <<< "$out" ||
  fail "merging the results-only file into the full one: $out"
[[ $(sqlite3 merged.db .dump | md5sum) == "$before" ]] || fail "merging the results-only file changed the full one"
cp slim.db slim_states.db
out=$("$GS" merge merged.db --into slim_states.db 2>&1)
grep -q "into slim_states.db: 0 jobs new, 8 replaced" <<< "$out" || fail "the states did not come back: $out"
bash "$SRC/tests/science_tables.sh" slim_states.db | cmp -s - single.txt || fail "states merged back differ"
"$GS" run tiny.json --db slim.db --dry-run | grep -q "0 of 8 jobs would run" || fail "a study on the results-only file reruns jobs"

# A job measured before a distribution kind existed (q6, 2026-12-17) and the
# same job run since are one job: merged either way round as identical, the
# kind the older file lacks taken from the newer; a differing bin of a kind
# both hold is still a conflict.
cp slim.db old.db
job=$(sqlite3 old.db "SELECT job_id FROM results ORDER BY job_id LIMIT 1")
q6=$(sqlite3 old.db "SELECT count(*) FROM distributions WHERE job_id = '$job' AND kind = 'q6'")
[[ $q6 -gt 0 ]] || fail "no q6 rows to take away"
sqlite3 old.db "DELETE FROM distributions WHERE job_id = '$job' AND kind = 'q6'"
cp old.db old_copy.db
out=$("$GS" merge old.db --into slim.db 2>&1)
grep -q "into slim.db: 0 jobs new, 0 replaced, 8 already there" <<< "$out" || fail "merging the older file: $out"
out=$("$GS" merge slim.db --into old.db 2>&1)
grep -q "1 job identical but for distribution kinds measured since (q6)" <<< "$out" || fail "the newer kinds: $out"
[[ $(sqlite3 old.db "SELECT count(*) FROM distributions WHERE job_id = '$job' AND kind = 'q6'") == "$q6" ]] ||
  fail "the older file did not get the q6 rows"
sqlite3 old_copy.db "UPDATE distributions SET value = value + 1e-9 WHERE job_id = '$job' AND kind = 'g_r' AND bin = 100"
out=$("$GS" merge old_copy.db --into slim.db 2>&1) && fail "a differing g(r) bin merged as identical"
grep -q "job $job is done in both old_copy.db and slim.db with different results" <<< "$out" || fail "the g(r) conflict: $out"

# A conflict names the job and leaves the output untouched.
cp s0.db bad.db
job=$(sqlite3 bad.db "SELECT job_id FROM results ORDER BY job_id LIMIT 1")
sqlite3 bad.db "UPDATE results SET coordination_number = coordination_number + 1e-12 WHERE job_id = '$job'"
set +e
out=$("$GS" merge bad.db --into merged.db 2>&1); rc=$?
set -e
[[ $rc -eq 2 ]] || fail "a conflicting merge exited $rc, not 2"
grep -q "job $job is done in both bad.db and merged.db with different results" <<< "$out" || fail "conflict message: $out"
[[ $(sqlite3 merged.db .dump | md5sum) == "$before" ]] || fail "a failed merge changed the output"
[[ ! -e merged.db.merging ]] || fail "a failed merge left its temporary behind"

# Bad inputs: not a database, a truncated file, the output given as an input.
echo "not a database" > junk.db
"$GS" merge junk.db --into x.db > /dev/null 2>&1 && fail "merged a non-database"
head -c 8192 s1.db > truncated.db
"$GS" merge truncated.db --into x.db > /dev/null 2>&1 && fail "merged a truncated database"
"$GS" merge merged.db --into merged.db > /dev/null 2>&1 && fail "merged a file into itself"
[[ ! -e x.db ]] || fail "a refused merge wrote its output"

# A manifest job that no input has done is reported (exit 1).
mkdir -p D/shards && cp s0.db s1.db D/shards/
ids=$(sqlite3 single.db "SELECT json_group_array(json_object('job_id', job_id, 'shard', 0)) FROM jobs")
echo "{\"granstudy_manifest\": 1, \"study\": \"tiny\", \"shards\": 3, \"jobs\": $ids}" > D/manifest.json
set +e
out=$("$GS" merge D/shards/s0.db D/shards/s1.db --into part.db 2> /dev/null); rc=$?
set -e
[[ $rc -eq 1 ]] || fail "a merge missing manifest jobs exited $rc, not 1"
grep -q "4 of the 8 jobs in .*manifest.json ended (done or stalled) in no input" <<< "$out" || fail "missing jobs not reported: $out"
# A job that left its study in the source leaves it in the merged file too (a snapshot's membership is its
# source's), and one that comes back joins again.
cp single.db edited.db && cp merged.db snap.db
mkdir -p edit && sed 's/"seed": \[1, 2\]/"seed": [1]/' tiny.json > edit/tiny.json
"$GS" run edit/tiny.json --db edited.db --quiet > /dev/null
members() { sqlite3 "$1" "SELECT count(*) FROM study_jobs JOIN studies USING (study_id) WHERE name = 'tiny'"; }
left() { sqlite3 "$1" "SELECT count(*) FROM study_jobs_left JOIN studies USING (study_id) WHERE name = 'tiny'"; }
[[ $(members edited.db) == 4 && $(left edited.db) == 4 ]] || fail "the edit did not leave 4 jobs: $(members edited.db) $(left edited.db)"
"$GS" merge edited.db --into snap.db --results-only > /dev/null 2>&1 || fail "merging the edited database failed"
[[ $(members snap.db) == 4 && $(left snap.db) == 4 ]] || fail "the merged file kept the jobs that left: $(members snap.db) in, $(left snap.db) gone"
"$GS" run tiny.json --db edited.db --quiet > /dev/null
"$GS" merge edited.db --into snap.db --results-only > /dev/null 2>&1 || fail "merging the restored database failed"
[[ $(members snap.db) == 8 && $(left snap.db) == 0 ]] || fail "the jobs that came back did not join again: $(members snap.db) $(left snap.db)"
echo "shards and merge: 8 jobs in 3 shards, merged = one-process run, idempotent, conflicts and bad inputs refused, membership as the source's"
