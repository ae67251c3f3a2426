// The stall rule (engine/stall.hpp): a job whose kinetic energy stops falling
// ends as stalled after stall_time, at a step known in advance; a restored
// job stalls where an uninterrupted one does; checkpoints of another
// arithmetic revision, older formats among them, are not continued.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/arithmetic.hpp"
#include "engine/checkpoint.hpp"
#include "engine/hash.hpp"
#include "engine/stall.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

TEST(StallWatch, FollowsThePourPeakThenNeedsATenPercentDrop) {
  StallWatch w;
  // The pour: KE rises, each check a new peak, so never stalled.
  for (int k = 1; k <= 5; ++k) EXPECT_FALSE(w.observe(0.1 * k, 1000 * k, 3000));
  EXPECT_EQ(w.min_step, 5000);
  // Settling: 0.45 is no progress (not below 0.9 x 0.5), 0.4 is.
  EXPECT_FALSE(w.observe(0.45, 6000, 3000));
  EXPECT_EQ(w.min_step, 5000);
  EXPECT_FALSE(w.observe(0.4, 7000, 3000));
  EXPECT_EQ(w.min_step, 7000);
  // A plateau (and a bump below the peak) for the window: stalled.
  EXPECT_FALSE(w.observe(0.39, 8000, 3000));
  EXPECT_FALSE(w.observe(0.45, 9000, 3000));
  EXPECT_TRUE(w.observe(0.38, 10000, 3000));
  // Window 0: never.
  StallWatch off;
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(off.observe(1.0, 1000 * k, 0));
}

// Two grains that never meet: the kinetic energy is constant, the job stalls.
SimParams drifting() {
  SimParams p = test::free_space_params();
  p.stall_time = 1.0;  // sqrt(d/g): 8945 steps of dt = 0.05/sqrt(2e5)
  p.max_steps = 1'000'000;
  return p;
}
GrainState two_drifting_grains() { return test::grains({{{2, 5, 5}, {0.3, 0, 0}}, {{7, 5, 5}, {0, 0.1, 0}}}); }

TEST(Stall, ConstantKineticEnergyStallsAfterStallTime) {
  Simulation sim(drifting(), two_drifting_grains());
  const RunResult r = sim.run();
  ASSERT_EQ(r.status, RunStatus::stalled) << r.reason;
  // First check at step 1000 sets the peak; the window of ceil(1/dt) = 8945
  // steps has passed at the check of step 10000.
  EXPECT_EQ(std::ceil(1.0 / sim.dt()), 8945.0);
  EXPECT_EQ(r.steps, 10000);
  // The reason names the grain with most of the KE first: id 1 (0.3^2 against
  // 0.1^2), where it has drifted to: x = 2 + 0.3 * 10000 dt.
  EXPECT_NE(r.reason.find("stalled at step 10000"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("grains id 1 at (2.34, 5.00, 5.00) 90%, id 2 at (7.00, 5.11, 5.00) 10%; half the KE in 1 of 2 grains"), std::string::npos) << r.reason;
}

// The axial spinner (docs/model.md "Stopping"): a grain held between two
// antipodal contacts, spinning about the line through them, slides on
// neither (its surface moves along each contact's circle of zero tangential
// velocity), and the model has no twisting torque, so its spin is kept exactly
// and the job stalls. The reason says so: rotation, two contacts, the spin
// axis along a contact normal. (A frictional pile's job that would not settle
// held all of its KE in two such grains: docs/reproduction.md "Figure 7".)
TEST(Stall, AxialSpinnerKeepsItsSpinAndTheReasonSaysSo) {
  SimParams p = drifting();
  p.bed = true;
  p.mu = 0.5;
  p.gamma_t = 0.0;
  const Vec3 c{5, 5, 5};
  const double d = 1.0 - 1e-3;  // overlap 1e-3 with each fixed sphere
  GrainState s = test::grains({{c, {}}, {c + Vec3{0, 0, d}, {}}, {c - Vec3{0, 0, d}, {}}});
  s.n_mobile = 1;
  const Vec3 spin{0, 0, 0.1};
  s.omega[0] = spin;
  Simulation sim(p, s);
  const RunResult r = sim.run();
  ASSERT_EQ(r.status, RunStatus::stalled) << r.reason;
  EXPECT_EQ(sim.state().omega[0].x, spin.x);
  EXPECT_EQ(sim.state().omega[0].y, spin.y);
  EXPECT_EQ(sim.state().omega[0].z, spin.z);
  EXPECT_NE(r.reason.find("id 1 at (5.00, 5.00, 5.00) 100% (rotation 100%, 2 contacts, spin axis 0 deg from a contact normal)"),
            std::string::npos)
      << r.reason;
}

// The same grain spun about an axis 30 degrees from the contacts' line: the
// reason gives that angle (a grain that slides is braked by friction, and its
// description tells it from the axial spinner).
TEST(Stall, SpinAxisAngleIsMeasuredFromTheNearestContactNormal) {
  SimParams p = drifting();
  p.bed = true;
  p.mu = 0.5;
  const Vec3 c{5, 5, 5};
  const double d = 1.0 - 1e-3;
  GrainState s = test::grains({{c, {}}, {c + Vec3{0, 0, d}, {}}, {c - Vec3{0, 0, d}, {}}});
  s.n_mobile = 1;
  s.omega[0] = {0.5, 0, std::sqrt(3.0) / 2};
  const Simulation sim(p, s);
  const StallWatch w;
  const std::string why = describe_stall(sim.state(), sim.neighbors(), sim.force_settings(), w, 1000, 1.0, 1.0);
  EXPECT_NE(why.find("(rotation 100%, 2 contacts, spin axis 30 deg from a contact normal)"), std::string::npos) << why;
  // Without rotation (the frictionless fast path) nothing is said of spin.
  ForceSettings frictionless = sim.force_settings();
  frictionless.tangential = false;
  EXPECT_EQ(describe_stall(sim.state(), sim.neighbors(), frictionless, w, 1000, 1.0, 1.0).find("rotation"),
            std::string::npos);
}

// A flow job (docs/model.md "Flow arrest") whose KE stops falling after its
// incline is lowered ends did_not_arrest when the KE is spread over the pile
// (half of it in at least 10 grains and 1 % of them): here 20 grains drifting
// alike, half the KE in 10 or 11. The same grains without a flow stage stall, and
// two drifting grains after a flow stage stall too: too few to be a flow.
GrainState drifting_layer(std::size_t n) {
  GrainState s = test::grains({});
  s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = {1.0 + 2.0 * static_cast<double>(i % 5), 1.0 + 2.0 * static_cast<double>(i / 5), 5.0};
    s.v[i] = {0.3, 0.0, 0.0};
    s.radius[i] = 0.5;
    s.mass[i] = 1.0;
    s.tag[i] = static_cast<std::int32_t>(i);
  }
  s.n_mobile = n;
  return s;
}

