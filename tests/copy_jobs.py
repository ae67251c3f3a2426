#!/usr/bin/env python3
"""Copy done jobs of a database as jobs of another scale (tests only).

  copy_jobs.py DB --jobs SQL --prefix P --scale N LX LY --dz DZ [--study NAME]

Each job that SQL selects (a query giving job_id) is copied under a new
identity (its id with the first character replaced by P: no hex identity
starts with a letter past f), its jobs, results, distributions and study_jobs
rows with it: N, Lx, Ly set to the scale (and params_json, and the results'
n_mobile, box_x, box_y), z raised by DZ. With --study the copies belong to a
new study NAME (the first copied job's study's spec under that name) instead
of the original's. Used by figure_smoke.sh (--beside) and report_doctored.sh
(both scales side by side).
"""
import argparse
import json
import sqlite3

ap = argparse.ArgumentParser()
ap.add_argument("db")
ap.add_argument("--jobs", required=True)
ap.add_argument("--prefix", required=True)
ap.add_argument("--scale", nargs=3, type=float, required=True, metavar=("N", "LX", "LY"))
ap.add_argument("--dz", type=float, default=0.0)
ap.add_argument("--study")
a = ap.parse_args()
assert len(a.prefix) == 1 and a.prefix > "f", "the prefix must be one letter past f"
n, lx, ly = int(a.scale[0]), a.scale[1], a.scale[2]

db = sqlite3.connect(a.db)
db.execute("PRAGMA foreign_keys = OFF")
jobs = [r[0] for r in db.execute(a.jobs).fetchall()]
assert jobs, "no job selected"
study_id = None
if a.study:
    db.execute("INSERT INTO studies (name, title, spec_json, created_at, updated_at) "
               "SELECT ?1, s.title, json_set(s.spec_json, '$.name', ?1), s.created_at, s.updated_at "
               "FROM studies s JOIN study_jobs sj USING (study_id) WHERE sj.job_id = ?2 LIMIT 1", (a.study, jobs[0]))
    study_id = db.execute("SELECT study_id FROM studies WHERE name = ?", (a.study,)).fetchone()[0]
for job in jobs:
    new = a.prefix + job[1:]
    for table in ("jobs", "results", "distributions", "study_jobs"):
        cols = [r[1] for r in db.execute(f"PRAGMA table_info({table})")]
        for row in db.execute(f"SELECT * FROM {table} WHERE job_id = ?", (job,)).fetchall():
            r = dict(zip(cols, row))
            r["job_id"] = new
            if table == "jobs":
                r["N"], r["Lx"], r["Ly"] = n, lx, ly
                p = json.loads(r["params_json"])
                p.update({"N": n, "Lx": lx, "Ly": ly})
                r["params_json"] = json.dumps(p)
            if table == "results":
                r["coordination_number"] += a.dz
                r["n_mobile"], r["box_x"], r["box_y"] = n, lx, ly
            if table == "study_jobs" and study_id is not None:
                r["study_id"] = study_id
            db.execute(f"INSERT INTO {table} ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})",
                       [r[c] for c in cols])
db.commit()
print(f"copied {len(jobs)} jobs as N = {n} in {lx:g} d x {ly:g} d")
