// Neighbor stage: cell binning plus a Verlet list with a skin (docs/model.md
// conventions as LAMMPS "neighbor SKIN bin"). A half list: each pair appears
// once, owned by its mobile grain of lower index; bed-bed pairs are never built.
// Per-contact tangential history lives in a flat array aligned with the list
// and is carried across rebuilds by grain tags, across periodic images too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "engine/simd.hpp"
#include "engine/state.hpp"

namespace granstudy {

// The contact skin's range (NeighborList::contact_skin). The smallest skin
// is a settled pile's. With friction 0.00125 d: a tenth fewer candidates
// than 0.01 d, whose open ones each cost a history reset. Without, an open
// candidate costs less than choosing them more often: 0.01 d. The largest,
// a pour's, just under the list's skin (SimParams::skin, 0.1 d): 0.08 d
// chose less often than 0.04 d (measured: docs/performance.md "Contact skin").
inline constexpr double kContactSkin = 0.00125, kContactSkinFrictionless = 0.01, kContactSkinMax = 0.08;
inline constexpr double smallest_contact_skin(bool tangential) {
  return tangential ? kContactSkin : kContactSkinFrictionless;
}

// What a choice of the candidates costs, per listed pair, in force stages'
// tests of one open candidate: 1.7 ns an open candidate and 8.5 ns a listed
// pair on the 2000-grain pile, 4.4 and 12 ns on the poured 20,000, ≈ 2.5 and
// ≈ 25 ns on the poured 500,000, whose choices also slow the next stages'
// scatter (docs/performance.md "Contact skin"). And the least saving, in open
// candidates per grain and force stage, for which the skin moves.
inline constexpr double kChoiceCostPerListedPair = 4.0, kSkinMoveLeast = 0.01;

// How many listed pairs a choice found within half its skin, within it and
// within twice it (NeighborList::candidate_counts).
struct SkinCounts {
  std::size_t narrower = 0, at = 0, wider = 0;
};

// The contact skin for the next candidates, from the last ones: chosen with
// `skin` among `listed` pairs of `grains` mobile grains, they lasted `lasted`
// force stages. A force stage tests every candidate and a choice walks the
// whole list, so each skin costs its candidates plus a choice every
// `lasted` stages, which scales with the skin (how far a grain moves before
// it is chosen again). The skin halves or doubles, within [smallest,
// kContactSkinMax], when that saves at least kSkinMoveLeast per grain and
// stage; else it stays. A pure function of counts: the same skin on every
// machine, and any skin finds the same contacts in the same order (the bits).
double next_contact_skin(double skin, double smallest, std::int64_t lasted, std::size_t listed, SkinCounts counts,
                         std::size_t grains);

struct NeighborList {
  double skin = 0.1;
  bool tangential = true;  // keep the tangential history (SimParams::tangential(); false on the frictionless fast path)

  // CSR: pairs of owner i are k in [offset[i], offset[i+1]).
  std::vector<std::int32_t> offset;
  std::vector<std::int32_t> partner;
  // Periodic image of the partner: separation = x[i] - (x[j] + image * L).
  std::vector<std::int8_t> image_x, image_y;
  std::vector<Vec3> shear;  // tangential elastic displacement s (docs/model.md), per pair

  std::vector<Vec3> x_at_build;  // mobile positions when the list was built
  std::int64_t builds = 0;

  // Contact candidates, an inner Verlet shell: the listed pairs whose gap was
  // under contact_skin when they were chosen, per owner in list order. No
  // other pair can touch until a grain has moved contact_skin/2 from
  // x_at_candidates, so the force stage tests only these: the same contacts
  // in the same order, the same bits (refresh_candidates). Derived data: never
  // checkpointed, chosen again whenever it may be stale.
  double contact_skin = kContactSkin;
  // The contact skin adapts to how fast the grains move (refresh_candidates,
  // next_contact_skin): fast grains (a pour, a collapse), whose candidates are
  // chosen again within a few stages, widen it, up to kContactSkinMax; slow
  // ones narrow it back, to smallest_contact_skin(tangential). Any skin finds
  // the same contacts in the same order: the same bits
  // (Shortcuts.ContactCandidatesGiveTheEveryPairBits, AdaptiveContactSkin...).
  bool adapt_contact_skin = true;
  std::int64_t force_stages = 0;           // refresh_candidates calls
  std::int64_t force_stage_of_choice = 0;  // force_stages at the last choice
  SkinCounts candidate_counts;             // at the last choice, around candidates_skin
  std::vector<std::int32_t> candidate_offset;  // CSR over owners, as `offset`
  std::vector<std::int32_t> candidate;         // list index k, ascending within an owner
  // Per candidate, what the force stage reads of its pair, so that it reads
  // it in one stream: the partner j, and the image offsets image_x * Lx and
  // image_y * Ly (the products it would form, so the same bits).
  std::vector<std::int32_t> candidate_partner;
  std::vector<std::int32_t> candidate_owner;  // the owner i of each candidate (flat detection, pair_loop.hpp)
  std::vector<double> candidate_shift_x, candidate_shift_y;
  std::vector<Vec3> x_at_candidates;
  // The force stage's working copy of the candidates' tangential history,
  // aligned with them, so that it reads and writes it in the candidates'
  // stream, not at the list index (measured: docs/performance.md "Cost
  // against N"). `shear` stays the history: between calls of
  // Simulation::step and at a rebuild it holds every pair's (sync_history); a
  // choice reads an old candidate's from the copy as it walks the list.
  // candidate_shear_ahead: the copy is ahead of `shear` (a force stage
  // advanced it, or a choice took it over); candidate_shear_loaded: the copy
  // is the candidates' history.
  std::vector<Vec3> candidate_shear;
  bool candidate_shear_loaded = false;
  bool candidate_shear_ahead = false;
  std::vector<std::int32_t> candidate_before;  // the choice's scratch: the candidates and copy it replaces
  std::vector<Vec3> candidate_shear_before;
  // How far the grains had moved from x_at_build when the candidates were
  // chosen (the largest displacement): with the displacement since the choice
  // it bounds every displacement since the build (needs_rebuild).
  double candidates_drift = 0.0;
  std::int64_t candidates_of_build = -1;  // `builds` when they were chosen
  double candidates_skin = 0.0;           // contact_skin when they were chosen
  std::int64_t candidate_choices = 0;
  // Pairs that touched in the last force stage: it picks how contact
  // detection runs (pair_loop.hpp), which changes no result.
  std::size_t touching = 0;
  // How far ahead in the grain order an owner's partners reach: the median
  // over owners of the largest partner index less the owner's (one layer or
  // sheet of cells, cell_grid.hpp: the grains one cell up the slowest axis). There the pair
  // loop meets grains it has not touched yet in this step, and asks the
  // memory for them that far ahead (pair_loop.hpp). 0 for a pile whose grains
  // fit the caches (under kLeadGrains), which gains nothing from it. Derived
  // at each build; changes no result.
  std::size_t lead = 0;

