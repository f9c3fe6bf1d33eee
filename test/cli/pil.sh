#!/bin/sh
# cases: 12 (the gate fails the stage on fewer: tools/gate.sh)
# Processor in the loop: adcs-pil flies the simulated table with the Cortex-M7 image (build/m7/pil.elf,
# doc/examples/obc_main.c over the UART HAL) under QEMU, and is compared with the in-process run.
#   fast (make test): 30 s of the maneuver, 60 s of faults and 40 s of auto_balance (its first mass move
#     and the masses' commands through the image): every step's figures within 1e-9 of the in-process
#     run's (relative to each figure's range), the CSV equal to adcs-sim's to its printed digits, no frame
#     dropped, the M7's instructions per step reported; the same image over a serial line (--serial, a
#     pseudo-terminal of an emulator started by hand); a missing image, one that does not speak the
#     protocol, a missing emulator and a bad --baud, each refused with its reason
#   full (make pil): the whole maneuver and faults; the first 600 steps within 1e-9, and the largest
#     difference no more than 100 times the in-process run's own under a one-ulp change of its initial
#     wheel speed (doc/pil.md: the closed loop amplifies any difference, the image's libm's included)
# Usage: test/cli/pil.sh BUILD_DIR [full]
set -u
build=$1
mode=${2:-fast}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  pil $1"; }
bad() { echo "FAIL  pil $1: $2"; }
image=$build/m7/pil.elf
pil="$build/bin/adcs-pil --image $image"

if make -s BUILD="$build" "$build/bin/adcs-pil" "$image" "$build/m7/selfcheck.elf" > "$tmp/make.log" 2>&1; then ok built; else
    bad built "$(tail -n 5 "$tmp/make.log")"; exit 0; fi

field() { sed -n "s/^$2: \([^ ]*\).*/\1/p" "$1"; }
# NAME SCENARIO SECONDS: the PIL run against the in-process one
run_pair() {
    name=$1; scn=$2; secs=$3
    if timeout 600 $pil --scenario "$scn" --duration "$secs" --compare --out "$tmp/$name" > "$tmp/$name.out" 2> "$tmp/$name.err" &&
        "$build/bin/adcs-sim" --scenario "$scn" --duration "$secs" --out "$tmp/$name.sim" > /dev/null 2>&1; then
        return 0
    fi
    bad "$name" "$(tail -n 3 "$tmp/$name.err")"
    return 1
}
steps_within() { # NAME: every step within 1e-9, no frame dropped, the CSV agrees to its digits
    name=$1; scn=$2
    first=$(field "$tmp/$name.out" pil_vs_in_process_first_step_beyond_1e-9)
    if [ "$first" = "-1" ] && grep -q '^pil_frames_dropped_image_host: 0 0$' "$tmp/$name.out" &&
        python3 tools/pil_compare.py "$tmp/$name/$scn.csv" "$tmp/$name.sim/$scn.csv" 1e-4 > "$tmp/$name.cmp"; then
        ok "$name-every-step-within-1e-9"; else
        bad "$name-every-step-within-1e-9" "first beyond: $first; $(grep '^pil_' "$tmp/$name.out" | tr '\n' ' ') $(cat "$tmp/$name.cmp")"; fi
}

