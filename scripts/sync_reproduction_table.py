#!/usr/bin/env python3
"""docs/reproduction.md's revision-2 column and its table of the two scales, from the committed report.

    scripts/sync_reproduction_table.py [--check]

The table "What revision 2 changed, claim by claim" (`| claim | revision 1 | revision 2 |
what moved it |`) states each claim's verdict under revision 2 of the policy. Its third
column is the committed report's headline verdict (studies/report/report.md's claims table,
`**verdict** (N d)`), written here after each regeneration; --check only compares and exits
1 naming the rows that differ (ctest docs.reproduction_table_current). The fourth column,
why, is prose: a row whose verdict changes is listed so that its reason can be read again.

The table of "The two scales" (`| claim | 10 d | 20 d | 20 d − 10 d |`) is written whole: each
claim of the report in its order, its verdict at N = 5000 in 10 d × 10 d and at the paper's
N = 20 000 in 20 d × 20 d (the report's two columns) and its finite-size line (the claim's
section: its statistic at 20 d minus at 10 d, once both scales have their planned seeds).
"""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
REPORT = ROOT / "studies/report/report.md"
DOC = ROOT / "docs/reproduction.md"


def report_verdicts():
    out = {}
    for line in REPORT.read_text().splitlines():
        m = re.match(r"^\| .*\[›\]\(#([A-Za-z0-9_.-]+)\) \|.*\| \*\*([a-z ]+)\*\* \(\d+ d\) \|$", line)
        if m:
            out[m.group(1)] = m.group(2)
    if not out:
        sys.exit(f"sync_reproduction_table: no claims rows in {REPORT}")
    return out


def report_scales():
    """[(claim, at 10 d, at 20 d, finite-size line or —)] in the report's order."""
    text = REPORT.read_text()
    lines_of = {}
    for m in re.finditer(r'^### <a id="([A-Za-z0-9_.-]+)"></a>.*?(?=^### |^## |\Z)', text, re.M | re.S):
        f = re.search(r"^- \*\*Finite-size line\*\*: (.*)\.$", m.group(0), re.M)
        lines_of[m.group(1)] = f.group(1) if f else "—"
    rows = []
    for line in text.splitlines():
        m = re.match(r"^\| .*\[›\]\(#([A-Za-z0-9_.-]+)\) \|.*\| \*\*[a-z ]+\*\* \(\d+ d\) \|$", line)
        if m:
            cells = line.split(" | ")
            rows.append((m.group(1), cells[-3], cells[-2], lines_of.get(m.group(1), "—")))
    return rows


def sync_scales(lines):
    """The two scales' table rewritten from the report: (lines, rows that changed)."""
    header = next((i for i, l in enumerate(lines) if l.startswith("| claim | 10 d | 20 d | 20 d − 10 d |")), None)
    if header is None:
        sys.exit(f"sync_reproduction_table: no '| claim | 10 d | 20 d | 20 d − 10 d |' table in {DOC}")
    end = header + 2
    while end < len(lines) and lines[end].startswith("| "):
        end += 1
    old = lines[header + 2:end]
    new = [f"| {c} | {a} | {b} | {f} |\n" for c, a, b, f in report_scales()]
    changed = [f"scales: {n.split(' | ')[0][2:]}" for n in new if n not in old]
    changed += [f"scales: {o.split(' | ')[0][2:]} (gone)" for o in old
                if o.split(" | ")[0] not in {n.split(" | ")[0] for n in new}]
    return lines[:header + 2] + new + lines[end:], changed


def main():
    check = sys.argv[1:] == ["--check"]
    if sys.argv[1:] not in ([], ["--check"]):
        sys.exit(__doc__)
    verdicts = report_verdicts()
    lines = DOC.read_text().splitlines(keepends=True)
    header = next((i for i, l in enumerate(lines) if l.startswith("| claim | revision 1 | revision 2 |")), None)
    if header is None:
        sys.exit(f"sync_reproduction_table: no '| claim | revision 1 | revision 2 |' table in {DOC}")
    seen, changed = set(), []
    i = header + 2
    while i < len(lines) and lines[i].startswith("| "):
        cells = lines[i].rstrip("\n").split(" | ")
        claim = cells[0][2:]
        seen.add(claim)
        if claim not in verdicts:
            sys.exit(f"sync_reproduction_table: {DOC.name}'s row {claim} is no claim of the report")
        if cells[2] != verdicts[claim]:
            changed.append(f"{claim}: {cells[2]} -> {verdicts[claim]}")
            cells[2] = verdicts[claim]
            lines[i] = " | ".join(cells) + "\n"
        i += 1
    missing = sorted(set(verdicts) - seen)
    if missing:
        sys.exit(f"sync_reproduction_table: claims of the report with no row in {DOC.name}: {', '.join(missing)}")
    lines, scales_changed = sync_scales(lines)
    changed += scales_changed
    for c in changed:
        print(c)
    if check:
        if changed:
            print(f"{DOC.name}'s revision-2 column or its table of the two scales differs from the report in "
                  f"{len(changed)} rows (scripts/sync_reproduction_table.py writes them; then read each moved "
                  "row's reason again)", file=sys.stderr)
            sys.exit(1)
        print(f"{DOC.name}'s revision-2 column and table of the two scales are the report's, {len(seen)} claims")
        return
    DOC.write_text("".join(lines))
    print(f"{len(changed)} rows changed of {len(seen)}")


if __name__ == "__main__":
    main()
