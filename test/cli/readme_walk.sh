#!/bin/sh
# cases: 16 (the gate fails the stage on fewer: tools/gate.sh)
# The README's commands, in its order, as written, on a fresh clone of this repository's HEAD (git clone
# into a temporary directory; the working tree's uncommitted changes are not in it), inside a network
# namespace with loopback alone (unshare -n):
#   make sim (which must build every program the commands after it use), out/ without an empty file;
#   `make install PREFIX=/opt/adcs`, staged with the DESTDIR its comment names, the cc line against the
#   staged tree (pkg-config's PKG_CONFIG_SYSROOT_DIR; doc/examples/replay_csv.c as my_obc.c), and make
#   uninstall leaving nothing; the by-hand LCM block, its terminals as background jobs: the OBC, the
#   table at real time, the ground's target (accepted), watch and serve (its status over HTTP), each
#   ended by Ctrl-C (SIGINT) as a user would, the table's log and summary kept; adcs-ground keygen lab.key; the lockstep block
#   (hil-run with --key lab.key --log, the cmp against make sim's out/maneuver.csv, adcs-log2csv of the
#   log); the simulator's "one run by hand"; the adcs-env example.
# Not walked, and why: `make test` (this is part of it), `make cross` and `make size` (stages of the
# gate).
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

# make install as written, staged (the README's comment: DESTDIR=... for staging), and the cc line
stage=$tmp/stage
install_line="$(line 'make install PREFIX=/opt/adcs') DESTDIR=$stage"
if sh -c "$install_line" > "$tmp/install.out" 2>&1 && [ -f "$stage/opt/adcs/lib/pkgconfig/adcs.pc" ]; then ok make-install; else
    bad make-install "$install_line: $(tail -n 5 "$tmp/install.out")"; fi
cp doc/examples/replay_csv.c my_obc.c
cc_line=$(line 'cc my_obc.c $(PKG_CONFIG_PATH=/opt/adcs/lib/pkgconfig pkg-config' |
    sed "s|PKG_CONFIG_PATH=/opt/adcs|PKG_CONFIG_SYSROOT_DIR=$stage PKG_CONFIG_PATH=$stage/opt/adcs|")
if sh -c "$cc_line" > "$tmp/cc.out" 2>&1 && ./my_obc < doc/examples/level_table.csv > "$tmp/my_obc.csv" 2>&1 &&
    [ "$(wc -l < "$tmp/my_obc.csv")" -eq 301 ]; then ok cc-against-the-installed-tree; else
    bad cc-against-the-installed-tree "$cc_line: $(tail -n 3 "$tmp/cc.out")"; fi
if [ -d "$stage/opt/adcs" ] && make -s uninstall PREFIX=/opt/adcs DESTDIR="$stage" > "$tmp/uninstall.out" 2>&1 &&
    [ -z "$(find "$stage" -type f)" ]; then
    ok uninstall-leaves-nothing; else bad uninstall-leaves-nothing "$(find "$stage" -type f | head -n 3)"; fi

# the by-hand block: each terminal a background job, ended by Ctrl-C
export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0' # the README's own export, inside the namespace
run keygen 'build/bin/adcs-ground keygen lab.key'
obc=$(line 'build/bin/adcs-obc --key lab.key --scenario sim/scenarios/maneuver.scn')
table=$(line 'build/bin/adcs-table --key lab.key --scenario sim/scenarios/maneuver.scn --set duration_s=600 --out out/by-hand')
sh -c "exec $obc" > "$tmp/obc.out" 2>&1 &
obc_pid=$!
sleep 1
sh -c "exec $table" > "$tmp/table.out" 2>&1 &
table_pid=$!
sleep 3
target=$(line 'build/bin/adcs-ground --key lab.key target 20 -10 45')
if sh -c "$target" > "$tmp/target.out" 2>&1 && grep -q '^accepted: ' "$tmp/target.out"; then ok by-hand-target-accepted; else
    bad by-hand-target-accepted "$target: $(cat "$tmp/target.out")"; fi
watch=$(line 'build/bin/adcs-ground --key lab.key watch')
timeout --preserve-status -s INT 3 sh -c "exec $watch" > "$tmp/watch.out" 2>&1
rc=$?
if [ $rc -eq 0 ] && [ "$(grep -c -i -E 'standby|rate_damp|point' "$tmp/watch.out")" -ge 3 ]; then ok by-hand-watch-until-ctrl-c; else
    bad by-hand-watch-until-ctrl-c "exit $rc: $(tail -n 3 "$tmp/watch.out")"; fi
serve=$(line 'build/bin/adcs-ground --key lab.key serve')
sh -c "exec $serve" > "$tmp/serve.out" 2>&1 &
serve_pid=$!
sleep 2
if curl -s http://127.0.0.1:8080/status | grep -q '"samples":[1-9]' && kill -INT "$serve_pid" && wait "$serve_pid"; then
    ok by-hand-serve-until-ctrl-c; else kill "$serve_pid" 2>/dev/null; bad by-hand-serve-until-ctrl-c "$(tail -n 3 "$tmp/serve.out")"; fi
kill -INT "$table_pid"
wait "$table_pid"
rc=$?
if [ $rc -eq 0 ] && grep -q '^node_stopped: ' out/by-hand/maneuver.summary && [ "$(wc -l < out/by-hand/maneuver.csv)" -gt 20 ]; then
    ok by-hand-table-ctrl-c-keeps-its-run; else bad by-hand-table-ctrl-c-keeps-its-run "exit $rc: $(tail -n 3 "$tmp/table.out")"; fi
kill -INT "$obc_pid"
wait "$obc_pid"
rc=$?
if [ $rc -eq 0 ]; then ok by-hand-obc-ctrl-c; else bad by-hand-obc-ctrl-c "exit $rc: $(tail -n 3 "$tmp/obc.out")"; fi

# the lockstep line with its optional part taken, as the cmp and the log's line after it need
hil=$(line 'sim/lab/hil-run --scenario sim/scenarios/maneuver.scn --out out/hil' | sed 's/\[\(.*\)\]/\1/')
if sh -c "$hil" > "$tmp/hil.out" 2>&1; then ok hil-run; else bad hil-run "$hil: $(tail -n 5 "$tmp/hil.out")"; fi
run cmp-lockstep-equals-make-sim 'cmp out/hil/maneuver.csv out/maneuver.csv'
run log-to-csv 'build/bin/adcs-log2csv --key lab.key out/hil/run.lcmlog out/hil/from_log.csv'
run one-run-by-hand 'build/bin/adcs-sim --scenario sim/scenarios/maneuver.scn --out out --seed 3'
cmd=$(line 'build/bin/adcs-env igrf')
# the README shows the output whole: the header and the field at the site, every digit
shown=$(sed -n '/^    year,lat_deg,lon_deg,alt_km,x_nT,y_nT,z_nT$/{s/^    //;p;n;s/^    //;p;}' "$readme")
if out=$(sh -c "$cmd" 2>&1) && [ -n "$shown" ] && [ "$out" = "$shown" ]; then
    ok adcs-env-example; else bad adcs-env-example "$cmd: $out"; fi
