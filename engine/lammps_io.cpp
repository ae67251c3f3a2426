#include "engine/lammps_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "engine/periodic.hpp"

namespace granstudy {

// ---------------------------------------------------------------- LAMMPS data

namespace {

std::string strip_comment(const std::string& line) {
  auto pos = line.find('#');
  std::string s = pos == std::string::npos ? line : line.substr(0, pos);
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& path, int line, const std::string& why) {
  throw StartFileError(path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + why);
}

// A LAMMPS line is short; a file whose "line" runs on for 64 KiB (/dev/zero,
// a binary file) is not one, and is refused before it fills the memory.
constexpr std::streamsize kMaxLine = 65536;

// std::getline with that cap: false at the end of the file.
bool read_line(std::istream& in, std::string& line, std::vector<char>& buf, const std::string& path, int lineno) {
  buf.resize(static_cast<std::size_t>(kMaxLine) + 1);
  in.getline(buf.data(), kMaxLine + 1);
  const std::streamsize got = in.gcount();
  if (in.bad()) fail(path, lineno, "read error");
  if (in.fail() && !in.eof()) {
    if (got >= kMaxLine) fail(path, lineno, "line longer than 65536 characters: not a LAMMPS text file");
    return false;
  }
  if (got == 0 && in.eof()) return false;
  line.assign(buf.data());
  return true;
}

// Heights a cell grid can cover: a pile is at most 1e6 d tall.
constexpr double kMaxHeightSpan = 1e6;

void check_height_span(const GrainState& s, const std::string& path) {
  if (s.x.empty()) return;
  double lo = s.x[0].z, hi = lo;
  for (const Vec3& q : s.x) {
    lo = std::min(lo, q.z);
    hi = std::max(hi, q.z);
  }
  if (!(hi - lo <= kMaxHeightSpan)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "the grains span %g d in z (from z = %g to %g): a pile spans at most 1e6 d",
                  hi - lo, lo, hi);
    fail(path, 0, buf);
  }
}

}  // namespace

GrainState read_lammps_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open start file");
  return read_lammps_data(in, path);
}

