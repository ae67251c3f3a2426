#include "engine/neighbor.hpp"

#include "engine/displacement.hpp"
#include "engine/cell_grid.hpp"
#include "engine/periodic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granstudy {

namespace {

// The builder's arrays grow with room to spare, a quarter more than asked:
// a later build or choice with a few more pairs then reuses them, so that a
// dense phase allocates nothing (the benchmark counts it: bench/README.md).
template <class T>
void room_for(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4);
}
// The same for an array built by push_back, once built.
template <class T>
void keep_room(std::vector<T>& v) {
  room_for(v, v.size() + v.size() / 8);
}


bool candidates_fresh(const GrainState& s, const NeighborList& nl) {
  return nl.candidates_of_build == nl.builds && nl.candidates_skin == nl.contact_skin &&
         nl.x_at_candidates.size() == s.n_mobile && nl.candidate_offset.size() == s.n_mobile + 1;
}

}  // namespace

double moved2_since_candidates(const GrainState& s, const NeighborList& nl, SimdPath path) {
  if (!candidates_fresh(s, nl)) return std::numeric_limits<double>::infinity();
  return max_moved2(s, nl.x_at_candidates, path);
}

bool needs_rebuild(const GrainState& s, const NeighborList& nl, SimdPath path, double since_candidates2) {
  if (nl.x_at_build.size() != s.n_mobile || nl.offset.size() != s.n_mobile + 1) return true;
  const double half_skin = 0.5 * nl.skin;
  // (The 10 % margin is far above the rounding of either displacement.)
  if (std::sqrt(since_candidates2) + nl.candidates_drift <= 0.9 * half_skin) return false;
  return max_moved2(s, nl.x_at_build, path) > half_skin * half_skin;
}

void sync_history(NeighborList& nl) {
  if (nl.candidate_shear_ahead) {
    // (Candidates ascend in the list: one forward stream of stores.)
    const std::size_t nc = nl.candidate.size();
    for (std::size_t c = 0; c < nc; ++c) nl.shear[static_cast<std::size_t>(nl.candidate[c])] = nl.candidate_shear[c];
    nl.candidate_shear_ahead = false;
  }
  nl.candidate_shear_loaded = false;
}

double next_contact_skin(double skin, double smallest, std::int64_t lasted, std::size_t listed, SkinCounts counts,
                         std::size_t grains) {
  // Per force stage, in tests of one open candidate: the candidates, and a
  // choice every `lasted` stages, scaled by the skin.
  const double choice =
      kChoiceCostPerListedPair * static_cast<double>(listed) / static_cast<double>(std::max<std::int64_t>(lasted, 1));
  const double here = static_cast<double>(counts.at) + choice;
  const double narrower = static_cast<double>(counts.narrower) + 2.0 * choice;
  const double wider = static_cast<double>(counts.wider) + 0.5 * choice;
  const double least = kSkinMoveLeast * static_cast<double>(grains);
  const bool can_narrow = skin > smallest, can_widen = skin < kContactSkinMax;
  if (can_widen && wider <= here - least && (!can_narrow || wider <= narrower))
    return std::min(2.0 * skin, kContactSkinMax);
  if (can_narrow && narrower <= here - least) return std::max(0.5 * skin, smallest);
  return skin;
}

