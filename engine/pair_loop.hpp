// The one pair loop (HOOMD's evaluator pattern): geometry, effective mass,
// periodic images and the tangential history here; the force law in the
// evaluator (contact_hooke.hpp, contact_hertz.hpp), run over batches of
// touching pairs by a SIMD kernel (contact_batch.hpp, contact_kernels.cpp).
//
// For each batch of up to ContactBatch::capacity touching pairs, in list order:
//   1. contact detection: separation of each tested pair (in the force stage
//      the list's contact candidates, neighbor.hpp; else every listed pair);
//      a touching one is gathered into the batch (an open one forgets its
//      history). For many candidates, in two branch-free passes over chunks
//      of all of them (ForceSettings::detection, force.hpp): a pile of more
//      than a few thousand grains touches in no pattern the CPU's branch
//      predictor can learn, a small pile does;
//   2. force law: the kernel over the whole batch;
//   3. scatter: `visit` sees each contact, in list order (the force stage adds
//      forces and torques; measurements record them); the new history goes
//      back where it was read: in the force stage the candidates' copy
//      (NeighborList::candidate_shear), which it reads and writes in the
//      candidates' order, else the list.
// The order of every floating-point operation is the order of a plain loop
// over the list, so batching changes no bit of any result.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>

#include "engine/contact_kernels.hpp"
#include "engine/force.hpp"
#include "engine/profile.hpp"