TEST(Stall, AFlowStillMovingAtItsArrestAngleDidNotArrest) {
  SimParams p = drifting();
  p.flow_tilt = 22.0;
  p.flow_time = 0.5;
  p.tilt = 15.0;
  Simulation flow(p, drifting_layer(20));
  const RunResult r = flow.run();
  ASSERT_EQ(r.status, RunStatus::did_not_arrest) << r.reason;
  EXPECT_EQ(r.reason.rfind("did not arrest at 15 degrees (the KE spread over the pile): stalled at step", 0), 0u)
      << r.reason;
  // Equal shares: 10 of them hold half, 11 where rounding leaves the tenth's sum a hair short.
  const std::size_t holding = grains_holding_half_the_ke(flow.state(), flow.force_settings());
  EXPECT_TRUE(holding == 10u || holding == 11u) << holding;
  EXPECT_NE(r.reason.find("half the KE in " + std::to_string(holding) + " of 20 grains"), std::string::npos) << r.reason;

  SimParams poured = p;
  poured.flow_time = 0.0;
  Simulation still(poured, drifting_layer(20));
  EXPECT_EQ(still.run().status, RunStatus::stalled);

  Simulation two(p, two_drifting_grains());
  const RunResult r2 = two.run();
  EXPECT_EQ(r2.status, RunStatus::stalled) << r2.reason;
}

TEST(Stall, StallTimeZeroRunsToMaxSteps) {
  SimParams p = drifting();
  p.stall_time = 0.0;
  p.max_steps = 30000;
  Simulation sim(p, two_drifting_grains());
  const RunResult r = sim.run();
  EXPECT_EQ(r.status, RunStatus::not_converged);
  EXPECT_EQ(r.steps, 30000);
}

// Pause at a check, checkpoint, restore, go on.
Simulation paused_at(const SimParams& p, std::int64_t step) {
  Simulation sim(p, two_drifting_grains());
  RunControl pause;
  pause.on_check = [&](const RunProgress& pr) { return pr.step < step; };
  EXPECT_EQ(sim.run(pause).status, RunStatus::interrupted);
  EXPECT_EQ(sim.steps(), step);
  return sim;
}

TEST(Stall, RestoredJobStallsAtTheSameStep) {
  const SimParams p = drifting();
  Simulation restored = Simulation::restore(p, paused_at(p, 5000).checkpoint());
  const RunResult r = restored.run();
  EXPECT_EQ(r.status, RunStatus::stalled);
  EXPECT_EQ(r.steps, 10000);
}

constexpr std::size_t kHead = 8 + 4 + 4 + 8;  // magic, version, arithmetic revision, payload length

