-- Figure 6's legend: g near contact of each done job (eps = 0.88, studies
-- fig2 and fig7, or the one of --study), bin by bin, so that alpha is fitted
-- per seed and averaged over seeds, as granstudy report's claims do.
SELECT j.mu, j.kn, j.seed, sqrt(d.lo * d.hi) AS h, d.value AS g,
       r.n_mobile AS grains, r.box_x, r.box_y, j.phi_i  -- the caption's pile
FROM jobs j JOIN distributions d USING (job_id) JOIN results r USING (job_id)
WHERE d.kind = 'g_near_contact' AND j.eps = 0.88
  AND j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',' || coalesce(:second_study, '') || ',', ',' || name || ',') > 0)
  AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
  -- init_ke, Hertz or incline cases are not this figure's points)
  AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
  AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
  -- one phi_i: the one most of the selection's jobs have (a study that also holds
  -- figure 9's phi_i points, rev2_fig7_fig9, does not average them into k_n = 2e5)
  AND j.phi_i = (SELECT k.phi_i FROM jobs k WHERE k.state = 'done' AND k.eps = 0.88
                   AND k.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',' || coalesce(:second_study, '') || ',', ',' || name || ',') > 0)
                   AND coalesce(k.contact, 'hooke') = 'hooke' AND coalesce(k.init_ke, 0) = 0
                   AND coalesce(k.tilt, 0) = 0 AND coalesce(k.flow_tilt, 0) = 0
                 GROUP BY k.phi_i ORDER BY count(*) DESC, k.phi_i LIMIT 1)
ORDER BY j.mu, j.kn, j.seed, d.bin;
