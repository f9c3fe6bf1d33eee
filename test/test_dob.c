/**
 * @file test_dob.c
 * @brief Unit tests of adcs_dob: a constant disturbance on the simulator's table found and,
 *        cancelled, held to zero; a gyro bias that cancels; the low-pass by hand; the noise
 *        the gyro leaves; a stuck axis that holds the estimate; the limit; statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_dob.h"
#include "adcs/adcs_wheels.h"
#include "sim_plant.h"
#include "sim_rng.h"

static const adcs_mat3_t J = {{{0.6953, 0.0160, -0.0060}, {0.0160, 0.6075, -0.0135}, {-0.0060, -0.0135, 1.1724}}};

/*
 * The simulator's table (friction off, no gravity torque) under a constant disturbance
 * N_d = (2, -1, 0.5)e-4 N m and a commanded body torque of its own (a slow sine per axis),
 * 10 Hz: after 10 time constants the estimate is N_d within 2% of it; with a gyro bias of
 * 1e-3 rad/s per axis, given the bias-corrected rate, the same to 1e-12 N m.
 */
static void fly(adcs_vec3_t bias, double noise, unsigned int seed, bool cancel, adcs_dob_t *dob, double *rate_end)
{
    static sim_plant_t p;
    sim_plant_params_t pp;
    adcs_wheels_t w;
    sim_rng_t rng;
    double t = 0.0;

    sim_plant_params_ideal(&pp, adcs_vec3(0.0, 0.0, 0.0));
    pp.J_B_kgm2 = J;
    pp.disturbance_B_Nm = adcs_vec3(2e-4, -1e-4, 5e-5);
    assert_int_equal(sim_plant_init(&p, &pp, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 500.0 * ADCS_RADPS_PER_RPM),
                     0);
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    assert_status(adcs_dob_init(dob, NULL), ADCS_OK);
    sim_rng_seed(&rng, seed);
    for (int k = 0; k < 600; k++) {
        adcs_wheels_cmd_t cmd;
        adcs_vec3_t gyro = adcs_vec3_add(p.omega_BN_B_radps, bias);
        adcs_vec3_t want = adcs_vec3(1e-4 * sin(0.3 * t), 1e-4 * cos(0.2 * t), -5e-5 * sin(0.1 * t));
        for (size_t i = 0U; i < 3U; i++) {
            gyro.v[i] += noise * sim_rng_normal(&rng);
        }
        assert_status(adcs_dob_update(dob, adcs_vec3_sub(gyro, bias), gyro, adcs_wheels_momentum(&w, p.wheel_radps), J,
                                      0.1),
                      ADCS_OK);
        if (cancel) {
            want = adcs_vec3_sub(want, dob->d_B_Nm);
        }
        /* the body torque the gyroscopic term needs too, as the PD adds it */
        want = adcs_vec3_add(want, adcs_vec3_cross(p.omega_BN_B_radps,
                                                   adcs_vec3_add(adcs_mat3_mul_vec(J, p.omega_BN_B_radps),
                                                                 adcs_wheels_momentum(&w, p.wheel_radps))));
        assert_status(adcs_wheels_allocate(&w, want, p.wheel_radps, 0.1, &cmd), ADCS_OK);
        adcs_dob_commanded(dob, cmd.torque_B_Nm);
        sim_plant_advance(&p, cmd.torque_Nm, 0.1);
        t += 0.1;
    }
    *rate_end = adcs_vec3_norm(p.omega_BN_B_radps);
}

