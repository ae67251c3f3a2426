// Database round trips: schema and migrations, claims and leases,
// checkpoints, results, and refusal of newer schemas.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "db/database.hpp"
#include "db/merge.hpp"
#include "db/store.hpp"
#include "engine/measure.hpp"
#include "engine/simulation.hpp"
#include "study/identity.hpp"

namespace granstudy::db {
namespace {

namespace fs = std::filesystem;

struct TempDb {
  std::string path;
  TempDb() {
    path = (fs::temp_directory_path() / ("granstudy_test_" + std::to_string(::getpid()) + "_" +
                                          std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".db"))
               .string();
    clean();
  }
  ~TempDb() { clean(); }
  void clean() {
    for (const char* s : {"", "-wal", "-shm"}) fs::remove(path + s);
  }
};

std::vector<JobRecord> jobs_for(std::initializer_list<double> mus) {
  std::vector<JobRecord> out;
  for (double mu : mus) {
    SimParams p;
    p.mu = mu;
    out.push_back({study::job_identity(p), p});
  }
  return out;
}

TEST(Database, CreatesSchemaWithVersionAndWal) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  Stmt v = d.prepare("PRAGMA user_version");
  v.step();
  EXPECT_EQ(v.int64(0), kSchemaVersion);
  Stmt j = d.prepare("PRAGMA journal_mode");
  j.step();
  EXPECT_EQ(j.text(0), "wal");
  // Reopening is a no-op migration.
  Database again(t.path, OpenMode::read_write);
}

// The parameter keys live in one table (engine/params.cpp): the schema's
// per-parameter columns of `jobs`, `granstudy params` and params_to_json must
// all be that table, no more, no less.
TEST(Database, SchemaColumnsAreTheParameterTable) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  std::set<std::string> columns;
  Stmt st = d.prepare("SELECT name FROM pragma_table_info('jobs')");
  while (st.step()) columns.insert(st.text(0));
  for (const char* bookkeeping : {"job_id", "params_json", "state", "reason", "claimed_by", "lease_expires", "created_at"})
    EXPECT_EQ(columns.erase(bookkeeping), 1u) << bookkeeping;
  std::set<std::string> keys;
  for (const auto& info : param_table()) keys.insert(std::string(info.name));
  EXPECT_EQ(columns, keys);
  std::set<std::string> json_keys;
  const nlohmann::json defaults = params_to_json(SimParams{});
  for (const auto& [k, v] : defaults.items()) json_keys.insert(k);
  EXPECT_EQ(json_keys, keys);
  // And a stored job reads back to the same parameters.
  SimParams p;
  p.mu = 0.25;
  p.contact = ContactLaw::hertz;
  EXPECT_EQ(params_to_json(params_from_json(params_to_json(p))), params_to_json(p));
}

