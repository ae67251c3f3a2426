// Output of a final configuration: a LAMMPS text dump that OVITO opens.
// Every number is written with %.17g: contact overlaps are 1e-9 .. 1e-4 d and
// six significant digits would erase them.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "engine/state.hpp"

namespace granstudy {

// ITEM: ATOMS id type x y z radius vx vy vz   (type 2 = bed); x, y wrapped into the box.
void write_dump(std::ostream& out, const GrainState& s, std::int64_t step);
void write_dump_file(const std::string& path, const GrainState& s, std::int64_t step);

}  // namespace granstudy
