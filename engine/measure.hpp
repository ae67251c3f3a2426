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
#include "engine/vec3.hpp"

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
  // Mean over bulk grains of Steinhardt's local bond order q6 (neighbours
  // within 1.3 d): ~0.40 in the paper's amorphous piles, 0.575 in an fcc and
  // 0.485 in an hcp crystal; a pile that ordered (a flow can) shows it here.
  double bond_order_q6 = 0.0;        // NaN if the bulk is empty
  // kinds: P_z, g_r, g_near_contact, zeta, ft_over_fn, z_profile, phi_profile, q6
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

// Steinhardt's local bond order q6 = sqrt(4 pi / 13 sum_m |q6m|^2) of a grain
// with these bonds (vectors to its neighbours, any length), q6m the mean of
// Y6m over the bonds; by the addition theorem (1/n) sqrt(sum_jk P6(b_j . b_k)).
// 0 with no bond. Steinhardt, Nelson & Ronchetti, PRB 28, 784 (1983).
double steinhardt_q6(const std::vector<Vec3>& bonds);

// Neighbours of a grain for q6: centres closer than this times Ri + Rj, inside
// the first minimum of g(r) and short of an fcc or hcp crystal's second shell
// (sqrt 2 d).
inline constexpr double kBondOrderCutoff = 1.3;

// Volume of a sphere of radius R centred at zc that lies in the slab [a, b].
double sphere_slab_volume(double zc, double R, double a, double b);

nlohmann::json measurements_to_json(const Measurements& m);

}  // namespace granstudy
