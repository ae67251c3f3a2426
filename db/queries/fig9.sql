-- Figure 9: phi_f and z against the initial packing fraction phi_i
-- (k_n = 2e5, eps = 0.88, mu = 0.5, study fig9). Mean and standard error over seeds.
SELECT j.phi_i, count(*) AS seeds,
       avg(r.phi_final) AS phi_f,
       sqrt(max(avg(r.phi_final * r.phi_final) - avg(r.phi_final) * avg(r.phi_final), 0.0)
            / nullif(count(*) - 1, 0)) AS phi_f_stderr,
       avg(r.coordination_number) AS z,
       sqrt(max(avg(r.coordination_number * r.coordination_number)
                - avg(r.coordination_number) * avg(r.coordination_number), 0.0)
            / nullif(count(*) - 1, 0)) AS z_stderr,
       avg(r.n_mobile) AS grains, min(r.box_x) AS box_x, min(r.box_y) AS box_y
FROM jobs j JOIN results r USING (job_id)
WHERE j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',', ',' || name || ',') > 0)
  AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
  -- init_ke, Hertz or incline cases are not this figure's points)
  AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
  AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
  -- figure 9's grains (its caption's): a study that also holds other mu, eps or
  -- k_n (rev2_fig7_fig9 holds figure 7's) does not average them into a phi_i point
  AND j.mu = 0.5 AND j.eps = 0.88 AND j.kn = 200000
GROUP BY j.phi_i
ORDER BY j.phi_i;
