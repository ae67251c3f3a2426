// The engine is reentrant: K simulations stepping at once on K threads in one
// process end in exactly the state each reaches alone (no globals, no shared
// mutable state; the flush-to-zero guard is per thread).
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "engine/checkpoint.hpp"
#include "engine/simulation.hpp"

using namespace granstudy;

namespace {

SimParams job(double mu, std::uint64_t seed, ContactLaw law) {
  SimParams p;
  p.N = 300;
  p.Lx = p.Ly = 5;
  p.phi_i = 0.3;
  p.mu = mu;
  p.seed = seed;
  p.contact = law;
  return p;
}

std::string run_steps(const SimParams& p, int steps) {
  Simulation sim(p);
  for (int s = 0; s < steps; ++s) sim.step();
  return checkpoint_state_bytes(sim.checkpoint());
}

}  // namespace

TEST(Threads, KEnginesOnKThreadsEqualEachAlone) {
  const std::vector<SimParams> jobs = {job(0.5, 1, ContactLaw::hooke), job(0.0, 2, ContactLaw::hooke),
                                       job(0.5, 3, ContactLaw::hertz), job(10.0, 4, ContactLaw::hooke)};
  constexpr int kSteps = 15000;  // pour and first impacts: rebuilds, contacts opening and closing
  std::vector<std::string> alone;
  for (const auto& p : jobs) alone.push_back(run_steps(p, kSteps));
  std::vector<std::string> together(jobs.size());
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < jobs.size(); ++k)
    threads.emplace_back([&, k] { together[k] = run_steps(jobs[k], kSteps); });
  for (auto& t : threads) t.join();
  for (std::size_t k = 0; k < jobs.size(); ++k) EXPECT_EQ(together[k], alone[k]) << "job " << k;
  // And the four jobs are really different states.
  EXPECT_NE(alone[0], alone[1]);
}
