// A binary collision run by the engine and measured: the restitution and the
// contact duration that the time step actually gives (docs/model.md
// "Restitution, collision time, timestep"). The accuracy figure reports them
// against the closed form; tests/test_collision.cpp checks them against it.
#pragma once

#include "engine/params.hpp"
#include "engine/vec3.hpp"

namespace granstudy {

struct HeadOnCollision {
  double impact_speed = 1.0;     // normal speed of approach before contact, d/sqrt(d/g)
  Vec3 normal{1.0, 0.0, 0.0};    // line of centres (unit)
  double gap = 0.002;            // surface gap at the start, d: sets where in a step the contact begins
  bool against_bed = false;      // a grain onto a fixed bed sphere (m_eff = m) instead of two grains
};

struct MeasuredCollision {
  double eps = 0.0;      // |v_n after| / |v_n before|
  double t_col = 0.0;    // contact duration: start and end interpolated between steps
  double spin = 0.0;     // largest |omega| afterwards (0 for a head-on collision)
  bool complete = false; // the contact began and ended within the step limit
};

// Runs the collision with the contact law, stiffness, damping and time step
// of `p` (no gravity, nothing else in the box), grains of diameter 1 and mass 1.
MeasuredCollision measure_collision(const SimParams& p, const HeadOnCollision& c);

}  // namespace granstudy
