#!/bin/sh
# cases: 23 (the gate fails the stage on fewer: tools/gate.sh)
# Multi-process tests of the LCM nodes over udpm://239.255.76.67:7667?ttl=0, only
# inside a fresh network namespace that has nothing but loopback (unshare -n): the
# machine's own interfaces never see a packet. Skipped, with a message, where
# unshare is not permitted.
#   - sim/lab/hil-run in lockstep: the CSV and summary are adcs-sim's, byte for byte;
#     its LCM log converts (adcs-log2csv) to the same CSV; the round trip is reported
#   - free-running table and OBC at 20x real time, with adcs-ground: an accepted
#     command; a replayed seq and an out-of-range value rejected with their reasons
#     (exit 1); another key's ground believes no telemetry (exit 3); the live view
#     (watch); no OBC (exit 3); a second table run flown by the same OBC, after a
#     ground command of seq 9e15, with every one of its commands accepted; the OBC
#     idles after its table has gone
# Usage: test/cli/hil_run.sh BUILD_DIR
set -u
build=$1
NETNS_SKIP="skip  hil-run: unshare -n is not permitted here; the multi-process LCM tests did not run"
NETNS_FAIL="FAIL  hil-run netns: loopback multicast could not be set up"
. tools/netns.sh
url='udpm://239.255.76.67:7667?ttl=0'
export LCM_DEFAULT_URL="$url" # inside the namespace only
bin=$build/bin
tmp=$(mktemp -d)
pids=
trap 'for p in $pids; do kill $p 2>/dev/null; done; rm -rf "$tmp"' EXIT
ok() { echo "pass  hil-run $1"; }
bad() { echo "FAIL  hil-run $1: $2"; }

# ---- lockstep: the distributed run is the in-process run
# BALANCE over the link: the mode command, and the fine masses' targets in the actuator message
# (the first move comes before 40 s), equal to the in-process run byte for byte
"$bin/adcs-sim" --scenario sim/scenarios/auto_balance.scn --set duration_s=40 --out "$tmp/bsim" > /dev/null
if timeout 120 sim/lab/hil-run --scenario sim/scenarios/auto_balance.scn --set duration_s=40 --out "$tmp/bhil" \
    --lcm-url "$url" > "$tmp/bhil.out" 2> "$tmp/bhil.err" &&
    cmp -s "$tmp/bsim/auto_balance.csv" "$tmp/bhil/auto_balance.csv" && grep -q '^commands_rejected: 0$' "$tmp/bhil.out"; then
    ok lockstep-balance-identical
else
    bad lockstep-balance-identical "$(tail -2 "$tmp/bhil.err") $(cmp "$tmp/bsim/auto_balance.csv" "$tmp/bhil/auto_balance.csv" 2>&1)"
fi
# an override whose value holds spaces reaches both nodes whole (it was split into words)
"$bin/adcs-sim" --scenario sim/scenarios/maneuver.scn --set duration_s=20 --set "event=10 target 10 -5 20" \
    --out "$tmp/ssim" > /dev/null
if timeout 120 sim/lab/hil-run --scenario sim/scenarios/maneuver.scn --set duration_s=20 \
    --set "event=10 target 10 -5 20" --out "$tmp/shil" --lcm-url "$url" > /dev/null 2> "$tmp/shil.err" &&
    cmp -s "$tmp/ssim/maneuver.csv" "$tmp/shil/maneuver.csv"; then
    ok set-value-with-spaces
else
    bad set-value-with-spaces "$(tail -2 "$tmp/shil.err")"
fi
"$bin/adcs-sim" --scenario sim/scenarios/maneuver.scn --out "$tmp/sim" > /dev/null
"$bin/adcs-ground" keygen "$tmp/key" > /dev/null
"$bin/adcs-ground" keygen "$tmp/other" > /dev/null
if timeout 120 sim/lab/hil-run --scenario sim/scenarios/maneuver.scn --out "$tmp/hil" --lcm-url "$url" \
    --key "$tmp/key" --log "$tmp/run.lcmlog" > "$tmp/hil.out" 2> "$tmp/hil.err"; then
    if cmp -s "$tmp/sim/maneuver.csv" "$tmp/hil/maneuver.csv" && cmp -s "$tmp/sim/maneuver.summary" "$tmp/hil/maneuver.summary"; then
        ok lockstep-csv-identical
    else
        bad lockstep-csv-identical "$(cmp "$tmp/sim/maneuver.csv" "$tmp/hil/maneuver.csv")"
    fi
    if grep -q '^lockstep_rtt_us_p50_p90_max: [0-9.]* ' "$tmp/hil.out" && grep -q '^commands_rejected: 0$' "$tmp/hil.out"; then
        ok lockstep-round-trip-reported
    else
        bad lockstep-round-trip-reported "$(tail -3 "$tmp/hil.out")"
    fi
    if "$bin/adcs-log2csv" --key "$tmp/key" "$tmp/run.lcmlog" "$tmp/log.csv" 2> /dev/null &&
        cmp -s "$tmp/log.csv" "$tmp/sim/maneuver.csv"; then
        ok log-to-csv-identical
    else
        bad log-to-csv-identical "the CSV from the log differs"
    fi
    # with another key nothing of the log is believed
    "$bin/adcs-log2csv" --key "$tmp/other" "$tmp/run.lcmlog" "$tmp/log2.csv" 2> "$tmp/l2.err"
    rc=$?
    if [ $rc -eq 1 ] && grep -q '^adcs-log2csv: 0 rows; [0-9]* messages refused: they do not verify' "$tmp/l2.err"; then
        ok log-other-key-refused; else bad log-other-key-refused "exit $rc: $(cat "$tmp/l2.err")"; fi
