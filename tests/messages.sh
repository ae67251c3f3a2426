#!/usr/bin/env bash
# Messages that said the wrong thing (issue 53, item 10), each as a user
# meets it: what a database path is when it is none, a study that is not
# there, an older schema, a report that cannot be written where asked (said
# before anything is written), a report's stale figures, `help help`, a
# command suggestion that never guesses a deleting command, "did you mean"
# for a study name, a grid value given twice, a job back in a study after an
# edit undone, and a run's jobs removed by another process.
#   tests/messages.sh GRANSTUDY WORKDIR SOURCE_DIR
set -euo pipefail
GS=$1 DIR=$2 SRC=$(cd "$3" && pwd)
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect() {  # RC PATTERN CMD...: exit RC and PATTERN in its output
  local want=$1 pattern=$2
  shift 2
  set +e
  "$@" > out.txt 2>&1
  local rc=$?
  set -e
  [[ $rc == "$want" ]] && grep -qE -- "$pattern" out.txt || fail "$* (exit $rc, wanted $want and /$pattern/): $(cat out.txt)"
}
RES=$SRC/studies/results/fig2.db

mkdir adir && mkfifo afifo && ln -s loop loop
expect 2 "adir: is a directory, not a database file" "$GS" report --db adir --out r
expect 2 "afifo: is a FIFO, not a database file" timeout 10 "$GS" report --db afifo --out r
expect 2 "loop: is a symbolic link loop, not a database file" "$GS" report --db loop --out r
expect 2 "nosuch.db: no such database file" "$GS" report --db nosuch.db --out r
expect 2 "no study fig22 in .*fig2.db \(did you mean fig2\?\)" "$GS" plot --study fig22 --x mu --y coordination_number --db "$RES"
sqlite3 v1.db < "$SRC/tests/data/database_v1.sql"
expect 2 "older granstudy \(schema 1\) and has no study_results view: .granstudy merge v1.db --into NEW.db" \
  "$GS" plot --study quick --x mu --y coordination_number --db v1.db
# plot --study takes the physicist's names (z, phi) and labels its axes with the paper's symbols.
expect 0 "wrote ./alias.\{csv,png,svg\}" "$GS" plot --study fig2 --x mu --y z --by eps --db "$RES" --out alias
grep -q "set xlabel 'friction coefficient μ'" alias.gp && grep -q "set ylabel 'coordination number z'" alias.gp ||
  fail "plot --study labels: $(grep label alias.gp)"
# query reads a table-valued pragma; the schema table itself stays unwritable.
expect 0 "^study$" "$GS" query --db "$RES" "SELECT name FROM pragma_table_info('study_results')" --format csv
expect 2 "sqlite_master may not be modified" "$GS" query --db "$RES" "UPDATE sqlite_master SET sql = 'x'"
# Where the report cannot go: said before anything is written.
mkdir -p blocked/report.md
expect 2 "blocked/report.md is a directory: the report cannot be written there" "$GS" report --db "$RES" --out blocked
[[ ! -e blocked/figures ]] || fail "a refused report wrote its figures"
expect 2 "--out: an empty directory name" "$GS" report --db "$RES" --out ""
mkdir -p stale/figures && echo '<svg/>' > stale/figures/fig4_old.svg
expect 0 "report: removed 1 figure of an earlier report from stale/figures" "$GS" report --db "$RES" --out stale
[[ ! -e stale/figures/fig4_old.svg ]] || fail "the stale figure stayed"
# Not into the source tree's code folders; the default is ./granstudy-report.
expect 2 "--out $SRC/report/x is inside the source tree's report/ folder" "$GS" report --db "$RES" --out "$SRC/report/x"
[[ ! -e $SRC/report/x ]] || fail "a refused report wrote into the source tree"
expect 0 "report: granstudy-report/report.md" "$GS" report --db "$RES"
# help help; suggestions.
expect 0 "^usage: granstudy COMMAND" "$GS" help help
expect 2 "unknown command 's' \(did you mean one of status, studies, slurm, simulate, scene\?\)" "$GS" s
expect 2 "an empty command name" "$GS" ""
for word in s x q zz; do
  set +e; "$GS" "$word" > out.txt 2>&1; set -e
  ! grep -qE "did you mean (gc|forget)\?" out.txt || fail "'$word' suggests a deleting command: $(cat out.txt)"
done
# A study name off by case.
echo '{"name": "s1", "params": {"N": 60, "Lx": 4, "Ly": 4, "phi_i": 0.3}}' > s1.json
"$GS" run s1.json --db m.db --quiet > /dev/null
expect 2 "no study S1 in m.db \(did you mean s1\?\)" "$GS" forget S1 --db m.db
# figure --study NAME reads the study the database stored when no file is in --studies.
expect 0 "^fig2: wrote figs/fig2.\{csv,png,svg\}$" "$GS" figure fig2 --db "$RES" --study fig2 --studies /nonexistent --out figs
# status takes a study's name as forget and plot do.
expect 0 "^s1$" "$GS" status s1 --db m.db
expect 2 "no study S1 in m.db \(did you mean s1\?\)" "$GS" status S1 --db m.db
# A grid value given twice is refused, naming both.
echo '{"name": "dup", "params": {"N": 60, "Lx": 4, "Ly": 4, "phi_i": 0.3}, "grid": {"mu": [1, 0.5, 1.0]}}' > dup.json
expect 2 "grid.mu\[2\].*the same value as grid.mu\[0\]" "$GS" run dup.json --db m.db --dry-run
# An edit undone: the job the database holds already is back in the study, not new.
base='"N": 250, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5, "mu": 0.5'
echo "{\"name\": \"budget\", \"params\": {$base, \"max_steps\": 60000}}" > budget.json
"$GS" run budget.json --db b.db --quiet > /dev/null 2>&1 || true
echo "{\"name\": \"budget\", \"params\": {$base, \"max_steps\": 70000}}" > budget.json
"$GS" run budget.json --db b.db --quiet > /dev/null 2>&1 || true
echo "{\"name\": \"budget\", \"params\": {$base, \"max_steps\": 60000}}" > budget.json
expect 1 "1 job left it .*, 1 job back in it \(the database holds it already, as it ended\)" "$GS" run budget.json --db b.db
grep -q " new" out.txt && fail "a job back in its study is called new: $(cat out.txt)"
# Jobs another process removed while a run went on are said apart from "not finished".
echo '{"name": "gone", "params": {"N": 700, "Lx": 5, "Ly": 5, "phi_i": 0.3, "mu": 0.5}, "grid": {"seed": [1, 2]}}' > gone.json
"$GS" run gone.json --db g.db --jobs 1 > gone.txt 2>&1 &
pid=$!
for _ in $(seq 100); do
  sleep 0.2
  [[ $(sqlite3 g.db "SELECT count(*) FROM jobs WHERE state = 'running'" 2> /dev/null || echo 0) == 1 ]] && break
done
"$GS" forget gone --db g.db > /dev/null
"$GS" gc --db g.db > gc.txt
wait "$pid" || true
grep -qE "1 not finished|0 not finished" gone.txt && grep -q "1 job removed from the database meanwhile" gone.txt ||
  fail "a run whose pending job was removed: $(cat gone.txt) (gc: $(cat gc.txt))"
echo "messages: paths, studies, schemas, report outputs, help, suggestions, grid duplicates, jobs back and gone said as they are"
