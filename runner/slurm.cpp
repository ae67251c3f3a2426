#include "common/text.hpp"
#include "runner/slurm.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "db/database.hpp"
#include "db/store.hpp"
#include "common/files.hpp"
#include "common/json_input.hpp"
#include "common/process.hpp"
#include "runner/sbatch_options.hpp"
#include "study/shard.hpp"

namespace granstudy::runner {

using study::Study;
using common::find_program;
using common::ProcessResult;
using common::ProgramOptions;
using common::run_program;

namespace fs = std::filesystem;

namespace {

constexpr int kManifestFormat = 1;

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string shard_db(const std::string& dir, int shard) {
  return (fs::path(dir) / "shards" / ("shard-" + std::to_string(shard) + ".db")).string();
}

// "0-3,5,7-8": task ids as Slurm's --array takes them.
std::string array_ranges(const std::vector<int>& tasks) {
  std::string s;
  for (std::size_t k = 0; k < tasks.size();) {
    std::size_t e = k;
    while (e + 1 < tasks.size() && tasks[e + 1] == tasks[e] + 1) ++e;
    if (!s.empty()) s += ",";
    s += std::to_string(tasks[k]);
    if (e > k) {
      s += '-';
      s += std::to_string(tasks[e]);
    }
    k = e + 1;
  }
  return s;
}

std::string array_spec(const std::vector<int>& tasks, int max_running) {
  return array_ranges(tasks) + (max_running > 0 ? "%" + std::to_string(max_running) : "");
}

// Every value the script will hold, checked by the one function (no line
// break, no control character) before anything is printed or written.
void check_script_values(const nlohmann::json& m) {
  const auto& o = m.at("sbatch");
  check_batch_value("study name", m.at("study").get<std::string>());
  check_batch_value("study file", m.at("study_file").get<std::string>());
  check_batch_value("--dir", m.at("dir").get<std::string>());
  check_batch_value("the granstudy binary's path", m.at("granstudy").get<std::string>());
  check_batch_value("--partition", o.at("partition").get<std::string>());
  check_batch_value("--time", o.at("time").get<std::string>());
  for (const auto& arg : o.value("extra", nlohmann::json::array())) check_sbatch_arg(arg.get<std::string>());
}

std::string array_script(const nlohmann::json& m) {
  check_script_values(m);
  const auto& o = m.at("sbatch");
  const std::string dir = m.at("dir").get<std::string>();
  const int shards = m.at("shards").get<int>();
  std::vector<int> all;
  for (int i = 0; i < shards; ++i) all.push_back(i);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by `granstudy slurm submit` for study " << m.at("study").get<std::string>() << ": one task per shard.\n"
    << "# Each task runs its shard into shards/shard-$SLURM_ARRAY_TASK_ID.db; at the time-limit warning (USR1)\n"
    << "# it checkpoints and requeues itself. `granstudy slurm status|resubmit` and `granstudy merge` read D.\n"
    << "#SBATCH --job-name=" << sbatch_word("gs-" + m.at("study").get<std::string>()) << "\n"
    << "#SBATCH --array=" << array_spec(all, o.at("max_running").get<int>()) << "\n"
    << "#SBATCH --cpus-per-task=" << o.at("cpus_per_task").get<int>() << "\n"
    << "#SBATCH --ntasks=1\n";
  if (!o.at("time").get<std::string>().empty()) s << "#SBATCH --time=" << sbatch_word(o.at("time").get<std::string>()) << "\n";
  if (!o.at("partition").get<std::string>().empty())
    s << "#SBATCH --partition=" << sbatch_word(o.at("partition").get<std::string>()) << "\n";
  for (const auto& arg : o.value("extra", nlohmann::json::array())) s << "#SBATCH " << arg.get<std::string>() << "\n";
  s << "#SBATCH --signal=B:USR1@" << o.at("signal_lead_s").get<int>() << "\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --output=" << sbatch_word((fs::path(dir) / "logs" / "shard-%a.log").string()) << "\n"
    << "exec " << shell_quote(m.at("granstudy").get<std::string>()) << " run "
    << shell_quote(m.at("study_file").get<std::string>()) << " \\\n"
    << "  --shard \"${SLURM_ARRAY_TASK_ID}/" << shards << "\" \\\n"
    << "  --db " << shell_quote((fs::path(dir) / "shards").string()) << "/\"shard-${SLURM_ARRAY_TASK_ID}.db\" \\\n"
    << "  --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --checkpoint-every " << o.at("checkpoint_every").get<double>()
    << " \\\n"
    << "  --manifest " << shell_quote((fs::path(dir) / "manifest.json").string()) << " --slurm-requeue "
    << o.at("max_requeues").get<int>() << "\n";
  return s.str();
}

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER".
std::string submit(const std::string& script, const std::optional<std::string>& array) {
  if (!find_program("sbatch")) throw SlurmMissing("sbatch not found on PATH: is this a Slurm cluster's login node?");
  std::vector<std::string> argv{"sbatch", "--parsable"};
  if (array) argv.push_back("--array=" + *array);
  argv.push_back(script);
  const ProcessResult r = run_program(argv);
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    // One line: sbatch's messages joined.
    std::string why;
    std::istringstream lines(r.err.empty() ? r.out : r.err);
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) why += (why.empty() ? "" : "; ") + line;
    throw SlurmError("sbatch " + script + " failed (exit " + std::to_string(r.exit_status) + "): " + why);
  }
  return id;
}