// A database written by granstudy before schema version 2 (tests/data/
// database_v1.sql) opens migrated: every row kept, stall_time at its default,
// the new states allowed, references intact, and every job's identity the
// same, so that its study resumes instead of running again.
TEST(Database, MigratesAVersionOneDatabase) {
  TempDb t;
  {
    std::ifstream in(std::string(GRANSTUDY_TEST_DATA_DIR) + "/database_v1.sql");
    ASSERT_TRUE(in) << "tests/data/database_v1.sql";
    const std::string sql((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(t.path.c_str(), &raw), SQLITE_OK);
    char* err = nullptr;
    ASSERT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_close(raw);
  }
  auto count = [](Database& d, const std::string& sql) {
    Stmt st = d.prepare(sql);
    st.step();
    return st.int64(0);
  };
  {
    Database v1(t.path, OpenMode::read_only);  // read-only opens leave the file as it is
    EXPECT_EQ(count(v1, "PRAGMA user_version"), 1);
  }
  Database d(t.path, OpenMode::read_write);
  EXPECT_EQ(count(d, "PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(count(d, "SELECT count(*) FROM job_history"), 0);  // version 3: the tables exist, no history yet
  EXPECT_EQ(count(d, "SELECT count(*) FROM job_progress"), 0);
  EXPECT_EQ(count(d, "SELECT count(*) FROM jobs WHERE state = 'done' AND stall_time = 100"), 2);
  EXPECT_EQ(count(d, "SELECT count(*) FROM runs WHERE status = 'converged'"), 2);
  EXPECT_EQ(count(d, "SELECT count(*) FROM results"), 2);
  EXPECT_EQ(count(d, "SELECT count(*) FROM study_jobs"), 2);
  EXPECT_EQ(count(d, "SELECT count(*) FROM checkpoints"), 1);
  EXPECT_EQ(count(d, "SELECT count(*) FROM pragma_foreign_key_check"), 0);
  EXPECT_EQ(count(d, "PRAGMA foreign_keys"), 1);
  {
    Stmt ic = d.prepare("PRAGMA integrity_check");
    ic.step();
    EXPECT_EQ(ic.text(0), "ok");
  }
  // The same identities from the stored parameters (stall_time left out at its default).
  Stmt jobs = d.prepare("SELECT job_id, params_json FROM jobs");
  int n = 0;
  while (jobs.step()) {
    EXPECT_EQ(study::job_identity(params_from_json(nlohmann::json::parse(jobs.text(1)))), jobs.text(0));
    ++n;
  }
  EXPECT_EQ(n, 2);
  // What version 2 adds is accepted, and references are enforced again.
  d.exec("UPDATE jobs SET state = 'stalled' WHERE mu = 0");
  d.exec("UPDATE runs SET status = 'stalled' WHERE job_id IN (SELECT job_id FROM jobs WHERE mu = 0)");
  // … and what version 5 adds (a flow that did not arrest), in both tables.
  d.exec("UPDATE jobs SET state = 'did_not_arrest' WHERE mu = 0");
  d.exec("UPDATE runs SET status = 'did_not_arrest' WHERE job_id IN (SELECT job_id FROM jobs WHERE mu = 0)");
  EXPECT_EQ(count(d, "SELECT count(*) FROM study_results WHERE state = 'did_not_arrest'"), 1);
  EXPECT_THROW(d.exec("INSERT INTO study_jobs(study_id, job_id) VALUES (1, 'no-such-job')"), DbError);
  EXPECT_THROW(d.exec("UPDATE jobs SET state = 'lost'"), DbError);
}

// Files of one schema version can order their columns differently: a file
// migrated from version 2 has the incline columns at the end of jobs (ALTER
// TABLE), a new one has them where schema.sql puts them; a file of the first
// schema 3 (2026-12-17, as the committed studies/results/*.db were first
// written) has none. Merge copies by column name, so every value lands in its
// column, and a read-write open gives the first schema 3 its columns and view.
TEST(Database, MergeCopiesByColumnNameAndTheFirstSchema3IsRepaired) {
  TempDb migrated, first3, fresh, fresh2;
  auto load_v1 = [](const std::string& path) {
    std::ifstream in(std::string(GRANSTUDY_TEST_DATA_DIR) + "/database_v1.sql");
    const std::string sql((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  };
  load_v1(migrated.path);
  load_v1(first3.path);
  auto rows = [](Database& d, const std::string& schema) {
    Stmt st = d.prepare("SELECT job_id, N, kn, mu, seed, state, stall_time, created_at, tilt, flow_time FROM " + schema +
                        ".jobs ORDER BY job_id");
    std::vector<std::string> out;
    while (st.step()) {
      std::string r;
      for (int c = 0; c < st.columns(); ++c) r += st.cell_text(c) + "|";
      out.push_back(r);
    }
    return out;
  };
  std::vector<std::string> want;
  {
    Database d(migrated.path, OpenMode::read_write);  // 1 -> 3: tilt, flow_tilt, flow_time at the end
    want = rows(d, "main");
    Database f(first3.path, OpenMode::read_write);
    // The first schema 3: no incline columns, a view without them (and schema 4's and 6's runs columns not yet).
    // (Its view as it was written: today's text without the incline columns.)
    Stmt view = f.prepare("SELECT replace(sql, ' j.tilt,' || char(10) || '         j.flow_tilt, j.flow_time,', '') "
                          "FROM sqlite_master WHERE name = 'study_results'");
    ASSERT_TRUE(view.step());
    const std::string first_view = view.text(0);
    ASSERT_EQ(first_view.find("tilt"), std::string::npos) << first_view;
    f.exec("DROP VIEW study_results; ALTER TABLE jobs DROP COLUMN tilt; ALTER TABLE jobs DROP COLUMN flow_tilt; "
           "ALTER TABLE jobs DROP COLUMN flow_time; ALTER TABLE runs DROP COLUMN arithmetic_revision; ALTER TABLE runs DROP COLUMN cpu_s; " +
           first_view + "; PRAGMA user_version = 3");
  }
  ASSERT_EQ(want.size(), 2u);
  {
    // Opened for writing, it gets its columns and today's view, then schema 4.
    Database d(first3.path, OpenMode::read_write);
    EXPECT_EQ(rows(d, "main"), want);
    Stmt v = d.prepare("SELECT count(*) FROM study_results WHERE tilt = 0 AND flow_tilt = 0");
    v.step();
    EXPECT_EQ(v.int64(0), 2);
  }
  merge_files({migrated.path}, fresh.path, nullptr);  // tilt at the end of jobs, into a file with it in the middle
  merge_files({first3.path}, fresh2.path, nullptr);
  for (const auto* out : {&fresh, &fresh2}) {
    Database d(out->path, OpenMode::read_only);
    EXPECT_EQ(rows(d, "main"), want) << out->path;
  }
}

// A database of schema 5 (before runs.cpu_s), opened read-only, is not
// migrated: what reads it does without the column (its wall time stands for
// the CPU time), and the file stays as it was.
TEST(Database, AnOlderSchemaReadOnlyIsReadWithoutItsNewerColumns) {
  TempDb t;
  {
    Database d(t.path, OpenMode::read_write);
    d.exec("INSERT INTO studies(study_id, name, spec_json, created_at, updated_at) VALUES (1, 's', '{}', 'now', 'now');"
           "INSERT INTO jobs(job_id, params_json, state, created_at) VALUES ('a', '{}', 'done', 'now');"
           "INSERT INTO study_jobs VALUES (1, 'a');"
           "INSERT INTO runs(job_id, status, started_at, wall_s, host, granstudy_version, git_rev, compiler, build_type) "
           "VALUES ('a', 'converged', 'now', 7200, 'h', 'v', 'g', 'c', 'b');"
           "ALTER TABLE runs DROP COLUMN cpu_s; PRAGMA user_version = 5");
  }
  Database ro(t.path, OpenMode::read_only);
  const auto s = study_summaries(ro);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].cpu_hours, 2.0);
  Stmt v = ro.prepare("PRAGMA user_version");
  ASSERT_TRUE(v.step());
  EXPECT_EQ(v.int64(0), 5);
}

TEST(Database, NewerSchemaAndForeignFilesAreRefused) {
  TempDb t;
  {
    Database d(t.path, OpenMode::read_write);
    d.exec("PRAGMA user_version = 99");
  }
  EXPECT_THROW(Database(t.path, OpenMode::read_write), DbError);
  EXPECT_THROW(Database(t.path, OpenMode::read_only), DbError);
  EXPECT_THROW(check_database_path(t.path), DbError);
  TempDb foreign;
  {
    sqlite3* raw = nullptr;
    sqlite3_open(foreign.path.c_str(), &raw);
    sqlite3_exec(raw, "CREATE TABLE other(x)", nullptr, nullptr, nullptr);
    sqlite3_close(raw);
  }
  EXPECT_THROW(Database(foreign.path, OpenMode::read_write), DbError);
  EXPECT_THROW(check_database_path("/nonexistent-dir/x.db"), DbError);
  EXPECT_FALSE(fs::exists("/nonexistent-dir/x.db"));
}

// A file that holds an object granstudy did not write is refused, by its
// name, before any of its statements runs: a planted trigger never fires.
TEST(Database, SchemaObjectsGranstudyDidNotWriteAreRefused) {
  const std::vector<std::pair<std::string, std::string>> planted = {
      {"trigger 'wipe'", "CREATE TRIGGER wipe AFTER DELETE ON study_jobs BEGIN DELETE FROM results; END"},
      {"trigger 'on_read'", "CREATE TRIGGER on_read AFTER INSERT ON meta BEGIN DELETE FROM jobs; END"},
      {"view 'mine'", "CREATE VIEW mine AS SELECT 1"},
      {"view 'study_results' (its text is not the one granstudy writes)",
       "DROP VIEW study_results; CREATE VIEW study_results AS SELECT * FROM jobs"},
      {"table 'notes'", "CREATE TABLE notes(x)"},
      {"index 'by_mu'", "CREATE INDEX by_mu ON jobs(mu)"}};
  for (const auto& [name, sql] : planted) {
    TempDb t;
    {
      Database d(t.path, OpenMode::read_write);
      d.exec(sql);
    }
    for (const OpenMode mode : {OpenMode::read_only, OpenMode::read_write}) {
      try {
        Database d(t.path, mode);
        ADD_FAILURE() << name << " was opened";
      } catch (const DbError& e) {
        EXPECT_NE(std::string(e.what()).find(name + " is not part of the schema granstudy writes"), std::string::npos)
            << e.what();
      }
    }
  }
  TempDb ok;
  {
    Database d(ok.path, OpenMode::read_write);
    d.exec("ANALYZE");  // SQLite's own sqlite_stat1 is no stranger
  }
  EXPECT_NO_THROW(Database(ok.path, OpenMode::read_only));
}

// JobState is the schema's list of states (plus `interrupted`, which only
// readers see), each name round trips, and every run outcome maps to one state.
TEST(JobState, IsTheSchemasStatesAndEachRunOutcomeHasOne) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  const auto jobs = jobs_for({0.5});
  register_study(d, {"s", "", nlohmann::json::object()}, jobs);
  for (std::size_t k = 0; k < kJobStates; ++k) {
    const auto s = static_cast<JobState>(k);
    const std::string name(to_string(s));
    ASSERT_EQ(parse_job_state(name), s) << name;
    Stmt up = d.prepare("UPDATE jobs SET state = ?1 WHERE job_id = ?2");
    up.bind(1, name).bind(2, jobs[0].job_id);
    if (s == JobState::interrupted) EXPECT_THROW(up.run(), DbError) << "the schema must not store " << name;
    else EXPECT_NO_THROW(up.run()) << "the schema refuses " << name;
  }
  EXPECT_EQ(parse_job_state("converged"), std::nullopt);
  Stmt bad = d.prepare("UPDATE jobs SET state = 'queued'");
  EXPECT_THROW(bad.run(), DbError);  // the CHECK holds no name JobState lacks (one probe)
  EXPECT_EQ(job_state_after(RunStatus::converged), JobState::done);
  EXPECT_EQ(job_state_after(RunStatus::stalled), JobState::stalled);
  EXPECT_EQ(job_state_after(RunStatus::did_not_arrest), JobState::did_not_arrest);
  EXPECT_EQ(to_string(JobState::did_not_arrest), "did_not_arrest");
  EXPECT_EQ(parse_job_state("did_not_arrest"), JobState::did_not_arrest);
  EXPECT_TRUE(has_ended(JobState::did_not_arrest));
  EXPECT_EQ(job_state_after(RunStatus::interrupted), JobState::pending);
  EXPECT_EQ(job_state_after(RunStatus::not_converged), JobState::failed);
  EXPECT_EQ(job_state_after(RunStatus::failed), JobState::failed);
  StateCounts c;
  c.add(JobState::done, 3);
  c.add(JobState::failed);
  c.add(JobState::interrupted);
  EXPECT_EQ(c.ended(), 4u);
  EXPECT_EQ(c.total(), 5u);
}

TEST(Store, RegisterIsIdempotentAndSharesJobsBetweenStudies) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  const auto a = register_study(d, {"a", "A", nlohmann::json::object()}, jobs_for({0.0, 0.5}));
  const auto b = register_study(d, {"b", "B", nlohmann::json::object()}, jobs_for({0.5, 1.0}));
  register_study(d, {"a", "A again", nlohmann::json::object()}, jobs_for({0.0, 0.5}));
  EXPECT_NE(a, b);
  Stmt n = d.prepare("SELECT count(*) FROM jobs");
  n.step();
  EXPECT_EQ(n.int64(0), 3);
  Stmt mu = d.prepare("SELECT mu, kn, contact, gamma_n FROM jobs ORDER BY mu");
  ASSERT_TRUE(mu.step());
  EXPECT_EQ(mu.real(0), 0.0);
  EXPECT_EQ(mu.real(1), 2e5);
  EXPECT_EQ(mu.text(2), "hooke");
  EXPECT_TRUE(mu.is_null(3));  // derived from eps
  // An edited study that dropped a case no longer holds its job; the job
  // stays, and so does study b's link to it.
  register_study(d, {"b", "B", nlohmann::json::object()}, jobs_for({1.0}));
  Stmt links = d.prepare("SELECT count(*) FROM study_jobs WHERE study_id = ?1");
  links.bind(1, b);
  links.step();
  EXPECT_EQ(links.int64(0), 1);
  Stmt still = d.prepare("SELECT count(*) FROM jobs");
  still.step();
  EXPECT_EQ(still.int64(0), 3);
  // A shard registers only its own jobs and unlinks nothing.
  register_study(d, {"a", "A", nlohmann::json::object()}, jobs_for({0.0}), false);
  Stmt shard = d.prepare("SELECT count(*) FROM study_jobs WHERE study_id = ?1");
  shard.bind(1, a);
  shard.step();
  EXPECT_EQ(shard.int64(0), 2);
}

TEST(Store, AnEditedOrderIsTheOrderItsJobsRun) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  const BuildInfo b = this_build();
  const auto first = jobs_for({0.0, 0.5, 1.0});
  const auto sid = register_study(d, {"s", "", nlohmann::json::object()}, first);
  const auto c0 = claim_next(d, sid, "host:1:a", 60, b);
  ASSERT_TRUE(c0);
  EXPECT_EQ(c0->job_id, first[0].job_id);  // the file's first case runs first
  // The same cases, the last moved first: the change says so, and the next claim follows the file.
  const std::vector<JobRecord> moved = {first[2], first[0], first[1]};
  const MembershipChange seen = membership_change(d, "s", moved);
  EXPECT_TRUE(seen.reordered);
  EXPECT_EQ(seen.joined + seen.left, 0u);
  MembershipChange ch;
  register_study(d, {"s", "", nlohmann::json::object()}, moved, true, &ch);
  EXPECT_TRUE(ch.reordered);
  EXPECT_EQ(ch.joined + ch.left, 0u);
  const auto c1 = claim_next(d, sid, "host:1:b", 60, b);
  ASSERT_TRUE(c1);
  EXPECT_EQ(c1->job_id, first[2].job_id);
  // The claimed job kept its claim through the relink (no state is touched).
  Stmt st = d.prepare("SELECT claimed_by FROM jobs WHERE job_id = ?1");
  st.bind(1, c0->job_id);
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.text(0), "host:1:a");
  // The same order again changes nothing; a new case put first runs first.
  EXPECT_FALSE(membership_change(d, "s", moved).reordered);
  const auto extra = jobs_for({2.0});
  const std::vector<JobRecord> grown = {extra[0], first[2], first[0], first[1]};
  EXPECT_TRUE(membership_change(d, "s", grown).reordered);
  register_study(d, {"s", "", nlohmann::json::object()}, grown, true, &ch);
  EXPECT_EQ(ch.joined, 1u);
  const auto c2 = claim_next(d, sid, "host:1:c", 60, b);
  ASSERT_TRUE(c2);
  EXPECT_EQ(c2->job_id, extra[0].job_id);
}