  std::size_t pairs() const { return partner.size(); }
};

// Mobile grains from which the pair loop fetches its leading partners ahead
// (NeighborList::lead): below it the grains' arrays fit the L2 cache
// (measured, docs/performance.md "Cost against N").
constexpr std::size_t kLeadGrains = 6000;

// Scratch memory of the builder, reused between builds (no allocation in steady state).
struct NeighborScratch {
  std::vector<std::int32_t> cell_count, cell_start, binned, cell_of;
  std::vector<std::int32_t> perm;
  std::vector<std::int32_t> hist_start, hist_partner;
  std::vector<Vec3> hist_shear;
  std::vector<Vec3> tmp_vec;
  std::vector<double> tmp_double;
  std::vector<std::int32_t> tmp_int;
};

// The largest squared displacement of a mobile grain since the contact
// candidates were chosen, or +infinity when they are stale (chosen for
// another list, contact skin or number of grains). Measured once per step, it
// serves both checks below.
double moved2_since_candidates(const GrainState& s, const NeighborList& nl, SimdPath path = SimdPath::sse2);

// How far a mobile grain may move from x_at_candidates before the candidates
// are chosen again (refresh_candidates): 0.45 of the contact skin.
inline double candidates_limit(const NeighborList& nl) { return 0.45 * nl.contact_skin; }

// An upper bound on every mobile grain's displacement from x_at_candidates
// once the grains have drifted again (x += dt v), from a bound before the
// drift, the drift's largest |v| component (StepTurn::speed_max) and a bound
// `coord` on every |x| component after it (Simulation::advance). In
// floating point a drift moves a coordinate by at most dt |v| (1 + u) + 2u |x|
// (u = 2^-53: the product's rounding and the sum's), a grain by √3 times the
// largest, and the last factor rounds this sum up; the triangle inequality
// does the rest. While the bound stays under candidates_limit (with a margin
// far above the rounding of a measured displacement) the measured one would
// be under it too, so the step can skip measuring it: the same decisions,
// the same bits (Simulation::advance).
inline double drift_bound(double bound, double dt, double speed, double coord) {
  constexpr double u = 0x1p-53;
  return (bound + 1.7320508075688774 * (dt * speed * (1.0 + 4.0 * u) + 4.0 * u * coord)) * (1.0 + 8.0 * u);
}

// True once any mobile grain has moved more than skin/2 since the last build
// (`path`: the instruction set of the check; the answer is the same on every
// path). With `since_candidates2` (moved2_since_candidates of the current
// positions) most steps need no pass over the grains: the displacement since
// the choice plus the candidates' drift bounds every displacement since the
// build (the triangle inequality), and while that bound stays under 90 % of
// skin/2 no grain can have moved skin/2, which is what the pass would find.
// Above it, the pass decides. Either way the same answer.
bool needs_rebuild(const GrainState& s, const NeighborList& nl, SimdPath path = SimdPath::sse2,
                   double since_candidates2 = std::numeric_limits<double>::infinity());

// The candidates' tangential history written back into the list's `shear`
// where a force stage advanced it (NeighborList::candidate_shear), so that
// `shear` holds every pair's; the copy is loaded again at the next force
// stage. Call before reading or writing `shear` outside Simulation::step.
void sync_history(NeighborList& nl);

// Choose the contact candidates again when the list was rebuilt since, or a
// grain has moved close to contact_skin/2 since they were chosen. A listed pair
// left out is open now, so its history is forgotten now, as the pair loop
// would (docs/model.md). True when it chose. `since_candidates2`: the step's
// moved2_since_candidates, measured here when not given.
bool refresh_candidates(const GrainState& s, NeighborList& nl, SimdPath path = SimdPath::sse2,
                        std::optional<double> since_candidates2 = std::nullopt);

// Wrap positions into the box, optionally sort the mobile grains along the
// cell grid (better cache use), and rebuild the list, keeping history.
void rebuild(GrainState& s, NeighborList& nl, NeighborScratch& scratch, bool sort);
// Room in the list's arrays and the builder's scratch for a rebuild of `s`,
// a quarter more than it needs (as the builder's own arrays keep): every
// rebuild ends with it, and a list read back from a checkpoint (its arrays
// at their sizes, no scratch) gets it there, so that no rebuild of a dense
// phase allocates, in a resumed job as in a made one.
void make_room_for_rebuild(const GrainState& s, NeighborList& nl, NeighborScratch& scratch);

}  // namespace granstudy