else
    bad lockstep "hil-run failed: $(cat "$tmp/hil.err")"
fi

# ---- free-running at 20x with the ground station
"$bin/adcs-obc" --key "$tmp/key" --speed 20 --scenario sim/scenarios/maneuver.scn 2> "$tmp/obc.err" &
pids="$pids $!"
obc=$!
"$bin/adcs-table" --key "$tmp/key" --speed 20 --scenario sim/scenarios/maneuver.scn --set duration_s=60 \
    --out "$tmp/free" --log "$tmp/free.lcmlog" > "$tmp/free.out" 2> "$tmp/free.err" &
table=$!
pids="$pids $table"
sleep 0.5
g() { timeout 10 "$bin/adcs-ground" "$@" > "$tmp/g.out" 2>&1; echo $?; }
g --key "$tmp/key" --prefix FOREIGN --timeout 0.2 mode point > /dev/null # another run's channel on the bus

rc=$(g --key "$tmp/key" mode rate_damp)
if [ "$rc" -eq 0 ] && grep -q '^accepted: seq' "$tmp/g.out"; then ok ground-accepted; else bad ground-accepted "exit $rc: $(cat "$tmp/g.out")"; fi
rc=$(g --key "$tmp/key" --seq 5 mode point)
if [ "$rc" -eq 1 ] && grep -q 'replayed or old sequence number' "$tmp/g.out"; then ok ground-replayed; else bad ground-replayed "exit $rc: $(cat "$tmp/g.out")"; fi
rc=$(g --key "$tmp/key" target 0 120 0)
if [ "$rc" -eq 1 ] && grep -q 'Euler angles out of range' "$tmp/g.out"; then ok ground-out-of-range; else bad ground-out-of-range "exit $rc: $(cat "$tmp/g.out")"; fi
rc=$(g --key "$tmp/key" mode point)
if [ "$rc" -eq 0 ]; then ok ground-accepted-again; else bad ground-accepted-again "exit $rc: $(cat "$tmp/g.out")"; fi
# another key: no telemetry verifies, so the ground has no session to command and sends nothing
# (a forged "accepted" was reported as accepted). After the table is back in POINT: the wait lasts
# the whole timeout, and a table left in RATE_DAMP at 30 deg touches down.
rc=$(g --key "$tmp/other" --timeout 0.5 mode point)
if [ "$rc" -eq 3 ] && grep -q 'no telemetry that verifies with this key.*some that does not' "$tmp/g.out"; then
    ok ground-wrong-key; else bad ground-wrong-key "exit $rc: $(cat "$tmp/g.out")"; fi
rc=$(g --key "$tmp/key" watch 5)
rows=$(grep -c '^ *[0-9]' "$tmp/g.out")
if [ "$rc" -eq 0 ] && [ "$rows" -eq 5 ] && grep -q 'mode' "$tmp/g.out" && grep -q ' point ' "$tmp/g.out"; then
    ok ground-watch; else bad ground-watch "exit $rc, $rows rows: $(cat "$tmp/g.out")"; fi
# on a terminal the live view, redrawn in place: every part of it there (script gives watch a terminal)
timeout 10 script -qec "$bin/adcs-ground --key $tmp/key watch 5" /dev/null > "$tmp/live.out" 2>&1
if grep -q "$(printf '\033\[H')" "$tmp/live.out" && grep -q '^time .* UTC   elapsed' "$tmp/live.out" &&
    grep -q '^mode      point' "$tmp/live.out" && grep -q 'pointing error [0-9.]* deg' "$tmp/live.out" &&
    grep -q '^wheels .* RPM   limit 9240 RPM' "$tmp/live.out" && grep -q '^health .*gyro_ok' "$tmp/live.out" &&
    grep -q '^link      commands passed' "$tmp/live.out" && grep -q '^notice' "$tmp/live.out"; then
    ok ground-watch-live-view; else bad ground-watch-live-view "$(tr -d '\033' < "$tmp/live.out" | head -n 16)"; fi
