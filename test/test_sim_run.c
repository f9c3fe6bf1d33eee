/**
 * @file test_sim_run.c
 * @brief The shipped scenarios run closed-loop through adcs_step() and reach
 *        their figures (the files in sim/scenarios, doc/validation.md), so that a
 *        regression in the flight code or the simulator fails here. The
 *        Monte Carlo runs fewer seeds than the shipped file; the rest run in full.
 */
#define _POSIX_C_SOURCE 200809L

#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim_run.h"

/* the paper's Table 1, x column [nT] at 10 ... 60 s (bias 2000 nT) */
static const double TABLE1_X[6] = {-5.4249, -1.4951, -0.4452, -0.1334, -0.0400, -0.0120};

static sim_scenario_t sc;

static void run(const char *name, sim_summary_t *sum)
{
    char path[512];
    char err[256];
    (void)snprintf(path, sizeof(path), "%s/%s.scn", ADCS_SIM_SCENARIOS, name);
    sim_scenario_default(&sc);
    if (sim_scenario_load(&sc, path, err, sizeof(err)) != 0) {
        fail_msg("%s", err);
    }
    if (sim_run(&sc, NULL, sum, err, sizeof(err)) != 0) {
        fail_msg("%s: %s", name, err);
    }
    print_message("%-22s settle %6.2f s, wheels <= %6.1f RPM, rms est %.3f deg, point <= %.3f deg, "
                  "bias err %.1f %.1f %.1f nT\n",
                  name, sum->settle_time_s, sum->max_wheel_rpm, sum->rms_att_err_est_deg, sum->max_point_err_deg,
                  sum->mag_bias_err_nT[0], sum->mag_bias_err_nT[1], sum->mag_bias_err_nT[2]);
}

static void test_maneuver(void **state)
{
    sim_summary_t s;
    (void)state;
    run("maneuver", &s);
    /* Figs. 5-6: settled within 60 s, <= 0.5 deg from 60 s on, wheels below 1000 RPM */
    assert_true((s.settle_time_s >= 0.0) && (s.settle_time_s <= 60.0));
    assert_true(s.max_point_err_deg <= 0.5);
    /* and at the figure measured: seeds 1-10 give 0.12 ... 0.32 deg (seed 1: 0.14); a quarter above their worst */
    assert_true(s.max_point_err_deg <= 0.40);
    assert_true(s.max_wheel_rpm < 1000.0);
    assert_true(s.simulated_s >= 90.0);
    assert_int_equal(s.touched_down, 0);
    assert_int_equal(s.final_mode, ADCS_MODE_POINT);
}

static void test_successive(void **state)
{
    sim_summary_t s;
    (void)state;
    run("successive", &s);
    /* Figs. 7-8: every maneuver done, far from the wheels' 9240 RPM (the realistic table's unknown friction
     * and CoM residual, held by the wheels over the 400 s, take them to about 1,080 RPM; the idealised
     * world's 900) */
    assert_true(s.max_wheel_rpm < 1500.0);
    assert_true(s.max_point_err_deg <= 0.375); /* seeds 1-10: 0.12 ... 0.30 deg; a quarter above their worst */
    assert_int_equal(s.safe_entries, 0U);
}

static void test_estimators(void **state)
{
    const char *names[3] = {"svd_ekf", "mekf", "conventional_ekf"};
    size_t i;
    (void)state;
    for (i = 0U; i < 3U; i++) {
        sim_summary_t s;
        run(names[i], &s);
        /* Fig. 9: RMS estimation error <= 1 deg after 30 s; and at the figures measured, a quarter above the
         * worst of seeds 1-10 (RMS 0.38, 0.11, 0.27 deg; pointing 0.32, 0.27, 0.31 deg) */
        assert_true(s.rms_att_err_est_deg <= 1.0);
        assert_true(s.rms_att_err_est_deg <= ((const double[3]){0.48, 0.14, 0.34})[i]);
        assert_true(s.max_point_err_deg <= ((const double[3]){0.40, 0.34, 0.39})[i]);
        /* the NEES at the 1 Hz estimator's instants from 30 s to 90 s, not at the 10 Hz steps */
        assert_int_equal(s.nees_att_count, 61);
        print_message("%-22s attitude NEES %.3f over %ld estimator instants\n", names[i], s.nees_att_mean,
                      s.nees_att_count);
        /* both sides, at the spread of seeds 1-10 (SVD-aided EKF 0.40-0.56, MEKF 1.56-6.68, conventional EKF
         * 0.10-0.25; 3 would be consistent: the Euler-angle EKFs' covariances are pessimistic, doc/validation.md):
         * a covariance that grows or shrinks from what the filter gives now fails either way */
        assert_true(s.nees_att_mean >= ((const double[3]){0.30, 1.0, 0.07})[i]);
        assert_true(s.nees_att_mean <= ((const double[3]){0.70, 8.5, 0.32})[i]);
        if (i < 2U) {
            /* the injected (2000, 3000, 1000) nT bias is learnt in the loop: within 4 x the
             * 0.25 sigma = 25 nT floor of the filter per axis */
            size_t j;
            for (j = 0U; j < 3U; j++) {
                assert_true(fabs(s.mag_bias_err_nT[j]) < 100.0);
            }
        }
    }
}

