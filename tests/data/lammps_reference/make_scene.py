#!/usr/bin/env python3
"""The reference scene of tests/test_lammps_reference.cpp, written as a LAMMPS
data file (atom_style sphere, type 2 = fixed bed): 32 grains of diameter 1 in
two layers over a bed of 16 fixed spheres, in a periodic box 3.996 d square, so
that neighbours overlap by ~1e-3 d in x and y (across the periodic boundaries
too), each upper grain sits on four lower ones and each lower one on a bed
sphere, all by ~5e-4 d. Positions are jittered
so that contact normals are off the axes; velocities and spins are random, a
few small, so that some contacts slide and some stick within 100 steps.
Deterministic: python3 make_scene.py > scene.data"""
import math
import random

rng = random.Random(20261217)
L = 3.996
n_side = 4
a = L / n_side  # 0.999: 1e-3 d overlap between neighbours in x and y
bed, grains = [], []
for ix in range(n_side):
    for iy in range(n_side):
        bed.append((ix * a, iy * a, 0.0))
for layer, z0 in enumerate((0.9995, 0.9995 + 0.70705)):
    for ix in range(n_side):
        for iy in range(n_side):
            # the upper layer is shifted by half a cell: each grain sits on four
            x = (ix + 0.5 * layer) * a + rng.uniform(-2e-4, 2e-4)
            y = (iy + 0.5 * layer) * a + rng.uniform(-2e-4, 2e-4)
            z = z0 + rng.uniform(-1e-4, 1e-4)
            grains.append((x % L, y % L, z))
out = []
out.append("granstudy LAMMPS reference scene (tests/data/lammps_reference/make_scene.py)\n")
out.append(f"{len(grains) + len(bed)} atoms\n2 atom types\n")
out.append(f"0 {L!r} xlo xhi\n0 {L!r} ylo yhi\n-1 4 zlo zhi\n")
out.append("Atoms # sphere\n")
rho = 6.0 / math.pi  # m = 1 for d = 1
lines, vel = [], []
for i, (x, y, z) in enumerate(grains + bed, start=1):
    t = 1 if i <= len(grains) else 2
    lines.append(f"{i} {t} 1 {rho!r} {x!r} {y!r} {z!r}")
    if t == 1:
        slow = i % 5 == 0  # these barely move: their contacts stick
        s = 1e-3 if slow else 0.3
        v = [rng.uniform(-s, s) for _ in range(3)]
        w = [rng.uniform(-10 * s, 10 * s) for _ in range(3)]
    else:
        v = w = [0.0, 0.0, 0.0]
    vel.append(f"{i} {v[0]!r} {v[1]!r} {v[2]!r} {w[0]!r} {w[1]!r} {w[2]!r}")
out.append("\n".join(lines) + "\n")
out.append("Velocities\n")
out.append("\n".join(vel))
print("\n".join(out))