GrainState read_lammps_data(std::istream& in, const std::string& path) {
  std::string line;
  int lineno = 0;
  long long natoms = -1;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
  bool have_x = false, have_y = false;
  {
    std::vector<char> title;
    read_line(in, line, title, path, 1);  // the first line is a title
  }
  ++lineno;
  struct Row { long long id; int type; double d, rho; Vec3 x; Vec3 v{}; Vec3 w{}; bool has_v = false; };
  std::vector<Row> rows;
  std::vector<long long> index_of_id;
  std::string section;
  std::vector<char> buf;
  while (read_line(in, line, buf, path, lineno + 1)) {
    ++lineno;
    const std::string s = strip_comment(line);
    if (s.empty()) continue;
    std::istringstream ls(s);
    if (section.empty() || std::isalpha(static_cast<unsigned char>(s[0]))) {
      if (s.rfind("Atoms", 0) == 0) { section = "Atoms"; continue; }
      if (s.rfind("Velocities", 0) == 0) { section = "Velocities"; continue; }
      if (std::isalpha(static_cast<unsigned char>(s[0]))) {
        fail(path, lineno, "unsupported section '" + s + "' (expected Atoms or Velocities)");
      }
      // Header keywords.
      if (s.find("atom types") != std::string::npos) continue;
      if (s.find(" atoms") != std::string::npos) {
        if (!(ls >> natoms) || natoms < 1 || natoms > 100'000'000) fail(path, lineno, "bad atom count (1 to 1e8)");
        continue;
      }
      double a, b;
      std::string k1, k2;
      if (ls >> a >> b >> k1 >> k2) {
        if (k1 == "xlo") { xlo = a; xhi = b; have_x = true; continue; }
        if (k1 == "ylo") { ylo = a; yhi = b; have_y = true; continue; }
        if (k1 == "zlo") continue;  // z is open: the data file's z bounds do not matter
      }
      if (s.find("xy xz yz") != std::string::npos) fail(path, lineno, "triclinic boxes are not supported");
      fail(path, lineno, "unrecognised header line '" + s + "'");
    }
    if (section == "Atoms") {
      Row r{};
      if (!(ls >> r.id >> r.type >> r.d >> r.rho >> r.x.x >> r.x.y >> r.x.z))
        fail(path, lineno, "expected 'id type diameter density x y z' (atom_style sphere)");
      if (r.d <= 0 || r.rho <= 0) fail(path, lineno, "diameter and density must be > 0");
      if (r.id < 1 || r.id > natoms) fail(path, lineno, "atom id out of range 1.." + std::to_string(natoms));
      rows.push_back(r);
    } else {
      long long id;
      Vec3 vv, ww;
      if (!(ls >> id >> vv.x >> vv.y >> vv.z >> ww.x >> ww.y >> ww.z))
        fail(path, lineno, "expected 'id vx vy vz wx wy wz' in Velocities");
      // Row of each id, sorted (built once the Atoms rows are in; its size is theirs).
      if (index_of_id.size() != rows.size()) {
        index_of_id.resize(rows.size());
        for (std::size_t k = 0; k < rows.size(); ++k) index_of_id[k] = static_cast<long long>(k);
        std::sort(index_of_id.begin(), index_of_id.end(), [&](long long a, long long b) {
          return rows[static_cast<std::size_t>(a)].id < rows[static_cast<std::size_t>(b)].id;
        });
      }
      const auto at = std::lower_bound(index_of_id.begin(), index_of_id.end(), id, [&](long long k, long long want) {
        return rows[static_cast<std::size_t>(k)].id < want;
      });
      if (at == index_of_id.end() || rows[static_cast<std::size_t>(*at)].id != id)
        fail(path, lineno, "velocity for unknown atom id " + std::to_string(id));
      Row& r = rows[static_cast<std::size_t>(*at)];
      r.v = vv;
      r.w = ww;
      r.has_v = true;
    }
  }
  if (natoms < 0) fail(path, 0, "no 'atoms' line in the header");
  if (!have_x || !have_y) fail(path, 0, "missing xlo xhi or ylo yhi in the header");
  if (static_cast<long long>(rows.size()) != natoms)
    fail(path, 0, "header says " + std::to_string(natoms) + " atoms, Atoms section has " + std::to_string(rows.size()));
  GrainState s;
  s.Lx = xhi - xlo;
  s.Ly = yhi - ylo;
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    const bool abed = a.type == 2, bbed = b.type == 2;
    if (abed != bbed) return !abed;
    return a.id < b.id;
  });
  s.resize(rows.size());
  double dmax = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    if (r.type != 2) s.n_mobile = i + 1;
    s.x[i] = {r.x.x - xlo, r.x.y - ylo, r.x.z};
    s.x[i].x = wrap_periodic(s.x[i].x, s.Lx);
    s.x[i].y = wrap_periodic(s.x[i].y, s.Ly);
    s.v[i] = r.type == 2 ? Vec3{} : r.v;
    s.omega[i] = r.type == 2 ? Vec3{} : r.w;
    s.radius[i] = 0.5 * r.d;
    s.mass[i] = r.rho * std::numbers::pi / 6.0 * r.d * r.d * r.d;
    s.tag[i] = static_cast<std::int32_t>(i);
    dmax = std::max(dmax, r.d);
  }
  if (s.n_mobile == 0) fail(path, 0, "no mobile grains (every atom is type 2, the bed)");
  if (s.Lx < 3.0 * dmax || s.Ly < 3.0 * dmax) fail(path, 0, "box too small: need Lx, Ly >= 3 diameters");
  check_height_span(s, path);
  return s;
}

