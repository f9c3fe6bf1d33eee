/**
 * @file test_wheels.c
 * @brief Unit tests of adcs_wheels: allocation for three and four wheels,
 *        direction-keeping scaling at the torque and speed limits, the
 *        bearing friction's compensation, statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_wheels.h"

static void test_three_wheels(void **state)
{
    adcs_wheels_t w;
    adcs_wheels_cmd_t cmd;
    double speed[3] = {0.0, 0.0, 0.0};
    (void)state;
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    /* the wheels spin opposite to the body torque they make */
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.01, -0.02, 0.005), speed, 0.1, &cmd), ADCS_OK);
    assert_close(cmd.torque_Nm[0], -0.01, 1e-17);
    assert_close(cmd.torque_Nm[1], 0.02, 1e-17);
    assert_close(cmd.torque_Nm[2], -0.005, 1e-17);
    assert_vec3_close(cmd.torque_B_Nm, adcs_vec3(0.01, -0.02, 0.005), 1e-17);
    assert_false(cmd.limited);
    assert_close(cmd.scale, 1.0, 0.0);
    /* the wheels' momentum */
    speed[0] = 100.0;
    assert_vec3_close(adcs_wheels_momentum(&w, speed), adcs_vec3(0.075, 0.0, 0.0), 1e-15);
}

static void test_torque_limit_keeps_the_direction(void **state)
{
    adcs_wheels_t w;
    adcs_wheels_cmd_t cmd;
    double speed[3] = {0.0, 0.0, 0.0};
    adcs_vec3_t want = adcs_vec3(0.1, 0.02, -0.04); /* x is twice the 0.05 N m limit */
    (void)state;
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    assert_status(adcs_wheels_allocate(&w, want, speed, 0.1, &cmd), ADCS_OK);
    assert_true(cmd.limited);
    assert_close(cmd.scale, 0.5, 1e-15);
    assert_vec3_close(cmd.torque_B_Nm, adcs_vec3_scale(want, 0.5), 1e-17);
    assert_vec3_close(cmd.shortfall_B_Nm, adcs_vec3_scale(want, 0.5), 1e-17);
    /* direction kept: not clipped axis by axis */
    assert_close(adcs_vec3_dot(cmd.torque_B_Nm, want) / (adcs_vec3_norm(cmd.torque_B_Nm) * adcs_vec3_norm(want)), 1.0,
                 1e-15);
}

static void test_speed_limit(void **state)
{
    adcs_wheels_t w;
    adcs_wheels_cmd_t cmd;
    const double w_max = 9240.0 * ADCS_RADPS_PER_RPM;
    double speed[3] = {w_max - 1.0, 0.0, 0.0};
    (void)state;
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    /* a body torque of -0.03 N m about x accelerates wheel x by 0.03 / 7.5e-4 * 0.1 = 4 rad/s:
     * only a quarter of it fits below the limit */
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(-0.03, 0.01, 0.0), speed, 0.1, &cmd), ADCS_OK);
    assert_true(cmd.limited);
    assert_close(cmd.scale, 0.25, 1e-9);
    assert_true(fabs(speed[0] + ((cmd.torque_Nm[0] * 0.1) / 7.5e-4)) <= w_max + 1e-9);
    /* slowing the wheel down is always allowed */
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.03, 0.01, 0.0), speed, 0.1, &cmd), ADCS_OK);
    assert_false(cmd.limited);
    /* a wheel beyond the limit cannot be sped up at all */
    speed[0] = w_max + 5.0;
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(-0.001, 0.01, 0.0), speed, 0.1, &cmd), ADCS_OK);
    assert_close(cmd.scale, 0.0, 0.0);
    assert_vec3_close(cmd.torque_B_Nm, adcs_vec3(0.0, 0.0, 0.0), 0.0);
}

