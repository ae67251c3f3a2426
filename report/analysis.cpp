#include "report/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "figures/fit.hpp"

namespace granstudy::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double pz_sum(const Job& j, const std::function<double(double z, double p)>& f) {
  const auto it = j.distributions.find("P_z");
  if (it == j.distributions.end()) return kNaN;
  double s = 0;
  for (const Bin& b : it->second) s += f(0.5 * (b.lo + b.hi), b.value);
  return s;
}

double max_in(const std::vector<double>& x, const std::vector<double>& y, double lo, double hi, double* where,
              bool* interior) {
  double best = -1;
  std::size_t at = 0, first = x.size(), last = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= lo && x[i] <= hi) {
      first = std::min(first, i);
      last = i;
      if (y[i] > best) best = y[i], at = i;
    }
  if (where) *where = first < x.size() ? x[at] : kNaN;
  if (interior) *interior = first < x.size() && at > first && at < last;
  return best;
}

// Weighted line y = a + b x with the covariance of (a, b), the errors taken
// as given and scaled up by chi2/dof when the points scatter more.
struct Line {
  double a = 0, b = 0, var_a = 0, var_b = 0, cov_ab = 0;
};
Line weighted_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& e) {
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = e[i] > 0 && std::isfinite(e[i]) ? 1 / (e[i] * e[i]) : 1.0;
    S += w, Sx += w * x[i], Sy += w * y[i], Sxx += w * x[i] * x[i], Sxy += w * x[i] * y[i];
  }
  const double det = S * Sxx - Sx * Sx;
  Line l;
  l.a = (Sxx * Sy - Sx * Sxy) / det;
  l.b = (S * Sxy - Sx * Sy) / det;
  double chi2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = e[i] > 0 && std::isfinite(e[i]) ? 1 / (e[i] * e[i]) : 1.0, r = y[i] - l.a - l.b * x[i];
    chi2 += w * r * r;
  }
  const double scale = x.size() > 2 ? std::max(1.0, chi2 / static_cast<double>(x.size() - 2)) : 1.0;
  l.var_a = Sxx / det * scale;
  l.var_b = S / det * scale;
  l.cov_ab = -Sx / det * scale;
  return l;
}

// The points of a selection with two seeds or more, keyed by `key`, with the
// weights' errors: pooled over the series or each point's own.
struct Series {
  std::vector<double> x, y, e, seeds;
  std::vector<const Job*> jobs;
};
Series series_of(const std::vector<const Job*>& jobs, const std::string& key, double (*value)(const Job&), bool pooled) {
  Series s;
  for (const auto& [x, p] : points_by(jobs, key, value)) {
    if (p.seeds() < 2) continue;
    s.x.push_back(x);
    s.y.push_back(p.mean);
    s.e.push_back(p.stderr_);
    s.seeds.push_back(p.seeds());
    s.jobs.insert(s.jobs.end(), p.jobs.begin(), p.jobs.end());
  }
  if (pooled) s.e = figures::pooled_seed_errors(s.e, s.seeds);
  return s;
}

std::string superscript(const std::string& digits) {
  static constexpr const char* kSup[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string o;
  for (char c : digits) o += c == '-' ? std::string("⁻") : std::string(kSup[c - '0']);
  return o;
}

}  // namespace

Where scene(const Where& extra) {
  Where w = {{"N", 5000},          {"Lx", 10.0},      {"Ly", 10.0},        {"phi_i", 0.13},     {"contact", "hooke"},
             {"init_ke", 0.0},     {"tilt", 0.0},     {"flow_tilt", 0.0},  {"flow_time", 0.0},  {"start", ""},
             {"dt_factor", 0.05},  {"bulk_bottom", 4.0}, {"bulk_top", 4.0}, {"gravity", 1.0},   {"bed", true},
             // (the defaults the speed-against-error study varies: its other settings are not the claims' jobs)
             {"skin", 0.1},        {"ke_check_every", 1000},
             // (and the stall rule's: a job watched longer, as the paper's scale's at 300, is another identity of
             // the same point, which at_scale reads as this; the Hertz claims name their 300)
             {"stall_time", 100.0}};
  for (const auto& [k, v] : extra.items()) w[k] = v;
  return w;
}

