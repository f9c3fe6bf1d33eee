#!/bin/sh
# cases: 6 (the gate fails the stage on fewer: tools/gate.sh)
# The MISRA gate's filter (tools/misra_filter.py): the recorded deviations pass by their
# shape, and a real rule 9.3, 8.7 or 19.2 violation still fails the gate.
# Usage: test/cli/misra_filter.sh BUILD_DIR
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  misra-filter $1"; }
bad() { echo "FAIL  misra-filter $1: $2"; }
fix=test/cli/misra
run_cppcheck() { # SOURCE OUT
    cppcheck --std=c99 --language=c --enable=warning,style --quiet --suppress=missingIncludeSystem \
        --addon=tools/misra.json --platform=unix64 -I$fix/inc \
        --template='{file}:{line}:{column}: {severity}: {message} [{id}]' "$1" 2> "$2"
}

# the clean fixture: cppcheck reports both shapes, the filter lets them through
run_cppcheck "$fix/ok/fix_ok.c" "$tmp/ok.txt"
if grep -q 'misra-c2012-9.3' "$tmp/ok.txt" && grep -q 'misra-c2012-8.7' "$tmp/ok.txt" &&
    grep -q 'fix.h:.*misra-c2012-19.2' "$tmp/ok.txt"; then
    ok cppcheck-reports-the-shapes; else bad cppcheck-reports-the-shapes "$(cat "$tmp/ok.txt")"; fi
if python3 tools/misra_filter.py --api $fix/inc "$tmp/ok.txt" > "$tmp/ok.out" 2>&1 &&
    grep -q 'D-01 1, D-02 1, D-03 [1-9] .*, 0 refused' "$tmp/ok.out"; then
    ok deviations-pass; else bad deviations-pass "$(cat "$tmp/ok.out")"; fi

# the fixture with real violations: both refused by name, exit 1
run_cppcheck "$fix/bad/fix_bad.c" "$tmp/bad.txt"
python3 tools/misra_filter.py --api $fix/inc "$tmp/bad.txt" > "$tmp/bad.out" 2>&1
rc=$?
if [ $rc -eq 1 ] && grep -q 'fix_bad.c:14:.*misra-c2012-9.3' "$tmp/bad.out"; then
    ok real-9.3-fails; else bad real-9.3-fails "exit $rc: $(cat "$tmp/bad.out")"; fi
if [ $rc -eq 1 ] && grep -q 'fix_bad.c:7:.*misra-c2012-8.7' "$tmp/bad.out"; then
    ok real-8.7-fails; else bad real-8.7-fails "exit $rc: $(cat "$tmp/bad.out")"; fi
if [ $rc -eq 1 ] && grep -q 'fix_bad.c:.*misra-c2012-19.2' "$tmp/bad.out"; then
    ok real-19.2-fails; else bad real-19.2-fails "exit $rc: $(cat "$tmp/bad.out")"; fi

# a line that is not a finding (an addon that failed) is refused too
printf 'Bailing out from analysis: the addon failed\n' > "$tmp/junk.txt"
if ! python3 tools/misra_filter.py --api $fix/inc "$tmp/junk.txt" > "$tmp/junk.out" 2>&1; then
    ok tool-error-fails; else bad tool-error-fails "$(cat "$tmp/junk.out")"; fi
