// The engine against a table LAMMPS wrote (LAMMPS' own unit tests keep such a
// table per pair style): a 32-grain scene over a fixed bed, with overlapping,
// sliding and sticking contacts across the periodic boundaries
// (tests/data/lammps_reference/make_scene.py), run by LAMMPS 29 Sep 2021
// (`gran/hooke/history`, `gran/hertz/history`; run.sh, in.reference) and by
// the engine from the same data file. Compared: the force and torque on every
// mobile grain at step 0 and after 100 steps, and the tangential history of
// every contact (LAMMPS' tangential force on the pair's first grain over
// -k_t, which is its stored history where nothing damps it).
//
// Where our law is not LAMMPS' on purpose (docs/model.md "Contact law"), the
// table does not test it: Hertz damping ((δ R_eff)^(1/4), not √(δ R_eff)) and
// the Hertz tangential history ((δ R_eff)^(1/4)-weighted) — Hertz is compared
// undamped, with friction at step 0 only (no history yet), without friction
// after 100 steps. The bed's forces are not compared (LAMMPS' `fix freeze`
// zeroes them; the engine never integrates the bed).
//
// LAMMPS is not needed to run this: the table is committed. It runs in < 1 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/pair_loop.hpp"
#include "engine/simulation.hpp"

namespace granstudy {
namespace {

const std::string kDir = std::string(GRANSTUDY_TEST_DATA_DIR) + "/lammps_reference";

struct Case {
  const char* name;
  ContactLaw law;
  double gamma_n;
  double mu;
  bool after_run;  // compare step 100 too
  bool history;    // compare each contact's tangential history
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// As run.sh runs them: k_n = 2e5, k_t = 2/7 k_n, gamma_t = 0, dt = 0.05 sqrt(m/k_n) (Hertz: 0.05 k_n^(-2/5)).
constexpr Case kCases[] = {
    {"hooke_damped", ContactLaw::hooke, 50.0, 0.5, true, false},
    {"hooke_elastic", ContactLaw::hooke, 0.0, 0.5, true, true},
    {"hooke_frictionless", ContactLaw::hooke, 50.0, 0.0, true, false},
    {"hertz_frictionless", ContactLaw::hertz, 0.0, 0.0, true, false},
    {"hertz_elastic", ContactLaw::hertz, 0.0, 0.5, false, true},
};

// Relative to the largest force of the table: LAMMPS and the engine sum a
// grain's contact forces in different orders (and LAMMPS' dt differs in the
// last bit of its printed decimal), so agreement is to rounding, amplified
// over 100 steps. Measured (2026-12-17): ≤ 6.6e-13 at step 0, ≤ 3.2e-12 at step 100.
constexpr double kTolStep0 = 1e-11;
constexpr double kTolStep100 = 1e-10;

struct Snapshot {
  std::map<int, std::vector<double>> grains;  // id -> fx fy fz tqx tqy tqz
  struct Contact {
    int a, b;
    double dist;
    Vec3 ft;  // tangential force on a
  };
  std::vector<Contact> contacts;
};

// The snapshots of a LAMMPS text dump (custom or local), by timestep.
std::map<long, std::vector<std::vector<double>>> read_dump(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::map<long, std::vector<std::vector<double>>> out;
  std::string line;
  long step = -1;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      std::getline(in, line);
      step = std::stol(line);
    } else if (line.rfind("ITEM: NUMBER OF", 0) == 0) {
      std::getline(in, line);
      rows = std::stoul(line);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0 || line.rfind("ITEM: ENTRIES", 0) == 0) {
      for (std::size_t r = 0; r < rows && std::getline(in, line); ++r) {
        std::istringstream f(line);
        std::vector<double> v;
        for (double x; f >> x;) v.push_back(x);
        out[step].push_back(v);
      }
    }
  }
  return out;
}

std::map<long, Snapshot> read_case(const std::string& name) {
  std::map<long, Snapshot> s;
  for (const auto& [step, rows] : read_dump(kDir + "/" + name + "/grains.dump"))
    for (const auto& r : rows) s[step].grains[static_cast<int>(r[0])] = {r[1], r[2], r[3], r[4], r[5], r[6]};
  for (const auto& [step, rows] : read_dump(kDir + "/" + name + "/contacts.dump"))
    for (const auto& r : rows)
      s[step].contacts.push_back({static_cast<int>(r[0]), static_cast<int>(r[1]), r[2], {r[3], r[4], r[5]}});
  return s;
}

SimParams params_of(const Case& c) {
  SimParams p;
  p.start = kDir + "/scene.data";
  p.contact = c.law;
  p.kn = 2e5;
  p.gamma_n = c.gamma_n;
  p.gamma_t = 0.0;
  p.mu = c.mu;
  p.skin = 0.1;
  return p;
}

const char* const kQuantity[] = {"fx", "fy", "fz", "tqx", "tqy", "tqz"};

// The largest deviation seen, relative to the table's scale, printed per case.
double compare_grains(const Case& c, long step, const Simulation& sim, const Snapshot& ref, double tol) {
  const GrainState& s = sim.state();
  double scale = 0.0, worst = 0.0;
  for (const auto& [id, v] : ref.grains)
    for (double x : v) scale = std::max(scale, std::abs(x));
  std::size_t compared = 0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    const int id = s.tag[i] + 1;
    const auto it = ref.grains.find(id);
    if (it == ref.grains.end()) {
      ADD_FAILURE() << c.name << ": grain " << id << " is not in LAMMPS' dump";
      return 1.0;
    }
    const double ours[6] = {s.f[i].x, s.f[i].y, s.f[i].z, s.torque[i].x, s.torque[i].y, s.torque[i].z};
    for (int q = 0; q < 6; ++q) {
      const double theirs = it->second[static_cast<std::size_t>(q)];
      EXPECT_NEAR(ours[q], theirs, tol * scale)
          << c.name << ", step " << step << ": grain " << id << ", " << kQuantity[q];
      worst = std::max(worst, std::abs(ours[q] - theirs) / scale);
    }
    ++compared;
  }
  EXPECT_EQ(compared, 32u);
  return worst;
}

