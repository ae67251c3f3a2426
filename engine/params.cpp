#include "engine/params.hpp"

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

// One parameter: its name and help, how it is read (text or JSON, range-checked)
// and how it is written back (params_to_json): the one place a key is defined.
struct Entry {
  ParamInfo info;
  Setter set;
  Getter get;
};

const std::vector<Entry>& entries() {
  // Built once and never modified: immutable, so safe to share between engines.
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    auto number = [&](std::string_view name, std::string_view help, double SimParams::*field,
                      std::function<bool(double)> ok, const char* why) {
      t.push_back({{name, "number", help},
                   [=](SimParams& p, std::string_view k, const RawValue& v) {
                     const double x = as_number(k, v);
                     require(ok(x), k, v, why);
                     p.*field = x;
                   },
                   [=](const SimParams& p) { return nlohmann::json(p.*field); }});
    };
    auto integer = [&](std::string_view name, std::string_view help, std::int64_t SimParams::*field,
                       std::int64_t lo, std::int64_t hi, const char* why) {
      t.push_back({{name, "int", help},
                   [=](SimParams& p, std::string_view k, const RawValue& v) {
                     const std::int64_t x = as_int(k, v);
                     require(x >= lo && x <= hi, k, v, why);
                     p.*field = x;
                   },
                   [=](const SimParams& p) { return nlohmann::json(p.*field); }});
    };
    integer("N", "number of mobile grains (default 5000; from the file with a start file)", &SimParams::N, 1,
            10'000'000, "must be between 1 and 10^7");
    number("Lx", "periodic box length in x, d (default 10)", &SimParams::Lx, [](double x) { return x > 0; },
           "must be > 0");
    number("Ly", "periodic box length in y, d (default 10)", &SimParams::Ly, [](double x) { return x > 0; },
           "must be > 0");
    number("phi_i", "initial packing fraction of the poured slab (default 0.13), 0 < phi_i < 0.35",
           &SimParams::phi_i, [](double x) { return x > 0 && x < 0.35; },
           "must satisfy 0 < phi_i < 0.35 (random sequential addition jams near 0.38)");
    t.push_back({{"seed", "int", "random seed of bed, grains and initial velocities (default 1)"},
                 [](SimParams& p, std::string_view k, const RawValue& v) {
                   const std::int64_t x = as_int(k, v);
                   require(x >= 0, k, v, "must be >= 0");
                   p.seed = static_cast<std::uint64_t>(x);
                 },
                 [](const SimParams& p) { return nlohmann::json(p.seed); }});
    number("init_ke", "mean initial kinetic energy per grain, mgd (default 0)", &SimParams::init_ke,
           [](double x) { return x >= 0 && x <= 1e6; },
           "must be between 0 and 1e6 (a grain at 1e300 flies 1e146 d a step: no pile, memory grows)");
    t.push_back({{"bed", "bool", "rough bed of fixed spheres at z = 0 (default true)"},
                 [](SimParams& p, std::string_view k, const RawValue& v) { p.bed = as_bool(k, v); },
                 [](const SimParams& p) { return nlohmann::json(p.bed); }});
    number("gravity", "gravitational acceleration, g (default 1)", &SimParams::gravity,
           [](double x) { return x >= 0 && x <= 1e6; }, "must be between 0 and 1e6");
    t.push_back({{"start", "string", "LAMMPS data file to start from (atom_style sphere; type 2 = bed)"},
                 [](SimParams& p, std::string_view k, const RawValue& v) { p.start = as_string(k, v); },
                 [](const SimParams& p) { return nlohmann::json(p.start); }});
    t.push_back({{"contact", "string", "contact law: hooke or hertz (default hooke)"},
                 [](SimParams& p, std::string_view k, const RawValue& v) {
                   const std::string s = as_string(k, v);
                   if (s == "hooke") p.contact = ContactLaw::hooke;
                   else if (s == "hertz") p.contact = ContactLaw::hertz;
                   else throw ParamError(std::string(k), v.text, "must be hooke or hertz");
                 },
                 [](const SimParams& p) { return nlohmann::json(std::string(to_string(p.contact))); }});
    number("kn", "normal stiffness k_n, mg/d (default 2e5)", &SimParams::kn, [](double x) { return x > 0; },
           "must be > 0");
    number("kt_ratio", "k_t / k_n (default 2/7)", &SimParams::kt_ratio, [](double x) { return x >= 0; },
           "must be >= 0");
    number("eps", "coefficient of restitution (default 0.88); gamma_n, if given, wins", &SimParams::eps,
           [](double x) { return x > 0 && x <= 1; }, "must be in (0, 1]");
    t.push_back({{"gamma_n", "number", "normal damping gamma_n (default: derived from eps); wins over eps"},
                 derived_or_number(&SimParams::gamma_n),
                 [](const SimParams& p) {
                   return p.gamma_n >= 0.0 ? nlohmann::json(p.gamma_n) : nlohmann::json(nullptr);
                 }});
    t.push_back({{"gamma_t", "number",
                  "tangential damping gamma_t (default: 0 for hooke, the paper's; gamma_n sqrt(kt_ratio) for hertz)"},
                 derived_or_number(&SimParams::gamma_t),
                 [](const SimParams& p) {
                   if (p.gamma_t >= 0.0) return nlohmann::json(p.gamma_t);
                   return p.contact == ContactLaw::hooke ? nlohmann::json(0.0) : nlohmann::json(nullptr);
                 }});
    number("mu", "Coulomb friction coefficient (default 0.5); 0 selects the frictionless fast path",
           &SimParams::mu, [](double x) { return x >= 0; }, "must be >= 0");
    number("dt_factor", "time step dt = dt_factor * sqrt(m/k_n); for Hertz dt_factor * (m/k_n)^(2/5), d = g = 1 (default 0.05)", &SimParams::dt_factor,
           [](double x) { return x > 0 && x <= 0.5; }, "must be in (0, 0.5]");
    number("ke_stop", "stop when kinetic energy per grain < ke_stop, mgd (default 1e-8)",
           &SimParams::ke_stop, [](double x) { return x > 0; }, "must be > 0");
    integer("max_steps", "give up (not converged) after this many steps (default 1e8)", &SimParams::max_steps,
            1, 1'000'000'000'000'000, "must be between 1 and 10^15");
    integer("ke_check_every", "steps between kinetic-energy checks (default 1000)",
            &SimParams::ke_check_every, 1, 100'000'000, "must be between 1 and 10^8");
    number("stall_time",
           "end a job as stalled when KE per grain has not fallen below 0.9 x its lowest value for this "
           "long, sqrt(d/g) (default 100; 0: never)",
           &SimParams::stall_time, [](double x) { return x >= 0; }, "must be >= 0");
    number("skin", "Verlet list skin, d (default 0.1)", &SimParams::skin,
           [](double x) { return x > 0 && x <= 1; }, "must be in (0, 1]");
    t.push_back({{"fast_path", "bool", "with mu = 0, skip history, torque and rotation (default true)"},
                 [](SimParams& p, std::string_view k, const RawValue& v) { p.fast_path = as_bool(k, v); },
                 [](const SimParams& p) { return nlohmann::json(p.fast_path); }});
    number("bulk_bottom", "bulk region starts this far above the bed plane, d (default 4)",
           &SimParams::bulk_bottom, [](double x) { return x >= 0; }, "must be >= 0");
    number("bulk_top", "bulk region ends this far below the free surface, d (default 4)",
           &SimParams::bulk_top, [](double x) { return x >= 0; }, "must be >= 0");
    return t;
  }();
  return table;
}

const Entry* find_entry(std::string_view key) {
  for (const auto& e : entries())
    if (e.info.name == key) return &e;
  return nullptr;
}

}  // namespace

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const auto& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

bool is_param_key(std::string_view key) { return find_entry(key) != nullptr; }

namespace {
// Levenshtein distance, case-insensitive (keys are short: O(|a| |b|) is nothing).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string closest_name(std::string_view word, const std::vector<std::string_view>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;  // at most ~a third of the word wrong
  for (const auto n : names)
    if (const std::size_t d = edit_distance(word, n); d < best_d) best_d = d, best = std::string(n);
  return best;
}

std::string unknown_parameter_why(std::string_view key) {
  std::vector<std::string_view> names;
  for (const auto& e : entries()) names.push_back(e.info.name);
  const std::string near = closest_name(key, names);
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