TEST(Store, ClaimsAreExclusiveAndLeasesExpire) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  const auto sid = register_study(d, {"s", "", nlohmann::json::object()}, jobs_for({0.0, 0.5}));
  const BuildInfo b = this_build();
  const auto c1 = claim_next(d, sid, "host:1:a", 60, b);
  const auto c2 = claim_next(d, sid, "host:1:b", 60, b);
  ASSERT_TRUE(c1 && c2);
  EXPECT_NE(c1->job_id, c2->job_id);
  EXPECT_FALSE(claim_next(d, sid, "host:1:c", 60, b));
  // A checkpoint from the owner is stored; from anyone else it is refused.
  EXPECT_TRUE(save_checkpoint(d, c1->job_id, "host:1:a", 1234, "blob", 60));
  EXPECT_FALSE(save_checkpoint(d, c1->job_id, "host:1:z", 1, "x", 60));
  // Let c1's lease expire: another owner takes it, with its checkpoint.
  d.exec("UPDATE jobs SET lease_expires = 0 WHERE job_id = '" + c1->job_id + "'");
  const auto c3 = claim_next(d, sid, "host:1:c", 60, b);
  ASSERT_TRUE(c3);
  EXPECT_EQ(c3->job_id, c1->job_id);
  ASSERT_TRUE(c3->checkpoint);
  EXPECT_EQ(*c3->checkpoint, "blob");
  EXPECT_EQ(c3->start_step, 1234);
  EXPECT_FALSE(save_checkpoint(d, c1->job_id, "host:1:a", 1, "late", 60));  // the old owner lost it
  // The old run row was closed as interrupted.
  Stmt r = d.prepare("SELECT count(*) FROM runs WHERE job_id = ?1 AND status = 'interrupted'");
  r.bind(1, c1->job_id);
  r.step();
  EXPECT_EQ(r.int64(0), 1);
}