static void test_four_wheels(void **state)
{
    /* three body-axis wheels and a fourth along (1,1,1)/sqrt3: the minimum-norm split */
    adcs_wheels_config_t c = adcs_wheels_config_default;
    adcs_wheels_t w;
    adcs_wheels_cmd_t cmd;
    double speed[4] = {0.0, 0.0, 0.0, 0.0};
    double norm2 = 0.0;
    size_t i;
    (void)state;
    c.n = 4U;
    c.axis_B[3] = adcs_vec3(1.0, 1.0, 1.0);
    assert_status(adcs_wheels_init(&w, &c), ADCS_OK);
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.01, 0.01, 0.01), speed, 0.1, &cmd), ADCS_OK);
    assert_vec3_close(cmd.torque_B_Nm, adcs_vec3(0.01, 0.01, 0.01), 1e-17);
    /* along (1,1,1) the skew wheel takes half: tau = -(0.005, 0.005, 0.005, 0.005 sqrt3) */
    assert_close(cmd.torque_Nm[0], -0.005, 1e-17);
    assert_close(cmd.torque_Nm[3], -0.005 * sqrt(3.0), 1e-17);
    /* minimum norm: 3 (0.005)^2 + 3 (0.005)^2 = 1.5e-4, below the 3e-4 of the body wheels alone */
    for (i = 0U; i < 4U; i++) {
        norm2 += cmd.torque_Nm[i] * cmd.torque_Nm[i];
    }
    assert_close(norm2, 6.0 * 0.005 * 0.005, 1e-19);
}

static void test_friction_compensated(void **state)
{
    /* c = 2e-4 N m, v = 2e-7 N m s/rad: at +500 RPM (52.4 rad/s) the bearing takes
     * 2e-4 * 52.4 / sqrt(52.4^2 + 1) + 2e-7 * 52.4 = 2.1044e-4 N m, which the motor adds */
    adcs_wheels_config_t c = adcs_wheels_config_default;
    adcs_wheels_t w;
    adcs_wheels_cmd_t cmd;
    double speed[3] = {500.0 * ADCS_RADPS_PER_RPM, -500.0 * ADCS_RADPS_PER_RPM, 0.0};
    double f = (2e-4 * speed[0] / sqrt((speed[0] * speed[0]) + 1.0)) + (2e-7 * speed[0]);
    (void)state;
    c.friction_coulomb_Nm = 2e-4;
    c.friction_viscous_Nms_per_rad = 2e-7;
    assert_status(adcs_wheels_init(&w, &c), ADCS_OK);
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.01, 0.0, 0.0), speed, 0.1, &cmd), ADCS_OK);
    assert_close(f, 2.1044e-4, 1e-8);
    assert_close(cmd.torque_Nm[0], -0.01 + f, 1e-17); /* spinning +: friction brakes it, the motor adds +f */
    assert_close(cmd.torque_Nm[1], -f, 1e-17);        /* spinning -: the motor adds -f */
    assert_close(cmd.torque_Nm[2], 0.0, 0.0);         /* at rest: none (smoothed to zero) */
    /* the body still gets what it asked for: friction takes the rest */
    assert_vec3_close(cmd.torque_B_Nm, adcs_vec3(0.01, 0.0, 0.0), 1e-17);
    assert_false(cmd.limited);
    /* the sum stays within the torque limit */
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(-1.0, 0.0, 0.0), speed, 0.1, &cmd), ADCS_OK);
    assert_close(cmd.torque_Nm[0], c.max_torque_Nm, 0.0);
    /* and the calibration is checked */
    c.friction_coulomb_Nm = -1e-4;
    assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_RANGE);
    c.friction_coulomb_Nm = 2e-4;
    c.friction_viscous_Nms_per_rad = NAN;
    assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_NANINF);
}

/*
 * Online friction, by hand: a wheel whose true friction is 2e-4 N m (Coulomb, at 500 RPM) and
 * 1e-4 N m on the other two, held by zero body torque. Its speed falls by f dt / I_w per step
 * while uncompensated; the observer finds f within 1% in 10 time constants and the commands
 * then hold every speed. A gap (no tachometer) holds the stale estimate back.
 */
