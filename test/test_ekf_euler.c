/**
 * @file test_ekf_euler.c
 * @brief Unit tests of adcs_ekf_euler: the Jacobian against finite
 *        differences (gravity torque included), the Euler-rate matrix, the
 *        propagation against an independent integration, start, the
 *        generic update and the statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_ekf_euler.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

static adcs_euler321_t euler(double r, double p, double y)
{
    adcs_euler321_t e;

    e.roll_rad = r;
    e.pitch_rad = p;
    e.yaw_rad = y;
    return e;
}

static void test_jacobian_matches_finite_differences(void **state)
{
    adcs_ekf_euler_t f;
    sim_rng_t rng;
    unsigned int k;
    (void)state;
    adcs_ekf_euler_config_t cfg = adcs_ekf_euler_config_default;
    cfg.r_cm_B_m = adcs_vec3(28e-6, 22e-6, 17e-6); /* the paper's offset: gravity torque on */
    assert_status(adcs_ekf_euler_init(&f, &cfg), ADCS_OK);
    sim_rng_seed(&rng, 61U);
    for (k = 0U; k < 200U; k++) {
        double x[6];
        double jac[36];
        adcs_vec3_t tq = sim_rng_vec3(&rng, 0.01);
        adcs_vec3_t hw = sim_rng_vec3(&rng, 0.05);
        size_t i;
        size_t j;
        x[0] = sim_rng_range(&rng, -3.0, 3.0);
        x[1] = sim_rng_range(&rng, -1.2, 1.2);
        x[2] = sim_rng_range(&rng, -3.0, 3.0);
        for (i = 3U; i < 6U; i++) {
            x[i] = sim_rng_range(&rng, -0.2, 0.2);
        }
        assert_status(adcs_ekf_euler_model(&f, x, tq, hw, NULL, jac), ADCS_OK);
        for (j = 0U; j < 6U; j++) {
            double xp[6];
            double xm[6];
            double fp[6];
            double fm[6];
            const double h = 1e-6;
            (void)memcpy(xp, x, sizeof(xp));
            (void)memcpy(xm, x, sizeof(xm));
            xp[j] += h;
            xm[j] -= h;
            assert_status(adcs_ekf_euler_model(&f, xp, tq, hw, fp, NULL), ADCS_OK);
            assert_status(adcs_ekf_euler_model(&f, xm, tq, hw, fm, NULL), ADCS_OK);
            for (i = 0U; i < 6U; i++) {
                double fd = (fp[i] - fm[i]) / (2.0 * h);
                assert_close(jac[(i * 6U) + j], fd, 1e-7 * (1.0 + fabs(fd)));
            }
        }
    }
}

static void test_euler_rate_matrix(void **state)
{
    adcs_mat3_t m;
    sim_rng_t rng;
    unsigned int k;
    (void)state;
    assert_status(adcs_ekf_euler_rate_matrix(euler(0.0, 0.0, 1.0), 1.0, &m), ADCS_OK);
    assert_mat3_close(m, adcs_mat3_identity(), 1e-16);
    assert_status(adcs_ekf_euler_rate_matrix(euler(0.0, 81.0 * DEG, 0.0), 80.0 * DEG, &m),
                  ADCS_ERR_SINGULAR);
    assert_status(adcs_ekf_euler_rate_matrix(euler(NAN, 0.0, 0.0), 1.0, &m), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_rate_matrix(euler(0.0, 0.0, 0.0), 1.0, NULL), ADCS_ERR_NULL);
    /* M is the Euler-angle rate of the quaternion kinematics */
    sim_rng_seed(&rng, 62U);
    for (k = 0U; k < 1000U; k++) {
        adcs_euler321_t e = euler(sim_rng_range(&rng, -3.0, 3.0), sim_rng_range(&rng, -1.3, 1.3),
                                  sim_rng_range(&rng, -3.0, 3.0));
        adcs_vec3_t w = sim_rng_vec3(&rng, 0.1);
        const double dt = 1e-6;
        adcs_quat_t q1;
        adcs_quat_t q0 = adcs_euler321_to_quat(e);
        adcs_euler321_t e0;
        adcs_euler321_t e1;
        adcs_vec3_t rate;
        assert_status(adcs_quat_propagate(q0, w, -dt, &q1), ADCS_OK);
        e0 = adcs_quat_to_euler321(q1);
        assert_status(adcs_quat_propagate(q0, w, dt, &q1), ADCS_OK);
        e1 = adcs_quat_to_euler321(q1);
        assert_status(adcs_ekf_euler_rate_matrix(e, 1.4, &m), ADCS_OK);
        rate = adcs_mat3_mul_vec(m, w);
        assert_close(adcs_wrap_pi(e1.roll_rad - e0.roll_rad) / (2.0 * dt), rate.v[0], 1e-6);
        assert_close((e1.pitch_rad - e0.pitch_rad) / (2.0 * dt), rate.v[1], 1e-6);
        assert_close(adcs_wrap_pi(e1.yaw_rad - e0.yaw_rad) / (2.0 * dt), rate.v[2], 1e-6);
    }
}

