#!/usr/bin/env python3
"""Count the sign changes of each wheel's speed in an adcs-sim CSV log (doc/validation.md, "Wheels crossing zero").

Usage: zero_crossings.py CSV

Prints `crossings: X Y Z`, the times the true speed of the wheel on body x, y and z changed sign from one
row to the next (a row at exactly 0 RPM keeps the sign before it).
"""
import csv
import sys


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if sys.argv[1:2] in (["-h"], ["--help"]) else 2
    rows = csv.reader(open(sys.argv[1], encoding="utf-8"))
    col = {k: i for i, k in enumerate(next(rows))}
    keys = ("wheel_rpm_x", "wheel_rpm_y", "wheel_rpm_z")
    sign = [0, 0, 0]
    count = [0, 0, 0]
    for row in rows:
        for i, k in enumerate(keys):
            v = float(row[col[k]])
            s = (v > 0.0) - (v < 0.0)
            if s != 0:
                if sign[i] != 0 and s != sign[i]:
                    count[i] += 1
                sign[i] = s
    print(f"crossings: {count[0]} {count[1]} {count[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
