#include "engine/simulation.hpp"

#include <cstdio>

#include <algorithm>
#include <chrono>
#include <numbers>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/fpenv.hpp"
#include "engine/integrate.hpp"
#include "engine/scene.hpp"
#include "engine/lammps_io.hpp"

namespace granstudy {

std::string_view to_string(RunStatus s) {
  switch (s) {
    case RunStatus::converged: return "converged";
    case RunStatus::stalled: return "stalled";
    case RunStatus::did_not_arrest: return "did_not_arrest";
    case RunStatus::not_converged: return "not_converged";
    case RunStatus::failed: return "failed";
    case RunStatus::interrupted: return "interrupted";
  }
  return "?";
}

namespace {
GrainState initial_state(const SimParams& p) {
  if (!p.start.empty()) return read_lammps_data(p.start);
  return build_scene(p);
}
}  // namespace

Simulation::Simulation(const SimParams& p) : Simulation(p, initial_state(p), true) {}

Simulation::Simulation(const SimParams& p, GrainState initial) : Simulation(p, std::move(initial), true) {}

Simulation::Simulation(const SimParams& p, GrainState initial, bool build_list)
    : params_(p), state_(std::move(initial)) {
  setup(build_list);
}

void Simulation::setup(bool build_list) {
  validate(params_);
  // Model only what the scene needs: mu = 0 means no tangential history,
  // no torque and no rotation (docs/model.md "Frictionless").
  force_.tangential = params_.tangential();
  force_.law = params_.contact;
  force_.gravity = params_.gravity;
  flow_steps_ = params_.flow_steps();
  set_incline();
  force_.contact.kn = params_.kn;
  force_.contact.kt = params_.kt();
  force_.contact.gamma_n = params_.gamma_n_effective();
  force_.contact.gamma_t = params_.gamma_t_effective();
  force_.contact.mu = params_.mu;
  force_.contact.dt = params_.dt();
  nl_.skin = params_.skin;
  force_.simd = default_simd_path();
  nl_.tangential = force_.tangential;
  nl_.contact_skin = smallest_contact_skin(nl_.tangential);
  state_.refresh_derived();
  force_.uniform = uniform_grains(state_);
  if (build_list) {
    const FlushSubnormals fp(flush_subnormals_);
    rebuild(state_, nl_, scratch_, true);
    // The forces at step 0: no step has been taken, so the tangential
    // history stays as it starts (zero).
    compute_forces(state_, nl_, force_, nullptr, std::nullopt, History::hold);
  }
}

// The incline of the force computed at the end of step step_ + 1 (and at
// step 0): flow_tilt during the flow stage, tilt after it.
void Simulation::set_incline() {
  const double degrees = step_ + 1 < flow_steps_ || (step_ == 0 && flow_steps_ > 0) ? params_.flow_tilt : params_.tilt;
  const double rad = degrees * (std::numbers::pi / 180.0);
  force_.gravity_sin = degrees == 0.0 ? 0.0 : std::sin(rad);
  force_.gravity_cos = degrees == 0.0 ? 1.0 : std::cos(rad);
}

void Simulation::set_simd_path(SimdPath path) {
  if (!cpu_supports(path)) throw std::invalid_argument("this CPU does not support " + std::string(to_string(path)));
  force_.simd = path;
}

void Simulation::step(std::int64_t n) {
  const FlushSubnormals fp(flush_subnormals_);
  advance(n);
}

// n steps. Each but the last is folded (integrate.hpp, StepTurn): its final
// half and the next step's initial half run inside its force stage, grain by
// grain, so the next step starts at its neighbor check; the last ends with
// the final half, so the state after it is the one n plain steps leave.
void Simulation::advance(std::int64_t n) {
  if (n <= 0) return;
  const double dt = force_.contact.dt;
  const bool tangential = force_.tangential;
  StageClock clock(profile_);
  initial_integrate(state_, dt, tangential, force_.simd, force_.uniform);
  clock.lap(Stage::integration);
  // One pass over the grains, how far they moved since the contact
  // candidates were chosen, serves the rebuild check (in most steps) and the
  // candidates' own check (neighbor.hpp). A folded step measured it already.
  double moved2 = moved2_since_candidates(state_, nl_, force_.simd);
  // Between measurements a folded step may instead bound that displacement
  // from the grains' speeds (drift_bound, neighbor.hpp): `moved` is then a
  // bound on it, `moved2` its square, and the turn reads no x_at_candidates.
  // Measured again (a pass) only when the bound reaches candidates_limit,
  // so every decision is the one the measurement gives: the same bits.
  double moved = std::sqrt(moved2) * (1.0 + kMeasuredMargin);
  bool measure = true;   // the next folded step measures (else bounds)
  bool bounded = false;  // moved2 is a bound, not a measurement
  // A bound on every |x| component in these steps, for the bound's rounding
  // term: the start's, or a wrapped one's (a rebuild wraps into the box),
  // and 1 d beyond, grown by each step's drift. (A pass, so only where a
  // step will be folded: not for step() one at a time.)
  double reach = n > 1 && fold_steps_ ? std::max({largest_coordinate(state_), state_.Lx, state_.Ly}) + 1.0 : 0.0;
  bool sums_zero = false;
  for (std::int64_t k = 0; k < n; ++k) {
    if (bounded && moved > candidates_limit(nl_) * (1.0 - kBoundMargin)) {
      moved2 = moved2_since_candidates(state_, nl_, force_.simd);
      moved = std::sqrt(moved2) * (1.0 + kMeasuredMargin);
      bounded = false;
      ++displacement_passes_;
    }
    const bool rebuild_now = needs_rebuild(state_, nl_, force_.simd, moved2);
    clock.lap(Stage::neighbor_check);
    if (rebuild_now) {
      rebuild(state_, nl_, scratch_, true);
      clock.lap(Stage::neighbor_rebuild);
    }
    if (step_ + 1 == flow_steps_) set_incline();  // the flow stage ends with this step's force
    const std::optional<double> since = rebuild_now ? std::nullopt : std::optional<double>(moved2);
    // Past the thresholds automatic detection takes the way its trial timed
    // (force.hpp, DetectionTrial); the force stage of a trial step is timed.
    const bool tried = force_.detection == Detection::automatic &&
                       nl_.candidate.size() > (tangential ? kFlatPairs : kFlatPairsFrictionless);
    const bool timed = tried && detection_trial_.timing();
    const DetectionWay way = tried ? detection_trial_.way() : DetectionWay{};
    force_.past_threshold = way.detection;
    force_.one_pass_ahead = way.one_pass_ahead;
    const auto t0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const auto trial_took = [&] {
      if (tried)
        detection_trial_.took(timed ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() : 0.0,
                              !rebuild_now);
    };
    if (k + 1 < n && fold_steps_) {
      StepTurn turn;
      turn.dt = dt;
      turn.tangential = tangential;
      turn.simd = force_.simd;
      turn.uniform = force_.uniform;
      turn.mobile_sums_zero = sums_zero;
      turn.measure_displacement = measure;
      const std::int64_t choices = nl_.candidate_choices;
      compute_forces(state_, nl_, force_, profile_, since, History::advance, &turn);
      trial_took();
      // (A choice this stage took x_at_candidates before the turn's drift.)
      const double before = nl_.candidate_choices != choices ? 0.0 : moved;
      const double step_bound = drift_bound(0.0, dt, turn.speed_max, reach);
      reach += step_bound;
      if (measure) {
        moved2 = turn.moved2;
        moved = std::sqrt(moved2) * (1.0 + kMeasuredMargin);
      } else {
        moved = drift_bound(before, dt, turn.speed_max, reach);
        moved2 = moved * moved;
        ++bounded_steps_;
      }
      bounded = !measure;
      // Bound while it would last bound_lookahead_ more steps at this speed.
      measure = !(moved + bound_lookahead_ * step_bound < candidates_limit(nl_) * (1.0 - kBoundMargin));
      sums_zero = true;
      ++step_;
      clock = StageClock(profile_);
      continue;
    }
    compute_forces(state_, nl_, force_, profile_, since);
    trial_took();
    clock = StageClock(profile_);
    final_integrate(state_, dt, tangential, force_.simd, force_.uniform);
    clock.lap(Stage::integration);
    ++step_;
    if (k + 1 < n) {  // (unfolded: the next step's first half as a pass of its own)
      initial_integrate(state_, dt, tangential, force_.simd, force_.uniform);
      clock.lap(Stage::integration);
      moved2 = moved2_since_candidates(state_, nl_, force_.simd);
      sums_zero = false;
    }
  }
  // Between steps the list holds every pair's history (neighbor.hpp,
  // candidate_shear): what measurements, checkpoints and tests read.
  sync_history(nl_);
  clock.lap(Stage::force_scatter);
}

double Simulation::ke_per_grain() const { return granstudy::ke_per_grain(state_, force_.tangential); }

Thermo Simulation::thermo() const { return thermo_with(ke_per_grain()); }

Thermo Simulation::thermo_with(double ke) const {
  Thermo t;
  t.step = step_;
  t.time = static_cast<double>(step_) * force_.contact.dt;
  t.ke_per_grain = ke;
  const double n = static_cast<double>(std::max<std::size_t>(state_.n_mobile, 1));
  if (force_.tangential && t.ke_per_grain > 0.0)
    t.rotational_share = rotational_ke_per_grain(state_) / t.ke_per_grain;
  t.contacts_per_grain = static_cast<double>(nl_.touching) / n;
  t.neighbor_builds = nl_.builds;
  return t;
}

std::string Simulation::failure_reason() const {
  for (std::size_t i = 0; i < state_.n_mobile; ++i) {
    const Vec3& q = state_.x[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(state_.v[i].z))
      return "non-finite position or velocity (NaN): the time step is too large for this stiffness";
    if (params_.bed && state_.n_bed() > 0 && q.z < -1.0) return "a grain was lost through the bed";
  }
  return {};
}

RunResult Simulation::run(const RunControl& control) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  run_start_ = t0;
  in_run_ = true;
  const std::int64_t step0 = step_;
  RunResult result;
  auto finish = [&](RunStatus st, std::string why) {
    const double elapsed = std::chrono::duration<double>(clock::now() - t0).count();
    wall_s_ += elapsed;
    in_run_ = false;
    result.status = st;
    result.reason = std::move(why);
    result.steps = step_;
    result.ke_per_grain = ke_per_grain();
    result.wall_s = wall_s_;
    result.particle_steps_per_s =
        elapsed > 0 ? static_cast<double>(step_ - step0) * static_cast<double>(state_.n_mobile) / elapsed : 0.0;
    return result;
  };
  const std::int64_t every = params_.ke_check_every;
  // The stall window in steps (0: never; a window beyond any run is never too).
  const double stall_window = std::ceil(params_.stall_time / force_.contact.dt);
  const std::int64_t stall_steps = stall_window < 4e18 ? static_cast<std::int64_t>(stall_window) : 0;
  const FlushSubnormals fp(flush_subnormals_);
  while (true) {
    // Run to the next check point on the global step grid, so a restored run
    // checks at exactly the same steps as an uninterrupted one.
    const std::int64_t next = std::min((step_ / every + 1) * every, params_.max_steps);
    advance(next - step_);
    StageClock check_clock(profile_);
    const double ke = ke_per_grain();
    if (!std::isfinite(ke)) return finish(RunStatus::failed, "non-finite kinetic energy (NaN)");
    if (std::string why = failure_reason(); !why.empty()) return finish(RunStatus::failed, why);
    check_clock.lap(Stage::ke_check);
    // During a flow stage the pile is meant to move: the stop and the stall
    // rule start at its end (docs/model.md "Flow arrest").
    const bool flowing = step_ < flow_steps_;
    if (!flowing && ke < params_.ke_stop && stall_.pour_over(ke)) return finish(RunStatus::converged, {});
    if (!flowing && stall_.observe(ke, step_, stall_steps)) {
      std::string why = describe_stall(state_, nl_, force_, stall_, step_, ke, params_.stall_time);
      if (flow_steps_ > 0 && still_flowing(state_, force_)) {
        char head[96];
        std::snprintf(head, sizeof head, "did not arrest at %g degrees (the KE spread over the pile): ", params_.tilt);
        return finish(RunStatus::did_not_arrest, head + why);
      }
      return finish(RunStatus::stalled, std::move(why));
    }
    if (step_ >= params_.max_steps)
      return finish(RunStatus::not_converged, "max_steps reached before ke_stop (KE per grain " +
                                                  std::to_string(ke) + ")");
    if (control.on_check) {
      RunProgress pr;
      pr.step = step_;
      pr.ke_per_grain = ke;
      pr.ke_stop = params_.ke_stop;
      pr.elapsed_s = std::chrono::duration<double>(clock::now() - t0).count();
      pr.steps_per_second = pr.elapsed_s > 0 ? static_cast<double>(step_ - step0) / pr.elapsed_s : 0.0;
      pr.thermo = thermo_with(ke);  // (the check's KE, not summed again)
      pr.flow_steps_left = flowing ? flow_steps_ - step_ : 0;
      if (!control.on_check(pr)) return finish(RunStatus::interrupted, "paused");
    }
  }
}

}  // namespace granstudy
