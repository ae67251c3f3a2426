#!/usr/bin/env bash
# Everything the committed results feed, brought up to date from the background queue in one go, as a
# session does before it commits (docs/reproduction.md "The two scales"): the results-only snapshots,
# every committed figure, the report, docs/reproduction.md's synced tables, then the tests that compare
# them. It prints the claims whose verdicts moved: their reasons in docs/reproduction.md are prose, to
# be read again by hand. Nothing is committed.
#   scripts/refresh_committed.sh [GRANSTUDY]     (default build/granstudy)
set -euo pipefail
cd "$(dirname "$0")/.."
GS=${1:-build/granstudy}
[[ -x $GS ]] || { echo "refresh_committed: $GS is not built (scripts/setup.sh)" >&2; exit 2; }
scripts/background_queue.sh snapshot
scripts/redraw_figures.sh "$GS" | tail -n 1
dbs=()
for f in studies/results/*.db; do dbs+=(--db "$f"); done
"$GS" report "${dbs[@]}" --out studies/report | tail -n 1
grep -o '^\*\*[0-9]* claims: [^*]*\*\*' studies/report/report.md
echo "moved (read each one's reason in docs/reproduction.md again):"
scripts/sync_reproduction_table.py | grep -v '^scales: ' | sed 's/^/  /'
ctest --test-dir build -R "committed|estimates|reproduction|report|figure" --output-on-failure | tail -n 3
