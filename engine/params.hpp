// Every parameter of one simulation, with the paper's defaults (docs/model.md),
// set by name from "KEY=VALUE" strings or JSON, validated in one place.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/contact_law.hpp"
#include "engine/restitution.hpp"

namespace granstudy {

// Every field's default, meaning and checks are its row of the parameter
// table (params.cpp, `granstudy params`); SimParams() sets the defaults.
struct SimParams {
  SimParams();

  // Scene (docs/model.md "Scene").
  std::int64_t N;       // mobile grains (ignored with a start file)
  double Lx, Ly;        // periodic box, in d (ignored with a start file)
  double phi_i;         // initial packing fraction of the slab
  std::uint64_t seed;   // bed and grain placement, initial velocities
  double init_ke;       // mean initial kinetic energy per grain, mgd
  bool bed;             // rough bed at z = 0
  double gravity;       // g, in units of g
  double tilt;          // incline: gravity tilted by this angle from -z towards +x, degrees
  double flow_tilt;     // the incline during the first flow_time (a chute flow, to be arrested at tilt)
  double flow_time;     // sqrt(d/g); 0: no flow stage
  std::string start;    // LAMMPS data file to start from ("" = generate)

  // Contact law (docs/model.md "Contact law").
  ContactLaw contact;
  double kn;            // normal stiffness, mg/d
  double kt_ratio;      // k_t / k_n
  double eps;           // restitution; used only when gamma_n is not given
  double gamma_n;       // normal damping; < 0 means "derive from eps"
  double gamma_t;       // tangential damping; < 0 means "the contact law's default" (gamma_t_effective)
  double mu;            // Coulomb friction coefficient

  // Integration and stopping (docs/model.md "Restitution..." and "Stopping").
  double dt_factor;     // dt = dt_factor * sqrt(m / k_n)
  double ke_stop;       // stop when KE per grain < ke_stop, mgd
  std::int64_t max_steps;
  std::int64_t ke_check_every;  // steps between KE checks
  double stall_time;    // end as stalled after this long without a new KE minimum, sqrt(d/g); 0 = never
  double skin;          // Verlet skin, d
  bool fast_path;       // mu = 0 has no tangential forces; false forces the general path

  // Measurement (docs/model.md "What is measured").
  double bulk_bottom;   // bulk starts this far above the bed plane z = 0
  double bulk_top;      // bulk ends this far below the free surface

  // Tangential forces (history, torque, rotation) are on: mu > 0, or the
  // general path forced (docs/model.md "The frictionless fast path").
  bool tangential() const { return mu > 0.0 || !fast_path; }
  // The steps of the flow stage (docs/model.md "Flow arrest"): ceil(flow_time / dt).
  std::int64_t flow_steps() const;

  // Derived quantities.
  double kt() const { return kt_ratio * kn; }
  double gamma_n_effective() const;  // gamma_n if given, else from eps for the contact law (restitution.hpp)
  // gamma_t if given; else 0 for Hooke (the paper's) and gamma_n_effective() sqrt(kt_ratio)
  // for Hertz (LIGGGHTS' Hertz default: the tangential dashpot with the normal one's damping ratio).
  double gamma_t_effective() const;
  double dt() const;                 // dt_factor * sqrt(m/k_n); Hertz: dt_factor * k_n^(-2/5) (m = d = g = 1)
};

// A bad parameter: which key, which value, and why.
struct ParamError : std::runtime_error {
  ParamError(std::string key_, std::string value_, std::string why_);
  std::string key, value, why;
};

// The restitution formulas of each contact law: engine/restitution.hpp.

// When a key enters a job's identity (study/identity.cpp hashes the keys kept).
enum class IdentityRule {
  always,
  scene,           // a generated scene's keys: not with a start file (N and the box come from it)
  unless_gamma_n,  // eps: not when gamma_n is given (gamma_n wins, eps has no effect)
  unless_default,  // added after the first schema: only off its default, so older jobs keep their ids
};

// One known key: a row of the parameter table.
struct ParamInfo {
  std::string_view name;
  std::string_view type;  // "int", "number", "string", "bool"
  std::string_view help;
  std::string default_text;  // as `granstudy params` shows it
  IdentityRule identity = IdentityRule::always;
};
const std::vector<ParamInfo>& param_table();
bool is_param_key(std::string_view key);
// "unknown parameter (did you mean kn?)": the reason for a key not in the table.
std::string unknown_parameter_why(std::string_view key);

// Set one key from text ("KEY=VALUE" from the command line). Throws ParamError.
void set_param(SimParams& p, std::string_view key, std::string_view value);
// Set one key from a JSON value (study files). Throws ParamError.
void set_param_json(SimParams& p, std::string_view key, const nlohmann::json& value);
// Cross-key checks (box large enough, etc.). Throws ParamError.
void validate(const SimParams& p);

// A job of the protocol (pour and settle) must be able to settle within its
// step budget: max_steps dt at least pour_time (docs/model.md "Stopping").
// Checked for every job of a study and by `simulate`; a run cut short on
// purpose (`simulate --steps`, tests) skips it. Throws ParamError.
void validate_budget(const SimParams& p);

// How long the top of the generated slab falls to the bed, sqrt(2 h / g) in
// sqrt(d/g): the least time a pour takes (0 with a start file or without
// gravity).
double pour_time(const SimParams& p);

// Every key with its value; gamma_n is null when derived from eps, gamma_t
// null when it is Hertz's default (Hooke's default is written as its value, 0,
// as before that default depended on the law: every Hooke job keeps its identity).
nlohmann::json params_to_json(const SimParams& p);
// The same values one key at a time, in the parameter table's order, without
// building the object (job identities of 10^5-job studies).
void for_each_param_value(const SimParams& p, const std::function<void(std::string_view, const nlohmann::json&)>& f);
// The keys of the identity (each row's IdentityRule), with their values, in
// table order: what study/identity.cpp hashes.
bool in_identity(const ParamInfo& info, const SimParams& p);
void for_each_identity_value(const SimParams& p,
                             const std::function<void(std::string_view, const nlohmann::json&)>& f);
// And back (a job's stored params_json); throws ParamError for a bad key or value.
SimParams params_from_json(const nlohmann::json& j);


}  // namespace granstudy