static void test_friction_observed(void **state)
{
    static adcs_wheels_t w;
    const double f_true[3] = {2e-4, -1e-4, 1e-4};
    double speed[3] = {52.36, -52.36, 52.36};
    const adcs_vec3_t zero = adcs_vec3(0.0, 0.0, 0.0);
    adcs_wheels_cmd_t cmd;
    (void)state;
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    assert_close(w.config.friction_time_constant_s, 1.0, 0.0);
    assert_status(adcs_wheels_observe(&w, speed, zero, 0.1), ADCS_OK);
    for (int k = 0; k < 100; k++) {
        assert_status(adcs_wheels_allocate(&w, zero, speed, 0.1, &cmd), ADCS_OK);
        adcs_wheels_commanded(&w, &cmd);
        for (size_t i = 0U; i < 3U; i++) {
            speed[i] += ((cmd.torque_Nm[i] - f_true[i]) * 0.1) / w.config.inertia_kgm2; /* the body does not turn */
        }
        assert_status(adcs_wheels_observe(&w, speed, zero, 0.1), ADCS_OK);
    }
    print_message("friction observed: %.4g %.4g %.4g N m (true 2, -1, 1 e-4)\n", w.friction_Nm[0], w.friction_Nm[1],
                  w.friction_Nm[2]);
    for (size_t i = 0U; i < 3U; i++) {
        assert_close(w.friction_Nm[i], f_true[i], 0.01 * fabs(f_true[i]));
    }
    assert_status(adcs_wheels_allocate(&w, zero, speed, 0.1, &cmd), ADCS_OK);
    for (size_t i = 0U; i < 3U; i++) {
        assert_close(cmd.torque_Nm[i], w.friction_Nm[i], 1e-18); /* the command is the friction: speeds held */
    }
    /* the body turning at 0.01 rad/s^2 about x: the rotor's inertial acceleration includes it */
    {
        adcs_wheels_t turning = w;
        double sp[3] = {speed[0], speed[1], speed[2]};
        adcs_wheels_commanded(&turning, &cmd);
        /* the x rotor keeps its inertial rate less friction: relative to the body it loses 0.001 rad/s more */
        sp[0] += (((cmd.torque_Nm[0] - f_true[0]) * 0.1) / w.config.inertia_kgm2) - 1e-3;
        assert_status(adcs_wheels_observe(&turning, sp, adcs_vec3(1e-3, 0.0, 0.0), 0.1), ADCS_OK);
        assert_close(turning.friction_Nm[0], w.friction_Nm[0], 1e-3 * fabs(f_true[0]));
    }
    /* a tachometer glitch (the x wheel reads 800 rad/s slower after 0.1 s: 6 N m, more than any motor
     * and friction) is not learnt */
    {
        adcs_wheels_t glitched = w;
        double sp[3] = {speed[0] - 800.0, speed[1], speed[2]};
        adcs_wheels_commanded(&glitched, &cmd);
        assert_status(adcs_wheels_observe(&glitched, sp, zero, 0.1), ADCS_OK);
        assert_close(glitched.friction_Nm[0], w.friction_Nm[0], 0.0);
        assert_int_equal(glitched.failed, 0U);
    }
    /* a gap: the estimate is kept but not added to the commands until a sample is observed again */
    adcs_wheels_commanded(&w, NULL);
    assert_false(w.observed);
    assert_status(adcs_wheels_allocate(&w, zero, speed, 0.1, &cmd), ADCS_OK);
    for (size_t i = 0U; i < 3U; i++) {
        assert_close(cmd.torque_Nm[i], 0.0, 0.0);
        assert_true(fabs(w.friction_Nm[i]) > 0.0);
    }
    /* statuses */
    assert_status(adcs_wheels_observe(&w, speed, zero, 0.0), ADCS_ERR_RANGE);
    assert_status(adcs_wheels_observe(&w, speed, adcs_vec3(NAN, 0.0, 0.0), 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_observe(&w, NULL, zero, 0.1), ADCS_ERR_NULL);
    {
        adcs_wheels_config_t c = adcs_wheels_config_default;
        c.friction_time_constant_s = -1.0;
        assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_RANGE);
    }
}

