// granstudy run / status / query / export: the sweep and its database.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <map>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "common/csv.hpp"
#include "common/text.hpp"
#include "common/files.hpp"
#include "db/database.hpp"
#include "db/store.hpp"
#include "db/stored_values.hpp"
#include "engine/lammps_io.hpp"
#include "engine/params.hpp"
#include "cli/sweep_board.hpp"
#include "runner/runner.hpp"
#include "runner/slurm.hpp"
#include "study/study.hpp"

namespace granstudy::cli {

namespace {

int error(const std::exception& e) {
  std::fprintf(stderr, "granstudy: error: %s\n", e.what());
  return 2;
}


}  // namespace

int cmd_run(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("run");
    runner::RunOptions opt;
    opt.db_path = a.value("db", db::default_db_path());
    if (auto j = a.value("jobs"); !j.empty()) opt.jobs = option_int("jobs", j, 1);
    if (auto c = a.value("checkpoint-every"); !c.empty()) opt.checkpoint_every = option_number("checkpoint-every", c, 0);
    if (auto c = a.value("progress-every"); !c.empty()) opt.progress_every = option_number("progress-every", c, 0);
    opt.dry_run = a.flag("dry-run");
    opt.retry_failed = a.flag("retry-failed");
    opt.retry_stalled = a.flag("retry-stalled");
    const bool quiet = a.flag("quiet");
    if (auto sh = a.value("shard"); !sh.empty()) {
      try {
        opt.shard = study::parse_shard(sh);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      opt.journal = db::Journal::rollback;
    }
    const std::string manifest = a.value("manifest");
    std::optional<int> max_requeues;
    if (auto r = a.value("slurm-requeue"); !r.empty()) {
      max_requeues = option_int("slurm-requeue", r, 0);
      opt.take_over_running = true;
    }
    const auto pos = a.positionals();
    a.finish();
    if (pos.size() != 1) throw UsageError("run needs exactly one STUDY.json");
    // Everything is checked before anything is written.
    const study::Study study = study::load_study(pos[0]);
    if (!manifest.empty()) runner::check_study_matches_manifest(study, runner::read_manifest(manifest), manifest);
    if (!opt.dry_run) db::check_database_path(opt.db_path);
    const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    SweepBoard board(static_cast<std::size_t>(opt.jobs > 0 ? opt.jobs : hw), stderr);
    if (!quiet) opt.progress = &board;
    const int status = runner::run_study(study, opt);
    if (status == 128 + SIGUSR1 && max_requeues) {
      std::fflush(stdout);  // the summary before what the requeue says, in the task's log
      return runner::requeue_this_task(*max_requeues, stderr);
    }
    return status;
  } catch (const std::exception& e) {
    return error(e);
  }
}

namespace {

// A job's grid and case keys ("eps=0.88 mu=0 seed=7") where the study file is
// at hand (`status STUDY.json`), after its id; nothing otherwise.
using Labels = std::map<std::string, std::string>;
std::string label_of(const Labels& labels, const std::string& job_id) {
  const auto it = labels.find(job_id);
  return it == labels.end() ? std::string() : "  " + it->second;
}

// Running jobs as their owners last wrote them (every --progress-every s), and
// jobs paused at a checkpoint.
void print_live_jobs(const std::vector<db::LiveJob>& live, const Labels& labels) {
  bool running = false, paused = false;
  for (const auto& l : live) {
    if (!l.running) continue;
    if (!running) std::printf("\nrunning jobs (as their owners last wrote them, every few seconds):\n");
    running = true;
    if (!l.owner_gone.empty()) {
      // No ETA from a dead owner: its numbers stopped when it did.
      std::printf("  %s  owner on %s gone (%s)", l.job_id.c_str(), db::owner_host(l.owner).c_str(),
                  l.owner_gone.c_str());
      if (l.progress)
        std::printf(", last at step %lld (%s)", static_cast<long long>(l.progress->step), l.written_at.c_str());
      std::printf(": the next run takes it over\n");
      continue;
    }
    if (!l.progress) {
      std::printf("  %s  %s\n", l.job_id.c_str(),
                  l.recorded ? "started, no progress written yet"
                             : "running (a schema-2 database: its writer, an older granstudy, records no progress)");
      continue;
    }
    const db::JobProgress& p = *l.progress;
    std::printf("  %s  step %-10lld KE/grain %.2e -> %.0e  %6.0f steps/s  ETA ~%s  (at %s)%s\n", l.job_id.c_str(),
                static_cast<long long>(p.step), p.ke_per_grain, p.ke_stop, p.steps_per_s,
                short_duration(p.eta_s ? *p.eta_s : NAN).c_str(), l.written_at.c_str(),
                label_of(labels, l.job_id).c_str());
  }
  for (const auto& l : live) {
    if (l.running) continue;
    if (!paused) std::printf("\npaused jobs (pending, resume from their checkpoint):\n");
    paused = true;
    std::printf("  %s  paused at step %lld%s\n", l.job_id.c_str(), static_cast<long long>(l.paused_at),
                label_of(labels, l.job_id).c_str());
  }
}

}  // namespace

int cmd_status(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("status");
    const std::string path = a.value("db", db::default_db_path());
    const auto pos = a.positionals();
    a.finish();
    std::optional<std::string> name;
    if (pos.size() > 1) throw UsageError("status takes at most one study (STUDY.json or its name)");
    // A study is named as everywhere else: its file, or the name the database holds.
    const bool is_file = pos.size() == 1 && (std::filesystem::exists(pos[0]) || pos[0].ends_with(".json"));
    Labels labels;
    if (is_file) {
      const study::Study study = study::load_study(pos[0]);
      name = study.name;
      for (const auto& j : study.jobs) labels[j.id] = runner::describe(j.varying);
    }
    db::Database d(path, db::OpenMode::read_only);
    if (pos.size() == 1 && !is_file) {
      db::require_study(d, pos[0]);
      name = pos[0];
    }
    const auto rows = db::job_states(d, name);
    if (rows.empty()) {
      std::printf(name ? "study %s has no jobs in %s\n" : "%s%s: no studies\n", name ? name->c_str() : "",
                  path.c_str());
      return 0;
    }
    std::string current;
    for (const auto& r : rows) {
      if (r.study != current || &r == &rows.front()) {
        std::printf("%s%s\n", &r == &rows.front() ? "" : "\n",
                    r.study.empty() ? "(jobs of no study: `granstudy gc` removes them)" : r.study.c_str());
        current = r.study;
      }
      std::printf("  %-10s %lld\n", std::string(to_string(r.state)).c_str(), static_cast<long long>(r.count));
    }
    print_live_jobs(db::live_jobs(d, name), labels);
    for (const db::JobState ended : {db::JobState::stalled, db::JobState::did_not_arrest, db::JobState::failed}) {
      bool header = false;
      for (const auto& f : db::jobs_ended_as(d, ended, name)) {
        if (!header)
          std::printf("\n%s jobs:\n", ended == db::JobState::did_not_arrest ? "did-not-arrest"
                                                                           : std::string(to_string(ended)).c_str());
        header = true;
        std::printf("  %s  [%s]%s  %s\n", f.job_id.c_str(), f.studies.empty() ? "of no study" : f.studies.c_str(),
                    label_of(labels, f.job_id).c_str(), f.reason.c_str());
      }
    }
    return 0;
  } catch (const std::exception& e) {
    return error(e);
  }
}

