#include "engine/output.hpp"

#include "engine/periodic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace granstudy {

void write_dump(std::ostream& out, const GrainState& s, std::int64_t step) {
  double zmin = 0.0, zmax = 1.0;
  for (const auto& q : s.x) {
    zmin = std::min(zmin, q.z - 0.5);
    zmax = std::max(zmax, q.z + 0.5);
  }
  char buf[512];
  out << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << s.size() << "\n";
  out << "ITEM: BOX BOUNDS pp pp fm\n";
  std::snprintf(buf, sizeof buf, "0 %.17g\n0 %.17g\n%.17g %.17g\n", s.Lx, s.Ly, zmin, zmax);
  out << buf << "ITEM: ATOMS id type x y z radius vx vy vz\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double x = wrap_periodic(s.x[i].x, s.Lx);
    const double y = wrap_periodic(s.x[i].y, s.Ly);
    std::snprintf(buf, sizeof buf, "%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", s.tag[i] + 1,
                  s.is_bed(i) ? 2 : 1, x, y, s.x[i].z, s.radius[i], s.v[i].x, s.v[i].y, s.v[i].z);
    out << buf;
  }
}

void write_dump_file(const std::string& path, const GrainState& s, std::int64_t step) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  write_dump(out, s, step);
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace granstudy