namespace granstudy {

// How far beyond NeighborList::lead the pair loop asks for grains (the
// median reach falls short of the pairs that reach furthest; measured at
// N = 98,000: docs/performance.md "Cost against N").
constexpr std::size_t kLeadAhead = 256;
// How far ahead flat detection asks for the candidates' own streams (owner,
// partner, image shifts, history copy), in candidates. Sequential as they
// are, the hardware leaves them late in a pile past the caches, where a
// dozen arrays stream at once: asking ahead gained 10 % at N = 512,000 with
// friction, 3 % without, 1 % on the poured 98,000 (128 to 512 alike;
// docs/performance.md "Cost against N"). From kLeadGrains on, as the lead.
constexpr std::int32_t kStreamAhead = 256;

struct PairLoopOptions {
  bool update_history = true;       // false: read-only, the list's history is left as it is
  // Fill ContactForce::fn_mag and ft_mag. Without it (the force stage of a
  // monodisperse scene) ContactInput's radii, rsq and m_eff are not filled in
  // either: such a visitor may use only i, j, k, del, dv and the force terms.
  bool magnitudes = false;
  StageProfile* profile = nullptr;  // charge detection, force law and scatter to their stages
  // Test only the list's contact candidates (neighbor.hpp), which the caller
  // has just refreshed (refresh_candidates): the force stage. Off: every listed pair.
  bool candidates = false;
};

// What the pair loop tells a folded force stage (integrate.hpp, StepTurn):
// turn(upto) once every pair of owners before `upto` is summed. NoTurn:
// nothing (measurements, tests, the last step before a check).
struct NoTurn {
  void operator()(std::size_t) const {}
};

namespace detail {

// Candidates: the force stage, which tests only the list's contact candidates
// (neighbor.hpp); the others (measurements) test every listed pair.
// `shear`: the history it advances, indexed as the tested pairs (the
// candidates' copy in the force stage, the list's otherwise). Returns how
// many pairs touched.
// Turn: called with the first owner not yet done after each batch's scatter
// (owners ascend and partners follow them, so those before it are done) and
// with n_mobile at the end.
// Ahead: whether the loop over owners asks for the grains `lead` ahead (given
// one; flat detection always does). A template argument, not a flag: the
// loop that asks is then the same code as without the choice (a run-time
// flag cost the 2000-grain frictionless pile 1.5 %, docs/performance.md).
template <bool Tangential, bool UpdateHistory, bool Uniform, bool TwoPass, bool Candidates, bool Flat, bool Ahead,
          class Visitor, class Turn = NoTurn>
std::size_t pair_loop(const GrainState& s, const NeighborList& nl, Vec3* shear, ContactKernel kernel,
                      const ContactParams& cp, const UniformGrains& u, StageProfile* profile, Visitor& visit,
                      Turn&& turn = Turn{}) {
  constexpr bool Turns = !std::is_same_v<std::remove_cvref_t<Turn>, NoTurn>;
  // A visitor that takes no list index, visit(i, j, input, force), gets none,
  // and then the loop carries none unless the history needs it.
  constexpr bool VisitorTakesPair =
      std::is_invocable_v<Visitor&, std::size_t, std::size_t, std::size_t, const ContactInput&, const ContactForce&>;
  constexpr bool KeepPair = VisitorTakesPair || (Tangential && UpdateHistory);
  const std::size_t n_mobile = s.n_mobile;
  const double Lx = s.Lx, Ly = s.Ly;
  const Vec3* __restrict x = s.x.data();
  const Vec3* __restrict v = s.v.data();
  const Vec3* __restrict w = s.omega.data();
  const double* __restrict rad = s.radius.data();
  const double* __restrict mass = s.mass.data();
  // The pairs of owner i: row[i] to row[i+1] of the candidates, or of the list.
  const std::int32_t* __restrict row = Candidates ? nl.candidate_offset.data() : nl.offset.data();
  const std::int32_t* __restrict candidate = nl.candidate.data();
  // The partner and image of tested pair c: a candidate carries them (in one
  // stream), a listed pair has them in the list.
  const std::int32_t* __restrict partner = Candidates ? nl.candidate_partner.data() : nl.partner.data();
  const std::int8_t* __restrict imx = nl.image_x.data();
  const std::int8_t* __restrict imy = nl.image_y.data();
  const double* __restrict shift_x = nl.candidate_shift_x.data();
  const double* __restrict shift_y = nl.candidate_shift_y.data();
  // A tested pair's history: at its candidate c, or at its list index. The
  // loop carries that index as k; a visitor that takes the pair gets its list index.
  const Vec3* history = Tangential ? (Candidates ? nl.candidate_shear.data() : nl.shear.data()) : nullptr;

  // (Copies, so that they stay in registers across the batch's stores.)
  const double radius_u = u.radius, mass_u = u.mass;
  StageClock clock(profile);
  ContactBatch b;
  b.radius = u.radius;
  b.meff_grain = u.meff_pair;
  b.meff_bed = u.mass;
  b.n_mobile = static_cast<std::int32_t>(n_mobile);
  std::size_t nb = 0;  // contacts in the batch so far (a register; b.n is set at the flush)
  std::size_t touching = 0;
  const auto flush = [&]() {
    b.n = nb;
    clock.lap(Stage::contact_detection);
    kernel(cp, b);
    clock.lap(Stage::force_law);
    for (std::size_t t = 0; t < b.n; ++t) {
      const auto i = static_cast<std::size_t>(b.i[t]), j = static_cast<std::size_t>(b.j[t]);
      if constexpr (KeepPair) {
        const auto k = static_cast<std::size_t>(b.pair[t]);
        if constexpr (Tangential && UpdateHistory) shear[k] = b.shear(t);
        if constexpr (VisitorTakesPair)
          visit(i, j, Candidates ? static_cast<std::size_t>(candidate[k]) : k, b.input(t), b.force(t));
        else visit(i, j, b.input(t), b.force(t));
      } else {
        visit(i, j, b.input(t), b.force(t));
      }
    }
    touching += nb;
    nb = 0;
    clock.lap(Stage::force_scatter);
    if constexpr (Turns) {
      turn(static_cast<std::size_t>(b.i[b.n - 1]));  // (the last pair's owner may have more)
      clock.lap(Stage::integration);
    }
  };
  const auto finish = [&]() {
    if (nb > 0) flush();
    if constexpr (Turns) {
      turn(n_mobile);
      clock.lap(Stage::integration);
    }
    return touching;
  };

  // One touching pair into the batch (its separation and squared distance
  // already formed); a full batch goes through the force law.
  const auto gather = [&](std::size_t i, double ri, double mi, std::int32_t k, std::size_t j, const Vec3& del,
                          double rsq) {
    const auto kk = static_cast<std::size_t>(k);
    const double rj = Uniform ? radius_u : rad[j];
    const std::size_t t = nb++;
    if constexpr (KeepPair) b.pair[t] = k;
    b.i[t] = static_cast<std::int32_t>(i);
    b.j[t] = static_cast<std::int32_t>(j);
    b.dx[t] = del.x;
    b.dy[t] = del.y;
    b.dz[t] = del.z;
    if constexpr (!Uniform) {  // (with Uniform, the kernel forms these: contact_batch.hpp)
      b.rsq[t] = rsq;
      b.radi[t] = ri;
      b.radj[t] = rj;
      // m_eff = m_i m_j/(m_i+m_j); against a fixed bed sphere m_eff = m_i (docs/model.md).
      b.meff[t] = j >= n_mobile ? mi : mi * mass[j] / (mi + mass[j]);
    }
    const Vec3 dv = v[i] - v[j];
    b.dvx[t] = dv.x;
    b.dvy[t] = dv.y;
    b.dvz[t] = dv.z;
    if constexpr (Tangential) {
      const Vec3 rw = ri * w[i] + rj * w[j];
      b.rwx[t] = rw.x;
      b.rwy[t] = rw.y;
      b.rwz[t] = rw.z;
      const Vec3 sh = history[kk];
      b.sx[t] = sh.x;
      b.sy[t] = sh.y;
      b.sz[t] = sh.z;
    }
    if (nb == ContactBatch::capacity) flush();
  };

  // Two passes (TwoPass) over each chunk of an owner's listed pairs: which
  // touch, compacted without a branch, then the gather of the touching ones
  // and the reset of the opened ones, loops without a data-dependent branch.
  // One pass: one loop, a branch per pair. Both put the same contacts into
  // the batch in the same order: the same bits.
  constexpr std::int32_t chunk = 32;
  struct Compacted {  // one chunk's touching pairs (k, i, j, separation, r^2) and opened pairs (k)
    std::int32_t touch_k[chunk], touch_i[chunk], touch_j[chunk], open_k[chunk];
    double touch_rsq[chunk];
    Vec3 touch_del[chunk];
  };
  [[maybe_unused]] Compacted cmp;
  // Tested pair k (owner i, partner j) into the chunk's lists, without a
  // branch: its slot among the touching is written either way and kept only
  // if it touches; likewise among the opened.
  [[maybe_unused]] const auto compact = [&](int& nt, int& no, std::int32_t k, std::size_t i, std::size_t j,
                                            const Vec3& del, double rsq, bool touches) {
    if constexpr (KeepPair) cmp.touch_k[nt] = k;
    cmp.touch_i[nt] = static_cast<std::int32_t>(i);
    cmp.touch_j[nt] = static_cast<std::int32_t>(j);
    cmp.touch_del[nt] = del;
    cmp.touch_rsq[nt] = rsq;
    if constexpr (Tangential && UpdateHistory) cmp.open_k[no] = k;
    nt += touches ? 1 : 0;
    no += touches ? 0 : 1;
  };
  // The chunk's second pass: the opened pairs forget s, the touching ones are gathered.
  [[maybe_unused]] const auto gather_compacted = [&](int nt, int no) {
    if constexpr (Tangential && UpdateHistory)
      for (int q = 0; q < no; ++q) shear[static_cast<std::size_t>(cmp.open_k[q])] = Vec3{};  // opened: forget s
    for (int q = 0; q < nt; ++q) {
      const auto i = static_cast<std::size_t>(cmp.touch_i[q]);
      gather(i, Uniform ? radius_u : rad[i], Uniform ? mass_u : mass[i], KeepPair ? cmp.touch_k[q] : 0,
             static_cast<std::size_t>(cmp.touch_j[q]), cmp.touch_del[q], cmp.touch_rsq[q]);
    }
  };
  // The grains the loop meets first in this step lie about `lead` owners
  // ahead (neighbor.hpp): ask for their state and the force sums the scatter
  // will add to, while the owners before them are worked on.
  const std::size_t lead = nl.lead + kLeadAhead;
  const Vec3* fsum = s.f.data();
  const Vec3* tsum = s.torque.data();
  if constexpr (Flat) {
    // Flat: the two passes over chunks of all candidates, each with its owner,
    // so that no loop ends where an owner's candidates end (an owner's count
    // is what a large pile's predictor cannot learn). The same contacts in
    // the same order as the loops over owners below.
    static_assert(Candidates && TwoPass);
    const std::int32_t* __restrict owner = nl.candidate_owner.data();
    const auto nc = static_cast<std::int32_t>(nl.candidate.size());
    const std::size_t last = n_mobile > 0 ? n_mobile - 1 : 0;
    for (std::int32_t c0 = 0; c0 < nc; c0 += chunk) {
      const auto c1 = std::min(c0 + chunk, nc);
      if (nl.lead != 0) {
        const std::size_t p = std::min(static_cast<std::size_t>(owner[c0]) + lead, last);
        for (std::size_t q = p; q < std::min(p + 12, n_mobile); q += 3) {
          __builtin_prefetch(&x[q]);
          __builtin_prefetch(&v[q]);
          __builtin_prefetch(&fsum[q], 1);
          if constexpr (Tangential) {
            __builtin_prefetch(&w[q]);
            __builtin_prefetch(&tsum[q], 1);
          }
        }
      }
      if (nl.lead != 0 && c0 + kStreamAhead + chunk <= nc) {
        const auto a = static_cast<std::size_t>(c0 + kStreamAhead);  // (one chunk, kStreamAhead on)
        __builtin_prefetch(&owner[a]);
        __builtin_prefetch(&owner[a + 16]);
        __builtin_prefetch(&partner[a]);
        __builtin_prefetch(&partner[a + 16]);
        for (std::size_t q = 0; q < chunk; q += 8) {
          __builtin_prefetch(&shift_x[a + q]);
          __builtin_prefetch(&shift_y[a + q]);
        }
        if constexpr (Tangential)
          for (std::size_t q = 0; q < 3 * chunk; q += 8) __builtin_prefetch(&history[a + q / 3], 1);
      }
      int nt = 0, no = 0;
      for (auto c = c0; c < c1; ++c) {
        const auto cc = static_cast<std::size_t>(c);
        const auto i = static_cast<std::size_t>(owner[c]);
        const std::int32_t k = KeepPair ? c : 0;
        const auto j = static_cast<std::size_t>(partner[c]);
        const Vec3 xi = x[i];
        const Vec3 del{xi.x - x[j].x - shift_x[cc], xi.y - x[j].y - shift_y[cc], xi.z - x[j].z};
        const double rsq = norm2(del), radsum = Uniform ? radius_u + radius_u : rad[i] + rad[j];
        compact(nt, no, k, i, j, del, rsq, rsq < radsum * radsum);
      }
      gather_compacted(nt, no);
    }
    return finish();
  }
  for (std::size_t i = 0; i < n_mobile; ++i) {
    if (Ahead && nl.lead != 0 && i + lead < n_mobile) {
      const std::size_t p = i + lead;
      __builtin_prefetch(&x[p]);
      __builtin_prefetch(&v[p]);
      __builtin_prefetch(&fsum[p], 1);
      if constexpr (Tangential) {
        __builtin_prefetch(&w[p]);
        __builtin_prefetch(&tsum[p], 1);
      }
    }
    const Vec3 xi = x[i];
    const double ri = Uniform ? radius_u : rad[i], mi = Uniform ? mass_u : mass[i];
    // Tested pair c (a candidate, or list index c) with partner j.
    const auto separation = [&](std::int32_t c, std::size_t j) {
      const auto cc = static_cast<std::size_t>(c);
      const double sx = Candidates ? shift_x[cc] : imx[cc] * Lx, sy = Candidates ? shift_y[cc] : imy[cc] * Ly;
      return Vec3{xi.x - x[j].x - sx, xi.y - x[j].y - sy, xi.z - x[j].z};
    };
    const auto contact_distance = [&](std::size_t j) { return ri + (Uniform ? radius_u : rad[j]); };
    if constexpr (TwoPass) {
      for (auto c0 = row[i]; c0 < row[i + 1]; c0 += chunk) {
        const auto c1 = std::min(c0 + chunk, row[i + 1]);
        int nt = 0, no = 0;
        for (auto c = c0; c < c1; ++c) {
          const std::int32_t k = KeepPair ? c : 0;
          const auto j = static_cast<std::size_t>(partner[c]);
          const Vec3 del = separation(c, j);
          const double rsq = norm2(del), radsum = contact_distance(j);
          compact(nt, no, k, i, j, del, rsq, rsq < radsum * radsum);
        }
        gather_compacted(nt, no);
      }
    } else {
      for (auto c = row[i]; c < row[i + 1]; ++c) {
        const std::int32_t k = KeepPair ? c : 0;
        const auto j = static_cast<std::size_t>(partner[c]);
        const Vec3 del = separation(c, j);
        const double rsq = norm2(del), radsum = contact_distance(j);
        if (rsq >= radsum * radsum) {
          if constexpr (Tangential && UpdateHistory) shear[static_cast<std::size_t>(k)] = Vec3{};  // opened: forget s
          continue;
        }
        gather(i, ri, mi, k, j, del, rsq);
      }
    }
  }
  return finish();
}

}  // namespace detail

// How contact detection runs (force.hpp, Detection): in the force stage past
// kFlatPairs candidates (kFlatPairsFrictionless without friction) the way the
// run's trial timed faster (ForceSettings::past_threshold); two passes per owner elsewhere where a
// long list (kTwoPassPairs) has many open pairs (kTwoPassOpen, from the last
// force stage's count). Every way gives the same bits.
inline Detection chosen_detection(const ForceSettings& fs, const NeighborList& nl, bool candidates) {
  if (fs.detection == Detection::flat) return candidates ? Detection::flat : Detection::two_pass;
  if (fs.detection != Detection::automatic) return fs.detection;
  if (candidates)
    return nl.candidate.size() > (fs.tangential ? kFlatPairs : kFlatPairsFrictionless) ? fs.past_threshold
                                                                                       : Detection::one_pass;
  const std::size_t tested = nl.pairs();
  const double open = tested > 0 ? 1.0 - static_cast<double>(nl.touching) / static_cast<double>(tested) : 0.0;
  return tested > kTwoPassPairs && open > kTwoPassOpen ? Detection::two_pass : Detection::one_pass;
}

// Every touching pair of the list, with its force, shown to
// visit(i, j, k, const ContactInput&, const ContactForce&) in list order (k:
// the pair's index in the list), or to visit(i, j, const ContactInput&,
// const ContactForce&), which the loop then spares carrying k.
// With update_history the tangential history in `nl` advances one step (the
// force stage); without, `nl` is only read (measurements, tests).
// `turn` (integrate.hpp, StepTurn): told after each batch which owners are
// done (the force stage of a folded step).
template <class Visitor, class Turn = NoTurn>
void for_each_contact(const GrainState& s, NeighborList& nl, const ForceSettings& fs, const PairLoopOptions& opt,
                      Visitor&& visit, Turn&& turn = Turn{}) {
  KernelChoice choice;
  choice.law = fs.law;
  choice.tangential = fs.tangential;
  choice.update_history = opt.update_history;
  choice.magnitudes = opt.magnitudes;
  choice.simd = fs.simd;
  choice.uniform = fs.uniform.on && opt.update_history && !opt.magnitudes;
  const ContactKernel kernel = contact_kernel(choice);
  // The force stage advances the candidates' copy of the history (loaded by
  // refresh_candidates); every other loop reads and writes the list's.
  if (!opt.candidates) sync_history(nl);
  Vec3* shear = opt.candidates ? nl.candidate_shear.data() : nl.shear.data();
  if (opt.candidates && opt.update_history && fs.tangential) nl.candidate_shear_ahead = true;
  const UniformGrains& u = fs.uniform;
  const ContactParams& cp = fs.contact;
  using yes = std::true_type;
  using no = std::false_type;
  // The force stage of the paper's monodisperse scenes takes the constant
  // radii and masses; everything else the per-grain arrays.
  const auto run = [&](auto two_pass, auto candidates, auto flat, auto ahead) {
    constexpr bool TP = decltype(two_pass)::value, C = decltype(candidates)::value, F = decltype(flat)::value,
                   A = decltype(ahead)::value;
    const auto loop = [&](auto tangential, auto update_history, auto uniform) {
      nl.touching = detail::pair_loop<decltype(tangential)::value, decltype(update_history)::value,
                                      decltype(uniform)::value, TP, C, F, A>(s, nl, shear, kernel, cp, u, opt.profile,
                                                                             visit, turn);
    };
    if (fs.tangential) {
      if (!opt.update_history) loop(yes{}, no{}, no{});
      else if (choice.uniform) loop(yes{}, yes{}, yes{});
      else loop(yes{}, yes{}, no{});
    } else {
      if (choice.uniform) loop(no{}, no{}, yes{});
      else loop(no{}, no{}, no{});
    }
  };
  const Detection how = chosen_detection(fs, nl, opt.candidates);
  const bool two_pass = how != Detection::one_pass, flat = how == Detection::flat;
  if (opt.candidates) {
    // (One pass asks ahead unless the trial found it faster not to: ForceSettings::one_pass_ahead.)
    if (flat) run(yes{}, yes{}, yes{}, yes{});
    else if (two_pass) run(yes{}, yes{}, no{}, yes{});
    else if (fs.one_pass_ahead) run(no{}, yes{}, no{}, yes{});
    else run(no{}, yes{}, no{}, no{});
  } else {
    if (two_pass) run(yes{}, no{}, no{}, yes{});
    else run(no{}, no{}, no{}, yes{});
  }
}

// Read-only: the contacts of the current state, the list left untouched. Its
// history must be the list's (sync_history; so it is between Simulation::step calls).
template <class Visitor>
void for_each_contact(const GrainState& s, const NeighborList& nl, const ForceSettings& fs, Visitor&& visit) {
  if (nl.candidate_shear_ahead)
    throw std::logic_error("for_each_contact: the list's history is behind its candidates' (sync_history first)");
  KernelChoice choice;
  choice.law = fs.law;
  choice.tangential = fs.tangential;
  choice.update_history = false;
  choice.magnitudes = true;
  const ContactKernel kernel = contact_kernel(choice);
  const UniformGrains u{};
  if (fs.tangential)
    detail::pair_loop<true, false, false, false, false, false, true>(s, nl, nullptr, kernel, fs.contact, u, nullptr,
                                                                     visit);
  else
    detail::pair_loop<false, false, false, false, false, false, true>(s, nl, nullptr, kernel, fs.contact, u, nullptr,
                                                                      visit);
}

}  // namespace granstudy
