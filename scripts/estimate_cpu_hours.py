#!/usr/bin/env python3
"""A study's CPU hours from measured job costs (issue 52, item 5).

    scripts/estimate_cpu_hours.py STUDY.json --db A.db [--db B.db ...] [--check]
        [--granstudy build/granstudy] [--ratio-frictional R] [--ratio-frictionless R]

Each job of the study (expanded by `granstudy run --dry-run`, so exactly the jobs a run
would make) is costed by the first rule that applies:
  measured   the mean cost of the done jobs of the results files with the job's
             parameters, its seed aside;
  scaled     no such job at its scale (N, Lx, Ly): the mean at N = 5000 in 10 d x 10 d
             times the measured ratio of the two scales for its friction class (mu = 0,
             mu > 0) -- the mean over every point done at both scales of (its mean there)
             / (its mean at 10 d); --ratio-CLASS states a ratio for a class with no such
             point (and says where it came from in the study's description);
  stiffer    no job at this k_n: the stiffest measured k_n of the same set, times
             sqrt(k_n / k_n measured) (steps grow as sqrt(k_n): docs/cluster.md), then
             scaled as above where the scale differs.
Costs are read under the job's stall rule S (its stall_time): a job done under a shorter
one is the same job under S (the rule only ends a run), a job continued at S from one that
stalled under a shorter one costs all its attempts, carried ones included (what one run at
S costs), and a stall counts only at S itself; done jobs under a longer rule than S are
not S's (they might have stalled at S). A job of the study that has ended (done or
stalled at S, or done under a shorter rule, its other parameters the same) is costed as
it ran. One not ended yet costs its point's done mean plus the stalls forecast for it: a
pile stalls (docs/model.md "Stopping") with the rate r measured over the ended jobs of its
friction class, scale, contact law and k_n under S, and each stall costs the mean stalled
job there and brings in the next seed (rule b), so a seed costs done + r / (1 - r) x
stalled. (Under a longer S the piles that stalled under the shorter rule and have no
continuation yet are in no pool: the means lean to the piles that settle sooner.)
It prints a row per point (the study's varying keys, seed aside) and the total. A job's
cost is the CPU seconds its attempts recorded (runs.cpu_s, schema 6: one engine is one
thread), or, for a job from before them, its wall time, which is its CPU time only where
no more jobs ran than there were cores and little else ran beside them. --check exits 1 when the study
file's estimated_cpu_hours differs from this estimate by more than 15 %: the committed
results have moved on and the file's estimate is stale (ctest scripts.estimates_current).
"""
import argparse
import json
import math
import re
import sqlite3
import subprocess
import sys

# Keys that say nothing about a job's cost at one scale: the seed (a point's seeds are
# its samples) and the scale itself; max_steps and stall_time only cap a job that stops
# draining its KE (docs/model.md "Stopping").
NOT_COST_KEYS = {"seed", "N", "Lx", "Ly", "max_steps", "stall_time"}
SCALE_10D = (5000, 10.0, 10.0)


