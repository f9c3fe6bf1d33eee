#!/usr/bin/env python3
"""The least heading error an estimator can have on a run without the Sun: a Cramer-Rao bound.

Usage: heading_bound.py BUILD_DIR [--gyro-arw RAD_PER_RTS] [--gyro-bias-sigma RADPS] [--grav-sigma RAD] ADCS_SIM_ARGUMENTS...

Runs BUILD_DIR/bin/adcs-sim with the arguments given (its CSV into a temporary directory), reads the
true attitude it logged, the site, the date, the rates and the magnetometer's noise from its
--print-config, the field from BUILD_DIR/bin/adcs-env igrf, and runs the Kalman filter of the
linearised problem along the true trajectory (for a linear Gaussian model its covariance is the
Bayesian Cramer-Rao bound: no causal estimator on these data does better). Its nine states:

    b      the magnetometer bias, body frame [nT] (prior sigma 10,000 nT)
    dtheta the attitude error, NED frame [rad] (the heading is its third, down, component; prior 0.5 rad)
    beta   the gyro's bias error [rad/s] (prior --gyro-bias-sigma, default 5e-4 rad/s, the MEKF's)

dtheta grows by -A_BN^T beta dt and by the gyro's angle random walk (--gyro-arw, default 6.2e-5
rad/sqrt(s): the MPU-6050 preset's 0.005 deg/s/sqrt(Hz) over sqrt(2), since the simulated driver hands
the flight software the gyro's mean over each control period). At each estimator step it is measured
by the magnetometer's mean, A_BN B_N + b (per-axis sigma: the magnetometer's noise over the square root
of the samples the flight software takes per step, at most one per control step), and by gravity's
direction, A_BN up (per-axis --grav-sigma, default 1.5e-3 rad: the MPU-6050 preset's 0.047 m/s^2 over
the square root of the 10 samples of one step). Left out: the gyro's bias instability and scale errors,
the motors' field, the IGRF's own error, the accelerometer's offsets. Prints

    heading_sigma_60s_deg: S   the heading's standard deviation at 60 s (when the pointing is checked)
    heading_sigma_deg: S       at the run's end
    bias_sigma_nT: X Y Z       the bias's, at the end

An estimator's heading error well above S (3 times, say) is the estimator's, not the data's.
"""
import csv
import datetime
import math
import os
import subprocess
import sys
import tempfile


def usage(code):
    if code:
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
    else:
        print(__doc__.strip())
    sys.exit(code)


def mm(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]


def rot(axis, ang):
    c, s = math.cos(ang), math.sin(ang)
    if axis == 1:
        return [[1, 0, 0], [0, c, s], [0, -s, c]]
    if axis == 2:
        return [[c, 0, -s], [0, 1, 0], [s, 0, c]]
    return [[c, s, 0], [-s, c, 0], [0, 0, 1]]


def transpose(a):
    return [list(r) for r in zip(*a)]


def skew(v):
    return [[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]]