static void test_gravity_torque_pendulum(void **state)
{
    /* a pure vertical offset below the centre, tilted by roll: the torque
     * r_cm x (m g_B) pulls it back, J_xx wx_dot = -m g |r| sin(roll) */
    adcs_ekf_euler_t f;
    adcs_ekf_euler_config_t cfg = adcs_ekf_euler_config_default;
    double x[6] = {0.1, 0.0, 0.0, 0.0, 0.0, 0.0};
    double xdot[6];
    (void)state;
    cfg.J_B_kgm2 = adcs_mat3_scale(adcs_mat3_identity(), 0.7);
    cfg.r_cm_B_m = adcs_vec3(0.0, 0.0, 1e-4);
    assert_status(adcs_ekf_euler_init(&f, &cfg), ADCS_OK);
    assert_status(adcs_ekf_euler_model(&f, x, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), xdot, NULL),
                  ADCS_OK);
    assert_close(xdot[3], -(22.61 * 9.80665 * 1e-4 * sin(0.1)) / 0.7, 1e-15);
    assert_close(xdot[4], 0.0, 1e-18);
}

static void test_model_torque_and_wheel_momentum(void **state)
{
    /* level, the CoM on the vertical (no gravity torque), spinning about z at 0.1 rad/s with 0.01 N m s of
     * wheel momentum on x: J w_dot = tau - w x (J w + h_w), and w x (J w + h_w) = (0, 0.1 h_x, 0) */
    adcs_ekf_euler_t f;
    adcs_ekf_euler_config_t cfg = adcs_ekf_euler_config_default;
    const double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.1};
    double xdot[6];
    (void)state;
    cfg.J_B_kgm2 = adcs_mat3_scale(adcs_mat3_identity(), 0.7);
    cfg.J_B_kgm2.m[1][1] = 0.8;
    cfg.J_B_kgm2.m[2][2] = 1.2;
    cfg.r_cm_B_m = adcs_vec3(0.0, 0.0, 1e-4);
    assert_status(adcs_ekf_euler_init(&f, &cfg), ADCS_OK);
    assert_status(adcs_ekf_euler_model(&f, x, adcs_vec3(1e-3, 2e-3, 3e-3), adcs_vec3(0.01, 0.0, 0.0), xdot, NULL),
                  ADCS_OK);
    assert_close(xdot[2], 0.1, 1e-15); /* yaw rate at level */
    assert_close(xdot[3], 1e-3 / 0.7, 1e-15);
    assert_close(xdot[4], (2e-3 - (0.1 * 0.01)) / 0.8, 1e-15);
    assert_close(xdot[5], 3e-3 / 1.2, 1e-15);
}

