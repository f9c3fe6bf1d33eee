#!/usr/bin/env python3
"""doc/reliability.md names every branch of src/ that no test takes, by file and line, in its coverage
section: check that the lines gcovr reports (BUILD/cov/branches.txt, its Missing column) are the lines
the doc names, no more and no fewer, so that the list cannot go stale when the code moves; and that the
figures the doc's table and the README quote are gcovr's (BUILD/cov/coverage.txt, branches.txt TOTAL).
Usage: tools/coverage_doc.py BUILD_DIR   (tools/coverage.sh runs it; exit 1 with the differences)"""
import re
import sys

build = sys.argv[1]
missing = set()
with open(f"{build}/cov/branches.txt", encoding="utf-8") as f:
    for line in f:
        m = re.match(r"src/(\S+\.c)\s+\d+\s+\d+\s+\d+%\s+(\S+)?", line)
        if m and m.group(2):
            for n in m.group(2).split(","):
                missing.add((m.group(1), int(n.split("-")[0])))
with open("doc/reliability.md", encoding="utf-8") as f:
    doc = f.read()
start = doc.index("branches not taken")
end = doc.index("\n## ", start)
section = doc[start:end]
named = set()
# "`adcs_x.c` 58, 61, 90" and "(`adcs_x.c` 56: ..." : a file in backticks, then its line numbers
for m in re.finditer(r"`(adcs\w*\.c)`((?:[\s,]+\d+(?:\s*\([^)]*\))?)+)", section):
    for n in re.findall(r"(?<![\w.])(\d+)(?![\w.])", re.sub(r"\([^)]*\)", "", m.group(2))):
        named.add((m.group(1), int(n)))
status = 0
for f_, n in sorted(missing - named):
    print(f"coverage_doc: {f_} line {n} has a branch no test takes, and doc/reliability.md does not name it")
    status = 1
for f_, n in sorted(named - missing):
    print(f"coverage_doc: doc/reliability.md names {f_} line {n}, where every branch is taken now")
    status = 1
def total(path):
    """(covered, total) from gcovr's TOTAL line"""
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("TOTAL"):
                fields = line.split()
                return int(fields[2]), int(fields[1])
    sys.exit(f"coverage_doc: {path} has no TOTAL line")


with open("README.md", encoding="utf-8") as f:
    readme = " ".join(f.read().split())
quoted = []
for kind, path in (("lines", "coverage.txt"), ("branches", "branches.txt")):
    got, of = total(f"{build}/cov/{path}")
    pct = f"{100.0 * got / of:.1f}"
    quoted.append((f"doc/reliability.md", doc, f"| {kind} | {got:,} of {of:,}: **{pct}%** |"))
    # the README rounds a whole percentage to its integer ("100% of lines")
    quoted.append(("README.md", readme, f"{pct[:-2] if pct.endswith('.0') else pct}% of {kind}"))
for name, text, figure in quoted:
    if figure not in text:
        print(f"coverage_doc: {name} does not say '{figure}', this revision's figure")
        status = 1
print(f"coverage_doc: {len(missing)} lines with untaken branches, {len(named)} named")
sys.exit(status)