Where fig9_scene() {
  Where w = scene({{"mu", 0.5}, {"eps", 0.88}, {"kn", 2e5}, {"ke_stop", 1e-8}});
  w.erase("phi_i");
  return w;
}

std::string scale_of(const std::vector<const Job*>& jobs) {
  if (jobs.empty()) return "";
  std::set<int> n;
  std::set<std::string> boxes, studies;
  std::map<std::string, int> seeds_of;  // per point: the parameters without the seed
  std::map<std::string, std::vector<int>> stalled_of;  // per point: its stalled seeds
  double h = 0;
  for (const Job* j : jobs) {
    n.insert(j->n_mobile);
    boxes.insert(fmt_g(j->box_x) + " d × " + fmt_g(j->box_y) + " d");
    for (const auto& s : j->studies) studies.insert(s);
    const std::string point = without_seed(j->params).dump();
    ++seeds_of[point];
    if (!j->stalled_seeds.empty()) stalled_of[point] = j->stalled_seeds;
    h += j->surface_height;
  }
  std::size_t n_stalled = 0;
  for (const auto& [k, seeds] : stalled_of) n_stalled += seeds.size();
  int lo = 1 << 30, hi = 0;
  for (const auto& [k, c] : seeds_of) lo = std::min(lo, c), hi = std::max(hi, c);
  std::string o = "N = ";
  for (int v : n) o += (o.size() > 4 ? ", " : "") + std::to_string(v);
  o += " in ";
  for (const auto& b : boxes) o += (o.back() == ' ' ? "" : ", ") + b;
  char buf[64];
  std::snprintf(buf, sizeof buf, ", pile %.0f d, ", h / static_cast<double>(jobs.size()));
  o += buf;
  o += lo == hi ? std::to_string(lo) : std::to_string(lo) + "–" + std::to_string(hi);
  o += (hi == 1 ? " seed" : " seeds") + std::string(seeds_of.size() > 1 ? " a point" : "") + " (";
  std::string list;
  for (const auto& s : studies) list += (list.empty() ? "" : ", ") + s;
  o += list + ")";
  if (n_stalled > 0) {
    // The seeds that stalled are left out: a point's mean is over the seeds that settled.
    o += "; left out, stalled: " + std::to_string(n_stalled) + (n_stalled == 1 ? " job" : " jobs");
    if (stalled_of.size() == 1) {
      const auto& seeds = stalled_of.begin()->second;
      o += seeds.size() == 1 ? " (seed " : " (seeds ";
      for (std::size_t i = 0; i < seeds.size(); ++i) o += (i ? ", " : "") + std::to_string(seeds[i]);
      o += ")";
    } else {
      o += " in " + std::to_string(stalled_of.size()) + " points";
    }
  }
  std::size_t not_counted = 0;
  std::set<std::string> seen;
  for (const Job* j : jobs)
    if (seen.insert(without_seed(j->params).dump()).second) not_counted += j->seeds_not_counted.size();
  if (not_counted > 0)
    o += "; " + std::to_string(not_counted) + (not_counted == 1 ? " further seed" : " further seeds") +
         " done, beyond the plan: shown in the figures, not counted";
  return o + "; the paper: N = 20,000 in 20 d × 20 d, ~50 d";
}

double coordination_number(const Job& j) { return j.coordination_number; }
double phi_final(const Job& j) { return j.phi_final; }

double grains_with_two_contacts(const Job& j) {
  return pz_sum(j, [](double z, double p) { return std::abs(z - 2) < 0.25 ? p : 0.0; }) * j.n_bulk;
}

double share_z_at_least_8(const Job& j) {
  return pz_sum(j, [](double z, double p) { return z > 7.5 ? p : 0.0; });
}

double width_of_pz(const Job& j) {
  const double n = pz_sum(j, [](double, double p) { return p; });
  const double m = pz_sum(j, [](double z, double p) { return z * p; }) / n;
  return std::sqrt(pz_sum(j, [m](double z, double p) { return (z - m) * (z - m) * p; }) / n);
}

