#!/bin/sh
# Render the simulator's CSV logs to PNG figures like the paper's: attitude states
# (truth, estimate, command), wheel speeds against their limit, estimation and pointing
# error, and the magnetometer-bias estimation error; each marks the scenario's events.
# Usage: tools/plot_sim.sh CSV...
#          writes NAME_attitude.png, NAME_wheels.png, NAME_errors.png and NAME_bias.png
#          beside each NAME.csv; the events and the wheel limit come from NAME.summary
#          beside it (adcs-sim writes both; without it the plots have no marks).
#        tools/plot_sim.sh --campaign NAME_runs.csv
#          a Monte Carlo campaign (adcs-sim with monte_carlo_runs): NAME_runs.png, the
#          pointing error of every run overlaid (from NAME_000.csv ...), and
#          NAME_histograms.png, the runs' settling times and largest pointing errors.
# Exit status: 0 when every figure was written; 1 when an input is missing or empty, or
# gnuplot failed (its message is printed, the figures of that input removed). Needs gnuplot
# (Debian: gnuplot-nox, installed by tools/deps.sh); without it nothing is written, this says
# how to get the plots, and the exit status is 0.
set -u
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
if [ $# -eq 0 ] || [ "$1" = "--help" ] || [ "$1" = "-h" ]; then
    usage
    exit 0
fi
if ! command -v gnuplot >/dev/null 2>&1; then
    echo "plot_sim: gnuplot not found; the CSV logs are written. For plots: sudo apt-get install gnuplot-nox" >&2
    exit 0
fi
status=0

# the gnuplot commands that mark SUMMARY's events (vertical lines, labelled)
event_marks() {
    [ -f "$1" ] || return 0
    awk '$1 == "event:" { t = $2; $1 = ""; $2 = ""; sub(/^ +/, "")
            if (!(t in label)) { order[++n] = t; label[t] = $0 } else { label[t] = label[t] "; " $0 } }
        END { for (i = 1; i <= n; i++) { t = order[i]
            printf "set arrow %d from %s, graph 0 to %s, graph 1 nohead dt 3 lc rgb \"#888888\"\n", i, t, t
            printf "set label %d \"%s\" at %s, graph 0.98 rotate by 90 right offset 1, 0 font \",8\" tc rgb \"#555555\"\n", i, label[t], t } }' "$1"
}

# gnuplot INPUT OUTPUTS...: run the script on stdin; on failure report it and remove OUTPUTS
run_gnuplot() {
    input=$1
    shift
    err=$(mktemp)
    if gnuplot 2> "$err"; then
        # gnuplot reports a bad column or an empty file on stderr and goes on: that is a failure too
        if grep -q . "$err"; then
            echo "plot_sim: $input: gnuplot:" >&2
            sed 's/^/    /' "$err" >&2
            rm -f "$@"
            status=1
        fi
    else
        echo "plot_sim: $input: gnuplot failed:" >&2
        sed 's/^/    /' "$err" >&2
        rm -f "$@"
        status=1
    fi
    rm -f "$err"
}

