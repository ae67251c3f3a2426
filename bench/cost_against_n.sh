#!/usr/bin/env bash
# The table of cost against N (docs/performance.md "Cost against N"): the
# dense phase of each pile, both laws, granstudy and LAMMPS in one run, best
# of three each (nine at 2000 grains, whose runs are short), the codes taking turns.
#
#   bench/cost_against_n.sh [--pour] [--steps S] [--warmup W] [--mu M] WORK [ROW...]
#   bench/cost_against_n.sh --summary LOG...
#
# Every row runs the same S steps (default 1000) from its data file: a pile
# read from a file is not the pile that was written (no tangential history,
# and the frictionless piles still creep), so it compacts during its dense
# phase and its cost per grain-step changes with the steps run; rows of
# different lengths would compare different states, not different N. Row
# 2000-long: the 2000-grain pile for 20,000 steps, the window the earlier
# tables used for it (bench/cost_against_n.2026-12-24b.log), to show that difference.
# --warmup W: each code first runs W untimed steps of every row and keeps
# its contacts' history into the timed ones (granstudy-bench --dense-warmup):
# the frictional piles in the static state of a study's dense phase, which a
# data file alone cannot give.
# WORK holds the piles, one folder each (WORK/pile-mu0.5/dense.data, ...).
# The settled 2000-grain piles are made if missing (a minute each); the
# poured ones only with --pour, and then they take hours of one core (the
# frictional 98,000 1.5 h, the 500,000s about 1 h each); a pile that is
# missing is skipped, with a line that says so. ROW: any of 2000 2000-flat
# 2000-long tiled18000 poured20000 tiled98000 poured98000 tiled512000 poured500000
# (default: all), run for mu = 0.5 and then mu = 0 (--mu M: that law only). Needs
# `scripts/setup.sh --with-lammps`; run it on a quiet machine. It ends with
# the table: each row's particle-steps/s, its change against the 2000-grain
# pile of the same law and code, the ratio, the detection kept and the
# bytes per grain (arrays, resident); --summary prints that table from the
# output of earlier runs (e.g. bench/cost_against_n.2026-12-24.log; of several,
# a row of a later one replaces the same row and law of an earlier one).
set -euo pipefail

# The table from a run's output (the lines below and the bench's own).
summarize() {
  awk '
    function pct(a, b) { return (b > 0) ? sprintf(" (%+.1f %%)", 100 * (a / b - 1)) : "" }
    /^=== / { row = $2; mu = substr($3, 4); key = row SUBSEP mu
              if (!(row in seen)) { seen[row] = 1; order[++n] = row }
              delete g[key]; delete l[key]; delete missing[key]; delete arrays[key]; delete res[key]
              way[key] = (row == "2000-flat") ? "flat (forced)" : "one pass (below the thresholds)"; next }
    /^  \(no pile/ { missing[key] = 1; next }
    /^  granstudy +N=/ { g[key] = $(NF - 1); next }
    /^  LAMMPS / { l[key] = $(NF - 1); next }
    /kept after/ { way[key] = ($0 ~ /: flat kept/) ? "flat" : ($0 ~ /not asking ahead/) ? "one pass, not asking ahead" : "one pass, asking ahead"; next }
    /^  memory: / { arrays[key] = $2; res[key] = "?"; for (i = 3; i <= NF; i++) if ($i == "resident") res[key] = $(i - 1); next }
    END {
      printf "| row | mu = 0.5 granstudy | LAMMPS | ratio | way | bytes (resident) | mu = 0 granstudy | LAMMPS | ratio | way | bytes (resident) |\n"
      printf "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
      for (r = 1; r <= n; r++) {
        row = order[r]; line = "| " row
        for (m = 1; m <= 2; m++) {
          mu = (m == 1) ? "0.5" : "0"; key = row SUBSEP mu; base = "2000" SUBSEP mu
          if (!(key in g)) { line = line ((key in missing) ? " | no pile" : " | not run") " | | | | "; continue }
          line = line sprintf(" | %.2e%s", g[key], (row == "2000") ? "" : pct(g[key], g[base]))
          if (key in l) line = line sprintf(" | %.2e%s | %.2fx", l[key], (row == "2000") ? "" : pct(l[key], l[base]), g[key] / l[key])
          else line = line " | |"
          line = line " | " way[key] " | " arrays[key] " (" res[key] ")"
        }
        print line " |"
      }
    }' "$@"
}

if [[ ${1:-} == --summary ]]; then
  shift
  [[ $# -ge 1 ]] || { echo "cost_against_n.sh: --summary needs the output of an earlier run (a file)" >&2; exit 2; }
  for log in "$@"; do
    [[ -f $log ]] || { echo "cost_against_n.sh: --summary needs the output of an earlier run (a file), not '$log'" >&2; exit 2; }
  done
  summarize "$@"
  exit 0
fi

pour=0 steps=1000 laws=(0.5 0) warmup=()
while [[ ${1:-} == --pour || ${1:-} == --steps || ${1:-} == --warmup || ${1:-} == --mu ]]; do
  case $1 in
    --pour) pour=1; shift ;;
    --steps)
      [[ ${2:-} =~ ^[1-9][0-9]*$ ]] || { echo "cost_against_n.sh: --steps needs a positive whole number of steps, not '${2:-}'" >&2; exit 2; }
      steps=$2; shift 2 ;;
    --warmup)
      [[ ${2:-} =~ ^[1-9][0-9]*$ ]] || { echo "cost_against_n.sh: --warmup needs a positive whole number of steps, not '${2:-}'" >&2; exit 2; }
      warmup=(--dense-warmup "$2"); shift 2 ;;
    --mu)
      [[ ${2:-} == 0.5 || ${2:-} == 0 ]] || { echo "cost_against_n.sh: --mu is 0.5 or 0 (the two laws of the table), not '${2:-}'" >&2; exit 2; }
      laws=("$2"); shift 2 ;;
  esac