int cmd_query(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("query");
    const std::string path = a.value("db", db::default_db_path());
    std::string format = a.value("format");
    const auto pos = a.positionals();
    a.finish();
    if (pos.size() != 1) throw UsageError("query needs exactly one SQL string");
    if (format.empty()) format = isatty(fileno(stdout)) ? "table" : "csv";
    if (format != "csv" && format != "tsv" && format != "json" && format != "table")
      throw UsageError("--format " + format + ": expected csv, tsv, json or table");
    db::Database d(path, db::OpenMode::read_only);
    db::Stmt st = db::prepare_read_only_query(d, pos[0]);
    const int nc = st.columns();
    std::vector<std::string> names;
    for (int c = 0; c < nc; ++c) names.push_back(st.name(c));
    std::vector<std::vector<std::string>> rows;
    nlohmann::ordered_json jrows = nlohmann::ordered_json::array();
    while (st.step()) {
      if (format == "json") {
        nlohmann::ordered_json row;
        for (int c = 0; c < nc; ++c) {
          auto& cell = row[names[static_cast<std::size_t>(c)]];
          switch (st.column_type(c)) {
            case db::Stmt::ColumnType::null: cell = nullptr; break;
            case db::Stmt::ColumnType::integer: cell = st.int64(c); break;
            case db::Stmt::ColumnType::real: cell = st.real(c); break;
            default: cell = st.cell_text(c);
          }
        }
        jrows.push_back(row);
      } else {
        std::vector<std::string> row;
        for (int c = 0; c < nc; ++c) {
          // A table is read by eye: six significant digits (csv, tsv and json keep every digit).
          if (format == "table" && st.column_type(c) == db::Stmt::ColumnType::real) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6g", st.real(c));
            row.emplace_back(buf);
          } else {
            row.push_back(st.cell_text(c));
          }
        }
        rows.push_back(std::move(row));
      }
    }
    if (format == "json") {
      std::printf("%s\n", jrows.dump(1).c_str());
    } else if (format == "table") {
      std::vector<std::size_t> w(names.size());
      for (std::size_t c = 0; c < names.size(); ++c) w[c] = names[c].size();
      for (const auto& r : rows)
        for (std::size_t c = 0; c < r.size(); ++c) w[c] = std::max(w[c], r[c].size());
      auto line = [&](const std::vector<std::string>& r) {
        for (std::size_t c = 0; c < r.size(); ++c) std::printf("%s%-*s", c ? "  " : "", static_cast<int>(w[c]), r[c].c_str());
        std::printf("\n");
      };
      line(names);
      std::vector<std::string> rule;
      for (auto x : w) rule.push_back(std::string(x, '-'));
      line(rule);
      for (const auto& r : rows) line(r);
    } else {
      const char sep = format == "csv" ? ',' : '\t';
      std::fputs(common::csv_line(names, sep).c_str(), stdout);
      for (const auto& r : rows) std::fputs(common::csv_line(r, sep).c_str(), stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    return error(e);
  }
}

