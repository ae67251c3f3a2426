#!/usr/bin/env bash
# The science tables of a granstudy database as sorted text, for comparing a
# merged database with a one-process run: everything a job computed (its
# history too), none of
# the provenance (creation times, wall times, owners, leases, the runs table).
#   tests/science_tables.sh FILE.db
set -euo pipefail
db=$1
sqlite3 -batch -readonly "$db" <<'SQL'
.mode list
.separator |
SELECT 'study', name, title, spec_json FROM studies ORDER BY name;
SELECT 'study_job', s.name, sj.job_id FROM study_jobs sj JOIN studies s USING (study_id) ORDER BY s.name, sj.job_id;
SELECT 'job', job_id, params_json, state, coalesce(reason, '') FROM jobs ORDER BY job_id;
SELECT 'result', job_id, coordination_number, phi_final, n_bulk, surface_height, bulk_lo, bulk_hi, contacts,
       bulk_contacts, mean_overlap, max_overlap, sliding_fraction, steps, ke_per_grain, n_mobile, n_bed, box_x, box_y,
       dt, gamma_n FROM results ORDER BY job_id;
SELECT 'dist', job_id, kind, bin, lo, hi, value FROM distributions ORDER BY job_id, kind, bin;
SELECT 'grain', job_id, id, type, x, y, z, radius, vx, vy, vz FROM final_grains ORDER BY job_id, id;
SELECT 'history', job_id, step, time, ke_per_grain, rotational_share, contacts_per_grain, neighbor_builds
FROM job_history ORDER BY job_id, step;
-- The final state without the wall time in it (engine/checkpoint.hpp, format 3: 24 header bytes, then the
-- parameters' u64 length L and JSON, the step, the wall time, the state; an 8-byte checksum last).
WITH c AS (
  SELECT job_id, step, blob, hex(substr(blob, 25, 2)) AS h FROM checkpoints WHERE final = 1),
l AS (
  SELECT job_id, step, blob,
         ((instr('0123456789ABCDEF', substr(h, 1, 1)) - 1) * 16 + instr('0123456789ABCDEF', substr(h, 2, 1)) - 1) +
         256 * ((instr('0123456789ABCDEF', substr(h, 3, 1)) - 1) * 16 + instr('0123456789ABCDEF', substr(h, 4, 1)) - 1)
         AS L FROM c)
SELECT 'final_state', job_id, step, hex(substr(blob, 1, 40 + L)), hex(substr(blob, 49 + L, length(blob) - 56 - L))
FROM l ORDER BY job_id;
SQL
