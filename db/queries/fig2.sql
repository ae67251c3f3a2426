-- Figure 2: bulk coordination number z against friction mu, one curve per
-- restitution eps (k_n = 2e5, phi_i = 0.13). Mean and standard error over seeds.
SELECT j.eps, j.mu, count(*) AS seeds,
       avg(r.coordination_number) AS z,
       sqrt(max(avg(r.coordination_number * r.coordination_number)
                - avg(r.coordination_number) * avg(r.coordination_number), 0.0)
            / nullif(count(*) - 1, 0)) AS z_stderr,
       sum(r.n_bulk) AS bulk_grains,
       avg(r.surface_height) AS pile_height,
       sum(r.wall_s) AS cpu_s,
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