TEST(Store, DeadOwnerOnThisHostIsDetected) {
  BuildInfo b = this_build();
  EXPECT_FALSE(owner_is_dead(b.host + ":" + std::to_string(::getpid()) + ":1"));
  EXPECT_TRUE(owner_is_dead(b.host + ":999999999:1"));  // no such pid
  EXPECT_FALSE(owner_is_dead("some-other-host:999999999:1"));
  EXPECT_FALSE(owner_is_dead(make_owner_id()));  // this process, in the current id format
}

// Why an owner is gone, as `status` and `gc` say it: an expired lease on any
// host (its time in UTC), a dead process on this one; nothing while alive.
TEST(Store, OwnerGoneSaysWhy) {
  const BuildInfo b = this_build();
  const std::string alive = make_owner_id();
  EXPECT_EQ(owner_gone_why(alive, 2e9, 1.9e9), "");
  EXPECT_EQ(owner_gone_why(alive, 1766599331.0, 1.9e9), "its lease expired at 2025-12-24T18:02:11Z");
  EXPECT_EQ(owner_gone_why("other-host:1:1:1", 1766599331.0, 1.9e9), "its lease expired at 2025-12-24T18:02:11Z");
  EXPECT_EQ(owner_gone_why("other-host:1:1:1", 2e9, 1.9e9), "");  // another host: the lease is trusted
  EXPECT_EQ(owner_gone_why(b.host + ":999999999:1", 2e9, 1.9e9), "its process (pid 999999999) is gone");
  EXPECT_EQ(owner_gone_why(alive, std::nullopt, 1.9e9), "it holds no lease");
  EXPECT_EQ(owner_host("node7:42:1:9"), "node7");
}

