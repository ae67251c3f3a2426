-- Speed against error: for each setting of study accuracy (dt_factor, skin,
-- ke_check_every), wall time per job and the deviation of z and phi_f from the
-- finest setting (smallest dt_factor at the default skin and check cadence),
-- with the spread over seeds.
WITH per_setting AS (
  SELECT j.dt_factor, j.skin, j.ke_check_every, count(*) AS seeds,
         avg(r.wall_s) AS wall_s, avg(r.steps) AS steps,
         avg(r.coordination_number) AS z,
         sqrt(max(avg(r.coordination_number * r.coordination_number)
                  - avg(r.coordination_number) * avg(r.coordination_number), 0.0)
              / nullif(count(*) - 1, 0)) AS z_stderr,
         avg(r.phi_final) AS phi_f,
         sqrt(max(avg(r.phi_final * r.phi_final) - avg(r.phi_final) * avg(r.phi_final), 0.0)
              / nullif(count(*) - 1, 0)) AS phi_f_stderr
  FROM jobs j JOIN results r USING (job_id)
  WHERE j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',', ',' || name || ',') > 0)
    AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  GROUP BY j.dt_factor, j.skin, j.ke_check_every
),
finest AS (
  SELECT z, phi_f FROM per_setting WHERE skin = 0.1 AND ke_check_every = 1000 ORDER BY dt_factor LIMIT 1
)
SELECT p.dt_factor, p.skin, p.ke_check_every, p.seeds, p.wall_s, p.steps,
       p.z, p.z_stderr, p.z - f.z AS dz, p.phi_f, p.phi_f_stderr, p.phi_f - f.phi_f AS dphi_f
FROM per_setting p, finest f
ORDER BY p.skin, p.ke_check_every, p.dt_factor;
