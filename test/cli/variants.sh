#!/bin/sh
# cases: 4 (the gate fails the stage on fewer: tools/gate.sh)
# tools/variants.py, the maneuver at seeded random sites, dates and targets: every variant is counted
# once per estimator (passed, failed at a dip pole or failed elsewhere), the same seed gives the same
# report, the Monte Carlo's form runs too, and --help and bad arguments answer as the help says.
# Usage: test/cli/variants.sh BUILD_DIR
set -u
build=$1
ok() { echo "pass  variants $1"; }
bad() { echo "FAIL  variants $1: $2"; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

python3 tools/variants.py "$build" 4 7 > "$tmp/a" 2>&1
rc=$?
# each estimator: pass + fail_dip_pole + fail_elsewhere = 4, and one failed line per failure
if [ $rc -eq 0 ] && awk -F': ' '
    /^(svd_ekf|mekf)_pass: / { split($2, v, " "); e = $1; sub(/_pass$/, "", e); n[e] += v[1]; if (v[3] != 4) bad = 1 }
    /^(svd_ekf|mekf)_fail_(dip_pole|elsewhere): / { e = $1; sub(/_fail_.*$/, "", e); n[e] += $2; f[e] += $2 }
    /^failed [0-9]+ / { e = $3; sub(/:$/, "", e); lines[e]++ }
    END { exit !(!bad && n["svd_ekf"] == 4 && n["mekf"] == 4 && lines["svd_ekf"] + 0 == f["svd_ekf"] + 0 &&
                 lines["mekf"] + 0 == f["mekf"] + 0) }' "$tmp/a"; then ok "every-run-counted"
else bad "every-run-counted" "exit $rc: $(tail -n 12 "$tmp/a" | tr '\n' ' ')"; fi
python3 tools/variants.py "$build" 4 7 > "$tmp/b" 2>&1
if cmp -s "$tmp/a" "$tmp/b"; then ok "seeded"; else bad "seeded" "two runs of seed 7 differ"; fi
python3 tools/variants.py --scenario monte_carlo "$build" 2 7 > "$tmp/c" 2>&1
rc=$?
if [ $rc -eq 0 ] && grep -q '^mekf_pass: [0-9] of 2$' "$tmp/c" && grep -q '^touchdowns: [0-9]*$' "$tmp/c"; then
    ok "monte-carlo-form"; else bad "monte-carlo-form" "exit $rc: $(tail -n 3 "$tmp/c" | tr '\n' ' ')"; fi
help=$(python3 tools/variants.py --help)
hrc=$?
python3 tools/variants.py > /dev/null 2>&1
rc=$?
python3 tools/variants.py --scenario soak "$build" > /dev/null 2>&1
src=$?
if [ $hrc -eq 0 ] && printf '%s\n' "$help" | grep -q '^Usage: tools/variants.py \[--scenario maneuver|monte_carlo\]' &&
    [ $rc -eq 2 ] && [ $src -eq 2 ]; then ok "help-and-usage"
else bad "help-and-usage" "--help exit $hrc, without arguments exit $rc, --scenario soak exit $src"; fi
