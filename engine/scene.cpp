#include "engine/scene.hpp"

#include "engine/cell_grid.hpp"
#include "engine/periodic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "engine/rng.hpp"

namespace granstudy {

namespace {

constexpr double kDiameter = 1.0;
constexpr double kRadius = 0.5;
// m = 1 for d = 1 (docs/model.md "Units"): density 6/pi.
constexpr double kGrainMass = 1.0;


// Disc centres on the bed plane in a one-layer cell grid (cell_grid.hpp) of
// cells at least one diameter wide.
struct DiscGrid {
  double Lx, Ly;
  CellGrid grid;
  std::vector<std::vector<int>> cells;
  DiscGrid(double lx, double ly)
      : Lx(lx), Ly(ly), grid(CellGrid::covering(lx, ly, 0.0, 0.0, kDiameter, 1.0)), cells(grid.cells()) {}
  bool fits(double x, double y, const std::vector<Vec3>& c, double dmin = kDiameter) const {
    bool ok = true;
    grid.for_each_cell_around(grid.index({x, y, 0.0}), [&](std::size_t cell) {
      for (int k : cells[cell]) {
        const double dx = min_image(x - c[static_cast<std::size_t>(k)].x, Lx).d;
        const double dy = min_image(y - c[static_cast<std::size_t>(k)].y, Ly).d;
        if (dx * dx + dy * dy < dmin * dmin) ok = false;
      }
    });
    return ok;
  }
  void add(double x, double y, std::vector<Vec3>& c) {
    cells[static_cast<std::size_t>(grid.index({x, y, 0.0}))].push_back(static_cast<int>(c.size()));
    c.push_back({x, y, 0.0});
  }
};

}  // namespace

void place_bed(GrainState& s, std::uint64_t seed) {
  Rng rng(seed * 3 + 1);
  DiscGrid grid(s.Lx, s.Ly);
  std::vector<Vec3> centres;
  // Random sequential addition: attempts in proportion to the area.
  const auto attempts = static_cast<std::int64_t>(200.0 * s.Lx * s.Ly) + 100;
  for (std::int64_t a = 0; a < attempts; ++a) {
    const double x = rng.uniform(0.0, s.Lx), y = rng.uniform(0.0, s.Ly);
    if (grid.fits(x, y, centres)) grid.add(x, y, centres);
  }
  // Saturate: wherever a disc still fits on a grid of spacing h, add one.
  const auto sweep = [&](double h, double dmin) {
    const int gx = static_cast<int>(std::ceil(s.Lx / h)), gy = static_cast<int>(std::ceil(s.Ly / h));
    for (int i = 0; i < gx; ++i)
      for (int j = 0; j < gy; ++j) {
        const double x = (i + 0.5) * s.Lx / gx, y = (j + 0.5) * s.Ly / gy;
        if (grid.fits(x, y, centres, dmin)) grid.add(x, y, centres);
      }
  };
  sweep(0.05, kDiameter);
  // A saturated random packing still has holes whose inscribed circle is only
  // just below d: a grain pressed by the pile above would squeeze through
  // them with a tiny overlap. Cover the plane instead: every point ends up
  // within kCover (+ h/sqrt 2) of a bed centre, so passing the bed needs an
  // overlap of ~0.09 d, a force of ~2e4 mg at k_n = 2e5. The few spheres this
  // adds may overlap their neighbours by up to 0.1 d, which is harmless:
  // bed-bed pairs are never computed.
  constexpr double kCover = 0.9;
  sweep(0.02, kCover);
  const std::size_t first = s.size();
  s.resize(first + centres.size());
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const std::size_t i = first + k;
    s.x[i] = centres[k];
    s.radius[i] = kRadius;
    s.mass[i] = kGrainMass;
    s.tag[i] = static_cast<std::int32_t>(i);
  }
}

