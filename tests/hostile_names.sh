#!/usr/bin/env bash
# No shell runs on user data (issue 53, item 1): every path-taking command
# (run, plot, figure, export, measure, report, query, status, studies, merge,
# scene, simulate) given a directory and file names that hold ', ", $(…),
# `…`, ;, a space and a newline, and a database whose job ids and study names hold them, writes its
# files or gives a clear error, and no marker file appears. gnuplot runs
# backquotes in double-quoted strings, so the figures' titles are tried too.
set -euo pipefail
GS=$1 DIR=$2 SRC=$3
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
markers() { find "$DIR" / -maxdepth 1 -name 'PWNED*' 2>/dev/null; find "$DIR" -name 'PWNED*' 2>/dev/null; }
# A name that a shell (and gnuplot's backquotes) would run five ways; the
# directory holds a line break too (a figure's own file name may not: below).
name=$'x\'; touch PWNED1; echo \'"$(touch PWNED2)`touch PWNED3`;touch PWNED4 a b'
evil="$name"$'\nc'
mkdir -p "$evil"
cat > "$evil/$evil.json" <<'JSON'
{"name": "one", "params": {"N": 400, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5, "mu": 0.5}}
JSON

"$GS" run "$evil/$evil.json" --db "$evil/$evil.db" --quiet > run.txt 2>&1 || fail "run: $(cat run.txt)"
db="$evil/$evil.db"
job=$("$GS" query --db "$db" "SELECT job_id FROM jobs" --format csv | tail -n +2)

check_figure() {  # PREFIX: the PNG and SVG written under that (hostile) path
  [[ -s "$1.png" && -s "$1.svg" ]] || fail "no figure at $(printf %q "$1"): $(ls -la "$(dirname "$1")")"
}

"$GS" plot "$job" --db "$db" --out "$evil/h-$name" > p1.txt 2>&1 || fail "plot JOB: $(cat p1.txt)"
check_figure "$evil/h-$name"
"$GS" plot --study one --x mu --y coordination_number --db "$db" --out "$evil/s-$name" > p2.txt 2>&1 ||
  fail "plot --study: $(cat p2.txt)"
check_figure "$evil/s-$name"
set +e
"$GS" plot "$job" --db "$db" --out "$evil/nl-$evil" > p5.txt 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q "holds a line break" p5.txt || fail "a line break in a figure's name (rc $rc): $(cat p5.txt)"
[[ -z $(find "$DIR" -name 'nl-*') ]] || fail "a refused name left files: $(find "$DIR" -name 'nl-*')"
mkdir -p "$evil/studies" && cp "$evil/$evil.json" "$evil/studies/one.json"
"$GS" figure fig1 --db "$db" --study one --studies "$evil/studies" --out "$evil/fig-$evil" > f.txt 2>&1 ||
  fail "figure: $(cat f.txt)"
check_figure "$evil/fig-$evil/fig1"
"$GS" export "$job" --db "$db" --out "$evil/e-$evil.dump" > e.txt 2>&1 || fail "export: $(cat e.txt)"
[[ -s "$evil/e-$evil.dump" ]] || fail "export wrote nothing"
"$GS" measure "$evil/e-$evil.dump" > m.txt 2>&1 || fail "measure: $(cat m.txt)"
# The commands that only read or write files, each given the hostile paths too.
"$GS" query --db "$db" "SELECT count(*) FROM jobs" --format csv > q.txt 2>&1 || fail "query: $(cat q.txt)"
"$GS" status --db "$db" > st.txt 2>&1 || fail "status: $(cat st.txt)"
"$GS" studies --db "$db" > ss.txt 2>&1 || fail "studies: $(cat ss.txt)"
"$GS" merge "$db" --into "$evil/m-$name.db" > mg.txt 2>&1 || fail "merge: $(cat mg.txt)"
[[ -s "$evil/m-$name.db" ]] || fail "merge wrote nothing"
"$GS" scene --set N=60 --set Lx=4 --set Ly=4 --set phi_i=0.3 --out "$evil/s-$name.data" > sc.txt 2>&1 || fail "scene: $(cat sc.txt)"
"$GS" simulate --start "$evil/s-$name.data" --set N=60 --set Lx=4 --set Ly=4 --steps 200 --json "$evil/j-$name.json" \
  --log "$evil/l-$name.log" --dump "$evil/d-$name.dump" --quiet > si.txt 2>&1 || fail "simulate: $(cat si.txt)"
[[ -s "$evil/j-$name.json" && -s "$evil/l-$name.log" && -s "$evil/d-$name.dump" ]] || fail "simulate wrote nothing"
set +e
"$GS" report --db "$db" --out "$evil/r-$evil" > r.txt 2>&1
rc=$?
set -e
[[ $rc -le 1 && -s "$evil/r-$evil/report.md" ]] || fail "report (rc $rc): $(cat r.txt)"
[[ -z $(markers) ]] || fail "a shell ran on a path: $(markers)"

# A database whose job id and study name hold the same: the default output
# names and every title come from them.
cp "$db" h.db
sqlite3 h.db "PRAGMA foreign_keys = OFF;
  UPDATE jobs SET job_id = '$(printf "%s" "$evil" | sed "s/'/''/g")' ;
  UPDATE study_jobs SET job_id = (SELECT job_id FROM jobs);
  UPDATE runs SET job_id = (SELECT job_id FROM jobs);
  UPDATE results SET job_id = (SELECT job_id FROM jobs);
  UPDATE distributions SET job_id = (SELECT job_id FROM jobs);
  UPDATE job_history SET job_id = (SELECT job_id FROM jobs);
  UPDATE studies SET name = '$(printf "%s" "$evil" | sed "s/'/''/g")';"
mkdir -p out && cd out
"$GS" plot "x'" --db ../h.db > p3.txt 2>&1 || fail "plot of a hostile job id: $(cat p3.txt)"
ls history-* > /dev/null 2>&1 || fail "plot of a hostile job id wrote no history-*: $(ls)"
"$GS" plot --study "$evil" --x mu --y coordination_number --db ../h.db > p4.txt 2>&1 ||
  fail "plot --study of a hostile name: $(cat p4.txt)"
[[ $(find . -maxdepth 1 -name '*.png' | wc -l) -eq 2 ]] || fail "expected two PNGs here: $(ls)"
"$GS" figure fig1 --db ../h.db --study "$evil" --studies "../$evil/studies" --out figs > f2.txt 2>&1 || true
cd ..
[[ -z $(markers) ]] || fail "a shell ran on a database's names: $(markers)"

# No shell anywhere in the product: no system() or popen() in the sources.
if grep -rnE '\b(std::)?(system|popen)\s*\(' "$SRC"/{engine,common,study,db,figures,report,runner,cli,bench} \
     --include='*.cpp' --include='*.hpp' | grep -v '^\s*//' ; then
  fail "a shell call is back in the sources (above)"
fi
echo "hostile names: figures written, no shell ran"