static void test_constant_disturbance_found(void **state)
{
    static adcs_dob_t dob;
    static adcs_dob_t biased;
    const adcs_vec3_t n_d = {{2e-4, -1e-4, 5e-5}};
    double rate;
    double rate_cancelled;
    (void)state;
    fly(adcs_vec3(0.0, 0.0, 0.0), 0.0, 1U, false, &dob, &rate);
    print_message("disturbance found: (%.4g, %.4g, %.4g) N m against (2, -1, 0.5)e-4; rate after 60 s %.2e rad/s\n",
                  dob.d_B_Nm.v[0], dob.d_B_Nm.v[1], dob.d_B_Nm.v[2], rate);
    for (size_t i = 0U; i < 3U; i++) {
        assert_close(dob.d_B_Nm.v[i], n_d.v[i], 0.02 * adcs_vec3_norm(n_d));
    }
    fly(adcs_vec3(1e-3, 1e-3, 1e-3), 0.0, 1U, false, &biased, &rate);
    assert_vec3_close(biased.d_B_Nm, dob.d_B_Nm, 1e-12);
    /* cancelled, the table is pushed only until the observer has found the disturbance */
    fly(adcs_vec3(0.0, 0.0, 0.0), 0.0, 1U, true, &dob, &rate_cancelled);
    print_message("rate after 60 s: %.2e rad/s uncancelled, %.2e cancelled\n", rate, rate_cancelled);
    /* what one time constant of the disturbance lets through before it is cancelled,
     * |N_d| T / J_min (1.9e-3 rad/s), and the sines' own swing (about 8e-4 rad/s) */
    assert_true(rate_cancelled < ((adcs_vec3_norm(n_d) * 5.0 / 0.6) + 8e-4));
}

/* gyro noise sigma per sample leaves about J sqrt(2) sigma / T in the estimate: 1e-4 rad/s, T = 5 s: 2e-5 N m */
static void test_noise_left_by_the_gyro(void **state)
{
    static adcs_dob_t dob;
    const adcs_vec3_t n_d = {{2e-4, -1e-4, 5e-5}};
    double worst = 0.0;
    double rate;
    (void)state;
    for (unsigned int seed = 1U; seed <= 20U; seed++) {
        fly(adcs_vec3(0.0, 0.0, 0.0), 1e-4, seed, false, &dob, &rate);
        worst = fmax(worst, adcs_vec3_norm(adcs_vec3_sub(dob.d_B_Nm, n_d)));
    }
    print_message("gyro noise 1e-4 rad/s: the estimate within %.2e N m of the disturbance over 20 seeds\n", worst);
    assert_true(worst < 4.0 * 1.2 * sqrt(2.0) * 1e-4 / 5.0 * sqrt(3.0));
}

