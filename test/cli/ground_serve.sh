#!/bin/sh
# cases: 17 (the gate fails the stage on fewer: tools/gate.sh)
# adcs-ground serve, the ground station in a browser, inside a network namespace with loopback alone
# (unshare -n): the OBC, the table (the maneuver at 2x real time) and the server, then
#   over HTTP (curl): the page and Chart.js served (from Debian's file, nothing fetched from outside),
#   the event stream's samples with the truth, a command accepted and one out of range rejected with
#   the OBC's reason, a malformed one refused by the server; beyond loopback only with --remote, and
#   then every request needs the per-run token (one without it refused, counted, logged);
#   in headless Chromium (test/cli/ground_browser.py): the page loads, the plots receive data, the
#   status by name, an out-of-range target refused in the page, a target sent from the form
#   acknowledged, a screenshot (BUILD/ground_serve.png)
# Usage: test/cli/ground_serve.sh BUILD_DIR
set -u
build=$1
NETNS_SKIP="skip  ground-serve: unshare -n is not permitted here; the browser ground station did not run"
NETNS_FAIL="FAIL  ground-serve netns: loopback multicast could not be set up"
. tools/netns.sh
export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0' # inside the namespace only
bin=$build/bin
tmp=$(mktemp -d)
pids=
trap 'for p in $pids; do kill $p 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"' EXIT
ok() { echo "pass  ground-serve $1"; }
bad() { echo "FAIL  ground-serve $1: $2"; }
url=http://127.0.0.1:8080/

"$bin/adcs-ground" keygen "$tmp/key" > /dev/null
"$bin/adcs-obc" --key "$tmp/key" --scenario sim/scenarios/maneuver.scn > "$tmp/obc.out" 2>&1 &
pids="$pids $!"
sleep 0.5
"$bin/adcs-table" --key "$tmp/key" --scenario sim/scenarios/maneuver.scn --set duration_s=900 --speed 2 --no-csv \
    --out "$tmp/table" > "$tmp/table.out" 2>&1 &
pids="$pids $!"
"$bin/adcs-ground" --key "$tmp/key" serve > "$tmp/serve.out" 2> "$tmp/serve.err" &
spid=$!
pids="$pids $spid"
for i in 1 2 3 4 5 6 7 8 9 10; do grep -q 'open http' "$tmp/serve.out" && break; sleep 0.5; done
if grep -q "^adcs-ground serve: open $url\$" "$tmp/serve.out"; then ok prints-its-address; else
    bad prints-its-address "$(cat "$tmp/serve.out" "$tmp/serve.err")"; fi
sleep 2

code=$(curl -s -o "$tmp/page" -w '%{http_code}' "$url")
if [ "$code" = 200 ] && grep -q '<title>libadcs ground station</title>' "$tmp/page" && ! grep -q 'https\?://' "$tmp/page"; then
    ok page-served-nothing-from-outside; else bad page-served-nothing-from-outside "HTTP $code"; fi
code=$(curl -s -o "$tmp/chart.js" -w '%{http_code}' "${url}chart.js")
if [ "$code" = 200 ] && cmp -s "$tmp/chart.js" /usr/share/javascript/chart.js/chart.min.js; then ok chart-js-from-debian; else
    bad chart-js-from-debian "HTTP $code"; fi
curl -s -N --max-time 2 "${url}events" > "$tmp/events" 2>/dev/null
n=$(grep -c '^data: {"seq":' "$tmp/events")
if [ "$n" -ge 10 ] && grep -q '"truth_deg":\[' "$tmp/events" && grep -q '"mode":"' "$tmp/events" &&
    grep -q '"wheel_limit_rpm":' "$tmp/events"; then ok "event-stream-$n-samples-with-truth"; else
    bad event-stream "$n samples: $(head -c 300 "$tmp/events")"; fi
r=$(curl -s -X POST "${url}command?kind=target&roll_deg=20&pitch_deg=-10&yaw_deg=45")
if echo "$r" | grep -q '"result":"accepted"'; then ok command-accepted; else bad command-accepted "$r"; fi
r=$(curl -s -X POST "${url}command?kind=target&roll_deg=50&pitch_deg=40&yaw_deg=0")
if echo "$r" | grep -q '"result":"rejected".*tilts the table'; then ok out-of-range-rejected-by-the-obc; else
    bad out-of-range-rejected-by-the-obc "$r"; fi
code=$(curl -s -o "$tmp/bad" -w '%{http_code}' -X POST "${url}command?kind=target&roll_deg=x")
if [ "$code" = 400 ] && grep -q '"result":"refused"' "$tmp/bad"; then ok malformed-refused-by-the-server; else
    bad malformed-refused-by-the-server "HTTP $code $(cat "$tmp/bad")"; fi
if curl -s "${url}status" | grep -q '"commands":2,'; then ok status-counts; else bad status-counts "$(curl -s "${url}status")"; fi

# in a real browser
if /usr/bin/python3 test/cli/ground_browser.py "$url" "$build/ground_serve.png" > "$tmp/browser.out" 2>&1; then :; fi
cat "$tmp/browser.out"

kill -INT $spid
wait $spid
rc=$?
if [ $rc -eq 0 ] && grep -q '^adcs-ground serve: stopped: ' "$tmp/serve.out"; then ok ctrl-c-stops; else
    bad ctrl-c-stops "exit $rc"; fi

# beyond loopback: refused without --remote; with it, a per-run token
"$bin/adcs-ground" --key "$tmp/key" --listen 0.0.0.0:8081 serve > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q 'not a loopback address.*--remote' "$tmp/err"; then ok beyond-loopback-needs-remote; else
    bad beyond-loopback-needs-remote "exit $rc: $(cat "$tmp/err")"; fi
"$bin/adcs-ground" --key "$tmp/key" --listen 0.0.0.0:8081 --remote serve > "$tmp/remote.out" 2> "$tmp/remote.err" &
rpid=$!
pids="$pids $rpid"
for i in 1 2 3 4 5 6 7 8 9 10; do grep -q 'open http' "$tmp/remote.out" && break; sleep 0.5; done
token=$(sed -n 's/.*?token=\([0-9a-f]*\)$/\1/p' "$tmp/remote.out")
no=$(curl -s -o /dev/null -w '%{http_code}' http://127.0.0.1:8081/status)
yes=$(curl -s -o "$tmp/st" -w '%{http_code}' "http://127.0.0.1:8081/status?token=$token")
if [ ${#token} -eq 32 ] && [ "$no" = 403 ] && [ "$yes" = 200 ] && grep -q '"refused_requests":1,' "$tmp/st" &&
    grep -q 'refused GET /status from 127.0.0.1: no valid token' "$tmp/remote.err"; then ok remote-needs-the-token; else
    bad remote-needs-the-token "token '$token', without $no, with $yes: $(cat "$tmp/st")"; fi
kill -INT $rpid
wait $rpid