/*
 * The consistency figure by hand: e^T P^-1 e in each estimator's own error coordinates with a
 * covariance that is not diagonal, and no figure between estimator steps, without a running
 * estimate or for a covariance that is not positive definite.
 */
static void test_att_nees_by_hand(void **state)
{
    adcs_output_t out;
    adcs_euler321_t est = {0.1, 0.2, 3.1};
    adcs_euler321_t tru = {0.102, 0.199, 3.11 - (2.0 * ADCS_PI)}; /* yaw across +-pi: wrapped to +0.01 */
    adcs_quat_t q_true;
    double nees = -1.0;
    (void)state;
    (void)memset(&out, 0, sizeof(out));
    out.estimator = ADCS_EST_SVD_EKF;
    out.estimated = true;
    out.health = ADCS_HEALTH_ESTIMATE_OK;
    out.q_BN = adcs_euler321_to_quat(est);
    out.att_cov_rad2 = (adcs_mat3_t){{{4e-6, 1e-6, 0.0}, {1e-6, 2e-6, 0.0}, {0.0, 0.0, 1e-4}}};
    /* e = (0.002, -0.001, 0.01): roll-pitch block 16/7 (its inverse [[2, -1], [-1, 4]] / 7e-6), yaw 1 */
    assert_true(sim_att_nees(adcs_euler321_to_quat(tru), &out, &nees));
    assert_close(nees, (16.0 / 7.0) + 1.0, 1e-6);
    /* the MEKF: dtheta = (0.003, -0.002, 0.001) of q_true = dq (x) q_est, P = diag(1, 4, 1) 1e-6 */
    out.estimator = ADCS_EST_MEKF;
    out.att_cov_rad2 = (adcs_mat3_t){{{1e-6, 0.0, 0.0}, {0.0, 4e-6, 0.0}, {0.0, 0.0, 1e-6}}};
    q_true = adcs_quat_mul(adcs_quat_from_rotvec(adcs_vec3(0.003, -0.002, 0.001)), out.q_BN);
    assert_true(sim_att_nees(q_true, &out, &nees));
    assert_close(nees, 9.0 + 1.0 + 1.0, 1e-6);
    /* the same error read as Euler angles would be another figure: the coordinates matter */
    out.estimator = ADCS_EST_CONV_EKF;
    assert_true(sim_att_nees(q_true, &out, &nees));
    assert_true(fabs(nees - 11.0) > 0.5);
    /* no figure, and nees untouched */
    nees = -1.0;
    out.estimated = false;
    assert_false(sim_att_nees(q_true, &out, &nees));
    out.estimated = true;
    out.health = 0U;
    assert_false(sim_att_nees(q_true, &out, &nees));
    out.health = ADCS_HEALTH_ESTIMATE_OK;
    out.att_cov_rad2.m[1][1] = -1e-6;
    assert_false(sim_att_nees(q_true, &out, &nees));
    assert_close(nees, -1.0, 0.0);
}

static void test_mag_calibration_noise_free(void **state)
{
    sim_summary_t s;
    int i;
    (void)state;
    run("mag_calibration", &s);
    assert_int_equal(s.bias_table_rows, 6);
    for (i = 0; i < 6; i++) {
        const double *e = s.bias_table_err_nT[i];
        /* noise-free: every axis decays alike, x : y : z = 2000 : 3000 : 1000 */
        assert_close(e[1], 1.5 * e[0], 1e-3 * fabs(e[0]) + 1e-6);
        assert_close(e[2], 0.5 * e[0], 1e-3 * fabs(e[0]) + 1e-6);
        /* Table 1 with the paper's ratios; the executive's first update is at t = 0 (the
         * paper's at 1 s), so each row is one update further on: below the paper's value
         * and above the next update's (at most 1.25 x smaller per update in this range) */
        assert_true(e[0] < 0.0);
        assert_true(fabs(e[0]) <= fabs(TABLE1_X[i]));
        assert_true(fabs(e[0]) >= fabs(TABLE1_X[i]) / 1.25);
    }
}

/*
 * The same hold with the wheels' friction (the simulator's default, 2e-4 N m Coulomb and
 * 2e-7 N m s/rad viscous). With the paper's PD alone (no disturbance observer, no online
 * friction): uncompensated, the PD holds it as a 2.8 deg error; with the flight software told
 * the friction, within 0.01 deg; told 20% too little, the error is 20% of the uncompensated
 * one. With the defaults (the observers on) and nothing told: within 0.01 deg, and each
 * observer alone within 0.05 deg.
 */
static void friction_case(double told, const char *dob, const char *tau, double *err)
{
    char path[512];
    char v[64];
    char err_msg[256];
    sim_summary_t sum;
    (void)snprintf(path, sizeof(path), "%s/mag_calibration.scn", ADCS_SIM_SCENARIOS);
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_load(&sc, path, err_msg, sizeof(err_msg)), 0);
    (void)snprintf(v, sizeof(v), "%.17g", told * sc.plant.wheel.coulomb_Nm);
    assert_int_equal(sim_scenario_set(&sc, "flight_wheel_coulomb_Nm", v, err_msg, sizeof(err_msg)), 0);
    (void)snprintf(v, sizeof(v), "%.17g", told * sc.plant.wheel.viscous_Nm_per_radps);
    assert_int_equal(sim_scenario_set(&sc, "flight_wheel_viscous_Nmsprad", v, err_msg, sizeof(err_msg)), 0);
    assert_int_equal(sim_scenario_set(&sc, "disturbance_observer", dob, err_msg, sizeof(err_msg)), 0);
    assert_int_equal(sim_scenario_set(&sc, "flight_wheel_friction_tau_s", tau, err_msg, sizeof(err_msg)), 0);
    assert_int_equal(sim_run(&sc, NULL, &sum, err_msg, sizeof(err_msg)), 0);
    *err = sum.max_point_err_deg;
}

