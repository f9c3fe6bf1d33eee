#!/bin/sh
# The body of `make test`: every stage in order, each announced by a one-line
# header, each counted; the last line is "N passed, M failed" summed over all
# of them, and the exit status is non-zero on any failure.
#
# A CMocka program counts its test cases (a program that dies before its
# summary, or runs fewer cases than its source lists, counts as one failure
# more); every other check counts as one. A stage that skips is counted as
# skipped and fails the gate (ADCS_ALLOW_SKIP=1 lets it pass, reported).
# Stages go on after a failure, so that one run reports everything.
set -u
MAKE=${MAKE:-make}
JOBS=${JOBS:-2}
BUILD=${BUILD:-build}
LOG=$BUILD/gate
# nothing in the tests falls back to LCM's multicast by accident: the multi-process
# tests name their udpm:// URL, inside a network namespace of their own
export LCM_DEFAULT_URL=memq://
mkdir -p "$LOG"
passed=0
failed=0
skipped=0

stage() { echo "==== $1"; }
CASES= # a counted stage's stated cases (the CLI scripts'), empty for none

# check NAME COMMAND...: run it, count it, show its output only on failure
check() {
    name=$1
    shift
    if "$@" > "$LOG/$name.log" 2>&1; then
        passed=$((passed + 1))
        echo "pass  $name"
    else
        failed=$((failed + 1))
        echo "FAIL  $name"
        tail -n 40 "$LOG/$name.log" | sed 's/^/      /'
    fi
}

# cmocka PROGRAM: run one CMocka program, its summary (stderr) sent to stdout; it must run every case its
# source lists (test/NAME.c's cmocka_unit_test entries): fewer is a failure, not a smaller pass
cmocka() {
    prog=$1
    name=$(basename "$(dirname "$(dirname "$prog")")")_$(basename "$prog")
    src=test/$(basename "$prog").c
    want=$(grep -c '^ *cmocka_unit_test' "$src" 2>/dev/null)
    "$prog" > "$LOG/$name.log" 2>&1
    rc=$?
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$LOG/$name.log" | tail -n 1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$LOG/$name.log" | tail -n 1)
    p=${p:-0}
    f=${f:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1 # died before its summary (a sanitizer report, a crash)
    fi
    if [ -n "$want" ] && [ "$want" -gt 0 ] && [ $((p + f)) -lt "$want" ] && [ "$f" -eq 0 ]; then
        f=1 # ran fewer cases than its source lists
        echo "      $prog ran $((p + f - 1)) of the $want cases in $src" >> "$LOG/$name.log"
    fi
    passed=$((passed + p))
    failed=$((failed + f))
    if [ "$f" -eq 0 ]; then
        echo "pass  $prog: $p passed"
    else
        echo "FAIL  $prog: $p passed, $f failed"
        grep -v '^\[ RUN      \]\|^\[       OK \]' "$LOG/$name.log" | tail -n 60 | sed 's/^/      /'
    fi
}

# counted NAME PASS_RE FAIL_RE COMMAND...: a command whose output lines are its cases. A line "skip ..."
# means the stage did not run: it is counted as skipped, and a skipped stage fails the gate unless
# ADCS_ALLOW_SKIP=1 (make test as CI runs it skips nothing). A stage with no case that passed, and none
# that failed, is a failure too: it proved nothing.
counted() {
    name=$1
    pass_re=$2
    fail_re=$3
    shift 3
    "$@" > "$LOG/$name.log" 2>&1
    rc=$?
    p=$(grep -cE "$pass_re" "$LOG/$name.log")
    f=$(grep -cE "$fail_re" "$LOG/$name.log")
    if grep -q '^skip ' "$LOG/$name.log"; then
        skipped=$((skipped + 1))
        echo "SKIP  $name: $(grep '^skip ' "$LOG/$name.log" | head -n 1 | sed 's/^skip *//')"
        passed=$((passed + p))
        return
    fi
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1 # failed before any case ran
    fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then
        f=1 # no case ran
        echo "      no case of $name ran" >> "$LOG/$name.log"
    fi
    if [ -n "${CASES:-}" ] && [ $((p + f)) -lt "$CASES" ]; then
        echo "      $name ran $((p + f)) of its $CASES cases" >> "$LOG/$name.log"
        f=$((f + 1))
    fi
    passed=$((passed + p))
    failed=$((failed + f))
    if [ "$f" -eq 0 ]; then
        echo "pass  $name: $p passed"
    else
        echo "FAIL  $name: $p passed, $f failed"
        grep -E "$fail_re" "$LOG/$name.log" | head -n 20 | sed 's/^/      /'
        tail -n 20 "$LOG/$name.log" | sed 's/^/      /'
    fi
}

