#!/bin/sh
# cases: 4 (the gate fails the stage on fewer: tools/gate.sh)
# tools/doc_figures.py, the check that the docs' figures are current: a doc whose figure is the
# command's passes; one whose figure differs, or whose text is gone, fails naming the doc, the text, what
# it says and what was measured; a command that does not give the key fails.
# Usage: test/cli/doc_figures.sh BUILD_DIR
set -u
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  doc-figures $1"; }
bad() { echo "FAIL  doc-figures $1: $2"; }
cmd='$BUILD/bin/adcs-sim --scenario maneuver --duration 20 --no-csv --out $OUT'
rms=$("$build/bin/adcs-sim" --scenario maneuver --duration 20 --no-csv --out "$tmp/run" | sed -n 's/^rms_att_err_est_deg: //p')
printf 'The run holds\nits estimate to %.2f°\nRMS.\n' "$rms" > "$tmp/good.page"
printf 'The run holds its estimate to 9.99° RMS.\n' > "$tmp/stale.page"
for d in good stale; do
    printf '%s || its estimate to {}° RMS || %s || rms_att_err_est_deg || {:.2f}\n' "$tmp/$d.page" "$cmd" > "$tmp/$d.txt"
done
printf '%s || its estimate to {}° RMS || %s || no_such_key || {:.2f}\n' "$tmp/good.page" "$cmd" > "$tmp/nokey.txt"
printf '%s || holds it to {}° || %s || rms_att_err_est_deg || {:.2f}\n' "$tmp/good.page" "$cmd" > "$tmp/gone.txt"

if python3 tools/doc_figures.py "$build" "$tmp/good.txt" > "$tmp/out" 2>&1; then ok current; else bad current "$(cat "$tmp/out")"; fi
python3 tools/doc_figures.py "$build" "$tmp/stale.txt" > "$tmp/out" 2>&1
rc=$?
if [ $rc -eq 1 ] && grep -q "says 9.99, measured now $(printf '%.2f' "$rms")" "$tmp/out"; then ok stale-figure-named; else
    bad stale-figure-named "exit $rc: $(cat "$tmp/out")"; fi
python3 tools/doc_figures.py "$build" "$tmp/gone.txt" > "$tmp/out" 2>&1
rc=$?
if [ $rc -eq 1 ] && grep -q "no longer has 'holds it to {}°'" "$tmp/out"; then ok text-gone; else bad text-gone "exit $rc: $(cat "$tmp/out")"; fi
python3 tools/doc_figures.py "$build" "$tmp/nokey.txt" > "$tmp/out" 2>&1
rc=$?
if [ $rc -eq 1 ] && grep -q "gave no no_such_key" "$tmp/out"; then ok command-without-the-key; else
    bad command-without-the-key "exit $rc: $(cat "$tmp/out")"; fi
