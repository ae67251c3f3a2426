#!/usr/bin/env bash
# Sweep throughput of `granstudy run` with --jobs 1 against --jobs N (default
# 2: the dev machine's cores) on one study, each into a fresh database; checks
# that both databases hold the same science (results, bit for bit).
#   bench/sweep_scaling.sh [STUDY.json] [N]     (default bench/sweep_study.json 2)
set -euo pipefail
cd "$(dirname "$0")/.."
study=${1:-bench/sweep_study.json}
jobs=${2:-2}
gs=build/granstudy
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores; study $study"
run() {  # run JOBS DB -> prints wall seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$gs" run "$study" --db "$2" --jobs "$1" --quiet >/dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }'
}
t1=$(run 1 "$work/one.db")
tn=$(run "$jobs" "$work/many.db")
n=$("$gs" query --db "$work/one.db" "SELECT count(*) FROM results" --format csv | tail -1)
q="SELECT job_id, coordination_number, phi_final, steps FROM results ORDER BY job_id"
if ! diff <("$gs" query --db "$work/one.db" "$q" --format csv) <("$gs" query --db "$work/many.db" "$q" --format csv) >/dev/null; then
  echo "sweep_scaling: --jobs 1 and --jobs $jobs gave different results" >&2
  exit 1
fi
# Mean wall time of one job in each mode: if it grows with --jobs, the engines
# slow each other down (shared cores or caches), not the runner.
w1=$("$gs" query --db "$work/one.db" "SELECT avg(wall_s) FROM runs WHERE status = 'converged'" --format csv | tail -1)
wn=$("$gs" query --db "$work/many.db" "SELECT avg(wall_s) FROM runs WHERE status = 'converged'" --format csv | tail -1)
awk -v a="$w1" -v b="$wn" -v j="$jobs" \
  'BEGIN { printf "mean wall time of one job: %.2f s alone, %.2f s with --jobs %s (x%.2f)\n", a, b, j, b / a }'
awk -v n="$n" -v a="$t1" -v j="$jobs" -v b="$tn" \
  'BEGIN { printf "%s jobs: --jobs 1 %.1f s, --jobs %s %.1f s: throughput x%.2f (same results)\n", n, a, j, b, a / b }'