if [ "$mode" = full ]; then
    for pair in maneuver:90 faults:300; do
        scn=${pair%%:*}; secs=${pair#*:}
        run_pair "$scn-full" "$scn" "$secs" || continue
        out=$tmp/$scn-full.out
        first=$(field "$out" pil_vs_in_process_first_step_beyond_1e-9)
        pil_max=$(field "$out" pil_vs_in_process_max_rel)
        ulp_max=$(field "$out" in_process_vs_one_ulp_max_rel)
        grep '^pil_' "$out" | sed "s/^/      $scn: /"
        grep '^in_process_' "$out" | sed "s/^/      $scn: /"
        if { [ "$first" = "-1" ] || [ "$first" -ge 600 ]; } &&
            awk -v p="$pil_max" -v u="$ulp_max" 'BEGIN { exit !(p <= 1e-9 || p <= 100 * u) }'; then
            ok "$scn-full-run-as-close-as-the-loop-allows"; else
            bad "$scn-full-run-as-close-as-the-loop-allows" "first beyond 1e-9 at $first; max $pil_max against one ulp's $ulp_max"; fi
    done
    exit 0
fi

run_pair maneuver maneuver 30 && steps_within maneuver maneuver
run_pair faults faults 60 && steps_within faults faults
run_pair balance auto_balance 40 && steps_within balance auto_balance
# the balance run moved the masses through the image: its CoM residual is the in-process run's, and
# below the initial offset
ci=$(field "$tmp/balance/auto_balance.summary" com_initial_um)
cr=$(field "$tmp/balance/auto_balance.summary" com_residual_um)
cr_sim=$(field "$tmp/balance.sim/auto_balance.summary" com_residual_um)
if [ -n "$cr" ] && [ "$cr" = "$cr_sim" ] && awk -v i="$ci" -v r="$cr" 'BEGIN { exit !(r < i - 5) }'; then
    ok "balance-masses-moved-through-the-image-$ci-to-$cr-um"; else
    bad balance-masses-moved-through-the-image "initial $ci, residual $cr, in-process $cr_sim"; fi
# the M7's cost per step: an estimator cycle costs more than a control-only step, both within reason
med=$(sed -n 's/^pil_m7_instructions_per_step_median_max: \([0-9]*\) \([0-9]*\)$/\1/p' "$tmp/maneuver.out")
max=$(sed -n 's/^pil_m7_instructions_per_step_median_max: \([0-9]*\) \([0-9]*\)$/\2/p' "$tmp/maneuver.out")
if [ -n "$med" ] && [ -n "$max" ] && [ "$med" -gt 1000 ] && [ "$max" -gt $((med * 5)) ] && [ "$max" -lt 5000000 ]; then
    ok "m7-instructions-per-step-$med-median-$max-worst"; else bad m7-instructions-per-step "median $med, worst $max"; fi

# a board on a serial line: the same image under an emulator started by hand with its UART on a
# pseudo-terminal, driven through --serial; the STOP at the end ends the emulator with status 0
timeout 120 qemu-system-arm -M mps2-an500 -display none -monitor none -nic none -serial pty -icount shift=0 \
    -semihosting-config enable=on,target=native -kernel "$image" > "$tmp/qemu.out" 2> "$tmp/qemu.err" &
qpid=$!
pts=
for i in 1 2 3 4 5 6 7 8 9 10; do
    pts=$(sed -n 's/.*redirected to \(\/dev\/pts\/[0-9]*\).*/\1/p' "$tmp/qemu.out" "$tmp/qemu.err" | head -n 1)
    [ -n "$pts" ] && break
    sleep 0.5
done
if [ -n "$pts" ] && $pil --serial "$pts" --scenario maneuver --duration 10 --compare --out "$tmp/serial" > "$tmp/serial.out" 2>&1 &&
    wait $qpid && [ "$(field "$tmp/serial.out" pil_vs_in_process_first_step_beyond_1e-9)" = "-1" ]; then
    ok serial-line-pty; else kill $qpid 2>/dev/null; bad serial-line-pty "pty '$pts': $(tail -n 3 "$tmp/serial.out")"; fi
$pil --serial /dev/null --baud 12345 --scenario maneuver > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q -- '--baud 12345: not one of the speeds' "$tmp/err"; then ok bad-baud; else bad bad-baud "exit $rc: $(cat "$tmp/err")"; fi

# refusals, each with its reason
$pil --scenario maneuver --duration 1 --image "$tmp/none.elf" --out "$tmp/x" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'none.elf: No such file' "$tmp/err"; then ok missing-image; else bad missing-image "exit $rc: $(cat "$tmp/err")"; fi
# the self-check image runs and exits without a word of the protocol
$pil --scenario maneuver --duration 1 --image "$build/m7/selfcheck.elf" --timeout 20 --out "$tmp/x" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'did not say HELLO' "$tmp/err"; then ok image-without-the-protocol; else bad image-without-the-protocol "exit $rc: $(cat "$tmp/err")"; fi
$pil --scenario maneuver --duration 1 --qemu "$tmp/no-qemu" --out "$tmp/x" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'cannot run .*no-qemu' "$tmp/err"; then ok missing-emulator; else bad missing-emulator "exit $rc: $(cat "$tmp/err")"; fi
$pil --bogus > /dev/null 2>&1
rc=$?
if $pil --help | grep -q -- '--compare' && [ $rc -eq 2 ]; then ok help-and-bad-option; else
    bad help-and-bad-option "no --compare in --help, or --bogus not refused with 2 (exit $rc)"; fi
