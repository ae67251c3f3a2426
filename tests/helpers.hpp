// Small scenes and independent references shared by the engine tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>

#include "engine/contact_hooke.hpp"
#include "engine/force.hpp"
#include "engine/pair_loop.hpp"
#include "engine/integrate.hpp"
#include "engine/simulation.hpp"

namespace granstudy::test {

// Heap allocations so far in this test binary (tests/heap_count.cpp).
std::uint64_t heap_allocations();

// Two (or more) free grains of diameter 1, mass 1, in a 10 x 10 box, no bed, no gravity.
inline SimParams free_space_params() {
  SimParams p;
  p.bed = false;
  p.gravity = 0.0;
  p.ke_stop = 1e-300;
  return p;
}

inline GrainState grains(std::initializer_list<std::pair<Vec3, Vec3>> xv, double L = 10.0) {
  GrainState s;
  s.Lx = s.Ly = L;
  s.resize(xv.size());
  std::size_t i = 0;
  for (const auto& [x, v] : xv) {
    s.x[i] = x;
    s.v[i] = v;
    s.radius[i] = 0.5;
    s.mass[i] = 1.0;
    s.tag[i] = static_cast<std::int32_t>(i);
    ++i;
  }
  s.n_mobile = s.size();
  return s;
}

// Brute-force O(N^2) contact set by tags, minimum image in x and y.
inline std::set<std::pair<int, int>> brute_force_contacts(const GrainState& s) {
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s.is_bed(i) && s.is_bed(j)) continue;
      double dx = s.x[i].x - s.x[j].x, dy = s.x[i].y - s.x[j].y;
      dx -= s.Lx * std::round(dx / s.Lx);
      dy -= s.Ly * std::round(dy / s.Ly);
      const double dz = s.x[i].z - s.x[j].z;
      const double rs = s.radius[i] + s.radius[j];
      if (dx * dx + dy * dy + dz * dz < rs * rs)
        out.insert({std::min(s.tag[i], s.tag[j]), std::max(s.tag[i], s.tag[j])});
    }
  return out;
}

// Contacts as the neighbor list sees them, by tags.
inline std::set<std::pair<int, int>> list_contacts(const GrainState& s, const NeighborList& nl) {
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)]);
      const Vec3 d{s.x[i].x - s.x[j].x - nl.image_x[static_cast<std::size_t>(k)] * s.Lx,
                   s.x[i].y - s.x[j].y - nl.image_y[static_cast<std::size_t>(k)] * s.Ly, s.x[i].z - s.x[j].z};
      const double rs = s.radius[i] + s.radius[j];
      if (norm2(d) < rs * rs) out.insert({std::min(s.tag[i], s.tag[j]), std::max(s.tag[i], s.tag[j])});
    }
  return out;
}

// One step through the engine's stages, written out independently of
// Simulation::step, with every frictional Hooke contact shown to `visit`.
template <class Visit>
void step_observed(GrainState& s, NeighborList& nl, NeighborScratch& scratch, const ForceSettings& fs,
                   Visit&& visit) {
  initial_integrate(s, fs.contact.dt, true);
  if (needs_rebuild(s, nl)) rebuild(s, nl, scratch, true);
  std::fill(s.f.begin(), s.f.end(), Vec3{});
  std::fill(s.torque.begin(), s.torque.end(), Vec3{});
  PairLoopOptions opt;
  opt.magnitudes = true;
  for_each_contact(
      s, nl, fs, opt,
      [&](std::size_t i, std::size_t j, std::size_t, const ContactInput&, const ContactForce& cf) {
        visit(cf);
        s.f[i] += cf.force;
        s.f[j] -= cf.force;
        s.torque[i] -= s.radius[i] * cf.n_cross_ft;
        s.torque[j] -= s.radius[j] * cf.n_cross_ft;
      });
  for (std::size_t i = 0; i < s.n_mobile; ++i) s.f[i].z -= s.mass[i] * fs.gravity;
  final_integrate(s, fs.contact.dt, true);
}

}  // namespace granstudy::test
