/**
 * @file test_ekf_conv.c
 * @brief Unit tests of adcs_ekf_conv: the accelerometer model by hand and
 *        against finite differences, levelling from gravity, the unobservable
 *        yaw, the lever arm, NEES consistency, statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_ekf_conv.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)
#define G 9.80665

static void test_accel_model_by_hand(void **state)
{
    adcs_ekf_conv_t f;
    adcs_ekf_conv_config_t cfg = adcs_ekf_conv_config_default;
    adcs_vec3_t a;
    double level[6] = {0.0, 0.0, 0.3, 0.0, 0.0, 0.0};
    double rolled[6] = {30.0 * DEG, 0.0, 0.0, 0.0, 0.0, 0.0};
    double spinning[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
    (void)state;
    cfg.core.J_B_kgm2 = adcs_mat3_identity(); /* about z: no gyroscopic torque */
    cfg.r_acc_B_m = adcs_vec3(0.2, 0.0, 0.0);
    assert_status(adcs_ekf_conv_init(&f, &cfg), ADCS_OK);
    /* level and at rest: (0, 0, -g) whatever the yaw */
    assert_status(adcs_ekf_conv_accel_model(&f, level, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &a, NULL),
                  ADCS_OK);
    assert_vec3_close(a, adcs_vec3(0.0, 0.0, -G), 1e-14);
    /* rolled +30 deg: gravity along body +y and +z, read as (0, -g/2, -g cos 30) */
    assert_status(adcs_ekf_conv_accel_model(&f, rolled, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &a, NULL),
                  ADCS_OK);
    assert_vec3_close(a, adcs_vec3(0.0, -0.5 * G, -G * cos(30.0 * DEG)), 1e-14);
    /* spinning at 1 rad/s about z, the sensor 0.2 m out on x: centripetal -0.2 m/s^2 on x */
    assert_status(adcs_ekf_conv_accel_model(&f, spinning, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &a, NULL),
                  ADCS_OK);
    assert_vec3_close(a, adcs_vec3(-0.2, 0.0, -G), 1e-14);
    /* spinning up at 0.5 rad/s^2 (torque 0.5 N m, J = I): tangential 0.1 m/s^2 on y */
    assert_status(adcs_ekf_conv_accel_model(&f, level, adcs_vec3(0.0, 0.0, 0.5), adcs_vec3(0.0, 0.0, 0.0), &a, NULL),
                  ADCS_OK);
    assert_vec3_close(a, adcs_vec3(0.0, 0.1, -G), 1e-14);
}

static void test_accel_jacobian_matches_finite_differences(void **state)
{
    adcs_ekf_conv_t f;
    adcs_ekf_conv_config_t cfg = adcs_ekf_conv_config_default;
    sim_rng_t rng;
    unsigned int k;
    (void)state;
    cfg.r_acc_B_m = adcs_vec3(0.12, -0.05, 0.08);
    cfg.core.r_cm_B_m = adcs_vec3(28e-6, 22e-6, 17e-6);
    assert_status(adcs_ekf_conv_init(&f, &cfg), ADCS_OK);
    sim_rng_seed(&rng, 71U);
    for (k = 0U; k < 200U; k++) {
        double x[6];
        double jac[18];
        adcs_vec3_t tq = sim_rng_vec3(&rng, 0.01);
        adcs_vec3_t hw = sim_rng_vec3(&rng, 0.05);
        adcs_vec3_t a;
        size_t i;
        size_t j;
        x[0] = sim_rng_range(&rng, -3.0, 3.0);
        x[1] = sim_rng_range(&rng, -1.2, 1.2);
        x[2] = sim_rng_range(&rng, -3.0, 3.0);
        for (i = 3U; i < 6U; i++) {
            x[i] = sim_rng_range(&rng, -0.3, 0.3);
        }
        assert_status(adcs_ekf_conv_accel_model(&f, x, tq, hw, &a, jac), ADCS_OK);
        for (j = 0U; j < 6U; j++) {
            double xp[6];
            double xm[6];
            adcs_vec3_t ap;
            adcs_vec3_t am;
            const double h = 1e-6;
            (void)memcpy(xp, x, sizeof(xp));
            (void)memcpy(xm, x, sizeof(xm));
            xp[j] += h;
            xm[j] -= h;
            assert_status(adcs_ekf_conv_accel_model(&f, xp, tq, hw, &ap, NULL), ADCS_OK);
            assert_status(adcs_ekf_conv_accel_model(&f, xm, tq, hw, &am, NULL), ADCS_OK);
            for (i = 0U; i < 3U; i++) {
                double fd = (ap.v[i] - am.v[i]) / (2.0 * h);
                assert_close(jac[(i * 6U) + j], fd, 1e-7 * (1.0 + fabs(fd)));
            }
        }
    }
}

