#!/usr/bin/env bash
# Figure 6's referee: LAMMPS and granstudy settle the same start files, and
# both final packings are measured by `granstudy measure`; the near-contact
# exponent alpha (g(h) ~ h^-alpha, a least-squares line through log g against
# log h over the bins inside each window), z and phi_f of each go to a CSV.
#   bench/fig6_referee.sh WORKDIR OUT.csv [SEEDS...]
# WORKDIR holds granstudy-bench's settle directories: WORKDIR/w_mu0 and
# WORKDIR/w_mu05 (seed 1) and their seed-K/ subdirectories, each with
# start.data and LAMMPS' lammps_settle.data (`granstudy-bench --set mu=... --seeds ...`).
set -euo pipefail
GS=${GS:-build/granstudy}
WORK=$1
OUT=$2
shift 2
SEEDS=${*:-1 2}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "code,mu,kn,seed,window,alpha,alpha_err,z,phi_f" > "$OUT.tmp"
for mu in 0 0.5; do
  tag=$([[ $mu == 0 ]] && echo w_mu0 || echo w_mu05)
  for seed in $SEEDS; do
    dir=$WORK/$tag
    [[ $seed == 1 ]] || dir=$WORK/$tag/seed-$seed
    [[ -f $dir/start.data && -f $dir/lammps_settle.data ]] || { echo "missing $dir/{start,lammps_settle}.data" >&2; exit 2; }
    # granstudy's settle of the same start (the bench's, bit for bit).
    "$GS" simulate --start "$dir/start.data" --set mu=$mu --quiet --dump "$tmp/ours.dump" > /dev/null
    "$GS" measure "$tmp/ours.dump" --set mu=$mu --json "$tmp/granstudy.json" > /dev/null
    "$GS" measure "$dir/lammps_settle.data" --set mu=$mu --json "$tmp/lammps.json" > /dev/null
    for code in granstudy lammps; do
      python3 - "$tmp/$code.json" "$code" "$mu" "$seed" >> "$OUT.tmp" <<'PY'
import json, math, sys
path, code, mu, seed = sys.argv[1:]
m = json.load(open(path))["measurements"]
g = m["distributions"]["g_near_contact"]
for lo_w, hi_w in ((1e-4, 1e-2), (1e-3, 1e-1)):
    pts = [(math.log10(math.sqrt(lo * hi)), math.log10(v))
           for lo, hi, v in zip(g["lo"], g["hi"], g["value"]) if lo >= lo_w * 0.999 and hi <= hi_w * 1.001 and v > 0]
    n = len(pts)
    mx = sum(x for x, _ in pts) / n
    my = sum(y for _, y in pts) / n
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    slope = sum((x - mx) * (y - my) for x, y in pts) / sxx
    resid = sum((y - my - slope * (x - mx)) ** 2 for x, y in pts)
    err = math.sqrt(resid / (n - 2) / sxx) if n > 2 else float("nan")
    print(f"{code},{mu},200000,{seed},{lo_w:g}-{hi_w:g},{-slope:.4f},{err:.4f},"
          f"{m['coordination_number']:.4f},{m['phi_final']:.4f}")
PY
    done
  done
done
mv "$OUT.tmp" "$OUT"
echo "wrote $OUT" >&2
