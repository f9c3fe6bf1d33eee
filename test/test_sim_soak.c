/**
 * @file test_sim_soak.c
 * @brief The soak (sim/scenarios/soak.scn): POINT with the full estimator for
 *        ADCS_SOAK_S simulated seconds (3600 in make test, 86400 in make soak).
 *        At every estimator step: both quaternions unit to 1e-12, the EKF's
 *        covariance symmetric to 1e-12 relative and positive definite (a
 *        Cholesky factorisation succeeds), the bias, CoM and gyro-bias
 *        tracker's covariances the same (the tracker's bias below 1e-3 rad/s,
 *        against a 1e-6 rad/s/sqrt(s) random walk from zero), the attitude error within 6 sigma always and within 3 sigma on
 *        at least 99% of the steps, every wheel below 90% of 9240 RPM, no SAFE,
 *        no touch-down.
 */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_wheels.h"
#include "sim_run.h"

typedef struct {
    long checks;
    long beyond_3sigma;
    double worst_sigma;
    double worst_norm;
    double worst_asym;
    double last_est_s;
    int failed;
    char why[160];
} soak_t;

/** Cholesky of an n x n row-major symmetric matrix: true when positive definite. */
static bool positive_definite(const double *P, size_t n)
{
    double L[81];
    size_t i;
    size_t j;
    size_t k;

    (void)memset(L, 0, sizeof(L));
    for (j = 0U; j < n; j++) {
        double d = P[(j * n) + j];
        for (k = 0U; k < j; k++) {
            d -= L[(j * n) + k] * L[(j * n) + k];
        }
        if (!(d > 0.0)) {
            return false;
        }
        L[(j * n) + j] = sqrt(d);
        for (i = j + 1U; i < n; i++) {
            double v = P[(i * n) + j];
            for (k = 0U; k < j; k++) {
                v -= L[(i * n) + k] * L[(j * n) + k];
            }
            L[(i * n) + j] = v / L[(j * n) + j];
        }
    }
    return true;
}

static double asymmetry(const double *P, size_t n)
{
    double worst = 0.0;
    size_t i;
    size_t j;
    for (i = 0U; i < n; i++) {
        for (j = i + 1U; j < n; j++) {
            double scale = sqrt(fabs(P[(i * n) + i] * P[(j * n) + j])) + 1e-300;
            worst = fmax(worst, fabs(P[(i * n) + j] - P[(j * n) + i]) / scale);
        }
    }
    return worst;
}

