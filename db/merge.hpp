// Merging databases by job identity: the shard files of a Slurm array (or any
// granstudy databases) into one. A job's science rows (its results,
// distributions, final grains and checkpoint) travel together; its runs are
// appended without duplicates; merging the same input twice changes nothing.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "db/database.hpp"

namespace granstudy::db {

// A job that two inputs computed differently (or, impossibly, whose identity
// names two parameter sets).
struct MergeConflict : DbError {
  using DbError::DbError;
};

struct MergeStats {
  std::size_t jobs_added = 0;     // new in the output
  std::size_t jobs_replaced = 0;  // the input had gone further (done where the output was not)
  std::size_t jobs_same = 0;      // already there, identical
  std::size_t jobs_kept = 0;      // the output had gone further
  std::size_t jobs_completed = 0;  // identical, and given distribution kinds only the input measured (counted in jobs_same)
  std::size_t runs_added = 0;
};

// An input is fit to merge: it exists, passes PRAGMA integrity_check and has
// a schema version this granstudy reads (at most its own: an older one is
// merged from a migrated copy). Throws DbError naming the file and why;
// returns the file's schema version.
int check_merge_input(const std::string& path);

// Merge one input into `out` in one transaction (all or nothing). A job done
// in both with different science rows (results but their wall time,
// distributions, final grains, the final state but its wall time) throws MergeConflict naming
// the job and both files; the states are compared only where both files hold
// them (a results-only file holds none), and a state only the input holds is taken.
// `out_name` is how messages name the output (it may be written under a
// temporary name), `input_name` the input (default: input_path; a migrated copy's original).
MergeStats merge_database(Database& out, const std::string& input_path, const std::string& out_name,
                          const std::string& input_name = "");

struct MergeOptions {
  // Leave out the ended jobs' states (final grains and checkpoints): a file
  // of a study's results and distributions, small enough to keep beside its
  // figures. `figure` and `query` read it; merged into a database it brings
  // its jobs as done (a resumed study runs only the rest); `export` and
  // figure 1 need the states. A job not yet ended keeps its last checkpoint,
  // so a study in progress continues from it.
  bool results_only = false;
};

// Merge the input files into the file `into` (created if absent), all or
// nothing: every input is checked first (check_merge_input, and `into` too if
// it exists), the merge is written to `into`.merging (a copy of `into`, by
// VACUUM INTO, with a rollback journal), checked, and renamed over `into`.
// Refuses an `into` that another process has open (a non-empty -wal file).
// Says what each input brought on `log`.
// With results_only, `into` holds no ended job's state afterwards (MergeOptions).
MergeStats merge_files(const std::vector<std::string>& inputs, const std::string& into, std::FILE* log,
                       const MergeOptions& opt = {});

// Of these job ids, those that have not ended (done or stalled) in `db`, absent ones included.
std::vector<std::string> jobs_not_ended(Database& db, const std::vector<std::string>& job_ids);

}  // namespace granstudy::db
