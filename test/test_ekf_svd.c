/**
 * @file test_ekf_svd.c
 * @brief Unit tests of adcs_ekf_svd: start-up, partial updates, the pitch
 *        singularity, bad input, and NEES consistency over 200 seeded runs.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_ekf_svd.h"
#include "adcs/adcs_wahba.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

/* Sensor noise of these tests: magnetometer and Sun directions, gyro. */
#define SIGMA_MAG_RAD 0.01
#define SIGMA_SUN_RAD 0.005
#define SIGMA_GYRO_RADPS 1e-3

static adcs_euler321_t euler(double r, double p, double y)
{
    adcs_euler321_t e;

    e.roll_rad = r;
    e.pitch_rad = p;
    e.yaw_rad = y;
    return e;
}

/* ---- a small truth model: constant body rate, exact attitude ------------------------ */

typedef struct {
    adcs_quat_t q_BN;
    adcs_vec3_t w_B;
    adcs_vec3_t mag_N;
    adcs_vec3_t sun_N;
} truth_t;

/** A noisy direction: b rotated by a small angle about a random perpendicular axis. */
static adcs_vec3_t noisy_direction(sim_rng_t *rng, adcs_vec3_t b, double sigma)
{
    adcs_vec3_t e1;
    adcs_vec3_t e2;
    adcs_vec3_t helper = (fabs(b.v[0]) < 0.9) ? adcs_vec3(1.0, 0.0, 0.0) : adcs_vec3(0.0, 1.0, 0.0);
    double n1 = sigma * sim_rng_normal(rng);
    double n2 = sigma * sim_rng_normal(rng);

    (void)adcs_vec3_normalise(adcs_vec3_cross(b, helper), &e1);
    e2 = adcs_vec3_cross(b, e1);
    return adcs_vec3_add(b, adcs_vec3_add(adcs_vec3_scale(e1, n1), adcs_vec3_scale(e2, n2)));
}

/** The SVD measurement of the truth with noisy mag and Sun directions. */
static adcs_status_t measure(sim_rng_t *rng, const truth_t *t, adcs_wahba_result_t *svd,
                             adcs_vec3_t *gyro)
{
    adcs_mat3_t a = adcs_quat_to_dcm(t->q_BN);
    adcs_vec3_t b[2];
    adcs_vec3_t r[2];
    double sigma[2] = {SIGMA_MAG_RAD, SIGMA_SUN_RAD};
    size_t i;

    r[0] = t->mag_N;
    r[1] = t->sun_N;
    b[0] = noisy_direction(rng, adcs_mat3_mul_vec(a, r[0]), SIGMA_MAG_RAD);
    b[1] = noisy_direction(rng, adcs_mat3_mul_vec(a, r[1]), SIGMA_SUN_RAD);
    for (i = 0U; i < 3U; i++) {
        gyro->v[i] = t->w_B.v[i] + (SIGMA_GYRO_RADPS * sim_rng_normal(rng));
    }
    return adcs_wahba_solve(NULL, b, r, sigma, 2U, svd);
}

static void lab_truth(truth_t *t, adcs_euler321_t e, adcs_vec3_t w)
{
    t->q_BN = adcs_euler321_to_quat(e);
    t->w_B = w;
    /* the lab's field direction (NED, 2024.5: dip 59 deg, declination 6 deg) and a Sun 40 deg up */
    (void)adcs_vec3_normalise(adcs_vec3(24605.1, 2576.5, 41180.6), &t->mag_N);
    (void)adcs_vec3_normalise(adcs_vec3(-0.5, -0.4, -sin(40.0 * DEG)), &t->sun_N);
}

