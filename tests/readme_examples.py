#!/usr/bin/env python3
"""Every example of README.md and db/README.md runs as printed and prints the
answer to the question it asks.

  readme_examples.py GRANSTUDY README.md db/README.md QUICK.db DIR

QUICK.db is the quick study run as the quick start runs it (the fixture of
figure.on_the_quick_study). The README's own study ("mysweep") runs here with
its name and grid as printed and a smaller pile (N = 120 in 4 d x 4 d), so its
16 jobs take seconds; the commands and queries are the README's, each with
`--db` added.
"""
import json
import os
import re
import shutil
import subprocess
import sys

GS, README, DB_README, QUICK_DB, DIR = sys.argv[1:6]
failures = []


def fail(what):
    failures.append(what)
    print("FAIL:", what)


def blocks(text, lang):
    return re.findall(r"^```" + lang + r"\n(.*?)^```$", text, flags=re.S | re.M)


def section(text, title):
    start = text.index("\n## " + title)
    end = text.find("\n## ", start + 1)
    return text[start:end if end >= 0 else len(text)]


def gs(args, db, cwd=DIR):
    r = subprocess.run([GS] + args + ["--db", db], cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"granstudy {' '.join(args)[:80]}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def table(out):
    """A `--format table` print: header, rule, rows (split on 2+ spaces)."""
    lines = [ln for ln in out.splitlines() if ln.strip()]
    return lines[0].split(), [re.split(r"\s{2,}", ln.strip()) for ln in lines[2:]]


def query_of(shell_text):
    """The SQL and format of a `build/granstudy query "SQL" --format F` in a shell block."""
    m = re.search(r'build/granstudy query "(.*?)" --format (\w+)', shell_text, flags=re.S)
    return (m.group(1), m.group(2)) if m else (None, None)


def six_digits(cell):
    digits = re.sub(r"[^0-9]", "", cell.split("e")[0]).lstrip("0")
    return len(digits) <= 6


shutil.rmtree(DIR, ignore_errors=True)
os.makedirs(DIR)
readme = open(README).read()

# 1. The quick start's query: each job of the quick study, N among the columns.
sql, fmt = query_of(blocks(section(readme, "Quick start"), "sh")[0])
if sql is None:
    fail("no `build/granstudy query` in the quick start")
else:
    head, rows = table(gs(["query", sql, "--format", fmt], QUICK_DB))
    if head != ["N", "mu", "seed", "state", "z", "phi_f", "steps"]:
        fail(f"quick start: columns {head}")
    if len(rows) != 4 or {r[0] for r in rows} != {"1000"} or {r[1] for r in rows} != {"0", "0.5"}:
        fail(f"quick start: expected the quick study's 4 jobs of 1000 grains at mu 0 and 0.5, got {rows}")
    if not all(six_digits(c) for r in rows for c in r[4:6]):
        fail(f"quick start: a table prints six significant digits, got {rows}")
    print("quick start query:", len(rows), "rows,", head)

# 2. "Your own study": the study file and its commands.
own = section(readme, "Your own study")
study = json.loads(blocks(own, "json")[0])
study["params"].update({"N": 120, "Lx": 4, "Ly": 4, "bulk_bottom": 1, "bulk_top": 1})
with open(os.path.join(DIR, "mysweep.json"), "w") as f:
    json.dump(study, f)
mydb = os.path.join(DIR, "mysweep.db")
for line in blocks(own, "sh")[0].splitlines():
    cmd, _, comment = line.partition("#")
    args = cmd.split()[1:]
    out = gs(args, mydb)
    if "--dry-run" in args and "16 jobs" not in out:
        fail(f"{cmd.strip()}: the comment says 16 jobs, it printed {out[:200]!r}")
    if args[0] == "status" and not re.search(r"^\s*done\s+16$", out, flags=re.M):
        fail(f"{cmd.strip()}: expected 16 done, got {out[:300]!r}")
    png = re.search(r"(\S+\.png)", comment)
    if args[0] == "plot" and not (png and os.path.getsize(os.path.join(DIR, png.group(1))) > 0):
        fail(f"{cmd.strip()}: no {png.group(1) if png else 'PNG named in its comment'}")
print("your own study: ran", len(study["grid"]["mu"]) * len(study["grid"]["eps"]) * len(study["grid"]["seed"]), "jobs")

# 3. "Results in SQL": z and phi_f of that study against mu and eps, one row a point.
sql, fmt = query_of(blocks(section(readme, "Results in SQL"), "sh")[0])
head, rows = table(gs(["query", sql, "--format", fmt], mydb))
points = len(study["grid"]["mu"]) * len(study["grid"]["eps"])
if head != ["mu", "eps", "z", "phi_f", "seeds"] or len(rows) != points or {r[4] for r in rows} != {"2"}:
    fail(f"results in SQL: expected {points} rows (mu, eps) of 2 seeds, got {head} {rows}")
print("results in SQL:", len(rows), "points of 2 seeds")

# 4. The Python snippet, on the quick study: one line a mu, z as granstudy query gives it.
with open(os.path.join(DIR, "snippet.py"), "w") as f:
    f.write(blocks(section(readme, "Python"), "python")[0])
r = subprocess.run([sys.executable, "snippet.py"], cwd=DIR, capture_output=True, text=True,
                   env=dict(os.environ, GRANSTUDY_DB=QUICK_DB))
lines = r.stdout.splitlines()
pat = re.compile(r"^quick: N = 1000, mu = (0|0\.5): z = (\d\.\d{3}), phi_f = 0\.\d{4} over 2 seeds$")
if r.returncode != 0 or len(lines) != 2 or not all(pat.match(ln) for ln in lines):
    fail(f"python snippet: exit {r.returncode}, printed {lines} {r.stderr.strip()}")
else:
    want = gs(["query", "SELECT printf('%.3f', avg(coordination_number)) AS z FROM study_results "
               "WHERE study = 'quick' AND state = 'done' GROUP BY mu ORDER BY mu", "--format", "csv"],
              QUICK_DB).split()[1:]
    got = [pat.match(ln).group(2) for ln in lines]
    if got != want:
        fail(f"python snippet: z {got}, granstudy query {want}")
print("python snippet:", lines)

# 5. db/README.md: every example query runs on the quick study and finds rows.
sqls = blocks(open(DB_README).read(), "sql")
for q in sqls:
    out = gs(["query", q.strip(), "--format", "csv"], QUICK_DB)
    if len(out.splitlines()) < 2:
        fail(f"db/README.md: no rows from {q.strip()[:120]!r}")
print("db/README.md:", len(sqls), "queries ran")

if failures:
    sys.exit(f"{len(failures)} README example(s) failed")
print("every README example ran and answered its question")
