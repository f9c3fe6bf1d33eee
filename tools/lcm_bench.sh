#!/bin/sh
# The LCM link's speed: the 90-s maneuver through sim/lab/hil-run in lockstep over
# udpm://239.255.76.67:7667?ttl=0 on loopback, inside a network namespace of its
# own (unshare -n: nothing leaves the machine), 5 times. Per run, adcs-table
# reports the control-step round trip (sensor sample published to actuator command
# received) and the run's wall time. The aims: under 1 ms median, and the
# maneuver at least 100x faster than real time.
# Usage: tools/lcm_bench.sh BUILD_DIR
set -eu
build=$1
NETNS_SKIP="lcm: not measured: unshare -n is not permitted here"
NETNS_FAIL="lcm: not measured: loopback multicast could not be set up"
. tools/netns.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for i in 1 2 3 4 5; do
    sim/lab/hil-run --bin "$build/bin" --scenario sim/scenarios/maneuver.scn --out "$tmp" \
        --lcm-url 'udpm://239.255.76.67:7667?ttl=0' > "$tmp/run$i.out"
    rtt=$(sed -n 's/^lockstep_rtt_us_p50_p90_max: \([0-9.]*\) \([0-9.]*\) .*/\1 \2/p' "$tmp/run$i.out")
    wall=$(sed -n 's/^node_wall_s: \([0-9.]*\)/\1/p' "$tmp/run$i.out")
    echo "$rtt W $wall"
done > "$tmp/all"
# per run: "p50 p90 W wall"; the median run of each figure
sort -n -k1 "$tmp/all" | awk '{ v[NR] = $1 } END { printf "%s ", v[3] }' > "$tmp/med"
sort -n -k2 "$tmp/all" | awk '{ v[NR] = $2 } END { printf "%s ", v[3] }' >> "$tmp/med"
sort -n -k4 "$tmp/all" | awk '{ v[NR] = $4 } END { printf "%s %s\n", v[1], v[3] }' >> "$tmp/med"
awk '{
    printf "lcm lockstep round trip over udpm loopback: median of 5 runs p50 %.1f us, p90 %.1f us\n", $1, $2
    printf "lcm lockstep maneuver (90 s simulated, 901 steps): best %.3f s (%.0fx real time), median %.3f s (%.0fx)\n", $3, 90 / $3, $4, 90 / $4
}' "$tmp/med"