/*
 * A dead wheel: its driver makes no torque, friction alone slows it. Under a steady 1e-3 N m
 * body torque the observer's residual for it runs up to the fail threshold (0.01 N m) and the
 * wheel is marked failed (within 60 s; measured below), its residual held at zero and no longer
 * added; the healthy wheels beside it, with their unknown friction and one driver losing half
 * its torque (a dead band), stay unmarked. A threshold of 0 detects nothing.
 */
static void fly_dead_wheel(double fail_Nm, int steps, adcs_wheels_t *w, int *t_failed)
{
    adcs_wheels_config_t c = adcs_wheels_config_default;
    const double f_true[3] = {2e-4, -1e-4, 1e-4};
    double speed[3] = {52.36, -52.36, 52.36};
    const adcs_vec3_t zero = adcs_vec3(0.0, 0.0, 0.0);
    adcs_wheels_cmd_t cmd;

    c.fail_residual_Nm = fail_Nm;
    assert_status(adcs_wheels_init(w, &c), ADCS_OK);
    assert_status(adcs_wheels_observe(w, speed, zero, 0.1), ADCS_OK);
    *t_failed = -1;
    for (int k = 0; k < steps; k++) {
        assert_status(adcs_wheels_allocate(w, adcs_vec3(1e-3, -1e-3, 1e-3), speed, 0.1, &cmd), ADCS_OK);
        adcs_wheels_commanded(w, &cmd);
        speed[0] += (-f_true[0] * 0.1) / c.inertia_kgm2;                               /* dead */
        speed[1] += (((0.5 * cmd.torque_Nm[1]) - f_true[1]) * 0.1) / c.inertia_kgm2; /* half its torque */
        speed[2] += ((cmd.torque_Nm[2] - f_true[2]) * 0.1) / c.inertia_kgm2;
        assert_status(adcs_wheels_observe(w, speed, zero, 0.1), ADCS_OK);
        if ((*t_failed < 0) && (w->failed != 0U)) {
            *t_failed = k;
        }
    }
}

static void test_dead_wheel_detected(void **state)
{
    static adcs_wheels_t w;
    int t_failed;
    (void)state;
    fly_dead_wheel(0.01, 1200, &w, &t_failed);
    print_message("a dead wheel under a 1e-3 N m command: failed after %.1f s\n", 0.1 * (double)t_failed);
    assert_true((t_failed > 0) && (t_failed < 600));
    assert_int_equal(w.failed, 1U);
    assert_close(w.friction_Nm[0], 0.0, 0.0);
    assert_true(fabs(w.friction_Nm[1]) < 0.005); /* half of its command, about 1e-3 N m, plus its friction */
    fly_dead_wheel(0.0, 1200, &w, &t_failed);
    assert_int_equal(w.failed, 0U);
    assert_int_equal(t_failed, -1);
    {
        adcs_wheels_config_t c = adcs_wheels_config_default;
        c.fail_residual_Nm = -1e-3;
        assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_RANGE);
        c.fail_residual_Nm = NAN;
        assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_NANINF);
    }
}

