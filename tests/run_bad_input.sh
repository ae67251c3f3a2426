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
check malformed "malformed.json: line 1, column 36: malformed JSON: syntax error while parsing value - unexpected ']'" malformed.json
# Nesting capped before anything parses it: 100 000 brackets, in a value,
# in the grid, or as the whole file (each crashed the error message once).
python3 -c "print('{\"name\": \"x\", \"description\": ' + '[' * 100000 + ']' * 100000 + '}')" > deep_value.json
check deep_value "deep_value.json: line 1, column 93: JSON nested deeper than 64 levels" deep_value.json
python3 -c "print('{\"name\": \"x\", \"grid\": {\"mu\": ' + '[' * 100000 + ']' * 100000 + '}}')" > deep_grid.json
check deep_grid "deep_grid.json: line 1, column .*: JSON nested deeper than 64 levels" deep_grid.json
python3 -c "print('[' * 100000 + ']' * 100000)" > deep_top.json
check deep_top "deep_top.json: line 1, column 65: JSON nested deeper than 64 levels" deep_top.json
study duplicate '{"name": "x", "grid": {"mu": [0, 1], "mu": [2]}}'
check duplicate 'duplicate.json: grid: duplicate key "mu"' duplicate.json
study duplicate_top '{"name": "x", "name": "y"}'
check duplicate_top 'duplicate_top.json: top level: duplicate key "name"' duplicate_top.json
# Values that would pass, then die at run time (std::bad_alloc) or never settle.
study huge_box '{"name": "x", "params": {"Lx": 1e308}}'
check huge_box "box too large: Lx Ly = inf d^2, at most 1e6 d^2" huge_box.json
study thin_slab '{"name": "x", "params": {"phi_i": 1e-300}}'
check thin_slab "the poured slab N (pi/6) / phi_i = 2.61799e+303 d^3 is over 1e8 d^3" thin_slab.json
study stiff '{"name": "x", "cases": [{"kn": 1e308}]}'
check stiff "the pour cannot finish" stiff.json
study init_ke '{"name": "x", "params": {"init_ke": 1e300}}'
check init_ke "params.init_ke = 1e+300: must be between 0 and 1e6" init_ke.json
study check_every '{"name": "x", "params": {"ke_check_every": 1e11}}'
check check_every "params.ke_check_every = 100000000000.0: must be between 1 and 10^8" check_every.json
mkfifo fifo.json
check fifo_study "fifo.json: file: the study file is a FIFO, not a regular file" fifo.json
study start_dir '{"name": "x", "params": {"start": "."}}'
check start_dir "is a directory, not a regular file" start_dir.json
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
