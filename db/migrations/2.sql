-- Schema version 1 -> 2: the stall rule (engine/stall.hpp). Jobs may end as
-- 'stalled', runs as 'stalled', and jobs get the stall_time column. SQLite
-- cannot change a CHECK constraint in place, so jobs and runs are rebuilt
-- (https://www.sqlite.org/lang_altertable.html, "other kinds of changes"),
-- with foreign keys off meanwhile (Database::migrate). Jobs of a version-1
-- database take stall_time's default: it is how they run when resumed, and
-- their identities (runner/identity.cpp) leave the default out.

CREATE TABLE jobs_v2 (
  job_id         TEXT PRIMARY KEY,
  params_json    TEXT NOT NULL,
  N INTEGER, Lx REAL, Ly REAL, phi_i REAL, seed INTEGER, init_ke REAL, bed INTEGER, gravity REAL,
  start TEXT, contact TEXT, kn REAL, kt_ratio REAL, eps REAL, gamma_n REAL, gamma_t REAL, mu REAL,
  dt_factor REAL, ke_stop REAL, max_steps INTEGER, ke_check_every INTEGER, stall_time REAL, skin REAL,
  fast_path INTEGER, bulk_bottom REAL, bulk_top REAL,
  state          TEXT NOT NULL DEFAULT 'pending'
                 CHECK (state IN ('pending', 'running', 'done', 'stalled', 'failed')),
  reason         TEXT,
  claimed_by     TEXT,
  lease_expires  REAL,
  created_at     TEXT NOT NULL
);
INSERT INTO jobs_v2 (job_id, params_json, N, Lx, Ly, phi_i, seed, init_ke, bed, gravity, start, contact, kn,
                     kt_ratio, eps, gamma_n, gamma_t, mu, dt_factor, ke_stop, max_steps, ke_check_every,
                     stall_time, skin, fast_path, bulk_bottom, bulk_top, state, reason, claimed_by,
                     lease_expires, created_at)
  SELECT job_id, params_json, N, Lx, Ly, phi_i, seed, init_ke, bed, gravity, start, contact, kn,
         kt_ratio, eps, gamma_n, gamma_t, mu, dt_factor, ke_stop, max_steps, ke_check_every,
         100.0, skin, fast_path, bulk_bottom, bulk_top, state, reason, claimed_by,
         lease_expires, created_at
  FROM jobs;
DROP TABLE jobs;
ALTER TABLE jobs_v2 RENAME TO jobs;
CREATE INDEX jobs_state ON jobs(state);

CREATE TABLE runs_v2 (
  run_id               INTEGER PRIMARY KEY,
  job_id               TEXT NOT NULL REFERENCES jobs(job_id),
  status               TEXT NOT NULL
                       CHECK (status IN ('running', 'converged', 'stalled', 'not_converged', 'failed', 'interrupted')),
  reason               TEXT,
  started_at           TEXT NOT NULL,
  ended_at             TEXT,
  start_step           INTEGER NOT NULL DEFAULT 0,
  steps                INTEGER,
  wall_s               REAL,
  particle_steps_per_s REAL,
  host                 TEXT NOT NULL,
  granstudy_version    TEXT NOT NULL,
  git_rev              TEXT NOT NULL,
  compiler             TEXT NOT NULL,
  build_type           TEXT NOT NULL
);
INSERT INTO runs_v2 SELECT run_id, job_id, status, reason, started_at, ended_at, start_step, steps, wall_s,
                           particle_steps_per_s, host, granstudy_version, git_rev, compiler, build_type FROM runs;
DROP TABLE runs;
ALTER TABLE runs_v2 RENAME TO runs;
CREATE INDEX runs_job ON runs(job_id);
