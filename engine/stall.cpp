#include "engine/stall.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <vector>

#include "engine/pair_loop.hpp"

namespace granstudy {

namespace {

// Grain g's touching contacts (with grains or the bed) and the smallest angle,
// in degrees, between its spin axis and a contact normal. Once, at a stall:
// the read-only pair loop over the whole list.
struct SpinAxis {
  int contacts = 0;
  double angle_deg = 90.0;
};

SpinAxis spin_axis(const GrainState& s, const NeighborList& nl, const ForceSettings& fs, std::size_t g) {
  SpinAxis a;
  const double wn = norm(s.omega[g]);
  if (!(wn > 0.0)) return a;
  const Vec3 axis = (1.0 / wn) * s.omega[g];
  double best = 0.0;  // the largest |cos| between the axis and a normal
  for_each_contact(s, nl, fs, [&](std::size_t i, std::size_t j, std::size_t, const ContactInput& c, const ContactForce&) {
    if (i != g && j != g) return;
    ++a.contacts;
    best = std::max(best, std::abs(dot(axis, c.del)) / std::sqrt(c.rsq));
  });
  if (a.contacts > 0) a.angle_deg = std::acos(std::min(1.0, best)) * 180.0 / std::numbers::pi;
  return a;
}

}  // namespace

std::string describe_stall(const GrainState& s, const NeighborList& nl, const ForceSettings& fs, const StallWatch& w,
                           std::int64_t step, double ke_per_grain, double window_time) {
  const bool tangential = fs.tangential;  // the grains rotate; off only on the frictionless fast path
  const std::size_t n = s.n_mobile;
  std::vector<double> ke(n), ke_rot(n, 0.0);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (tangential) ke_rot[i] = 0.5 * sphere_inertia(s.mass[i], s.radius[i]) * norm2(s.omega[i]);
    ke[i] = 0.5 * s.mass[i] * norm2(s.v[i]) + ke_rot[i];
    total += ke[i];
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t top = std::min<std::size_t>(5, n);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(top), order.end(),
                    [&](std::size_t a, std::size_t b) { return ke[a] > ke[b] || (ke[a] == ke[b] && a < b); });
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "stalled at step %lld: KE per grain %.3g has not fallen below %.1f x its lowest, %.3g "
                "(step %lld), for %g sqrt(d/g); most KE in grains",
                static_cast<long long>(step), ke_per_grain, StallWatch::kProgress, w.ke_min,
                static_cast<long long>(w.min_step), window_time);
  std::string out = buf;
  for (std::size_t k = 0; k < top; ++k) {
    const std::size_t i = order[k];
    // Ids as in the exported dump (granstudy export): tag + 1.
    std::snprintf(buf, sizeof buf, "%s id %d at (%.2f, %.2f, %.2f) %.3g%%", k ? "," : "", s.tag[i] + 1, s.x[i].x,
                  s.x[i].y, s.x[i].z, total > 0 ? 100.0 * ke[i] / total : 0.0);
    out += buf;
    if (ke[i] > 0.0 && ke_rot[i] >= 0.5 * ke[i]) {
      const SpinAxis a = spin_axis(s, nl, fs, i);
      if (a.contacts == 0)
        std::snprintf(buf, sizeof buf, " (rotation %.3g%%, no contacts)", 100.0 * ke_rot[i] / ke[i]);
      else
        std::snprintf(buf, sizeof buf, " (rotation %.3g%%, %d contact%s, spin axis %.2g deg from a contact normal)",
                      100.0 * ke_rot[i] / ke[i], a.contacts, a.contacts == 1 ? "" : "s", a.angle_deg);
      out += buf;
    }
  }
  std::snprintf(buf, sizeof buf, "; half the KE in %zu of %zu grains", grains_holding_half_the_ke(s, fs), n);
  return out + buf;
}

std::size_t grains_holding_half_the_ke(const GrainState& s, const ForceSettings& fs) {
  const std::size_t n = s.n_mobile;
  std::vector<double> ke(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ke[i] = 0.5 * s.mass[i] * norm2(s.v[i]) +
            (fs.tangential ? 0.5 * sphere_inertia(s.mass[i], s.radius[i]) * norm2(s.omega[i]) : 0.0);
    total += ke[i];
  }
  std::sort(ke.begin(), ke.end(), [](double a, double b) { return a > b; });
  double held = 0.0;
  std::size_t grains = 0;
  while (grains < n && held < 0.5 * total) held += ke[grains++];
  return grains;
}

bool still_flowing(const GrainState& s, const ForceSettings& fs) {
  const std::size_t holding = grains_holding_half_the_ke(s, fs);
  return holding >= StallWatch::kFlowingGrains &&
         static_cast<double>(holding) >= StallWatch::kFlowingShare * static_cast<double>(s.n_mobile);
}

}  // namespace granstudy
