// The Verlet list against brute-force O(N^2) contacts, at every step of a
// short, violent settle in a small periodic box (many image pairs), and the
// tangential history across rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "engine/cell_grid.hpp"
#include "engine/pair_loop.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

SimParams small_violent() {
  SimParams p;
  p.N = 250;
  p.Lx = p.Ly = 4.0;
  p.phi_i = 0.3;
  p.init_ke = 30.0;
  p.ke_stop = 1e-300;
  return p;
}

TEST(Neighbor, ListContactsEqualBruteForceAtEveryStep) {
  Simulation sim(small_violent());
  std::size_t max_contacts = 0;
  bool saw_image_pair = false;
  for (int k = 0; k < 8000; ++k) {
    // The violent start, then (skipping ahead) the dense pile on the bed.
    if (k == 4000)
      for (int q = 0; q < 60000; ++q) sim.step();
    sim.step();
    const auto brute = test::brute_force_contacts(sim.state());
    const auto listed = test::list_contacts(sim.state(), sim.neighbors());
    ASSERT_EQ(brute, listed) << "at step " << sim.steps();
    max_contacts = std::max(max_contacts, brute.size());
    if (!saw_image_pair)
      for (auto sx : sim.neighbors().image_x) saw_image_pair |= sx != 0;
  }
  EXPECT_GT(max_contacts, 100u);
  EXPECT_TRUE(saw_image_pair);
  EXPECT_GT(sim.neighbors().builds, 20);
}

TEST(Neighbor, ContactCandidatesHoldEveryTouchingPair) {
  // The force stage tests only the contact candidates (neighbor.hpp): at every
  // step a listed pair left out must be open and hold no history.
  Simulation sim(small_violent());
  std::size_t left_out = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k == 1500)
      for (int q = 0; q < 60000; ++q) sim.step();
    sim.step();
    const GrainState& s = sim.state();
    const NeighborList& nl = sim.neighbors();
    ASSERT_EQ(nl.candidates_of_build, nl.builds);
    for (std::size_t i = 0; i < s.n_mobile; ++i) {
      auto c = nl.candidate_offset[i];
      for (auto q = nl.offset[i]; q < nl.offset[i + 1]; ++q) {
        if (c < nl.candidate_offset[i + 1] && nl.candidate[static_cast<std::size_t>(c)] == q) {
          // What a candidate carries is its pair's, as the list has it.
          const auto cc = static_cast<std::size_t>(c), kk = static_cast<std::size_t>(q);
          ASSERT_EQ(nl.candidate_partner[cc], nl.partner[kk]);
          ASSERT_EQ(nl.candidate_shift_x[cc], nl.image_x[kk] * s.Lx);
          ASSERT_EQ(nl.candidate_shift_y[cc], nl.image_y[kk] * s.Ly);
          ASSERT_EQ(nl.candidate_owner[cc], static_cast<std::int32_t>(i));
          ++c;
          continue;
        }
        ++left_out;
        const auto kk = static_cast<std::size_t>(q);
        const auto j = static_cast<std::size_t>(nl.partner[kk]);
        const Vec3 del{s.x[i].x - s.x[j].x - nl.image_x[kk] * s.Lx, s.x[i].y - s.x[j].y - nl.image_y[kk] * s.Ly,
                       s.x[i].z - s.x[j].z};
        ASSERT_GT(std::sqrt(norm2(del)), s.radius[i] + s.radius[j]) << "a touching pair left out, step " << sim.steps();
        ASSERT_EQ(nl.shear[kk], Vec3{}) << "an open pair kept its history, step " << sim.steps();
      }
      ASSERT_EQ(c, nl.candidate_offset[i + 1]) << "candidates in list order";
    }
  }
  EXPECT_GT(left_out, 100000u);
  EXPECT_GT(sim.neighbors().candidate_choices, 2 * sim.neighbors().builds);
}

