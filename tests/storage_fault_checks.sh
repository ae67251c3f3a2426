# What every storage-fault test shares (sourced by run_disk_full.sh and
# run_read_only.sh, which define fail, GS, SRC and, per mode, extra[]).

# The 8-job study of the tests (tiny.json) and the science tables of its
# uninterrupted run (straight.txt), in the current directory.
write_study_and_reference() {
  cat > tiny.json <<'JSON'
{"name": "tiny", "params": {"N": 150, "Lx": 4, "Ly": 4, "phi_i": 0.3, "bulk_bottom": 1, "bulk_top": 1,
 "ke_stop": 1e-6}, "grid": {"mu": [0, 0.5], "kn": [2e5, 2e6], "seed": [1, 2]}}
JSON
  "$GS" run tiny.json --db straight.db --jobs 2 --quiet > /dev/null
  bash "$SRC/tests/science_tables.sh" straight.db > straight.txt
}

# What a test asserts once the sweep has stopped on its fault:
#   check_stopped_and_resumed MODE RC DB ERROR_REGEX
# exit 1 with one line of error naming the file and the cause, no abort,
# integrity_check ok, no job marked failed, not every job done yet; then a
# rerun resumes to the science tables of the uninterrupted run.
check_stopped_and_resumed() {
  local mode=$1 rc=$2 db=$3 pattern=$4
  [[ $rc -eq 1 ]] || fail "$mode: the sweep exited $rc, not 1 ($(cat err.txt))"
  [[ $(wc -l < err.txt) -eq 1 ]] || fail "$mode: more than one line of error: $(cat err.txt)"
  grep -q "^granstudy: error: $db: $pattern" err.txt || fail "$mode: the error does not name the file and the cause: $(cat err.txt)"
  [[ $(sqlite3 "$db" "PRAGMA integrity_check") == ok ]] || fail "$mode: integrity_check after the fault"
  local failed done_before
  failed=$(sqlite3 "$db" "SELECT count(*) FROM jobs WHERE state = 'failed'")
  [[ $failed -eq 0 ]] || fail "$mode: $failed jobs were marked failed for a storage error"
  done_before=$(sqlite3 "$db" "SELECT count(*) FROM jobs WHERE state = 'done'")
  [[ $done_before -lt 8 ]] || fail "$mode: the fault came too late (all 8 jobs done)"
  "$GS" run tiny.json --db "$db" --jobs 2 --quiet "${extra[@]}" > /dev/null || fail "$mode: the resumed sweep failed"
  bash "$SRC/tests/science_tables.sh" "$db" > resumed.txt
  cmp -s straight.txt resumed.txt || fail "$mode: the resumed sweep's science tables differ from an uninterrupted run"
  echo "$mode: stopped with $done_before of 8 jobs done: $(cat err.txt); resumed to the same science tables"
  rm -f "$db" "$db-wal" "$db-shm" "$db-journal"
}