static int observe(void *ctx, const sim_plant_t *plant, const adcs_t *a, const adcs_output_t *out)
{
    soak_t *s = ctx;
    const double *P = a->ekf.svd.core.P;
    double m3[9];
    double m9[81]; /* the tracker's, stored as its upper triangle: symmetric by construction */
    size_t i;

    /* once per estimator step (a new t_last_est_s), after the filter has started */
    if (!a->ekf.svd.core.started || (a->t_last_est_s == s->last_est_s) || (plant->t_s < 60.0)) {
        return 0;
    }
    s->last_est_s = a->t_last_est_s;
    s->checks++;
    s->worst_norm = fmax(s->worst_norm, fabs(adcs_quat_norm(out->q_BN) - 1.0));
    s->worst_norm = fmax(s->worst_norm, fabs(adcs_quat_norm(plant->q_BN) - 1.0));
    s->worst_asym = fmax(s->worst_asym, asymmetry(P, 6U));
    if (!positive_definite(P, 6U)) {
        (void)snprintf(s->why, sizeof(s->why), "EKF covariance not positive definite at %.1f s", plant->t_s);
        s->failed = 1;
    }
    for (i = 0U; i < 9U; i++) {
        m3[i] = a->biaskf.P_nT2.m[i / 3U][i % 3U];
    }
    if (!positive_definite(m3, 3U) || (asymmetry(m3, 3U) > 1e-12)) {
        (void)snprintf(s->why, sizeof(s->why), "bias covariance bad at %.1f s", plant->t_s);
        s->failed = 1;
    }
    for (i = 0U; i < 9U; i++) {
        m3[i] = a->com.P_m2.m[i / 3U][i % 3U];
    }
    if (!positive_definite(m3, 3U) || (asymmetry(m3, 3U) > 1e-12)) {
        (void)snprintf(s->why, sizeof(s->why), "CoM covariance bad at %.1f s", plant->t_s);
        s->failed = 1;
    }
    /* the gyro-bias tracker beside the EKF (the MEKF, 9 x 9) */
    (void)adcs_mekf_covariance(&a->mekf, m9);
    if (a->mekf.started && (!positive_definite(m9, 9U) ||
                            !(adcs_vec3_norm(out->gyro_bias_B_radps) < 1e-3))) {
        (void)snprintf(s->why, sizeof(s->why), "gyro-bias tracker bad at %.1f s", plant->t_s);
        s->failed = 1;
    }
    /* the attitude error in the filter's own terms: 3-2-1 angles against their sigmas */
    {
        adcs_euler321_t et = adcs_quat_to_euler321(plant->q_BN);
        double d[3] = {out->euler.roll_rad - et.roll_rad, out->euler.pitch_rad - et.pitch_rad,
                       out->euler.yaw_rad - et.yaw_rad};
        bool beyond = false;
        for (i = 0U; i < 3U; i++) {
            double k;
            d[i] = remainder(d[i], 2.0 * ADCS_PI);
            k = fabs(d[i]) / sqrt(P[i * 7U]);
            s->worst_sigma = fmax(s->worst_sigma, k);
            beyond = beyond || (k > 3.0);
        }
        s->beyond_3sigma += beyond ? 1L : 0L;
    }
    for (i = 0U; i < SIM_WHEELS; i++) {
        if (fabs(plant->wheel_radps[i]) > (0.9 * 9240.0 * ADCS_RADPS_PER_RPM)) {
            (void)snprintf(s->why, sizeof(s->why), "wheel %zu at %.0f RPM at %.1f s", i,
                           plant->wheel_radps[i] / ADCS_RADPS_PER_RPM, plant->t_s);
            s->failed = 1;
        }
    }
    if ((out->mode != ADCS_MODE_POINT) || !isfinite(out->q_BN.q[0])) {
        (void)snprintf(s->why, sizeof(s->why), "mode %d at %.1f s", (int)out->mode, plant->t_s);
        s->failed = 1;
    }
    return s->failed;
}

static void test_soak(void **state)
{
    static sim_scenario_t sc;
    sim_summary_t sum;
    soak_t s;
    char path[512];
    char err[256];
    const char *env = getenv("ADCS_SOAK_S");
    (void)state;
    (void)memset(&s, 0, sizeof(s));
    (void)snprintf(path, sizeof(path), "%s/soak.scn", ADCS_SIM_SCENARIOS);
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_load(&sc, path, err, sizeof(err)), 0);
    if (env != NULL) {
        assert_int_equal(sim_scenario_set(&sc, "duration_s", env, err, sizeof(err)), 0);
    }
    if (sc.duration_s < 600.0) {
        /* the checks start at 60 s: a shorter soak checks nothing, or too little to say anything */
        fail_msg("ADCS_SOAK_S = %.0f s: a soak is at least 600 s", sc.duration_s);
    }
    if (sim_run_observed(&sc, NULL, &sum, observe, &s, err, sizeof(err)) != 0) {
        fail_msg("%s: %s", err, s.why);
    }
    print_message("soak %.0f s: %ld checks, |q| - 1 <= %.1e, asymmetry <= %.1e, worst %.2f sigma, beyond 3 sigma "
                  "%.3f%%, wheels <= %.0f RPM, bias error %.1f %.1f %.1f nT\n",
                  sum.simulated_s, s.checks, s.worst_norm, s.worst_asym, s.worst_sigma,
                  100.0 * (double)s.beyond_3sigma / (double)s.checks, sum.max_wheel_rpm, sum.mag_bias_err_nT[0],
                  sum.mag_bias_err_nT[1], sum.mag_bias_err_nT[2]);
    assert_true(s.checks > (long)(0.9 * (sc.duration_s - 60.0)));
    assert_true(s.worst_norm < 1e-12);
    assert_true(s.worst_asym < 1e-12);
    assert_true(s.worst_sigma < 6.0);
    assert_true((double)s.beyond_3sigma <= 0.01 * (double)s.checks);
    assert_int_equal(sum.touched_down, 0);
    assert_int_equal(sum.safe_entries, 0U);
    assert_true(sum.max_wheel_rpm < 1000.0); /* 838 RPM over seeds 1-5, for 1 h and for 2 h */
    assert_close(sum.simulated_s, sc.duration_s, 0.5 / sc.control_rate_hz); /* every step run (t summed in 10 ms steps) */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_soak),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
