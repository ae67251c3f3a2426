#!/usr/bin/env bash
# No false "done" (docs/model.md "Stopping"): a job whose KE falls below
# ke_stop without forming a packing ends failed with the reason and no
# results; a job whose step budget cannot cover the pour is refused before
# anything runs (exit 2, no database).
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*"; exit 1; }
# Weightless grains with an initial KE of 1 mgd cool by collisions below
# ke_stop = 0.5 while flying apart: the KE stopped, no pile formed.
cat > gas.json <<'JSON'
{"name": "gas", "params": {"N": 12, "Lx": 3.5, "Ly": 3.5, "phi_i": 0.15, "gravity": 0, "init_ke": 1,
 "ke_stop": 0.5, "bulk_bottom": 0.5, "bulk_top": 0.5}, "cases": [{"seed": 1}, {"seed": 2}]}
JSON
q() { "$GS" query --db g.db "$1" --format csv | tail -n +2; }
set +e
out=$("$GS" run gas.json --db g.db 2>&1)
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "run exited $rc, expected 1: $out"
[[ $(q "SELECT count(*) FROM jobs WHERE state = 'failed' AND reason LIKE '%not a packing: no two grains touch%'") == 2 ]] ||
  fail "jobs not failed as no packing: $(q "SELECT state, reason FROM jobs")"
[[ $(q "SELECT count(*) FROM jobs WHERE state = 'done'") == 0 ]] || fail "a job is done"
[[ $(q "SELECT count(*) FROM results") == 0 ]] || fail "results were stored"
[[ $(q "SELECT count(*) FROM runs WHERE status = 'failed' AND reason LIKE 'not a packing%'") == 2 ]] ||
  fail "runs: $(q "SELECT status, reason FROM runs")"
# kn = 1e308: dt = 5e-156, the pour cannot finish in any budget.
echo '{"name": "stiff", "params": {"N": 100, "Lx": 4, "Ly": 4, "phi_i": 0.3}, "cases": [{"kn": 1e308}]}' > stiff.json
set +e
"$GS" run stiff.json --db s.db > /dev/null 2> err.txt
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "kn = 1e308: exit $rc: $(cat err.txt)"
grep -q "stiff.json: job kn=1e+308 (max_steps).*the pour cannot finish" err.txt || fail "kn = 1e308: $(cat err.txt)"
[[ ! -e s.db ]] || fail "kn = 1e308 wrote a database"
# simulate refuses it too; --steps runs a fixed number of steps instead, exit 0.
set +e
"$GS" simulate --set N=100 --set Lx=4 --set Ly=4 --set kn=1e308 --quiet > /dev/null 2> err.txt
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "the pour cannot finish" err.txt || fail "simulate kn = 1e308: exit $rc: $(cat err.txt)"
"$GS" simulate --set N=100 --set Lx=4 --set Ly=4 --set phi_i=0.3 --set kn=2e11 --steps 50 --quiet > sim.txt ||
  fail "simulate --steps: exit $?"
grep -q "status *stopped: ran the 50 steps asked for" sim.txt || fail "simulate --steps: $(cat sim.txt)"
echo "no false done: 2 gas jobs failed as no packing, kn = 1e308 refused"