TEST(Neighbor, RebuildCheckFromTheCandidatesGivesTheAnswerOfTheFullPass) {
  // needs_rebuild answers most steps from the displacement since the contact
  // candidates were chosen plus their drift from the build (neighbor.hpp).
  // It must say what the pass over the grains says, on both sides of skin/2.
  // Push the grain that had drifted farthest from the build on along its
  // drift: without the drift term, or with no margin, the answers part.
  Simulation sim(small_violent());
  for (int k = 0; k < 20000 && !(sim.neighbors().candidates_drift > 0.2 * sim.neighbors().skin); ++k) sim.step();
  GrainState s = sim.state();
  const NeighborList nl = sim.neighbors();
  ASSERT_GT(nl.candidates_drift, 0.2 * nl.skin) << "found no state whose candidates had drifted";
  std::size_t far = 0;
  double far2 = 0.0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    const Vec3 d = nl.x_at_candidates[i] - nl.x_at_build[i];
    if (norm2(d) > far2) far2 = norm2(d), far = i;
  }
  const Vec3 along = (1.0 / std::sqrt(far2)) * (nl.x_at_candidates[far] - nl.x_at_build[far]);
  int shortcut = 0, yes = 0, no = 0;
  for (int q = 0; q <= 120; ++q) {
    const double d = q * 0.005 * nl.skin;
    s.x[far] = nl.x_at_candidates[far] + d * along;
    const double moved2 = moved2_since_candidates(s, nl);
    ASSERT_TRUE(std::isfinite(moved2));
    const bool full = needs_rebuild(s, nl);
    ASSERT_EQ(needs_rebuild(s, nl, SimdPath::sse2, moved2), full) << "pushed " << d;
    if (std::sqrt(moved2) + nl.candidates_drift <= 0.45 * nl.skin) ++shortcut;
    (full ? yes : no) += 1;
  }
  EXPECT_GT(shortcut, 0);
  EXPECT_GT(yes, 0);
  EXPECT_GT(no, shortcut) << "some answers without a rebuild came from the pass";
}

// The state and list of a small pour after `steps` steps, to drive
// refresh_candidates by hand.
struct PouredList {
  GrainState s;
  NeighborList nl;
};
PouredList poured_list(int steps) {
  SimParams p = small_violent();
  p.init_ke = 0.0;
  Simulation sim(p);
  for (int k = 0; k < steps; ++k) sim.step();
  return {sim.state(), sim.neighbors()};
}

TEST(Neighbor, TheForceStagesHistoryCopyGoesBackToTheList) {
  // The force stage advances the candidates' copy of the history
  // (NeighborList::candidate_shear); sync_history writes it back at the
  // candidates' list indices, and a history written into the list afterwards
  // is the one the next force stage reads.
  SimParams p = small_violent();
  p.init_ke = 0.0;
  Simulation sim(p);
  sim.step(60000);  // (settling: most contacts carry history)
  GrainState s = sim.state();
  NeighborList nl = sim.neighbors();
  const ForceSettings fs = sim.force_settings();
  ASSERT_FALSE(nl.candidate_shear_ahead) << "Simulation::step ends with the list holding the history";
  for (int k = 0; k < 3; ++k) compute_forces(s, nl, fs);
  ASSERT_TRUE(nl.candidate_shear_ahead);
  const auto count = [](std::size_t i, std::size_t, const ContactInput&, const ContactForce&) { (void)i; };
  EXPECT_THROW(for_each_contact(s, std::as_const(nl), fs, count), std::logic_error) << "a read of a stale list";
  const std::vector<Vec3> copy = nl.candidate_shear;
  sync_history(nl);
  EXPECT_FALSE(nl.candidate_shear_ahead);
  std::size_t nonzero = 0;
  for (std::size_t c = 0; c < nl.candidate.size(); ++c) {
    ASSERT_EQ(nl.shear[static_cast<std::size_t>(nl.candidate[c])], copy[c]);
    nonzero += copy[c] == Vec3{} ? 0 : 1;
  }
  EXPECT_GT(nonzero, 200u) << "the pile's contacts carry history";
  // A history written into the list now: the next stage reads it, as a
  // list whose candidates are chosen afresh does (any skin, the same bits).
  for (std::size_t k = 0; k < nl.pairs(); ++k)
    if (nl.shear[k] != Vec3{}) nl.shear[k] = 1.5 * nl.shear[k];
  GrainState s_fresh = s;
  NeighborList nl_fresh = nl;
  nl_fresh.contact_skin *= 2.0;
  compute_forces(s, nl, fs, nullptr, std::nullopt, History::hold);
  compute_forces(s_fresh, nl_fresh, fs, nullptr, std::nullopt, History::hold);
  EXPECT_GT(nl_fresh.candidate_choices, nl.candidate_choices) << "chosen afresh";
  EXPECT_EQ(s.f, s_fresh.f);
  EXPECT_EQ(s.torque, s_fresh.torque);
}

