-- Speed against error: for each setting of study accuracy (dt_factor, skin,
-- ke_check_every), its wall time and steps a job and the difference of z and
-- phi_f from the finest setting (the smallest dt_factor at the default skin
-- and check cadence), paired by seed (the same seed: the same start and bed),
-- with the paired differences' standard error (docs/reproduction.md "Speed
-- against error"; a setting's seeds without a finest one of theirs are not read).
WITH sel AS (
  SELECT j.dt_factor, j.skin, j.ke_check_every, j.seed, r.wall_s, r.steps, r.n_mobile, r.box_x, r.box_y,
         r.coordination_number AS z, r.phi_final AS phi
  FROM jobs j JOIN results r USING (job_id)
  WHERE j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',', ',' || name || ',') > 0)
    AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
),
finest_dt AS (
  SELECT min(dt_factor) AS dt_factor FROM sel WHERE skin = 0.1 AND ke_check_every = 1000
),
finest AS (
  SELECT s.seed, s.z, s.phi FROM sel s, finest_dt f
  WHERE s.dt_factor = f.dt_factor AND s.skin = 0.1 AND s.ke_check_every = 1000
),
paired AS (
  SELECT s.*, s.z - f.z AS dz, s.phi - f.phi AS dphi FROM sel s JOIN finest f USING (seed)
)
SELECT dt_factor, skin, ke_check_every, count(*) AS seeds,
       max(n_mobile) AS grains, max(box_x) AS box_x, max(box_y) AS box_y,
       avg(wall_s) AS wall_s, avg(steps) AS steps, avg(z) AS z, avg(phi) AS phi_f,
       avg(dz) AS dz,
       sqrt(max(avg(dz * dz) - avg(dz) * avg(dz), 0.0) / nullif(count(*) - 1, 0)) AS dz_stderr,
       avg(dphi) AS dphi_f,
       sqrt(max(avg(dphi * dphi) - avg(dphi) * avg(dphi), 0.0) / nullif(count(*) - 1, 0)) AS dphi_f_stderr
FROM paired
GROUP BY dt_factor, skin, ke_check_every
ORDER BY skin, ke_check_every, dt_factor;
