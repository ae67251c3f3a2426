-- Figure 1: the settled grains of one type (1 mobile, 2 bed) of job ?1 whose
-- centres lie in the slab ?3 <= y <= ?4 (a side view 2 d thick).
SELECT id, x, y, z, radius FROM final_grains WHERE job_id = ?1 AND type = ?2 AND y BETWEEN ?3 AND ?4;