std::string lammps_data_text(const GrainState& s) {
  std::string out;
  char buf[512];
  const auto put = [&](const char* f, auto... v) {
    std::snprintf(buf, sizeof buf, f, v...);
    out += buf;
  };
  double zmin = 0.0, zmax = 1.0;
  for (const auto& q : s.x) { zmin = std::min(zmin, q.z); zmax = std::max(zmax, q.z); }
  out += "granstudy start configuration (atom_style sphere; type 2 = fixed bed)\n\n";
  put("%zu atoms\n2 atom types\n\n", s.size());
  put("0 %.17g xlo xhi\n0 %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", s.Lx, s.Ly, zmin - 1.0, zmax + 1.0);
  out += "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double d = 2.0 * s.radius[i];
    const double rho = s.mass[i] / (std::numbers::pi / 6.0 * d * d * d);
    const double x = wrap_periodic(s.x[i].x, s.Lx);
    const double y = wrap_periodic(s.x[i].y, s.Ly);
    put("%d %d %.17g %.17g %.17g %.17g %.17g\n", s.tag[i] + 1, s.is_bed(i) ? 2 : 1, d, rho, x, y, s.x[i].z);
  }
  out += "\nVelocities\n\n";
  for (std::size_t i = 0; i < s.size(); ++i)
    put("%d %.17g %.17g %.17g %.17g %.17g %.17g\n", s.tag[i] + 1, s.v[i].x, s.v[i].y, s.v[i].z, s.omega[i].x,
        s.omega[i].y, s.omega[i].z);
  return out;
}

void write_lammps_data(const std::string& path, const GrainState& s) {
  const std::string text = lammps_data_text(s);
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) throw StartFileError(path + ": cannot write");
  const bool written = std::fwrite(text.data(), 1, text.size(), out) == text.size();
  if (std::fclose(out) != 0 || !written) throw StartFileError(path + ": write failed");
}

GrainState read_lammps_dump(const std::string& path, int bed_type) { return read_lammps_dump(path, bed_type, nullptr); }

GrainState read_lammps_dump(const std::string& path, int bed_type, DumpPrecision* precision) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open dump file");
  return read_lammps_dump(in, path, bed_type, precision);
}

GrainState read_lammps_dump(std::istream& in, const std::string& path, int bed_type) {
  return read_lammps_dump(in, path, bed_type, nullptr);
}

namespace {
// The significant digits of the shortest text that reads back to x
// ("0.50702100000000005" is 0.507021: 6; 0.5: 1).
int round_trip_digits(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  int n = 0, trailing_zeros = 0;
  bool leading = true;
  for (const char* c = buf; c != r.ptr; ++c) {
    if (*c == 'e' || *c == 'E') break;
    if (*c < '0' || *c > '9') continue;
    if (leading && *c == '0') continue;
    leading = false;
    ++n;
    trailing_zeros = *c == '0' ? trailing_zeros + 1 : 0;
  }
  return n - trailing_zeros;  // "1e+20"'s zeros of the exponent are not read; 100 is 1 digit
}

// A column's digits from its values' (DumpPrecision): the 1 % quantile plus
// 2, at most the most any value has.
int column_digits(std::vector<int>& digits) {
  if (digits.empty()) return 0;
  std::sort(digits.begin(), digits.end());
  const int most = digits.back();
  const int quantile = digits[digits.size() / 100];
  return std::min(most, quantile + 2);
}
}  // namespace