static void test_wheels_statuses(void **state)
{
    adcs_wheels_config_t c = adcs_wheels_config_default;
    adcs_wheels_t w;
    adcs_wheels_t fresh;
    adcs_wheels_cmd_t cmd;
    double speed[3] = {0.0, NAN, 0.0};
    (void)state;
    (void)memset(&fresh, 0, sizeof(fresh));
    c.n = 2U;
    assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_RANGE);
    c = adcs_wheels_config_default;
    c.axis_B[2] = adcs_vec3(1.0, 1.0, 0.0); /* all three in the x-y plane */
    assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_SINGULAR);
    c.axis_B[2] = adcs_vec3(0.0, 0.0, 0.0);
    assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_RANGE);
    c = adcs_wheels_config_default;
    c.max_torque_Nm = INFINITY;
    assert_status(adcs_wheels_init(&w, &c), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_init(NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_wheels_allocate(&fresh, adcs_vec3(0.0, 0.0, 0.0), speed, 0.1, &cmd), ADCS_ERR_NOT_INIT);
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.0, 0.0, 0.0), speed, 0.1, &cmd), ADCS_ERR_NANINF);
    speed[1] = 0.0;
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.0, 0.0, 0.0), speed, 0.0, &cmd), ADCS_ERR_RANGE);
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.0, NAN, 0.0), speed, 0.1, &cmd), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_allocate(&w, adcs_vec3(0.0, 0.0, 0.0), NULL, 0.1, &cmd), ADCS_ERR_NULL);
    assert_vec3_close(adcs_wheels_momentum(NULL, speed), adcs_vec3(0.0, 0.0, 0.0), 0.0);
}

/* every bound of the configuration, one case each from the defaults (each term of each check made
 * true alone): refused with its status */
static void test_every_config_bound_refused(void **state)
{
    static const test_bound_t CASES[] = {
        {"inertia_kgm2 = NaN", offsetof(adcs_wheels_config_t, inertia_kgm2), false, NAN, ADCS_ERR_NANINF},
        {"inertia_kgm2 = -1", offsetof(adcs_wheels_config_t, inertia_kgm2), false, -1.0, ADCS_ERR_RANGE},
        {"max_torque_Nm = NaN", offsetof(adcs_wheels_config_t, max_torque_Nm), false, NAN, ADCS_ERR_NANINF},
        {"max_torque_Nm = -1", offsetof(adcs_wheels_config_t, max_torque_Nm), false, -1.0, ADCS_ERR_RANGE},
        {"max_speed_radps = NaN", offsetof(adcs_wheels_config_t, max_speed_radps), false, NAN, ADCS_ERR_NANINF},
        {"max_speed_radps = -1", offsetof(adcs_wheels_config_t, max_speed_radps), false, -1.0, ADCS_ERR_RANGE},
        {"friction_coulomb_Nm = NaN", offsetof(adcs_wheels_config_t, friction_coulomb_Nm), false, NAN, ADCS_ERR_NANINF},
        {"friction_coulomb_Nm = -1", offsetof(adcs_wheels_config_t, friction_coulomb_Nm), false, -1.0, ADCS_ERR_RANGE},
        {"friction_viscous_Nms_per_rad = NaN", offsetof(adcs_wheels_config_t, friction_viscous_Nms_per_rad), false, NAN, ADCS_ERR_NANINF},
        {"friction_viscous_Nms_per_rad = -1", offsetof(adcs_wheels_config_t, friction_viscous_Nms_per_rad), false, -1.0, ADCS_ERR_RANGE},
        {"friction_time_constant_s = NaN", offsetof(adcs_wheels_config_t, friction_time_constant_s), false, NAN, ADCS_ERR_NANINF},
        {"friction_time_constant_s = -1", offsetof(adcs_wheels_config_t, friction_time_constant_s), false, -1.0, ADCS_ERR_RANGE},
        {"fail_residual_Nm = NaN", offsetof(adcs_wheels_config_t, fail_residual_Nm), false, NAN, ADCS_ERR_NANINF},
        {"fail_residual_Nm = -1", offsetof(adcs_wheels_config_t, fail_residual_Nm), false, -1.0, ADCS_ERR_RANGE},
        {"n = 2.0", offsetof(adcs_wheels_config_t, n), true, 2.0, ADCS_ERR_RANGE},
        {"n = 5.0", offsetof(adcs_wheels_config_t, n), true, 5.0, ADCS_ERR_RANGE},
    };
    static adcs_wheels_t self;
    adcs_wheels_config_t c;
    size_t i;
    (void)state;

    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        c = adcs_wheels_config_default;
        test_bound_apply(&c, &CASES[i]);
        if (adcs_wheels_init(&self, &c) != CASES[i].want) {
            fail_msg("%s: not refused as it must be", CASES[i].name);
        }
    }
}

