#!/usr/bin/env bash
# The paper-scale studies' estimated_cpu_hours are current: each within 15 % of what
# scripts/estimate_cpu_hours.py makes of the committed results files (issue 52, item 5).
# When a committed snapshot moves an estimate past that, rerun the script and update the
# study file (its description says how the number was made). The check itself can fail:
# fig7_full with its old 10 d estimate (65 CPU h) is refused.
set -euo pipefail
GS=$1 SRC=$2 WORK=$3
cd "$SRC"
dbs=()
for f in studies/results/*.db; do dbs+=(--db "$f"); done
# --ratio-frictional (issue 52's settle: 572 s at N = 20 000 against 128 s at N = 5000) is the
# fallback for a results file with no frictional paper-scale job; since 2026-12-25 the committed
# one has them, and the measured ratio (paper_fig2's mu = 0.5) replaces it.
for s in fig7_full paper_fig2 paper_fig9 paper_preparation paper_flow_arrest; do
  scripts/estimate_cpu_hours.py "studies/$s.json" "${dbs[@]}" --granstudy "$GS" --ratio-frictional 4.47 --check | tail -n 1
done
mkdir -p "$WORK"
python3 - "$WORK/stale.json" <<'PY'
import json, sys
d = json.load(open("studies/fig7_full.json"))
d["estimated_cpu_hours"] = 65
json.dump(d, open(sys.argv[1], "w"))
PY
if scripts/estimate_cpu_hours.py "$WORK/stale.json" "${dbs[@]}" --granstudy "$GS" --ratio-frictional 4.47 --check \
    > "$WORK/stale.out" 2>&1; then
  echo "a stale estimate (65 CPU h for fig7_full) passed the check"; exit 1
fi
grep -q "is not within 15 %" "$WORK/stale.out"
echo "estimates current; a stale one refused"
