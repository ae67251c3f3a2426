// The one cell grid (docs/model.md "Scene"): cells at least `width` wide,
// periodic in x and y, open in z, so that every pair closer than `width`
// lies in neighbouring cells. The neighbor list bins into it (neighbor.cpp),
// the scene places the bed and the grains with it (scene.cpp), the
// measurement finds the pairs of g(r) with it (measure.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "engine/periodic.hpp"
#include "engine/vec3.hpp"

namespace granstudy {

// The order of the cells (and so of the grains the neighbor list sorts by
// cell): x always fastest, so that a cell's x neighbours are adjacent.
//   layers: then y, z slowest: the cells of one height together;
//   sheets: then z, y slowest: the cells of one y together.
// A grain's partners one cell up the slowest axis lie one layer (nx * ny
// cells) or one sheet (nx * nz cells) on in memory, and the pair loop meets
// them again that far later: a pile wider than it is tall keeps them in the
// caches only in sheets (docs/performance.md "Sheets"). The neighbor list
// picks the order (neighbor.cpp, make_grid); every other grid is in layers.
enum class CellOrder { layers, sheets };

struct CellGrid {
  int nx = 1, ny = 1, nz = 1;
  double hx = 1, hy = 1, hz = 1, zmin = 0;
  CellOrder order = CellOrder::layers;

  // Cells of at least `width` over the periodic box and the heights
  // [zlo, zhi], at most `max_layers` layers in z (everything above the top
  // layer lands in it, which still neighbours the layer below).
  static CellGrid covering(double Lx, double Ly, double zlo, double zhi, double width, double max_layers) {
    CellGrid g;
    g.nx = std::max(1, static_cast<int>(std::floor(Lx / width)));
    g.ny = std::max(1, static_cast<int>(std::floor(Ly / width)));
    g.hx = Lx / g.nx;
    g.hy = Ly / g.ny;
    g.zmin = zlo;
    g.hz = width;
    g.nz = static_cast<int>(std::min(std::floor((zhi - zlo) / width) + 1.0, max_layers));
    return g;
  }

  std::size_t cells() const { return static_cast<std::size_t>(nx) * ny * nz; }

  // A coordinate in cell units to a cell in [0, n): clamped before the
  // conversion to int, which a far-away grain would overflow and a NaN (a
  // blown-up state, about to fail the job) would make undefined; in range
  // it is the plain conversion.
  static int cell(double v, int n) { return v >= 0.0 ? (v < n - 1 ? static_cast<int>(v) : n - 1) : 0; }
  // The cell of a position whose x and y lie in the box (wrap_periodic them
  // first if they may not: the neighbor list bins right after wrapping).
  int index(const Vec3& q) const {
    const int ix = cell(q.x / hx, nx);
    const int iy = cell(q.y / hy, ny);
    const int iz = cell((q.z - zmin) / hz, nz);
    return at(ix, iy, iz);
  }
  // The cell at (ix, iy, iz), and back.
  int at(int ix, int iy, int iz) const {
    return order == CellOrder::layers ? (iz * ny + iy) * nx + ix : (iy * nz + iz) * nx + ix;
  }
  struct Coords {
    int ix, iy, iz;
  };
  Coords coords(int c) const {
    const int ix = c % nx, rest = c / nx;
    return order == CellOrder::layers ? Coords{ix, rest % ny, rest / ny} : Coords{ix, rest / nz, rest % nz};
  }
  int layer(int c) const { return coords(c).iz; }

  // Calls f(cell) once for each distinct cell of the 3 x 3 x 3 block around
  // cell c (fewer at the bottom and top layers; fewer distinct ones when a
  // direction has fewer than three cells).
  template <class F>
  void for_each_cell_around(int c, F&& f) const {
    const auto [ix, iy, iz] = coords(c);
    int seen[27];
    int nseen = 0;
    for (int oz = -1; oz <= 1; ++oz) {
      const int jz = iz + oz;
      if (jz < 0 || jz >= nz) continue;
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          const int jx = ((ix + ox) % nx + nx) % nx, jy = ((iy + oy) % ny + ny) % ny;
          const int d = at(jx, jy, jz);
          if (std::find(seen, seen + nseen, d) != seen + nseen) continue;
          seen[nseen++] = d;
          f(static_cast<std::size_t>(d));
        }
    }
  }
};

}  // namespace granstudy
