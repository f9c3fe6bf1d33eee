/**
 * @file sim_run.h
 * @brief One closed-loop run of the table simulator: the plant and sensors at
 *        their rates, adcs_step() at the control rate, the scenario's events,
 *        a CSV row per control step and the run's summary figures.
 */
#ifndef SIM_RUN_H
#define SIM_RUN_H

#include <stdint.h>
#include <stdio.h>

#include "sim_plant.h"
#include "sim_scenario.h"
#include "sim_sensors.h"

/** The figures of one run (or, for Monte Carlo, of all runs). */
typedef struct {
    double settle_time_s;        /**< [s] from the last target event until the pointing error stays within
                                      settle_tol_deg to the end; -1 when it never does or there is no target */
    double max_wheel_rpm;        /**< [RPM] largest |wheel speed| of the run */
    double rms_att_err_est_deg;  /**< [deg] RMS of the estimate's error (truth vs estimate) from rms_from_s */
    double max_point_err_deg;    /**< [deg] largest pointing error (truth vs target) from point_check_from_s;
                                      a run that touches down counts the error it touched down with,
                                      whenever that was */
    double final_point_err_deg;  /**< [deg] pointing error at the end */
    double final_att_err_est_deg; /**< [deg] estimate error at the end */
    double mag_bias_err_nT[3];   /**< [nT] bias estimate minus truth at the end, per body axis */
    double bias_table_t_s[6];    /**< [s] the bias report's times (10 ... 60 s) */
    double bias_table_err_nT[6][3]; /**< [nT] bias estimate minus truth at those times */
    int bias_table_rows;         /**< rows filled */
    double com_initial_um;       /**< [um] |CoM offset| at the start */
    double com_residual_um;      /**< [um] |CoM offset| at the end (after any balance events) */
    double com_est_um[3];        /**< [um] the executive's CoM estimate at the end */
    double masses_moved_mm[3];   /**< [mm] the fine masses' moves the scenario's balance and masses events
                                      made, summed, along the body axes (printed when it has such an event) */
    int touched_down;            /**< 1 when the bearing reached its tilt limit (Monte Carlo: the runs that did) */
    double touchdown_time_s;     /**< [s] when (-1: never) */
    int final_mode;              /**< adcs_mode_t at the end */
    unsigned safe_entries;       /**< SAFE entries */
    unsigned refused_steps;      /**< steps adcs_step() refused (only after an injected clock jump) */
    double simulated_s;          /**< [s] simulated time */
    double nees_att_mean;        /**< mean NEES of the attitude, e^T P^-1 e, over the estimator instants from
                                      rms_from_s with a running estimate: e the true attitude's error in the
                                      estimator's own coordinates (3-2-1 angles for the EKFs, the MEKF's
                                      rotation vector), P the executive's att_cov_rad2 (3 when consistent) */
    long nees_att_count;         /**< the estimator instants in that mean (0: no figure) */
    unsigned mc_runs;            /**< Monte Carlo: runs */
    unsigned mc_pass;            /**< Monte Carlo: runs meeting the maneuver's figures (max_point_err_deg <=
                                      settle_tol, every wheel below mc_wheel_limit_rpm, no touch-down, and
                                      com_residual_um within mc_max_com_residual_um when that is set) */
    double mc_settle_s[3];       /**< [s] Monte Carlo settle time: median, 95th percentile, max (-1: a run never settled) */
    double mc_point_deg[3];      /**< [deg] max_point_err_deg: median, 95th percentile, max */
    double mc_wheel_rpm[3];      /**< [RPM] max_wheel_rpm: median, 95th percentile, max */
    double mc_com_residual_um[3]; /**< [um] com_residual_um at the end: median, 95th percentile, max */
    unsigned mc_failed;          /**< runs that failed */
    uint64_t mc_failed_seed[8];  /**< the seeds of the first of them (replay: --seed S --set monte_carlo_runs=1) */
} sim_summary_t;

/** The table's true state at a control step, as the CSV log shows it. */
typedef struct {
    double t_s;                     /**< [s] simulated time since the run's start */
    adcs_quat_t q_BN;               /**< true attitude, body B from the local frame N, scalar last */
    adcs_vec3_t omega_BN_B_radps;   /**< [rad/s] true body rate, in B */
    double wheel_radps[SIM_WHEELS]; /**< [rad/s] true wheel speeds */
    adcs_vec3_t mag_bias_B_nT;      /**< [nT] the magnetometer's true bias, in B */
    double tilt_rad;                /**< [rad] the table's tilt from level */
    adcs_vec3_t r_cm_B_m;           /**< [m] the true centre-of-mass offset from the bearing's centre, in B */
} sim_truth_t;

/** The truth of a plant and its sensors. */
void sim_truth_of(const sim_plant_t *plant, const sim_sensors_t *sens, sim_truth_t *truth);