// A blob of format `version` (1 or 2: no revision field; 3: `arithmetic`) around a payload.
std::string blob_of(const std::string& payload, std::uint32_t version, std::uint32_t arithmetic = 1) {
  std::string out("GRANSTCK", 8);
  const std::uint64_t len = payload.size();
  out.append(reinterpret_cast<const char*>(&version), 4);
  if (version >= 3) out.append(reinterpret_cast<const char*>(&arithmetic), 4);
  out.append(reinterpret_cast<const char*>(&len), 8);
  out += payload;
  const std::uint64_t sum = fnv1a64(out);
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return out;
}
std::string payload_of(const std::string& v3) { return v3.substr(kHead, v3.size() - kHead - 8); }

// A version-1 blob: the same payload with 32 bytes of generator state where
// version 2 has the stall watch (24 bytes).
std::string as_version_1(const std::string& v3) {
  const std::string p3 = payload_of(v3);
  std::uint64_t params_len;
  std::memcpy(&params_len, p3.data(), 8);
  const std::size_t watch_at = 8 + params_len + 8 + 8;  // params, step, wall time
  return blob_of(p3.substr(0, watch_at) + std::string(32, '\0') + p3.substr(watch_at + 24), 1);
}

TEST(Stall, CheckpointCarriesTheArithmeticRevisionAndAnotherIsRefused) {
  const SimParams p = drifting();
  Simulation paused = paused_at(p, 5000);
  const std::string v3 = paused.checkpoint();
  EXPECT_EQ(checkpoint_arithmetic(v3), kArithmeticRevision);
  // Another revision's state is never continued.
  try {
    Simulation::restore(p, blob_of(payload_of(v3), 3, kArithmeticRevision + 1));
    ADD_FAILURE() << "a checkpoint of another arithmetic revision restored";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("arithmetic revision " + std::to_string(kArithmeticRevision + 1)),
              std::string::npos)
        << e.what();
  }
}

TEST(Stall, VersionOneAndTwoCheckpointsAreOfRevisionOneAndNotContinued) {
  // Formats 1 (a generator's state where the watch is now) and 2 (no
  // revision field) were written by revision 1 (engine/arithmetic.hpp): their
  // headers name it, and this engine, of revision 2, does not continue them.
  ASSERT_EQ(kArithmeticRevision, 2u);
  const SimParams p = drifting();
  const std::string v3 = paused_at(p, 5000).checkpoint();
  for (const std::string& old : {as_version_1(v3), blob_of(payload_of(v3), 2)}) {
    EXPECT_EQ(checkpoint_arithmetic(old), 1u);
    try {
      Simulation::restore(p, old);
      ADD_FAILURE() << "a checkpoint of revision 1 restored";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("arithmetic revision 1, this engine's is 2"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Stall, CheckpointWithAnImpossibleWatchIsRejected) {
  const SimParams p = drifting();
  std::string blob = paused_at(p, 5000).checkpoint();
  // min_step (the third field of the watch) after the step: impossible.
  std::uint64_t params_len;
  std::memcpy(&params_len, blob.data() + kHead, 8);
  const std::size_t min_step_at = kHead + 8 + params_len + 8 + 8 + 16;
  const std::int64_t later = 999'999;
  std::memcpy(blob.data() + min_step_at, &later, 8);
  const std::uint64_t sum = fnv1a64(std::string_view(blob).substr(0, blob.size() - 8));
  std::memcpy(blob.data() + blob.size() - 8, &sum, 8);
  EXPECT_THROW(Simulation::restore(p, blob), CheckpointError);
}

}  // namespace
}  // namespace granstudy

namespace granstudy {
namespace {

// A job's history keeps every one of its first 256 KE checks, then 128 per
// octave of checks, evenly spaced: bounded, and the same rows however the
// job was interrupted (the rule looks only at the check's number).
TEST(History, KeepsEveryEarlyCheckThen128PerOctave) {
  std::int64_t kept = 0;
  for (std::int64_t k = 0; k < 256; ++k) EXPECT_TRUE(history_keeps(k)) << k;
  for (int octave = 0; octave < 12; ++octave) {
    const std::int64_t lo = 256LL << octave, hi = 512LL << octave;
    std::int64_t in_octave = 0, last = -1;
    for (std::int64_t k = lo; k < hi; ++k) {
      if (!history_keeps(k)) continue;
      ++in_octave;
      if (last >= 0) {
        EXPECT_EQ(k - last, 2LL << octave) << "uneven spacing in octave " << octave;
      }
      last = k;
    }
    EXPECT_EQ(in_octave, 128) << "octave " << octave;
    kept += in_octave;
  }
  EXPECT_EQ(kept, 12 * 128);
  // 10^5 checks (10^8 steps at the default ke_check_every): ~1300 rows.
  std::int64_t rows = 0;
  for (std::int64_t k = 0; k <= 100000; ++k) rows += history_keeps(k);
  EXPECT_LE(rows, 256 + 128 * 9);
  EXPECT_GE(rows, 256 + 128 * 8);
}

}  // namespace
}  // namespace granstudy
