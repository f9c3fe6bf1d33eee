#!/bin/sh
# cases: 35 (the gate fails the stage on fewer: tools/gate.sh)
# Command-line tests of the LCM programs that need no network: --help (exit 0, the options it
# documents), bad options and values (exit 2 and the reason), key files (keygen writes 64 hex
# digits with mode 0600 and never over a file; a bad key file is refused by name), and
# adcs-log2csv on a missing log. Nothing here opens an LCM instance.
# Usage: test/cli/lcm_nodes.sh BUILD_DIR
# Prints "pass NAME" or "FAIL NAME: why" per case.
set -u
bin=$1/bin
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  lcm-nodes $1"; }
bad() { echo "FAIL  lcm-nodes $1: $2"; }

# --help is true: each program's help names the options its parser takes
for p in adcs-table:--lockstep:--speed:--timeout:--log:--key:--lcm-url:--prefix \
         adcs-obc:--lockstep:--speed:--key:--lcm-url:--prefix:--scenario \
         adcs-ground:--key:--lcm-url:--prefix:--timeout:--seq:--id:--every:keygen:watch \
         adcs-log2csv:--prefix:--key; do
    prog=${p%%:*}
    if "$bin/$prog" --help > "$tmp/help" 2>&1; then
        missing=$(echo "${p#*:}" | tr ':' '\n' | while read -r o; do grep -q -- "$o" "$tmp/help" || echo "$o"; done)
        if [ -z "$missing" ]; then ok "$prog-help"; else bad "$prog-help" "not documented: $missing"; fi
    else
        bad "$prog-help" "exit $?"
    fi
done
if sim/lab/hil-run --help | grep -q -- '--scenario FILE --out DIR'; then ok hil-run-help; else bad hil-run-help "usage line"; fi

expect2() { # NAME PATTERN COMMAND...: exit 2 with PATTERN on stderr or stdout
    name=$1
    pat=$2
    shift 2
    "$@" > "$tmp/out" 2>&1
    rc=$?
    if [ $rc -eq 2 ] && grep -q -- "$pat" "$tmp/out"; then ok "$name"; else bad "$name" "exit $rc: $(head -2 "$tmp/out")"; fi
}
expect2 table-no-scenario '--scenario FILE is required' "$bin/adcs-table"
expect2 table-bad-option 'unknown option --frob' "$bin/adcs-table" --scenario sim/scenarios/maneuver.scn --frob 1
expect2 table-bad-speed '--speed 0: a number in \[0.001, 1e6\]' "$bin/adcs-table" --scenario sim/scenarios/maneuver.scn --speed 0
expect2 table-speed-too-slow '--speed 1e-9: a number in \[0.001, 1e6\]' "$bin/adcs-table" --scenario sim/scenarios/maneuver.scn --speed 1e-9
printf 'keep\n' > "$tmp/x"
expect2 table-log-url-options "--log $tmp/x?mode=a: a path without '?'" "$bin/adcs-table" --scenario sim/scenarios/maneuver.scn --log "$tmp/x?mode=a"
if [ "$(cat "$tmp/x")" = keep ]; then ok table-log-file-kept; else bad table-log-file-kept "the file was truncated"; fi
expect2 table-monte-carlo 'runs in adcs-sim only' "$bin/adcs-table" --scenario sim/scenarios/monte_carlo.scn
expect2 obc-bad-speed 'a number in \[0.001, 1e6\]' "$bin/adcs-obc" --speed -1
expect2 obc-bad-set 'tilt_limit_deg' "$bin/adcs-obc" --set tilt_limit_deg=0
expect2 ground-no-command 'a command is needed' "$bin/adcs-ground"
expect2 ground-bad-mode 'not one of standby, rate_damp, point' "$bin/adcs-ground" --key /dev/null mode safe
# every message of the link is signed: no node runs without the key (an OBC without one stepped on
# any sample at all, and the ground believed any telemetry)
expect2 obc-needs-key '--key FILE is required' "$bin/adcs-obc" --speed 20
expect2 table-needs-key '--key FILE is required' "$bin/adcs-table" --scenario sim/scenarios/maneuver.scn
expect2 ground-watch-needs-key '--key FILE is needed' "$bin/adcs-ground" watch 3
expect2 log2csv-needs-key '--key FILE, a LOG' "$bin/adcs-log2csv" "$tmp/none.lcmlog"
expect2 ground-seq-zero '--seq 0: out of range' "$bin/adcs-ground" --seq 0 mode point
expect2 ground-bad-number "'x' is not a number" "$bin/adcs-ground" target 1 x 3
expect2 ground-bad-seq '--seq -3: out of range' "$bin/adcs-ground" --seq -3 mode point
expect2 ground-timeout-beyond-an-int '--timeout 3e6: out of range' "$bin/adcs-ground" --timeout 3e6 mode point
expect2 hil-run-log-needs-key '--log needs --key' sim/lab/hil-run --scenario sim/scenarios/maneuver.scn --out "$tmp/h" --log "$tmp/l"
expect2 hil-run-memq 'in-process only' sim/lab/hil-run --scenario sim/scenarios/maneuver.scn --out "$tmp/h" --lcm-url memq://

# key files
if "$bin/adcs-ground" keygen "$tmp/k" > /dev/null && [ "$(stat -c %a "$tmp/k")" = 600 ] &&
    grep -qxE '[0-9a-f]{64}' "$tmp/k"; then ok keygen; else bad keygen "$(ls -l "$tmp/k" 2>&1)"; fi
cp "$tmp/k" "$tmp/k.before"
expect2 keygen-no-overwrite 'File exists' "$bin/adcs-ground" keygen "$tmp/k"
if cmp -s "$tmp/k" "$tmp/k.before"; then ok keygen-file-kept; else bad keygen-file-kept "the key changed"; fi
printf '0123' > "$tmp/short"
chmod 600 "$tmp/short"
expect2 obc-short-key 'exactly 64 hexadecimal digits' "$bin/adcs-obc" --key "$tmp/short"
printf '%064d\n' 0 | sed 's/0$/g/' > "$tmp/nothex"
chmod 600 "$tmp/nothex"
expect2 ground-nothex-key 'not a hexadecimal digit' "$bin/adcs-ground" --key "$tmp/nothex" mode point
# a key open to others is refused (it was taken silently); a FIFO as the key is refused at once
# (both nodes hung on it, waiting for a writer)
cp "$tmp/k" "$tmp/k644"
chmod 644 "$tmp/k644"
expect2 key-open-to-others 'open to others (mode 644): chmod 600' "$bin/adcs-ground" --key "$tmp/k644" mode point
mkfifo "$tmp/fifo"
expect2 key-is-a-fifo 'not a regular file' timeout 10 "$bin/adcs-obc" --key "$tmp/fifo"
expect2 table-missing-key 'No such file' "$bin/adcs-table" --scenario sim/scenarios/maneuver.scn --key "$tmp/none"

"$bin/adcs-log2csv" --key "$tmp/k" "$tmp/none.lcmlog" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'cannot read' "$tmp/err"; then ok log2csv-missing; else bad log2csv-missing "exit $rc"; fi
