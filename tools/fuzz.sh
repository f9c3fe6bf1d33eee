#!/bin/sh
# Run each libFuzzer harness in BUILD/fuzz for SECONDS: first over the committed regression
# inputs (test/fuzz/regressions/NAME/*, every one a crash found once), then fuzzing from the
# committed corpus (test/fuzz/corpus/NAME, read only) into a working corpus under BUILD/fuzz.
# Prints "pass  fuzz NAME: N runs" or "FAIL  fuzz NAME: ..." and exits 1 on any finding;
# a finding's input is kept as BUILD/fuzz/artifacts/NAME-crash-*: add it to the regressions.
# With DOC (make fuzz: doc/reliability.md), a run without a finding writes each harness's count into
# DOC's fuzzing table (tools/fuzz_table.py): the counts vary with the machine and with what a call costs.
# Usage: tools/fuzz.sh BUILD_DIR SECONDS [DOC]
set -u
build=$1
seconds=$2
doc=${3:-}
status=0
counts=$(mktemp)
trap 'rm -f "$counts"' EXIT
mkdir -p "$build/fuzz/artifacts"
for bin in "$build"/fuzz/fuzz_*; do
    [ -x "$bin" ] || continue
    name=$(basename "$bin")
    work="$build/fuzz/corpus/$name"
    mkdir -p "$work"
    log="$build/fuzz/$name.log"
    if [ -d "test/fuzz/regressions/$name" ] && [ -n "$(ls "test/fuzz/regressions/$name")" ]; then
        if ! "$bin" "test/fuzz/regressions/$name"/* > "$log.regress" 2>&1; then
            echo "FAIL  fuzz $name: a regression input fails again (see $log.regress)"
            status=1
            continue
        fi
    fi
    if "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$build/fuzz/artifacts/$name-" "$work" "test/fuzz/corpus/$name" > "$log" 2>&1; then
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
        echo "pass  fuzz $name: ${runs:-?} runs in ${seconds} s, no finding"
        echo "$name ${runs:-0}" >> "$counts"
    else
        echo "FAIL  fuzz $name: finding (see $log and $build/fuzz/artifacts/)"
        grep -m 5 -E 'ERROR|SUMMARY|runtime error|deadly signal' "$log" | sed 's/^/      /'
        status=1
    fi
done
if [ $status -eq 0 ] && [ -n "$doc" ]; then
    python3 tools/fuzz_table.py "$doc" "$seconds" "$counts" || status=1
fi
exit $status