// A killed owner its parent has not reaped yet (a zombie) is dead, and so is a
// PID that now belongs to a process started at another time.
TEST(Store, ZombieAndReusedPidAreNotLiveOwners) {
  const BuildInfo b = this_build();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  // Wait (without reaping) until the child is a zombie.
  bool zombie = false;
  for (int k = 0; k < 500 && !zombie; ++k) {
    std::ifstream st("/proc/" + std::to_string(child) + "/stat");
    std::string all((std::istreambuf_iterator<char>(st)), std::istreambuf_iterator<char>());
    const auto paren = all.rfind(')');
    zombie = paren != std::string::npos && all.size() > paren + 2 && all[paren + 2] == 'Z';
    if (!zombie) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(zombie);
  EXPECT_TRUE(owner_is_dead(b.host + ":" + std::to_string(child) + ":0:1"));
  ::waitpid(child, nullptr, 0);

  // The parent process is alive; with a wrong start time it is "another process".
  const std::string self = make_owner_id();  // host:pid:start:nonce
  const auto p1 = self.find(':'), p2 = self.find(':', p1 + 1), p3 = self.find(':', p2 + 1);
  const std::string start = self.substr(p2 + 1, p3 - p2 - 1);
  ASSERT_NE(start, "0") << "no /proc start time";
  std::ifstream pst("/proc/" + std::to_string(::getppid()) + "/stat");
  std::string all((std::istreambuf_iterator<char>(pst)), std::istreambuf_iterator<char>());
  std::istringstream rest(all.substr(all.rfind(')') + 2));
  std::string field;
  for (int f = 3; f <= 22; ++f) rest >> field;  // field 22: start time
  const std::string parent = b.host + ":" + std::to_string(::getppid()) + ":";
  EXPECT_FALSE(owner_is_dead(parent + field + ":1"));
  EXPECT_TRUE(owner_is_dead(parent + std::to_string(std::stoull(field) + 1) + ":1"));
  EXPECT_FALSE(owner_is_dead(parent + "1"));  // the older id format: only existence is known
}

// A 120-grain pile that settles in a second, registered as one job.
SimParams small_settling_pile() {
  SimParams p;
  p.N = 120;
  p.Lx = p.Ly = 5;
  p.phi_i = 0.3;
  p.ke_stop = 1e-5;
  p.bulk_bottom = 1;
  p.bulk_top = 1;
  return p;
}

// What the runner stores for a converged run of sim.
Finished finished_converged(const Simulation& sim, const RunResult& r) {
  Finished f;
  f.attempt = {RunStatus::converged, "", r.steps, r.wall_s, r.particle_steps_per_s, std::nullopt};
  f.total_wall_s = r.wall_s;
  f.measurements = measure(sim);
  f.final_state = &sim.state();
  f.final_checkpoint = sim.checkpoint();
  return f;
}

// The stale writer (issue: SIGSTOP A for longer than its lease, B takes the
// job over, SIGCONT A): A's lease has run out when B claims; A then finishes
// the job first. A must write nothing, B's results are the job's: one
// converged run, one results row, written by the holder. The race in the
// order a paused process meets it, without timing: A's lease is 0 s.
TEST(Store, AnOwnerThatLostItsLeaseWritesNothing) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  const SimParams p = small_settling_pile();
  const auto sid = register_study(d, {"s", "", nlohmann::json::object()}, {{study::job_identity(p), p}});
  const std::string a = "hostA:1:1:a", b = "hostB:2:2:b";  // other hosts: only the lease counts
  const auto claim_a = claim_next(d, sid, a, 0.0, this_build());  // expires at once: A was "stopped"
  ASSERT_TRUE(claim_a);
  const auto claim_b = claim_next(d, sid, b, 600, this_build());  // B takes the expired job over
  ASSERT_TRUE(claim_b);
  EXPECT_EQ(claim_b->job_id, claim_a->job_id);
  Simulation sim(p);
  const RunResult r = sim.run();
  ASSERT_EQ(r.status, RunStatus::converged);
  const Finished f = finished_converged(sim, r);
  // A wakes up: its checkpoint, its release and its finish all write nothing.
  EXPECT_FALSE(save_checkpoint(d, claim_a->job_id, a, r.steps, f.final_checkpoint, 60));
  EXPECT_FALSE(release_job(d, *claim_a, a, f.attempt));
  EXPECT_FALSE(finish_job(d, *claim_a, a, f));
  auto count = [&](const std::string& sql) {
    Stmt st = d.prepare(sql);
    st.step();
    return st.int64(0);
  };
  EXPECT_EQ(count("SELECT count(*) FROM results"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM checkpoints"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM final_grains"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM runs WHERE status = 'converged'"), 0);
  {
    Stmt st = d.prepare("SELECT state, claimed_by FROM jobs");
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.text(0), "running");
    EXPECT_EQ(st.text(1), b);
  }
  {  // A's run row stays as B's claim closed it.
    Stmt st = d.prepare("SELECT status FROM runs WHERE run_id = ?1");
    st.bind(1, claim_a->run_id);
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.text(0), "interrupted");
  }
  // The holder finishes: one converged run (B's), one results row, done.
  EXPECT_TRUE(finish_job(d, *claim_b, b, f));
  EXPECT_EQ(count("SELECT count(*) FROM results"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM runs WHERE status = 'converged'"), 1);
  {
    Stmt st = d.prepare("SELECT run_id FROM runs WHERE status = 'converged'");
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.int64(0), claim_b->run_id);
  }
  EXPECT_EQ(count("SELECT count(*) FROM jobs WHERE state = 'done' AND claimed_by IS NULL"), 1);
  // And A, later still, cannot overwrite the done job.
  EXPECT_FALSE(finish_job(d, *claim_a, a, f));
  EXPECT_EQ(count("SELECT count(*) FROM runs WHERE status = 'converged'"), 1);
}

// The sweep's first ETA (cli/sweep_board.hpp): the study's last ended jobs,
// each its attempts summed, newest first; pending and failed jobs and other
// studies' jobs left out.
TEST(Store, RecentJobWallsSumEachEndedJobsAttemptsNewestFirst) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  const auto sid = register_study(d, {"s", "", nlohmann::json::object()}, jobs_for({0.0, 0.1, 0.2, 0.3, 0.4}));
  const auto other = register_study(d, {"other", "", nlohmann::json::object()}, jobs_for({0.9}));
  std::vector<std::string> ids;
  {
    Stmt st = d.prepare("SELECT job_id FROM study_jobs WHERE study_id = ?1 ORDER BY job_id");
    st.bind(1, sid);
    while (st.step()) ids.push_back(st.text(0));
  }
  ASSERT_EQ(ids.size(), 5u);
  const auto attempt = [&](const std::string& id, double wall, const char* ended) {
    Stmt ins = d.prepare(
        "INSERT INTO runs (job_id, status, started_at, ended_at, wall_s, host, granstudy_version, git_rev, compiler, "
        "build_type) VALUES (?1, 'converged', ?2, ?2, ?3, 'h', 'v', 'r', 'c', 'b')");
    ins.bind(1, id).bind(2, std::string(ended)).bind(3, wall);
    ins.step();
  };
  const auto set_state = [&](const std::string& id, const char* state) {
    Stmt up = d.prepare("UPDATE jobs SET state = ?2 WHERE job_id = ?1");
    up.bind(1, id).bind(2, std::string(state));
    up.step();
  };
  // ids[0]: done in two attempts (a resume), 100 + 300 s, ended last.
  attempt(ids[0], 100.0, "2026-12-22T10:00:00Z");
  attempt(ids[0], 300.0, "2026-12-22T12:00:00Z");
  set_state(ids[0], "done");
  attempt(ids[1], 50.0, "2026-12-22T11:00:00Z");  // stalled: ended too
  set_state(ids[1], "stalled");
  attempt(ids[2], 70.0, "2026-12-22T09:00:00Z");
  set_state(ids[2], "done");
  attempt(ids[3], 900.0, "2026-12-22T13:00:00Z");  // failed: not a cost to expect
  set_state(ids[3], "failed");
  // ids[4] pending, no attempt; the other study's job done, newest of all.
  {
    Stmt st = d.prepare("SELECT job_id FROM study_jobs WHERE study_id = ?1");
    st.bind(1, other);
    ASSERT_TRUE(st.step());
    const std::string o = st.text(0);
    attempt(o, 5000.0, "2026-12-22T14:00:00Z");
    set_state(o, "done");
  }
  const auto walls = [&](std::size_t most) {
    std::vector<double> w;
    for (const auto& r : recent_job_walls(d, sid, most)) w.push_back(r.wall_s);
    return w;
  };
  EXPECT_EQ(walls(4), (std::vector<double>{400.0, 50.0, 70.0}));
  EXPECT_EQ(walls(2), (std::vector<double>{400.0, 50.0}));
  EXPECT_EQ(recent_job_walls(d, sid, 1).front().job_id, ids[0]);  // (the newest, with its identity)
  EXPECT_TRUE(recent_job_walls(d, other + 1, 4).empty());
}

