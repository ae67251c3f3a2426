// granstudy slurm submit|status|resubmit and granstudy merge: a study on a
// Slurm cluster, and its shard files back into one database.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "common/text.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "db/database.hpp"
#include "db/merge.hpp"
#include "runner/sbatch_options.hpp"
#include "runner/slurm.hpp"
#include "study/study.hpp"

namespace granstudy::cli {

namespace fs = std::filesystem;

namespace {

int fail(const std::exception& e) {
  std::fprintf(stderr, "granstudy: error: %s\n", e.what());
  return 2;
}


// HH:MM:SS, MM:SS, D-HH:MM:SS or minutes, as sbatch --time takes them.
void check_time(const std::string& t) {
  if (t.empty()) return;
  if (t.find_first_not_of("0123456789:-") != std::string::npos || t.front() == ':' || t.back() == ':')
    throw UsageError("option --time = " + t + ": expected HH:MM:SS (or D-HH:MM:SS, as sbatch takes it)");
}

std::string this_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("granstudy") : p.string();
}

int slurm_submit_cmd(Args& a) {
  runner::SlurmSubmitOptions opt;
  opt.dir = a.value("dir");
  const std::string shards = a.value("shards");
  opt.partition = a.value("partition");
  opt.time = a.value("time");
  if (auto c = a.value("cpus-per-task"); !c.empty()) opt.cpus_per_task = option_int("cpus-per-task", c, 1);
  if (auto m = a.value("max-running"); !m.empty()) opt.max_running = option_int("max-running", m, 1);
  if (auto s = a.value("signal-lead"); !s.empty()) opt.signal_lead_s = option_int("signal-lead", s, 10);
  if (auto r = a.value("max-requeues"); !r.empty()) opt.max_requeues = option_int("max-requeues", r, 0);
  if (auto c = a.value("checkpoint-every"); !c.empty()) opt.checkpoint_every = option_number("checkpoint-every", c, 0);
  for (const char* name : {"account", "qos", "mem"})
    if (auto v = a.value(name); !v.empty()) opt.sbatch_args.push_back(std::string("--") + name + "=" + v);
  for (const auto& arg : a.values("sbatch-arg")) opt.sbatch_args.push_back(arg);
  for (const auto& arg : opt.sbatch_args) {
    try {
      runner::check_sbatch_arg(arg);
    } catch (const runner::BatchValueError& e) {
      throw UsageError(e.what());
    }
  }
  opt.dry_run = a.flag("dry-run");
  const std::string binary = a.value("binary");
  const auto pos = a.positionals();
  a.finish();
  if (pos.size() != 2) throw UsageError("slurm submit needs exactly one STUDY.json");
  // Every missing option at once, so that one retry suffices.
  std::string missing;
  if (opt.dir.empty()) missing += "--dir D (a directory on the cluster's shared filesystem)";
  if (shards.empty()) missing += std::string(missing.empty() ? "" : " and ") + "--shards N (how many array tasks)";
  if (!missing.empty()) throw UsageError("slurm submit needs " + missing);
  opt.shards = option_int("shards", shards, 1);
  check_time(opt.time);
  const study::Study study = study::load_study(pos[1]);
  opt.study_path = pos[1];
  opt.granstudy = this_executable();
  if (!binary.empty()) {
    // The copy a long study keeps beside its database (docs/cluster.md): the
    // tasks run it, whichever granstudy submitted them.
    std::error_code ec;
    const fs::path b = fs::absolute(binary, ec);
    if (ec || !fs::is_regular_file(b, ec))
      throw UsageError("option --binary = " + binary + ": no such file (give the granstudy the tasks run)");
    if (::access(b.c_str(), X_OK) != 0) throw UsageError("option --binary = " + binary + ": not executable");
    opt.granstudy = b.lexically_normal().string();
  }
  if (opt.shards > static_cast<int>(study.jobs.size()))
    throw UsageError("--shards " + shards + ": the study has only " + std::to_string(study.jobs.size()) + " jobs");
  return runner::slurm_submit(study, opt, stdout);
}

}  // namespace

