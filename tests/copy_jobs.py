#!/usr/bin/env python3
"""Copy done jobs of a database as other jobs: another scale, other seeds (tests only).

  copy_jobs.py DB --jobs SQL (--prefix P | --suffix S) [--scale N LX LY] [--seed-offset K]
               [--dz DZ] [--mu MU] [--study NAME]

Each job that SQL selects (a query giving job_id) is copied under a new
identity (its id with the first character replaced by P, or its last ones by
S: no hex identity holds a letter past f), its jobs, results, distributions
and study_jobs rows with it: with --scale N, Lx, Ly set (and params_json, and
the results' n_mobile, box_x, box_y); with --seed-offset its seed raised by K;
with --mu its friction set to MU (the same packing read as another point);
z raised by DZ. With --study the copies belong to a new study NAME (the first
copied job's study's spec under that name) instead of the original's. Used by
figure_smoke.sh (--beside) and report_doctored.sh (more seeds; both scales).
"""
import argparse
import json
import sqlite3

ap = argparse.ArgumentParser()
ap.add_argument("db")
ap.add_argument("--jobs", required=True)
ap.add_argument("--prefix")
ap.add_argument("--suffix")
ap.add_argument("--scale", nargs=3, type=float, metavar=("N", "LX", "LY"))
ap.add_argument("--seed-offset", type=int, default=0)
ap.add_argument("--dz", type=float, default=0.0)
ap.add_argument("--mu", type=float)
ap.add_argument("--study")
a = ap.parse_args()
mark = a.prefix or a.suffix
assert mark and not (a.prefix and a.suffix) and all(c > "f" for c in mark), "--prefix or --suffix, letters past f"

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
    new = a.prefix + job[1:] if a.prefix else job[:-len(a.suffix)] + a.suffix
    for table in ("jobs", "results", "distributions", "study_jobs"):
        cols = [r[1] for r in db.execute(f"PRAGMA table_info({table})")]
        for row in db.execute(f"SELECT * FROM {table} WHERE job_id = ?", (job,)).fetchall():
            r = dict(zip(cols, row))
            r["job_id"] = new
            if table == "jobs":
                p = json.loads(r["params_json"])
                if a.scale:
                    r["N"], r["Lx"], r["Ly"] = int(a.scale[0]), a.scale[1], a.scale[2]
                    p.update({"N": r["N"], "Lx": r["Lx"], "Ly": r["Ly"]})
                if a.mu is not None:
                    r["mu"] = a.mu
                    p["mu"] = a.mu
                r["seed"] += a.seed_offset
                p["seed"] = r["seed"]
                r["params_json"] = json.dumps(p)
            if table == "results":
                r["coordination_number"] += a.dz
                if a.scale:
                    r["n_mobile"], r["box_x"], r["box_y"] = int(a.scale[0]), a.scale[1], a.scale[2]
            if table == "study_jobs" and study_id is not None:
                r["study_id"] = study_id
            db.execute(f"INSERT INTO {table} ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})",
                       [r[c] for c in cols])
db.commit()
print(f"copied {len(jobs)} jobs")
