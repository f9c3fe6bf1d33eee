#!/bin/sh
# cases: 17 (the gate fails the stage on fewer: tools/gate.sh)
# Command-line tests of build/bin/adcs-env: good and bad rows, every mode, the
# exit status, --help. Usage: test/cli/adcs_env.sh BUILD_DIR
# Prints "pass NAME" or "FAIL NAME: why" per case and "adcs-env: N passed, M failed".
set -u
bin=$1/bin/adcs-env
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); echo "pass  adcs-env $1"; }
bad() { failed=$((failed + 1)); echo "FAIL  adcs-env $1: $2"; }

# --help is true: exit 0, every mode and column set named
if "$bin" --help > "$tmp/help" 2>&1 && grep -q 'igrf --geocentric' "$tmp/help" &&
    grep -q 'sun --site' "$tmp/help" && grep -q 'x_nT,y_nT,z_nT' "$tmp/help" &&
    grep -q 'jd_utc,n,e,d,az_deg,el_deg' "$tmp/help"; then ok help; else bad help "see $tmp/help"; fi

# a bad command line: exit 2, what is wrong in one line, and where the usage is
"$bin" magnetism < /dev/null > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q 'unknown command magnetism (igrf or sun)' "$tmp/err" && grep -q -- '--help' "$tmp/err"; then
    ok bad-command; else bad bad-command "exit $rc: $(cat "$tmp/err")"; fi
"$bin" igr < /dev/null > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 2 ] && grep -q 'unknown command igr; did you mean igrf?' "$tmp/err"; then ok did-you-mean-command; else
    bad did-you-mean-command "exit $rc: $(cat "$tmp/err")"; fi

# good rows only: exit 0, the header, one row each, 17 significant digits
printf '# the lab site\n2024.5 41.1055 29.0235 0.1\n\n2024.5,0,0,0\n   # indented comment\n2030 -90 10 -10\n' |
    "$bin" igrf > "$tmp/igrf" 2> "$tmp/err"
rc=$?
if [ $rc -eq 0 ] && [ "$(head -n 1 "$tmp/igrf")" = "year,lat_deg,lon_deg,alt_km,x_nT,y_nT,z_nT" ] &&
    [ "$(wc -l < "$tmp/igrf")" -eq 4 ] && [ ! -s "$tmp/err" ]; then ok igrf-good-rows; else bad igrf-good-rows "exit $rc"; fi