/* the low-pass by hand: a body at rest, no torque commanded, a rate step of 1e-3 rad/s on x */
static void test_lowpass_by_hand_and_limits(void **state)
{
    static adcs_dob_t dob;
    adcs_dob_config_t c = adcs_dob_config_default;
    const adcs_mat3_t I = adcs_mat3_identity();
    const adcs_vec3_t zero = adcs_vec3(0.0, 0.0, 0.0);
    (void)state;
    assert_status(adcs_dob_init(&dob, NULL), ADCS_OK);
    adcs_dob_commanded(&dob, zero);
    assert_status(adcs_dob_update(&dob, zero, zero, zero, I, 0.1), ADCS_OK);
    assert_vec3_close(dob.d_B_Nm, zero, 0.0); /* the first sample gives none */
    assert_status(adcs_dob_update(&dob, adcs_vec3(1e-3, 0.0, 0.0), adcs_vec3(1e-3, 0.0, 0.0), zero, I, 0.1), ADCS_OK);
    /* z = J dw / dt = 1e-2 N m (and the mid-rate's w x J w = 0): d = 0.1 / 5.1 z, within the 5e-3 limit */
    assert_close(dob.d_B_Nm.v[0], 1e-2 * 0.1 / 5.1, 1e-15);
    /* a large step is held at the limit */
    assert_status(adcs_dob_update(&dob, adcs_vec3(1.0, 0.0, 0.0), adcs_vec3(1.0, 0.0, 0.0), zero, I, 0.1), ADCS_OK);
    assert_close(dob.d_B_Nm.v[0], c.max_torque_Nm, 0.0);
    /* a gap, or a step beyond max_dt, gives no sample; d is kept */
    adcs_dob_gap(&dob);
    assert_status(adcs_dob_update(&dob, adcs_vec3(-1.0, 0.0, 0.0), adcs_vec3(-1.0, 0.0, 0.0), zero, I, 0.1), ADCS_OK);
    assert_close(dob.d_B_Nm.v[0], c.max_torque_Nm, 0.0);
    assert_status(adcs_dob_update(&dob, adcs_vec3(1.0, 0.0, 0.0), adcs_vec3(1.0, 0.0, 0.0), zero, I, 2.0), ADCS_ERR_RANGE);
    assert_close(dob.d_B_Nm.v[0], c.max_torque_Nm, 0.0);
    /* statuses, and nothing changed on a refusal */
    {
        adcs_dob_t before = dob;
        assert_status(adcs_dob_update(&dob, adcs_vec3(NAN, 0.0, 0.0), adcs_vec3(NAN, 0.0, 0.0), zero, I, 0.1), ADCS_ERR_NANINF);
        assert_status(adcs_dob_update(&dob, zero, zero, zero, I, INFINITY), ADCS_ERR_NANINF);
        assert_memory_equal(&before, &dob, sizeof(dob));
        adcs_dob_commanded(&dob, adcs_vec3(NAN, 0.0, 0.0)); /* a non-finite command drops the sample */
        assert_false(dob.have_prev);
    }
    assert_status(adcs_dob_update(NULL, zero, zero, zero, I, 0.1), ADCS_ERR_NULL);
    c.time_constant_s = 0.0;
    assert_status(adcs_dob_init(&dob, &c), ADCS_ERR_RANGE);
    c = adcs_dob_config_default;
    c.stuck_samples = 1U;
    assert_status(adcs_dob_init(&dob, &c), ADCS_ERR_RANGE);
    c = adcs_dob_config_default;
    c.max_torque_Nm = NAN;
    assert_status(adcs_dob_init(&dob, &c), ADCS_ERR_NANINF);
    assert_status(adcs_dob_init(NULL, NULL), ADCS_ERR_NULL);
    {
        adcs_dob_t fresh;
        (void)memset(&fresh, 0, sizeof(fresh));
        assert_status(adcs_dob_update(&fresh, zero, zero, zero, I, 0.1), ADCS_ERR_NOT_INIT);
    }
}

/*
 * A stuck axis: the x reading repeats while torque is commanded about x. Within stuck_samples
 * the observer learns the "missing" torque; after that it holds d, and learns again once
 * the axis reads live values.
 */
static void test_stuck_axis_holds(void **state)
{
    static adcs_dob_t dob;
    const adcs_mat3_t I = adcs_mat3_identity();
    const adcs_vec3_t zero = adcs_vec3(0.0, 0.0, 0.0);
    adcs_vec3_t held;
    (void)state;
    assert_status(adcs_dob_init(&dob, NULL), ADCS_OK);
    for (int k = 0; k < 30; k++) {
        adcs_dob_commanded(&dob, adcs_vec3(1e-3, 0.0, 0.0));
        adcs_vec3_t g = adcs_vec3(0.01, 1e-6 * (double)k, -2e-6 * (double)k); /* x stuck, y and z live */
        assert_status(adcs_dob_update(&dob, g, g, zero, I, 0.1), ADCS_OK);
        if (k == (int)adcs_dob_config_default.stuck_samples) {
            held = dob.d_B_Nm;
        }
    }
    assert_true(dob.repeat_run >= adcs_dob_config_default.stuck_samples);
    assert_vec3_close(dob.d_B_Nm, held, 0.0);
    assert_true(fabs(held.v[0]) < 1e-3); /* not the whole command: it stopped learning early */
    /* live again: it learns */
    assert_status(adcs_dob_update(&dob, adcs_vec3(0.02, 0.1, 0.1), adcs_vec3(0.02, 0.1, 0.1), zero, I, 0.1), ADCS_OK);
    assert_status(adcs_dob_update(&dob, adcs_vec3(0.03, 0.2, 0.2), adcs_vec3(0.03, 0.2, 0.2), zero, I, 0.1), ADCS_OK);
    assert_true(fabs(dob.d_B_Nm.v[0] - held.v[0]) > 0.0);
}

/* every bound of the configuration, one case each from the defaults (each term of each check made
 * true alone): refused with its status */