TEST(Neighbor, ContactCandidatesForgetTheHistoryOfPairsLeftOut) {
  auto [s, nl] = poured_list(20000);
  // Give every listed pair a history, then choose again: only candidates keep it.
  for (auto& sh : nl.shear) sh = Vec3{1e-3, 2e-3, 3e-3};
  nl.contact_skin *= 2.0;  // a new skin: chosen again
  ASSERT_TRUE(refresh_candidates(s, nl));
  ASSERT_FALSE(refresh_candidates(s, nl)) << "nothing moved: still fresh";
  std::size_t kept = 0;
  for (std::size_t k = 0; k < nl.pairs(); ++k) kept += nl.shear[k] == Vec3{} ? 0 : 1;
  EXPECT_EQ(kept, nl.candidate.size());
  EXPECT_LT(kept, nl.pairs());
  // A grain moved by half the contact skin makes them stale.
  s.x[0].z += 0.5 * nl.contact_skin;
  EXPECT_TRUE(refresh_candidates(s, nl));
}

TEST(Neighbor, ContactSkinMovesToWhereChoicesAndCandidatesCostLeast) {
  // next_contact_skin on the counts of piles measured for it (docs/performance.md
  // "Contact skin"), its verdicts worked by hand from its cost: the candidates
  // plus kChoiceCostPerListedPair x listed pairs per choice, a choice every
  // `lasted` stages at this skin, twice as often at half of it.
  // The poured 500,000 at KE 1e-4, still moving: chosen every 38 stages;
  // at twice the skin 2.6 % more candidates, half the choices: wider.
  EXPECT_EQ(next_contact_skin(kContactSkin, kContactSkin, 38, 1914878, {1250848, 1275902, 1309434}, 500000),
            2.0 * kContactSkin);
  // There at 0.005 d, chosen every 143 stages: 4.6 % more candidates outweigh
  // the choices saved, and half the skin would choose too often: it stays.
  EXPECT_EQ(next_contact_skin(0.005, kContactSkin, 143, 1914878, {1310394, 1356070, 1419033}, 500000), 0.005);
  // The settled 2000-grain pile at the smallest skin, chosen every ≈ 200
  // stages: it stays (and no narrower than the smallest, however slow).
  const SkinCounts settled{5214, 5350, 5534};
  EXPECT_EQ(next_contact_skin(kContactSkin, kContactSkin, 215, 8106, settled, 2000), kContactSkin);
  EXPECT_EQ(next_contact_skin(kContactSkin, kContactSkin, 1000000, 8106, settled, 2000), kContactSkin);
  // ... but at twice the smallest, chosen as seldom, the 184 candidates of
  // the outer half cost more than the 75 that halving adds in choices: narrower.
  EXPECT_EQ(next_contact_skin(2.0 * kContactSkin, kContactSkin, 430, 8106, {5350, 5534, 5740}, 2000), kContactSkin);
  // Chosen at every stage (a pour), it widens up to its cap, and no further.
  EXPECT_EQ(next_contact_skin(0.01, kContactSkin, 1, 8106, {100, 200, 400}, 2000), 0.02);
  EXPECT_EQ(next_contact_skin(kContactSkinMax, kContactSkin, 1, 8106, {100, 200, 400}, 2000), kContactSkinMax);
  // A saving under kSkinMoveLeast a grain (20 for 2000 grains) moves
  // nothing: choices every 100 stages among 8000 pairs cost 320, half as
  // many 160 less; 141 candidates more save 19 and it stays, 140 more save 20
  // and it widens.
  static_assert(kChoiceCostPerListedPair == 4.0 && kSkinMoveLeast == 0.01, "the verdicts below are worked for these");
  EXPECT_EQ(next_contact_skin(0.01, kContactSkin, 100, 8000, {990, 1000, 1141}, 2000), 0.01);
  EXPECT_EQ(next_contact_skin(0.01, kContactSkin, 100, 8000, {990, 1000, 1140}, 2000), 0.02);

  // The same through refresh_candidates, on a pour: chosen again at every
  // stage, the skin doubles up to its cap (and one choice more stays there).
  auto [s, nl] = poured_list(2000);
  nl.contact_skin = kContactSkin;
  nl.candidates_skin = -1.0;  // stale: chosen at the next stage, which moves no skin
  ASSERT_TRUE(refresh_candidates(s, nl));
  EXPECT_EQ(nl.contact_skin, kContactSkin);
  const int doublings = static_cast<int>(std::lround(std::log2(kContactSkinMax / kContactSkin)));
  for (int k = 0; k < doublings + 1; ++k) {
    s.x[0].z += 0.5 * nl.contact_skin;
    ASSERT_TRUE(refresh_candidates(s, nl));
  }
  EXPECT_EQ(nl.contact_skin, kContactSkinMax);
  const SkinCounts counts = nl.candidate_counts;
  EXPECT_EQ(counts.at, nl.candidate.size());
  EXPECT_LT(counts.narrower, counts.at) << "the pour has pairs within the outer half of the skin";
  EXPECT_LT(counts.at, counts.wider);
  // Switched off, or set outside its range, it stays.
  nl.adapt_contact_skin = false;
  nl.force_stage_of_choice -= 1000000;  // (as if the candidates had lasted a million stages)
  s.x[0].z += 0.5 * nl.contact_skin;
  ASSERT_TRUE(refresh_candidates(s, nl));
  EXPECT_EQ(nl.contact_skin, kContactSkinMax);
  nl.adapt_contact_skin = true;
  nl.contact_skin = nl.candidates_skin = 0.3;
  nl.force_stage_of_choice -= 1000000;
  s.x[0].z += 0.5 * nl.contact_skin;
  ASSERT_TRUE(refresh_candidates(s, nl));
  EXPECT_EQ(nl.contact_skin, 0.3);
  // In a settled pile, candidates that last a million stages narrow it to
  // the smallest skin of their law, one halving a choice, and no further:
  // with friction kContactSkin, without kContactSkinFrictionless.
  auto [settled_s, settled_nl] = poured_list(60000);
  for (const bool tangential : {true, false}) {
    s = settled_s;
    nl = settled_nl;
    nl.tangential = tangential;
    const double smallest = tangential ? kContactSkin : kContactSkinFrictionless;
    nl.contact_skin = nl.candidates_skin = kContactSkinMax;
    nl.candidates_of_build = -1;  // stale: chosen afresh at this skin
    ASSERT_TRUE(refresh_candidates(s, nl));
    ASSERT_EQ(nl.contact_skin, kContactSkinMax);
    double expected = kContactSkinMax;
    for (int choice = 0; choice < doublings + 1; ++choice) {
      nl.force_stage_of_choice -= 1000000;
      s.x[0].z += 0.5 * nl.contact_skin;
      ASSERT_TRUE(refresh_candidates(s, nl));
      expected = std::max(0.5 * expected, smallest);
      EXPECT_EQ(nl.contact_skin, expected) << (tangential ? "with" : "without") << " friction, choice " << choice;
    }
  }
}

