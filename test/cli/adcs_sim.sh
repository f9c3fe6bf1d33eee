#!/bin/sh
# cases: 17 (the gate fails the stage on fewer: tools/gate.sh)
# Command-line tests of build/bin/adcs-sim: --help, bad options and scenarios
# (exit 2, file:line and the reason), a run's CSV and summary, --set/--seed/--duration.
# Usage: test/cli/adcs_sim.sh BUILD_DIR
# Prints "pass NAME" or "FAIL NAME: why" per case.
set -u
bin=$(cd "$1" && pwd)/bin/adcs-sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  adcs-sim $1"; }
bad() { echo "FAIL  adcs-sim $1: $2"; }

# --help is true: exit 0, the options, and every key the scenarios use
if "$bin" --help > "$tmp/help" 2>&1 && grep -q -- '--scenario FILE' "$tmp/help" && grep -q -- '--set key=value' "$tmp/help"; then
    missing=$(sed -n 's/^\([a-z_0-9]*\) *=.*/\1/p' sim/scenarios/*.scn | sort -u | while read -r k; do
        grep -q "^  $k " "$tmp/help" || echo "$k"; done)
    if [ -z "$missing" ]; then ok help; else bad help "keys not documented: $missing"; fi
else
    bad help "see $tmp/help"
fi

"$bin" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q -- '--scenario FILE is required' "$tmp/err"; then ok no-scenario; else bad no-scenario "exit $rc"; fi

"$bin" --scenario sim/scenarios/maneuver.scn --frobnicate 1 > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q 'unknown option --frobnicate' "$tmp/err"; then ok bad-option; else bad bad-option "exit $rc"; fi

printf 'name = x\nduration_s = 10\nwheel_rpm = 3\n' > "$tmp/bad.scn"
"$bin" --scenario "$tmp/bad.scn" --out "$tmp/o" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q "bad.scn:3: wheel_rpm: unknown key" "$tmp/err" && [ ! -e "$tmp/o/x.csv" ]; then
    ok bad-scenario-file-line; else bad bad-scenario-file-line "exit $rc: $(cat "$tmp/err")"; fi

"$bin" --scenario sim/scenarios/maneuver.scn --set tilt_limit_deg=0 --out "$tmp/o" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q 'tilt_limit_deg' "$tmp/err"; then ok bad-set; else bad bad-set "exit $rc"; fi

# a short run: CSV (header + one row per control step) and summary, same as printed
"$bin" --scenario sim/scenarios/maneuver.scn --out "$tmp/o" --duration 3 --seed 7 --set name=short > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 0 ] && [ "$(wc -l < "$tmp/o/short.csv")" -eq 32 ] && head -n 1 "$tmp/o/short.csv" | grep -q '^time_s,roll_deg,' &&
    cmp -s "$tmp/out" "$tmp/o/short.summary" && grep -q '^settle_time_s: ' "$tmp/out" &&
    grep -q '^max_wheel_rpm: ' "$tmp/out" && grep -q '^rms_att_err_est_deg: ' "$tmp/out"; then
    ok run-writes-csv-and-summary; else bad run-writes-csv-and-summary "exit $rc: $(cat "$tmp/err")"; fi

# every row has every column of the header, and the header is doc/csv.md's
if awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit !(n == 35 && !bad && NR > 1) }' "$tmp/o/short.csv" &&
    [ "$(head -n 1 "$tmp/o/short.csv" | tr ',' '\n')" = "$(sed -n 's/^| `\([a-z_A-Z0-9]*\)` |.*/\1/p' doc/csv.md)" ]; then
    ok csv-columns; else bad csv-columns "$(head -n 1 "$tmp/o/short.csv")"; fi

# the same seed, the same log; another seed, another log
"$bin" --scenario sim/scenarios/maneuver.scn --out "$tmp/p" --duration 3 --seed 7 --set name=short > /dev/null 2>&1
"$bin" --scenario sim/scenarios/maneuver.scn --out "$tmp/q" --duration 3 --seed 8 --set name=short > /dev/null 2>&1
if cmp -s "$tmp/o/short.csv" "$tmp/p/short.csv" && ! cmp -s "$tmp/o/short.csv" "$tmp/q/short.csv"; then
    ok seeded; else bad seeded "logs do not follow the seed"; fi

# a directory as the scenario is a read error (it read as an empty file: the defaults ran, exit 0)
"$bin" --scenario "$tmp" --out "$tmp/d" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -ne 0 ] && grep -q ':1: Is a directory' "$tmp/err" && [ ! -e "$tmp/d" ]; then
    ok scenario-is-a-directory; else bad scenario-is-a-directory "exit $rc: $(cat "$tmp/err")"; fi

