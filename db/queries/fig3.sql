-- Figure 3: bulk packing fraction phi_f against mu, one curve per eps
-- (the same jobs as figure 2). Mean and standard error over seeds.
SELECT j.eps, j.mu, count(*) AS seeds,
       avg(r.phi_final) AS phi_f,
       sqrt(max(avg(r.phi_final * r.phi_final) - avg(r.phi_final) * avg(r.phi_final), 0.0)
            / nullif(count(*) - 1, 0)) AS phi_f_stderr,
       avg(r.surface_height) AS pile_height,
       avg(r.n_mobile) AS grains, min(r.box_x) AS box_x, min(r.box_y) AS box_y,
       min(j.kn) AS kn, max(j.kn) AS kn_max, min(j.phi_i) AS phi_i, max(j.phi_i) AS phi_i_max  -- the caption's
FROM jobs j JOIN results r USING (job_id)
WHERE j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',', ',' || name || ',') > 0)
  AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
  -- init_ke, Hertz or incline cases are not this figure's points)
  AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
  AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
GROUP BY j.eps, j.mu
ORDER BY j.eps DESC, j.mu;