/* each function's arguments, each bad one alone: a NULL, wheels not initialised, each number
 * non-finite or out of range; refused with its status, nothing written; the momentum of wheels
 * not initialised is zero */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_wheels_t w;
    static adcs_wheels_t before;
    static adcs_wheels_t cold;
    const double speed[ADCS_WHEELS_MAX] = {10.0, -5.0, 2.0, 0.0};
    double bad_speed[ADCS_WHEELS_MAX] = {10.0, NAN, 2.0, 0.0};
    const adcs_vec3_t t = adcs_vec3(1e-3, 0.0, 0.0);
    const adcs_vec3_t bad = adcs_vec3(INFINITY, 0.0, 0.0);
    adcs_wheels_cmd_t cmd;
    adcs_wheels_config_t c = adcs_wheels_config_default;
    adcs_vec3_t h;
    (void)state;

    (void)memset(&cold, 0, sizeof(cold));
    assert_status(adcs_wheels_init(NULL, NULL), ADCS_ERR_NULL);
    c.axis_B[1] = adcs_vec3(0.0, 0.0, 0.0); /* no direction */
    assert_true(adcs_wheels_init(&w, &c) != ADCS_OK);
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    before = w;
    assert_status(adcs_wheels_allocate(NULL, t, speed, 0.1, &cmd), ADCS_ERR_NULL);
    assert_status(adcs_wheels_allocate(&w, t, NULL, 0.1, &cmd), ADCS_ERR_NULL);
    assert_status(adcs_wheels_allocate(&w, t, speed, 0.1, NULL), ADCS_ERR_NULL);
    assert_status(adcs_wheels_allocate(&cold, t, speed, 0.1, &cmd), ADCS_ERR_NOT_INIT);
    assert_status(adcs_wheels_allocate(&w, bad, speed, 0.1, &cmd), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_allocate(&w, t, bad_speed, 0.1, &cmd), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_allocate(&w, t, speed, NAN, &cmd), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_allocate(&w, t, speed, 0.0, &cmd), ADCS_ERR_RANGE);
    assert_status(adcs_wheels_observe(NULL, speed, t, 0.1), ADCS_ERR_NULL);
    assert_status(adcs_wheels_observe(&w, NULL, t, 0.1), ADCS_ERR_NULL);
    assert_status(adcs_wheels_observe(&cold, speed, t, 0.1), ADCS_ERR_NOT_INIT);
    assert_status(adcs_wheels_observe(&w, bad_speed, t, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_observe(&w, speed, bad, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_observe(&w, speed, t, INFINITY), ADCS_ERR_NANINF);
    assert_status(adcs_wheels_observe(&w, speed, t, 0.0), ADCS_ERR_RANGE);
    assert_status(adcs_wheels_observe(&w, speed, t, 1.5), ADCS_ERR_RANGE);
    assert_memory_equal(&w, &before, sizeof(w));
    adcs_wheels_commanded(NULL, &cmd); /* nothing, no crash */
    h = adcs_wheels_momentum(NULL, speed);
    assert_true(h.v[0] == 0.0);
    h = adcs_wheels_momentum(&w, NULL);
    assert_true(h.v[0] == 0.0);
    h = adcs_wheels_momentum(&cold, speed);
    assert_true((h.v[0] == 0.0) && (h.v[1] == 0.0) && (h.v[2] == 0.0));
    bad_speed[1] = -5.0;
    assert_true(bad_speed[1] == speed[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_every_config_bound_refused),
        cmocka_unit_test(test_three_wheels),
        cmocka_unit_test(test_torque_limit_keeps_the_direction),
        cmocka_unit_test(test_speed_limit),
        cmocka_unit_test(test_four_wheels),
        cmocka_unit_test(test_friction_observed),
        cmocka_unit_test(test_friction_compensated),
        cmocka_unit_test(test_dead_wheel_detected),
        cmocka_unit_test(test_wheels_statuses),
    };

    return cmocka_run_group_tests_name("wheels", tests, NULL, NULL);
}