TEST(Neighbor, EachPairOnceAndNoBedBedPairs) {
  Simulation sim(small_violent());
  for (int k = 0; k < 500; ++k) sim.step();
  const auto& s = sim.state();
  const auto& nl = sim.neighbors();
  std::set<std::pair<int, int>> seen;
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)]);
      EXPECT_FALSE(s.is_bed(i) && s.is_bed(j));
      EXPECT_TRUE(seen.insert({std::min(s.tag[i], s.tag[j]), std::max(s.tag[i], s.tag[j])}).second);
    }
}

TEST(Neighbor, HistorySurvivesARebuildWithSorting) {
  SimParams p = small_violent();
  p.init_ke = 0.0;
  p.phi_i = 0.3;
  Simulation sim(p);
  // Settle a while so that many contacts carry history, some across images.
  for (int k = 0; k < 60000; ++k) sim.step();
  GrainState s = sim.state();
  NeighborList nl = sim.neighbors();
  std::map<std::pair<int, int>, Vec3> before;  // shear as seen from the lower tag
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const Vec3 sh = nl.shear[static_cast<std::size_t>(k)];
      if (sh == Vec3{}) continue;
      const int ti = s.tag[i], tj = s.tag[static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)])];
      before[{std::min(ti, tj), std::max(ti, tj)}] = ti < tj ? sh : -sh;
    }
  ASSERT_GT(before.size(), 200u);
  // Translate everything by half a box in x (a symmetry of the periodic scene):
  // cells, images and the sorted order all change, the contacts do not.
  const std::vector<std::int32_t> tags_before = s.tag;
  for (auto& q : s.x) q.x = std::fmod(q.x + 0.5 * s.Lx, s.Lx);
  NeighborScratch scratch;
  rebuild(s, nl, scratch, true);
  EXPECT_NE(s.tag, tags_before);  // the indices really were reshuffled
  std::size_t found = 0;
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const int ti = s.tag[i], tj = s.tag[static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)])];
      auto it = before.find({std::min(ti, tj), std::max(ti, tj)});
      if (it == before.end()) continue;
      const Vec3 expect = ti < tj ? it->second : -it->second;
      EXPECT_EQ(nl.shear[static_cast<std::size_t>(k)], expect);
      ++found;
    }
  EXPECT_EQ(found, before.size());
}

