#!/usr/bin/env python3
"""Compare two runs' CSV logs (adcs-pil's and adcs-sim's) step by step, column by column.

Usage: pil_compare.py PIL_CSV SIM_CSV [TOLERANCE]
A name (the mode, the estimator) must be equal. A number's difference is taken relative to its column's scale, the largest magnitude the in-process
run's column reaches (so that a column crossing zero is not judged by its zeros): |a - b| / scale.
Prints the largest such difference, its column and step, the first step where any difference exceeds
TOLERANCE (default 1e-9) and how many do; exits 1 when one does, or when the logs differ in rows or
columns.
"""
import csv
import sys


def number(x):
    try:
        return float(x)
    except ValueError:
        return x  # a name (the mode, the estimator): equal or not


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        r = list(csv.reader(f))
    return r[0], [[number(x) for x in row] for row in r[1:]]


def main():
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-9
    ha, a = rows(sys.argv[1])
    hb, b = rows(sys.argv[2])
    if ha != hb or len(a) != len(b):
        print(f"pil_compare: the logs differ in shape: {len(ha)}x{len(a)} against {len(hb)}x{len(b)}")
        return 1
    scale = [max((abs(r[j]) for r in b if isinstance(r[j], float)), default=1.0) or 1.0 for j in range(len(hb))]
    worst, where, first, over = 0.0, (0, 0), None, 0
    for i, (ra, rb) in enumerate(zip(a, b)):
        step_over = False
        for j, (x, y) in enumerate(zip(ra, rb)):
            if isinstance(x, float) and isinstance(y, float):
                d = abs(x - y) / scale[j]
            else:
                d = 0.0 if x == y else float("inf")
            if d > worst:
                worst, where = d, (i, j)
            if d > tol:
                step_over = True
        if step_over:
            over += 1
            first = i if first is None else first
    print(f"pil_compare: {len(a)} steps, {len(ha)} columns; largest difference {worst:.3g} of its column's scale "
          f"({ha[where[1]]} at step {where[0]}, t = {a[where[0]][0]:.1f} s); "
          f"{over} steps beyond {tol:g}" + (f", the first at step {first} (t = {a[first][0]:.1f} s)" if over else ""))
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
