#include "engine/checkpoint.hpp"

#include <bit>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <algorithm>
#include <limits>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/arithmetic.hpp"
#include "engine/hash.hpp"
#include "engine/simulation.hpp"

namespace granstudy {

// The blob is the machine's own bytes, written as they lie in memory: the
// format says little-endian, so only a little-endian machine may write it.
static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian: port BlobWriter/BlobReader first");

namespace {

constexpr char kMagic[8] = {'G', 'R', 'A', 'N', 'S', 'T', 'C', 'K'};

class BlobWriter {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    out_.append(s);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class BlobReader {
 public:
  explicit BlobReader(std::string_view in) : in_(in) {}
  template <class T>
  T pod() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    const auto n = pod<std::uint64_t>();
    if (n > (in_.size() - pos_) / sizeof(T)) throw CheckpointError("checkpoint truncated (array)");
    v.resize(n);
    if (n) std::memcpy(v.data(), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(in_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  bool done() const { return pos_ == in_.size(); }
  std::size_t remaining() const { return in_.size() - pos_; }

 private:
  void need(std::size_t n) const {
    if (in_.size() - pos_ < n) throw CheckpointError("checkpoint truncated");
  }
  std::string_view in_;
  std::size_t pos_ = 0;
};

}  // namespace

// A restored state must be safe to step: the checksum guards against
// accidents, these checks against a blob that is well formed but not one
// the engine wrote (found by fuzzing, tests/fuzz/fuzz_checkpoint.cpp).
void validate_restored(const GrainState& s, const NeighborList& nl, bool tangential) {
  const auto bad = [](const std::string& what) { throw CheckpointError("checkpoint holds an impossible state: " + what); };
  const std::size_t n = s.x.size();
  if (n == 0 || s.n_mobile == 0) bad("no grains");
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) bad("too many grains");
  if (!(std::isfinite(s.Lx) && std::isfinite(s.Ly) && s.Lx > 0 && s.Ly > 0)) bad("box size");
  const auto finite = [](const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); };
  double rmax = 0.0;
  std::vector<char> seen(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(s.x[i]) || !finite(s.v[i]) || !finite(s.omega[i]) || !finite(s.f[i]) || !finite(s.torque[i]))
      bad("a non-finite position, velocity or force");
    if (!(std::isfinite(s.radius[i]) && s.radius[i] > 0 && std::isfinite(s.mass[i]) && s.mass[i] > 0))
      bad("a radius or mass that is not positive");
    rmax = std::max(rmax, s.radius[i]);
    const auto t = s.tag[i];
    if (t < 0 || static_cast<std::size_t>(t) >= n || seen[static_cast<std::size_t>(t)]) bad("grain tags");
    seen[static_cast<std::size_t>(t)] = 1;
  }
  // The neighbor grid's limits (neighbor.cpp make_grid): 3 to 1e5 cells of d + skin.
  const double cell = 2.0 * rmax + nl.skin;
  if (s.Lx < 3.0 * cell || s.Ly < 3.0 * cell || s.Lx > 1e5 * cell || s.Ly > 1e5 * cell) bad("the box size for the grains");
  for (std::size_t i = 0; i < n; ++i)
    if (s.x[i].x < -s.Lx || s.x[i].x > 2.0 * s.Lx || s.x[i].y < -s.Ly || s.x[i].y > 2.0 * s.Ly)
      bad("a grain far outside the periodic box");
  if (nl.offset.front() != 0 || static_cast<std::size_t>(nl.offset.back()) != nl.partner.size()) bad("list offsets");
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    if (nl.offset[i + 1] < nl.offset[i]) bad("list offsets");
  for (std::size_t k = 0; k < nl.partner.size(); ++k) {
    const auto j = nl.partner[k];
    if (j < 0 || static_cast<std::size_t>(j) >= n) bad("a neighbor index");
    if (nl.image_x[k] < -1 || nl.image_x[k] > 1 || nl.image_y[k] < -1 || nl.image_y[k] > 1) bad("a periodic image");
  }
  if (tangential ? nl.shear.size() != nl.partner.size() : !(nl.shear.empty() || nl.shear.size() == nl.partner.size()))
    bad("tangential history");
  if (nl.x_at_build.size() != s.n_mobile) bad("list positions");
}

struct CheckpointAccess {
  static void write(const Simulation& sim, BlobWriter& w) {
    w.str(params_to_json(sim.params_).dump());
    w.pod(sim.step_);
    const double wall = sim.wall_s_ + (sim.in_run_ ? std::chrono::duration<double>(
                                                       std::chrono::steady_clock::now() - sim.run_start_).count()
                                                 : 0.0);
    w.pod(wall);
    w.pod(sim.stall_.ke_peak);
    w.pod(sim.stall_.ke_min);
    w.pod(sim.stall_.min_step);
    const GrainState& s = sim.state_;
    w.pod<std::uint64_t>(s.n_mobile);
    w.pod(s.Lx);
    w.pod(s.Ly);
    w.vec(s.x); w.vec(s.v); w.vec(s.omega); w.vec(s.f); w.vec(s.torque);
    w.vec(s.radius); w.vec(s.mass); w.vec(s.tag);
    const NeighborList& nl = sim.nl_;
    if (nl.candidate_shear_ahead) throw std::logic_error("checkpoint: the list's history is behind (sync_history)");
    w.vec(nl.offset); w.vec(nl.partner); w.vec(nl.image_x); w.vec(nl.image_y);
    w.vec(nl.shear); w.vec(nl.x_at_build);
    w.pod(nl.builds);
  }
  static void read(Simulation& sim, BlobReader& r) {
    sim.step_ = r.pod<std::int64_t>();
    sim.wall_s_ = r.pod<double>();
    sim.stall_.ke_peak = r.pod<double>();
    sim.stall_.ke_min = r.pod<double>();
    sim.stall_.min_step = r.pod<std::int64_t>();
    if (std::isnan(sim.stall_.ke_peak) || std::isnan(sim.stall_.ke_min) || sim.stall_.ke_peak < 0 ||
        sim.stall_.min_step < 0 || sim.stall_.min_step > sim.step_)
      throw CheckpointError("checkpoint holds an impossible state: the stall watch");
    GrainState& s = sim.state_;
    s.n_mobile = r.pod<std::uint64_t>();
    s.Lx = r.pod<double>();
    s.Ly = r.pod<double>();
    r.vec(s.x); r.vec(s.v); r.vec(s.omega); r.vec(s.f); r.vec(s.torque);
    r.vec(s.radius); r.vec(s.mass); r.vec(s.tag);
    NeighborList& nl = sim.nl_;
    r.vec(nl.offset); r.vec(nl.partner); r.vec(nl.image_x); r.vec(nl.image_y);
    r.vec(nl.shear); r.vec(nl.x_at_build);
    nl.builds = r.pod<std::int64_t>();
    nl.candidates_of_build = -1;  // (derived: chosen again, with their history copy)
    nl.candidate_shear_loaded = nl.candidate_shear_ahead = false;
    const std::size_t n = s.x.size();
    if (s.v.size() != n || s.omega.size() != n || s.f.size() != n || s.torque.size() != n ||
        s.radius.size() != n || s.mass.size() != n || s.tag.size() != n || s.n_mobile > n ||
        nl.offset.size() != s.n_mobile + 1 || nl.image_x.size() != nl.partner.size() ||
        nl.image_y.size() != nl.partner.size())
      throw CheckpointError("checkpoint arrays are inconsistent");
    validate_restored(s, nl, sim.force_.tangential);
    s.refresh_derived();  // (after the checks: it reads mass and radius of every grain)
    sim.force_.uniform = uniform_grains(s);
    make_room_for_rebuild(s, nl, sim.scratch_);  // (the arrays were read to their sizes, the scratch is empty)
  }
};

std::string Simulation::checkpoint() const {
  BlobWriter body;
  CheckpointAccess::write(*this, body);
  BlobWriter all;
  all.bytes().append(kMagic, sizeof kMagic);
  all.pod(kCheckpointVersion);
  all.pod(kArithmeticRevision);
  all.pod<std::uint64_t>(body.bytes().size());
  all.bytes().append(body.bytes());
  const std::uint64_t sum = fnv1a64(all.bytes());
  all.pod(sum);
  return std::move(all.bytes());
}

// The header of a checkpoint (magic, version, arithmetic revision, payload
// length) checked; the payload's place and length, the format version and
// the revision. The checksum is checked by restore() only. Versions 1
// (before the stall watch) and 2 (before the revision) are of revision 1:
// their headers are still read (to name their revision, and for the state
// bytes of a merge), their states no longer continued.
constexpr std::size_t kHeadBytesV2 = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
struct Payload {
  std::size_t head, length;
  std::uint32_t version, arithmetic;
};
Payload checked_payload(std::string_view blob) {
  if (blob.size() < kHeadBytesV2 + sizeof(std::uint64_t) || std::memcmp(blob.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError("not a granstudy checkpoint");
  BlobReader hdr(blob.substr(sizeof kMagic));
  const auto version = hdr.pod<std::uint32_t>();
  if (version < 1 || version > kCheckpointVersion)
    throw CheckpointError("checkpoint version " + std::to_string(version) + ", this build reads 1 to " +
                          std::to_string(kCheckpointVersion));
  const std::size_t head = kHeadBytesV2 + (version >= 3 ? sizeof(std::uint32_t) : 0);
  if (blob.size() < head + sizeof(std::uint64_t)) throw CheckpointError("checkpoint truncated");
  const std::uint32_t arithmetic = version >= 3 ? hdr.pod<std::uint32_t>() : 1;
  const auto len = hdr.pod<std::uint64_t>();
  if (len != blob.size() - head - sizeof(std::uint64_t)) throw CheckpointError("checkpoint truncated");
  return {head, len, version, arithmetic};
}

// The parameters a checkpoint was written for, read back through the
// parameter table: a key added since it was written takes its default.
// The step budget and the stall watch's patience are not the state's: a job
// that ran out of steps, or stalled, continues from its final state under a
// larger max_steps or a longer stall_time (db/study_life.cpp, register_study).
std::string stored_params_canonical(const std::string& stored, const SimParams& p) {
  try {
    SimParams q = params_from_json(nlohmann::json::parse(stored));
    q.max_steps = p.max_steps;
    q.stall_time = p.stall_time;
    return params_to_json(q).dump();
  } catch (const std::exception&) {
    throw CheckpointError("checkpoint parameters are unreadable");
  }
}

std::uint32_t checkpoint_arithmetic(std::string_view blob) { return checked_payload(blob).arithmetic; }

std::string checkpoint_state_bytes(std::string_view blob) {
  const auto [head, len, version, arithmetic] = checked_payload(blob);
  // Payload: params (u64 length + JSON), step (u64), wall time (double), then the state.
  BlobReader r(blob.substr(head, len));
  r.str();
  r.pod<std::int64_t>();
  const std::size_t wall_at = head + (len - r.remaining());
  r.pod<double>();
  std::string out(blob.substr(0, wall_at));
  out.append(blob.substr(wall_at + sizeof(double), head + len - wall_at - sizeof(double)));
  return out;
}

Simulation Simulation::restore(const SimParams& p, std::string_view blob) {
  const auto [head, len, version, arithmetic] = checked_payload(blob);
  std::uint64_t sum;
  std::memcpy(&sum, blob.data() + head + len, sizeof sum);
  if (sum != fnv1a64(blob.substr(0, head + len))) throw CheckpointError("checkpoint checksum mismatch");
  // Another arithmetic's state, continued here, would be a trajectory of neither.
  if (arithmetic != kArithmeticRevision)
    throw CheckpointError("checkpoint written by engine arithmetic revision " + std::to_string(arithmetic) +
                          ", this engine's is " + std::to_string(kArithmeticRevision) +
                          " (its continuation would not be the job's trajectory)");
  BlobReader r(blob.substr(head, len));
  const std::string stored = r.str();
  if (stored_params_canonical(stored, p) != params_to_json(p).dump())
    throw CheckpointError("checkpoint was written for other parameters");
  Simulation sim(p, GrainState{}, false);
  CheckpointAccess::read(sim, r);  // (version 3: versions 1 and 2 are of revision 1, refused above)
  if (!r.done()) throw CheckpointError("checkpoint has trailing bytes");
  sim.set_incline();  // the incline of the restored step (a flow stage may be over)
  return sim;
}

}  // namespace granstudy