// A block of touching grains past kLeadGrains: a 10 x 10 lattice of grains
// 1.01 apart in 10 d x 10 d (every neighbour overlaps), with random velocities
// and spins, so that every contact has normal, tangential and rolling terms.
// (`side` x `side` grains a layer in side d x side d: 10 unless said.)
GrainState overlapping_block(int layers, int side = 10) {
  GrainState s;
  s.Lx = s.Ly = side;
  s.resize(static_cast<std::size_t>(side * side * layers));
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::size_t i = 0;
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x, ++i) {
        s.x[i] = {x + 0.5 + 0.01 * u(gen), y + 0.5 + 0.01 * u(gen), z + 0.5 + 0.01 * u(gen)};
        s.v[i] = {u(gen), u(gen), u(gen)};
        s.omega[i] = {u(gen), u(gen), u(gen)};
        s.radius[i] = 0.505;
        s.mass[i] = 1.0;
        s.tag[i] = static_cast<std::int32_t>(i);
      }
  s.n_mobile = s.size();
  s.refresh_derived();
  return s;
}

// Hooke with friction (μ = 0.5, k_n = 2e5) under gravity, for the block's grains.
ForceSettings frictional_forces(const GrainState& s) {
  ForceSettings fs;
  fs.tangential = true;
  fs.gravity = 1.0;
  fs.contact.kn = 2e5;
  fs.contact.kt = 2e5 * 2.0 / 7.0;
  fs.contact.gamma_n = 50.0;
  fs.contact.mu = 0.5;
  fs.contact.dt = 1e-4;
  fs.uniform = uniform_grains(s);
  return fs;
}

TEST(Neighbor, TheLeadIsTheMedianReachAndFetchingAheadChangesNoBit) {
  GrainState s = overlapping_block(static_cast<int>(kLeadGrains / 100) + 4);
  NeighborList nl;
  NeighborScratch scratch;
  rebuild(s, nl, scratch, true);
  // The median over owners of the furthest partner ahead, counted here.
  std::vector<std::size_t> reach;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    std::size_t far = 0;
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k)
      far = std::max(far, static_cast<std::size_t>(nl.partner[static_cast<std::size_t>(k)]) - i);
    if (far > 0) reach.push_back(far);
  }
  std::nth_element(reach.begin(), reach.begin() + static_cast<std::ptrdiff_t>(reach.size() / 2), reach.end());
  ASSERT_GT(nl.lead, 0u);
  EXPECT_EQ(nl.lead, reach[reach.size() / 2]);
  // About one layer of 100 grains up (a block taller than wide: cells in
  // layers, the grains one layer on).
  EXPECT_GT(nl.lead, 80u);
  EXPECT_LT(nl.lead, 250u);

  const ForceSettings fs = frictional_forces(s);
  GrainState without = s;
  NeighborList nl_without = nl;
  nl_without.lead = 0;
  for (int k = 0; k < 3; ++k) {  // three force stages: the history advances
    compute_forces(s, nl, fs);
    compute_forces(without, nl_without, fs);
  }
  ASSERT_GT(nl.touching, 2 * s.n_mobile) << "the block is in contact";
  EXPECT_EQ(s.f, without.f);
  EXPECT_EQ(s.torque, without.torque);
  EXPECT_EQ(nl.shear, nl_without.shear);
}

// The builder's arrays keep room (neighbor.cpp, room_for): once a list is
// built and its candidates chosen, rebuilds and choices as the grains move a
// little, and the force stages between them, allocate nothing — among them
// the choice's swapped arrays (the old candidates and their history copy),
// each of which would otherwise grow at its own first choice.
TEST(Neighbor, RebuildsAndChoicesAllocateNothingOnceGrown) {
  GrainState s = overlapping_block(6);
  NeighborList nl;
  NeighborScratch scratch;
  const ForceSettings fs = frictional_forces(s);
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> jiggle(-0.004, 0.004);
  const auto move = [&] {
    for (std::size_t i = 0; i < s.n_mobile; ++i) s.x[i] += Vec3{jiggle(gen), jiggle(gen), jiggle(gen)};
  };
  // Grown: a build, a force stage, a build that carries history (its scratch), one more.
  rebuild(s, nl, scratch, true);
  compute_forces(s, nl, fs);
  move();
  rebuild(s, nl, scratch, true);
  compute_forces(s, nl, fs);
  const std::uint64_t before = test::heap_allocations();
  const std::int64_t choices = nl.candidate_choices, builds = nl.builds;
  for (int round = 0; round < 60; ++round) {
    move();
    if (round % 10 == 9) rebuild(s, nl, scratch, true);
    compute_forces(s, nl, fs);
  }
  const std::uint64_t allocated = test::heap_allocations() - before;  // (before any EXPECT, which may allocate)
  EXPECT_EQ(allocated, 0u);
  EXPECT_GT(nl.candidate_choices - choices, 10) << "the grains moved enough to choose again";
  EXPECT_EQ(nl.builds - builds, 6);
  EXPECT_GT(nl.touching, s.n_mobile) << "the block is in contact";
}

