#include "engine/measure.hpp"

#include "engine/cell_grid.hpp"
#include "engine/periodic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "engine/fpenv.hpp"
#include "engine/pair_loop.hpp"

namespace granstudy {

const Distribution* Measurements::find(const std::string& kind) const {
  for (const auto& d : distributions)
    if (d.kind == kind) return &d;
  return nullptr;
}

double sphere_slab_volume(double zc, double R, double a, double b) {
  const double lo = std::max(a, zc - R) - zc, hi = std::min(b, zc + R) - zc;
  if (hi <= lo) return 0.0;
  auto F = [R](double t) { return std::numbers::pi * (R * R * t - t * t * t / 3.0); };
  return F(hi) - F(lo);
}

double steinhardt_q6(const std::vector<Vec3>& bonds) {
  std::vector<Vec3> unit;
  unit.reserve(bonds.size());
  for (const Vec3& b : bonds) {
    const double r = std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
    if (r > 0.0) unit.push_back({b.x / r, b.y / r, b.z / r});
  }
  if (unit.empty()) return 0.0;
  const auto p6 = [](double c) {
    const double c2 = c * c;
    return ((231.0 * c2 - 315.0) * c2 + 105.0) * c2 / 16.0 - 5.0 / 16.0;
  };
  double sum = 0.0;
  for (const Vec3& a : unit)
    for (const Vec3& b : unit) sum += p6(a.x * b.x + a.y * b.y + a.z * b.z);
  return std::sqrt(std::max(sum, 0.0)) / static_cast<double>(unit.size());
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Distribution linear_bins(std::string kind, double lo, double hi, int n) {
  Distribution d;
  d.kind = std::move(kind);
  for (int b = 0; b < n; ++b) {
    d.lo.push_back(lo + (hi - lo) * b / n);
    d.hi.push_back(lo + (hi - lo) * (b + 1) / n);
    d.value.push_back(0.0);
  }
  return d;
}

// Per-contact data at the final state, from the same evaluator as the run,
// without advancing the history.
struct ContactRecord {
  std::size_t i, j;
  double r, radsum;
  double fn, ft;
};

std::vector<ContactRecord> contacts_of(const Simulation& sim) {
  std::vector<ContactRecord> out;
  const FlushSubnormals fp;  // as while stepping (fpenv.hpp)
  for_each_contact(sim.state(), sim.neighbors(), sim.force_settings(),
                   [&](std::size_t i, std::size_t j, std::size_t, const ContactInput& c, const ContactForce& cf) {
                     out.push_back({i, j, std::sqrt(c.rsq), c.radi + c.radj, cf.fn_mag, cf.ft_mag});
                   });
  return out;
}


}  // namespace

namespace {

// The stages of measure(), in the order it runs them (docs/model.md "What is measured").

// Free surface (the height below which all but one layer of grains lie) and
// the bulk slab between bulk_bottom above the bed and bulk_top below it.
struct BulkRegion {
  double surface_height = 0.0, lo = 0.0, hi = 0.0;
  std::size_t n_mobile = 0;
  double top = 0.0;  // the highest grain centre
  bool contains(const GrainState& s, std::size_t i) const { return i < n_mobile && s.x[i].z >= lo && s.x[i].z <= hi; }
};

BulkRegion bulk_region(const GrainState& s, const SimParams& p) {
  BulkRegion b;
  const std::size_t n = s.n_mobile;
  b.n_mobile = n;
  std::vector<double> heights(n);
  for (std::size_t i = 0; i < n; ++i) heights[i] = s.x[i].z;
  std::sort(heights.begin(), heights.end());
  const auto top_layer = static_cast<std::size_t>(std::floor(s.Lx * s.Ly));
  const std::size_t rank = n > top_layer ? n - 1 - top_layer : n - 1;
  b.surface_height = n ? heights[rank] : 0.0;
  b.top = n ? heights.back() : 0.0;
  b.lo = p.bulk_bottom;
  b.hi = b.surface_height - p.bulk_top;
  return b;
}

// Contacts per grain (bed spheres included), and the overlaps.
std::vector<int> count_contacts(const GrainState& s, const std::vector<ContactRecord>& records, Measurements& m) {
  std::vector<int> ncontact(s.size(), 0);
  double overlap_sum = 0.0;
  for (const auto& c : records) {
    ++ncontact[c.i];
    ++ncontact[c.j];
    const double delta = c.radsum - c.r;
    overlap_sum += delta;
    m.max_overlap = std::max(m.max_overlap, delta);
  }
  m.contacts = static_cast<std::int64_t>(records.size());
  m.mean_overlap = records.empty() ? 0.0 : overlap_sum / static_cast<double>(records.size());
  return ncontact;
}

// z of the bulk and P(z).
Distribution coordination(const GrainState& s, const BulkRegion& bulk, const std::vector<int>& ncontact,
                          Measurements& m) {
  std::int64_t zsum = 0;
  int zmax = 12;
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    if (bulk.contains(s, i)) {
      ++m.n_bulk;
      zsum += ncontact[i];
      zmax = std::max(zmax, ncontact[i]);
    }
  Distribution pz = linear_bins("P_z", -0.5, zmax + 0.5, zmax + 1);
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    if (bulk.contains(s, i)) pz.value[static_cast<std::size_t>(ncontact[i])] += 1.0;
  for (auto& v : pz.value) v = m.n_bulk ? v / static_cast<double>(m.n_bulk) : 0.0;
  m.coordination_number = m.n_bulk ? static_cast<double>(zsum) / static_cast<double>(m.n_bulk) : kNaN;
  return pz;
}

// phi_f: the exact sphere volume inside the bulk slab.
double bulk_packing_fraction(const GrainState& s, const BulkRegion& bulk, std::int64_t n_bulk) {
  const double slab = bulk.hi - bulk.lo;
  if (!(slab > 0.0 && n_bulk > 0)) return kNaN;
  double vol = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) vol += sphere_slab_volume(s.x[i].z, s.radius[i], bulk.lo, bulk.hi);
  return vol / (s.Lx * s.Ly * slab);
}

// Profiles z(height) and phi(height), 1 d bins from the bed plane.
std::pair<Distribution, Distribution> profiles(const GrainState& s, const BulkRegion& bulk,
                                               const std::vector<int>& ncontact) {
  const std::size_t n = s.n_mobile;
  const int nlayers = std::max(1, static_cast<int>(std::ceil(n ? bulk.top + 0.5 : 1.0)));
  Distribution zprof = linear_bins("z_profile", 0.0, nlayers, nlayers);
  Distribution phiprof = linear_bins("phi_profile", 0.0, nlayers, nlayers);
  std::vector<double> layer_count(static_cast<std::size_t>(nlayers), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int b = static_cast<int>(std::floor(s.x[i].z));
    if (b < 0 || b >= nlayers) continue;
    zprof.value[static_cast<std::size_t>(b)] += ncontact[i];
    layer_count[static_cast<std::size_t>(b)] += 1.0;
  }
  for (std::size_t b = 0; b < zprof.value.size(); ++b) {
    zprof.value[b] = layer_count[b] > 0 ? zprof.value[b] / layer_count[b] : 0.0;
    double vol = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (std::fabs(s.x[i].z - (phiprof.lo[b] + 0.5)) < 0.5 + s.radius[i])
        vol += sphere_slab_volume(s.x[i].z, s.radius[i], phiprof.lo[b], phiprof.hi[b]);
    phiprof.value[b] = vol / (s.Lx * s.Ly);
  }
  return {std::move(zprof), std::move(phiprof)};
}

// What the pass over each bulk grain's neighbours gives.
struct PairStructure {
  Distribution g_r, g_near_contact;
  Distribution q6;  // fraction of bulk grains per q6 bin, 50 bins on [0, 1]
  double mean_q6 = kNaN;
};

// g(r) of bulk grains against all grains (bed included), minimum image in x, y,
// g against the gap h = r/(Ri+Rj) - 1 near contact, and each bulk grain's q6
// from the same neighbours.
PairStructure pair_distribution(const GrainState& s, const BulkRegion& bulk, std::int64_t n_bulk) {
  const std::size_t n = s.n_mobile;
  const double slab = bulk.hi - bulk.lo;
  constexpr double rmax = 3.0;
  constexpr int nbins = 300;
  Distribution gr = linear_bins("g_r", 0.0, rmax, nbins);
  Distribution gnear;
  gnear.kind = "g_near_contact";  // g against h = r/(Ri+Rj) - 1, 10 log bins per decade, 1e-5 .. 1e-1
  constexpr int near_bins = 40;
  for (int b = 0; b < near_bins; ++b) {
    gnear.lo.push_back(std::pow(10.0, -5.0 + 0.1 * b));
    gnear.hi.push_back(std::pow(10.0, -5.0 + 0.1 * (b + 1)));
    gnear.value.push_back(0.0);
  }
  Distribution q6 = linear_bins("q6", 0.0, 1.0, 50);
  double q6_sum = 0.0;
  std::vector<Vec3> bonds;
  if (n_bulk > 0 && slab > 0.0) {
    // Cell grid (cell_grid.hpp) of width >= rmax over all grains, positions wrapped into the box.
    double zlo = s.x.empty() ? 0.0 : s.x[0].z, zhi = zlo;
    for (const auto& q : s.x) { zlo = std::min(zlo, q.z); zhi = std::max(zhi, q.z); }
    const CellGrid grid = CellGrid::covering(s.Lx, s.Ly, zlo, zhi, rmax, 1e9);
    const auto cell_of = [&](const Vec3& q) { return grid.index({wrap_periodic(q.x, s.Lx), wrap_periodic(q.y, s.Ly), q.z}); };
    std::vector<std::vector<std::int32_t>> cells(grid.cells());
    for (std::size_t i = 0; i < s.size(); ++i)
      cells[static_cast<std::size_t>(cell_of(s.x[i]))].push_back(static_cast<std::int32_t>(i));
    std::vector<double> counts(nbins, 0.0), near_counts(near_bins, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!bulk.contains(s, i)) continue;
      bonds.clear();
      grid.for_each_cell_around(cell_of(s.x[i]), [&](std::size_t c) {
        for (auto jj : cells[c]) {
          const auto j = static_cast<std::size_t>(jj);
          if (j == i) continue;
          const double dx = min_image(s.x[i].x - s.x[j].x, s.Lx).d, dy = min_image(s.x[i].y - s.x[j].y, s.Ly).d;
          const double dz = s.x[i].z - s.x[j].z;
          const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
          if (r < rmax) counts[static_cast<std::size_t>(r / rmax * nbins)] += 1.0;
          const double h = r / (s.radius[i] + s.radius[j]) - 1.0;
          if (h >= 1e-5 && h < 1e-1) {
            const int b = std::clamp(static_cast<int>(std::floor((std::log10(h) + 5.0) * 10.0)), 0, near_bins - 1);
            near_counts[static_cast<std::size_t>(b)] += 1.0;
          }
          if (r < kBondOrderCutoff * (s.radius[i] + s.radius[j])) bonds.push_back({dx, dy, dz});
        }
      });
      // The cells are visited in a fixed order, so the bonds' order (and q6's bits) is fixed too.
      const double q = steinhardt_q6(bonds);
      q6_sum += q;
      q6.value[static_cast<std::size_t>(std::clamp(static_cast<int>(q * 50.0), 0, 49))] += 1.0;
    }
    for (auto& v : q6.value) v /= static_cast<double>(n_bulk);
    // Normalise by the bulk number density rho = n_bulk / V_bulk.
    const double rho = static_cast<double>(n_bulk) / (s.Lx * s.Ly * slab);
    const double norm = static_cast<double>(n_bulk) * rho * 4.0 / 3.0 * std::numbers::pi;
    for (int b = 0; b < nbins; ++b) {
      const double a = gr.lo[static_cast<std::size_t>(b)], c = gr.hi[static_cast<std::size_t>(b)];
      gr.value[static_cast<std::size_t>(b)] = counts[static_cast<std::size_t>(b)] / (norm * (c * c * c - a * a * a));
    }
    // Near contact: r = d (1 + h) with d = 1 for the monodisperse grains.
    for (int b = 0; b < near_bins; ++b) {
      const double a = 1.0 + gnear.lo[static_cast<std::size_t>(b)], c = 1.0 + gnear.hi[static_cast<std::size_t>(b)];
      gnear.value[static_cast<std::size_t>(b)] = near_counts[static_cast<std::size_t>(b)] / (norm * (c * c * c - a * a * a));
    }
  }
  PairStructure out{std::move(gr), std::move(gnear), std::move(q6)};
  if (n_bulk > 0 && slab > 0.0) out.mean_q6 = q6_sum / static_cast<double>(n_bulk);
  return out;
}

