#!/usr/bin/env python3
"""docs/reproduction.md's revision-2 column from the committed report.

    scripts/sync_reproduction_table.py [--check]

The table "What revision 2 changed, claim by claim" (`| claim | revision 1 | revision 2 |
what moved it |`) states each claim's verdict under revision 2 of the policy. Its third
column is the committed report's headline verdict (studies/report/report.md's claims table,
`**verdict** (N d)`), written here after each regeneration; --check only compares and exits
1 naming the rows that differ (ctest docs.reproduction_table_current). The fourth column,
why, is prose: a row whose verdict changes is listed so that its reason can be read again.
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
    for c in changed:
        print(c)
    if check:
        if changed:
            print(f"{DOC.name}'s revision-2 column differs from the report in {len(changed)} rows "
                  "(scripts/sync_reproduction_table.py writes it; then read each row's reason again)", file=sys.stderr)
            sys.exit(1)
        print(f"{DOC.name}'s revision-2 column is the report's, {len(seen)} claims")
        return
    DOC.write_text("".join(lines))
    print(f"{len(changed)} rows changed of {len(seen)}")


if __name__ == "__main__":
    main()