/** One column of the CSV log: its name (the header's) and what it holds, with its unit. */
typedef struct {
    const char *name;    /**< the header's word */
    const char *meaning; /**< [unit] what it holds (doc/csv.md) */
} sim_csv_column_t;

#define SIM_CSV_N_COLUMNS 35U /**< the CSV log's columns */

/** The CSV log's columns, in order (doc/csv.md is generated from it: adcs-sim --csv-markdown). */
extern const sim_csv_column_t SIM_CSV_COLUMNS[SIM_CSV_N_COLUMNS];

/** The CSV log's header line: SIM_CSV_COLUMNS' names. */
void sim_csv_header(FILE *f);

/** The CSV log's columns as a Markdown table (doc/csv.md). */
void sim_csv_markdown(FILE *f);

/** One CSV row: the truth and the flight software's output of the same control step. */
void sim_csv_row(FILE *f, const sim_truth_t *truth, const adcs_output_t *out);

/**
 * The table's side of a run, one control step at a time: the plant, the sensors,
 * the scenario's faults and commands, the CSV log and the run's figures. The
 * in-process run (sim_run) and the LCM table node (sim_node.h) both drive it:
 *
 *     sim_table_init(); while (sim_table_sample(&in) == 0) { ...the OBC steps on in...;
 *     if (sim_table_apply(status, &out) != 0) break; } sim_table_finish();
 */
typedef struct {
    const sim_scenario_t *sc; /**< the scenario (not owned) */
    sim_plant_t plant;        /**< the table */
    sim_sensors_t sens;       /**< its sensors */
    FILE *csv;                /**< the log, or NULL */
    adcs_output_t out;        /**< the last step's output (the balancing recommendation comes from it) */
    sim_summary_t sum;        /**< the figures so far */
    long k;                   /**< control steps applied */
    long steps;               /**< the run's last step */
    long substeps;            /**< plant steps per control step */
    double dt_s;              /**< [s] control period */
    uint32_t ev;              /**< next scenario event */
    double clock_offset_s;    /**< [s] the OBC clock's injected offset */
    double stamp_offset_s[5]; /**< [s] each sensor's clock's injected offset: gyro, accel, mag, sun, tach */
    double stamp_glitch_s[5]; /**< [s] the next sample's injected time-stamp error, once */
    double t_target_s;        /**< [s] the last target command's time (-1: none) */
    double last_bad_s;        /**< [s] the last time the pointing error exceeded the tolerance */
    bool last_ok;             /**< the last step was within the tolerance */
    double sq;                /**< [deg^2] sum of squared estimate errors */
    long nsq;                 /**< their count */
    double nees;              /**< sum of the attitude NEES at the estimator instants */
    long n_nees;              /**< their count */
    double next_table_s;      /**< [s] the bias report's next row */
    bool done;                /**< the run is over */
} sim_table_t;

/**
 * @brief The attitude's NEES e^T P^-1 e at an estimator instant.
 *
 * e is the true attitude's error in the estimator's own error coordinates and P its
 * att_cov_rad2: for the Euler-angle EKFs the 3-2-1 angles, true minus estimate (roll and yaw
 * wrapped to (-pi, pi]); for the MEKF dtheta of q_true = dq(dtheta) (x) q_est. P is factored
 * by Cholesky (an unobserved yaw's variance of pi^2 beside roll's 1e-7 rad^2 is too
 * ill-conditioned for the adjugate inverse).
 * @param[in]  q_true_BN the true attitude at the output's time
 * @param[in]  out       the executive's output
 * @param[out] nees      the NEES (written only on true)
 * @return false (no figure) between estimator steps, without a running estimate
 *         (ADCS_HEALTH_ESTIMATE_OK down) or for a covariance that is not positive definite
 */
bool sim_att_nees(adcs_quat_t q_true_BN, const adcs_output_t *out, double *nees);

/** Set up a run's table. @return 0, or -1 (message in err) */
int sim_table_init(sim_table_t *tab, const sim_scenario_t *sc, FILE *csv, char *err, size_t err_len);

/**
 * @brief The next control step's input: the faults due are applied, the sensors sampled
 *        (time stamps on the OBC's clock) and the scenario's command due, if any, is set
 *        (in->has_command; a balance event also moves the plant's masses).
 * @return 0, or 1 when the run is over
 */
int sim_table_sample(sim_table_t *tab, adcs_input_t *in);

/**
 * @brief The OBC's answer to the step: log it, count it, advance the plant by one
 *        control period under out->wheel_torque_Nm.
 * @param[in] st  what adcs_step() returned (a refusal is an error unless a clock jump was injected)
 * @return 0, 1 when the run is over (the last step, or a touch-down), -1 on error
 */
int sim_table_apply(sim_table_t *tab, adcs_status_t st, const adcs_output_t *out, char *err, size_t err_len);

