#!/usr/bin/env bash
# A claim turns "not reproduced" when the data say so: fig7_tall's committed
# results, then the same file with every frictionless z lowered by 0.05 (a
# doctored database). The frictionless z at k_n = 2e5 and the isostatic limit
# are reproduced by the first and not by the second.
#   tests/report_doctored.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1
DIR=$2
SRC=$(cd "$3" && pwd)
rm -rf "$DIR" && mkdir -p "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
verdict() { awk -v id="$1" '$1 == id { $1 = ""; sub(/^ +/, ""); print; exit }' "$2"; }
cp "$SRC/studies/results/fig7_tall.db" "$DIR/honest.db"
cp "$SRC/studies/results/fig7_tall.db" "$DIR/doctored.db"
sqlite3 "$DIR/doctored.db" "UPDATE results SET coordination_number = coordination_number - 0.05
  WHERE job_id IN (SELECT job_id FROM jobs WHERE mu = 0)"
"$GS" report --db "$DIR/honest.db" --out "$DIR/honest" > "$DIR/honest.log"
"$GS" report --db "$DIR/doctored.db" --out "$DIR/doctored" > "$DIR/doctored.log"
for id in fig2-z-frictionless-088 fig7a-isostatic; do
  [[ $(verdict $id "$DIR/honest.log") == reproduced* ]] || fail "$id on the honest file: $(verdict $id "$DIR/honest.log")"
  [[ $(verdict $id "$DIR/doctored.log") == "not reproduced"* ]] ||
    fail "$id on the doctored file: $(verdict $id "$DIR/doctored.log")"
  grep -q "id=\"$id\">$id — not reproduced<" "$DIR/doctored/report.html" || fail "$id's verdict is not in the doctored report.html"
done
# Two jobs of one point that differ in more than the seed (here stall_time)
# are no point: the claim is open and says which jobs and which parameter,
# and the rest of the report stands.
cp "$SRC/studies/results/fig7_tall.db" "$DIR/mixed.db"
sqlite3 "$DIR/mixed.db" "UPDATE jobs SET params_json = json_set(params_json, '\$.stall_time', 50.0)
  WHERE job_id = (SELECT job_id FROM jobs WHERE mu = 0 AND kn = 200000 AND seed = 2)"
"$GS" report --db "$DIR/mixed.db" --out "$DIR/mixed" > "$DIR/mixed.log"
[[ $(verdict fig2-z-frictionless-088 "$DIR/mixed.log") == open* ]] ||
  fail "a mixed point: $(verdict fig2-z-frictionless-088 "$DIR/mixed.log")"
grep -q "differ in stall_time, not only by seed" "$DIR/mixed/report.md" || fail "the mixed point's note does not say why"
[[ $(verdict fig2-z-frictional "$DIR/mixed.log") == reproduced* ]] || fail "the rest of the report did not stand"
# Stalled jobs are left out and said to be: in the header, and in the scale of
# the claim whose point they belong to (fig7_tall has one, [0.5, 0.88] at
# k_n = 2e7 seed 2); a second one stalled in a copy is named too, and the same
# job done in a later file is done.
scale_of_claim() { awk -v id="$1" 'index($0, "id=\"" id "\"") { on = 1 } on && /^- \*\*Scale\*\*/ { print; exit }' "$2"; }
grep -q "; 1 stalled job left out (fig7_tall 1;" "$DIR/honest/report.md" || fail "the header does not count the stalled job"
[[ $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/honest/report.md") == *"left out, stalled: 1 job (seed 2);"* ]] ||
  fail "the stalled seed is not named: $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/honest/report.md")"
cp "$SRC/studies/results/fig7_tall.db" "$DIR/stalled.db"
sqlite3 "$DIR/stalled.db" "UPDATE jobs SET state = 'stalled' WHERE mu = 0.5 AND eps = 0.88 AND kn = 2e7 AND seed = 3"
"$GS" report --db "$DIR/stalled.db" --out "$DIR/stalled" > "$DIR/stalled.log"
grep -q "; 2 stalled jobs left out (fig7_tall 2;" "$DIR/stalled/report.md" || fail "the header does not count two stalled jobs"
[[ $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/stalled/report.md") == *"left out, stalled: 2 jobs (seeds 2, 3);"* ]] ||
  fail "two stalled seeds: $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/stalled/report.md")"
"$GS" report --db "$DIR/stalled.db" --db "$DIR/honest.db" --out "$DIR/stalled_then_done" > /dev/null
[[ $(scale_of_claim fig7b-hyperstatic-0.5-0.88 "$DIR/stalled_then_done/report.md") == *"left out, stalled: 1 job (seed 2);"* ]] ||
  fail "a job done in a later file is still counted stalled"
# A claim without its jobs is "not run", never a verdict.
[[ $(verdict arrest-z "$DIR/honest.log") == "not run"* ]] || fail "arrest-z without jobs: $(verdict arrest-z "$DIR/honest.log")"
echo "doctored database: two claims turn not reproduced; a mixed point is open, saying why; stalled jobs are counted and named; a claim without jobs is not run"