void write_manifest(const std::string& path, const nlohmann::json& m) { common::write_atomically(path, m.dump(1) + "\n"); }

// The shard of each job, from the manifest.
std::map<int, std::vector<std::string>> jobs_by_shard(const nlohmann::json& m) {
  std::map<int, std::vector<std::string>> by;
  for (int i = 0; i < m.at("shards").get<int>(); ++i) by[i];
  for (const auto& j : m.at("jobs")) by[j.at("shard").get<int>()].push_back(j.at("job_id").get<std::string>());
  return by;
}

struct ShardState {
  bool file = false;
  db::StateCounts counts;  // a job not in the file yet counts as pending
  std::string error;       // the file could not be read
  bool finished(std::size_t jobs) const { return file && error.empty() && counts.ended() == jobs; }
  // The columns of `slurm status`: an interrupted job (a stale lease) is pending.
  std::size_t pending() const { return counts[db::JobState::pending] + counts[db::JobState::interrupted]; }
};

ShardState read_shard(const std::string& path, const std::vector<std::string>& ids) {
  ShardState st;
  if (!fs::exists(path)) {
    st.counts.add(db::JobState::pending, ids.size());
    return st;
  }
  st.file = true;
  try {
    db::Database d(path, db::OpenMode::read_only);
    std::set<std::string> seen;
    for (const auto& [id, state] : db::states_of(d, ids)) {
      seen.insert(id);
      st.counts.add(state);
    }
    st.counts.add(db::JobState::pending, ids.size() - seen.size());
  } catch (const std::exception& e) {
    st.error = e.what();
  }
  return st;
}

// Task id -> Slurm state, from squeue (queued tasks) and, where the cluster
// keeps accounting, sacct (finished ones). Later submissions win.
struct QueueView {
  std::map<int, std::string> state;  // "PENDING", "RUNNING", ... or sacct's final state
  std::set<int> queued;              // in squeue now
  std::string note;
};

