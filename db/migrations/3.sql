-- Schema version 2 -> 3: a job's history and its live progress, the
-- study_results view, the jobs that left a study (study_jobs_left), and the
-- incline parameters (tilt, flow_tilt, flow_time). Nothing else changes; jobs of an older database have no history rows (those resumed
-- here get them from their resumed step on).
-- The flow-arrest parameters (docs/model.md "Flow arrest"): jobs of an older
-- database ran without an incline, their defaults.
ALTER TABLE jobs ADD COLUMN tilt REAL NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN flow_tilt REAL NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN flow_time REAL NOT NULL DEFAULT 0;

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
CREATE TABLE job_progress (
  job_id        TEXT PRIMARY KEY REFERENCES jobs(job_id),
  step          INTEGER NOT NULL,
  ke_per_grain  REAL NOT NULL,
  ke_stop       REAL NOT NULL,
  steps_per_s   REAL NOT NULL,
  eta_s         REAL,                    -- NULL: no estimate yet
  written_at    TEXT NOT NULL
);

-- Each done or stalled job of each study with every parameter and every
-- result, one row per (study, job): the join a user's own plot needs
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
  WHERE j.state IN ('done', 'stalled');

-- Jobs that left a study (its file no longer holds them), with when: the old
-- membership stays queryable; a job that comes back joins again.
CREATE TABLE study_jobs_left (
  study_id  INTEGER NOT NULL REFERENCES studies(study_id),
  job_id    TEXT NOT NULL REFERENCES jobs(job_id),
  left_at   TEXT NOT NULL,
  PRIMARY KEY (study_id, job_id)
) WITHOUT ROWID;
