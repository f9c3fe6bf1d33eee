#!/bin/sh
# `make sim`: run every scenario in sim/scenarios with build/bin/adcs-sim, write the
# CSV logs, summaries and PNG plots under OUT (default out/), print a summary table.
# Usage: tools/sim_suite.sh BUILD_DIR [OUT_DIR]
# Exit status: 1 when a scenario could not run or a plot failed (the message is printed), else 0.
set -u
bin=$1/bin/adcs-sim
out=${2:-out}
mkdir -p "$out"
status=0
table="$out/summary_table.txt"
awk -v header=1 -f tools/summary_row.awk /dev/null > "$table"
for scn in sim/scenarios/*.scn; do
    name=$(basename "$scn" .scn)
    if ! "$bin" --scenario "$scn" --out "$out" > "$out/$name.log" 2>&1; then
        echo "sim: $name failed:" >&2
        cat "$out/$name.log" >&2
        status=1
        continue
    fi
    # a campaign's runs overlaid and its histograms; a single run's four figures
    if [ -f "$out/${name}_runs.csv" ]; then
        tools/plot_sim.sh --campaign "$out/${name}_runs.csv" || status=1
    else
        tools/plot_sim.sh "$out/$name.csv" || status=1
    fi
    awk -v n="$name" -f tools/summary_row.awk "$out/$name.summary" >> "$table"
done
# the bias table of the calibration scenarios, as the paper prints it
cat "$table"
for name in mag_calibration mag_calibration_noise; do
    [ -f "$out/$name.summary" ] && { echo; echo "$name:"; sed -n '/^bias estimation error/,$p' "$out/$name.summary"; }
done
echo
echo "sim: logs, summaries and plots in $out/"
exit $status
