#!/usr/bin/env bash
# granstudy measure: a packing written as a LAMMPS dump (any column order) or
# data file is measured like the study measured it: a job's exported final
# configuration gives the z and phi_f in its results row, bit for bit; a
# truncated or malformed file is one line of error and exit 2.
#   tests/measure_files.sh GRANSTUDY WORKDIR
set -euo pipefail
GS=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" && cd "$DIR"
fail() { echo "FAIL: $*" >&2; exit 1; }
cat > one.json <<'JSON'
{"name": "one", "params": {"N": 300, "Lx": 5, "Ly": 5, "phi_i": 0.3, "bulk_bottom": 1.5, "bulk_top": 1.5, "mu": 0.5}}
JSON
"$GS" run one.json --db one.db --quiet > /dev/null
job=$(sqlite3 one.db "SELECT job_id FROM results")
want=$(python3 -c "import sqlite3; r=sqlite3.connect('one.db').execute('SELECT coordination_number, phi_final, n_bulk FROM results').fetchone(); print('%.17g %.17g %d' % r)")
"$GS" export "$job" --db one.db --out final.dump 2> /dev/null
got() { python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['measurements']; print('%.17g %.17g %d' % (m['coordination_number'], m['phi_final'], m['n_bulk']))" "$1"; }
"$GS" measure final.dump --set bulk_bottom=1.5 --set bulk_top=1.5 --set mu=0.5 --json m1.json > /dev/null
[[ $(got m1.json) == "$want" ]] || fail "the exported dump measures $(got m1.json), the job measured $want"

# The same atoms, columns shuffled and two extra ones, LIGGGHTS style.
awk 'BEGIN{a=0} /^ITEM: ATOMS/{print "ITEM: ATOMS radius vz z mass y type x id vx vy"; a=1; next}
     a==1{print $6, $9, $5, 1, $4, $2, $3, $1, $7, $8; next} {print}' final.dump > shuffled.dump
"$GS" measure shuffled.dump --set bulk_bottom=1.5 --set bulk_top=1.5 --set mu=0.5 --json m2.json > /dev/null
[[ $(got m2.json) == "$want" ]] || fail "the shuffled dump measures $(got m2.json), not $want"

# Precision: the same packing with its positions at %g (LAMMPS' default) and
# %.8g. %g resolves 1e-4 d here, over the mean overlap: refused, exit 2, one
# line saying how to write the dump; --force measures it with a warning. %.8g
# (1e-6 d) is measured with a warning and gives the exact z; %.17g no warning.
reformat() {  # FORMAT OUT [IN [COLUMNS [EVERY]]]: the coordinates COLUMNS (default x y z) of every EVERY-th atom of IN written with FORMAT
  python3 - "$1" "$2" "${3:-final.dump}" "${4:-2,3,4}" "${5:-1}" <<'PY'
import sys
fmt, out_path, in_path = sys.argv[1], sys.argv[2], sys.argv[3]
cols, every = [int(c) for c in sys.argv[4].split(",")], int(sys.argv[5])
out, atoms, n = [], False, 0
for line in open(in_path):
    if line.startswith("ITEM:"):
        atoms = line.startswith("ITEM: ATOMS")
        out.append(line)
        continue
    if atoms:
        t = line.split()
        if n % every == 0:
            for k in cols:
                t[k] = fmt % float(t[k])
        n += 1
        line = " ".join(t) + "\n"
    out.append(line)
open(out_path, "w").writelines(out)
PY
}
reformat "%g" g6.dump
reformat "%.8g" g8.dump
set +e
"$GS" measure g6.dump --set bulk_bottom=1.5 --set bulk_top=1.5 --set mu=0.5 > out.txt 2> err.txt
rc=$?
set -e
[[ $rc -eq 2 && $(wc -l < err.txt) -eq 1 ]] || fail "%g dump: exit $rc: $(cat err.txt)"
grep -q "x 6, y 6, z 6 significant digits (as the values round-trip): resolution 0.0001 d.*too coarse to count contacts.*format float %.17g" err.txt ||
  fail "%g dump: $(cat err.txt)"
"$GS" measure g6.dump --set bulk_bottom=1.5 --set bulk_top=1.5 --set mu=0.5 --force > out.txt 2> err.txt ||
  fail "%g dump with --force: exit $?"
grep -q "warning: g6.dump: positions written to x 6, y 6, z 6 significant digits.*measured anyway: --force" err.txt ||
  fail "%g --force: no warning: $(cat err.txt)"
"$GS" measure g8.dump --set bulk_bottom=1.5 --set bulk_top=1.5 --set mu=0.5 --json m8.json > out.txt 2> err.txt ||
  fail "%.8g dump: exit $?"
grep -q "warning: g8.dump: positions written to x 8, y 8, z 8 significant digits (as the values round-trip): resolution 1e-06 d" err.txt ||
  fail "%.8g dump: no precision warning: $(cat err.txt)"
[[ $(got m8.json | cut -d' ' -f1) == $(got m1.json | cut -d' ' -f1) ]] || fail "%.8g dump: z $(got m8.json), exact $(got m1.json)"
"$GS" measure final.dump --set bulk_bottom=1.5 --set bulk_top=1.5 --set mu=0.5 > out.txt 2> err.txt
! grep -q "significant digits" err.txt || fail "%.17g dump warned about its precision: $(cat err.txt)"
grep -q "precision            x 17, y 17, z 17 significant digits" out.txt || fail "%.17g: $(cat out.txt)"
# A small bulk is warned about, and the bulk used is printed.
grep -q "warning: final.dump: the bulk holds 201 grains (fewer than 500)" err.txt || fail "no small-bulk warning: $(cat err.txt)"
grep -q "bulk 1.500 .. .* d, 201 grains" out.txt || fail "the bulk used is not printed: $(cat out.txt)"
# The digits are read from the values, column by column (item 6 of issue 53):
# a %g dump re-printed with %.17g, the z column alone at %g, half the atoms
# at %g are each as coarse as %g, and refused.
reformat "%.17g" g6as17.dump g6.dump
reformat "%g" zonly.dump final.dump 4
reformat "%g" half.dump final.dump 2,3,4 2
for f in g6as17:"x 6, y 6, z 6" zonly:"x 17, y 17, z 6" half:"x [67], y [67], z [67]"; do
  name=${f%%:*} digits=${f#*:}
  set +e
  "$GS" measure "$name.dump" --set bulk_bottom=1.5 --set bulk_top=1.5 --set mu=0.5 > out.txt 2> err.txt
  rc=$?
  set -e
  [[ $rc -eq 2 ]] && grep -q "$digits significant digits (as the values round-trip).*too coarse" err.txt ||
    fail "$name.dump: exit $rc, $(cat err.txt)"
done
# An exported job carries its parameters beside the dump (FILE.granstudy.json):
# measure with no --set uses its bulk margins, says so, and gives the job's z
# and phi_f to the last digit; without the file it says it used the defaults.
"$GS" measure final.dump --json m0.json > out.txt 2> err.txt
[[ $(got m0.json) == "$want" ]] || fail "the exported dump alone measures $(got m0.json), the job $want"
grep -q "parameters           from final.dump.granstudy.json (job $job); bulk from 1.5 d above the bed to 1.5 d below the surface" out.txt ||
  fail "measure does not say where its parameters came from: $(cat out.txt)"
cp final.dump bare.dump
"$GS" measure bare.dump > out.txt 2> err.txt
grep -q "parameters           the defaults and --set; bulk from 4 d above the bed to 4 d below the surface" out.txt ||
  fail "measure of a bare dump: $(cat out.txt)"

# Bad files: one line on stderr, exit 2.
check_bad() {  # FILE PATTERN
  set +e
  "$GS" measure "$1" > out.txt 2> err.txt
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "$1: exit $rc, not 2"
  [[ $(wc -l < err.txt) -eq 1 ]] || fail "$1: not one line of error: $(cat err.txt)"
  grep -q "$2" err.txt || fail "$1: the error does not say '$2': $(cat err.txt)"
}
head -n 100 final.dump > truncated.dump
check_bad truncated.dump "truncated.dump:.*truncated"
sed 's/^ITEM: ATOMS id type x y z radius/ITEM: ATOMS id type x y z/' final.dump > noradius.dump
check_bad noradius.dump "need id, type, x y z .* and radius"
sed '12s/^\([0-9]*\) 1 [^ ]*/\1 1 nan/' final.dump > nan.dump
check_bad nan.dump "nan.dump:12: not a finite number"
printf 'not a packing\n' > junk.txt
check_bad junk.txt "junk.txt"
check_bad missing.dump "missing.dump: no such file"
echo "measure: exported dump and shuffled columns give the job's z and phi_f bit for bit; bad files refused"