/** Filter error: [angle errors (wrapped), rate errors]. */
static void state_error(const adcs_ekf_svd_t *f, const truth_t *t, double e[6])
{
    adcs_euler321_t te = adcs_quat_to_euler321(t->q_BN);

    e[0] = adcs_wrap_pi(f->core.x[0] - te.roll_rad);
    e[1] = f->core.x[1] - te.pitch_rad;
    e[2] = adcs_wrap_pi(f->core.x[2] - te.yaw_rad);
    e[3] = f->core.x[3] - t->w_B.v[0];
    e[4] = f->core.x[4] - t->w_B.v[1];
    e[5] = f->core.x[5] - t->w_B.v[2];
}

static double nees(const adcs_ekf_svd_t *f, const truth_t *t)
{
    double e[6];
    double pinv[36];
    double v = 0.0;
    size_t i;
    size_t j;

    state_error(f, t, e);
    assert_status(adcs_matn_spd_inverse(f->core.P, 6U, pinv), ADCS_OK);
    for (i = 0U; i < 6U; i++) {
        for (j = 0U; j < 6U; j++) {
            v += e[i] * pinv[(i * 6U) + j] * e[j];
        }
    }
    return v;
}

/** Run the filter for n_steps at 1 Hz on a truth turning at constant rate; returns the final NEES. */
static double run_filter(sim_rng_t *rng, const adcs_ekf_svd_config_t *cfg, truth_t *t, int n_steps,
                         adcs_ekf_svd_t *f)
{
    const adcs_vec3_t hw = adcs_vec3(0.0, 0.0, 0.02);
    int k;

    assert_status(adcs_ekf_svd_init(f, cfg), ADCS_OK);
    for (k = 0; k <= n_steps; k++) {
        adcs_wahba_result_t svd;
        adcs_vec3_t gyro;
        adcs_ekf_used_t used;
        if (k > 0) {
            /* the torque that holds the rate constant: omega x (J omega + h_w) */
            adcs_vec3_t l = adcs_vec3_add(adcs_mat3_mul_vec(f->core.config.J_B_kgm2, t->w_B), hw);
            adcs_vec3_t tq = adcs_vec3_cross(t->w_B, l);
            assert_status(adcs_quat_propagate(t->q_BN, t->w_B, 1.0, &t->q_BN), ADCS_OK);
            assert_status(adcs_ekf_svd_predict(f, tq, hw, 1.0), ADCS_OK);
        }
        assert_status(measure(rng, t, &svd, &gyro), ADCS_OK);
        assert_status(adcs_ekf_svd_update(f, &svd, &gyro, &used), ADCS_OK);
        assert_true(used.attitude && used.gyro);
    }
    return nees(f, t);
}

/** The 95% interval of the mean of n chi-square(dof) samples (Wilson-Hilferty). */
static void chi2_mean_interval(int n, int dof, double *lo, double *hi)
{
    double k = (double)(n * dof);
    double a = 2.0 / (9.0 * k);
    *lo = k * pow(1.0 - a - (1.959964 * sqrt(a)), 3.0) / (double)n;
    *hi = k * pow(1.0 - a + (1.959964 * sqrt(a)), 3.0) / (double)n;
}

static void nees_case(adcs_euler321_t e0, adcs_vec3_t w, unsigned int seed, bool paper_r, double *mean)
{
    adcs_ekf_svd_config_t cfg = adcs_ekf_svd_config_default;
    sim_rng_t rng;
    double sum = 0.0;
    int run;

    cfg.sigma_gyro_radps = SIGMA_GYRO_RADPS;
    cfg.r_att_is_p_svd = paper_r;
    sim_rng_seed(&rng, seed);
    for (run = 0; run < 200; run++) {
        truth_t t;
        adcs_ekf_svd_t f;
        lab_truth(&t, e0, w);
        sum += run_filter(&rng, &cfg, &t, 30, &f);
    }
    *mean = sum / 200.0;
}