QueueView query_queue(const nlohmann::json& m) {
  QueueView q;
  const auto& subs = m.value("submissions", nlohmann::json::array());
  if (subs.empty()) {
    q.note = "never submitted";
    return q;
  }
  const bool have_squeue = find_program("squeue").has_value();
  const bool have_sacct = find_program("sacct").has_value();
  if (!have_squeue) q.note = "squeue not found on PATH: Slurm states unknown";
  bool accounting = have_sacct;
  for (const auto& s : subs) {
    const std::string id = s.at("array_job_id").get<std::string>();
    const auto parse = [&](const std::string& text, bool from_squeue) {
      std::istringstream in(text);
      std::string line;
      while (std::getline(in, line)) {
        const auto bar = line.find('|');
        if (bar == std::string::npos) continue;
        const std::string jid = line.substr(0, bar), state = line.substr(bar + 1, line.find('|', bar + 1) - bar - 1);
        const auto us = jid.find('_');
        if (us == std::string::npos || jid.substr(0, us) != id) continue;
        const std::string task = jid.substr(us + 1);
        if (task.empty() || task.find_first_not_of("0123456789") != std::string::npos) continue;
        const int t = std::stoi(task);
        if (from_squeue) {
          q.state[t] = state;
          q.queued.insert(t);
        } else if (!q.queued.count(t)) {
          q.state[t] = state.substr(0, state.find(' '));  // "CANCELLED by 0" -> CANCELLED
        }
      }
    };
    if (accounting) {
      const ProcessResult r = run_program({"sacct", "-n", "-P", "-X", "-j", id, "-o", "JobID,State"});
      if (r.exit_status != 0 || r.out.find("disabled") != std::string::npos ||
          r.err.find("disabled") != std::string::npos) {
        accounting = false;
      } else {
        parse(r.out, false);
      }
    }
    if (have_squeue) {
      // A job id squeue no longer knows is an error there: the array has left the queue.
      const ProcessResult r = run_program({"squeue", "-h", "-r", "-j", id, "-o", "%i|%T|%r"});
      if (r.exit_status == 0) parse(r.out, true);
    }
  }
  if (have_sacct && !accounting)
    q.note += std::string(q.note.empty() ? "" : "; ") + "sacct: no accounting on this cluster (finished tasks show as -)";
  if (!have_sacct) q.note += std::string(q.note.empty() ? "" : "; ") + "sacct not found";
  return q;
}

std::string manifest_path(const std::string& dir) { return (fs::path(dir) / "manifest.json").string(); }

}  // namespace

nlohmann::json read_manifest(const std::string& path) {
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(common::parse_json_input(common::read_file(path)).dump());
  } catch (const common::JsonInputError& e) {
    throw SlurmError(path + ": not a granstudy manifest (" + e.what() + ")");
  } catch (const nlohmann::json::exception& e) {
    throw SlurmError(path + ": not a granstudy manifest (" + e.what() + ")");
  } catch (const common::FileError& e) {
    throw SlurmError(std::string(e.what()) + " (is this a directory written by `granstudy slurm submit`?)");
  }
  if (!m.is_object() || m.value("granstudy_manifest", 0) != kManifestFormat || !m.contains("jobs") ||
      !m.contains("shards"))
    throw SlurmError(path + ": not a granstudy manifest (format " + std::to_string(kManifestFormat) + ")");
  return m;
}

void check_study_matches_manifest(const Study& study, const nlohmann::json& manifest, const std::string& path) {
  std::set<std::string> want, have;
  for (const auto& j : manifest.at("jobs")) want.insert(j.at("job_id").get<std::string>());
  for (const auto& j : study.jobs) have.insert(j.id);
  if (want == have && manifest.value("study", std::string()) == study.name) return;
  std::size_t added = 0, gone = 0;
  for (const auto& id : have) added += !want.count(id);
  for (const auto& id : want) gone += !have.count(id);
  throw SlurmError("study " + study.file + " changed since it was submitted (" + path + "): " +
                   std::to_string(added) + " jobs new, " + std::to_string(gone) +
                   " gone; the shards would no longer match: submit it again into a new --dir");
}