static void test_friction_compensated(void **state)
{
    const double told[3] = {0.0, 1.0, 0.8};
    double err[3];
    double observed[3];
    size_t i;
    (void)state;
    for (i = 0U; i < 3U; i++) {
        friction_case(told[i], "off", "0", &err[i]);
    }
    friction_case(0.0, "on", "1", &observed[0]);
    friction_case(0.0, "off", "1", &observed[1]);
    friction_case(0.0, "on", "0", &observed[2]);
    print_message("friction, the paper's PD: pointing error %.3f deg uncompensated, %.4f deg compensated, %.3f deg "
                  "told 80%%; not told, with both observers %.4f deg, the wheels' alone %.4f, the torque's alone "
                  "%.4f\n",
                  err[0], err[1], err[2], observed[0], observed[1], observed[2]);
    assert_true(err[0] > 2.0);
    assert_true(err[1] < 0.01);
    assert_close(err[2], 0.2 * err[0], 0.05 * err[0]);
    assert_true(observed[0] < 0.01);
    assert_true(observed[1] < 0.05);
    assert_true(observed[2] < 0.05);
}

static void test_mag_calibration_with_noise(void **state)
{
    sim_summary_t s;
    size_t j;
    (void)state;
    run("mag_calibration_noise", &s);
    /* sigma = 100 nT: the filter's floor is 0.25 sigma per axis; 4 x that bounds the error */
    for (j = 0U; j < 3U; j++) {
        assert_true(fabs(s.mag_bias_err_nT[j]) < 100.0);
    }
}

static void test_balance(void **state)
{
    sim_summary_t s;
    (void)state;
    run("balance", &s);
    print_message("balance: CoM %.3f um -> %.3f um\n", s.com_initial_um, s.com_residual_um);
    assert_close(s.com_initial_um, sqrt((28.0 * 28.0) + (22.0 * 22.0) + (17.0 * 17.0)), 1e-9);
    assert_true(s.com_residual_um <= 0.75); /* seeds 1-10: 0.11 ... 0.59 um of the 39.5 um (seed 1: 0.33) */
    assert_int_equal(s.touched_down, 0);
    assert_int_equal(s.safe_entries, 0U);
    /* after the correction the estimate followed the masses: it is near the residual */
    assert_true(sqrt((s.com_est_um[0] * s.com_est_um[0]) + (s.com_est_um[1] * s.com_est_um[1]) +
                     (s.com_est_um[2] * s.com_est_um[2])) < 4.0);
    /* the masses moved by the recommendation: M / m_b = 226.1 (mm of travel per mm of offset), against the offset
       (-6.331, -4.974, -3.844) mm, to the estimate's error (0.75 um of offset is 0.17 mm) */
    print_message("balance: masses moved (%.3f, %.3f, %.3f) mm\n", s.masses_moved_mm[0], s.masses_moved_mm[1],
                  s.masses_moved_mm[2]);
    assert_close(s.masses_moved_mm[0], -6.331, 0.17);
    assert_close(s.masses_moved_mm[1], -4.974, 0.17);
    assert_close(s.masses_moved_mm[2], -3.844, 0.17);
}

static void test_masses_moved_by_hand(void **state)
{
    /* the paper's offset cancelled by hand, x only: M r / m_b = 22.61 * 28e-6 / 0.1 = 6.3308 mm */
    sim_summary_t s;
    char err[256];
    (void)state;
    sim_scenario_default(&sc);
    sc.duration_s = 2.0;
    assert_int_equal(sim_scenario_set(&sc, "event", "1 masses -6.3308 0 0", err, sizeof(err)), 0);
    assert_int_equal(sim_run(&sc, NULL, &s, err, sizeof(err)), 0);
    assert_close(s.com_residual_um, sqrt((22.0 * 22.0) + (17.0 * 17.0)), 1e-3);
    /* the summary says what the operator moved */
    assert_close(s.masses_moved_mm[0], -6.3308, 1e-12);
    assert_close(s.masses_moved_mm[1], 0.0, 0.0);
    assert_close(s.masses_moved_mm[2], 0.0, 0.0);
}

