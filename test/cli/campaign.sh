#!/bin/sh
# cases: 8 (the gate fails the stage on fewer: tools/gate.sh)
# A Monte Carlo campaign in shards: 12 runs of monte_carlo.scn (30 s each) in one process, and as four
# shards of 3 run by GNU parallel and merged; the merge's summary and runs table are the one process's,
# byte for byte; a merge refuses missing runs, runs twice, another campaign's shard, a file that is not a
# shard and a truncated one. Usage: test/cli/campaign.sh BUILD_DIR
set -u
bin=$(cd "$1" && pwd)/bin/adcs-sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  campaign $1"; }
bad() { echo "FAIL  campaign $1: $2"; }
common="--scenario monte_carlo --duration 30"

"$bin" $common --runs 12 --out "$tmp/one" > /dev/null 2> "$tmp/err" || bad one-process "$(cat "$tmp/err")"
if ! command -v parallel > /dev/null 2>&1; then
    bad gnu-parallel "GNU parallel is not installed (tools/deps.sh installs it)"
    exit 0
fi
# shellcheck disable=SC2086
if parallel --will-cite -j 2 "$bin" $common --runs 3 --first-run {} --shard "$tmp/shard_{}.bin" ::: 0 3 6 9 \
    > "$tmp/par.out" 2> "$tmp/err" && [ "$(grep -c 'written to' "$tmp/par.out")" -eq 4 ]; then
    ok shards-through-gnu-parallel; else bad shards-through-gnu-parallel "$(cat "$tmp/err")"; fi
"$bin" --merge --out "$tmp/merged" "$tmp"/shard_*.bin > "$tmp/merge.out" 2> "$tmp/err"
rc=$?
# (the summaries differ in their overrides line only: the merge's says where it came from)
if [ $rc -eq 0 ] && grep -q '^overrides: (merged from 4 shards)$' "$tmp/merged/monte_carlo.summary" &&
    [ "$(grep -v '^overrides:' "$tmp/one/monte_carlo.summary")" = "$(grep -v '^overrides:' "$tmp/merged/monte_carlo.summary")" ] &&
    cmp -s "$tmp/one/monte_carlo_runs.csv" "$tmp/merged/monte_carlo_runs.csv" && grep -q '^mc_runs: 12$' "$tmp/merge.out"; then
    ok merge-equals-one-process; else
    bad merge-equals-one-process "exit $rc: $(cat "$tmp/err") $(diff "$tmp/one/monte_carlo.summary" "$tmp/merged/monte_carlo.summary" | head -n 6)"; fi

expect_refused() { # NAME PATTERN SHARD...
    name=$1
    pattern=$2
    shift 2
    "$bin" --merge --out "$tmp/no" "$@" > /dev/null 2> "$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && grep -q "$pattern" "$tmp/err" && [ ! -e "$tmp/no" ]; then ok "$name"; else
        bad "$name" "exit $rc: $(cat "$tmp/err")"; fi
}
expect_refused merge-refuses-missing-runs 'runs are missing' "$tmp/shard_0.bin" "$tmp/shard_6.bin" "$tmp/shard_9.bin"
expect_refused merge-refuses-runs-twice 'two shards hold the same runs' "$tmp"/shard_*.bin "$tmp/shard_3.bin"
"$bin" $common --runs 3 --first-run 3 --seed 99 --shard "$tmp/other.bin" > /dev/null 2>&1
expect_refused merge-refuses-another-campaign 'shards of different campaigns' "$tmp/shard_0.bin" "$tmp/other.bin"
printf 'run,seed\n' > "$tmp/not.bin"
expect_refused merge-refuses-a-non-shard 'not a shard of adcs-sim' "$tmp/not.bin"
head -c 4000 "$tmp/shard_3.bin" > "$tmp/cut.bin"
expect_refused merge-refuses-a-truncated-shard 'truncated' "$tmp/shard_0.bin" "$tmp/cut.bin"
"$bin" $common --runs 3 --first-run 3 > /dev/null 2> "$tmp/err"
if [ $? -eq 2 ] && grep -q 'needs --shard FILE' "$tmp/err"; then ok first-run-needs-shard; else bad first-run-needs-shard "$(cat "$tmp/err")"; fi
