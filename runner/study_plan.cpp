// What a run would do and what it did: the dry run (each job, its state, whether
// it runs or continues from a step), what an edit of the study changed (the
// parameter sets that left and joined), and the sweep's closing counts.
#include "runner/context.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <unordered_map>

#include "common/text.hpp"
#include "engine/params.hpp"

namespace granstudy::runner {

using study::Study;

std::string describe(const nlohmann::json& varying) {
  std::string s;
  for (const auto& [k, v] : varying.items()) {
    if (!s.empty()) s += " ";
    s += k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  }
  return s.empty() ? "(base parameters)" : s;
}

namespace {
// Parameter sets as "mu=0.2 seed=3": the keys whose values differ among
// them (with one set, the keys off their defaults); ten, then a count.
std::string parameter_sets(const std::vector<nlohmann::json>& sets, const std::vector<nlohmann::json>& among) {
  std::vector<std::string> keys;
  if (among.size() > 1) {
    for (const auto& [k, v] : among.front().items())
      if (std::any_of(among.begin(), among.end(), [&](const nlohmann::json& p) { return p.value(k, nlohmann::json()) != v; }))
        keys.push_back(k);
  } else if (!among.empty()) {
    const nlohmann::json defaults = params_to_json(SimParams{});
    for (const auto& [k, v] : among.front().items())
      if (defaults.value(k, nlohmann::json()) != v) keys.push_back(k);
  }
  std::string s;
  for (std::size_t i = 0; i < sets.size() && i < 10; ++i) {
    std::string one;
    for (const auto& k : keys) {
      const nlohmann::json v = sets[i].value(k, nlohmann::json());
      char b[32];
      if (v.is_number()) std::snprintf(b, sizeof b, "%g", v.get<double>());
      one += (one.empty() ? "" : " ") + k + "=" + (v.is_number() ? std::string(b) : v.is_string() ? v.get<std::string>() : v.dump());
    }
    s += (i ? "; " : "") + (one.empty() ? std::string("(base parameters)") : one);
  }
  if (sets.size() > 10) s += "; and " + std::to_string(sets.size() - 10) + " more";
  return s;
}
}  // namespace

std::string describe_change(const std::string& study, const db::MembershipChange& c) {
  // New jobs that take from earlier ones: said whether or not the study is new.
  std::string taken;
  if (c.continued > 0)
    taken = std::to_string(c.continued) + " of them " + (c.continued == 1 ? "continues" : "continue") +
            " an earlier job that ran out of steps, stalled or was paused, from its state";
  if (c.carried > 0)
    taken += (taken.empty() ? "" : "; ") + std::to_string(c.carried) + " of them " +
             (c.carried == 1 ? "repeats a done job" : "repeat done jobs") +
             " under a longer stall rule or another budget, the same run: done, with " +
             (c.carried == 1 ? "its" : "their") + " results";
  if (!c.existed || (c.joined == 0 && c.left == 0 && !c.reordered))
    return taken.empty() ? "" : "study " + study + ": " + common::count_of(c.joined, "new job") + ", " + taken;
  std::string s = "study " + study + " changed since its last run: ";
  if (c.joined == 0 && c.left == 0)
    return s + "the same jobs, in a new order: they run in the file's order (those done stay done)";
  if (c.left > 0) s += common::count_of(c.left, "job") + " left it (kept in study_jobs_left; `granstudy gc` removes jobs of no study)";
  if (c.left > 0 && c.joined > 0) s += ", ";
  if (c.joined > c.back) s += std::to_string(c.joined - c.back) + " new";
  if (c.joined > c.back && c.back > 0) s += ", ";
  if (c.back > 0)
    s += common::count_of(c.back, "job") + " back in it (the database holds " + (c.back == 1 ? "it" : "them") +
         " already, as " + (c.back == 1 ? "it" : "they") + " ended)";
  if (!taken.empty()) s += " (" + taken + ")";
  if (c.reordered) s += "; the jobs run in the file's order";
  std::vector<nlohmann::json> all = c.left_params;
  all.insert(all.end(), c.joined_params.begin(), c.joined_params.end());
  if (!c.left_params.empty()) s += "\n  left: " + parameter_sets(c.left_params, all);
  if (!c.joined_params.empty()) s += "\n  joined: " + parameter_sets(c.joined_params, all);
  return s;
}

std::string shard_label(const RunOptions& opt) {
  if (!opt.shard) return "";
  return " shard " + std::to_string(opt.shard->index) + "/" + std::to_string(opt.shard->count);
}

int dry_run(const Study& study, const RunOptions& opt) {
  std::unordered_map<std::string, db::JobState> state;
  std::map<std::string, db::EarlierStart> from;  // jobs that go on from a step > 0 or take a done job's record
  std::string changed;
  if (std::filesystem::exists(opt.db_path)) {
    db::Database d(opt.db_path, db::OpenMode::read_only);
    std::vector<std::string> ids;
    std::vector<db::JobRecord> records;
    for (const auto& j : study.jobs) ids.push_back(j.id), records.push_back({j.id, j.params});
    for (auto& [id, s] : db::states_of(d, ids)) state[id] = s;
    from = db::continues_from(d, records);
    if (!opt.shard) changed = describe_change(study.name, db::membership_change(d, study.name, records));
    if (const std::string other = db::describe_other_arithmetic(db::checkpoints_of_other_arithmetic(d, ids));
        !other.empty())
      changed += (changed.empty() ? "" : "\n") + other;
  }
  if (!changed.empty()) std::fprintf(opt.out, "%s\n", changed.c_str());
  std::size_t would = 0;
  std::fprintf(opt.out, "study %s%s: %s (database %s)\n", study.name.c_str(), shard_label(opt).c_str(),
               common::count_of(study.jobs.size(), "job").c_str(), opt.db_path.c_str());
  for (const auto& j : study.jobs) {
    const auto it = state.find(j.id);
    const bool known = it != state.end();
    const db::JobState s = known ? it->second : db::JobState::pending;
    const auto on = from.find(j.id);
    const bool carried = on != from.end() && !on->second.done_as.empty();
    const bool runs = !carried && (!db::has_ended(s) || (s == db::JobState::failed && opt.retry_failed) ||
                                   (s == db::JobState::stalled && opt.retry_stalled));
    would += runs;
    const std::string action = carried            ? "done as job " + on->second.done_as + " (the same run)"
                               : !runs            ? "skip"
                               : on != from.end() ? "would continue from step " + std::to_string(on->second.step)
                                                  : "would run";
    std::fprintf(opt.out, "  %s  %-11s %-9s %s\n", j.id.c_str(), known ? std::string(to_string(s)).c_str() : "new",
                 action.c_str(), describe(j.varying).c_str());
  }
  std::fprintf(opt.out, "%zu of %s would run\n", would, common::count_of(study.jobs.size(), "job").c_str());
  return 0;
}


int report_storage_fault(const Context& cx) {
  const char* what = cx.storage.busy
                         ? "the database was busy (another process held a lock on it for 30 s); "
                           "no job was marked failed for it, run again to resume"
                         : "the database could not be written; no job was marked failed for it, "
                           "run again once the storage is fixed to resume";
  std::fprintf(cx.opt.out, "study %s%s: stopped: %s\n", cx.study.name.c_str(), shard_label(cx.opt).c_str(), what);
  std::fprintf(stderr, "granstudy: error: %s\n", cx.storage.error.c_str());
  return 1;
}

// The summary line, and the exit status (runner.hpp).
// `jobs`: the study's jobs in the database now (its file's, and any that
// another run of an edited copy added meanwhile), whose states `c` counts.
int report_end(const Context& cx, const db::StateCounts& c, int sig, std::size_t jobs) {
  using db::JobState;
  std::fprintf(cx.opt.out, "study %s%s: %s: %zu done, ", cx.study.name.c_str(), shard_label(cx.opt).c_str(),
               common::count_of(jobs, "job").c_str(), c[JobState::done]);
  if (c[JobState::stalled] > 0) std::fprintf(cx.opt.out, "%zu stalled, ", c[JobState::stalled]);
  if (c[JobState::did_not_arrest] > 0) std::fprintf(cx.opt.out, "%zu did not arrest, ", c[JobState::did_not_arrest]);
  // A job the database no longer holds (another process's forget and gc) is
  // not "not finished": it is said apart.
  const std::size_t gone = jobs > c.total() ? jobs - c.total() : 0;
  std::fprintf(cx.opt.out, "%zu failed, %zu not finished", c[JobState::failed], c.total() - c.ended());
  if (c[JobState::running] > 0) std::fprintf(cx.opt.out, " (%zu running in another process)", c[JobState::running]);
  if (gone > 0)
    std::fprintf(cx.opt.out, ", %s removed from the database meanwhile (another process forgot the study and ran gc)",
                 common::count_of(gone, "job").c_str());
  std::fprintf(cx.opt.out, "\n");
  if (jobs > cx.study.jobs.size())
    std::fprintf(cx.opt.out,
                 "(%zu of them joined the study in the database after this run read %s: another run of an edited "
                 "copy added them; this run ran %zu of them)\n",
                 jobs - cx.study.jobs.size(), cx.study.file.c_str(), cx.ran_joined_later.load());
  if (sig != 0 && c.ended() < jobs) {
    std::fprintf(cx.opt.out, "stopped by signal %d: running jobs were checkpointed; run again to resume\n", sig);
    return 128 + sig;
  }
  if (c[JobState::stalled] > 0)
    std::fprintf(cx.opt.out, "stalled jobs ended without reaching ke_stop (their KE stopped falling): "
                             "`granstudy status` says why; figures leave them out; one goes on from its final state "
                             "when its study raises stall_time (a late rearrangement that recovers slowly)\n");
  if (c[JobState::did_not_arrest] > 0)
    std::fprintf(cx.opt.out, "jobs that did not arrest still flowed at their arrest angle when their KE stopped "
                             "falling: measured and kept (a finding, not an error); `granstudy status` says more\n");
  if (c[JobState::failed] > 0)
    std::fprintf(cx.opt.out,
                 "failed jobs run again from step 0 with --retry-failed; one that ran out of steps (not_converged) "
                 "goes on from its final state instead when its study raises max_steps; `granstudy status` lists "
                 "them\n");
  return c[JobState::done] + c[JobState::stalled] + c[JobState::did_not_arrest] == jobs ? 0 : 1;
}


}  // namespace granstudy::runner
