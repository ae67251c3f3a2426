-- Figure 1: the job whose initial and settled piles are drawn: mu = 0.5,
-- eps = 0.88, the lowest seed of the study (fig2), done.
SELECT j.job_id, j.params_json, r.box_y
FROM jobs j JOIN results r USING (job_id)
WHERE j.mu = 0.5 AND j.eps = 0.88
  AND j.job_id IN (SELECT job_id FROM study_jobs JOIN studies USING (study_id) WHERE instr(',' || :study || ',', ',' || name || ',') > 0)
  AND j.state = 'done'  -- stalled jobs are left out (engine/stall.hpp)
  -- the paper's preparation only: Hooke contacts, poured from rest onto the flat bed (a study's
  -- init_ke, Hertz or incline cases are not this figure's points)
  AND coalesce(j.contact, 'hooke') = 'hooke' AND coalesce(j.init_ke, 0) = 0
  AND coalesce(j.tilt, 0) = 0 AND coalesce(j.flow_tilt, 0) = 0
ORDER BY j.seed
LIMIT 1;
