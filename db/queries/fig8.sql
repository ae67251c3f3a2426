-- Figure 8: distribution of zeta = F_t / (mu F_n) over bulk contacts,
-- normalized by its maximum, and of F_t / F_n, for each mu > 0 (eps = 0.88,
-- study fig2). Mean and standard error over seeds, per bin.
WITH per_bin AS (
  SELECT j.mu, d.kind, d.bin, (d.lo + d.hi) / 2 AS x, count(*) AS seeds, avg(d.value) AS p,
         sqrt(max(avg(d.value * d.value) - avg(d.value) * avg(d.value), 0.0) / nullif(count(*) - 1, 0)) AS p_stderr,
         avg(j.N) AS grains, min(j.Lx) AS box_x, min(j.Ly) AS box_y,  -- the caption's scale
         min(j.kn) AS kn, max(j.kn) AS kn_max, min(j.phi_i) AS phi_i, max(j.phi_i) AS phi_i_max
  FROM jobs j JOIN distributions d USING (job_id)
  WHERE d.kind IN ('zeta', 'ft_over_fn') AND j.eps = 0.88 AND j.mu > 0
    AND j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',', ',' || name || ',') > 0)
    AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
    -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
    -- init_ke, Hertz or incline cases are not this figure's points)
    AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
    AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
  GROUP BY j.mu, d.kind, d.bin
)
SELECT mu, kind, x, seeds, p, p_stderr, p / nullif(max(p) OVER (PARTITION BY mu, kind), 0) AS p_over_max,
       p_stderr / nullif(max(p) OVER (PARTITION BY mu, kind), 0) AS p_over_max_stderr, grains, box_x, box_y,
       kn, kn_max, phi_i, phi_i_max
FROM per_bin
ORDER BY kind DESC, mu, bin;