// Contact forces of bulk contacts: zeta = F_t/(mu F_n) and F_t/F_n.
std::pair<Distribution, Distribution> force_ratios(const GrainState& s, const SimParams& p, const BulkRegion& bulk,
                                                   const std::vector<ContactRecord>& records, Measurements& m) {
  Distribution zeta = linear_bins("zeta", 0.0, 1.0, 50);
  Distribution ratio = linear_bins("ft_over_fn", 0.0, 2.0, 50);
  std::int64_t sliding = 0;
  for (const auto& c : records) {
    if (!bulk.contains(s, c.i) && !bulk.contains(s, c.j)) continue;
    ++m.bulk_contacts;
    if (c.fn <= 0.0) continue;
    const double q = c.ft / c.fn;
    ratio.value[static_cast<std::size_t>(std::clamp(static_cast<int>(q / 2.0 * 50), 0, 49))] += 1.0;
    if (p.mu > 0.0) {
      const double z = q / p.mu;
      if (z > 0.999) ++sliding;
      zeta.value[static_cast<std::size_t>(std::clamp(static_cast<int>(z * 50), 0, 49))] += 1.0;
    }
  }
  for (auto* d : {&zeta, &ratio})
    for (auto& v : d->value) v = m.bulk_contacts ? v / static_cast<double>(m.bulk_contacts) : 0.0;
  m.sliding_fraction = m.bulk_contacts ? static_cast<double>(sliding) / static_cast<double>(m.bulk_contacts) : 0.0;

  return {std::move(zeta), std::move(ratio)};
}

}  // namespace