static void test_monte_carlo(void **state)
{
    char path[512];
    char err[256];
    sim_summary_t one_job;
    sim_summary_t two_jobs;
    sim_summary_t replay;
    (void)state;
    (void)snprintf(path, sizeof(path), "%s/monte_carlo.scn", ADCS_SIM_SCENARIOS);
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_load(&sc, path, err, sizeof(err)), 0);
    assert_int_equal(sc.mc_runs, 20U);
    sc.mc_jobs = 2U;
    assert_int_equal(sim_run(&sc, NULL, &two_jobs, err, sizeof(err)), 0);
    sc.mc_jobs = 1U;
    assert_int_equal(sim_run(&sc, NULL, &one_job, err, sizeof(err)), 0);
    print_message("monte carlo: %u of %u pass; pointing p50 %.3f p95 %.3f max %.3f deg; settle p95 %.1f s; "
                  "wheels max %.1f RPM; NEES %.2f\n",
                  one_job.mc_pass, one_job.mc_runs, one_job.mc_point_deg[0], one_job.mc_point_deg[1],
                  one_job.mc_point_deg[2], one_job.mc_settle_s[1], one_job.mc_wheel_rpm[2], one_job.nees_att_mean);
    /* the same runs on one process or two */
    assert_memory_equal(&one_job, &two_jobs, sizeof(one_job));
    assert_int_equal(one_job.mc_runs, 20U);
    assert_int_equal(one_job.mc_pass + one_job.mc_failed, 20U);
    /* all 20 of these seeds pass (1.000 over 1000 runs, doc/validation.md) */
    assert_int_equal(one_job.mc_pass, 20U);
    assert_true(one_job.mc_wheel_rpm[2] < 1000.0);
    assert_true((one_job.mc_point_deg[0] <= one_job.mc_point_deg[1]) &&
                (one_job.mc_point_deg[1] <= one_job.mc_point_deg[2]));
    /* a failed run replays from its seed alone: held to 0.1 deg, some of the 20 fail, and the first
     * of them, run alone from its seed, fails with the same figure */
    sc.settle_tol_rad = 0.1 * (ADCS_PI / 180.0);
    assert_int_equal(sim_run(&sc, NULL, &two_jobs, err, sizeof(err)), 0);
    assert_true(two_jobs.mc_failed > 0U);
    sc.seed = two_jobs.mc_failed_seed[0];
    sc.mc_runs = 1U;
    assert_int_equal(sim_run(&sc, NULL, &replay, err, sizeof(err)), 0);
    assert_int_equal(replay.mc_pass, 0U);
    assert_int_equal(replay.mc_failed_seed[0], two_jobs.mc_failed_seed[0]);
    assert_true(replay.max_point_err_deg > 0.1);
}

/** A shipped scenario into sc, as it is. */
static void load_shipped(const char *name)
{
    char path[512];
    char err[256];
    (void)snprintf(path, sizeof(path), "%s/%s.scn", ADCS_SIM_SCENARIOS, name);
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_load(&sc, path, err, sizeof(err)), 0);
}

/*
 * More runs than the children's pipes hold (each a 64-KiB pipe; a result is a run number and a
 * summary): the parent reads the pipes as they fill (poll), so that no child waits for another's
 * to be drained, and every result arrives whole and in its place: the same summary as one process.
 */
static void test_monte_carlo_pipes_read_as_they_come(void **state)
{
    char err[256];
    static sim_summary_t one_job;
    static sim_summary_t two_jobs;
    (void)state;
    load_shipped("monte_carlo");
    assert_int_equal(sim_scenario_set(&sc, "duration_s", "0.5", err, sizeof(err)), 0);
    sc.mc_runs = (uint32_t)((3U * 65536U) / sizeof(sim_summary_t)) + 1U;
    sc.mc_jobs = 2U;
    assert_int_equal(sim_run(&sc, NULL, &two_jobs, err, sizeof(err)), 0);
    sc.mc_jobs = 1U;
    assert_int_equal(sim_run(&sc, NULL, &one_job, err, sizeof(err)), 0);
    print_message("%u Monte Carlo runs of %zu-byte results through two pipes\n", sc.mc_runs, sizeof(sim_summary_t));
    assert_int_equal(one_job.mc_runs, sc.mc_runs);
    assert_memory_equal(&one_job, &two_jobs, sizeof(one_job));
}

/** A shipped scenario into sc, in the realistic setting, with the given estimator. */
static void load_realistic(const char *name, const char *estimator)
{
    char err[256];
    load_shipped(name);
    assert_int_equal(sim_scenario_set(&sc, "setting", "realistic", err, sizeof(err)), 0);
    assert_int_equal(sim_scenario_set(&sc, "estimator", estimator, err, sizeof(err)), 0);
}

/*
 * The Monte Carlo's 20 seeds (realistic as shipped: datasheet sensors, the Earth's rate, wheel
 * friction unknown to the flight software, a 1-um CoM residual with its torque, the drag, the
 * bearing's torque, the motors' field and dead band; test_monte_carlo runs the SVD-aided EKF) with
 * the MEKF, and with the SVD-aided EKF in the paper's idealised world named explicitly: every run
 * passes, none touches down (1,000 runs: doc/validation.md).
 */
static void test_monte_carlo_mekf_and_ideal(void **state)
{
    const char *what[2] = {"realistic, mekf", "ideal, svd_ekf"};
    char err[256];
    (void)state;
    for (size_t e = 0U; e < 2U; e++) {
        sim_summary_t sum;
        load_shipped("monte_carlo");
        if (e == 0U) {
            assert_int_equal(sim_scenario_set(&sc, "estimator", "mekf", err, sizeof(err)), 0);
        } else {
            assert_int_equal(sim_scenario_set(&sc, "setting", "ideal", err, sizeof(err)), 0);
            assert_int_equal(sim_scenario_set(&sc, "gravity_torque", "off", err, sizeof(err)), 0);
            assert_int_equal(sim_scenario_set(&sc, "wheel_coulomb_Nm", "0", err, sizeof(err)), 0);
            assert_int_equal(sim_scenario_set(&sc, "wheel_viscous_Nmsprad", "0", err, sizeof(err)), 0);
        }
        sc.mc_jobs = 2U;
        assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
        print_message("monte carlo, %s: %u of %u pass; pointing p50 %.3f p95 %.3f max %.3f deg; touch-downs %d\n",
                      what[e], sum.mc_pass, sum.mc_runs, sum.mc_point_deg[0], sum.mc_point_deg[1], sum.mc_point_deg[2],
                      sum.touched_down);
        assert_int_equal(sum.mc_runs, 20U);
        assert_int_equal(sum.mc_pass, 20U);
        assert_int_equal(sum.touched_down, 0);
        assert_true(sum.mc_point_deg[2] <= 0.5);
    }
}

