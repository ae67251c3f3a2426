-- granstudy results database, schema version 4 (PRAGMA user_version = 4).
-- A new database is created from this file; an older one is migrated by
-- db/migrations/ (1 -> 2: the stall rule, 2.sql; 2 -> 3: job history and
-- progress, 3.sql; 3 -> 4: the arithmetic revision of each attempt, 4.sql).
-- One row per job (a complete parameter set, identified by the hash of its
-- canonical parameters); studies name sets of jobs; runs record every attempt;
-- results, distributions and final_grains hold what a finished job measured.

CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);

CREATE TABLE studies (
  study_id   INTEGER PRIMARY KEY,
  name       TEXT NOT NULL UNIQUE,
  title      TEXT,
  spec_json  TEXT NOT NULL,          -- the study file as last run
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL
);

CREATE TABLE jobs (
  job_id         TEXT PRIMARY KEY,   -- 16 hex digits: FNV-1a 64 of the canonical parameters
  params_json    TEXT NOT NULL,      -- every parameter, defaults filled in
  -- one column per parameter, for plain SQL
  N INTEGER, Lx REAL, Ly REAL, phi_i REAL, seed INTEGER, init_ke REAL, bed INTEGER, gravity REAL,
  start TEXT, contact TEXT, kn REAL, kt_ratio REAL, eps REAL, gamma_n REAL, gamma_t REAL, mu REAL,
  dt_factor REAL, ke_stop REAL, max_steps INTEGER, ke_check_every INTEGER, stall_time REAL, skin REAL,
  fast_path INTEGER, bulk_bottom REAL, bulk_top REAL, tilt REAL, flow_tilt REAL, flow_time REAL,
  -- done: reached ke_stop; stalled: its KE stopped falling (engine/stall.hpp),
  -- measured and kept, left out of the figures; did_not_arrest: a flow job
  -- still flowing at its arrest angle (docs/model.md "Flow arrest"), measured
  -- and kept; failed: see reason
  state          TEXT NOT NULL DEFAULT 'pending'
                 CHECK (state IN ('pending', 'running', 'done', 'stalled', 'did_not_arrest', 'failed')),
  reason         TEXT,               -- why a job failed or stalled
  claimed_by     TEXT,               -- owner while running: host:pid:nonce
  lease_expires  REAL,               -- unix seconds; a running job whose lease passed is free again
  created_at     TEXT NOT NULL
);
CREATE INDEX jobs_state ON jobs(state);

CREATE TABLE study_jobs (
  study_id INTEGER NOT NULL REFERENCES studies(study_id) ON DELETE CASCADE,
  job_id   TEXT NOT NULL REFERENCES jobs(job_id),
  PRIMARY KEY (study_id, job_id)
);
CREATE INDEX study_jobs_job ON study_jobs(job_id);

CREATE TABLE runs (
  run_id               INTEGER PRIMARY KEY,
  job_id               TEXT NOT NULL REFERENCES jobs(job_id),
  status               TEXT NOT NULL
                       CHECK (status IN ('running', 'converged', 'stalled', 'did_not_arrest', 'not_converged', 'failed',
                                         'interrupted')),
  reason               TEXT,
  started_at           TEXT NOT NULL,
  ended_at             TEXT,
  start_step           INTEGER NOT NULL DEFAULT 0,  -- > 0 when resumed from a checkpoint
  steps                INTEGER,                     -- steps of the job when this attempt ended
  wall_s               REAL,                        -- wall seconds of this attempt
  particle_steps_per_s REAL,
  host                 TEXT NOT NULL,
  granstudy_version    TEXT NOT NULL,
  git_rev              TEXT NOT NULL,
  compiler             TEXT NOT NULL,
  build_type           TEXT NOT NULL,
  arithmetic_revision  INTEGER,                     -- engine/arithmetic.hpp; NULL: an attempt before schema 4
  cpu_s                REAL                         -- CPU seconds of the thread that ran it; NULL: before schema 6
);
CREATE INDEX runs_job ON runs(job_id);

