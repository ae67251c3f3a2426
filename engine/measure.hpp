// Measurements of the final static packing (docs/model.md "What is measured").
//
// Bulk region (the paper does not define it): the free surface height h_s is
// the centre height of the grain with rank n - floor(Lx Ly) in height order,
// i.e. the top ~0.9 monolayer is above it (robust against a few rattlers on
// top). Bulk grains are those with centres in [bulk_bottom, h_s - bulk_top],
// heights measured from the bed plane z = 0. phi_f is the exact volume of all
// spheres inside that slab divided by the slab volume; z counts every contact
// (delta > 0) of a bulk grain, bed contacts included.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"

namespace granstudy {

// A histogram or profile: bins [lo, hi) with one value each.
struct Distribution {
  std::string kind;
  std::vector<double> lo, hi, value;
};

struct Measurements {
  double surface_height = 0.0;
  double bulk_lo = 0.0, bulk_hi = 0.0;
  std::int64_t n_bulk = 0;
  double coordination_number = 0.0;  // z; NaN if the bulk is empty
  double phi_final = 0.0;            // phi^f; NaN if the bulk is empty
  std::int64_t contacts = 0;         // all contacts in the packing
  std::int64_t bulk_contacts = 0;    // contacts with at least one bulk grain
  double mean_overlap = 0.0;         // <delta>/d over all contacts
  double max_overlap = 0.0;
  double sliding_fraction = 0.0;     // bulk contacts with zeta > 0.999
  // kinds: P_z, g_r, g_near_contact, zeta, ft_over_fn, z_profile, phi_profile
  std::vector<Distribution> distributions;
  const Distribution* find(const std::string& kind) const;
};

Measurements measure(const Simulation& sim);

// Why these measurements are not those of a static packing, or empty if they
// are (docs/model.md "Stopping"): the grains touch (contacts > 0) and, where
// the bulk holds grains, 1 <= z <= 12 and 0.2 <= phi_f <= 0.9 (bounds that a
// slab that never fell, z = 0, or grains driven through each other fail). A job whose
// KE fell below ke_stop without passing this ends failed, not done.
std::string not_a_packing(const Measurements& m);

// Volume of a sphere of radius R centred at zc that lies in the slab [a, b].
double sphere_slab_volume(double zc, double R, double a, double b);

nlohmann::json measurements_to_json(const Measurements& m);

}  // namespace granstudy
