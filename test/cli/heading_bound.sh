#!/bin/sh
# cases: 6 (the gate fails the stage on fewer: tools/gate.sh)
# tools/heading_bound.py, the Cramer-Rao bound of a night run's heading: a table held still and level
# leaves the heading to the bias's prior, the maneuver's turn makes it observable; a noisier
# magnetometer or gyro raises the bound; a noise-free magnetometer has no bound; a one-run Monte Carlo is
# bounded on that run's log (not its table of runs); --help and a missing argument answer as the help says.
# Usage: test/cli/heading_bound.sh BUILD_DIR
set -u
build=$1
ok() { echo "pass  heading-bound $1"; }
bad() { echo "FAIL  heading-bound $1: $2"; }
sigma() { python3 tools/heading_bound.py "$build" "$@" 2>&1 | sed -n 's/^heading_sigma_60s_deg: //p'; }
# above: a > b (and both numbers)
above() { awk -v a="$1" -v b="$2" 'BEGIN { exit !((a + 0 == a) && (b + 0 == b) && (a > b)) }'; }

still=$(sigma --scenario mag_calibration_noise)
turn=$(sigma --scenario maneuver --seed 1)
if above "$still" 10 && above 1 "$turn"; then ok "turn-makes-it-observable"; else
    bad "turn-makes-it-observable" "held level ${still}°, the maneuver ${turn}° (expected > 10 and < 1)"; fi
polar="--scenario maneuver --set site_lat_deg=-77.85 --set site_lon_deg=166.67 --set start_utc=2024-06-21T12:00:00 --seed 1"
base=$(sigma $polar)
noisy=$(sigma $polar --set mag_noise_nT=400)
if above "$noisy" "$base"; then ok "noisier-magnetometer"; else bad "noisier-magnetometer" "400 nT ${noisy}°, 200 nT ${base}°"; fi
walk=$(sigma --gyro-arw 1e-3 $polar)
if above "$walk" "$base"; then ok "noisier-gyro"; else bad "noisier-gyro" "ARW 1e-3 ${walk}°, default ${base}°"; fi
mc=$(sigma --scenario monte_carlo --runs 1 --seed 1)
if above 1 "$mc"; then ok "one-run-monte-carlo"; else bad "one-run-monte-carlo" "got '$mc' (expected a bound < 1 deg)"; fi
python3 tools/heading_bound.py "$build" --scenario mag_calibration > /dev/null 2>&1
rc=$?
if [ $rc -eq 2 ]; then ok "noise-free-refused"; else bad "noise-free-refused" "exit $rc"; fi
help=$(python3 tools/heading_bound.py --help)
hrc=$?
python3 tools/heading_bound.py > /dev/null 2>&1
rc=$?
if [ $hrc -eq 0 ] && printf '%s\n' "$help" | grep -q '^Usage: heading_bound.py BUILD_DIR' && [ $rc -eq 2 ]; then
    ok "help-and-usage"; else bad "help-and-usage" "--help exit $hrc, without arguments exit $rc"; fi