// A claim carries the steps its done seeds took (its ETA, runner/ke_trend.hpp):
// the jobs of its parameters with another seed, not another mu's, not its own.
TEST(Store, AClaimCarriesItsDoneSeedsSteps) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  std::vector<JobRecord> jobs;
  for (const auto& [mu, seed] : std::vector<std::pair<double, int>>{{0.5, 1}, {0.5, 2}, {0.5, 3}, {0.0, 4}}) {
    SimParams p;
    p.mu = mu;
    p.seed = static_cast<std::uint64_t>(seed);
    jobs.push_back({study::job_identity(p), p});
  }
  const auto sid = register_study(d, {"s", "", nlohmann::json::object()}, jobs);
  for (std::size_t k = 0; k < 2; ++k) {
    d.exec("UPDATE jobs SET state = 'done' WHERE job_id = '" + jobs[k].job_id + "'");
    d.exec("INSERT INTO results(job_id, steps) VALUES ('" + jobs[k].job_id + "', " + std::to_string(100000 * (k + 1)) + ")");
  }
  const auto third = claim_next(d, sid, "host:1:a", 60, this_build());
  ASSERT_TRUE(third);
  EXPECT_EQ(third->job_id, jobs[2].job_id);
  std::vector<std::int64_t> steps = third->seed_siblings_steps;
  std::sort(steps.begin(), steps.end());
  EXPECT_EQ(steps, (std::vector<std::int64_t>{100000, 200000}));
  const auto other_mu = claim_next(d, sid, "host:1:b", 60, this_build());
  ASSERT_TRUE(other_mu);
  EXPECT_EQ(other_mu->job_id, jobs[3].job_id);
  EXPECT_TRUE(other_mu->seed_siblings_steps.empty());
}