int cmd_slurm(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("slurm");
    const auto peek = argc > 2 ? std::string(argv[2]) : std::string();
    if (peek == "submit") return slurm_submit_cmd(a);
    if (peek == "status" || peek == "resubmit") {
      const bool dry = peek == "resubmit" && a.flag("dry-run");
      const auto pos = a.positionals();
      a.finish();
      if (pos.size() != 2) throw UsageError("slurm " + peek + " needs exactly one directory D");
      if (!fs::is_directory(pos[1])) throw UsageError(pos[1] + ": no such directory");
      return peek == "status" ? runner::slurm_status(pos[1], stdout) : runner::slurm_resubmit(pos[1], dry, stdout);
    }
    throw UsageError(peek.empty() ? "slurm needs a subcommand: submit, status or resubmit"
                                  : "unknown slurm subcommand '" + peek + "' (submit, status or resubmit)");
  } catch (const runner::SlurmMissing& e) {
    return fail(e);
  } catch (const runner::SlurmError& e) {
    std::fprintf(stderr, "granstudy: error: %s\n", e.what());
    return std::string(e.what()).rfind("sbatch ", 0) == 0 ? 1 : 2;
  } catch (const std::exception& e) {
    return fail(e);
  }
}

int cmd_merge(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("merge");
    const std::string into = a.value("into");
    std::string manifest = a.value("manifest");
    db::MergeOptions opt;
    opt.results_only = a.flag("results-only");
    const auto inputs = a.positionals();
    a.finish();
    if (into.empty()) throw UsageError("merge needs --into OUT.db");
    if (inputs.empty()) throw UsageError("merge needs at least one input database");
    // Everything is checked before anything is written.
    std::set<std::string> seen;
    const std::string out_abs = fs::weakly_canonical(fs::absolute(into)).string();
    for (const auto& in : inputs) {
      const std::string abs = fs::weakly_canonical(fs::absolute(in)).string();
      if (abs == out_abs) throw UsageError(in + " is both an input and --into");
      if (!seen.insert(abs).second) throw UsageError(in + " is given twice");
    }
    if (manifest.empty()) {
      // D/shards/shard-I.db: D/manifest.json, when every input has the same one.
      std::set<std::string> found;
      for (const auto& in : inputs) {
        const fs::path dir = fs::absolute(in).parent_path();
        const fs::path m = dir.parent_path() / "manifest.json";
        found.insert(dir.filename() == "shards" && fs::exists(m) ? m.string() : std::string());
      }
      if (found.size() == 1 && !found.begin()->empty()) manifest = *found.begin();
    }
    std::vector<std::string> manifest_jobs;
    if (!manifest.empty()) {
      const auto m = runner::read_manifest(manifest);
      for (const auto& j : m.at("jobs")) manifest_jobs.push_back(j.at("job_id").get<std::string>());
    }
    const db::MergeStats total = db::merge_files(inputs, into, stderr, opt);
    std::printf("merged %s into %s: %s new, %zu replaced, %zu already there\n",
                common::count_of(inputs.size(), "input").c_str(), into.c_str(),
                common::count_of(total.jobs_added, "job").c_str(), total.jobs_replaced, total.jobs_same);
    if (!manifest_jobs.empty()) {
      db::Database out(into, db::OpenMode::read_only);
      const auto missing = db::jobs_not_ended(out, manifest_jobs);
      if (!missing.empty()) {
        std::printf("%zu of the %s in %s ended (done or stalled) in no input:\n", missing.size(),
                    common::count_of(manifest_jobs.size(), "job").c_str(), manifest.c_str());
        for (const auto& id : missing) std::printf("  %s\n", id.c_str());
        return 1;
      }
      std::printf("all %s of %s ended (done or stalled)\n", common::count_of(manifest_jobs.size(), "job").c_str(),
                  manifest.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return fail(e);
  }
}

}  // namespace granstudy::cli