bool refresh_candidates(const GrainState& s, NeighborList& nl, SimdPath path, std::optional<double> since_candidates2) {
  // A pair left out had a gap of at least contact_skin; it closes only once
  // its two grains have moved that far together, one of them half of it. The
  // limit keeps a margin of 10 % of that below any rounding.
  ++nl.force_stages;
  const double half = candidates_limit(nl);
  const bool fresh = candidates_fresh(s, nl);
  const bool history = !nl.shear.empty();
  if (fresh && (since_candidates2 ? *since_candidates2 : max_moved2(s, nl.x_at_candidates, path)) <= half * half) {
    if (history && !nl.candidate_shear_loaded) {  // (the first force stage of a Simulation::step)
      const std::size_t nc = nl.candidate.size();
      nl.candidate_shear.resize(nc);
      for (std::size_t c = 0; c < nc; ++c) nl.candidate_shear[c] = nl.shear[static_cast<std::size_t>(nl.candidate[c])];
      nl.candidate_shear_loaded = true;
    }
    return false;
  }
  const double smallest = smallest_contact_skin(nl.tangential);
  if (fresh && nl.adapt_contact_skin && nl.contact_skin >= smallest && nl.contact_skin <= kContactSkinMax)
    // Chosen again because a grain moved contact_skin/2: how soon says how fast they move.
    nl.contact_skin = next_contact_skin(nl.contact_skin, smallest, nl.force_stages - nl.force_stage_of_choice,
                                        nl.partner.size(), nl.candidate_counts, s.n_mobile);
  nl.force_stage_of_choice = nl.force_stages;

  const std::size_t n = s.n_mobile;
  // Each listed pair's history as it stands: an old candidate's in the copy
  // when a force stage advanced it (candidate_shear_ahead), else the list's.
  // The old candidates and their copy are kept aside for the walk (swapped:
  // no copy, no allocation), so that no pass writes the copy back first.
  const bool from_copy = history && nl.candidate_shear_ahead;
  // (Candidates are listed pairs: with room for every one in each array, and
  // in both of each swapped pair, no push_back below allocates.)
  const std::size_t listed = nl.partner.size();
  room_for(nl.candidate, listed);
  room_for(nl.candidate_partner, listed);
  room_for(nl.candidate_owner, listed);
  room_for(nl.candidate_shift_x, listed);
  room_for(nl.candidate_shift_y, listed);
  if (history) {
    room_for(nl.candidate_before, listed);
    room_for(nl.candidate_shear, listed);
    room_for(nl.candidate_shear_before, listed);
  }
  if (from_copy) {
    std::swap(nl.candidate, nl.candidate_before);
    std::swap(nl.candidate_shear, nl.candidate_shear_before);
  }
  const std::int32_t* before = nl.candidate_before.data();
  const std::size_t n_before = from_copy ? nl.candidate_before.size() : 0;
  std::size_t next_before = 0;  // (both ascend in the list)
  nl.candidate_offset.assign(n + 1, 0);
  nl.candidate.clear();
  nl.candidate_shear.clear();
  nl.candidate_partner.clear();
  nl.candidate_owner.clear();
  nl.candidate_shift_x.clear();
  nl.candidate_shift_y.clear();
  // (The pairs within half and twice the skin, for the next choice's skin.)
  std::size_t narrower = 0, wider = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = s.x[i];
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(nl.partner[kk]);
      const double shift_x = nl.image_x[kk] * s.Lx, shift_y = nl.image_y[kk] * s.Ly;
      const Vec3 del{xi.x - s.x[j].x - shift_x, xi.y - s.x[j].y - shift_y, xi.z - s.x[j].z};
      const double touch = s.radius[i] + s.radius[j], reach = touch + nl.contact_skin;
      const double reach_narrower = touch + 0.5 * nl.contact_skin, reach_wider = touch + 2.0 * nl.contact_skin;
      const double r2 = norm2(del);
      narrower += r2 < reach_narrower * reach_narrower ? 1 : 0;
      wider += r2 < reach_wider * reach_wider ? 1 : 0;
      const bool was = next_before < n_before && before[next_before] == k;  // an old candidate, its history in the copy
      const std::size_t at_before = next_before;
      next_before += was ? 1 : 0;
      if (r2 < reach * reach) {
        nl.candidate.push_back(k);
        nl.candidate_partner.push_back(nl.partner[kk]);
        nl.candidate_owner.push_back(static_cast<std::int32_t>(i));
        nl.candidate_shift_x.push_back(shift_x);
        nl.candidate_shift_y.push_back(shift_y);
        // (The list's entry stays behind the copy: candidate_shear_ahead, below.)
        if (history) nl.candidate_shear.push_back(was ? nl.candidate_shear_before[at_before] : nl.shear[kk]);
      } else if (history) {
        nl.shear[kk] = Vec3{};  // open: forget s
      }
    }
    nl.candidate_offset[i + 1] = static_cast<std::int32_t>(nl.candidate.size());
  }
  nl.x_at_candidates.assign(s.x.begin(), s.x.begin() + static_cast<std::ptrdiff_t>(n));
  nl.candidates_drift = nl.x_at_build.size() == n ? std::sqrt(max_moved2(s, nl.x_at_build, path))
                                                  : std::numeric_limits<double>::infinity();
  nl.candidates_of_build = nl.builds;
  nl.candidates_skin = nl.contact_skin;
  nl.candidate_counts = {narrower, nl.candidate.size(), wider};
  nl.candidate_shear_loaded = history;
  nl.candidate_shear_ahead = from_copy;  // (the list's history of a candidate is older than the copy's)
  ++nl.candidate_choices;
  return true;
}

