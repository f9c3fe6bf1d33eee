# summary_table.txt's row of a run's NAME.summary (make sim, the README): awk -v n=NAME -f tools/summary_row.awk FILE;
# with -v header=1 the header line alone.
BEGIN {
    if (header) {
        printf "%-22s %9s %10s %11s %12s %10s %10s %9s\n", "scenario", "settle_s", "max_wheel", "rms_est_deg",
               "max_point_deg", "com_res_um", "bias_err_nT", "touched"
        exit
    }
    FS = ": "
}
$1 == "settle_time_s" { s = $2 }
$1 == "max_wheel_rpm" { w = $2 }
$1 == "rms_att_err_est_deg" { r = $2 }
$1 == "max_point_err_deg" { p = $2 }
$1 == "com_residual_um" { c = $2 }
$1 == "touched_down" { t = $2 }
$1 == "mag_bias_err_nT" { split($2, b, " "); e = sqrt(b[1] * b[1] + b[2] * b[2] + b[3] * b[3]) }
END { if (!header) printf "%-22s %9s %10s %11s %12s %10s %10.1f %9s\n", n, s, w, r, p, c, e, t }