/*
 * The turn-on gyro calibration's Monte Carlo (turn_on.scn): each run's gyro has a turn-on bias
 * within the MPU-6050's +-20 deg/s; the table rests 15 s in STANDBY, then slews. With the
 * SVD-aided EKF and with the MEKF the 20 runs pass, none touches down (1,000 runs:
 * doc/validation.md); without the calibration none would (the tracker's prior is 5e-4 rad/s).
 */
static void test_monte_carlo_turn_on_bias(void **state)
{
    const char *est[2] = {"svd_ekf", "mekf"};
    char err[256];
    (void)state;
    for (size_t e = 0U; e < 2U; e++) {
        sim_summary_t sum;
        load_shipped("turn_on");
        assert_int_equal(sim_scenario_set(&sc, "estimator", est[e], err, sizeof(err)), 0);
        sc.mc_jobs = 2U;
        assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
        print_message("turn-on gyro bias monte carlo, %s: %u of %u pass; pointing p50 %.3f max %.3f deg; "
                      "touch-downs %d\n",
                      est[e], sum.mc_pass, sum.mc_runs, sum.mc_point_deg[0], sum.mc_point_deg[2], sum.touched_down);
        assert_int_equal(sum.mc_runs, 20U);
        assert_int_equal(sum.mc_pass, 20U);
        assert_int_equal(sum.touched_down, 0);
    }
    /* the same without the calibration: the bias is beyond the tracker */
    load_shipped("turn_on");
    assert_int_equal(sim_scenario_set(&sc, "gyro_cal_s", "0", err, sizeof(err)), 0);
    sc.mc_runs = 4U;
    {
        sim_summary_t sum;
        assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
        print_message("without the calibration: %u of %u pass\n", sum.mc_pass, sum.mc_runs);
        assert_int_equal(sum.mc_pass, 0U);
    }
}

/* When BALANCED or BALANCE_FAILED first shows, and SAFE. */
typedef struct {
    double t_balanced_s;
    double t_failed_s;
    double t_safe_s;
} balance_obs_t;

static int observe_balance(void *ctx, const sim_plant_t *plant, const adcs_t *a, const adcs_output_t *out)
{
    balance_obs_t *o = ctx;
    (void)a;
    if ((o->t_balanced_s < 0.0) && ((out->health & ADCS_HEALTH_BALANCED) != 0U)) {
        o->t_balanced_s = plant->t_s;
    }
    if ((o->t_failed_s < 0.0) && ((out->health & ADCS_HEALTH_BALANCE_FAILED) != 0U)) {
        o->t_failed_s = plant->t_s;
    }
    if ((o->t_safe_s < 0.0) && (out->mode == ADCS_MODE_SAFE)) {
        o->t_safe_s = plant->t_s;
    }
    return 0;
}

/*
 * The soak on the realistic table (soak_realistic.scn): balanced first by mode BALANCE, then 6 hours
 * of POINT at 78 N. Seeds 1-4: pointing from 3,700 s 0.218-0.256 deg, wheels 3,150-3,611 RPM,
 * residual 0.086-0.310 um; the bounds are those with room for the seed (about 35%), not the
 * scenario's 0.5 deg.
 */
static void test_soak_realistic(void **state)
{
    char err[256];
    sim_summary_t sum;
    (void)state;
    load_shipped("soak_realistic");
    assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
    print_message("realistic soak, 6 h: pointing <= %.3f deg from 3700 s, wheels <= %.0f RPM, residual %.3f um, "
                  "SAFE entries %u\n",
                  sum.max_point_err_deg, sum.max_wheel_rpm, sum.com_residual_um, sum.safe_entries);
    assert_int_equal(sum.touched_down, 0);
    assert_int_equal(sum.safe_entries, 0U);
    assert_int_equal(sum.final_mode, ADCS_MODE_POINT);
    assert_true(sum.com_residual_um <= 1.0);
    assert_true(sum.max_point_err_deg <= 0.35);
    assert_true(sum.max_wheel_rpm <= 4500.0);
}

/*
 * Automatic balancing (auto_balance.scn): from (60, 60, 200) um on the realistic table, and from
 * the top-heavy (-60, 60, -200) um, the executive balances by itself to a true residual within
 * 1 um, the table never touching down, and ends in POINT holding level with health BALANCED. From (250, 0, 0) um, whose gravity
 * torque (0.055 N m) is beyond what the wheels hold, it says so (BALANCE_FAILED) and goes to
 * SAFE before any touch-down (1,000 runs over offsets up to (60, 60, 200) um: doc/validation.md).
 */
