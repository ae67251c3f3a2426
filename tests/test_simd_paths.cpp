// The shortcuts of the fast engine against its plain forms, bit for bit: the
// monodisperse constants (UniformGrains) against per-grain radii and masses,
// and every SIMD path of the force law, integrator and neighbor check against
// SSE2. (Against the scalar engine before any of this: simd_paths_same_bits.cmake.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <limits>
#include <vector>

#include "engine/fpenv.hpp"
#include "engine/integrate.hpp"
#include "engine/pair_loop.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"

namespace granstudy {
namespace {

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
}

// Two simulations' states and histories, bit for bit.
void expect_same_bits(const Simulation& a, const Simulation& b, const std::string& what) {
  EXPECT_TRUE(same_bits(a.state().x, b.state().x)) << what;
  EXPECT_TRUE(same_bits(a.state().v, b.state().v)) << what;
  EXPECT_TRUE(same_bits(a.state().omega, b.state().omega)) << what;
  EXPECT_TRUE(same_bits(a.state().f, b.state().f)) << what;
  EXPECT_TRUE(same_bits(a.state().torque, b.state().torque)) << what;
  EXPECT_TRUE(same_bits(a.neighbors().shear, b.neighbors().shear)) << what;
}

struct Engine {
  GrainState s;
  NeighborList nl;
  NeighborScratch scratch;
  ForceSettings fs;
  // The stages of Simulation::step, with the shortcuts chosen by the test.
  // sync: end as Simulation::step does, the list holding the history; else
  // the force stages' copy carries it on (neighbor.hpp, sync_history).
  void step(bool rotation, bool sync = true) {
    const FlushSubnormals fp;
    const double dt = fs.contact.dt;
    initial_integrate(s, dt, rotation, fs.simd, fs.uniform);
    if (needs_rebuild(s, nl, fs.simd)) rebuild(s, nl, scratch, true);
    compute_forces(s, nl, fs);
    final_integrate(s, dt, rotation, fs.simd, fs.uniform);
    if (sync) sync_history(nl);
  }
};

// A violent frictional (or frictionless) pour after 3000 steps: many contacts, sliding ones too.
Engine poured(double mu, ContactLaw law, double gamma_t) {
  SimParams p;
  p.N = 300;
  p.Lx = p.Ly = 5.0;
  p.phi_i = 0.3;
  p.mu = mu;
  p.contact = law;
  p.gamma_t = gamma_t;
  p.init_ke = 5.0;
  p.ke_stop = 1e-300;
  Simulation sim(p);
  for (int k = 0; k < 3000; ++k) sim.step();
  Engine e{sim.state(), sim.neighbors(), NeighborScratch{}, sim.force_settings()};
  e.nl.skin = p.skin;
  return e;
}

void expect_same(const Engine& a, const Engine& b, const char* what) {
  EXPECT_TRUE(same_bits(a.s.x, b.s.x)) << what;
  EXPECT_TRUE(same_bits(a.s.v, b.s.v)) << what;
  EXPECT_TRUE(same_bits(a.s.omega, b.s.omega)) << what;
  EXPECT_TRUE(same_bits(a.s.f, b.s.f)) << what;
  EXPECT_TRUE(same_bits(a.s.torque, b.s.torque)) << what;
  EXPECT_TRUE(same_bits(a.nl.shear, b.nl.shear)) << what;
}

struct Case {
  const char* name;
  double mu;
  ContactLaw law;
  double gamma_t;
};
const Case kCases[] = {{"hooke mu 0.5", 0.5, ContactLaw::hooke, 0.0},
                       {"hooke mu 0", 0.0, ContactLaw::hooke, 0.0},
                       {"hertz mu 0.5", 0.5, ContactLaw::hertz, 0.0},
                       {"hooke mu 0.3 gamma_t 20", 0.3, ContactLaw::hooke, 20.0}};

TEST(Shortcuts, MonodisperseConstantsGiveThePerGrainBits) {
  for (const Case& c : kCases) {
    Engine with = poured(c.mu, c.law, c.gamma_t);
    ASSERT_TRUE(with.fs.uniform.on) << "the generated scene is monodisperse";
    Engine without = with;
    without.fs.uniform = UniformGrains{};
    const bool rotation = with.fs.tangential;
    std::int64_t builds = with.nl.builds;
    for (int k = 0; k < 2000; ++k) {
      with.step(rotation);
      without.step(rotation);
    }
    EXPECT_GT(with.nl.builds, builds) << "rebuilds were exercised";
    expect_same(with, without, c.name);
  }
}

TEST(Shortcuts, TwoPassDetectionGivesTheOnePassBits) {
  // The branch-free two-pass contact detection (pair_loop.hpp), per owner and
  // flat over all candidates, against the branchy one-pass loop, with the monodisperse constants and without: the
  // same contacts in the same order, so the same state bit for bit.
  for (const Case& c : kCases) {
    for (const bool uniform : {true, false}) {
      Engine one = poured(c.mu, c.law, c.gamma_t);
      if (!uniform) one.fs.uniform = UniformGrains{};
      Engine two = one, flat = one;
      one.fs.detection = Detection::one_pass;
      two.fs.detection = Detection::two_pass;
      flat.fs.detection = Detection::flat;
      ASSERT_EQ(chosen_detection(two.fs, two.nl, true), Detection::two_pass);
      ASSERT_EQ(chosen_detection(flat.fs, flat.nl, true), Detection::flat);
      ASSERT_EQ(chosen_detection(one.fs, one.nl, true), Detection::one_pass);
      const std::int64_t builds = one.nl.builds;
      for (int k = 0; k < 2000; ++k) {
        one.step(one.fs.tangential);
        two.step(two.fs.tangential);
        flat.step(flat.fs.tangential);
      }
      EXPECT_GT(one.nl.builds, builds) << "rebuilds were exercised";
      const std::string what = std::string(c.name) + (uniform ? ", uniform" : ", per grain");
      expect_same(one, two, (what + ", two passes").c_str());
      expect_same(one, flat, (what + ", flat").c_str());
    }
  }
}

TEST(Shortcuts, DetectionTrialKeepsTheFasterWay) {
  // Two rounds of blocks (one pass asking ahead, one pass not, flat), the
  // first kTrialWarm steps of each and the uncounted ones left out, a way
  // slower than kTrialDrop times the fastest sitting out the second; the
  // fastest way kept until the next trial, kTrialEvery steps on, twice that
  // once a trial keeps the way the last kept (up to kTrialEveryMost).
  const DetectionWay ahead{Detection::one_pass, true}, not_ahead{Detection::one_pass, false},
      flat{Detection::flat, true};
  DetectionTrial trial;
  // One trial: seconds per step of each way, a warm step's and an uncounted
  // one's; `second`: the ways of the second round's blocks.
  const auto run_trial = [&](double s_ahead, double s_not_ahead, double s_flat, double warm, double uncounted,
                             const std::vector<DetectionWay>& second) {
    ASSERT_TRUE(trial.timing());
    std::vector<DetectionWay> blocks(DetectionTrial::kArm, DetectionTrial::kArm + DetectionTrial::kArms);
    blocks.insert(blocks.end(), second.begin(), second.end());
    for (std::size_t block = 0; block < blocks.size(); ++block)
      for (int k = 0; k < kTrialBlock; ++k) {
        ASSERT_TRUE(trial.timing()) << "block " << block;
        const DetectionWay way = trial.way();
        ASSERT_EQ(way, blocks[block]) << "block " << block;
        if (k < kTrialWarm) trial.took(warm, true);
        else if (k == kTrialWarm) trial.took(uncounted, false);
        else trial.took(way == ahead ? s_ahead : way == not_ahead ? s_not_ahead : s_flat, true);
      }
  };
  const auto between_trials = [&](const DetectionWay& kept, std::int64_t steps) {
    EXPECT_EQ(trial.every(), steps);
    for (std::int64_t k = 0; k < steps; ++k) {
      ASSERT_FALSE(trial.timing());
      ASSERT_EQ(trial.way(), kept);
      trial.took(5.0, true);  // (untimed steps count nothing)
    }
  };
  // One pass asking ahead the fastest, the others past kTrialDrop times it;
  // warm steps slow, a rebuild's slower.
  run_trial(1.0, 1.5, 2.0, 100.0, 100.0, {ahead});
  EXPECT_EQ(trial.trials(), 1);
  EXPECT_EQ(trial.kept(), ahead);
  between_trials(ahead, kTrialEvery);
  // Within kTrialDrop of each other, both one-pass ways are timed again.
  run_trial(1.0, 0.9, 2.0, 0.0, 0.0, {ahead, not_ahead});
  EXPECT_EQ(trial.trials(), 2);
  EXPECT_EQ(trial.kept(), not_ahead);
  between_trials(not_ahead, kTrialEvery);
  run_trial(2.0, 2.5, 1.5, 0.0, 0.0, {flat});
  EXPECT_EQ(trial.kept(), flat);
  between_trials(flat, kTrialEvery);
  // The same way kept again: the trials twice as far apart each time, up to
  // kTrialEveryMost; the way changed, back to kTrialEvery.
  for (std::int64_t every = 2 * kTrialEvery; every <= 2 * kTrialEveryMost; every *= 2) {
    run_trial(2.0, 2.2, 1.9, 0.0, 0.0, {ahead, not_ahead, flat});
    EXPECT_EQ(trial.kept(), flat);
    between_trials(flat, std::min(every, kTrialEveryMost));
  }
  run_trial(2.0, 1.9, 2.2, 0.0, 0.0, {ahead, not_ahead, flat});
  EXPECT_EQ(trial.kept(), not_ahead);
  EXPECT_EQ(trial.trials(), 8);
  between_trials(not_ahead, kTrialEvery);
  EXPECT_TRUE(trial.timing());
}

TEST(Shortcuts, DetectionSwitchedEveryFewStepsGivesTheOnePassBits) {
  // What a trial does to a run: the way changes between force stages, the
  // candidates' history copy (NeighborList::candidate_shear) carried across.
  for (const Case& c : kCases) {
    Engine one = poured(c.mu, c.law, c.gamma_t);
    Engine switched = one;
    one.fs.detection = Detection::one_pass;
    for (int k = 0; k < 2000; ++k) {
      switched.fs.detection = (k / 3) % 2 == 0 ? Detection::flat : Detection::one_pass;
      one.step(one.fs.tangential);
      switched.step(switched.fs.tangential, false);
    }
    sync_history(switched.nl);
    expect_same(one, switched, c.name);
  }
}

TEST(Shortcuts, FlatDetectionIsChosenPastTheThresholds) {
  // automatic: one branchy pass for the candidates of a small pile, flat
  // passes past kFlatPairs (kFlatPairsFrictionless without friction); the
  // measurements' loop over every listed pair is never flat.
  ForceSettings fs;
  NeighborList nl;
  fs.tangential = true;
  nl.candidate.resize(kFlatPairs);
  EXPECT_EQ(chosen_detection(fs, nl, true), Detection::one_pass);
  nl.candidate.resize(kFlatPairs + 1);
  EXPECT_EQ(chosen_detection(fs, nl, true), Detection::flat);
  fs.tangential = false;
  nl.candidate.resize(kFlatPairsFrictionless);
  EXPECT_EQ(chosen_detection(fs, nl, true), Detection::one_pass);
  nl.candidate.resize(kFlatPairsFrictionless + 1);
  EXPECT_EQ(chosen_detection(fs, nl, true), Detection::flat);
  EXPECT_NE(chosen_detection(fs, nl, false), Detection::flat);
  fs.past_threshold = Detection::one_pass;  // what the trial kept (DetectionTrial)
  EXPECT_EQ(chosen_detection(fs, nl, true), Detection::one_pass);
  fs.past_threshold = Detection::flat;
  fs.detection = Detection::flat;
  EXPECT_EQ(chosen_detection(fs, nl, false), Detection::two_pass);
}

TEST(Shortcuts, ContactCandidatesGiveTheEveryPairBits) {
  // The force stage tests only the contact candidates (neighbor.hpp: pairs
  // within contact_skin when chosen); with an infinite contact_skin every
  // listed pair is one, as in a plain loop over the list. A violent pour moves
  // grains far between rebuilds, so candidates are chosen again and again.
  for (const Case& c : kCases) {
    Engine inner = poured(c.mu, c.law, c.gamma_t);
    Engine every = inner;
    every.nl.contact_skin = std::numeric_limits<double>::infinity();
    const std::int64_t builds = inner.nl.builds, choices = inner.nl.candidate_choices;
    std::size_t fewer = 0;
    for (int k = 0; k < 2000; ++k) {
      inner.step(inner.fs.tangential);
      every.step(every.fs.tangential);
      if (inner.nl.candidate.size() < every.nl.candidate.size()) ++fewer;
    }
    ASSERT_EQ(every.nl.candidate.size(), every.nl.pairs()) << c.name;
    EXPECT_GT(inner.nl.candidate_choices - choices, 2 * (inner.nl.builds - builds))
        << c.name << ": candidates were chosen again between rebuilds";
    EXPECT_GT(fewer, 1900U) << c.name << ": fewer pairs tested at almost every step";
    expect_same(inner, every, c.name);
  }
}

TEST(Shortcuts, AdaptiveContactSkinGivesTheFixedSkinBits) {
  // The contact skin widens while a violent pour makes the candidates stale
  // every few steps (neighbor.hpp); it chooses them less often, and finds the
  // same contacts in the same order as the fixed smallest skin (smallest_contact_skin).
  for (const Case& c : kCases) {
    Engine adaptive = poured(c.mu, c.law, c.gamma_t);
    Engine fixed = adaptive;
    fixed.nl.adapt_contact_skin = false;
    const double smallest = smallest_contact_skin(fixed.nl.tangential);
    fixed.nl.contact_skin = smallest;
    const std::int64_t choices = adaptive.nl.candidate_choices;
    double widest = 0.0;
    for (int k = 0; k < 2000; ++k) {
      adaptive.step(adaptive.fs.tangential);
      fixed.step(fixed.fs.tangential);
      widest = std::max(widest, adaptive.nl.contact_skin);
    }
    EXPECT_GT(widest, smallest) << c.name << ": the skin never widened";
    EXPECT_EQ(fixed.nl.contact_skin, smallest) << c.name;
    EXPECT_LT(adaptive.nl.candidate_choices - choices, fixed.nl.candidate_choices - choices)
        << c.name << ": not chosen less often";
    expect_same(adaptive, fixed, c.name);
  }
}

TEST(Shortcuts, FoldedStepsGiveThePlainStepBits) {
  // Simulation::step(n) folds the turn between steps into the force stage
  // (integrate.hpp, StepTurn): each grain's step ends and the next begins as
  // soon as the pair loop is past it. Against n plain steps, over a violent
  // pour with rebuilds and choices of candidates: every law, one pass and
  // flat detection, the constants and per-grain masses, an incline switched
  // mid-run (a flow stage), every SIMD path; in calls of uneven lengths, as
  // run() makes between checks.
  struct Incline {
    const char* name;
    double tilt, flow_tilt, flow_time;
  };
  const Incline inclines[] = {{"flat bed", 0.0, 0.0, 0.0}, {"flow at 24 deg, then 15", 15.0, 24.0, 0.08}};
  for (const Case& c : kCases) {
    for (const Incline& in : inclines) {
      SimParams p;
      p.N = 300;
      p.Lx = p.Ly = 5.0;
      p.phi_i = 0.3;
      p.mu = c.mu;
      p.contact = c.law;
      p.gamma_t = c.gamma_t;
      p.init_ke = 5.0;
      p.ke_stop = 1e-300;
      p.tilt = in.tilt;
      p.flow_tilt = in.flow_tilt;
      p.flow_time = in.flow_time;
      const GrainState start = Simulation(p).state();
      GrainState heavier = start;  // (per-grain masses: no monodisperse constants)
      for (std::size_t i = 0; i < heavier.n_mobile; i += 3) heavier.mass[i] *= 1.25;
      heavier.refresh_derived();
      for (const bool uniform : {true, false}) {
        for (const Detection how : {Detection::one_pass, Detection::flat}) {
          for (const SimdPath path : supported_simd_paths()) {
            Simulation plain(p, uniform ? start : heavier), folded(p, uniform ? start : heavier);
            ASSERT_EQ(plain.force_settings().uniform.on, uniform);
            plain.set_detection(how);
            folded.set_detection(how);
            plain.set_simd_path(path);
            folded.set_simd_path(path);
            for (int k = 0; k < 1500; ++k) plain.step();
            for (const std::int64_t n : {1, 2, 700, 797}) folded.step(n);
            const std::string what = std::string(c.name) + ", " + in.name + (uniform ? ", uniform" : ", per grain") +
                                     (how == Detection::flat ? ", flat" : ", one pass") + " on " +
                                     std::string(to_string(path));
            ASSERT_EQ(folded.steps(), plain.steps()) << what;
            EXPECT_GT(plain.neighbors().builds, 2) << what << ": rebuilds were exercised";
            EXPECT_EQ(folded.neighbors().builds, plain.neighbors().builds) << what;
            EXPECT_EQ(folded.neighbors().candidate_choices, plain.neighbors().candidate_choices) << what;
            expect_same_bits(folded, plain, what);
          }
        }
      }
    }
  }
}

TEST(Shortcuts, BoundedDisplacementGivesTheMeasuredBits) {
  // A folded step may bound the grains' displacement from the contact
  // candidates' positions by their speeds (drift_bound) instead of measuring
  // it, and measures it by a pass when the bound reaches the candidates'
  // limit (Simulation::advance). Plain steps measure it every step. A
  // violent pour, its impact and the pile forming, with and without
  // friction, folded with the default lookahead, with none (bound to the
  // limit: the passes), and with an infinite one (always measured): the same
  // choices, rebuilds and bits.
  for (const double mu : {0.5, 0.0}) {
    SimParams p;
    p.N = 300;
    p.Lx = p.Ly = 5.0;
    p.phi_i = 0.35;
    p.mu = mu;
    p.init_ke = 5.0;
    p.ke_stop = 1e-300;
    constexpr std::int64_t kSteps = 24000;
    Simulation plain(p);
    for (std::int64_t k = 0; k < kSteps; ++k) plain.step();
    EXPECT_EQ(plain.bounded_steps(), 0) << "a plain step measures";
    EXPECT_GT(plain.neighbors().candidate_choices, 500) << "choices were exercised";
    for (const double lookahead : {8.0, 0.0, std::numeric_limits<double>::infinity()}) {
      Simulation folded(p);
      folded.set_bound_lookahead(lookahead);
      for (const std::int64_t n : {1, 2, 997, 9000, 14000}) folded.step(n);
      const std::string what = "mu = " + std::to_string(mu) + ", lookahead " + std::to_string(lookahead);
      ASSERT_EQ(folded.steps(), kSteps) << what;
      if (lookahead == 8.0) {
        EXPECT_GT(folded.bounded_steps(), kSteps / 4) << what;
      } else if (lookahead == 0.0) {
        EXPECT_GT(folded.displacement_passes(), 100) << what;
      } else {
        EXPECT_EQ(folded.bounded_steps() + folded.displacement_passes(), 0) << what;
      }
      EXPECT_EQ(folded.neighbors().candidate_choices, plain.neighbors().candidate_choices) << what;
      EXPECT_EQ(folded.neighbors().builds, plain.neighbors().builds) << what;
      expect_same_bits(folded, plain, what);
    }
  }
}

TEST(Shortcuts, DriftBoundHoldsInFloatingPoint) {
  // drift_bound against drifts in doubles where the rounding weighs most:
  // coordinates far from 0 moved in one direction by steps just over half
  // their ulp, which the sum rounds up to a whole one (at x0 = 10^4 and
  // speed 8.7·10^-9: twice the distance dt |v| says), and faster ones; the
  // bound taken from each step's speed.
  const double dt = 1.1e-4;
  for (const double x0 : {0.37, 153.3, 1.0e4}) {
    for (const double speed : {1e-9, 8.7e-9, 1e-6, 3e-3, 2.0}) {
      double x[3] = {x0, -x0, 0.5 * x0}, bound = 0.0;
      std::uint64_t seed = 12345;
      for (int k = 0; k < 200000; ++k) {
        double v[3], vmax = 0.0, reach = 0.0;
        for (double& vc : v) {
          seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
          vc = speed * (0.96 + 0.04 * static_cast<double>(seed >> 11) * 0x1p-53);
          vmax = std::max(vmax, std::fabs(vc));
        }
        for (int c = 0; c < 3; ++c) {
          x[c] = x[c] + dt * v[c];
          reach = std::max(reach, std::fabs(x[c]));
        }
        bound = drift_bound(bound, dt, vmax, reach);
      }
      const double dx = x[0] - x0, dy = x[1] + x0, dz = x[2] - 0.5 * x0;
      EXPECT_LE(std::sqrt(dx * dx + dy * dy + dz * dz), bound) << "x0 " << x0 << ", speed " << speed;
    }
  }
}

TEST(Shortcuts, EverySimdPathGivesTheSse2Bits) {
  const std::vector<SimdPath> paths = supported_simd_paths();
  ASSERT_EQ(paths.front(), SimdPath::sse2);
  for (const Case& c : kCases) {
    const Engine start = poured(c.mu, c.law, c.gamma_t);
    Engine reference = start;
    reference.fs.simd = SimdPath::sse2;
    for (int k = 0; k < 2000; ++k) reference.step(start.fs.tangential);
    for (SimdPath path : paths) {
      Engine e = start;
      e.fs.simd = path;
      for (int k = 0; k < 2000; ++k) e.step(start.fs.tangential);
      expect_same(e, reference, (std::string(c.name) + " on " + std::string(to_string(path))).c_str());
    }
  }
}

TEST(Shortcuts, PolydisperseGrainsAreNotTakenForMonodisperse) {
  GrainState s = build_scene(SimParams{});
  EXPECT_TRUE(uniform_grains(s).on);
  s.radius[7] = 0.55;
  s.refresh_derived();
  EXPECT_FALSE(uniform_grains(s).on);
  s = build_scene(SimParams{});
  s.mass[3] = 2.0;
  s.refresh_derived();
  EXPECT_FALSE(uniform_grains(s).on);
}

TEST(Shortcuts, SimdPathNamesRoundTrip) {
  EXPECT_EQ(simd_path_from_string("avx2"), SimdPath::avx2);
  EXPECT_THROW(simd_path_from_string("neon"), std::invalid_argument);
  EXPECT_TRUE(cpu_supports(SimdPath::sse2));
}

}  // namespace
}  // namespace granstudy
