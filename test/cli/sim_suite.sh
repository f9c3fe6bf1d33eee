#!/bin/sh
# cases: 6 (the gate fails the stage on fewer: tools/gate.sh)
# make sim's suite (tools/sim_suite.sh) into a temporary directory: it exits 0, leaves no empty file
# and no file named by an unmatched pattern, draws each single run's four figures and a campaign's
# two; the plotter refuses a missing or empty CSV (exit 1, nothing written).
# Usage: test/cli/sim_suite.sh BUILD_DIR
set -u
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  sim-suite $1"; }
bad() { echo "FAIL  sim-suite $1: $2"; }

if sh tools/sim_suite.sh "$build" "$tmp/out" > "$tmp/log" 2>&1; then ok runs; else bad runs "$(tail -n 5 "$tmp/log")"; fi
empty=$(find "$tmp/out" -type f -size 0 | sed "s|^$tmp/out/||")
if [ -z "$empty" ]; then ok no-empty-file; else bad no-empty-file "$empty"; fi
junk=$(ls "$tmp/out" | grep '[][*?]')
if [ -z "$junk" ]; then ok no-pattern-named-file; else bad no-pattern-named-file "$junk"; fi
missing=""
for scn in sim/scenarios/*.scn; do
    name=$(basename "$scn" .scn)
    if [ -f "$tmp/out/${name}_runs.csv" ]; then
        figures="runs histograms"
    else
        figures="attitude wheels errors bias"
    fi
    for f in $figures; do
        [ -s "$tmp/out/${name}_$f.png" ] || missing="$missing ${name}_$f.png"
    done
done
if [ -z "$missing" ]; then ok every-figure; else bad every-figure "missing:$missing"; fi
if grep -q '^maneuver ' "$tmp/out/summary_table.txt"; then ok summary-table; else bad summary-table "no maneuver row"; fi

: > "$tmp/empty.csv"
if sh tools/plot_sim.sh "$tmp/empty.csv" "$tmp/none.csv" > "$tmp/p.log" 2>&1; then
    bad plot-refuses-missing "exit 0"
elif grep -q 'empty.csv: missing or empty' "$tmp/p.log" && grep -q 'none.csv: missing or empty' "$tmp/p.log" &&
    [ -z "$(ls "$tmp" | grep png)" ]; then
    ok plot-refuses-missing
else
    bad plot-refuses-missing "$(cat "$tmp/p.log")"
fi