TEST(Store, FinishedJobRoundTrip) {
  TempDb t;
  Database d(t.path, OpenMode::read_write);
  const SimParams p = small_settling_pile();
  const auto sid = register_study(d, {"s", "", nlohmann::json::object()}, {{study::job_identity(p), p}});
  const auto claim = claim_next(d, sid, "me:1:x", 60, this_build());
  ASSERT_TRUE(claim);
  Simulation sim(p);
  const RunResult r = sim.run();
  ASSERT_EQ(r.status, RunStatus::converged);
  const Finished f = finished_converged(sim, r);
  finish_job(d, *claim, "me:1:x", f);

  Stmt st = d.prepare("SELECT j.state, r.coordination_number, r.phi_final, r.steps, r.box_x FROM jobs j "
                      "JOIN results r USING(job_id)");
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.text(0), "done");
  EXPECT_EQ(st.real(1), f.measurements->coordination_number);
  EXPECT_EQ(st.real(2), f.measurements->phi_final);
  EXPECT_EQ(st.int64(3), r.steps);
  EXPECT_EQ(st.real(4), 5.0);
  Stmt g = d.prepare("SELECT count(*), sum(type = 2) FROM final_grains");
  g.step();
  EXPECT_EQ(g.int64(0), static_cast<std::int64_t>(sim.state().size()));
  EXPECT_EQ(g.int64(1), static_cast<std::int64_t>(sim.state().n_bed()));
  Stmt pz = d.prepare("SELECT sum(value) FROM distributions WHERE kind = 'P_z'");
  pz.step();
  EXPECT_NEAR(pz.real(0), 1.0, 1e-12);
  // The stored final state restores to the same simulation.
  Stmt cp = d.prepare("SELECT blob, final FROM checkpoints");
  ASSERT_TRUE(cp.step());
  EXPECT_EQ(cp.int64(1), 1);
  const Simulation back = Simulation::restore(p, cp.blob(0));
  EXPECT_EQ(back.state().x, sim.state().x);
  // A done job is not claimed again.
  EXPECT_FALSE(claim_next(d, sid, "other:1:y", 60, this_build()));
  // Integrity.
  Stmt ic = d.prepare("PRAGMA integrity_check");
  ic.step();
  EXPECT_EQ(ic.text(0), "ok");
}

}  // namespace
}  // namespace granstudy::db
