#!/usr/bin/env python3
"""doc/reliability.md names every branch of src/ that no test takes, by file and line, in its coverage
section: check that the lines gcovr reports (BUILD/cov/branches.txt, its Missing column) are the lines
the doc names, no more and no fewer, so that the list cannot go stale when the code moves.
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
print(f"coverage_doc: {len(missing)} lines with untaken branches, {len(named)} named")
sys.exit(status)