# an option after the command: said so
rc=$(g --key "$tmp/key" watch --every 10 2)
if [ "$rc" -eq 2 ] && grep -q -- '--every after the command watch: options come before it' "$tmp/g.out"; then
    ok ground-options-before-the-command; else bad ground-options-before-the-command "exit $rc: $(cat "$tmp/g.out")"; fi
rc=$(g --key "$tmp/key" wach 2)
if [ "$rc" -eq 2 ] && grep -q 'unknown command wach; did you mean watch?' "$tmp/g.out"; then
    ok ground-did-you-mean; else bad ground-did-you-mean "exit $rc: $(cat "$tmp/g.out")"; fi
rc=$(g --key "$tmp/key" --prefix NOBODY --timeout 0.5 mode point)
if [ "$rc" -eq 3 ] && grep -q 'no telemetry that verifies' "$tmp/g.out"; then ok ground-no-obc; else bad ground-no-obc "exit $rc"; fi
rc=$(g mode point)
if [ "$rc" -eq 2 ] && grep -q -- '--key FILE is needed' "$tmp/g.out"; then ok ground-needs-key; else bad ground-needs-key "exit $rc"; fi

if wait "$table"; then
    if grep -q '^actuators_missed: ' "$tmp/free.out" && [ "$(wc -l < "$tmp/free/maneuver.csv")" -eq 602 ]; then
        ok free-running-run; else bad free-running-run "$(tail -5 "$tmp/free.out") rows $(wc -l < "$tmp/free/maneuver.csv")"; fi
    # the ground's acknowledgements (three of them refusals) on the same channel are not the table's
    sent=$(sed -n 's/^commands_sent: //p' "$tmp/free.out")
    acked=$(sed -n 's/^commands_acked: //p' "$tmp/free.out")
    if [ -n "$sent" ] && [ "$sent" -ge 1 ] && [ "$acked" = "$sent" ] && grep -q '^commands_rejected: 0$' "$tmp/free.out"; then
        ok table-counts-its-own-acks; else bad table-counts-its-own-acks "$(grep '^commands' "$tmp/free.out")"; fi
    # its log holds its own channels, not another run's
    if grep -q -a 'ADCS_SENSORS' "$tmp/free.lcmlog" && ! grep -q -a 'FOREIGN_' "$tmp/free.lcmlog"; then
        ok table-log-own-channels; else bad table-log-own-channels "FOREIGN_ in the log"; fi
else
    bad free-running-run "the table failed: $(cat "$tmp/free.err")"
fi
# the same OBC, still running, flies a second table run: a ground command of seq 9e15 in the first
# run does not lock the second run's commands out, and its samples are not "late" (each run is a
# session of its own; they were, and its commands "replayed", until the OBC restarted)
rc=$(g --key "$tmp/key" --seq 9000000000000000 mode point)
if [ "$rc" -eq 2 ] || [ "$rc" -eq 3 ]; then bad ground-seq-far-ahead "exit $rc: $(cat "$tmp/g.out")"; fi
"$bin/adcs-table" --key "$tmp/key" --speed 20 --scenario sim/scenarios/maneuver.scn --set duration_s=20 \
    --no-csv --out "$tmp/free2" > "$tmp/free2.out" 2> "$tmp/free2.err"
rc=$?
missed=$(sed -n 's/^actuators_missed: //p' "$tmp/free2.out")
if [ $rc -eq 0 ] && grep -q '^commands_rejected: 0$' "$tmp/free2.out" && [ -n "$missed" ] && [ "$missed" -lt 20 ] &&
    [ "$(sed -n 's/^commands_acked: //p' "$tmp/free2.out")" = "$(sed -n 's/^commands_sent: //p' "$tmp/free2.out")" ]; then
    ok second-run-same-obc; else bad second-run-same-obc "exit $rc: $(tail -4 "$tmp/free2.out") $(tail -2 "$tmp/free2.err")"; fi
# its table gone, the OBC idles within 2 s: it refuses commands, and says so
sleep 2.5
rc=$(g --key "$tmp/key" --timeout 1 mode point)
if [ "$rc" -eq 3 ] && grep -q 'the OBC idles' "$tmp/g.out"; then ok obc-idles; else bad obc-idles "exit $rc: $(cat "$tmp/g.out")"; fi
kill "$obc" 2>/dev/null
wait "$obc" 2>/dev/null
if grep -q 'commands passed [1-9].*replayed 1, malformed 0' "$tmp/obc.err"; then ok obc-counters; else bad obc-counters "$(tail -1 "$tmp/obc.err")"; fi
