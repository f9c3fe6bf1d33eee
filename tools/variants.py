#!/usr/bin/env python3
"""Variants of the maneuver that no scenario file holds: seeded random sites, dates, times, targets.

Each variant draws a site uniformly over the sphere's area (geodetic latitude asin(u), longitude
-180..180 deg, height 0), a UTC time in 2020-2029 (minutes), a target roll and pitch in -30..30 deg
and a yaw in -120..120 deg (so that the slew at the scenario's 3 deg/s ends before the pointing
check's 60 s: a 176-deg yaw takes 61 s), and a noise seed; it runs the `maneuver` scenario (the
realistic setting) with each estimator and checks what issue-level variants are held to: no
touch-down, pointing error <= 1 deg from 60 s (max_point_err_deg), estimate RMS <= 1 deg
(rms_att_err_est_deg). The site's magnetic dip (IGRF-14 at the start, from adcs-env) sorts the
failures: within DIP_POLE_DEG of vertical the field gives no heading that the magnetometer and
gravity can resolve (doc/validation.md, "Near the dip poles").

With --scenario monte_carlo each variant is one run of the Monte Carlo instead (its seed drawing its
initial attitude within 10 deg, a magnetometer bias within 3,000 nT per axis, a gyro bias and the
inertia's error, as its runs do), the same site, time and target overridden.

Prints one line per failed run, then per estimator
  ESTIMATOR_pass: PASSED of N
  ESTIMATOR_fail_dip_pole: FAILED runs whose site's dip is within DIP_POLE_DEG of vertical
  ESTIMATOR_fail_elsewhere: the other failed runs
  ESTIMATOR_worst_point_elsewhere_deg: the largest max_point_err_deg of those
  ESTIMATOR_fail_sun_up: the failed runs with the Sun more than 30 deg up at the start (within the fine
                         sensor's 60-deg half-angle of a level table's up: the day's path)
and dip_pole_sites: how many of the N sites are within DIP_POLE_DEG of vertical, touchdowns: how many
of the 2 N runs touched down.

Usage: tools/variants.py [--scenario maneuver|monte_carlo] BUILD_DIR [N [SEED]]
       (defaults maneuver, 300 and 1; in test/doc_figures.txt)
"""
import math
import shlex
import random
import subprocess
import sys
import tempfile

DIP_POLE_DEG = 85.0
ESTIMATORS = ("svd_ekf", "mekf")
SCENARIOS = ("maneuver", "monte_carlo")  # monte_carlo: one run of it, with its draws


def draw(rng):
    """One variant: (site latitude, longitude [deg], UTC string, decimal year, target (r, p, y) [deg], seed)."""
    lat = math.degrees(math.asin(rng.uniform(-1.0, 1.0)))
    lon = rng.uniform(-180.0, 180.0)
    year, month, day = rng.randint(2020, 2029), rng.randint(1, 12), rng.randint(1, 28)
    hour, minute = rng.randint(0, 23), rng.randint(0, 59)
    target = (rng.uniform(-30.0, 30.0), rng.uniform(-30.0, 30.0), rng.uniform(-120.0, 120.0))
    seed = rng.randint(1, 10000)
    utc = f"{year}-{month:02d}-{day:02d}T{hour:02d}:{minute:02d}:00"
    decimal_year = year + ((month - 1) * 30.4 + day) / 365.25
    return lat, lon, utc, decimal_year, target, seed


def dips(build, variants):
    """The magnetic dip [deg] at each variant's site and date (adcs-env igrf: X north, Y east, Z down)."""
    rows = "".join(f"{v[3]:.4f} {v[0]:.2f} {v[1]:.2f} 0\n" for v in variants)
    out = subprocess.run([f"{build}/bin/adcs-env", "igrf"], input=rows, capture_output=True, text=True,
                         check=True).stdout.splitlines()[1:]
    result = []
    for line in out:
        x, y, z = (float(f) for f in line.split(",")[4:7])
        result.append(math.degrees(math.atan2(z, math.hypot(x, y))))
    if len(result) != len(variants):
        sys.exit("variants: adcs-env gave %d fields for %d sites" % (len(result), len(variants)))
    return result


