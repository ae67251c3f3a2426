#!/usr/bin/env bash
# The caged spinner of tests/test_energy.cpp run by LAMMPS: one grain at the
# centre of six fixed spheres (overlap 1e-3 d), spun about an oblique axis and
# knocked sideways, eps = 0.999, gamma_t = 0, mu = 0.5, 400 000 steps. Sliding
# and the dashpots may take energy out; nothing may put any in. Prints, per
# contact law, the largest total energy (kinetic + normal spring + tangential
# spring, sampled every step) in the first and in the last window of 20 000
# steps, and how many windows exceeded the one before, for LAMMPS (gran/hooke/history and
# gran/hertz/history) and for granstudy (the gtest, every step).
#   bench/caged_spinner_lammps.sh [WORKDIR]      (needs lmp: scripts/setup.sh --with-lammps)
# LAMMPS' tangential spring energy is taken from its tangential force: with
# gamma_t = 0, F_t = -k_t s (Hooke) and F_t = -k_t sqrt(delta R_eff) s (its
# Hertz), so the energy is |F_t|^2 / (2 k_t) and |F_t|^2 / (2 k_t sqrt(delta R_eff)).
set -euo pipefail
LMP=${LMP:-lmp}
TESTS=${TESTS:-build/granstudy_tests}
WORK=${1:-$(mktemp -d)}
mkdir -p "$WORK"
command -v "$LMP" > /dev/null || { echo "no LAMMPS ($LMP): scripts/setup.sh --with-lammps" >&2; exit 2; }
[[ -x $TESTS ]] || { echo "no $TESTS: build first (scripts/setup.sh)" >&2; exit 2; }

# Units d = m = g = 1: density 6/pi; the cage as in the test.
cat > "$WORK/cage.data" <<'EOF'
LAMMPS data file: a grain spinning in a cage of six fixed spheres (tests/test_energy.cpp)

7 atoms
2 atom types

0 10 xlo xhi
0 10 ylo yhi
0 10 zlo zhi

Atoms # sphere

1 1 1 1.909859317102744 5 5 5
2 2 1 1.909859317102744 5.999 5 5
3 2 1 1.909859317102744 4.001 5 5
4 2 1 1.909859317102744 5 5.999 5
5 2 1 1.909859317102744 5 4.001 5
6 2 1 1.909859317102744 5 5 5.999
7 2 1 1.909859317102744 5 5 4.001

Velocities

1 0.03 -0.02 0.01 0.3 0.5 0.8
2 0 0 0 0 0 0
3 0 0 0 0 0 0
4 0 0 0 0 0 0
5 0 0 0 0 0 0
6 0 0 0 0 0 0
7 0 0 0 0 0 0
EOF

# k_n = 2e5, k_t = 2/7 k_n; gamma_n from eps = 0.999 by the Hooke formula
# (docs/model.md) for both laws; dt as granstudy's: 0.05 k_n^-1/2 (Hooke),
# 0.05 k_n^-2/5 (Hertz).
read -r GAMMA DT_HOOKE DT_HERTZ < <(python3 -c "
import math
k, e = 2e5, 0.999
print(repr(2 * math.sqrt(2 * k) * -math.log(e) / math.sqrt(math.pi**2 + math.log(e)**2)), repr(0.05 / math.sqrt(k)), repr(0.05 * k**-0.4))")
for law in hooke hertz; do
  dt=$([[ $law == hooke ]] && echo "$DT_HOOKE" || echo "$DT_HERTZ")
  cat > "$WORK/in.$law" <<EOF
units lj
atom_style sphere
boundary f f f
comm_modify vel yes
read_data cage.data
group mobile type 1
group cage type 2
neighbor 0.1 bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
pair_style gran/$law/history 200000 57142.857142857145 $GAMMA 0 0.5 1
pair_coeff * *
timestep $dt
fix 1 mobile nve/sphere
fix 2 cage freeze
compute rke mobile erotate/sphere
compute tke mobile ke
compute pl all pair/local dist p4
dump 1 all local 1 pairs.$law c_pl[1] c_pl[2]
dump_modify 1 format float %.17g
thermo 1
thermo_style custom step c_tke c_rke
thermo_modify format float %.17g norm no
run 400000
EOF
  (cd "$WORK" && OMP_NUM_THREADS=1 "$LMP" -in "in.$law" -log "log.$law" -screen none)
  python3 - "$WORK" "$law" <<'PY'
import math, sys
work, law = sys.argv[1:]
kn, kt, reff = 2e5, 2e5 * 2 / 7, 0.25
kinetic = {}
with open(f"{work}/log.{law}") as f:
    on = False
    for line in f:
        w = line.split()
        if w[:1] == ["Step"]: on = True; continue
        if on and len(w) == 3 and w[0].isdigit(): kinetic[int(w[0])] = float(w[1]) + float(w[2])
        elif on and w[:1] == ["Loop"]: on = False
spring = {}
# The dump read one block at a time (400 000 steps make ~200 MB of text).
with open(f"{work}/pairs.{law}") as f:
    for line in f:
        if line.strip() != "ITEM: TIMESTEP": continue
        step = int(next(f))
        next(f)
        n = int(next(f))
        for _ in range(5): next(f)  # box bounds and the column header
        e = 0.0
        for _ in range(n):
            dist, ft = map(float, next(f).split())
            delta = 1.0 - dist
            if delta <= 0: continue
            if law == "hooke": e += 0.5 * kn * delta**2 + ft * ft / (2 * kt)
            else:
                root = math.sqrt(delta * reff)
                e += 0.4 * kn * math.sqrt(reff) * delta**2.5 + ft * ft / (2 * kt * root)
        spring[step] = e
window = 20000
maxima = {}
for step, ek in kinetic.items():
    if step == 0 or step not in spring: continue
    wi = (step - 1) // window
    maxima[wi] = max(maxima.get(wi, 0.0), ek + spring[step])
m = [maxima[k] for k in sorted(maxima)]
rises = [b / a - 1 for a, b in zip(m, m[1:]) if b > a * (1 + 1e-12)]
print(f"lammps {law}: energy max {m[0]:.10e} in the first window, {m[-1]:.10e} in the last "
      f"({(m[-1] / m[0] - 1) * 100:+.3f} %); {len(rises)} of {len(m) - 1} windows above the one before"
      + (f", by up to {max(rises) * 100:.3f} %" if rises else ""))
PY
done
"$TESTS" --gtest_filter='Energy.CagedSpinner*' | grep "energy max" | sed 's/^/granstudy /'
# (granstudy's test fails if any window's maximum exceeds the one before by more than 1e-12.)