static void test_propagation_matches_quaternion_kinematics(void **state)
{
    /* torque-free about a principal axis of a diagonal inertia: the rate is
     * constant and the attitude is the exact quaternion propagation */
    adcs_ekf_euler_t f;
    adcs_ekf_euler_config_t cfg = adcs_ekf_euler_config_default;
    adcs_vec3_t w = adcs_vec3(0.0, 0.0, 0.05);
    adcs_quat_t q = adcs_euler321_to_quat(euler(0.2, -0.3, 0.4));
    adcs_euler321_t e;
    int k;
    (void)state;
    cfg.J_B_kgm2 = adcs_mat3_scale(adcs_mat3_identity(), 1.0);
    cfg.J_B_kgm2.m[2][2] = 1.2;
    cfg.substeps = 10U; /* 0.1 s steps: the RK4 error is then below 1e-9 rad over 20 s */
    assert_status(adcs_ekf_euler_init(&f, &cfg), ADCS_OK);
    assert_status(adcs_ekf_euler_start(&f, adcs_quat_to_euler321(q), w, NULL), ADCS_OK);
    for (k = 0; k < 20; k++) {
        assert_status(adcs_ekf_euler_predict(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_OK);
    }
    assert_status(adcs_quat_propagate(q, w, 20.0, &q), ADCS_OK);
    e = adcs_quat_to_euler321(q);
    /* RK4 with 10 substeps per second: local error h^5 */
    assert_close(f.x[0], e.roll_rad, 1e-9);
    assert_close(f.x[1], e.pitch_rad, 1e-9);
    assert_close(adcs_wrap_pi(f.x[2] - e.yaw_rad), 0.0, 1e-9);
    assert_close(f.x[5], 0.05, 1e-15);
    /* the covariance grew by Q and stays symmetric */
    assert_true(f.P[0] > 10.0);
    assert_close(f.P[1], f.P[6], 0.0);
}

static void test_start_update_and_statuses(void **state)
{
    adcs_ekf_euler_t f;
    adcs_ekf_euler_t before;
    adcs_ekf_euler_config_t c = adcs_ekf_euler_config_default;
    double p_diag[6] = {1.0, 1.0, 1.0, 0.1, 0.1, 0.1};
    double nu[3] = {0.1, 0.0, 0.0};
    double r[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    double h[18] = {0.0};
    (void)state;
    (void)memset(&f, 0, sizeof(f));
    assert_status(adcs_ekf_euler_start(&f, euler(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), NULL),
                  ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_euler_init(&f, NULL), ADCS_OK);
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 3U), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_euler_start(&f, euler(0.0, 1.5, 0.0), adcs_vec3(0.0, 0.0, 0.0), NULL),
                  ADCS_ERR_SINGULAR);
    p_diag[4] = 0.0;
    assert_status(adcs_ekf_euler_start(&f, euler(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), p_diag),
                  ADCS_ERR_RANGE);
    p_diag[4] = 0.1;
    assert_status(adcs_ekf_euler_start(&f, euler(0.0, 0.0, 4.0), adcs_vec3(0.0, 0.0, 0.0), p_diag), ADCS_OK);
    assert_close(f.x[2], 4.0 - (2.0 * ADCS_PI), 1e-15); /* wrapped */
    assert_close(f.P[7 * 3], 0.1, 0.0);
    /* a scalar-like update: roll measured 0.1 rad off with variance 1 -> half way */
    h[0] = 1.0;
    h[7] = 1.0;
    h[14] = 1.0;
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 3U), ADCS_OK);
    assert_close(f.x[0], 0.05, 1e-15);
    assert_close(f.P[0], 0.5, 1e-15);
    before = f;
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 0U), ADCS_ERR_RANGE);
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 7U), ADCS_ERR_RANGE);
    nu[1] = NAN;
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 3U), ADCS_ERR_NANINF);
    nu[1] = 0.0;
    r[4] = -1.0; /* not positive definite */
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 3U), ADCS_ERR_SINGULAR);
    assert_status(adcs_ekf_euler_update(&f, NULL, r, h, 3U), ADCS_ERR_NULL);
    assert_memory_equal(&f, &before, sizeof(f));
    /* configuration errors leave nothing behind */
    (void)memset(&f, 0, sizeof(f));
    c.mass_kg = -1.0;
    assert_status(adcs_ekf_euler_init(&f, &c), ADCS_ERR_RANGE);
    c = adcs_ekf_euler_config_default;
    c.J_B_kgm2.m[0][0] = -0.1;
    assert_status(adcs_ekf_euler_init(&f, &c), ADCS_ERR_SINGULAR);
    c = adcs_ekf_euler_config_default;
    c.substeps = 101U;
    assert_status(adcs_ekf_euler_init(&f, &c), ADCS_ERR_RANGE);
    c = adcs_ekf_euler_config_default;
    c.r_cm_B_m.v[0] = NAN;
    assert_status(adcs_ekf_euler_init(&f, &c), ADCS_ERR_NANINF);
    assert_false(f.ready);
}

/* every bound of the configuration, one case each from the defaults (each term of each check made
 * true alone): refused with its status */