/* ---- a truth that follows the filter's own model, noise included ------------------ */

typedef struct {
    adcs_ekf_conv_t model; /* the truth's dynamics: the same equations, another instance */
    double x[6];
} truth_t;

static void truth_step(sim_rng_t *rng, truth_t *t, adcs_vec3_t tq, adcs_vec3_t hw, double q)
{
    size_t i;

    /* propagate the truth by the model (no covariance needed), then add Q's noise */
    assert_status(adcs_ekf_euler_start(&t->model.core,
                                       (adcs_euler321_t){t->x[0], t->x[1], t->x[2]},
                                       adcs_vec3(t->x[3], t->x[4], t->x[5]), NULL),
                  ADCS_OK);
    assert_status(adcs_ekf_conv_predict(&t->model, tq, hw, 1.0), ADCS_OK);
    for (i = 0U; i < 6U; i++) {
        t->x[i] = t->model.core.x[i] + (sqrt(q) * sim_rng_normal(rng));
    }
}

static void measure(sim_rng_t *rng, const truth_t *t, adcs_vec3_t tq, adcs_vec3_t hw, adcs_vec3_t *acc,
                    adcs_vec3_t *gyro, double sa, double sg)
{
    size_t i;

    assert_status(adcs_ekf_conv_accel_model(&t->model, t->x, tq, hw, acc, NULL), ADCS_OK);
    for (i = 0U; i < 3U; i++) {
        acc->v[i] += sa * sim_rng_normal(rng);
        gyro->v[i] = t->x[3U + i] + (sg * sim_rng_normal(rng));
    }
}

static double nees_of(const adcs_ekf_conv_t *f, const truth_t *t)
{
    double e[6];
    double pinv[36];
    double v = 0.0;
    size_t i;
    size_t j;

    for (i = 0U; i < 6U; i++) {
        e[i] = f->core.x[i] - t->x[i];
    }
    e[0] = adcs_wrap_pi(e[0]);
    e[2] = adcs_wrap_pi(e[2]);
    assert_status(adcs_matn_spd_inverse(f->core.P, 6U, pinv), ADCS_OK);
    for (i = 0U; i < 6U; i++) {
        for (j = 0U; j < 6U; j++) {
            v += e[i] * pinv[(i * 6U) + j] * e[j];
        }
    }
    return v;
}

static void chi2_mean_interval(int n, int dof, double *lo, double *hi)
{
    double k = (double)(n * dof);
    double a = 2.0 / (9.0 * k);
    *lo = k * pow(1.0 - a - (1.959964 * sqrt(a)), 3.0) / (double)n;
    *hi = k * pow(1.0 - a + (1.959964 * sqrt(a)), 3.0) / (double)n;
}