namespace {

CellGrid make_grid(const GrainState& s, double cutoff) {
  if (!(s.Lx / cutoff <= 1e5 && s.Ly / cutoff <= 1e5))
    throw std::runtime_error("box too large for the neighbor grid: at most 1e5 cells along x and y");
  if (std::floor(s.Lx / cutoff) < 3 || std::floor(s.Ly / cutoff) < 3)
    throw std::runtime_error("box too small for the neighbor grid: need L >= 3 (d + skin)");
  double zmin = s.x.empty() ? 0.0 : s.x[0].z, zmax = zmin;
  for (const auto& q : s.x) {
    zmin = std::min(zmin, q.z);
    zmax = std::max(zmax, q.z);
  }
  if (!std::isfinite(zmin) || !std::isfinite(zmax)) throw std::runtime_error("non-finite grain position");
  // Cap the number of z layers so that a few grains far away cannot blow up memory.
  const double cap = 4.0 * static_cast<double>(s.size()) / (std::floor(s.Lx / cutoff) * std::floor(s.Ly / cutoff)) + 8.0;
  CellGrid g = CellGrid::covering(s.Lx, s.Ly, zmin, zmax, cutoff, cap);
  // A pile with more rows of cells than layers (wider than it is tall) in
  // sheets, so that the grains one cell up the slowest axis lie the fewer
  // cells on (cell_grid.hpp); a tall one, and a pour, keep the layers.
  if (g.ny > g.nz) g.order = CellOrder::sheets;
  return g;
}

// Counting sort of particles [0, n) into cells.
void bin(const GrainState& s, std::size_t n, const CellGrid& g, NeighborScratch& w) {
  const std::size_t ncell = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  room_for(w.cell_count, ncell + 1);  // (a grain thrown up adds layers)
  room_for(w.cell_start, ncell + 1);
  w.cell_count.assign(ncell + 1, 0);
  w.cell_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    w.cell_of[i] = g.index(s.x[i]);
    ++w.cell_count[static_cast<std::size_t>(w.cell_of[i]) + 1];
  }
  w.cell_start.resize(ncell + 1);
  w.cell_start[0] = 0;
  for (std::size_t c = 0; c < ncell; ++c) w.cell_start[c + 1] = w.cell_start[c] + w.cell_count[c + 1];
  w.binned.resize(n);
  std::fill(w.cell_count.begin(), w.cell_count.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(w.cell_of[i]);
    w.binned[static_cast<std::size_t>(w.cell_start[c] + w.cell_count[c]++)] = static_cast<std::int32_t>(i);
  }
}

template <class T>
void permute(std::vector<T>& a, const std::vector<std::int32_t>& perm, std::vector<T>& tmp) {
  const std::size_t n = perm.size();
  tmp.resize(n);
  for (std::size_t k = 0; k < n; ++k) tmp[k] = a[static_cast<std::size_t>(perm[k])];
  std::copy(tmp.begin(), tmp.end(), a.begin());
}

// Reorder the mobile grains in cell order; the bed keeps its place at the end.
void sort_mobile(GrainState& s, const CellGrid& g, NeighborScratch& w) {
  bin(s, s.n_mobile, g, w);
  w.perm.assign(w.binned.begin(), w.binned.end());
  permute(s.x, w.perm, w.tmp_vec);
  permute(s.v, w.perm, w.tmp_vec);
  permute(s.omega, w.perm, w.tmp_vec);
  permute(s.f, w.perm, w.tmp_vec);
  permute(s.torque, w.perm, w.tmp_vec);
  permute(s.radius, w.perm, w.tmp_double);
  permute(s.mass, w.perm, w.tmp_double);
  permute(s.tag, w.perm, w.tmp_int);
  permute(s.inv_mass, w.perm, w.tmp_double);
  permute(s.inv_inertia, w.perm, w.tmp_double);
}