def same(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return a == b or abs(a - b) <= 1e-3 * max(abs(a), abs(b))
    return a == b


def point_key(params, drop=()):
    return tuple(sorted((k, v) for k, v in params.items() if k not in NOT_COST_KEYS and k not in drop))


def matches(p, q, drop=()):
    # null (gamma_n, gamma_t: derived from the other keys, as the job stores a Hertz
    # job's) is taken to match whatever the other side derives.
    return all(same(p[k], q.get(k)) for k in p
               if k not in NOT_COST_KEYS and k not in drop and p[k] is not None and q.get(k) is not None)


def scale_of(p):
    return (int(p["N"]), float(p["Lx"]), float(p["Ly"]))


def study_jobs(granstudy, path):
    try:
        spec = json.load(open(path))
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"estimate_cpu_hours: study file {path}: {e}")
    defaults = json.loads(subprocess.run([granstudy, "params", "--json"], check=True, capture_output=True,
                                         text=True).stdout)
    base = dict(defaults)
    base.update(spec.get("params", {}))
    # The dry run names only the keys that vary between jobs; a key that every case or the grid
    # sets to one value is the study's too (paper_stalled_continued's mu = 0).
    cases = spec.get("cases") or []
    for k in set.intersection(*(set(c) for c in cases)) if cases else ():
        if all(c[k] == cases[0][k] for c in cases):
            base[k] = cases[0][k]
    for k, vs in spec.get("grid", {}).items():
        if isinstance(vs, list) and len(vs) == 1:
            base[k] = vs[0]
    out = subprocess.run([granstudy, "run", path, "--dry-run", "--db", ":memory:"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"estimate_cpu_hours: `granstudy run {path} --dry-run` failed: {out.stderr.strip()}")
    jobs = []
    for line in out.stdout.splitlines():
        if not re.match(r"\s+[0-9a-f]{16}\s.* would ", line):
            continue
        p = dict(base)
        varying = {}
        for tok in line.split(" would ", 1)[1].split()[1:]:
            k, _, v = tok.partition("=")
            if k not in defaults:
                continue
            try:
                varying[k] = json.loads(v)
            except json.JSONDecodeError:
                varying[k] = v
        p.update(varying)
        jobs.append((p, varying))
    if not jobs:
        sys.exit(f"estimate_cpu_hours: `granstudy run {path} --dry-run` listed no jobs")
    return spec, jobs, defaults


def measured_jobs(dbs, defaults, state="done"):
    done = []
    for db in dbs:
        try:
            con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
            # A job's cost: its attempts' CPU seconds where every attempt recorded them (schema 6),
            # else its wall seconds, all attempts (results.wall_s).
            has_cpu = any(c[1] == "cpu_s" for c in con.execute("PRAGMA table_info(runs)"))
            cpu = ("(SELECT CASE WHEN count(*) > 0 AND count(u.cpu_s) = count(*) THEN sum(u.cpu_s) END "
                   "FROM runs u WHERE u.job_id = j.job_id)" if has_cpu else "NULL")
            rows = con.execute(
                f"SELECT j.params_json, coalesce({cpu}, r.wall_s) FROM jobs j JOIN results r USING (job_id) "
                "WHERE j.state = ? AND r.wall_s > 0", (state,)).fetchall()
            con.close()
        except sqlite3.Error as e:
            sys.exit(f"estimate_cpu_hours: results file {db}: {e} (a granstudy database?)")
        for params_json, wall_s in rows:
            # A job written before a key existed ran at that key's default.
            done.append((dict(defaults, **json.loads(params_json)), wall_s))
    # A job held by two files (a snapshot and the study it was merged from) counts once, and so
    # does a run held by two jobs: a done job carried to the same job under a longer stall rule
    # (`granstudy run` copies its record, attempts included: db/study_life.cpp) has its
    # parameters but for stall_time and max_steps, and its cost to the bit. The one kept is the
    # one under the shortest rule (0: none), which every longer rule reads as done too.
    def rule_order(p):
        return stall_of(p) if stall_of(p) > 0 else math.inf

    runs = {}
    for p, w in done:
        key = (json.dumps({k: v for k, v in p.items() if k not in ("stall_time", "max_steps")}, sort_keys=True), w)
        if key not in runs or rule_order(p) < rule_order(runs[key][0]):
            runs[key] = (p, w)
    return list(runs.values())


def mean_cost(done, p, scale, drop=()):
    ws = [w for q, w in done if scale_of(q) == scale and matches(p, q, drop)]
    return (sum(ws) / len(ws), len(ws)) if ws else (None, 0)


def friction_class(p):
    return "frictionless" if p["mu"] == 0 else "frictional"


def identical(p, q):
    """The same job: every parameter equal (null: derived, as matches)."""
    return all(same(p.get(k), q.get(k)) for k in set(p) | set(q)
               if p.get(k) is not None and q.get(k) is not None)


def stall_of(p):
    return float(p.get("stall_time") or 0.0)


def under_rule(done, stalled, rule):
    """The done and stalled jobs as the stall rule `rule` reads them (0: never ends a run)."""
    return ([(q, w) for q, w in done if rule == 0 or 0 < stall_of(q) <= rule],
            [(q, w) for q, w in stalled if stall_of(q) == rule])


def stall_group(p):
    # eps pooled (too few stalls to split); k_n kept: a stiffer pile drains its KE otherwise.
    return (friction_class(p), scale_of(p), p.get("contact"), float(p["kn"]))


def stall_rates(done, stalled):
    """Per stall_group: (stalled, ended, mean CPU s of a stalled job)."""
    out = {}
    for jobs, is_stall in ((done, False), (stalled, True)):
        for q, w in jobs:
            g = out.setdefault(stall_group(q), [0, 0, 0.0])
            g[1] += 1
            if is_stall:
                g[0] += 1
                g[2] += w
    return {g: (s, n, c / s if s else 0.0) for g, (s, n, c) in out.items()}


def scale_ratios(done, stated):
    """(20 d mean) / (10 d mean) per friction class over the points done at both scales."""
    ratios = {"frictionless": [], "frictional": []}
    points = {}
    for q, _ in done:
        if scale_of(q) != SCALE_10D:
            points.setdefault((scale_of(q), point_key(q)), q)
    for (scale, _), q in points.items():
        there, _ = mean_cost(done, q, scale)
        here, _ = mean_cost(done, q, SCALE_10D)
        if there and here:
            ratios[friction_class(q)].append((scale, there / here))
    out = {}
    for cls, rs in ratios.items():
        if rs:
            out[cls] = (sum(r for _, r in rs) / len(rs), f"measured ({len(rs)} point{'s' * (len(rs) != 1)})")
        elif stated.get(cls):
            out[cls] = (stated[cls], "stated (--ratio-" + cls + ")")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study")
    ap.add_argument("--db", action="append", required=True)
    ap.add_argument("--granstudy", default="build/granstudy")
    ap.add_argument("--ratio-frictional", type=float)
    ap.add_argument("--ratio-frictionless", type=float)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    spec, jobs, defaults = study_jobs(a.granstudy, a.study)
    stalled_all = measured_jobs(a.db, defaults, "stalled")
    done_all = measured_jobs(a.db, defaults)
    rules = {}  # per stall rule of the study's jobs: (done, stalled, rates, ratios)
    stated_ratios = {"frictional": a.ratio_frictional, "frictionless": a.ratio_frictionless}
    for rule in sorted({stall_of(p) for p, _ in jobs}):
        done, stalled = under_rule(done_all, stalled_all, rule)
        rules[rule] = (done, stalled, stall_rates(done, stalled), scale_ratios(done, stated_ratios))
        for cls, (r, how) in sorted(rules[rule][3].items()):
            print(f"scale ratio ({cls}, N = 20000 in 20 d x 20 d over N = 5000 in 10 d x 10 d, stall_time {rule:g}): "
                  f"{r:.2f}, {how}")
    rows, total, missing, forecast = {}, 0.0, [], 0.0
    ran = {"done": 0, "stalled": 0}
    for p, varying in jobs:
        scale = scale_of(p)
        done, stalled, rates, ratios = rules[stall_of(p)]
        label = " ".join(f"{k}={v}" for k, v in sorted(varying.items()) if k != "seed") or "(every job)"
        # A job that has ended costs what it ran (a continuation's carried attempts included; a job done
        # under a shorter stall rule is this one).
        as_run = [(w, st) for st, pool in (("done", done), ("stalled", stalled))
                  for q, w in pool if identical(dict(p, stall_time=None), dict(q, stall_time=None))]
        if as_run:
            w, st = as_run[0]
            ran[st] += 1
            row = rows.setdefault(label, [0, 0.0, "", 0])
            row[0] += 1
            row[1] += w
            row[3] += 1
            total += w
            continue
        ratio = 1.0 if scale == SCALE_10D else ratios.get(friction_class(p), (None, ""))[0]
        s, n = mean_cost(done, p, scale)
        how = f"measured, {n} jobs"
        if s is None:
            s, n = mean_cost(done, p, SCALE_10D)
            how = f"10 d x {ratio:.2f}, {n} jobs" if ratio else ""
            s = s * ratio if s is not None and ratio else None
        if s is None:
            kns = sorted({q["kn"] for q, _ in done if scale_of(q) == SCALE_10D and q["kn"] < p["kn"]
                          and matches(p, q, drop=("kn", "ke_stop"))})
            for kn in reversed(kns):
                base = dict(p, kn=kn)
                m, n = mean_cost(done, base, SCALE_10D, drop=("ke_stop",))
                if m is not None and (ratio or scale == SCALE_10D):
                    s = m * math.sqrt(p["kn"] / kn) * (ratio or 1.0)
                    how = f"k_n {kn:.3g} x sqrt({p['kn'] / kn:.3g})" + (f" x {ratio:.2f}" if ratio != 1.0 else "") + \
                          f", {n} jobs"
                    break
        if s is None:
            missing.append(label)
            continue
        # The stalls forecast for it: each stall (rate r) costs a stalled job and brings in the next seed.
        n_stalled, n_ended, stalled_s = rates.get(stall_group(p), (0, 0, 0.0))
        extra = 0.0
        if n_stalled:
            r = n_stalled / n_ended
            extra = r / (1 - r) * stalled_s if r < 1 else math.inf
            how += f"; + stalls {n_stalled} of {n_ended}: {extra:.0f} s"
        row = rows.setdefault(label, [0, 0.0, how, 0])
        row[2] = row[2] or how
        row[0] += 1
        row[1] += s + extra
        total += s + extra
        forecast += extra
    print(f"study {spec['name']}: {len(jobs)} jobs ({ran['done']} done, {ran['stalled']} stalled: costed as they ran), "
          f"from {len(done_all)} done jobs of {len(a.db)} results files")
    for label, (n, s, how, k) in rows.items():
        if n == k:
            how = "all ended, as run"
        elif k:
            how = f"{k} ended, as run; the rest {how}"
        print(f"  {label:<58} {n:>3} jobs {s / 3600:7.2f} CPU h  ({s / n:7.0f} s a job: {how})")
    for rule, (_, _, rates, _) in rules.items():
        for group, (n_stalled, n_ended, stalled_s) in sorted(rates.items()):
            cls, scale, contact, kn = group
            if n_stalled and any(stall_group(p) == group and stall_of(p) == rule for p, _ in jobs):
                print(f"stall rate ({cls}, N = {scale[0]} in {scale[1]:g} d x {scale[2]:g} d, {contact}, k_n {kn:.3g}, "
                      f"stall_time {rule:g}): {n_stalled} of {n_ended} ended jobs, a stalled one {stalled_s:.0f} s")
    if math.isinf(forecast):
        sys.exit("estimate_cpu_hours: every ended job of a group this study runs stalled: no finite estimate")
    if missing:
        print(f"no measured cost for {len(missing)} jobs (no done job of their set at either scale):")
        for label in sorted(set(missing)):
            print(f"  {label}")
        sys.exit(2)
    hours = total / 3600
    stated = spec.get("estimated_cpu_hours")
    print(f"estimate: {hours:.1f} CPU h, of which {forecast / 3600:.1f} the stalls forecast for the jobs not ended"
          + (f" (the study file states {stated})" if stated else ""))
    if a.check:
        if not stated or abs(stated - hours) > 0.15 * hours:
            print(f"estimate_cpu_hours: {a.study}'s estimated_cpu_hours ({stated}) is not within 15 % of "
                  f"{hours:.1f}, the estimate from the measured costs: update it", file=sys.stderr)
            sys.exit(1)


if __name__ == "__main__":
    main()
