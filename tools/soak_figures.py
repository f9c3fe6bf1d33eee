#!/usr/bin/env python3
"""The 24-hour soak's figures from its CSV log (doc/reliability.md, "Both attitude estimators survive a night").

Usage: soak_figures.py CSV [--night FROM_S TO_S] [--point-from S]

Reads adcs-sim's CSV (one row per control step) and prints, over the rows at whole seconds:

    night_att_err_est_deg: MEDIAN MAX    the estimate's error [deg] with FROM_S <= time_s <= TO_S
    day_att_err_est_deg: MEDIAN MAX      the same outside that window
    point_err_deg: MEDIAN MAX            the pointing error [deg] from --point-from on
    night_point_err_deg: MEDIAN          the pointing error's median through the night

Defaults: the night 36000 .. 63000 s (the soak started at 09:00 UTC at the lab: 19:00 to 02:30 UTC),
the pointing error from 1860 s (60 s after the soak's second target).
"""
import csv
import statistics
import sys


def main():
    args = sys.argv[1:]
    if not args or args[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if args else 2
    path, night, point_from = args[0], (36000.0, 63000.0), 1860.0
    rest = args[1:]
    while rest:
        if rest[0] == "--night" and len(rest) >= 3:
            night, rest = (float(rest[1]), float(rest[2])), rest[3:]
        elif rest[0] == "--point-from" and len(rest) >= 2:
            point_from, rest = float(rest[1]), rest[2:]
        else:
            sys.exit(f"soak_figures: unknown argument {rest[0]!r} (--help)")
    rows = csv.reader(open(path, encoding="utf-8"))
    col = {k: i for i, k in enumerate(next(rows))}
    est_night, est_day, point, point_night = [], [], [], []
    for row in rows:
        t = float(row[col["time_s"]])
        if abs(t - round(t)) > 1e-6:
            continue
        est = float(row[col["att_err_est_deg"]])
        err = float(row[col["point_err_deg"]])
        if night[0] <= t <= night[1]:
            est_night.append(est)
            point_night.append(err)
        else:
            est_day.append(est)
        if t >= point_from:
            point.append(err)
    if not (est_night and est_day and point):
        sys.exit("soak_figures: the log does not reach the night and the day")
    print(f"night_att_err_est_deg: {statistics.median(est_night):.4f} {max(est_night):.4f}")
    print(f"day_att_err_est_deg: {statistics.median(est_day):.4f} {max(est_day):.4f}")
    print(f"point_err_deg: {statistics.median(point):.4f} {max(point):.4f}")
    print(f"night_point_err_deg: {statistics.median(point_night):.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