// Each touching pair's history s: LAMMPS' tangential force on its first grain
// is -k_t s (nothing damps it here; s is the first grain's relative
// displacement), the engine keeps s for its owner; the same contacts touch.
double compare_history(const Case& c, long step, const Simulation& sim, const Snapshot& ref, double tol) {
  const GrainState& s = sim.state();
  const NeighborList& nl = sim.neighbors();
  const double kt = sim.params().kt();
  std::map<std::pair<int, int>, Vec3> ours;  // (owner id, partner id) -> s
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)]);
      ours[{s.tag[i] + 1, s.tag[j] + 1}] = nl.shear[static_cast<std::size_t>(k)];
    }
  double scale = 0.0, worst = 0.0;
  for (const auto& ct : ref.contacts) scale = std::max(scale, std::sqrt(norm2(ct.ft)) / kt);
  scale = std::max(scale, 1e-12);
  std::size_t touching = 0;
  for (const auto& ct : ref.contacts) {
    if (ct.dist >= 1.0) continue;  // listed, not touching (LAMMPS' pair/local lists pairs within the cutoff)
    ++touching;
    Vec3 expect = (-1.0 / kt) * ct.ft;
    auto it = ours.find({ct.a, ct.b});
    if (it == ours.end()) {
      it = ours.find({ct.b, ct.a});
      expect = -1.0 * expect;  // s of the other grain of the pair
    }
    if (it == ours.end()) {
      ADD_FAILURE() << c.name << ", step " << step << ": contact " << ct.a << "-" << ct.b
                    << " touches in LAMMPS, is not in our neighbour list";
      continue;
    }
    const double d[3] = {it->second.x - expect.x, it->second.y - expect.y, it->second.z - expect.z};
    for (int q = 0; q < 3; ++q) {
      EXPECT_NEAR(d[q], 0.0, tol * scale)
          << c.name << ", step " << step << ": contact " << ct.a << "-" << ct.b << ", history s" << "xyz"[q];
      worst = std::max(worst, std::abs(d[q]) / scale);
    }
  }
  // Every contact of make_scene.py at the start; the elastic grains bounce apart later.
  if (step == 0) EXPECT_EQ(touching, 144u) << c.name;
  else EXPECT_GT(touching, 30u) << c.name;
  return worst;
}

// Over the run, contacts slide (|F_t| = mu |F_n|) and contacts stick, so
// that the table holds both branches of the Coulomb limit: counted per step
// over the contacts of that step.
struct SlideCount {
  std::size_t sliding = 0, sticking = 0;
  void add(const Simulation& sim) {
    const double mu = sim.params().mu;
    for_each_contact(sim.state(), sim.neighbors(), sim.force_settings(),
                     [&](std::size_t, std::size_t, const ContactInput&, const ContactForce& cf) {
                       if (cf.ft_mag >= mu * cf.fn_mag * (1.0 - 1e-9)) ++sliding;
                       else if (cf.ft_mag > 0.0) ++sticking;
                     });
  }
};

class LammpsReference : public ::testing::TestWithParam<Case> {};

TEST_P(LammpsReference, ForcesTorquesAndHistoryAreLammps) {
  const Case& c = GetParam();
  const auto ref = read_case(c.name);
  ASSERT_TRUE(ref.count(0) && ref.count(100)) << c.name << ": the table needs steps 0 and 100 (run.sh)";
  Simulation sim(params_of(c));
  ASSERT_EQ(sim.tangential_forces(), c.mu > 0.0);
  double worst0 = compare_grains(c, 0, sim, ref.at(0), kTolStep0), worst100 = 0.0;
  if (c.history) worst0 = std::max(worst0, compare_history(c, 0, sim, ref.at(0), kTolStep0));
  if (c.after_run) {
    SlideCount slides;
    for (int k = 0; k < 100; ++k) {
      sim.step();
      if (c.mu > 0.0) slides.add(sim);
    }
    worst100 = compare_grains(c, 100, sim, ref.at(100), kTolStep100);
    if (c.history) worst100 = std::max(worst100, compare_history(c, 100, sim, ref.at(100), kTolStep100));
    if (c.mu > 0.0) {
      EXPECT_GT(slides.sliding, 100u) << c.name << ": contact-steps sliding";
      EXPECT_GT(slides.sticking, 100u) << c.name << ": contact-steps sticking";
      std::printf("%s: over the 100 steps, %zu contact-steps slid and %zu stuck\n", c.name, slides.sliding,
                  slides.sticking);
    }
  }
  std::printf("%s: largest deviation from LAMMPS, relative to the table's largest value: %.2g at step 0, %.2g at "
              "step 100\n", c.name, worst0, worst100);
}

INSTANTIATE_TEST_SUITE_P(Table, LammpsReference, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace granstudy
