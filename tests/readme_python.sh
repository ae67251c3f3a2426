#!/usr/bin/env bash
# The README's Python snippet runs as printed, on a database of done jobs (a
# copy of a committed results file), and prints what `granstudy query` finds.
set -euo pipefail
GS=$1 README=$2 DB_IN=$3 DIR=$4
rm -rf "$DIR" && mkdir -p "$DIR"
sed -n '/^```python$/,/^```$/p' "$README" | sed '1d;$d' > "$DIR/snippet.py"
[ -s "$DIR/snippet.py" ] || { echo "no python block in $README"; exit 1; }
cp "$DB_IN" "$DIR/results.db"
out=$(cd "$DIR" && GRANSTUDY_DB="$DIR/results.db" python3 snippet.py)
echo "$out"
n=$(echo "$out" | grep -cE '^mu = [0-9.e+-]+: z = [0-9]+\.[0-9]{3}, phi_f = 0\.[0-9]{4} over [0-9]+ jobs$')
want=$("$GS" query --db "$DIR/results.db" "SELECT count(DISTINCT j.mu) FROM jobs j JOIN results r USING (job_id) WHERE j.state = 'done'" --format csv | tail -1)
[ "$n" -ge 1 ] && [ "$n" -eq "$want" ] || { echo "expected $want lines of the form 'mu = ..: z = ..', got $n"; exit 1; }
# the first line's z is the query's
z_py=$(echo "$out" | head -1 | sed 's/.*z = \([0-9.]*\),.*/\1/')
z_q=$("$GS" query --db "$DIR/results.db" "SELECT printf('%.3f', avg(r.coordination_number)) FROM jobs j JOIN results r USING (job_id) WHERE j.state = 'done' GROUP BY j.mu ORDER BY j.mu LIMIT 1" --format csv | tail -1)
[ "$z_py" = "$z_q" ] || { echo "python says z = $z_py, granstudy query $z_q"; exit 1; }
echo "the README's snippet ran: $n lines, z as granstudy query gives it"
