#include "engine/params.hpp"

#include "common/names.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <functional>
#include <limits>
#include <vector>

namespace granstudy {

ParamError::ParamError(std::string key_, std::string value_, std::string why_)
    : std::runtime_error("parameter " + key_ + "=" + value_ + ": " + why_),
      key(std::move(key_)), value(std::move(value_)), why(std::move(why_)) {}

double SimParams::gamma_n_effective() const {
  if (gamma_n >= 0.0) return gamma_n;
  return contact == ContactLaw::hertz ? hertz_gamma_n_from_eps(kn, eps) : gamma_n_from_eps(kn, eps);
}

double SimParams::gamma_t_effective() const {
  if (gamma_t >= 0.0) return gamma_t;
  // Hertz: gamma_t / gamma_n = sqrt(k_t / k_n), the same damping ratio for the
  // tangential spring as for the normal one (docs/model.md "Contact law").
  return contact == ContactLaw::hertz ? gamma_n_effective() * std::sqrt(kt_ratio) : 0.0;
}

// The time scale of one contact (docs/model.md "Restitution, collision time,
// time step"): Hooke's sqrt(m/k_n); Hertz's (m/(k_n sqrt(d)))^(2/5) (d/g)^(1/10),
// the length of a Hertz collision of two grains at impact speed sqrt(gd) over
// its dimensionless duration (~3.2), which sqrt(m/k_n) would underrate ~3x.
std::int64_t SimParams::flow_steps() const {
  return flow_time > 0.0 ? static_cast<std::int64_t>(std::ceil(flow_time / dt())) : 0;
}

double SimParams::dt() const {
  return dt_factor * (contact == ContactLaw::hertz ? std::pow(kn, -0.4) : std::sqrt(1.0 / kn));
}

std::string_view to_string(ContactLaw law) { return law == ContactLaw::hooke ? "hooke" : "hertz"; }

namespace {

// A parsed value, from text or JSON, before it is range-checked.
struct RawValue {
  std::string text;       // for error messages
  const nlohmann::json* json = nullptr;
};

double as_number(std::string_view key, const RawValue& v) {
  if (v.json) {
    if (!v.json->is_number()) throw ParamError(std::string(key), v.text, "expected a number");
    return v.json->get<double>();
  }
  double x = 0.0;
  const char* b = v.text.data();
  const char* e = b + v.text.size();
  auto [ptr, ec] = std::from_chars(b, e, x);
  if (ec != std::errc() || ptr != e) throw ParamError(std::string(key), v.text, "expected a number");
  if (!std::isfinite(x)) throw ParamError(std::string(key), v.text, "must be finite");
  return x;
}

std::int64_t as_int(std::string_view key, const RawValue& v) {
  if (v.json && v.json->is_number_integer()) return v.json->get<std::int64_t>();
  const double x = as_number(key, v);
  if (x != std::floor(x) || std::fabs(x) > 9.0e15)
    throw ParamError(std::string(key), v.text, "expected an integer");
  return static_cast<std::int64_t>(x);
}

std::string as_string(std::string_view key, const RawValue& v) {
  if (v.json) {
    if (!v.json->is_string()) throw ParamError(std::string(key), v.text, "expected a string");
    return v.json->get<std::string>();
  }
  return v.text;
}

bool as_bool(std::string_view key, const RawValue& v) {
  if (v.json && v.json->is_boolean()) return v.json->get<bool>();
  if (v.json && v.json->is_number_integer()) {
    auto i = v.json->get<std::int64_t>();
    if (i == 0 || i == 1) return i == 1;
  }
  if (!v.json) {
    if (v.text == "1" || v.text == "true") return true;
    if (v.text == "0" || v.text == "false") return false;
  }
  throw ParamError(std::string(key), v.text, "expected true/false or 1/0");
}

void require(bool ok, std::string_view key, const RawValue& v, const char* why) {
  if (!ok) throw ParamError(std::string(key), v.text, why);
}

using Setter = std::function<void(SimParams&, std::string_view, const RawValue&)>;
using Getter = std::function<nlohmann::json(const SimParams&)>;

// A damping rate that may be left to be derived: JSON null means
// -1, "derive it" (gamma_n from eps, gamma_t from the contact law);
// otherwise a number >= 0.
Setter derived_or_number(double SimParams::*field) {
  return [field](SimParams& p, std::string_view k, const RawValue& v) {
    if (v.json && v.json->is_null()) {
      p.*field = -1.0;
      return;
    }
    const double x = as_number(k, v);
    require(x >= 0, k, v, "must be >= 0");
    p.*field = x;
  };
}

// One parameter: its name, type, default, help and identity rule, how it is
// read (text or JSON, range-checked) and written back (params_to_json): the
// one place a key is defined. SimParams' defaults are the rows' (SimParams()).
struct Entry {
  ParamInfo info;
  Setter set;
  Getter get;
  std::function<void(SimParams&)> reset;  // set the field to its default
};

// "%g" of a default, for `granstudy params` ("2e+05" as 200000, 1e-08 as 1e-08).
std::string shown(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

class TableBuilder {
 public:
  std::vector<Entry> rows;

  // A real number with a range check. `show` overrides how the default reads.
  void number(std::string_view name, double SimParams::*field, double def, std::string_view help,
              std::function<bool(double)> ok, const char* why, IdentityRule rule = IdentityRule::always,
              std::string show = {}) {
    rows.push_back({{name, "number", help, show.empty() ? shown(def) : show, rule},
                    [=](SimParams& p, std::string_view k, const RawValue& v) {
                      const double x = as_number(k, v);
                      require(ok(x), k, v, why);
                      p.*field = x;
                    },
                    [=](const SimParams& p) { return nlohmann::json(p.*field); },
                    [=](SimParams& p) { p.*field = def; }});
  }
  template <class Int>
  void integer(std::string_view name, Int SimParams::*field, Int def, std::string_view help, std::int64_t lo,
               std::int64_t hi, const char* why, IdentityRule rule = IdentityRule::always, std::string show = {}) {
    rows.push_back({{name, "int", help, show.empty() ? std::to_string(def) : show, rule},
                    [=](SimParams& p, std::string_view k, const RawValue& v) {
                      const std::int64_t x = as_int(k, v);
                      require(x >= lo && x <= hi, k, v, why);
                      p.*field = static_cast<Int>(x);
                    },
                    [=](const SimParams& p) { return nlohmann::json(p.*field); },
                    [=](SimParams& p) { p.*field = def; }});
  }
  void boolean(std::string_view name, bool SimParams::*field, bool def, std::string_view help,
               IdentityRule rule = IdentityRule::always) {
    rows.push_back({{name, "bool", help, def ? "true" : "false", rule},
                    [=](SimParams& p, std::string_view k, const RawValue& v) { p.*field = as_bool(k, v); },
                    [=](const SimParams& p) { return nlohmann::json(p.*field); },
                    [=](SimParams& p) { p.*field = def; }});
  }
  // A damping rate that may be left to be derived (default -1: "derive it").
  void derived(std::string_view name, double SimParams::*field, std::string_view help, std::string show, Getter get) {
    rows.push_back({{name, "number", help, std::move(show), IdentityRule::always}, derived_or_number(field),
                    std::move(get), [=](SimParams& p) { p.*field = -1.0; }});
  }
  void other(Entry e) { rows.push_back(std::move(e)); }
};

const std::vector<Entry>& entries() {
  // Built once and never modified: immutable, so safe to share between engines.
  static const std::vector<Entry> table = [] {
    using R = IdentityRule;
    TableBuilder t;
    auto positive = [](double x) { return x > 0; };
    auto non_negative = [](double x) { return x >= 0; };
    // Scene (docs/model.md "Scene").
    t.integer<std::int64_t>("N", &SimParams::N, 5000, "number of mobile grains (from the file with a start file)", 1,
                            10'000'000, "must be between 1 and 10^7", R::scene);
    t.number("Lx", &SimParams::Lx, 10.0, "periodic box length in x, d", positive, "must be > 0", R::scene);
    t.number("Ly", &SimParams::Ly, 10.0, "periodic box length in y, d", positive, "must be > 0", R::scene);
    t.number("phi_i", &SimParams::phi_i, 0.13, "initial packing fraction of the poured slab, 0 < phi_i < 0.35",
             [](double x) { return x > 0 && x < 0.35; },
             "must satisfy 0 < phi_i < 0.35 (random sequential addition jams near 0.38)", R::scene);
    t.integer<std::uint64_t>("seed", &SimParams::seed, 1, "random seed of bed, grains and initial velocities", 0,
                             std::numeric_limits<std::int64_t>::max(), "must be >= 0");
    t.number("init_ke", &SimParams::init_ke, 0.0, "mean initial kinetic energy per grain, mgd",
             [](double x) { return x >= 0 && x <= 1e6; },
             "must be between 0 and 1e6 (a grain at 1e300 flies 1e146 d a step: no pile, memory grows)", R::scene);
    t.boolean("bed", &SimParams::bed, true, "rough bed of fixed spheres at z = 0", R::scene);
    t.number("gravity", &SimParams::gravity, 1.0, "gravitational acceleration, g",
             [](double x) { return x >= 0 && x <= 1e6; }, "must be between 0 and 1e6");
    // The flow-arrest protocol (docs/model.md "Flow arrest"); new keys, so
    // out of the identity at their defaults.
    auto angle = [](double x) { return x >= 0 && x < 90; };
    t.number("tilt", &SimParams::tilt, 0.0,
             "incline: gravity tilted by this angle from -z towards +x, degrees (after flow_time, if any)", angle,
             "must satisfy 0 <= tilt < 90", R::unless_default);
    t.number("flow_tilt", &SimParams::flow_tilt, 0.0,
             "the incline of the flow stage, degrees: the pile flows down it for flow_time, then stops at tilt",
             angle, "must satisfy 0 <= flow_tilt < 90", R::unless_default);
    t.number("flow_time", &SimParams::flow_time, 0.0,
             "duration of the flow stage at flow_tilt, sqrt(d/g); ke_stop and the stall rule wait for its end "
             "(0: no flow stage)",
             [](double x) { return x >= 0 && x <= 1e9; }, "must be between 0 and 1e9", R::unless_default);
    t.other({{"start", "string", "LAMMPS data file to start from (atom_style sphere; type 2 = bed); its content, not "
                                 "its path, enters the identity",
              "none", R::always},
             [](SimParams& p, std::string_view k, const RawValue& v) { p.start = as_string(k, v); },
             [](const SimParams& p) { return nlohmann::json(p.start); }, [](SimParams& p) { p.start.clear(); }});
    // Contact law (docs/model.md "Contact law").
    t.other({{"contact", "string", "contact law: hooke or hertz", "hooke", R::always},
             [](SimParams& p, std::string_view k, const RawValue& v) {
               const std::string s = as_string(k, v);
               if (s == "hooke") p.contact = ContactLaw::hooke;
               else if (s == "hertz") p.contact = ContactLaw::hertz;
               else throw ParamError(std::string(k), v.text, "must be hooke or hertz");
             },
             [](const SimParams& p) { return nlohmann::json(std::string(to_string(p.contact))); },
             [](SimParams& p) { p.contact = ContactLaw::hooke; }});
    t.number("kn", &SimParams::kn, 2e5, "normal stiffness k_n, mg/d", positive, "must be > 0");
    t.number("kt_ratio", &SimParams::kt_ratio, 2.0 / 7.0, "k_t / k_n", non_negative, "must be >= 0", R::always,
             "2/7");
    t.number("eps", &SimParams::eps, 0.88, "coefficient of restitution; gamma_n, if given, wins",
             [](double x) { return x > 0 && x <= 1; }, "must be in (0, 1]", R::unless_gamma_n);
    t.derived("gamma_n", &SimParams::gamma_n, "normal damping gamma_n; wins over eps", "derived from eps",
              [](const SimParams& p) { return p.gamma_n >= 0.0 ? nlohmann::json(p.gamma_n) : nlohmann::json(nullptr); });
    t.derived("gamma_t", &SimParams::gamma_t, "tangential damping gamma_t",
              "0 for hooke (the paper's), gamma_n sqrt(kt_ratio) for hertz", [](const SimParams& p) {
                if (p.gamma_t >= 0.0) return nlohmann::json(p.gamma_t);
                return p.contact == ContactLaw::hooke ? nlohmann::json(0.0) : nlohmann::json(nullptr);
              });
    t.number("mu", &SimParams::mu, 0.5, "Coulomb friction coefficient; 0 (with fast_path) has no tangential forces",
             non_negative, "must be >= 0");
    // Integration and stopping (docs/model.md "Restitution ..." and "Stopping").
    t.number("dt_factor", &SimParams::dt_factor, 0.05,
             "time step dt = dt_factor * sqrt(m/k_n); for Hertz dt_factor * (m/k_n)^(2/5), d = g = 1",
             [](double x) { return x > 0 && x <= 0.5; }, "must be in (0, 0.5]");
    t.number("ke_stop", &SimParams::ke_stop, 1e-8, "stop when kinetic energy per grain < ke_stop, mgd (after the pour)",
             positive, "must be > 0");
    t.integer<std::int64_t>("max_steps", &SimParams::max_steps, 100'000'000,
                            "give up (not converged) after this many steps", 1, 1'000'000'000'000'000,
                            "must be between 1 and 10^15", R::always, "1e8");
    t.integer<std::int64_t>("ke_check_every", &SimParams::ke_check_every, 1000, "steps between kinetic-energy checks",
                            1, 100'000'000, "must be between 1 and 10^8");
    // stall_time came after the first schema: at its default it stays out of
    // the identity, so that every job of an older database keeps its id.
    t.number("stall_time", &SimParams::stall_time, 100.0,
             "end a job as stalled when KE per grain has not fallen below 0.9 x its lowest value for this long, "
             "sqrt(d/g) (0: never)",
             non_negative, "must be >= 0", R::unless_default);
    t.number("skin", &SimParams::skin, 0.1, "Verlet list skin, d", [](double x) { return x > 0 && x <= 1; },
             "must be in (0, 1]");
    t.boolean("fast_path", &SimParams::fast_path, true,
              "with mu = 0, no tangential forces: no history, torque or rotation (false: the general path)");
    // Measurement (docs/model.md "What is measured").
    t.number("bulk_bottom", &SimParams::bulk_bottom, 4.0, "bulk region starts this far above the bed plane, d",
             non_negative, "must be >= 0");
    t.number("bulk_top", &SimParams::bulk_top, 4.0, "bulk region ends this far below the free surface, d",
             non_negative, "must be >= 0");
    return t.rows;
  }();
  return table;
}

const Entry* find_entry(std::string_view key) {
  for (const auto& e : entries())
    if (e.info.name == key) return &e;
  return nullptr;
}

}  // namespace

SimParams::SimParams() {
  for (const auto& e : entries()) e.reset(*this);
}

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const auto& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

bool is_param_key(std::string_view key) { return find_entry(key) != nullptr; }

std::string unknown_parameter_why(std::string_view key) {
  std::vector<std::string_view> names;
  for (const auto& e : entries()) names.push_back(e.info.name);
  const std::string near = common::closest_name(key, names);
  return near.empty() ? "unknown parameter (`granstudy params` lists them)"
                      : "unknown parameter (did you mean " + near + "?)";
}

void set_param(SimParams& p, std::string_view key, std::string_view value) {
  const Entry* e = find_entry(key);
  if (!e) throw ParamError(std::string(key), std::string(value), unknown_parameter_why(key));
  e->set(p, key, RawValue{std::string(value), nullptr});
}

void set_param_json(SimParams& p, std::string_view key, const nlohmann::json& value) {
  const Entry* e = find_entry(key);
  if (!e) throw ParamError(std::string(key), value.dump(), unknown_parameter_why(key));
  e->set(p, key, RawValue{value.dump(), &value});
}

namespace {
// Limits of what a machine can hold (validate).
constexpr double kMaxBedArea = 1e6;     // d^2
constexpr double kMaxSlabVolume = 1e8;  // d^3

// A number as %g writes it, for messages.
std::string fmt_g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}
}  // namespace

void validate(const SimParams& p) {
  // The cell grid needs at least three cells per periodic direction so that
  // each pair is found once; a cell is one diameter plus the skin.
  if (p.start.empty()) {
    const double min_box = 3.0 * (1.0 + p.skin);
    if (p.Lx < min_box)
      throw ParamError("Lx", std::to_string(p.Lx), "box too small: need Lx >= 3 (d + skin) = " + std::to_string(min_box));
    if (p.Ly < min_box)
      throw ParamError("Ly", std::to_string(p.Ly), "box too small: need Ly >= 3 (d + skin) = " + std::to_string(min_box));
  }
  if (p.gamma_n >= 0.0 && p.gamma_n * p.gamma_n / 4.0 >= 2.0 * p.kn)
    throw ParamError("gamma_n", std::to_string(p.gamma_n), "overdamped: need gamma_n^2/4 < 2 k_n/m");
  if (p.start.empty()) {
    // Sizes whose memory would not fit a machine: refused here, not as
    // std::bad_alloc once the job runs. The bed holds ~1.2 spheres per d^2;
    // the pour's placement grid one cell per d^3 of the slab.
    if (!(p.Lx * p.Ly <= kMaxBedArea))
      throw ParamError("Lx", fmt_g(p.Lx), "box too large: Lx Ly = " + fmt_g(p.Lx * p.Ly) +
                                               " d^2, at most 1e6 d^2 (the bed alone would need over 10^6 spheres)");
    const double slab_volume = static_cast<double>(p.N) * (std::numbers::pi / 6.0) / p.phi_i;
    if (!(slab_volume <= kMaxSlabVolume))
      throw ParamError("phi_i", fmt_g(p.phi_i), "the poured slab N (pi/6) / phi_i = " + fmt_g(slab_volume) +
                                                    " d^3 is over 1e8 d^3: raise phi_i or lower N");
  }
}

void validate_budget(const SimParams& p) {
  if (p.flow_time > 0.0 && !(static_cast<double>(p.flow_steps()) < static_cast<double>(p.max_steps)))
    throw ParamError("max_steps", std::to_string(p.max_steps),
                     "the flow stage alone takes " + std::to_string(p.flow_steps()) + " steps (flow_time = " +
                         fmt_g(p.flow_time) + "): raise max_steps");
  // The pour must be able to finish within the step budget (docs/model.md
  // "Stopping"): the top of the slab falls to the bed in sqrt(2 h / g).
  if (const double t_fall = pour_time(p); t_fall > 0.0) {
    const double steps_needed = std::ceil(t_fall / p.dt());
    if (!(steps_needed <= static_cast<double>(p.max_steps)))
      throw ParamError("max_steps", std::to_string(p.max_steps),
                       "the pour cannot finish: the top of the slab falls for " + fmt_g(t_fall) +
                           " sqrt(d/g), " + fmt_g(steps_needed) + " steps of dt = " + fmt_g(p.dt()) + " (kn = " +
                           fmt_g(p.kn) + ", dt_factor = " + fmt_g(p.dt_factor) + "); raise max_steps or lower kn");
  }
}

double pour_time(const SimParams& p) {
  if (!p.start.empty() || !(p.gravity > 0.0)) return 0.0;
  const double slab_height = static_cast<double>(p.N) * (std::numbers::pi / 6.0) / (p.phi_i * p.Lx * p.Ly);
  const double top = (p.bed ? 0.5 : 0.0) + slab_height;
  return std::sqrt(2.0 * top / p.gravity);
}

void for_each_param_value(const SimParams& p, const std::function<void(std::string_view, const nlohmann::json&)>& f) {
  for (const auto& e : entries()) f(e.info.name, e.get(p));
}

bool in_identity(const ParamInfo& info, const SimParams& p) {
  switch (info.identity) {
    case IdentityRule::always: return true;
    case IdentityRule::scene: return p.start.empty();
    case IdentityRule::unless_gamma_n: return p.gamma_n < 0.0;
    case IdentityRule::unless_default: {
      const Entry* e = find_entry(info.name);
      return e->get(p) != e->get(SimParams{});
    }
  }
  return true;
}

void for_each_identity_value(const SimParams& p,
                             const std::function<void(std::string_view, const nlohmann::json&)>& f) {
  for (const auto& e : entries())
    if (in_identity(e.info, p)) f(e.info.name, e.get(p));
}

nlohmann::json params_to_json(const SimParams& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries()) j[std::string(e.info.name)] = e.get(p);
  return j;
}

SimParams params_from_json(const nlohmann::json& j) {
  SimParams p;
  for (const auto& [k, v] : j.items()) set_param_json(p, k, v);
  return p;
}

}  // namespace granstudy