static double nees_case(adcs_vec3_t w0, unsigned int seed, double *yaw_sigma_growth)
{
    adcs_ekf_conv_config_t cfg = adcs_ekf_conv_config_default;
    const adcs_vec3_t hw = adcs_vec3(0.0, 0.0, 0.02);
    sim_rng_t rng;
    double sum = 0.0;
    int run;

    cfg.r_acc_B_m = adcs_vec3(0.1, 0.0, -0.05);
    cfg.sigma_yaw0_rad = 0.1;
    sim_rng_seed(&rng, seed);
    for (run = 0; run < 200; run++) {
        adcs_ekf_conv_t f;
        truth_t t;
        double p_yaw_start = 0.0;
        int k;
        size_t i;
        assert_status(adcs_ekf_conv_init(&f, &cfg), ADCS_OK);
        assert_status(adcs_ekf_conv_init(&t.model, &cfg), ADCS_OK);
        t.x[0] = 20.0 * DEG;
        t.x[1] = -15.0 * DEG;
        t.x[2] = cfg.yaw0_rad + (cfg.sigma_yaw0_rad * sim_rng_normal(&rng));
        for (i = 0U; i < 3U; i++) {
            t.x[3U + i] = w0.v[i];
        }
        for (k = 0; k <= 60; k++) {
            adcs_vec3_t tq = adcs_vec3(0.0, 0.0, 0.0);
            adcs_vec3_t acc;
            adcs_vec3_t gyro;
            adcs_ekf_used_t used;
            if (k > 0) {
                truth_step(&rng, &t, tq, hw, cfg.core.q_per_s);
                assert_status(adcs_ekf_conv_predict(&f, tq, hw, 1.0), ADCS_OK);
            }
            measure(&rng, &t, tq, hw, &acc, &gyro, cfg.sigma_accel_mps2, cfg.sigma_gyro_radps);
            /* the first sample starts it: roll and pitch from gravity, yaw known to 0.1 rad */
            assert_status(adcs_ekf_conv_update(&f, &acc, &gyro, tq, hw, &used), ADCS_OK);
            assert_true(used.attitude && used.gyro);
            if (k == 1) {
                p_yaw_start = f.core.P[14];
            }
        }
        sum += nees_of(&f, &t);
        *yaw_sigma_growth = f.core.P[14] - p_yaw_start;
    }
    return sum / 200.0;
}

static void test_nees_and_the_unobservable_yaw(void **state)
{
    double lo;
    double hi;
    double growth = 0.0;
    double mean;
    (void)state;
    chi2_mean_interval(200, 6, &lo, &hi);
    mean = nees_case(adcs_vec3(0.0, 0.0, 0.0), 72U, &growth);
    print_message("NEES static: %.2f (95%% interval %.2f..%.2f)\n", mean, lo, hi);
    assert_true((mean > lo) && (mean < hi));
    /* yaw never improves: its variance only grows (by Q and the rate uncertainty) */
    assert_true(growth > 0.0);
    mean = nees_case(adcs_vec3(0.01, -0.02, 0.03), 73U, &growth);
    print_message("NEES slewing: %.2f (95%% interval %.2f..%.2f)\n", mean, lo, hi);
    assert_true((mean > lo) && (mean < hi));
}

static void test_levelling_and_the_lever_arm(void **state)
{
    /* a table spinning at 0.3 rad/s about z, tilted 10 deg in roll, the sensor 0.25 m out:
     * the centripetal term (0.0225 m/s^2, 0.13 deg of apparent tilt) is modelled */
    adcs_ekf_conv_config_t cfg = adcs_ekf_conv_config_default;
    adcs_ekf_conv_config_t blind = adcs_ekf_conv_config_default;
    adcs_ekf_conv_t f;
    adcs_ekf_conv_t g;
    double x[6] = {10.0 * DEG, 0.0, 0.0, 0.0, 0.0, 0.3};
    adcs_vec3_t acc;
    adcs_vec3_t gyro = adcs_vec3(0.0, 0.0, 0.3);
    adcs_ekf_used_t used;
    int k;
    (void)state;
    cfg.core.J_B_kgm2 = adcs_mat3_identity();
    cfg.r_acc_B_m = adcs_vec3(0.25, 0.0, 0.0);
    blind = cfg;
    blind.r_acc_B_m = adcs_vec3(0.0, 0.0, 0.0);
    assert_status(adcs_ekf_conv_init(&f, &cfg), ADCS_OK);
    assert_status(adcs_ekf_conv_init(&g, &blind), ADCS_OK);
    assert_status(adcs_ekf_conv_accel_model(&f, x, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &acc, NULL),
                  ADCS_OK);
    for (k = 0; k < 20; k++) {
        assert_status(adcs_ekf_conv_update(&f, &acc, &gyro, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &used),
                      ADCS_OK);
        assert_status(adcs_ekf_conv_update(&g, &acc, &gyro, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &used),
                      ADCS_OK);
    }
    assert_close(f.core.x[0], 10.0 * DEG, 1e-4 * DEG);
    assert_close(f.core.x[1], 0.0, 1e-4 * DEG);
    /* without the lever arm the spin reads as a pitch error */
    assert_true(fabs(g.core.x[1]) > 0.05 * DEG);
}

