// The start of a run (docs/model.md "Scene"): rough bed, grains poured at phi_i,
// optional initial velocities; or the whole start read from a LAMMPS data file.
#pragma once

#include <stdexcept>
#include <istream>
#include <string>

#include "engine/params.hpp"
#include "engine/state.hpp"

namespace granstudy {

// Bed spheres (diameter d = 1) centred in z = 0 by 2D random sequential
// addition, then sweeps over fine grids that add a sphere wherever one still
// fits and wherever a point is farther than 0.9 d from every bed centre, so
// that no grain can be pushed through.
void place_bed(GrainState& s, std::uint64_t seed);

// N grains uniform in the slab above the bed, no overlaps, O(N) with a cell grid.
void place_grains(GrainState& s, const SimParams& p);

// Random velocities with mean kinetic energy per grain exactly init_ke, zero momentum.
void set_initial_velocities(GrainState& s, double init_ke, std::uint64_t seed);

// The generated scene of docs/model.md for these parameters.
GrainState build_scene(const SimParams& p);

// A problem with a start file: which file, which line, and why.
struct StartFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// LAMMPS data file, atom_style sphere: "id type diameter density x y z".
// Type 2 is the fixed bed. The box comes from the header; x, y are shifted so
// that the box starts at 0. An optional Velocities section is honoured.
GrainState read_lammps_data(const std::string& path);
// The same from a stream; `path` names it in errors.
GrainState read_lammps_data(std::istream& in, const std::string& path);
void write_lammps_data(const std::string& path, const GrainState& s);

// The last snapshot of a LAMMPS text dump (ITEM: TIMESTEP / NUMBER OF ATOMS /
// BOX BOUNDS / ATOMS), e.g. from LAMMPS or LIGGGHTS: columns in any order,
// needing id, type, x y z (or xs ys zs, scaled, or xu yu zu) and radius (or
// diameter); vx vy vz and omegax omegay omegaz when present. Atoms of
// `bed_type` are the fixed bed; masses are those of density 6/pi (m = d^3,
// docs/model.md units). The periodic box is the header's x and y bounds,
// shifted to start at 0. Throws StartFileError naming the line and why.
GrainState read_lammps_dump(const std::string& path, int bed_type = 2);
GrainState read_lammps_dump(std::istream& in, const std::string& path, int bed_type = 2);

// How finely a dump wrote its positions (the last snapshot): the most
// significant digits of any position, and the resulting resolution, in d, of
// the coarsest coordinate (a %g dump of a 42 d pile: 6 digits, 1e-4 d).
struct DumpPrecision {
  int significant_digits = 0;
  double resolution = 0.0;
};
GrainState read_lammps_dump(std::istream& in, const std::string& path, int bed_type, DumpPrecision* precision);
GrainState read_lammps_dump(const std::string& path, int bed_type, DumpPrecision* precision);

}  // namespace granstudy
