#!/bin/sh
# The "Other cases" of doc/validation.md: runs not in the shipped scenario files, each with the
# SVD-aided EKF and with the MEKF. Prints one line per run, then
#   worst_point_deg: the largest pointing error from 60 s (max_point_err_deg)
#   worst_rms_deg:   the largest estimate RMS (rms_att_err_est_deg)
#   touchdowns:      how many runs touched down
# Usage: tools/other_cases.sh BUILD_DIR   (in test/doc_figures.txt)
set -eu
case "${1:-}" in
--help) sed -n '2,7p' "$0" | cut -c3-; exit 0 ;;
esac
[ $# -eq 1 ] || { echo "usage: tools/other_cases.sh BUILD_DIR (--help says more)" >&2; exit 2; }
build=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {
    name=$1
    shift
    for est in svd_ekf mekf; do
        s=$("$build/bin/adcs-sim" "$@" --set estimator=$est --no-csv --out "$out")
        p=$(echo "$s" | sed -n 's/^max_point_err_deg: //p')
        r=$(echo "$s" | sed -n 's/^rms_att_err_est_deg: //p')
        t=$(echo "$s" | sed -n 's/^touched_down: //p')
        [ -n "$p" ] && [ -n "$r" ] && [ -n "$t" ] || { echo "other_cases: $name ($est) gave no summary" >&2; exit 1; }
        echo "$name, $est: $p $r $t"
    done
}
cape="--set site_lat_deg=-33.92 --set site_lon_deg=18.42"
{
    run "target (-25, 20, 60) deg" --scenario maneuver --set "event=0 target -25 20 60"
    run "target (10, -35, -120) deg" --scenario maneuver --set "event=0 target 10 -35 -120"
    # shellcheck disable=SC2086
    run "Cape Town, 09:00 UTC" --scenario maneuver $cape
    run "Longyearbyen, June" --scenario maneuver --set site_lat_deg=78.22 --set site_lon_deg=15.65
    run "a night start at the lab" --scenario maneuver --set start_utc=2024-06-20T23:00:00
    run "successive" --scenario successive
} | awk -F': ' '{ print; split($2, v, " "); if (v[1] + 0 > p) p = v[1] + 0; if (v[2] + 0 > r) r = v[2] + 0; t += v[3] }
    END { printf "worst_point_deg: %s\nworst_rms_deg: %s\ntouchdowns: %d\n", p, r, t }'
