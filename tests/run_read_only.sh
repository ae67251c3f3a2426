#!/usr/bin/env bash
# A database that turns read-only mid-run (chattr +i on the file and its WAL:
# every write fails with EPERM, for root too and through the descriptors
# already open) stops the sweep cleanly: exit 1 with one line naming the file
# and the cause, no abort, no job marked failed, integrity_check ok; once it
# is writable again the sweep resumes to the science tables of an
# uninterrupted run. Then the same for a shard file (rollback journal).
# Needs a filesystem with the immutable attribute (ext2/3/4, xfs, btrfs): the
# work directory's, else /var/tmp's or /tmp's; skipped (exit 77) where none has it.
#   tests/run_read_only.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1
DIR=$2
SRC=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
source "$SRC/tests/storage_fault_checks.sh"
pick_dir() {
  for d in "$DIR" "/var/tmp/granstudy-read-only-test-$$" "/tmp/granstudy-read-only-test-$$"; do
    rm -rf "$d" && mkdir -p "$d" || continue
    if touch "$d/probe" && chattr +i "$d/probe" 2>/dev/null; then
      chattr -i "$d/probe"; rm -f "$d/probe"; echo "$d"; return
    fi
    rm -rf "$d"
  done
}
WORK=$(pick_dir)
[[ -n "$WORK" ]] || { echo "SKIP: no filesystem here supports chattr +i"; exit 77; }
cd "$WORK"
unlock() { chattr -i ro.db ro.db-wal ro.db-journal 2>/dev/null || true; }
trap 'unlock; [[ "$WORK" != "$DIR" ]] && rm -rf "$WORK"' EXIT
write_study_and_reference

for mode in wal shard; do
  extra=()
  [[ $mode == shard ]] && extra=(--shard 0/1)
  "$GS" run tiny.json --db ro.db --jobs 2 --checkpoint-every 0.2 --quiet "${extra[@]}" > out.txt 2> err.txt &
  pid=$!
  # Lock the files once the first job has finished (the rest are still running).
  for _ in $(seq 1 600); do
    [[ -f ro.db ]] && [[ $(sqlite3 -readonly ro.db "SELECT count(*) FROM jobs WHERE state = 'done'" 2>/dev/null || echo 0) -ge 1 ]] && break
    sleep 0.05
  done
  chattr +i ro.db
  for f in ro.db-wal ro.db-journal; do [[ -f $f ]] && chattr +i "$f"; done
  set +e
  wait "$pid"
  rc=$?
  set -e
  unlock
  check_stopped_and_resumed "$mode" "$rc" ro.db \
    "\(disk I/O error (\(a write to the file failed\|Operation not permitted\))\|attempt to write a readonly database\)"
done