digits=$(sed -n 2p "$tmp/igrf" | cut -d, -f5 | tr -d '.-' | sed 's/e.*//; s/^0*//')
if [ ${#digits} -ge 15 ]; then ok igrf-precision; else bad igrf-precision "only ${#digits} digits"; fi
# the lab's field is a plausible mid-latitude one: |B| between 45,000 and 51,000 nT
if sed -n 2p "$tmp/igrf" | awk -F, '{f = sqrt($5*$5 + $6*$6 + $7*$7); exit !(f > 45000 && f < 51000)}'; then
    ok igrf-lab-magnitude; else bad igrf-lab-magnitude "$(sed -n 2p "$tmp/igrf")"; fi

# bad rows: each named by its line number and reason, no output row, exit 1 at the end
printf '2024.5 41.1 29.0 0.1\n1899.9 0 0 0\nabc 0 0 0\n2025 0 0\n2025 91 0 0\n2025 0 0 10001\n2025 0 0 nan\n2025 10 10 0\n' |
    "$bin" igrf > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(wc -l < "$tmp/out")" -eq 3 ] && [ "$(wc -l < "$tmp/err")" -eq 6 ] &&
    grep -q '^adcs-env: line 2: year' "$tmp/err" && grep -q '^adcs-env: line 3: .*not a number' "$tmp/err" &&
    grep -q '^adcs-env: line 4: expected 4 fields, found 3' "$tmp/err" &&
    grep -q '^adcs-env: line 5: latitude' "$tmp/err" && grep -q '^adcs-env: line 6: height' "$tmp/err" &&
    grep -q '^adcs-env: line 7: .*not a finite number' "$tmp/err"; then
    ok igrf-bad-rows; else bad igrf-bad-rows "exit $rc: $(cat "$tmp/err")"; fi

# comma and white space give the same result
a=$(printf '2020.25 -33.3 151.2 400\n' | "$bin" igrf | tail -n 1)
b=$(printf '2020.25,-33.3,151.2,400\n' | "$bin" igrf | tail -n 1)
if [ -n "$a" ] && [ "$a" = "$b" ]; then ok separators; else bad separators "'$a' vs '$b'"; fi

# geocentric: on the equator at the equatorial radius geodetic and geocentric agree:
# X = -B_theta, Y = B_phi, Z = -B_r
g=$(printf '2026 0 45 0\n' | "$bin" igrf | tail -n 1)
c=$(printf '2026 6378.137 90 45\n' | "$bin" igrf --geocentric | tail -n 1)
if printf '%s,%s\n' "$g" "$c" | awk -F, '{d = ($5 + $13)^2 + ($6 - $14)^2 + ($7 + $12)^2; exit !(d < 1e-12)}' &&
    [ "$(printf '2026 6378.137 90 45\n' | "$bin" igrf --geocentric | head -n 1)" = "year,r_km,colat_deg,lon_deg,br_nT,btheta_nT,bphi_nT" ]; then
    ok geocentric-identity; else bad geocentric-identity "$g / $c"; fi
printf '2026 6371.2 0 0\n2026 6371.2 180 0\n2026 6300 90 0\n' | "$bin" igrf --geocentric > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(wc -l < "$tmp/out")" -eq 3 ] && grep -q 'line 3: radius' "$tmp/err"; then
    ok geocentric-poles-and-domain; else bad geocentric-poles-and-domain "exit $rc"; fi

# sun: unit vectors, distance near 1 AU
printf '2451545.0\n2461021.5\n2415020.0\n' | "$bin" sun > "$tmp/sun" 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(head -n 1 "$tmp/sun")" = "jd_utc,x,y,z,dist_au" ] && [ "$(wc -l < "$tmp/sun")" -eq 3 ] &&
    tail -n 2 "$tmp/sun" | awk -F, '{n = $2*$2 + $3*$3 + $4*$4; if (n < 1 - 1e-12 || n > 1 + 1e-12 || $5 < 0.98 || $5 > 1.02) exit 1}' &&
    grep -q 'line 3: Julian date' "$tmp/err"; then ok sun; else bad sun "exit $rc"; fi

# sun at the site: the June 2024 solstice near local noon, high in the south
printf '2460482.0\n' | "$bin" sun --site 41.1055,29.0235,0.1 > "$tmp/site"
if [ "$(head -n 1 "$tmp/site")" = "jd_utc,n,e,d,az_deg,el_deg" ] &&
    tail -n 1 "$tmp/site" | awk -F, '{exit !($5 >= 0 && $5 < 360 && $6 > 0 && $6 < 90 && $4 < 0)}'; then
    ok sun-site; else bad sun-site "$(tail -n 1 "$tmp/site")"; fi
"$bin" sun --site 95,0,0 < /dev/null > /dev/null 2>&1
rc=$?
if [ $rc -eq 2 ]; then ok sun-bad-site; else bad sun-bad-site "exit $rc"; fi

# a NUL byte costs its own line only (the next rows keep their numbers); a directory as the input
# is a read error, not an empty input
printf '2451545.0\n2451546\0x\n2415020.0\n2451547.0\n' | "$bin" sun > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(wc -l < "$tmp/out")" -eq 3 ] && grep -q '^adcs-env: line 2: a NUL byte in the line' "$tmp/err" &&
    grep -q '^adcs-env: line 3: Julian date' "$tmp/err"; then
    ok nul-byte-in-a-row; else bad nul-byte-in-a-row "exit $rc: $(cat "$tmp/err")"; fi
"$bin" sun < "$tmp" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'reading the input: Is a directory' "$tmp/err"; then
    ok directory-as-input; else bad directory-as-input "exit $rc: $(cat "$tmp/err")"; fi
# a site so far out that no direction can be formed: refused, not a zero "unit" vector
printf '2460482.0\n' | "$bin" sun --site 41,29,1e300 > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(wc -l < "$tmp/out")" -eq 1 ] && grep -q 'line 1: rejected by the model' "$tmp/err"; then
    ok sun-site-out-of-reach; else bad sun-site-out-of-reach "exit $rc: $(cat "$tmp/out")"; fi

# a Sun row as a UTC time is its Julian date: the same row as the date's
printf '2024-06-20T09:00:00\n2460481.875\n2024-02-30T00:00:00\n' | "$bin" sun --site 41.1055,29.0235,0.1 > "$tmp/out" 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(sed -n 2p "$tmp/out")" = "$(sed -n 3p "$tmp/out")" ] && [ "$(wc -l < "$tmp/out")" -eq 3 ] &&
    grep -q 'line 3: not a valid UTC time' "$tmp/err"; then ok sun-utc-rows; else bad sun-utc-rows "exit $rc: $(cat "$tmp/out" "$tmp/err")"; fi

echo "adcs-env: $passed passed, $failed failed"
[ $failed -eq 0 ]