static void test_automatic_balancing(void **state)
{
    char err[256];
    sim_summary_t sum;
    balance_obs_t o = {-1.0, -1.0, -1.0};
    (void)state;
    load_shipped("auto_balance");
    assert_int_equal(sim_run_observed(&sc, NULL, &sum, observe_balance, &o, err, sizeof(err)), 0);
    print_message("balancing from (60, 60, 200) um: residual %.3f um, balanced at %.0f s, wheels <= %.0f RPM, "
                  "touched down %d\n",
                  sum.com_residual_um, o.t_balanced_s, sum.max_wheel_rpm, sum.touched_down);
    assert_true(sum.com_residual_um <= 1.0);
    assert_int_equal(sum.touched_down, 0);
    assert_int_equal(sum.safe_entries, 0U);
    assert_int_equal(sum.final_mode, ADCS_MODE_POINT);
    assert_true(o.t_balanced_s > 0.0);
    assert_true(o.t_failed_s < 0.0);
    /* top-heavy: an inverted pendulum six times stiffer than the PD's K_p, its vertical offset moved
     * from the level hold (rolling it first filled the wheels in 2 of 1,000 runs) */
    o = (balance_obs_t){-1.0, -1.0, -1.0};
    load_shipped("auto_balance");
    assert_int_equal(sim_scenario_set(&sc, "com_offset_um", "-60 60 -200", err, sizeof(err)), 0);
    assert_int_equal(sim_run_observed(&sc, NULL, &sum, observe_balance, &o, err, sizeof(err)), 0);
    print_message("balancing from (-60, 60, -200) um: residual %.3f um, balanced at %.0f s, wheels <= %.0f RPM\n",
                  sum.com_residual_um, o.t_balanced_s, sum.max_wheel_rpm);
    assert_true(sum.com_residual_um <= 1.0);
    assert_int_equal(sum.touched_down, 0);
    assert_true(o.t_balanced_s > 0.0);
    /* too large for the wheels */
    o = (balance_obs_t){-1.0, -1.0, -1.0};
    load_shipped("auto_balance");
    assert_int_equal(sim_scenario_set(&sc, "com_offset_um", "250 0 0", err, sizeof(err)), 0);
    assert_int_equal(sim_run_observed(&sc, NULL, &sum, observe_balance, &o, err, sizeof(err)), 0);
    print_message("balancing from (250, 0, 0) um: BALANCE_FAILED at %.1f s, SAFE at %.1f s, touched down %d at %.1f s\n",
                  o.t_failed_s, o.t_safe_s, sum.touched_down, sum.touchdown_time_s);
    assert_true(o.t_failed_s > 0.0);
    assert_true((o.t_safe_s >= o.t_failed_s) && (o.t_safe_s < (o.t_failed_s + 0.2)));
    assert_true(!sum.touched_down || (sum.touchdown_time_s > o.t_safe_s));
    assert_true(o.t_balanced_s < 0.0);
}

/*
 * Started at night (23:00 UTC at the lab) with the paper's magnetometer bias (2000, 3000, 1000)
 * nT in the realistic setting: no Sun, so no calibration attitude; the bias KF learns from the
 * field's magnitude and its up component (no attitude), and the SVD-aided EKF holds the
 * maneuver (4.2 deg RMS before, when the bias waited for the Sun). The MEKF learns its own.
 */
static void test_night_with_the_papers_bias(void **state)
{
    const char *est[2] = {"svd_ekf", "mekf"};
    char err[256];
    (void)state;
    for (size_t e = 0U; e < 2U; e++) {
        sim_summary_t sum;
        load_realistic("maneuver", est[e]);
        assert_int_equal(sim_scenario_set(&sc, "start_utc", "2024-06-20T23:00:00", err, sizeof(err)), 0);
        assert_int_equal(sim_scenario_set(&sc, "mag_bias_nT", "2000 3000 1000", err, sizeof(err)), 0);
        assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
        print_message("night, the paper's bias, %s: estimate RMS %.3f deg, pointing <= %.3f deg from 60 s, bias error "
                      "%.0f %.0f %.0f nT\n",
                      est[e], sum.rms_att_err_est_deg, sum.max_point_err_deg, sum.mag_bias_err_nT[0],
                      sum.mag_bias_err_nT[1], sum.mag_bias_err_nT[2]);
        assert_true(sum.rms_att_err_est_deg <= 1.0);
        assert_true(sum.max_point_err_deg <= 0.5);
        assert_int_equal(sum.touched_down, 0);
        for (size_t i = 0U; i < 3U; i++) {
            assert_true(fabs(sum.mag_bias_err_nT[i]) < 200.0);
        }
    }
}

/* one run (seed) of the realistic Monte Carlo started at night at the lab (23:00 UTC), with the estimator */
static sim_summary_t night_monte_carlo_run(const char *estimator, const char *seed)
{
    sim_summary_t sum;
    char err[256];

    load_realistic("monte_carlo", estimator);
    assert_int_equal(sim_scenario_set(&sc, "start_utc", "2024-06-20T23:00:00", err, sizeof(err)), 0);
    assert_int_equal(sim_scenario_set(&sc, "seed", seed, err, sizeof(err)), 0);
    assert_int_equal(sim_scenario_set(&sc, "monte_carlo_runs", "1", err, sizeof(err)), 0);
    assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
    return sum;
}