/** The run's figures. */
void sim_table_finish(sim_table_t *tab, sim_summary_t *sum);

/** The OBC's side: the executive, and the rule for refused steps. */
typedef struct {
    adcs_t adcs;          /**< the executive */
    adcs_output_t out;    /**< the last output (torques zero after a refused step) */
    unsigned refused_run; /**< refused steps in a row */
} sim_obc_t;

/** The scenario's flight configuration: its flight keys, the control period and the table's masses. */
void sim_flight_config(const sim_scenario_t *sc, adcs_config_t *cfg);

/** adcs_init() of the OBC. @return 0, or -1 (the first bad field in bad) */
int sim_obc_init(sim_obc_t *obc, const adcs_config_t *cfg, adcs_config_field_t *bad);

/**
 * @brief One control step: adcs_step() into obc->out. A refused step (the executive
 *        unchanged) commands zero torque, and after 10 refusals in a row the OBC calls
 *        adcs_resync_time(), as doc/examples/obc_main.c does.
 * @return what adcs_step() returned
 */
adcs_status_t sim_obc_step(sim_obc_t *obc, const adcs_input_t *in);

/**
 * @brief Run a scenario. Monte Carlo scenarios run mc_runs variations, run r with
 *        seed + r (its initial attitude, biases, inertia and noise all drawn from
 *        that seed, so `--seed S --set monte_carlo_runs=1` replays it), on mc_jobs
 *        processes; the summary holds the worst case of each figure and the
 *        statistics; csv_dir gets NAME_runs.csv (one row per run) and, for at most
 *        20 runs, each run's log NAME_NNN.csv.
 * @param[in]  csv_dir directory for NAME.csv (Monte Carlo: as above), or NULL for none
 * @param[out] sum     the figures
 * @param[out] err     a message on failure
 * @return 0, or -1 (bad configuration, unwritable log)
 */
int sim_run(const sim_scenario_t *sc, const char *csv_dir, sim_summary_t *sum, char *err, size_t err_len);

/**
 * @brief A Monte Carlo campaign's figures from its runs: the summary (the worst case of each figure, the
 *        pass count, the percentiles, the failed seeds) and, with csv_dir, NAME_runs.csv. sim_run() ends in
 *        it, and a merge of shards calls it on their runs: the same runs give the same figures, bit for bit.
 * @param[in]  sc  the campaign (mc_runs runs, run r of seed + r)
 * @param[in]  all each run's summary, run 0 first
 * @return 0, or -1 (err says why)
 */
int sim_mc_summarise(const sim_scenario_t *sc, const sim_summary_t *all, const char *csv_dir, sim_summary_t *sum,
                     char *err, size_t err_len);

/**
 * @brief One shard of a campaign: runs mc_first_run ... mc_first_run + mc_runs - 1 (each of seed + r, as in
 *        one process), written to path with the scenario (sim_scenario_print) and every run's summary.
 *        The records are this build's binary layout (a header names it): merge with the same build.
 * @return 0, or -1 (err says why; nothing merged from a failed shard)
 */
int sim_run_shard(const sim_scenario_t *sc, const char *path, char *err, size_t err_len);

/**
 * @brief Shards back into their campaign: each read whole and checked (this build's layout, the same
 *        scenario, runs 0 ... N - 1 each exactly once, in any order of the paths).
 * @param[out] sc      the campaign (mc_runs N, mc_first_run 0)
 * @param[out] all_out its runs' summaries (malloc'd, the caller frees), for sim_mc_summarise()
 * @return 0, or -1 (err names the shard and what is wrong)
 */
int sim_mc_merge(const char *const *paths, size_t n_paths, sim_scenario_t *sc, sim_summary_t **all_out, char *err,
                 size_t err_len);

/**
 * Called after every control step of a single run (not Monte Carlo) with the
 * plant, the executive and its output, for checks that need the whole state
 * (the soak test). Return non-zero to stop the run as failed.
 */
typedef int (*sim_observer_t)(void *ctx, const sim_plant_t *plant, const adcs_t *adcs, const adcs_output_t *out);

/** sim_run() of a single run with an observer (NULL: none). */
int sim_run_observed(const sim_scenario_t *sc, const char *csv_dir, sim_summary_t *sum, sim_observer_t observer,
                     void *ctx, char *err, size_t err_len);

/**
 * @brief Median, a percentile (nearest rank) and the max of n > 0 values, sorted in place.
 * @param[in] pct the percentile as a fraction (0.95: the 95th)
 * @param[out] out median, percentile, max
 */
void sim_stats3(double *v, size_t n, double pct, double out[3]);

/** Print the summary as `key: value` lines (and the bias table when the scenario asks). */
void sim_summary_print(FILE *f, const sim_scenario_t *sc, const sim_summary_t *sum);

#endif /* SIM_RUN_H */