int slurm_submit(const Study& study, const SlurmSubmitOptions& opt, std::FILE* out) {
  if (opt.shards < 1) throw SlurmError("--shards must be at least 1");
  if (study.jobs.empty()) throw SlurmError("study " + study.file + " has no jobs");
  const std::string dir = fs::absolute(opt.dir).lexically_normal().string();
  if (fs::exists(manifest_path(dir)))
    throw SlurmError(dir + " already holds a submitted study (manifest.json): use `granstudy slurm resubmit " + dir +
                     "` or another --dir");
  const std::vector<int> shard = study::assign_shards(study.jobs, opt.shards);
  const std::vector<double> cost = study::shard_costs(study.jobs, opt.shards);
  nlohmann::json m;
  m["granstudy_manifest"] = kManifestFormat;
  m["study"] = study.name;
  m["study_file"] = fs::absolute(opt.study_path).lexically_normal().string();
  m["dir"] = dir;
  m["granstudy"] = opt.granstudy;
  m["shards"] = opt.shards;
  m["sbatch"] = {{"partition", opt.partition},     {"time", opt.time},
                 {"cpus_per_task", opt.cpus_per_task}, {"max_running", opt.max_running},
                 {"signal_lead_s", opt.signal_lead_s}, {"checkpoint_every", opt.checkpoint_every},
                 {"max_requeues", opt.max_requeues}, {"extra", opt.sbatch_args}};
  m["jobs"] = nlohmann::json::array();
  for (std::size_t k = 0; k < study.jobs.size(); ++k)
    m["jobs"].push_back({{"job_id", study.jobs[k].id},
                         {"shard", shard[k]},
                         {"cost", study::estimated_cost(study.jobs[k].params)},
                         {"varying", study.jobs[k].varying}});
  m["shard_cost"] = cost;
  m["submissions"] = nlohmann::json::array();

  const std::string script = array_script(m);  // (every value checked: nothing printed before)
  double total = 0;
  for (double c : cost) total += c;
  std::vector<std::size_t> count(static_cast<std::size_t>(opt.shards), 0);
  // A shard's wall time is bounded below by its longest job (one engine is one thread).
  std::vector<double> longest(static_cast<std::size_t>(opt.shards), 0.0);
  for (std::size_t k = 0; k < shard.size(); ++k) {
    const auto s = static_cast<std::size_t>(shard[k]);
    ++count[s];
    longest[s] = std::max(longest[s], study::estimated_cost(study.jobs[k].params));
  }
  // Hours a shard: the study's estimate (measured job costs), shared as the cost model shares it.
  const double hours = study.estimated_cpu_hours;
  std::fprintf(out, "study %s: %s in %s (estimated cost per shard, share of the study%s):\n", study.name.c_str(),
               common::count_of(study.jobs.size(), "job").c_str(),
               common::count_of(static_cast<std::size_t>(opt.shards), "shard").c_str(),
               hours > 0 ? (", of its estimated " + std::to_string(static_cast<long long>(std::lround(hours))) + " CPU h").c_str()
                         : "; the study file states no estimated_cpu_hours, so no hours");
  for (int i = 0; i < opt.shards; ++i) {
    const double share = total > 0 ? cost[static_cast<std::size_t>(i)] / total : 0.0;
    std::fprintf(out, "  shard %d: %s, %.1f%%", i, common::count_of(count[static_cast<std::size_t>(i)], "job").c_str(),
                 100.0 * share);
    if (hours > 0) {
      const double wall = share * hours / std::max(1, opt.cpus_per_task);
      const double longest_h = total > 0 ? longest[static_cast<std::size_t>(i)] / total * hours : 0.0;
      std::fprintf(out, ", ~%.1f CPU h (~%.1f h wall on %s; its longest job ~%.1f h)", share * hours,
                   std::max(wall, longest_h),
                   common::count_of(static_cast<std::size_t>(std::max(1, opt.cpus_per_task)), "core").c_str(),
                   longest_h);
    }
    std::fprintf(out, "\n");
  }
  if (opt.dry_run) {
    std::fprintf(out, "\n%s/array.sbatch would be:\n\n%s\n(dry run: nothing written, nothing submitted)\n",
                 dir.c_str(), script.c_str());
    return 0;
  }
  if (!find_program("sbatch")) throw SlurmMissing("sbatch not found on PATH: is this a Slurm cluster's login node?");
  std::error_code ec;
  for (const char* sub : {"shards", "logs"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) throw SlurmError("cannot create " + (fs::path(dir) / sub).string() + ": " + ec.message());
  }
  const std::string script_path = (fs::path(dir) / "array.sbatch").string();
  common::write_atomically(script_path, script);
  fs::permissions(script_path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  write_manifest(manifest_path(dir), m);
  std::string id;
  try {
    id = submit(script_path, std::nullopt);
  } catch (...) {
    // Nothing submitted: leave D as it was, so that the same command can be tried again.
    fs::remove(manifest_path(dir), ec);
    fs::remove(script_path, ec);
    throw;
  }
  std::vector<int> all;
  for (int i = 0; i < opt.shards; ++i) all.push_back(i);
  m["submissions"].push_back({{"array_job_id", id}, {"tasks", array_ranges(all)}, {"submitted_at", db::now_iso8601()}});
  write_manifest(manifest_path(dir), m);
  std::fprintf(out, "submitted array job %s (%d tasks) from %s\n", id.c_str(), opt.shards, script_path.c_str());
  std::fprintf(out, "follow it with: granstudy slurm status %s\n", dir.c_str());
  return 0;
}

int slurm_status(const std::string& dir, std::FILE* out) {
  const nlohmann::json m = read_manifest(manifest_path(dir));
  const auto by = jobs_by_shard(m);
  const QueueView q = query_queue(m);
  std::string ids;
  for (const auto& s : m.value("submissions", nlohmann::json::array()))
    ids += (ids.empty() ? "" : ", ") + s.at("array_job_id").get<std::string>() + " (" +
           s.at("tasks").get<std::string>() + ")";
  std::fprintf(out, "study %s: %s in %s, %s; array jobs: %s\n", m.at("study").get<std::string>().c_str(),
               common::count_of(m.at("jobs").size(), "job").c_str(),
               common::count_of(m.at("shards").get<std::size_t>(), "shard").c_str(), dir.c_str(),
               ids.empty() ? "none" : ids.c_str());
  std::fprintf(out, "%5s %5s %5s %7s %8s %8s %7s  %s\n", "shard", "jobs", "done", "stalled", "running", "pending",
               "failed", "slurm");
  ShardState total;
  std::size_t jobs_total = 0, finished = 0;
  std::vector<std::string> errors;
  for (const auto& [shard, idlist] : by) {
    const ShardState st = read_shard(shard_db(dir, shard), idlist);
    const auto it = q.state.find(shard);
    std::string slurm = it == q.state.end() ? "-" : it->second;
    if (!st.error.empty()) errors.push_back("shard " + std::to_string(shard) + ": " + st.error);
    using db::JobState;
    std::fprintf(out, "%5d %5zu %5zu %7zu %8zu %8zu %7zu  %s%s\n", shard, idlist.size(), st.counts[JobState::done],
                 st.counts[JobState::stalled], st.counts[JobState::running], st.pending(), st.counts[JobState::failed],
                 slurm.c_str(), st.file ? "" : "  (no shard file yet)");
    for (std::size_t k = 0; k < db::kJobStates; ++k) total.counts.n[k] += st.counts.n[k];
    jobs_total += idlist.size();
    finished += st.finished(idlist.size());
  }
  std::fprintf(out, "%5s %5zu %5zu %7zu %8zu %8zu %7zu  %zu of %zu shards finished\n", "total", jobs_total,
               total.counts[db::JobState::done], total.counts[db::JobState::stalled],
               total.counts[db::JobState::running], total.pending(), total.counts[db::JobState::failed], finished,
               by.size());
  for (const auto& e : errors) std::fprintf(out, "cannot read %s\n", e.c_str());
  if (!q.note.empty()) std::fprintf(out, "(%s)\n", q.note.c_str());
  if (finished == by.size())
    std::fprintf(out, "every shard is finished: granstudy merge %s/shards/shard-*.db --into FILE.db\n", dir.c_str());
  return 0;
}

int slurm_resubmit(const std::string& dir, bool dry_run, std::FILE* out) {
  const std::string mpath = manifest_path(dir);
  nlohmann::json m = read_manifest(mpath);
  const auto by = jobs_by_shard(m);
  const QueueView q = query_queue(m);
  std::vector<int> again;
  for (const auto& [shard, idlist] : by) {
    if (q.queued.count(shard)) continue;
    const ShardState st = read_shard(shard_db(dir, shard), idlist);
    if (!st.finished(idlist.size())) again.push_back(shard);
  }
  if (again.empty()) {
    std::fprintf(out, "nothing to resubmit: every shard is finished or in the queue\n");
    return 0;
  }
  const std::string spec = array_spec(again, m.at("sbatch").at("max_running").get<int>());
  const std::string script_path = (fs::path(dir) / "array.sbatch").string();
  if (dry_run) {
    std::fprintf(out, "would submit shards %s: sbatch --parsable --array=%s %s\n", array_ranges(again).c_str(),
                 spec.c_str(), script_path.c_str());
    return 0;
  }
  const std::string id = submit(script_path, spec);
  m["submissions"].push_back({{"array_job_id", id}, {"tasks", array_ranges(again)}, {"submitted_at", db::now_iso8601()}});
  write_manifest(mpath, m);
  std::fprintf(out, "submitted array job %s for shards %s\n", id.c_str(), array_ranges(again).c_str());
  return 0;
}

}  // namespace granstudy::runner