// Old history keyed by the lower tag of each pair, stored as seen from that
// lower tag (s_ji = -s_ij, docs/model.md: the tangential displacement is antisymmetric).
void gather_history(const GrainState& s, const NeighborList& nl, NeighborScratch& w) {
  const std::size_t ntag = s.size();
  w.hist_start.assign(ntag + 1, 0);
  const std::size_t owners = nl.offset.empty() ? 0 : nl.offset.size() - 1;
  auto each = [&](auto&& fn) {
    for (std::size_t i = 0; i < owners; ++i)
      for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
        const Vec3& sh = nl.shear[static_cast<std::size_t>(k)];
        if (sh.x == 0.0 && sh.y == 0.0 && sh.z == 0.0) continue;
        const auto ti = s.tag[i], tj = s.tag[static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)])];
        fn(ti, tj, sh);
      }
  };
  each([&](std::int32_t ti, std::int32_t tj, const Vec3&) { ++w.hist_start[static_cast<std::size_t>(std::min(ti, tj)) + 1]; });
  for (std::size_t t = 0; t < ntag; ++t) w.hist_start[t + 1] += w.hist_start[t];
  const auto total = static_cast<std::size_t>(w.hist_start[ntag]);
  room_for(w.hist_partner, total);
  room_for(w.hist_shear, total);
  w.hist_partner.resize(total);
  w.hist_shear.resize(total);
  w.tmp_int.assign(ntag, 0);
  each([&](std::int32_t ti, std::int32_t tj, const Vec3& sh) {
    const auto lo = static_cast<std::size_t>(std::min(ti, tj));
    const auto slot = static_cast<std::size_t>(w.hist_start[lo] + w.tmp_int[lo]++);
    w.hist_partner[slot] = std::max(ti, tj);
    w.hist_shear[slot] = ti < tj ? sh : -sh;
  });
}

// (c + n) % n for c in [-1, n]: periodic neighbour cell, without a division.
inline int wrap_cell(int c, int n) { return c < 0 ? c + n : (c >= n ? c - n : c); }

Vec3 find_history(const NeighborScratch& w, std::int32_t ti, std::int32_t tj) {
  const std::int32_t lo = std::min(ti, tj), hi = std::max(ti, tj);
  for (auto k = w.hist_start[static_cast<std::size_t>(lo)]; k < w.hist_start[static_cast<std::size_t>(lo) + 1]; ++k)
    if (w.hist_partner[static_cast<std::size_t>(k)] == hi) {
      const Vec3& sh = w.hist_shear[static_cast<std::size_t>(k)];
      return ti < tj ? sh : -sh;
    }
  return {};
}

// The median over owners with a mobile partner of the largest partner index
// less the owner's (NeighborList::lead): in the bulk of a pile, the grains one
// layer (or sheet) of cells on.
std::size_t lead_distance(const NeighborList& nl, std::size_t n_mobile, std::vector<std::int32_t>& reach) {
  reach.clear();
  room_for(reach, n_mobile);
  for (std::size_t i = 0; i < n_mobile; ++i) {
    std::size_t far = 0;
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)]);
      if (j < n_mobile) far = std::max(far, j - i);
    }
    if (far > 0) reach.push_back(static_cast<std::int32_t>(far));
  }
  if (reach.empty()) return 0;
  const auto mid = reach.begin() + static_cast<std::ptrdiff_t>(reach.size() / 2);
  std::nth_element(reach.begin(), mid, reach.end());
  return static_cast<std::size_t>(*mid);
}

// The grid a rebuild of `s` bins into: cells of the largest contact distance plus the skin.
CellGrid rebuild_grid(const GrainState& s, const NeighborList& nl) {
  double rmax = 0.0;
  for (double r : s.radius) rmax = std::max(rmax, r);
  return make_grid(s, 2.0 * rmax + nl.skin);
}

// Room for the next rebuild of `s` in the builder's scratch (a grid of
// `ncell` cells) and the list's arrays: what bin, sort_mobile,
// gather_history (at most one history a listed pair) and lead_distance size.
void room_for_rebuild(const GrainState& s, NeighborList& nl, NeighborScratch& w, std::size_t ncell) {
  const std::size_t n = s.size(), pairs = nl.partner.size();
  room_for(w.cell_count, ncell + 1);
  room_for(w.cell_start, ncell + 1);
  room_for(w.cell_of, n);
  room_for(w.binned, n);
  room_for(w.perm, n);
  room_for(w.tmp_vec, n);
  room_for(w.tmp_double, n);
  room_for(w.tmp_int, n);
  room_for(w.hist_start, n + 1);
  room_for(w.hist_partner, pairs);
  room_for(w.hist_shear, pairs);
  keep_room(nl.partner);
  keep_room(nl.image_x);
  keep_room(nl.image_y);
  if (nl.tangential) keep_room(nl.shear);
}

}  // namespace

