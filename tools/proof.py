#!/usr/bin/env python3
"""make proof: Frama-C's EVA over adcs_init() and adcs_step(), its alarms against the reviewed list.

Usage: proof.py BUILD_DIR [--update] [--only finite|nonfinite]

Runs the analysis of test/proof/proof_step.c over every source of src/ in two configurations
(doc/proof.md says what each proves):

  finite     every input double finite; an alarm for every non-finite result (-warn-special-float
             non-finite) besides the default ones (memory, uninitialised values, division by zero,
             signed overflow, float-to-integer conversion, invalid shifts)
  nonfinite  NaN and the infinities among the inputs too, the non-finite-result alarm off (EVA takes the
             mere reading of a NaN for one): what non-finite inputs could do besides making non-finite
             numbers

Each configuration's unproven properties (Frama-C's report, BUILD_DIR/proof/CONFIG.csv; the log beside it),
less the assigns and from clauses of Frama-C's libc specifications (assumptions, not alarms), are compared with test/proof/alarms.txt, one property per line:

    CONFIG | FILE | FUNCTION | KIND | PROPERTY | REVIEW

REVIEW is why it cannot happen, or "unreviewed". Exit 1 when the analysis finds a property the list does
not have (a new alarm), or the list has one the analysis no longer finds (the list is kept current).
--update writes the list from this run, keeping each surviving property's REVIEW, and doc/proof.md's table
of the alarms from it (without --update, a table that is not the list's fails); --only runs one
configuration (and compares only its lines). Prints per configuration the count of alarms and how many
are reviewed, and the analysis's wall time.
"""
import csv
import os
import re
import subprocess
import sys
import time

FRAMA_C = "frama-c"
COMMON = ["-machdep", "gcc_x86_32", "-main", "proof_main", "-eva", "-eva-precision", "5",
          "-eva-msg-key=-summary", "-eva-print-callstacks", "-eva-warn-key", "libc:unsupported-spec=inactive"]
CONFIGS = {
    "finite": (["-warn-special-float", "non-finite"], []),
    "nonfinite": (["-warn-special-float", "none"], ["-DPROOF_NONFINITE"]),
}
LIST = "test/proof/alarms.txt"
DOC = "doc/proof.md"
# the assigns and from clauses of Frama-C's libc specifications, which EVA takes as given for a function
# without a body: assumptions about the library (doc/proof.md), not runtime errors of the program
STUB_CLAUSES = ("assigns clause", "from clause")
HEADER = """# The unproven properties of make proof (tools/proof.py, doc/proof.md), one per line:
#   CONFIG | FILE | FUNCTION | KIND | PROPERTY | REVIEW
# REVIEW is why the property holds though EVA could not prove it, or "unreviewed". tools/proof.py fails on
# a property this list does not have and on one the analysis no longer reports; --update rewrites it.
"""


def norm(text):
    return " ".join(text.replace("|", "/").split())


def run_config(build, name, defines):
    flags, extra_defs = CONFIGS[name]
    out_dir = os.path.join(build, "proof")
    os.makedirs(out_dir, exist_ok=True)
    report = os.path.join(out_dir, name + ".csv")
    log = os.path.join(out_dir, name + ".log")
    srcs = sorted(os.path.join("src", f) for f in os.listdir("src") if f.endswith(".c"))
    cpp = " ".join(["-Iinc", "-Isrc"] + defines + extra_defs)
    cmd = [FRAMA_C, "-cpp-extra-args=" + cpp] + srcs + ["test/proof/proof_step.c", "test/proof/libm_model.c"] + COMMON + flags + \
        ["-then", "-report-csv", report, "-report-no-proven"]
    if os.path.exists(report):
        os.remove(report)
    t0 = time.monotonic()
    with open(log, "w", encoding="utf-8") as f:
        res = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, check=False)
    wall = time.monotonic() - t0
    if res.returncode != 0 or not os.path.exists(report):
        sys.exit(f"proof: frama-c failed in configuration {name} (exit {res.returncode}); see {log}")
    with open(log, encoding="utf-8") as f:
        text = f.read()
    if re.search(r"Values at end of function proof_main:\s*NON TERMINATING FUNCTION", text):
        sys.exit(f"proof: in configuration {name} EVA found that proof_main never returns; see {log}")
    alarms = []
    with open(report, encoding="utf-8") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            d = row["directory"]
            if d.startswith("FRAMAC_SHARE"):
                rel = "frama-c:" + d[len("FRAMAC_SHARE/"):] + "/" + row["file"]
            else:
                rel = os.path.relpath(os.path.join(d, row["file"]))
            if rel.startswith("frama-c:") and row["property kind"] in STUB_CLAUSES:
                continue  # what a libc function's specification says it writes: an assumption (doc/proof.md)
            alarms.append((name, rel, row["function"], row["property kind"], norm(row["property"])))
    return alarms, wall