static void test_every_config_bound_refused(void **state)
{
    static const test_bound_t CASES[] = {
        {"mass_kg = NaN", offsetof(adcs_ekf_euler_config_t, mass_kg), false, NAN, ADCS_ERR_NANINF},
        {"mass_kg = -1", offsetof(adcs_ekf_euler_config_t, mass_kg), false, -1.0, ADCS_ERR_RANGE},
        {"g_mps2 = NaN", offsetof(adcs_ekf_euler_config_t, g_mps2), false, NAN, ADCS_ERR_NANINF},
        {"g_mps2 = -1", offsetof(adcs_ekf_euler_config_t, g_mps2), false, -1.0, ADCS_ERR_RANGE},
        {"p0 = NaN", offsetof(adcs_ekf_euler_config_t, p0), false, NAN, ADCS_ERR_NANINF},
        {"p0 = -1", offsetof(adcs_ekf_euler_config_t, p0), false, -1.0, ADCS_ERR_RANGE},
        {"q_per_s = NaN", offsetof(adcs_ekf_euler_config_t, q_per_s), false, NAN, ADCS_ERR_NANINF},
        {"q_per_s = -1", offsetof(adcs_ekf_euler_config_t, q_per_s), false, -1.0, ADCS_ERR_RANGE},
        {"max_pitch_rad = NaN", offsetof(adcs_ekf_euler_config_t, max_pitch_rad), false, NAN, ADCS_ERR_NANINF},
        {"max_pitch_rad = -1", offsetof(adcs_ekf_euler_config_t, max_pitch_rad), false, -1.0, ADCS_ERR_RANGE},
        {"max_dt_s = NaN", offsetof(adcs_ekf_euler_config_t, max_dt_s), false, NAN, ADCS_ERR_NANINF},
        {"max_dt_s = -1", offsetof(adcs_ekf_euler_config_t, max_dt_s), false, -1.0, ADCS_ERR_RANGE},
        {"J_B_kgm2.m[0][0] = NaN", offsetof(adcs_ekf_euler_config_t, J_B_kgm2.m[0][0]), false, NAN, ADCS_ERR_NANINF},
        {"r_cm_B_m.v[0] = NaN", offsetof(adcs_ekf_euler_config_t, r_cm_B_m.v[0]), false, NAN, ADCS_ERR_NANINF},
        {"max_pitch_rad = 1.5707963267948966", offsetof(adcs_ekf_euler_config_t, max_pitch_rad), false, 1.5707963267948966, ADCS_ERR_RANGE},
        {"substeps = 0.0", offsetof(adcs_ekf_euler_config_t, substeps), true, 0.0, ADCS_ERR_RANGE},
        {"substeps = 101.0", offsetof(adcs_ekf_euler_config_t, substeps), true, 101.0, ADCS_ERR_RANGE},
    };
    static adcs_ekf_euler_t self;
    adcs_ekf_euler_config_t c;
    size_t i;
    (void)state;

    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        c = adcs_ekf_euler_config_default;
        test_bound_apply(&c, &CASES[i]);
        if (adcs_ekf_euler_init(&self, &c) != CASES[i].want) {
            fail_msg("%s: not refused as it must be", CASES[i].name);
        }
    }
}

/* each function's arguments, each bad one alone: a NULL, a filter not initialised or not started,
 * each number non-finite; refused with its status and the state untouched */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_ekf_euler_t f;
    static adcs_ekf_euler_t before;
    static adcs_ekf_euler_t cold;
    static adcs_ekf_euler_t unstarted;
    const adcs_euler321_t e = {0.1, 0.05, 0.2};
    const adcs_vec3_t z = adcs_vec3(0.0, 0.0, 0.0);
    const adcs_vec3_t bad = adcs_vec3(0.0, 0.0, NAN);
    double p[6] = {1e-3, 1e-3, 1e-3, 1e-6, 1e-6, 1e-6};
    double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double fx[6];
    double nu[1] = {0.0};
    double r[1] = {1e-4};
    double h[6] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    adcs_mat3_t m;
    (void)state;

    (void)memset(&cold, 0, sizeof(cold));
    assert_status(adcs_ekf_euler_init(NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_init(&unstarted, NULL), ADCS_OK);
    assert_status(adcs_ekf_euler_init(&f, NULL), ADCS_OK);
    assert_status(adcs_ekf_euler_start(NULL, e, z, p), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_start(&f, (adcs_euler321_t){NAN, 0.0, 0.0}, z, p), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_start(&f, (adcs_euler321_t){0.0, NAN, 0.0}, z, p), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_start(&f, (adcs_euler321_t){0.0, 0.0, NAN}, z, p), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_start(&f, e, bad, p), ADCS_ERR_NANINF);
    p[4] = INFINITY;
    assert_status(adcs_ekf_euler_start(&f, e, z, p), ADCS_ERR_NANINF);
    p[4] = 1e-6;
    assert_status(adcs_ekf_euler_start(&f, e, z, p), ADCS_OK);
    before = f;
    assert_status(adcs_ekf_euler_predict(NULL, z, z, 0.1), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_predict(&unstarted, z, z, 0.1), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_euler_predict(&cold, z, z, 0.1), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_euler_predict(&f, bad, z, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_predict(&f, z, bad, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_predict(&f, z, z, NAN), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_predict(&f, z, z, 0.0), ADCS_ERR_RANGE); /* dt > 0 */
    assert_status(adcs_ekf_euler_update(NULL, nu, r, h, 1U), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_update(&f, NULL, r, h, 1U), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_update(&f, nu, NULL, h, 1U), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_update(&f, nu, r, NULL, 1U), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_update(&unstarted, nu, r, h, 1U), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_euler_update(&cold, nu, r, h, 1U), ADCS_ERR_NOT_INIT);
    nu[0] = NAN;
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 1U), ADCS_ERR_NANINF);
    nu[0] = 0.0;
    r[0] = INFINITY;
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 1U), ADCS_ERR_NANINF);
    r[0] = 1e-4;
    h[3] = NAN;
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 1U), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_model(NULL, x, z, z, fx, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_model(&f, NULL, z, z, fx, NULL), ADCS_ERR_NULL);
    assert_status(adcs_ekf_euler_model(&cold, x, z, z, fx, NULL), ADCS_ERR_NOT_INIT);
    assert_status(adcs_ekf_euler_rate_matrix((adcs_euler321_t){NAN, 0.0, 0.0}, 1.4, &m), ADCS_ERR_NANINF);
    assert_status(adcs_ekf_euler_rate_matrix((adcs_euler321_t){0.0, NAN, 0.0}, 1.4, &m), ADCS_ERR_NANINF);
    assert_memory_equal(&f, &before, sizeof(f));
}

