// A study as a Slurm job array: one task per shard (shard.hpp), each writing
// its own database file (D/shards/shard-I.db, rollback journal: safe on a
// network filesystem), self-requeued at the time limit, merged afterwards
// (db/merge.hpp). The directory D holds everything:
//   D/manifest.json   the study, the shard of every job, the sbatch options, the submissions
//   D/array.sbatch    the array script (granstudy run --shard $SLURM_ARRAY_TASK_ID/N ...)
//   D/shards/         one database per shard
//   D/logs/           one log per shard (appended across requeues)
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/study.hpp"

namespace granstudy::runner {

struct SlurmError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A Slurm command is not installed: the caller exits 2.
struct SlurmMissing : SlurmError {
  using SlurmError::SlurmError;
};

struct SlurmSubmitOptions {
  std::string dir;              // D
  std::string study_path;       // absolute path of the study file (tasks read it)
  std::string granstudy;        // absolute path of the granstudy binary the tasks run
  int shards = 1;
  std::string partition;        // empty: the cluster's default
  std::string time;             // --time of each task, HH:MM:SS (empty: the partition's default)
  int cpus_per_task = 1;        // and `granstudy run --jobs`
  int max_running = 0;          // array throttle %M; 0: none
  int signal_lead_s = 300;      // USR1 this many seconds before the time limit
  double checkpoint_every = 60;
  int max_requeues = 100;       // self-requeues per task at the time limit
  // More sbatch options, each one "#SBATCH" line as given: --account=A,
  // --qos=Q, --mem=M, and every --sbatch-arg (checked: runner/sbatch_options.hpp).
  std::vector<std::string> sbatch_args;
  bool dry_run = false;
};

// Writes D/manifest.json and D/array.sbatch, submits the array and prints its
// job id; with dry_run prints the plan and the script and writes nothing.
int slurm_submit(const study::Study& study, const SlurmSubmitOptions& opt, std::FILE* out);

// Jobs done / running / pending / failed per shard (from the shard files)
// beside each task's Slurm state (squeue; sacct where accounting exists).
int slurm_status(const std::string& dir, std::FILE* out);

// Submits again only the shards that are neither finished nor in the queue.
int slurm_resubmit(const std::string& dir, bool dry_run, std::FILE* out);

// D/manifest.json, parsed; throws SlurmError naming the file.
nlohmann::json read_manifest(const std::string& path);

// The study a task reads must be the one that was submitted: same jobs.
// Throws SlurmError saying what changed.
void check_study_matches_manifest(const study::Study& study, const nlohmann::json& manifest, const std::string& path);

// At Slurm's time-limit warning, after the sweep checkpointed and closed its
// database: requeue this array task (scontrol requeue JOB_TASK) unless it
// has been requeued max_requeues times already. Returns the exit status for
// the process (0 requeued, 1 not) and says what it did on `err`.
int requeue_this_task(int max_requeues, std::FILE* err);

}  // namespace granstudy::runner
