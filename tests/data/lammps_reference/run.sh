#!/usr/bin/env bash
# Writes the reference table of tests/test_lammps_reference.cpp with LAMMPS
# (lmp on PATH, the GRANULAR package): each case's directory gets grains.dump
# (id fx fy fz tqx tqy tqz of every atom, steps 0 and 100) and contacts.dump
# (per touching pair: the ids, the distance and the tangential force on the
# first, steps 0 and 100). The parameters here are the test's (kCases).
# Run it from this directory after changing make_scene.py, in.reference or a
# case; commit what it writes.
set -euo pipefail
cd "$(dirname "$0")"
python3 make_scene.py > scene.data
# dt as the engine computes it: dt_factor sqrt(1/k_n) (Hooke), dt_factor k_n^(-2/5) (Hertz).
case_run() {  # name law kn gamma_n gamma_t mu steps
  local name=$1 law=$2 kn=$3 gn=$4 gt=$5 mu=$6 steps=$7
  local kt dt
  kt=$(python3 -c "print(repr(2.0 / 7.0 * $kn))")
  if [ "$law" = hooke ]; then dt=$(python3 -c "import math; print(repr(0.05 * math.sqrt(1.0 / $kn)))")
  else dt=$(python3 -c "print(repr(0.05 * $kn ** -0.4))"); fi
  mkdir -p "$name"
  lmp -in in.reference -var law "$law" -var kn "$kn" -var kt "$kt" -var gn "$gn" -var gt "$gt" -var mu "$mu" \
      -var dt "$dt" -var steps "$steps" -var out "$name" -log "$name/log.lammps" -screen none
  sed -i '/^Total wall time/d; /^Loop time/d; /^Performance/d; /CPU use with/d; /^  Time /d' "$name/log.lammps"
  echo "$name: $(grep -c . "$name/contacts.dump") lines of contacts, dt $dt"
}
case_run hooke_damped       hooke 2e5 50 0 0.5 100
case_run hooke_elastic      hooke 2e5 0  0 0.5 100
case_run hooke_frictionless hooke 2e5 50 0 0   100
case_run hertz_frictionless hertz 2e5 0  0 0   100
case_run hertz_elastic      hertz 2e5 0  0 0.5 100
lmp -h | sed -n 2p > lammps_version.txt || true