int cmd_export(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("export");
    const std::string path = a.value("db", db::default_db_path());
    const std::string format = a.value("format", "lammps-dump");
    const std::string out_path = a.value("out");
    const auto pos = a.positionals();
    a.finish();
    if (pos.size() != 1) throw UsageError("export needs exactly one JOB (hash or prefix)");
    if (format != "lammps-dump" && format != "csv") throw UsageError("--format " + format + ": expected lammps-dump or csv");
    db::Database d(path, db::OpenMode::read_only);
    const std::vector<std::string> matches = db::jobs_with_prefix(d, pos[0]);
    if (matches.empty()) throw UsageError("no job " + pos[0] + " in " + path);
    if (matches.size() > 1)
      throw UsageError("job prefix " + pos[0] + " is ambiguous: " + std::to_string(matches.size()) + " jobs match");
    const std::string job = matches.front();
    const auto fc = db::final_configuration(d, job);
    if (!fc) throw UsageError("job " + job + " has no final configuration (not done)");
    if (fc->state.size() == 0)
      throw UsageError(path + ": this database holds results only (job " + job +
                       " has results but no final grains: `merge --results-only` drops them); export it from the "
                       "database that ran it");
    std::ostringstream os;
    const GrainState& s = fc->state;
    if (format == "csv") {
      // The dump's columns and order (engine/lammps_io.cpp), comma-separated.
      os << "id,type,x,y,z,radius,vx,vy,vz\n";
      char buf[512];
      for (std::size_t i = 0; i < s.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.tag[i] + 1,
                      s.is_bed(i) ? 2 : 1, s.x[i].x, s.x[i].y, s.x[i].z, s.radius[i], s.v[i].x, s.v[i].y, s.v[i].z);
        os << buf;
      }
    } else {
      write_dump(os, s, fc->steps);
    }
    if (out_path.empty()) {
      std::fputs(os.str().c_str(), stdout);
    } else {
      // Beside the file, what `measure` needs to measure it as the job was
      // measured (its bulk margins among its parameters): OUT.granstudy.json.
      nlohmann::json side;
      side["granstudy_export"] = 1;
      side["job_id"] = job;
      db::Stmt params = d.prepare("SELECT params_json FROM jobs WHERE job_id = ?1");
      params.bind(1, job);
      params.step();
      side["params"] = db::canonical_params(params.text(0), job);
      const std::string side_path = out_path + ".granstudy.json";
      common::write_atomically(side_path, side.dump(1) + "\n");
      common::write_atomically(out_path, os.str());
      std::fprintf(stderr, "wrote %s (%zu grains of job %s) and %s (its parameters, which `measure` reads)\n",
                   out_path.c_str(), s.size(), job.c_str(), side_path.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return error(e);
  }
}