static void test_nees_static_and_slewing(void **state)
{
    double lo;
    double hi;
    double mean;
    (void)state;
    chi2_mean_interval(200, 6, &lo, &hi);
    /* static at the paper's 30/30 deg maneuver target */
    nees_case(euler(30.0 * DEG, 30.0 * DEG, -70.0 * DEG), adcs_vec3(0.0, 0.0, 0.0), 63U, false, &mean);
    print_message("NEES static: %.2f (95%% interval %.2f..%.2f)\n", mean, lo, hi);
    assert_true((mean > lo) && (mean < hi));
    /* slewing at 1 deg/s about a skew axis */
    nees_case(euler(10.0 * DEG, -20.0 * DEG, 40.0 * DEG), adcs_vec3(0.01, -0.008, 0.012), 64U, false, &mean);
    print_message("NEES slewing: %.2f (95%% interval %.2f..%.2f)\n", mean, lo, hi);
    assert_true((mean > lo) && (mean < hi));
    /* the paper's R_att = P_SVD at 30/30 deg is not consistent (doc/paper.md) */
    nees_case(euler(30.0 * DEG, 30.0 * DEG, -70.0 * DEG), adcs_vec3(0.0, 0.0, 0.0), 63U, true, &mean);
    print_message("NEES static with R_att = P_SVD: %.2f\n", mean);
    assert_false((mean > lo) && (mean < hi));
}