plot_run() {
    csv=$1
    base=${csv%.csv}
    name=$(basename "$base")
    summary=$base.summary
    limit=$(awk '$1 == "wheel_limit_rpm:" { print $2 }' "$summary" 2>/dev/null)
    marks=$(event_marks "$summary")
    limit_marks=""
    if [ -n "$limit" ]; then
        limit_marks="set arrow 90 from graph 0, first $limit to graph 1, first $limit nohead dt 2 lw 2 lc rgb \"#d62728\"
set arrow 91 from graph 0, first -$limit to graph 1, first -$limit nohead dt 2 lw 2 lc rgb \"#d62728\"
set label 90 \"wheel limit $limit RPM\" at graph 0.01, first $limit offset 0, 0.6 font \",8\" tc rgb \"#d62728\"
set yrange [*<-$limit*1.05 : $limit*1.05<*]"
    fi
    run_gnuplot "$csv" "${base}_attitude.png" "${base}_wheels.png" "${base}_errors.png" "${base}_bias.png" <<GP
set datafile separator ","
set terminal pngcairo size 1000,700 font "sans,10" noenhanced
set key autotitle columnhead outside right
set grid
set xlabel "time [s]"
$marks
set output "${base}_attitude.png"
set title "${name}: attitude, 3-2-1 Euler angles of B in N (truth, estimate, command)"
set ylabel "angle [deg]"
plot "$csv" using "time_s":"roll_deg" with lines lw 2 lc rgb "#1f77b4" title "roll", \
     "" using "time_s":"pitch_deg" with lines lw 2 lc rgb "#d62728" title "pitch", \
     "" using "time_s":"yaw_deg" with lines lw 2 lc rgb "#2ca02c" title "yaw", \
     "" using "time_s":"roll_est_deg" with lines dt 2 lc rgb "#1f77b4" title "roll est", \
     "" using "time_s":"pitch_est_deg" with lines dt 2 lc rgb "#d62728" title "pitch est", \
     "" using "time_s":"yaw_est_deg" with lines dt 2 lc rgb "#2ca02c" title "yaw est", \
     "" using "time_s":"roll_cmd_deg" with lines dt 3 lc rgb "#7f7f7f" title "roll cmd", \
     "" using "time_s":"pitch_cmd_deg" with lines dt 3 lc rgb "#bcbd22" title "pitch cmd", \
     "" using "time_s":"yaw_cmd_deg" with lines dt 3 lc rgb "#17becf" title "yaw cmd"
set output "${base}_wheels.png"
set title "${name}: reaction-wheel speeds"
set ylabel "wheel speed [RPM]"
$limit_marks
plot "$csv" using "time_s":"wheel_rpm_x" with lines lw 2 title "wheel x", \
     "" using "time_s":"wheel_rpm_y" with lines lw 2 title "wheel y", \
     "" using "time_s":"wheel_rpm_z" with lines lw 2 title "wheel z"
unset arrow 90
unset arrow 91
unset label 90
set yrange [*:*]
set output "${base}_errors.png"
set title "${name}: attitude-estimation error (estimate vs truth) and pointing error (truth vs command)"
set ylabel "eigenangle [deg]"
set logscale y
plot "$csv" using "time_s":(column("att_err_est_deg") > 0 ? column("att_err_est_deg") : 1/0) with lines lw 2 title "estimation error", \
     "" using "time_s":(column("point_err_deg") > 0 ? column("point_err_deg") : 1/0) with lines lw 2 title "pointing error"
unset logscale y
set output "${base}_bias.png"
set title "${name}: magnetometer-bias estimation error (estimate - true), body axes"
set ylabel "bias error [nT]"
plot "$csv" using "time_s":(column("mag_bias_est_x_nT") - column("mag_bias_true_x_nT")) with lines lw 2 title "x", \
     "" using "time_s":(column("mag_bias_est_y_nT") - column("mag_bias_true_y_nT")) with lines lw 2 title "y", \
     "" using "time_s":(column("mag_bias_est_z_nT") - column("mag_bias_true_z_nT")) with lines lw 2 title "z"
GP
}

plot_campaign() {
    runs=$1
    prefix=${runs%_runs.csv}
    name=$(basename "$prefix")
    summary=$prefix.summary
    marks=$(event_marks "$summary")
    files=$(ls "$prefix"_[0-9][0-9][0-9].csv 2>/dev/null)
    if [ -z "$files" ]; then
        echo "plot_sim: $runs: no run logs ${prefix}_NNN.csv beside it" >&2
        status=1
        return
    fi
    plots=""
    for f in $files; do
        plots="$plots${plots:+, }\"$f\" using \"time_s\":(column(\"point_err_deg\") > 0 ? column(\"point_err_deg\") : 1/0) with lines lw 1 lc rgb \"#1f77b480\" notitle"
    done
    n=$(echo "$files" | wc -l)
    run_gnuplot "$runs" "${prefix}_runs.png" "${prefix}_histograms.png" <<GP
set datafile separator ","
set terminal pngcairo size 1000,700 font "sans,10" noenhanced
set grid
$marks
set output "${prefix}_runs.png"
set title "${name}: pointing error (truth vs command) of the $n runs"
set xlabel "time [s]"
set ylabel "eigenangle [deg]"
set logscale y
plot $plots
unset logscale y
unset arrow
unset label
set output "${prefix}_histograms.png"
set multiplot layout 1,2 title "${name}: the $n runs"
set style fill solid 0.6 border -1
stats "$runs" using "settle_time_s" name "S" nooutput
bw = (S_max > S_min) ? (S_max - S_min) / 20.0 : 1.0
set title "settling time"
set xlabel "settling time [s]"
set ylabel "runs"
plot "$runs" using (bw * floor(column("settle_time_s") / bw) + bw / 2):(1) smooth frequency with boxes notitle
stats "$runs" using "max_point_err_deg" name "P" nooutput
bp = (P_max > P_min) ? (P_max - P_min) / 20.0 : 0.01
set title "largest pointing error from the check's start"
set xlabel "pointing error [deg]"
plot "$runs" using (bp * floor(column("max_point_err_deg") / bp) + bp / 2):(1) smooth frequency with boxes notitle
unset multiplot
GP
}

if [ "$1" = "--campaign" ]; then
    shift
    if [ $# -ne 1 ]; then
        echo "plot_sim: --campaign takes one NAME_runs.csv" >&2
        exit 1
    fi
    if [ ! -s "$1" ]; then
        echo "plot_sim: $1: missing or empty" >&2
        exit 1
    fi
    plot_campaign "$1"
    exit $status
fi
for csv in "$@"; do
    if [ ! -s "$csv" ]; then
        echo "plot_sim: $csv: missing or empty" >&2
        status=1
        continue
    fi
    plot_run "$csv"
done
exit $status
