-- Figure 6's legend: g near contact of each done job (eps = 0.88, studies
-- fig2 and fig7, or the one of --study), bin by bin, so that alpha is fitted
-- per seed and averaged over seeds, as granstudy report's claims do.
SELECT j.mu, j.kn, j.seed, sqrt(d.lo * d.hi) AS h, d.value AS g
FROM jobs j JOIN distributions d USING (job_id)
WHERE d.kind = 'g_near_contact' AND j.eps = 0.88
  AND j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',' || coalesce(:second_study, '') || ',', ',' || name || ',') > 0)
  AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
  -- init_ke, Hertz or incline cases are not this figure's points)
  AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
  AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
ORDER BY j.mu, j.kn, j.seed, d.bin;
