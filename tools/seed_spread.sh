#!/bin/sh
# A figure's spread over seeds: runs adcs-sim once per seed 1..N with the arguments given, reads KEY from
# each summary, and prints one line per seed ("seed S: VALUE") and then
#   min: VALUE
#   max: VALUE
#   above: COUNT      (the runs whose VALUE is above LIMIT)
# Usage: tools/seed_spread.sh BUILD_DIR N KEY LIMIT ADCS_SIM_ARGUMENTS...   (e.g. in test/doc_figures.txt)
set -eu
if [ $# -lt 4 ] || [ "$1" = --help ]; then
    sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
    [ "${1:-}" = --help ] && exit 0
    exit 2
fi
build=$1
n=$2
key=$3
limit=$4
shift 4
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
s=1
while [ "$s" -le "$n" ]; do
    v=$("$build/bin/adcs-sim" "$@" --no-csv --out "$out" --seed "$s" | sed -n "s/^$key: \([^ ]*\).*/\1/p")
    [ -n "$v" ] || { echo "seed_spread: seed $s gave no $key" >&2; exit 1; }
    echo "seed $s: $v"
    s=$((s + 1))
done | awk -v limit="$limit" '{ print; v = $3 + 0; if (NR == 1 || v < lo) lo = v; if (NR == 1 || v > hi) hi = v; if (v > limit) k++ }
    END { printf "min: %s\nmax: %s\nabove: %d\n", lo, hi, k }'