stage "unit tests (host, strict warnings as errors)"
check build "$MAKE" -s -j"$JOBS" all
check symcheck "$MAKE" -s symcheck
check igrf-table-regenerated "$MAKE" -s igrf-check
for t in "$BUILD"/test/test_*; do
    [ -x "$t" ] && cmocka "$t"
done
for t in test/cli/*.sh; do
    # each script states its cases ("# cases: N"): fewer that passed or failed is a failure of the stage
    CASES=$(sed -n 's/^# cases: \([0-9]*\).*/\1/p' "$t" | head -n 1)
    counted "cli-$(basename "$t" .sh)" "^pass " "^FAIL " sh "$t" "$BUILD"
    CASES=
done

stage "mutation (each mutant of test/mutants/mutants.txt's fast set planted alone: its tests must fail)"
counted mutants "^killed " "^SURVIVED |^STALE |^NO BUILD |^mutate: " sh tools/mutate.sh "$BUILD" fast

stage "sanitizers (AddressSanitizer + UndefinedBehaviorSanitizer; libFuzzer harnesses)"
check asan-build "$MAKE" -s -j"$JOBS" asan-tests
for t in "$BUILD"/asan/test/test_*; do
    [ -x "$t" ] && cmocka "$t"
done

stage "coverage (the flight library's lines and branches under the host tests, gcovr)"
check coverage "$MAKE" -s -j"$JOBS" coverage
grep '^coverage ' "$LOG/coverage.log" | sed 's/^/      /'

# the libFuzzer harnesses, briefly (make fuzz runs them for longer)
counted fuzz "^pass  fuzz " "^FAIL  fuzz " "$MAKE" -s fuzz FUZZ_SECONDS=6 FUZZ_DOC=

stage "static analysis (cppcheck MISRA C:2012, clang-tidy-14, the API reference with doxygen, the links)"
check cppcheck-misra "$MAKE" -s cppcheck
check clang-tidy "$MAKE" -s tidy
check proof-eva "$MAKE" -s proof # Frama-C EVA: no alarm beyond test/proof/alarms.txt (doc/proof.md)
check api-reference "$MAKE" -s doc
check links "$MAKE" -s links
check docs-current "$MAKE" -s docs-check
check doc-figures-current "$MAKE" -s figures-check # test/doc_figures.txt: each figure measured again

stage "cross build (Cortex-M7, Cortex-M4F: library, OBC link image, stack bounds; the documented figures)"
check cross-build "$MAKE" -s -j"$JOBS" cross
check size-and-stack "$MAKE" -s size
check performance-figures-current "$MAKE" -s bench-check # doc/performance.md's counts and sizes, measured again

stage "target tests (QEMU mps2-an500 Cortex-M7, mps2-an386 Cortex-M4)"
counted target-test "^check .* pass$|^target .*: pass$" "^check .* fail$|^target .*: FAIL" "$MAKE" -s target-test
grep '^target \|^selfcheck' "$LOG/target-test.log" | sed 's/^/      /'

if [ "$skipped" -gt 0 ]; then
    echo "$skipped stages skipped (they did not run: see SKIP above)"
    if [ "${ADCS_ALLOW_SKIP:-0}" != 1 ]; then
        failed=$((failed + skipped))
    fi
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