def read_list():
    entries = {}
    if os.path.exists(LIST):
        for n, line in enumerate(open(LIST, encoding="utf-8"), 1):
            if not line.strip() or line.startswith("#"):
                continue
            parts = [p.strip() for p in line.rstrip("\n").split(" | ")]
            if len(parts) != 6:
                sys.exit(f"proof: {LIST}:{n}: expected CONFIG | FILE | FUNCTION | KIND | PROPERTY | REVIEW")
            key = tuple(parts[:5])
            entries.setdefault(key, []).append(parts[5])
    return entries


def main():
    args = sys.argv[1:]
    if not args or args[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if args else 2
    build = args[0]
    update = "--update" in args
    configs = list(CONFIGS)
    if "--only" in args:
        configs = [args[args.index("--only") + 1]]
        if configs[0] not in CONFIGS:
            sys.exit(f"proof: --only takes finite or nonfinite, not {configs[0]}")
    defines = [a for a in os.environ.get("PROOF_DEFS", "").split() if a]
    listed = read_list()
    found = {}
    for name in configs:
        alarms, wall = run_config(build, name, defines)
        for a in alarms:
            found.setdefault(a, 0)
            found[a] += 1
        print(f"proof {name}: {len(alarms)} unproven properties, {wall:.0f} s")
    status = 0
    new = []
    gone = []
    for key, count in sorted(found.items()):
        have = len(listed.get(key, []))
        if count > have:
            new.append((key, count - have))
    for key, reviews in sorted(listed.items()):
        if key[0] in configs and found.get(key, 0) < len(reviews):
            gone.append((key, len(reviews) - found.get(key, 0)))
    if update:
        lines = [HEADER]
        keep = {k: v for k, v in listed.items() if k[0] not in configs}
        merged = dict(keep)
        for key, count in found.items():
            old = listed.get(key, [])
            merged[key] = (old + ["unreviewed"] * count)[:count]
        for key in sorted(merged):
            for review in merged[key]:
                lines.append(" | ".join(key + (review,)) + "\n")
        with open(LIST, "w", encoding="utf-8") as f:
            f.writelines(lines)
        print(f"proof: {LIST} written")
    else:
        for key, n in new:
            print(f"proof: NEW ({n}x): {' | '.join(key)}")
            status = 1
        for key, n in gone:
            print(f"proof: GONE ({n}x), no longer reported (update the list): {' | '.join(key)}")
            status = 1
    listed = read_list()
    for name in configs:
        total = sum(len(v) for k, v in listed.items() if k[0] == name)
        reviewed = sum(1 for k, v in listed.items() if k[0] == name for r in v if r != "unreviewed")
        print(f"proof {name}: {total} listed, {reviewed} reviewed, {total - reviewed} unreviewed")
    table = summary(listed)
    with open(DOC, encoding="utf-8") as f:
        doc = f.read()
    begin, end = "<!-- proof:begin -->\n", "<!-- proof:end -->"
    if begin not in doc or end not in doc:
        sys.exit(f"proof: {DOC} has no {begin.strip()} ... {end} block")
    head, rest = doc.split(begin, 1)
    _, tail = rest.split(end, 1)
    if update:
        with open(DOC, "w", encoding="utf-8") as f:
            f.write(head + begin + table + end + tail)
        print(f"proof: {DOC}'s table written")
    elif rest.split(end, 1)[0] != table:
        print(f"proof: {DOC}'s table of the alarms is not {LIST}'s (tools/proof.py BUILD --update)")
        status = 1
    return status


def summary(listed):
    """The table of doc/proof.md: per configuration and kind, the listed alarms and the reviewed ones."""
    rows = {}
    for key, reviews in listed.items():
        r = rows.setdefault((key[0], key[3]), [0, 0])
        r[0] += len(reviews)
        r[1] += sum(1 for x in reviews if x != "unreviewed")
    total = sum(r[0] for r in rows.values())
    done = sum(r[1] for r in rows.values())
    out = [f"{total} alarms listed, {done} of them reviewed (generated by `tools/proof.py --update` from "
           f"`{LIST}`):\n\n", "| configuration | kind | listed | reviewed |\n", "|---|---|---|---|\n"]
    for (cfg, kind), (n, d) in sorted(rows.items(), key=lambda kv: (list(CONFIGS).index(kv[0][0]), -kv[1][0])):
        out.append(f"| `{cfg}` | {kind} | {n} | {d} |\n")
    return "".join(out)


if __name__ == "__main__":
    sys.exit(main())
