#!/usr/bin/env bash
# A sweep whose database cannot grow (a file-size limit, ulimit -f: writes
# fail like on a full disk) stops cleanly: exit 1 with one line naming the
# file and the cause, no abort, no job marked failed, the file passes
# integrity_check; run again without the limit, it resumes and ends with the
# science tables of an uninterrupted run. Then the same for a shard file
# (rollback journal).
#   tests/run_disk_full.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1
DIR=$2
SRC=$3
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
source "$SRC/tests/storage_fault_checks.sh"
write_study_and_reference

for mode in wal shard; do
  extra=()
  [[ $mode == shard ]] && extra=(--shard 0/1)
  set +e
  (ulimit -f 300; "$GS" run tiny.json --db full.db --jobs 2 --checkpoint-every 0.2 --quiet "${extra[@]}" \
     > out.txt 2> err.txt)
  rc=$?
  set -e
  check_stopped_and_resumed "$mode" "$rc" full.db "\(disk I/O error\|database or disk is full\)"
done