void place_grains(GrainState& s, const SimParams& p) {
  const auto n = static_cast<std::size_t>(p.N);
  // Slab of height H = N (pi/6) / (phi_i Lx Ly) above the bed top (z = 0.5);
  // centres lie inside it, at least a radius from its faces.
  const double H = static_cast<double>(p.N) * (std::numbers::pi / 6.0) / (p.phi_i * p.Lx * p.Ly);
  const double z0 = p.bed ? 0.5 : 0.0;
  const double zlo = z0 + kRadius, zhi = std::max(zlo, z0 + H - kRadius);
  const CellGrid grid = CellGrid::covering(p.Lx, p.Ly, zlo, zhi, kDiameter, 1e9);
  std::vector<std::vector<int>> cells(grid.cells());
  std::vector<Vec3> placed;
  placed.reserve(n);
  Rng rng(p.seed * 3 + 2);
  const std::int64_t max_attempts = 1000 * p.N + 1'000'000;
  std::int64_t attempts = 0;
  while (placed.size() < n) {
    if (++attempts > max_attempts)
      throw ParamError("phi_i", std::to_string(p.phi_i),
                       "could place only " + std::to_string(placed.size()) + " of " + std::to_string(n) +
                           " grains without overlap (random sequential addition jams near 0.38)");
    const Vec3 q{rng.uniform(0.0, p.Lx), rng.uniform(0.0, p.Ly), rng.uniform(zlo, zhi)};
    const int c = grid.index(q);
    bool ok = true;
    grid.for_each_cell_around(c, [&](std::size_t cell) {
      for (int k : cells[cell]) {
        const Vec3& o = placed[static_cast<std::size_t>(k)];
        const double dx = min_image(q.x - o.x, p.Lx).d, dy = min_image(q.y - o.y, p.Ly).d;
        const double dz = q.z - o.z;
        if (dx * dx + dy * dy + dz * dz < kDiameter * kDiameter) ok = false;
      }
    });
    if (!ok) continue;
    cells[static_cast<std::size_t>(c)].push_back(static_cast<int>(placed.size()));
    placed.push_back(q);
  }
  const std::size_t first = s.size();
  s.resize(first + n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = first + k;
    s.x[i] = placed[k];
    s.radius[i] = kRadius;
    s.mass[i] = kGrainMass;
    s.tag[i] = static_cast<std::int32_t>(i);
  }
}

void set_initial_velocities(GrainState& s, double init_ke, std::uint64_t seed) {
  if (init_ke <= 0.0 || s.n_mobile == 0) return;
  Rng rng(seed * 3 + 3);
  Vec3 momentum{};
  double mass = 0.0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    s.v[i] = {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
    momentum += s.mass[i] * s.v[i];
    mass += s.mass[i];
  }
  const Vec3 vcm = (1.0 / mass) * momentum;
  double ke = 0.0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    if (s.n_mobile > 1) s.v[i] -= vcm;
    ke += 0.5 * s.mass[i] * norm2(s.v[i]);
  }
  const double scale = std::sqrt(init_ke * static_cast<double>(s.n_mobile) / ke);
  for (std::size_t i = 0; i < s.n_mobile; ++i) s.v[i] = scale * s.v[i];
}

GrainState build_scene(const SimParams& p) {
  validate(p);
  GrainState s;
  s.Lx = p.Lx;
  s.Ly = p.Ly;
  // Mobile grains first, then the bed, so that tags follow the index layout.
  GrainState bed;
  bed.Lx = p.Lx;
  bed.Ly = p.Ly;
  if (p.bed) place_bed(bed, p.seed);
  place_grains(s, p);
  s.n_mobile = s.size();
  const std::size_t nb = bed.size();
  s.resize(s.n_mobile + nb);
  for (std::size_t k = 0; k < nb; ++k) {
    const std::size_t i = s.n_mobile + k;
    s.x[i] = bed.x[k];
    s.radius[i] = bed.radius[k];
    s.mass[i] = bed.mass[k];
    s.tag[i] = static_cast<std::int32_t>(i);
  }
  set_initial_velocities(s, p.init_ke, p.seed);
  return s;
}

}  // namespace granstudy
