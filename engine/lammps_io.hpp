// LAMMPS files, read and written: data files (atom_style sphere) and text
// dumps, so that granstudy and LAMMPS (or LIGGGHTS, or OVITO) share starts and
// packings. Every number is written with %.17g: contact overlaps are
// 1e-9 .. 1e-4 d and six significant digits would erase them.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "engine/state.hpp"

namespace granstudy {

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
// Its text, for a caller that writes the file its own way (atomically: cli/).
std::string lammps_data_text(const GrainState& s);

// The last snapshot of a LAMMPS text dump (ITEM: TIMESTEP / NUMBER OF ATOMS /
// BOX BOUNDS / ATOMS), e.g. from LAMMPS or LIGGGHTS: columns in any order,
// needing id, type, x y z (or xs ys zs, scaled, or xu yu zu) and radius (or
// diameter); vx vy vz and omegax omegay omegaz when present. Atoms of
// `bed_type` are the fixed bed; masses are those of density 6/pi (m = d^3,
// docs/model.md units). The periodic box is the header's x and y bounds,
// shifted to start at 0. Throws StartFileError naming the line and why.
GrainState read_lammps_dump(const std::string& path, int bed_type = 2);
GrainState read_lammps_dump(std::istream& in, const std::string& path, int bed_type = 2);

// How finely a dump wrote its positions (the last snapshot), per coordinate
// column, from the grains' values (the bed's are left out: a lattice bed has
// short coordinates by nature). A value's digits are those at which it round-
// trips (the shortest text that reads back to the same double), so a %g dump
// re-printed with %.17g still reads as 6 digits. A column's digits are the
// 1 % quantile of its values' plus 2 (a uniform format writes two trailing
// zeros, which %g drops, in ~1 % of its values), at most the most any value
// has: a column written half at %g, half at %.17g reads as %g (or a digit
// more: the 1 % quantile falls in the coarse half). Its resolution
// is a unit of that last digit at the column's largest magnitude, in d (a %g
// dump of a 42 d pile: 6 digits, 1e-4 d).
struct DumpPrecision {
  int column_digits[3] = {0, 0, 0};        // x, y, z
  double column_resolution[3] = {0, 0, 0};  // d
  int significant_digits = 0;               // the fewest of the three
  double resolution = 0.0;                  // the coarsest of the three
};
GrainState read_lammps_dump(std::istream& in, const std::string& path, int bed_type, DumpPrecision* precision);
GrainState read_lammps_dump(const std::string& path, int bed_type, DumpPrecision* precision);

// A final configuration as a LAMMPS text dump that OVITO opens:
// ITEM: ATOMS id type x y z radius vx vy vz   (type 2 = bed); x, y wrapped into the box.
void write_dump(std::ostream& out, const GrainState& s, std::int64_t step);

}  // namespace granstudy
