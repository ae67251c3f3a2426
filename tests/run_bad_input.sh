#!/usr/bin/env bash
# Every bad input to `granstudy run`: exit 2, an error naming the file and the
# key or value, and nothing written (no database file appears).
set -uo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail=0
check() {  # name, expected text, args...
  local name=$1 want=$2
  shift 2
  rm -f out.db*
  "$GS" run "$@" --db out.db > stdout.txt 2> stderr.txt
  local rc=$?
  if [[ $rc -ne 2 ]]; then echo "$name: exit $rc, expected 2"; fail=1; fi
  if ! grep -q -- "$want" stderr.txt; then echo "$name: error lacks '$want': $(cat stderr.txt)"; fail=1; fi
  if [[ $(wc -l < stderr.txt) -ne 1 ]]; then echo "$name: error is not one line"; fail=1; fi
  if ls out.db* > /dev/null 2>&1; then echo "$name: a database was written"; fail=1; fi
}
study() { echo "$2" > "$1.json"; }
study malformed '{"name": "x", "grid": {"mu": [0, 1,]}}'
check malformed "malformed.json: line 1: malformed JSON" malformed.json
study unknown_key '{"name": "x", "prams": {}}'
check unknown_key "unknown_key.json: prams" unknown_key.json
study unknown_param '{"name": "x", "params": {"friction": 1}}'
check unknown_param "params.friction = 1: unknown parameter" unknown_param.json
study wrong_type '{"name": "x", "params": {"kn": "stiff"}}'
check wrong_type 'params.kn = "stiff": expected a number' wrong_type.json
study phi '{"name": "x", "params": {"phi_i": 0.4}}'
check phi "params.phi_i = 0.4" phi.json
study kn '{"name": "x", "grid": {"kn": [2e5, -1]}}'
check kn "grid.kn\[1\] = -1" kn.json
study eps '{"name": "x", "params": {"eps": 1.5}}'
check eps "params.eps = 1.5" eps.json
study mu '{"name": "x", "params": {"mu": -0.5}}'
check mu "params.mu = -0.5" mu.json
study n '{"name": "x", "params": {"N": 0}}'
check n "params.N = 0" n.json
study box '{"name": "x", "params": {"Lx": 1}}'
check box "box too small" box.json
study empty '{"name": "x", "grid": {"seed": []}}'
check empty "empty grid axis" empty.json
study absurd '{"name": "x", "grid": {"seed": [1,2,3,4,5,6,7,8,9,10], "mu": [1,2,3,4,5,6,7,8,9,10], "eps": [0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1], "kn": [1,2,3,4,5,6,7,8,9,10], "gamma_t": [1,2,3,4,5,6,7,8,9,10], "skin": [0.1,0.2]}}'
check absurd "more than 100000 jobs" absurd.json
study nostart '{"name": "x", "params": {"start": "missing.data"}}'
check missing_start "missing.data does not exist" nostart.json
check missing_study "cannot open study file" no-such-study.json
study good '{"name": "x", "params": {"N": 10}}'
"$GS" run good.json --db /nonexistent-dir/x.db > /dev/null 2> stderr.txt
rc=$?
[[ $rc -eq 2 ]] && grep -q "/nonexistent-dir/x.db: directory /nonexistent-dir does not exist" stderr.txt \
  || { echo "unwritable db: exit $rc: $(cat stderr.txt)"; fail=1; }
# A database of a newer schema version is refused and left as it was.
"$GS" run good.json --db newer.db --quiet > /dev/null 2>&1
sqlite3 newer.db "PRAGMA user_version = 7"
before=$(sqlite3 newer.db "SELECT count(*) FROM runs")
"$GS" run good.json --db newer.db > /dev/null 2> stderr.txt
rc=$?
[[ $rc -eq 2 ]] && grep -q "schema version 7 is newer" stderr.txt \
  || { echo "newer schema: exit $rc: $(cat stderr.txt)"; fail=1; }
[[ $(sqlite3 newer.db "SELECT count(*) FROM runs") == "$before" ]] || { echo "newer schema db was written"; fail=1; }
[[ $fail -eq 0 ]] && echo "all bad inputs refused with exit 2, nothing written"
exit $fail