static void test_start_partial_updates_and_statuses(void **state)
{
    adcs_ekf_svd_t f;
    adcs_ekf_svd_t before;
    adcs_wahba_result_t svd;
    adcs_vec3_t gyro;
    adcs_ekf_used_t used = {true, true};
    truth_t t;
    sim_rng_t rng;
    double p_yaw;
    int k;
    (void)state;
    sim_rng_seed(&rng, 65U);
    lab_truth(&t, euler(5.0 * DEG, -3.0 * DEG, 100.0 * DEG), adcs_vec3(0.0, 0.0, 0.0));
    assert_status(adcs_ekf_svd_init(&f, NULL), ADCS_OK);
    /* not started: gyro alone cannot start it, predict refuses */
    gyro = adcs_vec3(0.0, 0.0, 0.0);
    assert_status(adcs_ekf_svd_update(&f, NULL, &gyro, &used), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_svd_predict(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0),
                  ADCS_ERR_NOT_INIT);
    /* the first attitude starts it, at that attitude, P = P0 I */
    assert_status(measure(&rng, &t, &svd, &gyro), ADCS_OK);
    assert_status(adcs_ekf_svd_update(&f, &svd, &gyro, &used), ADCS_OK);
    assert_true(f.core.started && used.attitude && used.gyro);
    assert_close(f.core.x[2], adcs_dcm_to_euler321(svd.A_BN).yaw_rad, 0.0);
    assert_close(f.core.P[0], 10.0, 0.0);
    /* a few full updates, then gyro only (the SVD degenerate): the yaw variance grows */
    for (k = 0; k < 5; k++) {
        assert_status(adcs_ekf_svd_predict(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_OK);
        assert_status(measure(&rng, &t, &svd, &gyro), ADCS_OK);
        assert_status(adcs_ekf_svd_update(&f, &svd, &gyro, &used), ADCS_OK);
    }
    p_yaw = f.core.P[14];
    for (k = 0; k < 5; k++) {
        assert_status(adcs_ekf_svd_predict(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_OK);
        assert_status(measure(&rng, &t, &svd, &gyro), ADCS_OK);
        assert_status(adcs_ekf_svd_update(&f, NULL, &gyro, &used), ADCS_OK);
        assert_true(!used.attitude && used.gyro);
    }
    assert_true(f.core.P[14] > p_yaw + 0.04); /* q = 0.01/s for 5 s, per angle */
    /* nothing at all: a valid call that changes nothing */
    before = f;
    assert_status(adcs_ekf_svd_update(&f, NULL, NULL, &used), ADCS_OK);
    assert_true(!used.attitude && !used.gyro);
    assert_memory_equal(&f, &before, sizeof(f));
    /* bad input changes nothing */
    gyro = adcs_vec3(0.0, NAN, 0.0);
    assert_status(adcs_ekf_svd_update(&f, NULL, &gyro, &used), ADCS_ERR_NANINF);
    svd.P_B_rad2.m[1][1] = INFINITY;
    assert_status(adcs_ekf_svd_update(&f, &svd, NULL, &used), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_svd_predict(&f, adcs_vec3(NAN, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_svd_predict(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 0.0), ADCS_ERR_RANGE);
    assert_status(adcs_ekf_svd_predict(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 11.0), ADCS_ERR_RANGE);
    assert_memory_equal(&f, &before, sizeof(f));
    /* near the pitch singularity: a status, nothing changed */
    f.core.x[1] = 85.0 * DEG;
    before = f;
    assert_status(adcs_ekf_svd_predict(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0),
                  ADCS_ERR_SINGULAR);
    assert_memory_equal(&f, &before, sizeof(f));
    assert_status(adcs_ekf_svd_update(NULL, NULL, NULL, NULL), ADCS_ERR_NULL);
}

static void test_config_errors(void **state)
{
    adcs_ekf_svd_t f;
    adcs_ekf_svd_config_t c = adcs_ekf_svd_config_default;
    (void)state;
    (void)memset(&f, 0, sizeof(f));
    c.core.J_B_kgm2.m[2][2] = -1.0;
    assert_status(adcs_ekf_svd_init(&f, &c), ADCS_ERR_SINGULAR);
    c = adcs_ekf_svd_config_default;
    c.sigma_gyro_radps = 0.0;
    assert_status(adcs_ekf_svd_init(&f, &c), ADCS_ERR_RANGE);
    c = adcs_ekf_svd_config_default;
    c.sigma_gyro_radps = INFINITY;
    assert_status(adcs_ekf_svd_init(&f, &c), ADCS_ERR_NANINF);
    assert_false(f.core.ready);
    assert_status(adcs_ekf_svd_init(NULL, NULL), ADCS_ERR_NULL);
}

/* an update or a prediction of a filter not initialised is refused, and one of NULL */
static void test_update_refuses_a_filter_not_initialised(void **state)
{
    static adcs_ekf_svd_t cold;
    const adcs_vec3_t z = adcs_vec3(0.0, 0.0, 0.0);
    adcs_ekf_used_t used;
    (void)state;

    (void)memset(&cold, 0, sizeof(cold));
    assert_status(adcs_ekf_svd_update(NULL, NULL, &z, &used), ADCS_ERR_NULL);
    assert_status(adcs_ekf_svd_update(&cold, NULL, &z, &used), ADCS_ERR_NOT_INIT);
    assert_true(adcs_ekf_svd_predict(&cold, z, z, 0.1) != ADCS_OK);
    assert_status(adcs_ekf_svd_predict(NULL, z, z, 0.1), ADCS_ERR_NULL);
    {
        /* a Wahba result whose attitude or covariance is not finite */
        static adcs_ekf_svd_t f;
        adcs_wahba_result_t r;
        (void)memset(&r, 0, sizeof(r));
        r.A_BN = adcs_mat3_identity();
        r.P_B_rad2 = adcs_mat3_scale(adcs_mat3_identity(), 1e-4);
        r.P_B_rad2.m[1][1] = NAN;
        assert_status(adcs_ekf_svd_init(&f, NULL), ADCS_OK);
        assert_status(adcs_ekf_svd_update(&f, &r, &z, &used), ADCS_ERR_NANINF);
        r.P_B_rad2.m[1][1] = 1e-4;
        r.A_BN.m[0][2] = INFINITY;
        assert_status(adcs_ekf_svd_update(&f, &r, &z, &used), ADCS_ERR_NANINF);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_update_refuses_a_filter_not_initialised),
        cmocka_unit_test(test_nees_static_and_slewing),
        cmocka_unit_test(test_start_partial_updates_and_statuses),
        cmocka_unit_test(test_config_errors),
    };

    return cmocka_run_group_tests_name("ekf_svd", tests, NULL, NULL);
}
