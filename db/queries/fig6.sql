-- Figure 6: g against the gap h = r/d - 1 near contact, log bins (10 per
-- decade), for each (mu, k_n) with eps = 0.88 in studies fig2 and fig7 (or
-- the one study of --study).
-- Bins with no pair in any seed are left out (log axes).
SELECT j.mu, j.kn, sqrt(d.lo * d.hi) AS h, count(*) AS seeds, avg(d.value) AS g,
       sqrt(max(avg(d.value * d.value) - avg(d.value) * avg(d.value), 0.0) / nullif(count(*) - 1, 0)) AS g_stderr
FROM jobs j JOIN distributions d USING (job_id)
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
GROUP BY j.mu, j.kn, d.bin
HAVING avg(d.value) > 0
ORDER BY j.mu, j.kn, d.bin;
