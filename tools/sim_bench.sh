#!/bin/sh
# The simulator's speed: the maneuver scenario (100 Hz RK4 dynamics, 10 Hz control,
# 1 Hz estimator, CSV at the control rate) for one simulated hour, timed 5 times
# (best and median wall time: this machine is shared and noisy) and, with valgrind,
# its deterministic instruction count. The aim: under 0.18 s, 20,000x real time.
# Usage: tools/sim_bench.sh BUILD_DIR [--instructions]   (--instructions: the count alone, no timing)
set -eu
bin=$1/bin/adcs-sim
only_count=${2:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ "$only_count" != "--instructions" ]; then
    times=""
    for i in 1 2 3 4 5; do
        s=$(date +%s.%N)
        "$bin" --scenario sim/scenarios/maneuver.scn --duration 3600 --out "$tmp" > /dev/null
        e=$(date +%s.%N)
        times="$times $(echo "$e $s" | awk '{printf "%.4f", $1 - $2}')"
    done
    echo "$times" | tr ' ' '\n' | grep . | sort -n | awk '
        { t[NR] = $1 }
        END { printf "adcs-sim maneuver, 3600 s simulated with CSV: best %.3f s (%.0fx real time), median %.3f s (%.0fx)\n",
                     t[1], 3600 / t[1], t[3], 3600 / t[3] }'
fi
if command -v valgrind >/dev/null 2>&1; then
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$bin" --scenario sim/scenarios/maneuver.scn \
        --duration 3600 --out "$tmp" > /dev/null 2>&1
    awk '/^summary:/ { printf "adcs-sim maneuver, 3600 s simulated: %.3g instructions (%.0f per control step)\n", $2, $2 / 36001 }' "$tmp/cg"
elif [ "$only_count" = "--instructions" ]; then
    echo "sim_bench: --instructions needs valgrind" >&2
    exit 1
fi
