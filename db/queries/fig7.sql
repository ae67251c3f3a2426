-- Figure 7: z against k_n (the approach to the hard-sphere limit), one set per
-- (mu, eps) of studies fig7_tall and fig7b_tall (or the one study of --study).
-- Mean and standard error over seeds.
SELECT j.mu, j.eps, j.kn, count(*) AS seeds,
       avg(r.coordination_number) AS z,
       sqrt(max(avg(r.coordination_number * r.coordination_number)
                - avg(r.coordination_number) * avg(r.coordination_number), 0.0)
            / nullif(count(*) - 1, 0)) AS z_stderr,
       avg(r.mean_overlap) AS mean_overlap,
       sum(r.wall_s) AS cpu_s,
       -- the caption's pile (figures/plot.hpp scale_caption)
       avg(r.n_mobile) AS grains, min(r.box_x) AS box_x, min(r.box_y) AS box_y,
       min(j.phi_i) AS phi_i, max(j.phi_i) AS phi_i_max
FROM jobs j JOIN results r USING (job_id)
WHERE j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',' || coalesce(:second_study, '') || ',', ',' || name || ',') > 0)
  AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
  -- init_ke, Hertz or incline cases are not this figure's points)
  AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
  AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
  -- one phi_i: the one most of the selection's jobs have (a study that also holds
  -- figure 9's phi_i points, rev2_fig7_fig9, does not average them into k_n = 2e5)
  AND j.phi_i = (SELECT k.phi_i FROM jobs k WHERE k.state = 'done'
                   AND k.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',' || coalesce(:second_study, '') || ',', ',' || name || ',') > 0)
                   AND coalesce(k.contact, 'hooke') = 'hooke' AND coalesce(k.init_ke, 0) = 0
                   AND coalesce(k.tilt, 0) = 0 AND coalesce(k.flow_tilt, 0) = 0
                 GROUP BY k.phi_i ORDER BY count(*) DESC, k.phi_i LIMIT 1)
GROUP BY j.mu, j.eps, j.kn
ORDER BY j.mu, j.eps DESC, j.kn;