def sun_elevation(build, variant):
    """The Sun's elevation [deg] at the variant's site at its start (adcs-env sun --site)."""
    out = subprocess.run([f"{build}/bin/adcs-env", "sun", "--site", f"{variant[0]:.2f},{variant[1]:.2f},0"],
                         input=variant[2] + "\n", capture_output=True, text=True, check=True).stdout
    return float(out.splitlines()[-1].split(",")[5])


def run(build, out_dir, scenario, variant, estimator):
    """(max_point_err_deg, rms_att_err_est_deg, touched_down, final_mode, arguments) of one run."""
    lat, lon, utc, _, (roll, pitch, yaw), seed = variant
    args = ["--scenario", scenario] + (["--runs", "1"] if scenario == "monte_carlo" else []) + ["--set", f"site_lat_deg={lat:.2f}", "--set", f"site_lon_deg={lon:.2f}",
            "--set", f"start_utc={utc}", "--set", f"event=0 target {roll:.1f} {pitch:.1f} {yaw:.1f}",
            "--seed", str(seed), "--set", f"estimator={estimator}"]
    res = subprocess.run([f"{build}/bin/adcs-sim"] + args + ["--no-csv", "--out", out_dir], capture_output=True,
                         text=True)
    kv = dict(line.split(": ", 1) for line in res.stdout.splitlines() if ": " in line)
    try:
        return float(kv["max_point_err_deg"]), float(kv["rms_att_err_est_deg"]), kv["touched_down"] != "0", \
            kv["final_mode"], args
    except KeyError:
        sys.exit("variants: adcs-sim %s gave no summary (%s)" % (" ".join(args), res.stderr.strip()))


def main():
    if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    scenario = "maneuver"
    if len(sys.argv) > 2 and sys.argv[1] == "--scenario":
        scenario = sys.argv[2]
        del sys.argv[1:3]
    if not 2 <= len(sys.argv) <= 4 or scenario not in SCENARIOS:
        print("usage: tools/variants.py [--scenario maneuver|monte_carlo] BUILD_DIR [N [SEED]] (--help says more)", file=sys.stderr)
        return 2
    build = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 300
    rng = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 1)
    variants = [draw(rng) for _ in range(n)]
    dip = dips(build, variants)
    at_pole = [abs(d) >= DIP_POLE_DEG for d in dip]
    summary = {e: {"pass": 0, "pole": 0, "else": 0, "worst": 0.0, "sun": 0} for e in ESTIMATORS}
    touchdowns = 0
    with tempfile.TemporaryDirectory() as out_dir:
        for i, v in enumerate(variants):
            elevation = None  # asked of adcs-env once per variant, when a run of it fails
            for e in ESTIMATORS:
                point, rms, touched, mode, args = run(build, out_dir, scenario, v, e)
                touchdowns += int(touched)
                if point <= 1.0 and rms <= 1.0 and not touched:
                    summary[e]["pass"] += 1
                    continue
                where = "pole" if at_pole[i] else "else"
                if elevation is None:
                    elevation = sun_elevation(build, v)
                summary[e]["sun"] += int(elevation > 30.0)
                summary[e][where] += 1
                if where == "else":
                    summary[e]["worst"] = max(summary[e]["worst"], point)
                print(f"failed {i} {e}: point {point:.2f} deg, rms {rms:.2f} deg, touched down {int(touched)}, "
                      f"final mode {mode}, dip {dip[i]:.1f} deg, Sun {elevation:.1f} deg up | adcs-sim {shlex.join(args)}")
    for e in ESTIMATORS:
        print(f"{e}_pass: {summary[e]['pass']} of {n}")
        print(f"{e}_fail_dip_pole: {summary[e]['pole']}")
        print(f"{e}_fail_elsewhere: {summary[e]['else']}")
        print(f"{e}_worst_point_elsewhere_deg: {summary[e]['worst']:.2f}")
        print(f"{e}_fail_sun_up: {summary[e]['sun']}")
    print(f"dip_pole_sites: {sum(at_pole)}")
    print(f"touchdowns: {touchdowns}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
