-- Schema version 4 -> 5: a flow job still flowing at its arrest angle ends
-- 'did_not_arrest' (docs/model.md "Flow arrest"), a state of its own with its
-- results kept; runs may end so too, and study_results shows such jobs. SQLite
-- cannot change a CHECK constraint in place, so jobs and runs are rebuilt as
-- in migration 2, with foreign keys off meanwhile (Database::migrate); columns
-- are named, since a file migrated from version 2 holds the incline columns
-- last. The view goes first: a table it reads cannot be renamed under it.
DROP VIEW study_results;

CREATE TABLE jobs_v5 (
  job_id         TEXT PRIMARY KEY,
  params_json    TEXT NOT NULL,
  N INTEGER, Lx REAL, Ly REAL, phi_i REAL, seed INTEGER, init_ke REAL, bed INTEGER, gravity REAL,
  start TEXT, contact TEXT, kn REAL, kt_ratio REAL, eps REAL, gamma_n REAL, gamma_t REAL, mu REAL,
  dt_factor REAL, ke_stop REAL, max_steps INTEGER, ke_check_every INTEGER, stall_time REAL, skin REAL,
  fast_path INTEGER, bulk_bottom REAL, bulk_top REAL, tilt REAL, flow_tilt REAL, flow_time REAL,
  state          TEXT NOT NULL DEFAULT 'pending'
                 CHECK (state IN ('pending', 'running', 'done', 'stalled', 'did_not_arrest', 'failed')),
  reason         TEXT,
  claimed_by     TEXT,
  lease_expires  REAL,
  created_at     TEXT NOT NULL
);
INSERT INTO jobs_v5 (job_id, params_json, N, Lx, Ly, phi_i, seed, init_ke, bed, gravity, start, contact, kn,
                     kt_ratio, eps, gamma_n, gamma_t, mu, dt_factor, ke_stop, max_steps, ke_check_every,
                     stall_time, skin, fast_path, bulk_bottom, bulk_top, tilt, flow_tilt, flow_time, state, reason,
                     claimed_by, lease_expires, created_at)
  SELECT job_id, params_json, N, Lx, Ly, phi_i, seed, init_ke, bed, gravity, start, contact, kn,
         kt_ratio, eps, gamma_n, gamma_t, mu, dt_factor, ke_stop, max_steps, ke_check_every,
         stall_time, skin, fast_path, bulk_bottom, bulk_top, tilt, flow_tilt, flow_time, state, reason,
         claimed_by, lease_expires, created_at
  FROM jobs;
DROP TABLE jobs;
ALTER TABLE jobs_v5 RENAME TO jobs;
CREATE INDEX jobs_state ON jobs(state);

CREATE TABLE runs_v5 (
  run_id               INTEGER PRIMARY KEY,
  job_id               TEXT NOT NULL REFERENCES jobs(job_id),
  status               TEXT NOT NULL
                       CHECK (status IN ('running', 'converged', 'stalled', 'did_not_arrest', 'not_converged', 'failed',
                                         'interrupted')),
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
  build_type           TEXT NOT NULL,
  arithmetic_revision  INTEGER
);
INSERT INTO runs_v5 (run_id, job_id, status, reason, started_at, ended_at, start_step, steps, wall_s,
                     particle_steps_per_s, host, granstudy_version, git_rev, compiler, build_type, arithmetic_revision)
  SELECT run_id, job_id, status, reason, started_at, ended_at, start_step, steps, wall_s,
         particle_steps_per_s, host, granstudy_version, git_rev, compiler, build_type, arithmetic_revision
  FROM runs;
DROP TABLE runs;
ALTER TABLE runs_v5 RENAME TO runs;
CREATE INDEX runs_job ON runs(job_id);

-- Each done, stalled or did-not-arrest job of each study with every parameter
-- and every result, one row per (study, job): the join a user's own plot needs
-- (`granstudy plot --study`). Figures use done jobs only (state = 'done').
CREATE VIEW study_results AS
  SELECT s.name AS study, j.job_id, j.N, j.Lx, j.Ly, j.phi_i, j.seed, j.init_ke, j.bed, j.gravity, j.start,
         j.contact, j.kn, j.kt_ratio, j.eps, j.gamma_n AS gamma_n_given, j.gamma_t, j.mu, j.dt_factor, j.ke_stop,
         j.max_steps, j.ke_check_every, j.stall_time, j.skin, j.fast_path, j.bulk_bottom, j.bulk_top, j.tilt,
         j.flow_tilt, j.flow_time, j.state,
         r.coordination_number, r.phi_final, r.n_bulk, r.surface_height, r.bulk_lo, r.bulk_hi, r.contacts,
         r.bulk_contacts, r.mean_overlap, r.max_overlap, r.sliding_fraction, r.steps, r.ke_per_grain, r.wall_s,
         r.n_mobile, r.n_bed, r.box_x, r.box_y, r.dt, r.gamma_n
  FROM studies s JOIN study_jobs sj USING (study_id) JOIN jobs j USING (job_id) JOIN results r USING (job_id)
  WHERE j.state IN ('done', 'stalled', 'did_not_arrest');
