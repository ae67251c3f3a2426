#!/usr/bin/env python3
"""scripts/estimate_cpu_hours.py against costs worked out by hand.

    estimate_cpu_hours.py GRANSTUDY SOURCE_DIR WORK_DIR

A results file written here holds, at one point (mu = 0, N = 5000 in 10 d x 10 d):
seed 1 done at 50 CPU s (a job of the study: costed as it ran), seeds 3 and 4 done at
100 s, seed 5 stalled at 300 s, and seed 5 continued at stall_time 300, done at 500 s
(under 100 it is in neither the mean nor the rate: a done job under a longer rule might have stalled at 100). The study runs seeds
1 and 2 with mu set in every case (not a varying key). By hand: the stall rate is 1 of 4
ended jobs (seeds 1, 3, 4, 5); seed 2 costs the done mean, (50 + 100 + 100) / 3, plus
the forecast (1/4) / (3/4) x 300 = 100; seed 1 costs 50: 50 + 83.3 + 100 = 233.3 s.
The same study at stall_time 300 reads the file under that rule: seed 1 (done under 100)
is the same job, 50 s; the done mean is (50 + 100 + 100 + 500) / 4 = 187.5 s (the
continued seed 5 with its carried attempts: one run at 300), no stall at 300: 237.5 s.
Seed 4's record carried to the same job at stall_time 300 (k4: `granstudy run` copies a done
job's record when its study raises stall_time) is the same run: it counts once, under either rule.
"""
import json
import os
import sqlite3
import subprocess
import sys

gs, src, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
db = os.path.join(work, "costs.db")
if os.path.exists(db):
    os.remove(db)
con = sqlite3.connect(db)
con.executescript("""
CREATE TABLE jobs (job_id TEXT PRIMARY KEY, params_json TEXT NOT NULL, state TEXT NOT NULL);
CREATE TABLE results (job_id TEXT, wall_s REAL);
CREATE TABLE runs (run_id INTEGER PRIMARY KEY, job_id TEXT, cpu_s REAL);
""")
point = {"N": 5000, "Lx": 10.0, "Ly": 10.0, "mu": 0.0, "eps": 0.88}
rows = [("a1", dict(point, seed=1), "done", [50]),
        ("a3", dict(point, seed=3), "done", [60, 40]),
        ("a4", dict(point, seed=4), "done", [100]),
        ("a5", dict(point, seed=5), "stalled", [300]),
        ("c5", dict(point, seed=5, stall_time=300.0), "done", [300, 200]),
        ("k4", dict(point, seed=4, stall_time=300.0), "done", [100])]
for job_id, params, state, attempts in rows:
    con.execute("INSERT INTO jobs VALUES (?, ?, ?)", (job_id, json.dumps(params), state))
    con.execute("INSERT INTO results VALUES (?, ?)", (job_id, sum(attempts) * 2.0))
    for cpu in attempts:
        con.execute("INSERT INTO runs (job_id, cpu_s) VALUES (?, ?)", (job_id, cpu))
con.commit()
con.close()


def point_cost(stall_time, wants):
    study = os.path.join(work, f"study-{stall_time}.json")
    params = {"N": 5000, "Lx": 10, "Ly": 10, "eps": 0.88}
    if stall_time != 100:
        params["stall_time"] = stall_time
    json.dump({"name": "costed", "params": params, "cases": [{"mu": 0, "seed": 1}, {"mu": 0, "seed": 2}]},
              open(study, "w"))
    out = subprocess.run([os.path.join(src, "scripts/estimate_cpu_hours.py"), study, "--db", db, "--granstudy", gs],
                         capture_output=True, text=True)
    print(out.stdout, out.stderr)
    if out.returncode != 0:
        sys.exit("the script failed")
    line = next((l for l in out.stdout.splitlines() if l.strip().startswith("(every job)")), None)
    if line is None:
        sys.exit("no row for the study's one point")
    for want in wants:
        if want not in out.stdout:
            sys.exit(f"not in its output: {want}")
    return float(line.split("(")[2].split()[0]) * 2  # "(  117 s a job: ...": the mean over its 2 jobs


for stall_time, by_hand, wants in (
        (100, 233.3, ("1 done, 0 stalled: costed as they ran", "1 ended, as run",
                      "stall rate (frictionless, N = 5000 in 10 d x 10 d, hooke, k_n 2e+05, stall_time 100): "
                      "1 of 4 ended jobs, a stalled one 300 s")),
        (300, 237.5, ("1 done, 0 stalled: costed as they ran", "the rest measured, 4 jobs"))):
    cost = point_cost(stall_time, wants)
    if abs(cost - by_hand) > 2:
        sys.exit(f"at stall_time {stall_time} the point costs {cost:.1f} s, by hand {by_hand} s")
print("estimates as by hand: 233.3 s and 237.5 s, the stall forecast and the continued job's carried attempts right")