int cmd_studies(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("studies");
    const std::string path = a.value("db", db::default_db_path());
    a.finish();
    db::Database d(path, db::OpenMode::read_only);
    const auto all = db::study_summaries(d);
    if (all.empty()) {
      std::printf("%s: no studies\n", path.c_str());
      return 0;
    }
    using db::JobState;
    // CPU h: measured, every run of its jobs (shared jobs count in each study);
    // estimated: the study file's estimated_cpu_hours ("-": it states none).
    std::printf("%-24s %6s %6s %7s %14s %6s %7s %8s %9s  %-10s %s\n", "study", "jobs", "done", "stalled",
                "did not arrest", "failed", "to run", "CPU h", "estimated", "left it", "last run");
    for (const auto& s : all) {
      const std::size_t to_run = s.states.total() - s.states.ended();
      char estimated[32] = "-";
      if (s.estimated_cpu_hours > 0) std::snprintf(estimated, sizeof estimated, "%.1f", s.estimated_cpu_hours);
      std::printf("%-24s %6zu %6zu %7zu %14zu %6zu %7zu %8.2f %9s  %-10zu %s\n", s.name.c_str(), s.states.total(),
                  s.states[JobState::done], s.states[JobState::stalled], s.states[JobState::did_not_arrest],
                  s.states[JobState::failed], to_run, s.cpu_hours, estimated, s.left, s.updated_at.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return error(e);
  }
}

int cmd_forget(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("forget");
    const std::string path = a.value("db", db::default_db_path());
    const auto pos = a.positionals();
    a.finish();
    if (pos.size() != 1) throw UsageError("forget needs one STUDY (its name, as `granstudy studies` lists it)");
    db::check_database_path(path);
    if (!std::filesystem::exists(path)) throw UsageError("no database " + path);
    db::Database d(path, db::OpenMode::read_write, db::journal_of(path));  // a shard file keeps its journal
    const std::size_t n = db::forget_study(d, pos[0]);
    std::printf("forgot study %s: %s unlinked from it; their results stay (shared ones stay in their other "
                "studies; `granstudy gc` removes jobs of no study)\n",
                pos[0].c_str(), common::count_of(n, "job").c_str());
    return 0;
  } catch (const std::exception& e) {
    return error(e);
  }
}

int cmd_gc(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("gc");
    const std::string path = a.value("db", db::default_db_path());
    const bool dry = a.flag("dry-run"), expired = a.flag("expired");
    a.finish();
    db::check_database_path(path);
    if (!std::filesystem::exists(path)) throw UsageError("no database " + path);
    db::Database d(path, dry ? db::OpenMode::read_only : db::OpenMode::read_write,
                   dry ? db::Journal::wal : db::journal_of(path));  // a shard file keeps its journal
    const db::GcReport r = db::collect_orphans(d, dry, expired);
    std::printf("%s %s of no study: %s, %s, %s, %s, %s, %zu history rows, %zu progress rows%s\n",
                dry ? "would delete" : "deleted", common::count_of(r.jobs, "job").c_str(),
                common::count_of(r.runs, "run").c_str(), common::count_of(r.results, "result").c_str(),
                common::count_of(r.distributions, "distribution row").c_str(),
                common::count_of(r.final_grains, "final grain").c_str(),
                common::count_of(r.checkpoints, "checkpoint").c_str(), r.history_rows, r.progress_rows,
                dry ? " (dry run: nothing deleted)" : "");
    if (!r.abandoned.empty()) {
      std::printf("%s of no study left running by an owner that is gone%s:\n",
                  common::count_of(r.abandoned.size(), "job").c_str(),
                  expired ? (dry ? " (would be deleted: --expired)" : " (deleted: --expired)")
                          : " (kept; gc --expired deletes them)");
      for (const auto& j : r.abandoned)
        std::printf("  %s  owner on %s, %s\n", j.job_id.c_str(), db::owner_host(j.owner).c_str(), j.why.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return error(e);
  }
}

}  // namespace granstudy::cli