/*
 * The night Monte Carlo's runs in which the SVD-aided EKF took the gyro raw (seeds 6 and 51 of the lab's
 * night: 0.558 and 0.504 deg from 60 s before): the gyro-bias tracker beside it waited for the Sun to
 * start; now it runs on the magnetometer and gravity at night and follows the gyro's bias there too
 * (0.224 and 0.250 deg).
 */
static void test_night_svd_tracks_the_gyro_bias(void **state)
{
    const char *seeds[2] = {"6", "51"};
    (void)state;
    for (size_t k = 0U; k < 2U; k++) {
        sim_summary_t sum = night_monte_carlo_run("svd_ekf", seeds[k]);
        print_message("night Monte Carlo, seed %s, SVD-aided EKF: pointing <= %.3f deg from 60 s, estimate RMS %.3f deg\n",
                      seeds[k], sum.max_point_err_deg, sum.rms_att_err_est_deg);
        assert_true(sum.max_point_err_deg <= 0.35);
        assert_int_equal(sum.touched_down, 0);
    }
}

/* one run of the Monte Carlo at a site, a time and a target of tools/variants.py's, with the estimator */
static sim_summary_t variant_run(const char *estimator, const char *const where[5])
{
    static const char *const keys[5] = {"site_lat_deg", "site_lon_deg", "start_utc", "event", "seed"};
    sim_summary_t sum;
    char err[256];

    load_realistic("monte_carlo", estimator);
    for (size_t i = 0U; i < 5U; i++) {
        assert_int_equal(sim_scenario_set(&sc, keys[i], where[i], err, sizeof(err)), 0);
    }
    assert_int_equal(sim_scenario_set(&sc, "monte_carlo_runs", "1", err, sizeof(err)), 0);
    assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
    return sum;
}

/*
 * Night variants of the Monte Carlo variants (tools/variants.py --scenario monte_carlo, seed 1;
 * doc/validation.md, "Why the MEKF missed that bound"). Variant 20, a Lapland winter night: with the
 * MEKF 1.48 deg from 60 s before its magnetometer model went to second order, its night start's heading
 * sigma to the bias over the horizontal field and gravity's update before the magnetometer's (0.67 deg
 * now); with the SVD-aided EKF 1.71 deg before its Wahba solution's magnetometer took the tracker's bias
 * weighted with the bias KF's (0.46 deg). Variant 124, an Alaskan summer night (the Sun 5.5 deg up,
 * outside the fine sensor's view), with the SVD-aided EKF: 1.83 deg before, 0.38 deg now.
 */
static void test_night_variants(void **state)
{
    static const char *const lapland[5] = {"67.58", "25.30", "2022-12-20T16:02:00", "0 target -7.3 -9.2 -70.6", "7094"};
    static const char *const alaska[5] = {"64.78", "151.09", "2022-07-24T17:56:00", "0 target -23.9 -28.2 -16.3",
                                          "6919"};
    const char *const *where[3] = {lapland, lapland, alaska};
    const char *est[3] = {"mekf", "svd_ekf", "svd_ekf"};
    const double bound_deg[3] = {1.0, 0.8, 0.8};
    (void)state;
    for (size_t i = 0U; i < 3U; i++) {
        sim_summary_t sum = variant_run(est[i], where[i]);
        print_message("variant %s, %s: pointing <= %.3f deg from 60 s, estimate RMS %.3f deg\n",
                      (i < 2U) ? "20" : "124", est[i], sum.max_point_err_deg, sum.rms_att_err_est_deg);
        assert_true(sum.max_point_err_deg <= bound_deg[i]);
        assert_true(sum.rms_att_err_est_deg <= 1.0);
        assert_int_equal(sum.touched_down, 0);
    }
}

/*
 * McMurdo's polar night (doc/validation.md), the maneuver with seed 9 and the SVD-aided EKF: the
 * gyro-bias tracker's magnetometer bias runs away to about 5,000 nT in a field within 10 deg of the
 * vertical, while the bias KF's stays within 500 nT. Weighted with it regardless, the Wahba solution's
 * magnetometer took the runaway: 28.7 deg from 60 s. The weighting now waits for the two to agree within
 * their covariances (adcs_biaskf_weighted's gate): 5.94 deg. Not the 1 deg of a
 * variant (a horizontal field of 10,500 nT and the bias left to its noise), but not the runaway.
 */
static void test_night_weak_field_tracker_gated(void **state)
{
    char err[256];
    sim_summary_t sum;
    (void)state;
    load_realistic("maneuver", "svd_ekf");
    assert_int_equal(sim_scenario_set(&sc, "site_lat_deg", "-77.85", err, sizeof(err)), 0);
    assert_int_equal(sim_scenario_set(&sc, "site_lon_deg", "166.67", err, sizeof(err)), 0);
    assert_int_equal(sim_scenario_set(&sc, "start_utc", "2024-06-21T12:00:00", err, sizeof(err)), 0);
    assert_int_equal(sim_scenario_set(&sc, "seed", "9", err, sizeof(err)), 0);
    assert_int_equal(sim_run(&sc, NULL, &sum, err, sizeof(err)), 0);
    print_message("McMurdo, seed 9, SVD-aided EKF: pointing <= %.3f deg from 60 s, estimate RMS %.3f deg\n",
                  sum.max_point_err_deg, sum.rms_att_err_est_deg);
    assert_true(sum.max_point_err_deg <= 8.0);
    assert_int_equal(sum.touched_down, 0);
}