double g_at_root3_peak(const Job& j) {
  const auto it = j.distributions.find("g_r");
  if (it == j.distributions.end()) return kNaN;
  std::vector<double> x, y;
  for (const Bin& b : it->second) x.push_back(0.5 * (b.lo + b.hi)), y.push_back(b.value);
  return max_in(x, y, 1.65, 1.80, nullptr, nullptr);
}

double near_contact_alpha(const Job& j, double lo, double hi) {
  const auto it = j.distributions.find("g_near_contact");
  if (it == j.distributions.end()) return kNaN;
  std::vector<double> x, y;
  for (const Bin& b : it->second) {
    const double h = std::sqrt(b.lo * b.hi);
    if (h >= lo && h <= hi && b.value > 0) x.push_back(h), y.push_back(b.value);
  }
  if (x.size() < 3) return kNaN;
  return figures::fit_power_law(x, y).value[0];
}

Histogram mean_histogram(const std::vector<const Job*>& jobs, const std::string& kind) {
  Histogram h;
  std::size_t bins = std::numeric_limits<std::size_t>::max();
  for (const Job* j : jobs) {
    const auto it = j->distributions.find(kind);
    bins = std::min(bins, it == j->distributions.end() ? 0 : it->second.size());
  }
  if (jobs.empty() || bins == 0) return h;
  const auto& first = jobs.front()->distributions.at(kind);
  const double n = static_cast<double>(jobs.size());
  double contacts = 0;
  for (const Job* j : jobs) contacts += static_cast<double>(j->bulk_contacts);
  h.seeds = static_cast<int>(jobs.size());
  for (std::size_t b = 0; b < bins; ++b) {
    double s = 0, sq = 0;
    for (const Job* j : jobs) s += j->distributions.at(kind)[b].value;
    const double m = s / n;
    for (const Job* j : jobs) sq += std::pow(j->distributions.at(kind)[b].value - m, 2);
    h.x.push_back(0.5 * (first[b].lo + first[b].hi));
    h.mean.push_back(m);
    h.err.push_back(jobs.size() > 1 ? std::sqrt(sq / (n - 1) / n) : kNaN);
    h.counting_err.push_back(contacts > 0 ? std::sqrt(std::clamp(m, 0.0, 1.0) * (1 - std::clamp(m, 0.0, 1.0)) / contacts) : 0.0);
  }
  return h;
}

SplitPeak split_second_peak(const std::vector<const Job*>& jobs) {
  const Histogram h = mean_histogram(jobs, "g_r");
  SplitPeak s;
  bool a = false, b = false;
  max_in(h.x, h.mean, 1.65, 1.80, &s.r1, &a);
  max_in(h.x, h.mean, 1.93, 2.07, &s.r2, &b);
  s.both = a && b;
  return s;
}

std::optional<Approach> hard_sphere_approach(const Data& d, double mu, double eps, bool pooled) {
  const Series s = series_of(select(d, scene({{"mu", mu}, {"eps", eps}})), "kn", coordination_number, pooled);
  if (s.x.size() < 4) return std::nullopt;
  Approach a;
  for (std::size_t i = 0; i < s.x.size(); ++i) a.pts.push_back({s.x[i], s.y[i], s.e[i]});
  const figures::Fit f = figures::fit_hard_sphere_approach(s.x, s.y, s.e);
  const figures::ExponentInterval pi = figures::hard_sphere_exponent_interval(s.x, s.y, s.e);
  a.z_inf = f.value[0];
  a.a = f.value[1];
  a.alpha = f.value[2];
  a.z_inf_err = f.error[0];
  a.alpha_err = f.error[2];
  a.alpha_lo = pi.lo;
  a.alpha_hi = pi.hi;
  a.bounded_lo = pi.bounded_lo;
  a.bounded_hi = pi.bounded_hi;
  a.constrained = pi.bounded_lo && pi.bounded_hi && f.covariance.size() == 9 && std::isfinite(a.z_inf_err);
  if (f.covariance.size() == 9) a.cov_z_alpha = {f.covariance[0], f.covariance[2], f.covariance[6], f.covariance[8]};
  a.paper_curve_chi2 = figures::hard_sphere_chi2(s.x, s.y, s.e, 6.01, 0.498, &a.paper_curve_a);
  a.delta_chi2_quarter = figures::hard_sphere_profile_chi2(s.x, s.y, s.e, 0.25) - pi.chi2_min;
  a.k_max = s.x.back();
  a.points = static_cast<int>(s.x.size());
  a.scale = scale_of(s.jobs);
  a.jobs = s.jobs;
  return a;
}