static void test_conv_statuses(void **state)
{
    adcs_ekf_conv_t f;
    adcs_ekf_conv_t before;
    adcs_ekf_conv_config_t c = adcs_ekf_conv_config_default;
    adcs_vec3_t acc = adcs_vec3(0.0, 0.0, -G);
    adcs_vec3_t weightless = adcs_vec3(0.0, 0.0, -0.1);
    adcs_vec3_t gyro = adcs_vec3(0.0, 0.0, 0.0);
    adcs_vec3_t zero = adcs_vec3(0.0, 0.0, 0.0);
    adcs_ekf_used_t used;
    (void)state;
    (void)memset(&f, 0, sizeof(f));
    assert_status(adcs_ekf_conv_update(&f, &acc, &gyro, zero, zero, &used), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_conv_init(&f, NULL), ADCS_OK);
    assert_status(adcs_ekf_conv_update(&f, NULL, &gyro, zero, zero, &used), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_conv_update(&f, &weightless, &gyro, zero, zero, &used), ADCS_ERR_RANGE);
    assert_false(f.core.started);
    assert_status(adcs_ekf_conv_update(&f, &acc, &gyro, zero, zero, &used), ADCS_OK);
    assert_true(f.core.started);
    assert_close(f.core.P[14], ADCS_PI * ADCS_PI, 1e-12); /* yaw unknown: sigma pi */
    before = f;
    acc.v[1] = NAN;
    assert_status(adcs_ekf_conv_update(&f, &acc, &gyro, zero, zero, &used), ADCS_ERR_NANINF);
    acc.v[1] = 0.0;
    assert_status(adcs_ekf_conv_update(&f, &acc, &gyro, adcs_vec3(INFINITY, 0.0, 0.0), zero, &used),
                  ADCS_ERR_NANINF);
    assert_memory_equal(&f, &before, sizeof(f));
    assert_status(adcs_ekf_conv_update(&f, NULL, NULL, zero, zero, &used), ADCS_OK);
    assert_true(!used.attitude && !used.gyro);
    assert_status(adcs_ekf_conv_update(&f, NULL, &gyro, zero, zero, &used), ADCS_OK);
    assert_true(!used.attitude && used.gyro);
    c.sigma_accel_mps2 = 0.0;
    assert_status(adcs_ekf_conv_init(&f, &c), ADCS_ERR_RANGE);
    c = adcs_ekf_conv_config_default;
    c.r_acc_B_m.v[2] = NAN;
    assert_status(adcs_ekf_conv_init(&f, &c), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_conv_init(NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_conv_predict(NULL, zero, zero, 1.0), ADCS_ERR_NULL);
}

/* every bound of the configuration, one case each from the defaults (each term of each check made
 * true alone): refused with its status */
static void test_every_config_bound_refused(void **state)
{
    static const test_bound_t CASES[] = {
        {"sigma_gyro_radps = NaN", offsetof(adcs_ekf_conv_config_t, sigma_gyro_radps), false, NAN, ADCS_ERR_NANINF},
        {"sigma_gyro_radps = -1", offsetof(adcs_ekf_conv_config_t, sigma_gyro_radps), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_accel_mps2 = NaN", offsetof(adcs_ekf_conv_config_t, sigma_accel_mps2), false, NAN, ADCS_ERR_NANINF},
        {"sigma_accel_mps2 = -1", offsetof(adcs_ekf_conv_config_t, sigma_accel_mps2), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_yaw0_rad = NaN", offsetof(adcs_ekf_conv_config_t, sigma_yaw0_rad), false, NAN, ADCS_ERR_NANINF},
        {"sigma_yaw0_rad = -1", offsetof(adcs_ekf_conv_config_t, sigma_yaw0_rad), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_yaw0_rad = 0", offsetof(adcs_ekf_conv_config_t, sigma_yaw0_rad), false, 0.0, ADCS_ERR_RANGE},
        {"r_acc_B_m.v[0] = NaN", offsetof(adcs_ekf_conv_config_t, r_acc_B_m.v[0]), false, NAN, ADCS_ERR_NANINF},
        {"yaw0_rad = NaN", offsetof(adcs_ekf_conv_config_t, yaw0_rad), false, NAN, ADCS_ERR_NANINF},
    };
    static adcs_ekf_conv_t self;
    adcs_ekf_conv_config_t c;
    size_t i;
    (void)state;

    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        c = adcs_ekf_conv_config_default;
        test_bound_apply(&c, &CASES[i]);
        if (adcs_ekf_conv_init(&self, &c) != CASES[i].want) {
            fail_msg("%s: not refused as it must be", CASES[i].name);
        }
    }
}

/* each argument, each bad one alone: a NULL, a filter not initialised, each number non-finite;
 * refused with its status and the state untouched */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_ekf_conv_t f;
    static adcs_ekf_conv_t before;
    static adcs_ekf_conv_t cold;
    const adcs_vec3_t z = adcs_vec3(0.0, 0.0, 0.0);
    const adcs_vec3_t g = adcs_vec3(0.0, 0.0, -9.81);
    const adcs_vec3_t bad = adcs_vec3(NAN, 0.0, 0.0);
    const double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    adcs_vec3_t fb;
    adcs_ekf_used_t used;
    (void)state;

    (void)memset(&cold, 0, sizeof(cold));
    assert_status(adcs_ekf_conv_init(NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_conv_init(&f, NULL), ADCS_OK);
    before = f;
    assert_status(adcs_ekf_conv_accel_model(NULL, x, z, z, &fb, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_conv_accel_model(&f, NULL, z, z, &fb, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_conv_accel_model(&f, x, z, z, NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_conv_accel_model(&cold, x, z, z, &fb, NULL), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_conv_update(NULL, &g, &z, z, z, &used), ADCS_ERR_NULL);
    assert_status(adcs_ekf_conv_update(&cold, &g, &z, z, z, &used), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_conv_update(&f, &bad, &z, z, z, &used), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_conv_update(&f, &g, &bad, z, z, &used), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_conv_update(&f, &g, &z, bad, z, &used), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_conv_update(&f, &g, &z, z, bad, &used), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_conv_update(&f, NULL, &z, z, z, &used), ADCS_ERR_NOT_INIT); /* starts from an accel sample */
    assert_memory_equal(&f, &before, sizeof(f));
    assert_status(adcs_ekf_conv_update(&f, &g, NULL, z, z, NULL), ADCS_OK); /* starts; no gyro, nothing reported */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_every_config_bound_refused),
        cmocka_unit_test(test_accel_model_by_hand),
        cmocka_unit_test(test_accel_jacobian_matches_finite_differences),
        cmocka_unit_test(test_nees_and_the_unobservable_yaw),
        cmocka_unit_test(test_levelling_and_the_lever_arm),
        cmocka_unit_test(test_conv_statuses),
    };

    return cmocka_run_group_tests_name("ekf_conv", tests, NULL, NULL);
}
