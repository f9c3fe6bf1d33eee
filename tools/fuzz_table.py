#!/usr/bin/env python3
"""Write a `make fuzz` run's counts into the fuzzing table of a doc (doc/reliability.md).

COUNTS has one line "NAME INPUTS" per harness. The table's header names the seconds
("`make fuzz FUZZ_SECONDS=N`: inputs run") and each harness has the row that names it in backticks;
its second column becomes the count. Exit 1 when the header or a harness's row is missing.
Usage: tools/fuzz_table.py DOC SECONDS COUNTS   (tools/fuzz.sh runs it after a run without a finding)
"""
import re
import sys


def main():
    if len(sys.argv) != 4:
        print(__doc__.strip())
        return 2
    doc, seconds, counts = sys.argv[1:]
    runs = [line.split() for line in open(counts, encoding="utf-8") if line.strip()]
    text = open(doc, encoding="utf-8").read()
    text, headers = re.subn(r"`make fuzz FUZZ_SECONDS=\d+`: inputs run",
                            f"`make fuzz FUZZ_SECONDS={seconds}`: inputs run", text)
    if headers != 1:
        print(f"fuzz_table: {doc} has no fuzzing table header ('make fuzz FUZZ_SECONDS=N: inputs run')")
        return 1
    for name, count in runs:
        # | `NAME` (what it feeds) | COUNT | findings |
        row = re.compile(r"^(\| `" + re.escape(name) + r"`[^|]*\| )[^|]*( \|)", re.M)
        text, rows = row.subn(lambda m, c=int(count): f"{m.group(1)}{c:,}{m.group(2)}", text, count=1)
        if rows != 1:
            print(f"fuzz_table: {doc} has no row for {name}")
            return 1
    open(doc, "w", encoding="utf-8").write(text)
    print(f"fuzz_table: {len(runs)} counts written into {doc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