CREATE TABLE results (
  job_id               TEXT PRIMARY KEY REFERENCES jobs(job_id),
  coordination_number  REAL,   -- z of the bulk, bed contacts included
  phi_final            REAL,   -- packing fraction of the bulk slab
  n_bulk               INTEGER,
  surface_height       REAL,
  bulk_lo              REAL,
  bulk_hi              REAL,
  contacts             INTEGER,
  bulk_contacts        INTEGER,
  mean_overlap         REAL,
  max_overlap          REAL,
  sliding_fraction     REAL,
  steps                INTEGER,
  ke_per_grain         REAL,
  wall_s               REAL,   -- all attempts together
  n_mobile             INTEGER,
  n_bed                INTEGER,
  box_x                REAL,   -- periodic box (from the start file when there is one)
  box_y                REAL,
  dt                   REAL,
  gamma_n              REAL    -- the damping actually used (derived from eps unless given)
);

CREATE TABLE distributions (
  job_id TEXT NOT NULL REFERENCES jobs(job_id),
  kind   TEXT NOT NULL,   -- P_z, g_r, g_near_contact, zeta, ft_over_fn, z_profile, phi_profile, q6
  bin    INTEGER NOT NULL,
  lo     REAL NOT NULL,
  hi     REAL NOT NULL,
  value  REAL NOT NULL,
  PRIMARY KEY (job_id, kind, bin)
);

CREATE TABLE checkpoints (
  job_id   TEXT PRIMARY KEY REFERENCES jobs(job_id),
  step     INTEGER NOT NULL,
  final    INTEGER NOT NULL DEFAULT 0,   -- 1: the state at the end of the job
  blob     BLOB NOT NULL,                -- engine/checkpoint.hpp format
  saved_at TEXT NOT NULL
);

CREATE TABLE final_grains (
  job_id TEXT NOT NULL REFERENCES jobs(job_id),
  id     INTEGER NOT NULL,   -- 1-based, as in the LAMMPS dump
  type   INTEGER NOT NULL,   -- 1 mobile grain, 2 bed sphere
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  radius REAL NOT NULL,
  vx REAL NOT NULL, vy REAL NOT NULL, vz REAL NOT NULL,
  PRIMARY KEY (job_id, id)
);

-- A job's history: the engine's thermo at its KE checks, decimated so that
-- each octave of steps keeps at most 128 rows (engine/thermo.hpp), and the
-- last check. Written with each checkpoint and at the end.
CREATE TABLE job_history (
  job_id             TEXT NOT NULL REFERENCES jobs(job_id),
  step               INTEGER NOT NULL,
  time               REAL NOT NULL,     -- step dt, sqrt(d/g)
  ke_per_grain       REAL NOT NULL,     -- mgd
  rotational_share   REAL NOT NULL,     -- of the KE; 0 on the frictionless fast path
  contacts_per_grain REAL NOT NULL,     -- touching pairs (bed contacts included) per mobile grain
  neighbor_builds    INTEGER NOT NULL,  -- Verlet list builds so far
  PRIMARY KEY (job_id, step)
) WITHOUT ROWID;
-- A running job's progress as its owner last wrote it (with each checkpoint);
-- gone once the job ends or is paused.
CREATE TABLE job_progress (
  job_id        TEXT PRIMARY KEY REFERENCES jobs(job_id),
  step          INTEGER NOT NULL,
  ke_per_grain  REAL NOT NULL,
  ke_stop       REAL NOT NULL,
  steps_per_s   REAL NOT NULL,
  eta_s         REAL,                    -- NULL: no estimate yet
  written_at    TEXT NOT NULL
);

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

-- Jobs that left a study (its file no longer holds them), with when: the old
-- membership stays queryable; a job that comes back joins again.
CREATE TABLE study_jobs_left (
  study_id  INTEGER NOT NULL REFERENCES studies(study_id),
  job_id    TEXT NOT NULL REFERENCES jobs(job_id),
  left_at   TEXT NOT NULL,
  PRIMARY KEY (study_id, job_id)
) WITHOUT ROWID;