def inverse(m):
    n = len(m)
    a = [row[:] + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        pv = a[c][c]
        a[c] = [x / pv for x in a[c]]
        for r in range(n):
            if r != c:
                f = a[r][c]
                a[r] = [x - f * y for x, y in zip(a[r], a[c])]
    return [row[n:] for row in a]


def decimal_year(utc):
    t = datetime.datetime.strptime(utc, "%Y-%m-%dT%H:%M:%S")
    y0 = datetime.datetime(t.year, 1, 1)
    y1 = datetime.datetime(t.year + 1, 1, 1)
    return t.year + (t - y0).total_seconds() / (y1 - y0).total_seconds()


def main(argv):
    if len(argv) < 1 or argv[0] in ("-h", "--help"):
        usage(0 if argv and argv[0] in ("-h", "--help") else 2)
    build, args = argv[0], argv[1:]
    opts = {"--gyro-arw": 6.2e-5, "--gyro-bias-sigma": 5e-4, "--grav-sigma": 1.5e-3}
    while args and args[0] in opts:
        if len(args) < 2:
            usage(2)
        opts[args[0]] = float(args[1])
        args = args[2:]
    sim = os.path.join(build, "bin", "adcs-sim")
    cfg = {}
    for line in subprocess.run([sim] + args + ["--print-config"], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        if " = " in line and not line.startswith("#"):
            k, v = line.split(" = ", 1)
            cfg.setdefault(k.strip(), v.strip())
    year = decimal_year(cfg["start_utc"])
    env = subprocess.run([os.path.join(build, "bin", "adcs-env"), "igrf"], capture_output=True, text=True, check=True,
                         input=f"{year} {cfg['site_lat_deg']} {cfg['site_lon_deg']} "
                               f"{float(cfg['site_height_m']) / 1000.0}\n").stdout.splitlines()
    b_n = [float(x) for x in env[1].split(",")[4:7]]
    est_hz = float(cfg["estimator_rate_hz"])
    # the flight software takes at most one magnetometer sample per control step
    per_step = min(float(cfg["mag_rate_hz"]), float(cfg["control_rate_hz"])) / est_hz
    mag_sigma = float(cfg["mag_noise_nT"]) / math.sqrt(max(1.0, per_step))
    if not mag_sigma > 0.0:
        print("heading_bound: the magnetometer has no noise (mag_noise_nT = 0): the bound is 0", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as out:
        res = subprocess.run([sim] + args + ["--out", out], capture_output=True, text=True, check=False)
        if res.returncode != 0:
            sys.exit(f"heading_bound: adcs-sim failed: {res.stderr.strip()}")
        name = [f for f in os.listdir(out) if f.endswith(".csv") and not f.endswith(("_events.csv", "_runs.csv"))][0]
        rows = list(csv.DictReader(open(os.path.join(out, name), encoding="utf-8")))
    n = 9
    prior = (1e4, 1e4, 1e4, 0.5, 0.5, 0.5) + (opts["--gyro-bias-sigma"],) * 3  # b [nT], dtheta [rad], beta [rad/s]
    cov = [[prior[i] ** 2 if i == j else 0.0 for j in range(n)] for i in range(n)]
    walk = opts["--gyro-arw"] ** 2  # [rad^2/s] of the angle
    up = [0.0, 0.0, -1.0]
    t_prev = 0.0
    period = 1.0 / est_hz
    at60 = None
    for r in rows:
        t = float(r["time_s"])
        a = mm(mm(rot(1, math.radians(float(r["roll_deg"]))), rot(2, math.radians(float(r["pitch_deg"])))),
               rot(3, math.radians(float(r["yaw_deg"]))))
        dt, t_prev = t - t_prev, t
        if dt > 0.0:
            f = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
            for i in range(3):
                for j in range(3):
                    f[3 + i][6 + j] = -a[j][i] * dt
            cov = mm(mm(f, cov), transpose(f))
            for i in range(3, 6):
                cov[i][i] += walk * dt
        k = t / period
        if abs(k - round(k)) > 1e-6:
            continue
        for ref, sigma, with_bias in ((b_n, mag_sigma, True), (up, opts["--grav-sigma"], False)):
            h_att = mm(a, skew(ref))
            h = [[1.0 if (with_bias and row == j) else 0.0 for j in range(3)] + h_att[row] + [0.0] * 3
                 for row in range(3)]
            ph = mm(cov, transpose(h))
            s = mm(h, ph)
            for i in range(3):
                s[i][i] += sigma ** 2
            gain = mm(ph, inverse(s))
            ikh = [[(1.0 if i == j else 0.0) - x for j, x in enumerate(row)] for i, row in enumerate(mm(gain, h))]
            cov = mm(mm(ikh, cov), transpose(ikh))  # Joseph form: P stays positive
            krk = mm(gain, transpose(gain))
            cov = [[cov[i][j] + sigma ** 2 * krk[i][j] for j in range(n)] for i in range(n)]
        if at60 is None and t >= 60.0 - 1e-9:
            at60 = math.degrees(math.sqrt(cov[5][5]))
    if at60 is not None:
        print(f"heading_sigma_60s_deg: {at60:.6f}")
    print(f"heading_sigma_deg: {math.degrees(math.sqrt(cov[5][5])):.6f}")
    print("bias_sigma_nT: " + " ".join(f"{math.sqrt(cov[i][i]):.3f}" for i in range(3)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