/*
 * The night Monte Carlo's runs in which the MEKF's heading ran away (seeds 94, 231 and 796 of
 * 1,000: 4.8, 6.1 and 4.4 deg from 60 s before): its own magnetometer-bias states and the
 * heading learnt together settled on a wrong pair while the bias KF's attitude-independent
 * estimate was right; now it takes that estimate over while it is the more certain. Seed 94's
 * filter, whose every magnetometer sample was refused, restarted its attitude; since the night's
 * start holds the bias's uncertainty it no longer loses them (test_adcs takes the restart).
 */
static void test_night_mekf_heading_holds(void **state)
{
    const char *seeds[3] = {"94", "231", "796"};
    (void)state;
    for (size_t k = 0U; k < 3U; k++) {
        sim_summary_t sum = night_monte_carlo_run("mekf", seeds[k]);
        print_message("night Monte Carlo, seed %s, MEKF: pointing <= %.3f deg from 60 s, estimate RMS %.3f deg\n",
                      seeds[k], sum.max_point_err_deg, sum.rms_att_err_est_deg);
        assert_true(sum.max_point_err_deg <= 0.5);
        assert_true(sum.rms_att_err_est_deg <= 0.5);
        assert_int_equal(sum.touched_down, 0);
    }
}

static void test_deterministic_and_seeded(void **state)
{
    sim_summary_t a;
    sim_summary_t b;
    char err[256];
    (void)state;
    run("svd_ekf", &a);
    assert_int_equal(sim_run(&sc, NULL, &b, err, sizeof(err)), 0);
    assert_memory_equal(&a, &b, sizeof(a));
    sc.seed = 12345U;
    assert_int_equal(sim_run(&sc, NULL, &b, err, sizeof(err)), 0);
    assert_true(a.rms_att_err_est_deg != b.rms_att_err_est_deg);
}

static void test_csv_log(void **state)
{
    /* the log's columns, exact names, one row per control step */
    static const char *const REQUIRED[] = {
        "time_s", "roll_deg", "pitch_deg", "yaw_deg", "roll_est_deg", "pitch_est_deg", "yaw_est_deg",
        "roll_cmd_deg", "pitch_cmd_deg", "yaw_cmd_deg", "wx_radps", "wy_radps", "wz_radps", "wheel_rpm_x",
        "wheel_rpm_y", "wheel_rpm_z", "wheel_torque_cmd_x_Nm", "wheel_torque_cmd_y_Nm", "wheel_torque_cmd_z_Nm",
        "mag_bias_est_x_nT", "mag_bias_est_y_nT", "mag_bias_est_z_nT", "mag_bias_true_x_nT", "mag_bias_true_y_nT",
        "mag_bias_true_z_nT", "att_err_est_deg", "point_err_deg", "mode"};
    char dir[] = "/tmp/adcs_sim_XXXXXX";
    char path[600];
    char line[2048];
    char err[256];
    sim_summary_t s;
    FILE *f;
    int rows = 0;
    size_t i;
    (void)state;
    assert_non_null(mkdtemp(dir));
    sim_scenario_default(&sc);
    (void)strcpy(sc.name, "log_check");
    sc.duration_s = 5.0;
    assert_int_equal(sim_run(&sc, dir, &s, err, sizeof(err)), 0);
    (void)snprintf(path, sizeof(path), "%s/log_check.csv", dir);
    f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, (int)sizeof(line), f));
    for (i = 0U; i < (sizeof(REQUIRED) / sizeof(REQUIRED[0])); i++) {
        char col[64];
        (void)snprintf(col, sizeof(col), "%s%s,", (i == 0U) ? "" : ",", REQUIRED[i]);
        if (strstr(line, col) == NULL) {
            fail_msg("column %s missing", REQUIRED[i]);
        }
    }
    while (fgets(line, (int)sizeof(line), f) != NULL) {
        rows++;
    }
    assert_int_equal(fclose(f), 0);
    assert_int_equal(rows, 51); /* 0 ... 5 s at 10 Hz */
    (void)unlink(path);
    (void)rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_maneuver),
        cmocka_unit_test(test_successive),
        cmocka_unit_test(test_estimators),
        cmocka_unit_test(test_att_nees_by_hand),
        cmocka_unit_test(test_mag_calibration_noise_free),
        cmocka_unit_test(test_mag_calibration_with_noise),
        cmocka_unit_test(test_friction_compensated),
        cmocka_unit_test(test_balance),
        cmocka_unit_test(test_masses_moved_by_hand),
        cmocka_unit_test(test_monte_carlo),
        cmocka_unit_test(test_monte_carlo_pipes_read_as_they_come),
        cmocka_unit_test(test_monte_carlo_mekf_and_ideal),
        cmocka_unit_test(test_monte_carlo_turn_on_bias),
        cmocka_unit_test(test_automatic_balancing),
        cmocka_unit_test(test_soak_realistic),
        cmocka_unit_test(test_night_with_the_papers_bias),
        cmocka_unit_test(test_night_mekf_heading_holds),
        cmocka_unit_test(test_night_svd_tracks_the_gyro_bias),
        cmocka_unit_test(test_night_variants),
        cmocka_unit_test(test_night_weak_field_tracker_gated),
        cmocka_unit_test(test_deterministic_and_seeded),
        cmocka_unit_test(test_csv_log),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