# an --out path too long for the names written under it is refused whole, nothing written
long="$tmp/$(printf 'a%.0s' $(seq 1 1000))"
"$bin" --scenario sim/scenarios/maneuver.scn --out "$long" --duration 1 > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q -- '--out: .* is longer than 1008 characters' "$tmp/err" && [ ! -e "$long" ]; then
    ok out-path-too-long; else bad out-path-too-long "exit $rc: $(head -c 200 "$tmp/err")"; fi

# --help states each key's default and range
if grep -A1 '^  duration_s ' "$tmp/help" | grep -q '\[default 90; range 0.1 .. 86400\]'; then
    ok help-defaults-and-ranges; else bad help-defaults-and-ranges "$(grep -A1 '^  duration_s ' "$tmp/help")"; fi

# --print-config: a scenario file that loads to the configuration in effect, overrides included; the run
# from it is the run from the file and the overrides, summary for summary
printf 'event = 120 fault mag_off 10\nevent = 125 fault gyro_stuck y 2.5\n' > "$tmp/more.scn"
cat sim/scenarios/faults.scn "$tmp/more.scn" > "$tmp/faults.scn"
"$bin" --scenario "$tmp/faults.scn" --seed 4 --set "estimator = mekf" --duration 140 --print-config > "$tmp/dump.scn" 2> "$tmp/err"
"$bin" --scenario "$tmp/dump.scn" --print-config > "$tmp/dump2.scn" 2>> "$tmp/err"
"$bin" --scenario "$tmp/faults.scn" --seed 4 --set "estimator = mekf" --duration 140 --no-csv --out "$tmp/c1" > /dev/null 2>> "$tmp/err"
"$bin" --scenario "$tmp/dump.scn" --no-csv --out "$tmp/c2" > /dev/null 2>> "$tmp/err"
# (the summaries differ in their overrides line only: the dump has them in its configuration)
if grep -q '^estimator = mekf$' "$tmp/dump.scn" && grep -q '^seed = 4$' "$tmp/dump.scn" && grep -q '^event = ' "$tmp/dump.scn" &&
    cmp -s "$tmp/dump.scn" "$tmp/dump2.scn" &&
    [ "$(grep -v '^overrides:' "$tmp/c1/faults.summary")" = "$(grep -v '^overrides:' "$tmp/c2/faults.summary")" ]; then
    ok print-config-loads-to-the-same-run; else bad print-config-loads-to-the-same-run "$(cat "$tmp/err") $(diff "$tmp/c1/faults.summary" "$tmp/c2/faults.summary" | head -n 4)"; fi

# the summary records the version, the seed, the overrides and the events
if grep -q '^version: [0-9]*\.[0-9]*\.[0-9]*$' "$tmp/c1/faults.summary" && grep -q '^seed: 4$' "$tmp/c1/faults.summary" &&
    grep -q "^overrides: --seed '4' --set 'estimator = mekf' --duration '140'$" "$tmp/c1/faults.summary" &&
    grep -q '^overrides: none$' "$tmp/c2/faults.summary" &&
    grep -q '^event: 120.00 fault mag_off 10$' "$tmp/c1/faults.summary" &&
    grep -q '^event: 125.00 fault gyro_stuck y 2.5$' "$tmp/c1/faults.summary"; then
    ok summary-records-version-seed-events; else bad summary-records-version-seed-events "$(head -n 4 "$tmp/c1/faults.summary")"; fi

# did you mean: a misspelt key, a misspelt option
"$bin" --scenario maneuver --set estimatr=mekf > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q 'estimatr: unknown key; did you mean estimator?' "$tmp/err"; then
    ok did-you-mean-key; else bad did-you-mean-key "exit $rc: $(cat "$tmp/err")"; fi
"$bin" --scenaro maneuver > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q 'unknown option --scenaro; did you mean --scenario?' "$tmp/err"; then
    ok did-you-mean-option; else bad did-you-mean-option "exit $rc: $(cat "$tmp/err")"; fi

# --scenario NAME finds the shipped scenario, from any working directory; nested --out is created
( cd "$tmp" && "$bin" --scenario maneuver --duration 1 --out a/b/c > /dev/null 2> "$tmp/err" )
rc=$?
if [ $rc -eq 0 ] && [ -s "$tmp/a/b/c/maneuver.summary" ]; then ok scenario-by-name-nested-out; else
    bad scenario-by-name-nested-out "exit $rc: $(cat "$tmp/err")"; fi

# an --out below a file: the reason
: > "$tmp/plain"
"$bin" --scenario maneuver --duration 1 --out "$tmp/plain/x" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'cannot create .*plain/x: Not a directory' "$tmp/err"; then ok out-below-a-file; else
    bad out-below-a-file "exit $rc: $(cat "$tmp/err")"; fi
