#!/bin/sh
# cases: 8 (the gate fails the stage on fewer: tools/gate.sh)
# The README's commands, in its order, as written, on a fresh clone of this repository's HEAD (git clone
# into a temporary directory; the working tree's uncommitted changes are not in it):
#   make sim (which must build every program the commands after it use), out/ without an empty file;
#   adcs-ground keygen lab.key; the lockstep block (hil-run with --key lab.key --log, the cmp against
#   make sim's out/maneuver.csv, adcs-log2csv of the log), inside a network namespace with loopback
#   alone (unshare -n); the simulator's "one run by hand"; the adcs-env example.
# Not walked, and why: `make test` (this is part of it), `make install PREFIX=/opt/adcs` and the cc line
# (test/cli/install.sh does both into a temporary prefix), the by-hand LCM block (three interactive
# terminals: test/cli/hil_run.sh runs the same nodes free-running), `make cross` and `make size` (stages
# of the gate).
# Usage: test/cli/readme_walk.sh BUILD_DIR  (BUILD_DIR unused: the clone builds its own)
set -u
NETNS_SKIP="skip  readme-walk: unshare -n is not permitted here; the README's lockstep block cannot run"
NETNS_FAIL="FAIL  readme-walk netns: loopback multicast could not be set up"
. tools/netns.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  readme-walk $1"; }
bad() { echo "FAIL  readme-walk $1: $2"; }
readme="${PWD}/README.md"

git clone -q "$(pwd)" "$tmp/clone" 2> "$tmp/clone.err" || { bad clone "$(cat "$tmp/clone.err")"; exit 0; }
cd "$tmp/clone" || exit 0

# the README's lines, as written (a line that moves or changes there fails the walk here)
line() { grep -F -- "$1" "$readme" | head -n 1 | sed 's/^    //; s/ *#.*$//'; }
run() { # NAME LINE: run one README line in the clone
    name=$1
    cmd=$(line "$2")
    if [ -z "$cmd" ]; then bad "$name" "the README no longer has: $2"; return 1; fi
    if sh -c "$cmd" > "$tmp/$name.out" 2>&1; then ok "$name"; return 0; fi
    bad "$name" "$cmd: $(tail -n 5 "$tmp/$name.out")"
    return 1
}

if run make-sim 'make sim     # every scenario'; then
    empty=$(find out -type f -size 0)
    if [ -z "$empty" ] && [ -x build/bin/adcs-ground ] && [ -x build/bin/adcs-obc ] && [ -x build/bin/adcs-table ] &&
        [ -x build/bin/adcs-log2csv ] && [ -x build/bin/adcs-env ]; then
        ok make-sim-built-what-comes-next; else bad make-sim-built-what-comes-next "empty: $empty; $(ls build/bin)"; fi
fi
export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0' # the README's own export, inside the namespace
run keygen 'build/bin/adcs-ground keygen lab.key'
# the lockstep line with its optional part taken, as the cmp and the log's line after it need
hil=$(line 'sim/lab/hil-run --scenario sim/scenarios/maneuver.scn --out out/hil' | sed 's/\[\(.*\)\]/\1/')
if sh -c "$hil" > "$tmp/hil.out" 2>&1; then ok hil-run; else bad hil-run "$hil: $(tail -n 5 "$tmp/hil.out")"; fi
run cmp-lockstep-equals-make-sim 'cmp out/hil/maneuver.csv out/maneuver.csv'
run log-to-csv 'build/bin/adcs-log2csv --key lab.key out/hil/run.lcmlog out/hil/from_log.csv'
run one-run-by-hand 'build/bin/adcs-sim --scenario sim/scenarios/maneuver.scn --out out --seed 3'
cmd=$(line 'build/bin/adcs-env igrf')
if out=$(sh -c "$cmd" 2>&1) && [ "$(echo "$out" | head -n 1)" = "$(line 'year,lat_deg,lon_deg,alt_km,x_nT,y_nT,z_nT')" ]; then
    ok adcs-env-example; else bad adcs-env-example "$cmd: $out"; fi
