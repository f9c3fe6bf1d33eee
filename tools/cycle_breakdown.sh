#!/bin/sh
# Where one estimator cycle of adcs_step goes: callgrind over adcs-bench's adcs_step loop (N calls of a
# full cycle, the SVD-aided EKF in POINT), each function's own instructions summed by the source file it
# is in (a flight module, libm, the rest), per call. Prints one line per file, the largest first:
#   cycle: FILE INSTRUCTIONS
# Deterministic under make's BENCH_ENV (glibc's libm pinned), so make test checks it (tools/perf_report.py).
# Usage: tools/cycle_breakdown.sh BUILD_DIR
set -eu
bin=$1/bin/adcs-bench
calls=200
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
command -v valgrind > /dev/null 2>&1 || { echo "cycle_breakdown: needs valgrind" >&2; exit 1; }
valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" --toggle-collect=bench_adcs_step \
    "$bin" --run bench_adcs_step "$calls" > /dev/null 2>&1
# callgrind_annotate's self costs: "  1,234 (5.67%)  FILE:FUNCTION [OBJECT]"
callgrind_annotate --inclusive=no --threshold=100 "$tmp/cg" | awk -v calls="$calls" '
    /^ *[0-9,]+ \([ 0-9.]+%\) +[^ ]+:/ {
        n = $1; gsub(",", "", n)
        where = $0; sub(/^ *[0-9,]+ \([ 0-9.]+%\) +/, "", where); sub(/:.*/, "", where)
        if (where ~ /^src\//) { file = where; sub(/^src\//, "", file) }
        else if (where ~ /math|libm/) file = "libm"
        else file = "other (the loop, libc)"
        cost[file] += n
    }
    END { for (f in cost) printf "%d\t%s\n", cost[f] / calls + 0.5, f }' | sort -rn | awk -F'\t' '{ printf "cycle: %s %s\n", $2, $1 }'
