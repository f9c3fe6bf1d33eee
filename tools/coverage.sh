#!/bin/sh
# The flight library's structural coverage: runs the coverage build's tests (BUILD/cov/test/*,
# compiled with --coverage -O0), then gcovr over src/ only. Writes BUILD/cov/coverage.txt (per
# file: lines and branches, and the lines not run) and prints two lines:
#   coverage lines: P% (covered/total)
#   coverage branches: P% (covered/total)
# Exits 1 when a test fails or a figure is below its floor (LINE_FLOOR, BRANCH_FLOOR: the figures
# this revision reaches, so that coverage never falls unnoticed; doc/reliability.md names what
# is not covered, and why).
# Usage: tools/coverage.sh BUILD_DIR TEST...
set -u
build=$1
shift
LINE_FLOOR=${LINE_FLOOR:-100.0}
BRANCH_FLOOR=${BRANCH_FLOOR:-97.5}
find "$build/cov" -name '*.gcda' -delete
status=0
for t in "$@"; do
    if ! "$build/cov/test/$t" > "$build/cov/$t.log" 2>&1; then
        echo "FAIL  coverage: $t failed (see $build/cov/$t.log)"
        status=1
    fi
done
gcovr --root . --filter 'src/' --object-directory "$build/cov" --exclude-unreachable-branches \
    --txt "$build/cov/coverage.txt" > /dev/null 2>&1 || status=1
gcovr --root . --filter 'src/' --object-directory "$build/cov" --exclude-unreachable-branches \
    --txt "$build/cov/branches.txt" --branches > /dev/null 2>&1 || status=1
figure() { # FILE: "P% (covered/total)" from gcovr's TOTAL line
    awk '/^TOTAL/ { printf "%.1f%% (%d/%d)", 100 * $3 / $2, $3, $2 }' "$1"
}
lines=$(figure "$build/cov/coverage.txt")
branches=$(figure "$build/cov/branches.txt")
echo "coverage lines: $lines"
echo "coverage branches: $branches"
below() { # "P% ..." FLOOR: whether P < FLOOR
    awk -v p="${1%%%*}" -v f="$2" 'BEGIN { exit !(p + 0 < f + 0) }'
}
# doc/reliability.md names every line with an untaken branch, and no other
if ! python3 tools/coverage_doc.py "$build"; then
    echo "FAIL  coverage: doc/reliability.md's list of the untaken branches, or the coverage it or the README quotes, is not this revision's"
    status=1
fi
if below "$lines" "$LINE_FLOOR" || below "$branches" "$BRANCH_FLOOR"; then
    echo "FAIL  coverage below its floor (lines $LINE_FLOOR%, branches $BRANCH_FLOOR%)"
    status=1
fi
exit $status