done
if [[ $# -lt 1 || ${1:-} == -h || ${1:-} == --help ]]; then
  sed -n '2,31p' "$0" | sed 's/^# \{0,1\}//'
  exit $(( $# < 1 ? 2 : 0 ))
fi
work=$1; shift
all_rows=(2000 2000-flat 2000-long tiled18000 poured20000 tiled98000 poured98000 tiled512000 poured500000)
rows=("$@")
[[ ${#rows[@]} -eq 0 ]] && rows=("${all_rows[@]}")
for row in "${rows[@]}"; do
  [[ " ${all_rows[*]} " == *" $row "* ]] || { echo "cost_against_n.sh: no row '$row' (see --help)" >&2; exit 2; }
done
root=$(cd "$(dirname "$0")/.." && pwd)
bench=${GRANSTUDY_BENCH:-$root/build/granstudy-bench}
[[ -x $bench ]] || { echo "cost_against_n.sh: $bench not built (scripts/setup.sh --with-lammps)" >&2; exit 1; }
mkdir -p "$work"

# make DIR ARGS...: a pile by the bench's own settle, unless DIR/dense.data exists.
make_pile() {
  local dir=$1; shift
  [[ -f $work/$dir/dense.data ]] && return 0
  echo "--- making $work/$dir ($(date +%T)): granstudy-bench --no-lammps $*"
  "$bench" --no-lammps "$@" --dense-steps 300 --dense-repeat 1 --workdir "$work/$dir" > "$work/$dir.log" 2>&1
}

for mu in "${laws[@]}"; do
  make_pile "pile-mu$mu" --set mu=$mu
  if (( pour )); then
    make_pile "poured20000-mu$mu" --set mu=$mu --set N=20000 --set Lx=20 --set Ly=20
    # (Frictionless, the 98,000 stops at KE 1e-4; with friction at the scene's 1e-8.)
    stop98=(); [[ $mu == 0 ]] && stop98=(--set ke_stop=1e-4)
    make_pile "poured98000-mu$mu" --set mu=$mu --set N=98000 --set Lx=70 --set Ly=70 "${stop98[@]}"
    # (Frictionless, this pour's KE crept at 1.2e-4 from step ≈ 300,000 on,
    # 2026-12-24: so it stops at 1.5e-4, passed near step 270,000.)
    ke_stop=1e-4; [[ $mu == 0 ]] && ke_stop=1.5e-4
    make_pile "poured500000-mu$mu" --set mu=$mu --set N=500000 --set Lx=158 --set Ly=158 --set phi_i=0.3 \
      --set ke_stop=$ke_stop
  fi
done

out=$(mktemp)
trap 'rm -f "$out"' EXIT
{
lscpu | grep -E "Model name" || true
echo "every row $steps steps unless it says otherwise${warmup:+, after ${warmup[1]} untimed steps of each code (history kept)}"
for mu in "${laws[@]}"; do
  pile=$work/pile-mu$mu/dense.data
  for row in "${rows[@]}"; do
    row_steps=$steps repeat=3
    case $row in
      2000) args=(--dense-from "$pile"); repeat=9 ;;
      2000-flat) args=(--dense-from "$pile" --no-lammps --detection flat); repeat=9 ;;
      2000-long) args=(--dense-from "$pile"); row_steps=20000 ;;
      tiled18000) args=(--dense-from "$pile" --tile 3) ;;
      tiled98000) args=(--dense-from "$pile" --tile 7) ;;
      tiled512000) args=(--dense-from "$pile" --tile 16) ;;
      poured20000) args=(--dense-from "$work/poured20000-mu$mu/dense.data") ;;
      poured98000) args=(--dense-from "$work/poured98000-mu$mu/dense.data") ;;
      poured500000) args=(--dense-from "$work/poured500000-mu$mu/dense.data") ;;
    esac
    echo "=== $row mu=$mu $(date +%T)"
    if [[ ! -f ${args[1]} ]]; then
      echo "  (no pile ${args[1]}: made with --pour)"
      continue
    fi
    "$bench" --set mu=$mu "${args[@]}" "${warmup[@]}" --dense-steps "$row_steps" --dense-repeat "$repeat" --workdir "$work/run" 2>&1 |
      grep -E "steps=|ratio|kept|memory|candidates chosen|contact detection|total" || true
  done
done
echo "done $(date +%T)"
} | tee "$out"
echo
summarize "$out"