// The cells' order (cell_grid.hpp): the y cell of each mobile grain in the
// order the list sorted them, and the z cell, on the builder's grid.
struct CellsOfGrains {
  std::vector<int> iy, iz;
};
CellsOfGrains cells_of_grains(const GrainState& s, const NeighborList& nl) {
  double rmax = 0.0, zmin = s.x[0].z, zmax = zmin;
  for (double r : s.radius) rmax = std::max(rmax, r);
  for (const auto& q : s.x) zmin = std::min(zmin, q.z), zmax = std::max(zmax, q.z);
  const CellGrid g = CellGrid::covering(s.Lx, s.Ly, zmin, zmax, 2.0 * rmax + nl.skin, 1e9);
  CellsOfGrains c;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    c.iy.push_back(CellGrid::cell(s.x[i].y / g.hy, g.ny));
    c.iz.push_back(CellGrid::cell((s.x[i].z - g.zmin) / g.hz, g.nz));
  }
  return c;
}

TEST(Neighbor, AWidePileIsSortedInSheetsATallOneInLayers) {
  NeighborScratch scratch;
  // Wide: 36 rows of cells, 4 layers. Sorted in sheets, y slowest: one
  // sheet is 40 x 4 cells of grains, and the partners reach one sheet on.
  GrainState wide = overlapping_block(4, 40);
  ASSERT_GE(wide.n_mobile, kLeadGrains);
  NeighborList nl;
  rebuild(wide, nl, scratch, true);
  const auto w = cells_of_grains(wide, nl);
  EXPECT_TRUE(std::is_sorted(w.iy.begin(), w.iy.end()));
  EXPECT_FALSE(std::is_sorted(w.iz.begin(), w.iz.end()));
  EXPECT_GT(nl.lead, 100u);  // (in layers: one layer of 1600 grains on)
  EXPECT_LT(nl.lead, 400u);
  // The list as a brute-force search finds it.
  EXPECT_EQ(test::brute_force_contacts(wide), test::list_contacts(wide, nl));
  // Tall: 9 rows, 12 layers. In layers, z slowest.
  GrainState tall = overlapping_block(12);
  NeighborList nl_tall;
  rebuild(tall, nl_tall, scratch, true);
  const auto t = cells_of_grains(tall, nl_tall);
  EXPECT_TRUE(std::is_sorted(t.iz.begin(), t.iz.end()));
  EXPECT_FALSE(std::is_sorted(t.iy.begin(), t.iy.end()));
}

// A pour into a box wider than its pile is tall (10 rows of cells, the
// column a few grains high: the cells in sheets from the first build): the
// list against brute force at every step.
TEST(Neighbor, ListContactsEqualBruteForceInAWidePile) {
  SimParams p = small_violent();
  p.N = 300;
  p.Lx = p.Ly = 12.0;
  p.init_ke = 0.0;
  p.phi_i = 0.3;
  Simulation sim(p);
  std::size_t max_contacts = 0;
  for (int k = 0; k < 6000; ++k) {
    if (k == 3000)
      for (int q = 0; q < 80000; ++q) sim.step();
    sim.step();
    const auto brute = test::brute_force_contacts(sim.state());
    ASSERT_EQ(brute, test::list_contacts(sim.state(), sim.neighbors())) << "at step " << sim.steps();
    max_contacts = std::max(max_contacts, brute.size());
  }
  EXPECT_GT(max_contacts, 300u);
  EXPECT_GT(sim.neighbors().builds, 10);
  const auto c = cells_of_grains(sim.state(), sim.neighbors());
  EXPECT_LT(*std::max_element(c.iz.begin(), c.iz.end()) + 1, 10) << "the pile is wider than tall";
}

}  // namespace
}  // namespace granstudy
