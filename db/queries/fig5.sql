-- Figure 5: radial distribution function g(r) of bulk grains for several mu
-- (eps = 0.88, jobs of study fig2), linear bins of 0.01 d.
SELECT j.mu, (d.lo + d.hi) / 2 AS r, count(*) AS seeds, avg(d.value) AS g,
       avg(j.N) AS grains, min(j.Lx) AS box_x, min(j.Ly) AS box_y,  -- the caption's scale
       min(j.kn) AS kn, max(j.kn) AS kn_max, min(j.phi_i) AS phi_i, max(j.phi_i) AS phi_i_max
FROM jobs j JOIN distributions d USING (job_id)
WHERE d.kind = 'g_r' AND j.eps = 0.88
  AND j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',', ',' || name || ',') > 0)
  AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
  -- init_ke, Hertz or incline cases are not this figure's points)
  AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
  AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
GROUP BY j.mu, d.bin
ORDER BY j.mu, d.bin;
