// The mu = 0 fast path against the general path, and checkpoint/restore
// against an uninterrupted run: both must agree bit for bit.
#include <gtest/gtest.h>

#include "engine/checkpoint.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

SimParams pour(double mu) {
  SimParams p;
  p.N = 300;
  p.Lx = p.Ly = 5.0;
  p.phi_i = 0.3;
  p.mu = mu;
  p.init_ke = 5.0;
  p.ke_stop = 1e-300;
  return p;
}

void expect_identical(const GrainState& a, const GrainState& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.tag, b.tag);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << "grain " << i;
    ASSERT_EQ(a.v[i], b.v[i]) << "grain " << i;
    ASSERT_EQ(a.omega[i], b.omega[i]) << "grain " << i;
  }
}

TEST(FastPath, FrictionlessFastPathEqualsGeneralPathAtMuZero) {
  SimParams fast = pour(0.0), general = pour(0.0);
  general.fast_path = false;
  Simulation a(fast), b(general);
  EXPECT_FALSE(a.tangential_forces());
  EXPECT_TRUE(b.tangential_forces());
  for (int k = 0; k < 60000; ++k) {
    a.step();
    b.step();
  }
  expect_identical(a.state(), b.state());
  EXPECT_EQ(a.ke_per_grain(), b.ke_per_grain());
  EXPECT_GT(a.neighbors().builds, 10);
}

TEST(Determinism, SameSeedSameBits) {
  Simulation a(pour(0.5)), b(pour(0.5));
  for (int k = 0; k < 20000; ++k) {
    a.step();
    b.step();
  }
  expect_identical(a.state(), b.state());
}

TEST(Checkpoint, RestoreAndContinueIsBitIdentical) {
  for (double mu : {0.0, 0.5}) {
    SimParams p = pour(mu);
    p.max_steps = 50000;
    Simulation straight(p);
    Simulation interrupted(p);
    for (int k = 0; k < 23456; ++k) interrupted.step();
    const std::string blob = interrupted.checkpoint();
    Simulation resumed = Simulation::restore(p, blob);
    EXPECT_EQ(resumed.steps(), 23456);
    const RunResult r1 = straight.run();
    const RunResult r2 = resumed.run();
    EXPECT_EQ(r1.status, RunStatus::not_converged);
    EXPECT_EQ(r2.status, RunStatus::not_converged);
    EXPECT_EQ(r1.steps, r2.steps);
    expect_identical(straight.state(), resumed.state());
    EXPECT_EQ(straight.neighbors().shear.size(), resumed.neighbors().shear.size());
    for (std::size_t k = 0; k < straight.neighbors().shear.size(); ++k)
      ASSERT_EQ(straight.neighbors().shear[k], resumed.neighbors().shear[k]);
  }
}

// A restored Simulation steps as a made one does, without allocating: its
// first rebuild finds room in the builder's scratch and the list's arrays
// (which the checkpoint does not carry, and its arrays were read to their
// sizes), as the made one's does from its first build on. (A resumed job, or
// the benchmark's --dense-warmup, whose timed runs start from a checkpoint.)
TEST(Checkpoint, RestoredSimulationAllocatesNothingInItsRebuilds) {
  SimParams p = pour(0.5);
  p.max_steps = 200000;
  Simulation made(p);
  made.step(100000);  // (the pile formed, its pairs no longer growing; the grains still moving: rebuilds)
  Simulation restored = Simulation::restore(p, made.checkpoint());
  made.step(1);
  restored.step(1);  // (its candidates chosen for the first time: the arrays they need)
  const std::int64_t builds = restored.neighbors().builds;
  const std::uint64_t before = test::heap_allocations();
  made.step(20000);
  const std::uint64_t after_made = test::heap_allocations();
  restored.step(20000);
  const std::uint64_t after_restored = test::heap_allocations();  // (before any EXPECT, which may allocate)
  EXPECT_EQ(after_made - before, 0u) << "the made one, the control";
  EXPECT_EQ(after_restored - after_made, 0u);
  EXPECT_GE(restored.neighbors().builds - builds, 10) << "the grains moved enough to rebuild";
  expect_identical(made.state(), restored.state());
}

TEST(Checkpoint, CorruptTruncatedOrForeignBlobsAreRejected) {
  SimParams p = pour(0.5);
  Simulation sim(p);
  for (int k = 0; k < 100; ++k) sim.step();
  const std::string blob = sim.checkpoint();
  std::string flipped = blob;
  flipped[blob.size() / 2] ^= 0x01;
  EXPECT_THROW(Simulation::restore(p, flipped), CheckpointError);
  EXPECT_THROW(Simulation::restore(p, blob.substr(0, blob.size() - 9)), CheckpointError);
  EXPECT_THROW(Simulation::restore(p, "not a checkpoint"), CheckpointError);
  SimParams other = p;
  other.mu = 0.6;
  EXPECT_THROW(Simulation::restore(other, blob), CheckpointError);
  EXPECT_NO_THROW(Simulation::restore(p, blob));
}

}  // namespace
}  // namespace granstudy