void rebuild(GrainState& s, NeighborList& nl, NeighborScratch& w, bool sort) {
  sync_history(nl);  // (the history is carried from the list's `shear`)
  // Wrap mobile grains into the periodic box. Positions are wrapped only here,
  // so the images stored in the list stay valid until the next build.
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    Vec3& q = s.x[i];
    q.x = wrap_periodic(q.x, s.Lx);
    q.y = wrap_periodic(q.y, s.Ly);
    if (q.x >= s.Lx) q.x = 0.0;  // floor rounding at the upper edge
    if (q.y >= s.Ly) q.y = 0.0;
  }
  const bool have_history = nl.tangential && !nl.shear.empty();
  if (have_history) gather_history(s, nl, w);

  const CellGrid g = rebuild_grid(s, nl);
  if (sort) sort_mobile(s, g, w);
  bin(s, s.size(), g, w);

  nl.offset.assign(s.n_mobile + 1, 0);
  nl.partner.clear();
  nl.image_x.clear();
  nl.image_y.clear();
  nl.shear.clear();
  // The highest cell layer holding a bed sphere. Mobile grains are in cell
  // order here (sorted above), so a row of cells that lies wholly before i's
  // cell and above every bed sphere holds only partners j < i, which the
  // half list skips anyway: such rows are not scanned at all (same list).
  int bed_top_layer = -1;
  for (std::size_t k = s.n_mobile; k < s.size(); ++k)
    bed_top_layer = std::max(bed_top_layer, g.layer(w.cell_of[k]));
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    const Vec3 xi = s.x[i];
    const int c = w.cell_of[i];
    const auto [ix, iy, iz] = g.coords(c);
    // Candidates in the binned order of cells [lo, hi) of one row of the grid.
    const auto candidates = [&](std::size_t lo, std::size_t hi) {
      for (auto m = w.cell_start[lo]; m < w.cell_start[hi]; ++m) {
        const auto j = static_cast<std::size_t>(w.binned[static_cast<std::size_t>(m)]);
        if (j <= i) continue;  // each pair once; bed-bed never (bed indices follow every mobile one)
        const auto [dx, sx] = min_image(xi.x - s.x[j].x, s.Lx);
        const auto [dy, sy] = min_image(xi.y - s.x[j].y, s.Ly);
        const double dz = xi.z - s.x[j].z;
        const double rc = s.radius[i] + s.radius[j] + nl.skin;
        if (dx * dx + dy * dy + dz * dz >= rc * rc) continue;
        nl.partner.push_back(static_cast<std::int32_t>(j));
        nl.image_x.push_back(sx);
        nl.image_y.push_back(sy);
        if (nl.tangential) nl.shear.push_back(have_history ? find_history(w, s.tag[i], s.tag[j]) : Vec3{});
      }
    };
    for (int oz = -1; oz <= 1; ++oz) {
      const int jz = iz + oz;
      if (jz < 0 || jz >= g.nz) continue;
      for (int oy = -1; oy <= 1; ++oy) {
        const int jy = wrap_cell(iy + oy, g.ny);
        const auto row = static_cast<std::size_t>(g.at(0, jy, jz));  // (a row's nx cells are adjacent)
        if (sort && jz > bed_top_layer && static_cast<int>(row) + g.nx <= c) continue;
        if (ix >= 1 && ix + 1 < g.nx) {
          // Cells ix-1, ix, ix+1 are adjacent in the binned order: one range,
          // the same candidates in the same order as three.
          candidates(row + static_cast<std::size_t>(ix - 1), row + static_cast<std::size_t>(ix + 2));
        } else {
          for (int ox = -1; ox <= 1; ++ox) {
            const auto jx = static_cast<std::size_t>(wrap_cell(ix + ox, g.nx));
            candidates(row + jx, row + jx + 1);
          }
        }
      }
    }
    nl.offset[i + 1] = static_cast<std::int32_t>(nl.partner.size());
  }
  nl.lead = s.n_mobile >= kLeadGrains ? lead_distance(nl, s.n_mobile, w.tmp_int) : 0;
  nl.x_at_build.assign(s.x.begin(), s.x.begin() + static_cast<std::ptrdiff_t>(s.n_mobile));
  ++nl.builds;
  // (The history's scratch too, which the first build, without history, left empty.)
  room_for_rebuild(s, nl, w, static_cast<std::size_t>(g.nx) * g.ny * g.nz);
}

void make_room_for_rebuild(const GrainState& s, NeighborList& nl, NeighborScratch& w) {
  const CellGrid g = rebuild_grid(s, nl);
  room_for_rebuild(s, nl, w, static_cast<std::size_t>(g.nx) * g.ny * g.nz);
}

}  // namespace granstudy