std::optional<PhiFit> packing_against_phi_i(const Data& d, bool pooled) {
  const Series s = series_of(select(d, fig9_scene()), "phi_i", phi_final, pooled);
  if (s.x.size() < 4) return std::nullopt;
  PhiFit p;
  for (std::size_t i = 0; i < s.x.size(); ++i) p.pts.push_back({s.x[i], s.y[i], s.e[i]});
  const figures::Fit f = figures::fit_exp_decay(s.x, s.y, s.e);
  p.A = f.value[0], p.B = f.value[1], p.C = f.value[2];
  p.A_err = f.error[0], p.B_err = f.error[1], p.C_err = f.error[2];
  p.cov = f.covariance.size() == 9 ? f.covariance : std::vector<double>(9, kNaN);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const double paper = 0.5778 + 0.0567 * std::exp(-4.3 * s.x[i]), w = s.e[i] > 0 ? s.e[i] : 1.0;
    p.paper_curve_chi2 += std::pow((s.y[i] - paper) / w, 2);
    p.largest_gap = std::max(p.largest_gap, std::abs(s.y[i] - paper));
  }
  p.points = static_cast<int>(s.x.size());
  p.scale = scale_of(s.jobs);
  return p;
}

std::optional<Extrapolation> z_extrapolated_to_phi_f(const Data& d, bool densest_half) {
  const auto fit = packing_against_phi_i(d, true);
  if (!fit) return std::nullopt;
  Series s = series_of(select(d, fig9_scene()), "phi_i", coordination_number, true);
  if (densest_half) {
    const std::size_t from = s.x.size() / 2;
    s.x.erase(s.x.begin(), s.x.begin() + static_cast<long>(from));
    s.y.erase(s.y.begin(), s.y.begin() + static_cast<long>(from));
    s.e.erase(s.e.begin(), s.e.begin() + static_cast<long>(from));
  }
  if (s.x.size() < 3) return std::nullopt;
  const Line l = weighted_line(s.x, s.y, s.e);
  // φ* = A + B exp(-C φ*): a contraction (|B C exp(-C φ)| << 1 here).
  double phi = fit->A;
  for (int i = 0; i < 200; ++i) phi = fit->A + fit->B * std::exp(-fit->C * phi);
  Extrapolation e;
  e.phi = phi;
  e.z = l.a + l.b * phi;
  e.z_err = std::sqrt(l.var_a + phi * phi * l.var_b + 2 * phi * l.cov_ab);
  e.phi_i_max = s.x.back();
  e.points = static_cast<int>(s.x.size());
  e.scale = fit->scale;
  return e;
}

std::string fmt3(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", x);
  return b;
}

std::string fmt_g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

std::string fmt_e(double x) {
  if (!(x > 0) || !std::isfinite(x)) return fmt_g(x);
  const int e = static_cast<int>(std::floor(std::log10(x) + 1e-9));
  const double m = x / std::pow(10.0, e);
  char b[32];
  if (std::abs(m - std::round(m)) < 0.05) std::snprintf(b, sizeof b, "%.0f", m);
  else std::snprintf(b, sizeof b, "%.1f", m);
  return std::string(b) + "·10" + superscript(std::to_string(e));
}

std::string fmt_p(double p) {
  if (!std::isfinite(p)) return "—";
  char b[32];
  if (p >= 0.01) {  // three decimals near the bars (0.05), two above
    std::snprintf(b, sizeof b, p < 0.1 ? "%.3f" : "%.2f", p);
    return b;
  }
  if (p <= 0) return "0 (below 10" + superscript("-300") + ")";
  const int e = static_cast<int>(std::floor(std::log10(p)));
  std::snprintf(b, sizeof b, "%.1f", p / std::pow(10.0, e));
  return std::string(b) + "·10" + superscript(std::to_string(e));
}

}  // namespace granstudy::report
