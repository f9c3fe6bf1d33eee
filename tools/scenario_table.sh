#!/bin/sh
# doc/validation.md's table "The ideal and the realistic setting, every scenario": each shipped scenario
# run in the idealised setting (a file shipped realistic in the paper's idealised world of maneuver.scn's
# comment: setting ideal, no CoM torque, no wheel friction; one shipped ideal as it is; balance in the
# ideal setting with its own CoM offset) and in the realistic one (`--set setting=realistic` after the file; balance keeps
# its CoM offset, soak its Sun sensor's field of view), one Markdown row each from the summary.
# Usage: tools/scenario_table.sh BUILD_DIR      (tools/gen_docs.sh splices it into the doc)
set -eu
bin=$1/bin/adcs-sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| scenario | setting | settle [s] | max pointing error from check time [deg] | estimate RMS [deg] | max wheel [RPM] | touched down | SAFE entries | attitude NEES | MC success |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for name in maneuver successive svd_ekf mekf conventional_ekf mag_calibration mag_calibration_noise balance faults \
    soak monte_carlo; do
    scn=sim/scenarios/$name.scn
    if grep -q '^setting = realistic' "$scn" && [ "$name" != balance ]; then
        # the paper's idealised world (maneuver.scn's comment): no CoM torque, no wheel friction
        "$bin" --scenario "$scn" --set setting=ideal --set gravity_torque=off --set wheel_coulomb_Nm=0 \
            --set wheel_viscous_Nmsprad=0 --no-csv --out "$tmp/ideal" > /dev/null
    else
        # an idealised file as shipped; balance with its own CoM offset in the ideal setting
        sed 's/^setting = .*/setting = ideal/' "$scn" > "$tmp/$name.scn"
        "$bin" --scenario "$tmp/$name.scn" --no-csv --out "$tmp/ideal" > /dev/null
    fi
    case $name in
    balance) extra="com_offset_um=28 22 17" ;;
    soak) extra="sun_fov_deg=100" ;;
    *) extra="" ;;
    esac
    if [ -n "$extra" ]; then
        "$bin" --scenario "$scn" --set setting=realistic --set "$extra" --no-csv --out "$tmp/real" > /dev/null
    else
        "$bin" --scenario "$scn" --set setting=realistic --no-csv --out "$tmp/real" > /dev/null
    fi
    for setting in ideal real; do
        awk -F': ' -v n="$name" -v s="$setting" '
            { v[$1] = $2 }
            END { printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", n, (s == "real") ? "realistic" : "ideal",
                  v["settle_time_s"], v["max_point_err_deg"], v["rms_att_err_est_deg"], v["max_wheel_rpm"],
                  v["touched_down"], v["safe_entries"], v["nees_att_mean"],
                  ("success_rate" in v) ? v["success_rate"] : "-" }' "$tmp/$setting/$name.summary"
    done
done
