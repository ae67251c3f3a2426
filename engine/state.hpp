// The grains, as one array per quantity (structure of arrays).
// Indices 0 .. n_mobile-1 are mobile grains; n_mobile .. size()-1 are the
// fixed bed spheres, which are never integrated. `tag` is a grain's stable
// identity: indices change when grains are spatially sorted, tags never do.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/vec3.hpp"

namespace granstudy {

struct GrainState {
  std::size_t n_mobile = 0;
  double Lx = 0.0, Ly = 0.0;  // periodic box [0, Lx) x [0, Ly); z is open

  std::vector<Vec3> x;       // positions
  std::vector<Vec3> v;       // velocities
  std::vector<Vec3> omega;   // angular velocities
  std::vector<Vec3> f;       // forces
  std::vector<Vec3> torque;  // torques
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<std::int32_t> tag;

  std::size_t size() const { return x.size(); }
  std::size_t n_bed() const { return x.size() - n_mobile; }
  bool is_bed(std::size_t i) const { return i >= n_mobile; }

  void resize(std::size_t n) {
    x.resize(n); v.resize(n); omega.resize(n); f.resize(n); torque.resize(n);
    radius.resize(n); mass.resize(n); tag.resize(n);
  }
};

// Moment of inertia of a solid sphere: I = (2/5) m R^2 (MODEL.md "Units").
inline double sphere_inertia(double m, double r) { return 0.4 * m * r * r; }

}  // namespace granstudy