static void test_every_config_bound_refused(void **state)
{
    static const test_bound_t CASES[] = {
        {"time_constant_s = NaN", offsetof(adcs_dob_config_t, time_constant_s), false, NAN, ADCS_ERR_NANINF},
        {"time_constant_s = -1", offsetof(adcs_dob_config_t, time_constant_s), false, -1.0, ADCS_ERR_RANGE},
        {"max_torque_Nm = NaN", offsetof(adcs_dob_config_t, max_torque_Nm), false, NAN, ADCS_ERR_NANINF},
        {"max_torque_Nm = -1", offsetof(adcs_dob_config_t, max_torque_Nm), false, -1.0, ADCS_ERR_RANGE},
        {"max_dt_s = NaN", offsetof(adcs_dob_config_t, max_dt_s), false, NAN, ADCS_ERR_NANINF},
        {"max_dt_s = -1", offsetof(adcs_dob_config_t, max_dt_s), false, -1.0, ADCS_ERR_RANGE},
        {"stuck_samples = 1.0", offsetof(adcs_dob_config_t, stuck_samples), true, 1.0, ADCS_ERR_RANGE},
    };
    static adcs_dob_t self;
    adcs_dob_config_t c;
    size_t i;
    (void)state;

    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        c = adcs_dob_config_default;
        test_bound_apply(&c, &CASES[i]);
        if (adcs_dob_init(&self, &c) != CASES[i].want) {
            fail_msg("%s: not refused as it must be", CASES[i].name);
        }
    }
}

/* each argument of the update, each bad one alone: a NULL, an observer not initialised, each number
 * non-finite; refused with its status and the state untouched; the notifications take a NULL */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_dob_t d;
    static adcs_dob_t before;
    static adcs_dob_t cold;
    const adcs_vec3_t w = adcs_vec3(0.0, 0.0, 0.01);
    const adcs_vec3_t bad = adcs_vec3(0.0, NAN, 0.0);
    const adcs_mat3_t J1 = adcs_mat3_identity();
    adcs_mat3_t bad_J = J1;
    (void)state;

    bad_J.m[2][2] = INFINITY;
    (void)memset(&cold, 0, sizeof(cold));
    assert_status(adcs_dob_init(NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_dob_init(&d, NULL), ADCS_OK);
    before = d;
    assert_status(adcs_dob_update(NULL, w, w, w, J1, 0.1), ADCS_ERR_NULL);
    assert_status(adcs_dob_update(&cold, w, w, w, J1, 0.1), ADCS_ERR_NOT_INIT);
    assert_status(adcs_dob_update(&d, bad, w, w, J1, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_dob_update(&d, w, bad, w, J1, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_dob_update(&d, w, w, bad, J1, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_dob_update(&d, w, w, w, bad_J, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_dob_update(&d, w, w, w, J1, NAN), ADCS_ERR_NANINF);
    assert_memory_equal(&d, &before, sizeof(d));
    adcs_dob_commanded(NULL, w);
    adcs_dob_gap(NULL);
    adcs_dob_commanded(&d, bad); /* a torque it cannot use: the next interval is a gap */
    assert_false(d.have_prev);
    /* an interval out of (0, max_dt_s]: RANGE, the sample starts again, the estimate kept */
    assert_status(adcs_dob_update(&d, w, w, w, J1, 0.1), ADCS_OK);
    before = d;
    assert_status(adcs_dob_update(&d, w, w, w, J1, 0.0), ADCS_ERR_RANGE);
    assert_status(adcs_dob_update(&d, w, w, w, J1, d.config.max_dt_s * 2.0), ADCS_ERR_RANGE);
    assert_memory_equal(&d.d_B_Nm, &before.d_B_Nm, sizeof(d.d_B_Nm));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_every_config_bound_refused),
        cmocka_unit_test(test_constant_disturbance_found),
        cmocka_unit_test(test_noise_left_by_the_gyro),
        cmocka_unit_test(test_lowpass_by_hand_and_limits),
        cmocka_unit_test(test_stuck_axis_holds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