/* finite inputs that no table can give (a torque of 1.7e308 N m): the rates it drives tip the pitch
 * past max_pitch_rad within the step (the coupled inertia carries a yaw torque into pitch), and the
 * prediction is refused at the rate matrix as SINGULAR (gimbal lock), the filter untouched */
static void test_prediction_overflow_refused(void **state)
{
    static adcs_ekf_euler_t f;
    static adcs_ekf_euler_t before;
    const adcs_euler321_t e = {0.0, 0.0, 0.0};
    (void)state;

    assert_status(adcs_ekf_euler_init(&f, NULL), ADCS_OK);
    assert_status(adcs_ekf_euler_start(&f, e, adcs_vec3(0.0, 0.0, 0.0), NULL), ADCS_OK);
    before = f;
    assert_status(adcs_ekf_euler_predict(&f, adcs_vec3(0.0, 0.0, 1.7e308), adcs_vec3(0.0, 0.0, 0.0), 0.1),
                  ADCS_ERR_SINGULAR);
    assert_memory_equal(&f, &before, sizeof(f));
}

/* an update that would carry the pitch past max_pitch_rad (near gimbal lock) is refused as SINGULAR
 * and leaves the filter as it was */
static void test_update_past_the_pitch_limit_refused(void **state)
{
    static adcs_ekf_euler_t f;
    static adcs_ekf_euler_t before;
    double p[6] = {1.0, 1.0, 1.0, 1e-6, 1e-6, 1e-6};
    double nu[1];
    double r[1] = {1e-6};
    double h[6] = {0.0, 1.0, 0.0, 0.0, 0.0, 0.0};
    (void)state;

    assert_status(adcs_ekf_euler_init(&f, NULL), ADCS_OK);
    assert_status(adcs_ekf_euler_start(&f, (adcs_euler321_t){0.0, f.config.max_pitch_rad - 0.01, 0.0},
                                       adcs_vec3(0.0, 0.0, 0.0), p),
                  ADCS_OK);
    before = f;
    nu[0] = 0.2; /* a measured pitch 0.2 rad above: the update lands beyond the limit */
    assert_status(adcs_ekf_euler_update(&f, nu, r, h, 1U), ADCS_ERR_SINGULAR);
    assert_memory_equal(&f, &before, sizeof(f));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_update_past_the_pitch_limit_refused),
        cmocka_unit_test(test_prediction_overflow_refused),
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_every_config_bound_refused),
        cmocka_unit_test(test_jacobian_matches_finite_differences),
        cmocka_unit_test(test_euler_rate_matrix),
        cmocka_unit_test(test_gravity_torque_pendulum),
        cmocka_unit_test(test_model_torque_and_wheel_momentum),
        cmocka_unit_test(test_propagation_matches_quaternion_kinematics),
        cmocka_unit_test(test_start_update_and_statuses),
    };

    return cmocka_run_group_tests_name("ekf_euler", tests, NULL, NULL);
}