std::string not_a_packing(const Measurements& m) {
  char buf[160];
  if (m.contacts == 0) return "not a packing: no two grains touch";
  if (m.n_bulk > 0) {
    const double z = m.coordination_number, phi = m.phi_final;
    if (!(z >= 1.0 && z <= 12.0)) {
      std::snprintf(buf, sizeof buf, "not a packing: z = %.4g in the bulk, outside [1, 12]", z);
      return buf;
    }
    if (!(phi >= 0.2 && phi <= 0.9)) {
      std::snprintf(buf, sizeof buf, "not a packing: phi_f = %.4g in the bulk, outside [0.2, 0.9]", phi);
      return buf;
    }
  }
  return {};
}

Measurements measure(const Simulation& sim) {
  const GrainState& s = sim.state();
  const SimParams& p = sim.params();
  Measurements m;
  const BulkRegion bulk = bulk_region(s, p);
  m.surface_height = bulk.surface_height;
  m.bulk_lo = bulk.lo;
  m.bulk_hi = bulk.hi;
  const auto records = contacts_of(sim);
  const std::vector<int> ncontact = count_contacts(s, records, m);
  Distribution pz = coordination(s, bulk, ncontact, m);
  m.phi_final = bulk_packing_fraction(s, bulk, m.n_bulk);
  auto [zprof, phiprof] = profiles(s, bulk, ncontact);
  PairStructure pairs = pair_distribution(s, bulk, m.n_bulk);
  m.bond_order_q6 = pairs.mean_q6;
  auto [zeta, ratio] = force_ratios(s, p, bulk, records, m);
  m.distributions = {std::move(pz),    std::move(pairs.g_r), std::move(pairs.g_near_contact), std::move(zeta),
                     std::move(ratio), std::move(zprof),     std::move(phiprof),              std::move(pairs.q6)};
  return m;
}

nlohmann::json measurements_to_json(const Measurements& m) {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["surface_height"] = m.surface_height;
  j["bulk_lo"] = m.bulk_lo;
  j["bulk_hi"] = m.bulk_hi;
  j["n_bulk"] = m.n_bulk;
  j["coordination_number"] = num(m.coordination_number);
  j["phi_final"] = num(m.phi_final);
  j["contacts"] = m.contacts;
  j["bulk_contacts"] = m.bulk_contacts;
  j["mean_overlap"] = m.mean_overlap;
  j["max_overlap"] = m.max_overlap;
  j["sliding_fraction"] = m.sliding_fraction;
  j["bond_order_q6"] = num(m.bond_order_q6);
  nlohmann::json d = nlohmann::json::object();
  for (const auto& dist : m.distributions) d[dist.kind] = {{"lo", dist.lo}, {"hi", dist.hi}, {"value", dist.value}};
  j["distributions"] = d;
  return j;
}

}  // namespace granstudy