GrainState read_lammps_dump(std::istream& in, const std::string& path, int bed_type, DumpPrecision* precision) {
  struct Atom { long long id; int type; Vec3 x, v, w; double r; };
  std::vector<Atom> atoms;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any = false;
  std::string line;
  int lineno = 0;
  std::vector<char> buf;
  const auto next = [&](const char* what) {
    if (!read_line(in, line, buf, path, lineno + 1)) fail(path, lineno, std::string("truncated: expected ") + what);
    ++lineno;
  };
  while (read_line(in, line, buf, path, lineno + 1)) {
    ++lineno;
    if (line.empty()) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) fail(path, lineno, "expected 'ITEM: TIMESTEP' (a LAMMPS text dump)");
    next("the timestep");
    next("ITEM: NUMBER OF ATOMS");
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) != 0) fail(path, lineno, "expected 'ITEM: NUMBER OF ATOMS'");
    next("the number of atoms");
    long long n = -1;
    {
      std::istringstream ls(line);
      if (!(ls >> n) || n < 1 || n > 100'000'000) fail(path, lineno, "bad number of atoms (1 to 1e8)");
    }
    next("ITEM: BOX BOUNDS");
    if (line.rfind("ITEM: BOX BOUNDS", 0) != 0) fail(path, lineno, "expected 'ITEM: BOX BOUNDS'");
    if (line.find("xy") != std::string::npos) fail(path, lineno, "triclinic boxes are not supported");
    for (int d = 0; d < 3; ++d) {
      next("the box bounds");
      std::istringstream ls(line);
      if (!(ls >> lo[d] >> hi[d]) || !(hi[d] > lo[d]) || !std::isfinite(hi[d] - lo[d]))
        fail(path, lineno, "bad box bounds (lo < hi, two numbers)");
    }
    next("ITEM: ATOMS");
    if (line.rfind("ITEM: ATOMS", 0) != 0) fail(path, lineno, "expected 'ITEM: ATOMS ...'");
    std::vector<std::string> cols;
    {
      std::istringstream ls(line.substr(11));
      for (std::string c; ls >> c;) cols.push_back(c);
    }
    const auto col = [&](std::initializer_list<const char*> names) {
      for (const char* nm : names)
        for (std::size_t k = 0; k < cols.size(); ++k)
          if (cols[k] == nm) return static_cast<int>(k);
      return -1;
    };
    const int cid = col({"id"}), ctype = col({"type"});
    int cx = col({"x", "xu"}), cy = col({"y", "yu"}), cz = col({"z", "zu"});
    const bool scaled = cx < 0 && col({"xs"}) >= 0;
    if (scaled) {
      cx = col({"xs"});
      cy = col({"ys"});
      cz = col({"zs"});
    }
    const int cr = col({"radius"}), cd = col({"diameter"});
    const int cvx = col({"vx"}), cvy = col({"vy"}), cvz = col({"vz"});
    const int cwx = col({"omegax"}), cwy = col({"omegay"}), cwz = col({"omegaz"});
    if (cid < 0 || ctype < 0 || cx < 0 || cy < 0 || cz < 0 || (cr < 0 && cd < 0))
      fail(path, lineno, "the ATOMS columns need id, type, x y z (or xs ys zs) and radius (or diameter)");
    // Memory grows with the atoms read, not with the count the header claims.
    atoms.clear();
    atoms.reserve(static_cast<std::size_t>(std::min<long long>(n, 1'000'000)));
    std::vector<std::string> f(cols.size());
    // Position precision of this snapshot: each grain value's digits, the largest magnitudes.
    std::vector<int> digits[3];
    double biggest[3] = {0, 0, 0};
    for (long long k = 0; k < n; ++k) {
      next("an atom line (fewer atoms than the header says)");
      std::istringstream ls(line);
      for (auto& v : f)
        if (!(ls >> v)) fail(path, lineno, "expected " + std::to_string(cols.size()) + " columns");
      const auto num = [&](int c) {
        if (c < 0) return 0.0;
        char* end = nullptr;
        const double x = std::strtod(f[static_cast<std::size_t>(c)].c_str(), &end);
        if (*end != '\0' || !std::isfinite(x)) fail(path, lineno, "not a finite number: " + f[static_cast<std::size_t>(c)]);
        return x;
      };
      Atom a{};
      const double id = num(cid), type = num(ctype);
      if (id != std::floor(id) || id < 1 || id > static_cast<double>(n)) fail(path, lineno, "atom id out of range 1..N");
      if (type != std::floor(type) || type < 1 || type > 1000) fail(path, lineno, "bad atom type");
      a.id = static_cast<long long>(id);
      a.type = static_cast<int>(type);
      a.x = {num(cx), num(cy), num(cz)};
      if (precision && a.type != bed_type) {
        const double xyz[3] = {a.x.x, a.x.y, a.x.z};
        for (int d = 0; d < 3; ++d) {
          if (xyz[d] != 0.0) digits[d].push_back(round_trip_digits(xyz[d]));
          biggest[d] = std::max(biggest[d], std::fabs(xyz[d]));
        }
      }
      if (scaled) {
        a.x.x = lo[0] + a.x.x * (hi[0] - lo[0]);
        a.x.y = lo[1] + a.x.y * (hi[1] - lo[1]);
        a.x.z = lo[2] + a.x.z * (hi[2] - lo[2]);
      }
      a.r = cr >= 0 ? num(cr) : 0.5 * num(cd);
      if (!(a.r > 0)) fail(path, lineno, "radius must be > 0");
      a.v = {num(cvx), num(cvy), num(cvz)};
      a.w = {num(cwx), num(cwy), num(cwz)};
      atoms.push_back(a);
    }
    std::vector<long long> ids;
    ids.reserve(atoms.size());
    for (const auto& a : atoms) ids.push_back(a.id);
    std::sort(ids.begin(), ids.end());
    if (const auto dup = std::adjacent_find(ids.begin(), ids.end()); dup != ids.end())
      fail(path, lineno, "atom id " + std::to_string(*dup) + " twice in one snapshot");
    if (precision) {
      // A value v written with P significant digits is known to 10^(floor(log10 |v|) + 1 - P).
      *precision = DumpPrecision{};
      for (int d = 0; d < 3; ++d) {
        const int p = column_digits(digits[d]);
        precision->column_digits[d] = p;
        if (biggest[d] > 0.0 && p > 0) {
          const double q = std::pow(10.0, std::floor(std::log10(biggest[d])) + 1.0 - p);
          precision->column_resolution[d] = scaled ? q * (hi[d] - lo[d]) : q;
        }
        precision->resolution = std::max(precision->resolution, precision->column_resolution[d]);
        if (p > 0 && (precision->significant_digits == 0 || p < precision->significant_digits))
          precision->significant_digits = p;
      }
    }
    any = true;  // and on to the next snapshot, if any: the last one counts
  }
  if (!any) fail(path, 0, "empty dump file");
  GrainState s;
  s.Lx = hi[0] - lo[0];
  s.Ly = hi[1] - lo[1];
  std::stable_sort(atoms.begin(), atoms.end(), [&](const Atom& a, const Atom& b) {
    const bool abed = a.type == bed_type, bbed = b.type == bed_type;
    if (abed != bbed) return !abed;
    return a.id < b.id;
  });
  s.resize(atoms.size());
  double rmax = 0.0;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    const Atom& a = atoms[i];
    if (a.type != bed_type) s.n_mobile = i + 1;
    s.x[i] = {a.x.x - lo[0], a.x.y - lo[1], a.x.z};
    s.x[i].x = wrap_periodic(s.x[i].x, s.Lx);
    s.x[i].y = wrap_periodic(s.x[i].y, s.Ly);
    s.v[i] = a.type == bed_type ? Vec3{} : a.v;
    s.omega[i] = a.type == bed_type ? Vec3{} : a.w;
    s.radius[i] = a.r;
    s.mass[i] = unit_density_mass(a.r);
    s.tag[i] = static_cast<std::int32_t>(i);
    rmax = std::max(rmax, a.r);
  }
  if (s.n_mobile == 0) fail(path, 0, "no mobile grains (every atom is of the bed type " + std::to_string(bed_type) + ")");
  if (s.Lx < 6.0 * rmax || s.Ly < 6.0 * rmax) fail(path, 0, "box too small: need Lx, Ly >= 3 diameters");
  check_height_span(s, path);
  return s;
}

// ---------------------------------------------------------------- LAMMPS dump (written)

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

}  // namespace granstudy
