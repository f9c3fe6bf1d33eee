#!/usr/bin/env python3
"""Check the figures the docs quote against the commands that produce them.

Usage: doc_figures.py BUILD_DIR REGISTRY [--all] [--list]

REGISTRY (test/doc_figures.txt) has one figure per line, fields separated by ' || ':

    DOC || TEXT || COMMAND || KEY || FORMAT [|| campaign]

DOC is a file of the repository; TEXT a piece of it with {} where the figure stands; COMMAND a command
line run from the repository's root with `$BUILD` for the build directory and `$OUT` for a fresh
directory (each distinct command runs once); KEY the summary line the figure is read from ("key" for its
first value, "key.N" for its N-th, from 0), or "re:REGEX", a regular expression whose one group is the
figure in the command's output (a test program's measured line); FORMAT the Python format the doc prints it with ("{:.2f}",
"{:,.0f}", "{:.4f}"). A line marked `campaign` is a long Monte Carlo: it is checked only with --all
(`make figures`), the others in `make test`.

For each figure the doc must contain TEXT with the figure as the command prints it now. Exit 1, naming
the doc, the text, what it says and what was measured, when one differs or its TEXT is gone from the doc.
--list prints each command's wall time.
"""
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time


def read_registry(path):
    entries = []
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        line = line.rstrip("\n")
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        parts = [p.strip() for p in line.split(" || ")]
        if len(parts) not in (5, 6) or "{}" not in parts[1] or (len(parts) == 6 and parts[5] != "campaign"):
            sys.exit(f"doc_figures: {path}:{n}: expected DOC || TEXT with {{}} || COMMAND || KEY || FORMAT [|| campaign]")
        entries.append({"line": n, "doc": parts[0], "text": parts[1], "cmd": parts[2], "key": parts[3],
                        "fmt": parts[4], "campaign": len(parts) == 6})
    return entries


def run(cmd, build, cache, timings):
    if cmd in cache:
        return cache[cmd]
    out_dir = tempfile.mkdtemp(prefix="doc_figures.")
    line = cmd.replace("$BUILD", shlex.quote(build)).replace("$OUT", shlex.quote(out_dir))
    t0 = time.monotonic()
    res = subprocess.run(line, shell=True, capture_output=True, text=True, check=False)
    timings.append((time.monotonic() - t0, cmd))
    subprocess.run(["rm", "-rf", out_dir], check=False)
    values = {}
    for l in res.stdout.splitlines():
        m = re.match(r"^([A-Za-z0-9_.\-]+): (.*)$", l)
        if m and m.group(1) not in values:
            values[m.group(1)] = m.group(2).split()
    cache[cmd] = (res.returncode, values, res.stdout, res.stderr.strip().splitlines()[-1:] if res.stderr.strip() else [])
    return cache[cmd]


def main():
    if len(sys.argv) < 3 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if sys.argv[1:2] in (["-h"], ["--help"]) else 2
    build, registry = sys.argv[1], sys.argv[2]
    everything = "--all" in sys.argv[3:]
    entries = read_registry(registry)
    docs = {}
    cache = {}
    timings = []
    bad = 0
    checked = 0
    for e in entries:
        if e["campaign"] and not everything:
            continue
        if e["doc"] not in docs:
            docs[e["doc"]] = " ".join(open(e["doc"], encoding="utf-8").read().split())
        # the doc's text (its lines joined, runs of blanks as one) with any figure where {} stands
        pattern = re.escape(" ".join(e["text"].split())).replace(re.escape("{}"), r"(\S+?)")
        said = re.search(pattern + r"(?=[\s,;:.)°*|]|$)", docs[e["doc"]])
        rc, values, stdout, err = run(e["cmd"], build, cache, timings)
        where = f"{e['doc']} ({registry}:{e['line']})"
        if e["key"].startswith("re:"):
            m = re.search(e["key"][3:], stdout, re.M) if rc == 0 else None
            figure = m.group(1) if m else None
        else:
            key, _, idx = e["key"].partition(".")
            ok = rc == 0 and key in values and int(idx or 0) < len(values[key])
            figure = values[key][int(idx or 0)] if ok else None
        if figure is None:
            print(f"doc_figures: {where}: '{e['cmd']}' gave no {e['key']} (exit {rc}) {' '.join(err)}")
            bad += 1
            continue
        # as the docs write an exponent: 1.43e-8, not 1.43e-08
        measured = re.sub(r"e([+-])0*(\d)", r"e\1\2", e["fmt"].format(float(figure)))
        checked += 1
        if said is None:
            print(f"doc_figures: {where}: the doc no longer has '{e['text']}'")
            bad += 1
        elif said.group(1).replace("\u2212", "-") != measured:  # the docs print a minus as U+2212
            print(f"doc_figures: {where}: '{e['text']}' says {said.group(1)}, measured now {measured}")
            bad += 1
    if "--list" in sys.argv[3:]:
        for t, c in sorted(timings, reverse=True):
            print(f"{t:8.1f} s  {c}")
    scope = "all" if everything else "all but the campaigns'"
    print(f"doc_figures: {checked} figures checked ({scope}, {len(cache)} commands), {bad} stale")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
