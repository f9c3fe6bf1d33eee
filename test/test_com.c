/**
 * @file test_com.c
 * @brief Unit tests of adcs_com: the paper's CoM offset estimated from a
 *        tilting run of the simulator's ideal table, observability, the balancing
 *        correction, statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_com.h"
#include "adcs/adcs_pd.h"
#include "adcs/adcs_wheels.h"
#include "sim_plant.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

/**
 * Fly the table through a sequence of tilted targets (PD on truth, 10 Hz),
 * feeding the estimator at 1 Hz with the gyro (noisy) and the wheel speeds.
 */
static void run(adcs_vec3_t r_cm, bool tilt, int n_steps, double gyro_sigma, adcs_com_t *com)
{
    sim_plant_t p;
    sim_plant_params_t pp;
    adcs_wheels_t w;
    sim_rng_t rng;
    const adcs_euler321_t targets[4] = {{20.0 * DEG, 0.0, 0.0}, {0.0, 20.0 * DEG, 0.0}, {-15.0 * DEG, -15.0 * DEG, 0.0},
                                        {0.0, 0.0, 0.0}};
    int k;

    sim_plant_params_ideal(&pp, r_cm);
    assert_int_equal(sim_plant_init(&p, &pp, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 500.0 * ADCS_RADPS_PER_RPM), 0);
    sim_rng_seed(&rng, 91U);
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    assert_status(adcs_com_init(com, NULL), ADCS_OK);
    for (k = 0; k < n_steps; k++) { /* 10 Hz */
        adcs_quat_t q_cmd = adcs_euler321_to_quat(tilt ? targets[(k / 250) % 4] : targets[3]);
        adcs_vec3_t t;
        adcs_wheels_cmd_t cmd;
        /* cancel the true gravity torque so that the table can be held anywhere */
        adcs_vec3_t ff = adcs_vec3_scale(adcs_vec3_cross(r_cm, sim_plant_down_B(&p)), -22.61 * 9.80665);
        assert_status(adcs_pd_torque(&adcs_pd_config_default, p.q_BN, q_cmd, p.omega_BN_B_radps, adcs_vec3(0.0, 0.0, 0.0),
                                     p.p.J_B_kgm2, sim_plant_h_w_B_Nms(&p), ff, &t),
                      ADCS_OK);
        assert_status(adcs_wheels_allocate(&w, t, p.wheel_radps, 0.1, &cmd), ADCS_OK);
        /* holding the gravity torque loads the wheels: the run must end before they saturate */
        assert_false(cmd.limited);
        sim_plant_advance(&p, cmd.torque_Nm, 0.1);
        if ((k % 10) == 9) {
            adcs_vec3_t gyro = p.omega_BN_B_radps;
            size_t i;
            for (i = 0U; i < 3U; i++) {
                gyro.v[i] += gyro_sigma * sim_rng_normal(&rng);
            }
            assert_status(adcs_com_update(com, gyro, sim_plant_h_w_B_Nms(&p), p.p.J_B_kgm2, sim_plant_down_B(&p), 1.0),
                          ADCS_OK);
        }
    }
}

static void test_paper_offset_estimated_while_tilting(void **state)
{
    const adcs_vec3_t r_true = adcs_vec3(28e-6, 22e-6, 17e-6); /* the paper's 0.028/0.022/0.017 mm */
    adcs_com_t com;
    adcs_vec3_t err;
    size_t i;
    (void)state;
    assert_status(adcs_com_masses_moved(NULL, adcs_vec3(0.0, 0.0, 0.0)), ADCS_ERR_NULL);
    (void)memset(&com, 0, sizeof(com));
    assert_status(adcs_com_masses_moved(&com, adcs_vec3(0.0, 0.0, 0.0)), ADCS_ERR_NOT_INIT);
    run(r_true, true, 1000, 1e-4, &com);
    err = adcs_vec3_sub(com.r_cm_B_m, r_true);
    print_message("CoM estimate (um): %.2f %.2f %.2f (truth 28 22 17), sigma %.2f %.2f %.2f\n",
                  com.r_cm_B_m.v[0] * 1e6, com.r_cm_B_m.v[1] * 1e6, com.r_cm_B_m.v[2] * 1e6,
                  sqrt(com.P_m2.m[0][0]) * 1e6, sqrt(com.P_m2.m[1][1]) * 1e6, sqrt(com.P_m2.m[2][2]) * 1e6);
    for (i = 0U; i < 3U; i++) {
        assert_true(fabs(err.v[i]) <= 4.0 * sqrt(com.P_m2.m[i][i]));
        assert_true(fabs(err.v[i]) < 2e-6); /* 2 um: under a tenth of the offset */
    }
    /* the balancing correction: move 0.1 kg by -r M / m_b along each axis */
    {
        adcs_vec3_t d = adcs_com_balance_mm(&com);
        assert_close(d.v[0], -com.r_cm_B_m.v[0] * 22.61 / 0.1 * 1000.0, 1e-12);
        assert_close(d.v[0], -28e-6 * 226.1 * 1000.0, 0.5); /* about -6.3 mm */
    }
    /* the torque it predicts is the table's */
    {
        adcs_vec3_t u = adcs_vec3(0.0, 0.5, sqrt(0.75));
        adcs_vec3_t t = adcs_com_torque(&com, u);
        adcs_vec3_t t_true = adcs_vec3_scale(adcs_vec3_cross(r_true, u), 22.61 * 9.80665);
        assert_vec3_close(t, t_true, 5e-4);
    }
    /* the masses moved by the recommendation: the estimate follows to the rotation centre, the
     * variance of each axis grows by (move_sigma_frac times its shift)^2 and nothing else changes in
     * the covariance; a move beyond 1 m or a NaN changes nothing */
    {
        adcs_com_t before = com;
        adcs_vec3_t d = adcs_com_balance_mm(&com);
        size_t j;
        assert_status(adcs_com_masses_moved(&com, adcs_vec3(NAN, 0.0, 0.0)), ADCS_ERR_NANINF);
        assert_status(adcs_com_masses_moved(&com, adcs_vec3(0.0, 0.0, 1001.0)), ADCS_ERR_RANGE);
        assert_memory_equal(&before, &com, sizeof(com));
        assert_status(adcs_com_masses_moved(&com, d), ADCS_OK);
        assert_vec3_close(com.r_cm_B_m, adcs_vec3(0.0, 0.0, 0.0), 1e-18);
        for (i = 0U; i < 3U; i++) {
            double grown = 0.2 * before.r_cm_B_m.v[i]; /* the default 20 % of the shift, -r */
            for (j = 0U; j < 3U; j++) {
                double expect = before.P_m2.m[i][j] + ((i == j) ? (grown * grown) : 0.0);
                assert_close(com.P_m2.m[i][j], expect, 1e-12 * fabs(expect));
            }
        }
    }
    /* a motorised move: its start widens the covariance as above and leaves the estimate; its steps
     * move the estimate and leave the covariance; the two together are the move by hand */
    {
        adcs_com_t by_hand = com;
        adcs_com_t motor = com;
        adcs_vec3_t d = adcs_vec3(3.0, -2.0, 1.0);
        assert_status(adcs_com_masses_moved(&by_hand, d), ADCS_OK);
        assert_status(adcs_com_move_started(&motor, d), ADCS_OK);
        assert_memory_equal(&motor.r_cm_B_m, &com.r_cm_B_m, sizeof(com.r_cm_B_m));
        assert_memory_equal(&motor.P_m2, &by_hand.P_m2, sizeof(com.P_m2));
        assert_status(adcs_com_masses_stepped(&motor, adcs_vec3(1.0, -1.0, 0.5)), ADCS_OK);
        assert_status(adcs_com_masses_stepped(&motor, adcs_vec3(2.0, -1.0, 0.5)), ADCS_OK);
        assert_vec3_close(motor.r_cm_B_m, by_hand.r_cm_B_m, 1e-20);
        assert_memory_equal(&motor.P_m2, &by_hand.P_m2, sizeof(com.P_m2));
        assert_status(adcs_com_masses_stepped(&motor, adcs_vec3(NAN, 0.0, 0.0)), ADCS_ERR_NANINF);
        assert_status(adcs_com_move_started(&motor, adcs_vec3(0.0, 1001.0, 0.0)), ADCS_ERR_RANGE);
        assert_status(adcs_com_masses_stepped(NULL, d), ADCS_ERR_NULL);
        assert_memory_equal(&motor.P_m2, &by_hand.P_m2, sizeof(com.P_m2));
    }
}

/*
 * The feed-forward weighted by how well each component is known, by hand: r = (30, 31, 2) um
 * with sigmas (1, 74, 20) um enters as r_i r_i^2 / (r_i^2 + sigma_i^2): x nearly whole, y
 * (31 um against a sigma of 74) at 15%, z at 1%.
 */
static void test_torque_known_weights_by_sigma(void **state)
{
    adcs_com_t com;
    const adcs_vec3_t r = {{30e-6, 31e-6, 2e-6}};
    const double sig[3] = {1e-6, 74e-6, 20e-6};
    const adcs_vec3_t u = adcs_vec3(0.0, 0.5, sqrt(0.75));
    adcs_vec3_t shrunk;
    (void)state;
    assert_status(adcs_com_init(&com, NULL), ADCS_OK);
    com.r_cm_B_m = r;
    (void)memset(&com.P_m2, 0, sizeof(com.P_m2));
    for (size_t i = 0U; i < 3U; i++) {
        com.P_m2.m[i][i] = sig[i] * sig[i];
        shrunk.v[i] = r.v[i] * ((r.v[i] * r.v[i]) / ((r.v[i] * r.v[i]) + (sig[i] * sig[i])));
    }
    assert_close(shrunk.v[0] / r.v[0], 900.0 / 901.0, 1e-12);
    assert_close(shrunk.v[1] / r.v[1], 961.0 / (961.0 + 5476.0), 1e-12);
    assert_vec3_close(adcs_com_torque_known(&com, u),
                      adcs_vec3_scale(adcs_vec3_cross(shrunk, u), com.config.mass_kg * com.config.g_mps2), 1e-18);
    /* known exactly (P = 0), it is the whole torque; at zero it is zero */
    (void)memset(&com.P_m2, 0, sizeof(com.P_m2));
    assert_vec3_close(adcs_com_torque_known(&com, u), adcs_com_torque(&com, u), 1e-18);
    com.r_cm_B_m = adcs_vec3(0.0, 0.0, 0.0);
    assert_vec3_close(adcs_com_torque_known(&com, u), adcs_vec3(0.0, 0.0, 0.0), 0.0);
    assert_vec3_close(adcs_com_torque_known(NULL, u), adcs_vec3(0.0, 0.0, 0.0), 0.0);
}

static void test_level_table_cannot_see_the_vertical_offset(void **state)
{
    /* held level, gravity along body z: r_z does not make a torque, and stays uncertain */
    adcs_com_t com;
    (void)state;
    run(adcs_vec3(28e-6, 22e-6, 17e-6), false, 1000, 1e-4, &com);
    assert_close(com.r_cm_B_m.v[0], 28e-6, 2e-6);
    assert_close(com.r_cm_B_m.v[1], 22e-6, 2e-6);
    assert_true(sqrt(com.P_m2.m[2][2]) > 0.9 * 1e-4); /* still its prior */
    assert_true(sqrt(com.P_m2.m[0][0]) < 1e-5);
}

static void test_com_statuses(void **state)
{
    adcs_com_t com;
    adcs_com_t before;
    adcs_com_config_t c = adcs_com_config_default;
    adcs_mat3_t j = adcs_mat3_identity();
    (void)state;
    (void)memset(&com, 0, sizeof(com));
    assert_status(adcs_com_update(&com, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                  adcs_vec3(0.0, 0.0, 1.0), 1.0),
                  ADCS_ERR_NOT_INIT);
    assert_vec3_close(adcs_com_balance_mm(&com), adcs_vec3(0.0, 0.0, 0.0), 0.0);
    assert_status(adcs_com_init(&com, NULL), ADCS_OK);
    assert_status(adcs_com_update(&com, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                  adcs_vec3(0.0, 0.0, 1.0), 1.0),
                  ADCS_OK);
    before = com;
    assert_status(adcs_com_update(&com, adcs_vec3(NAN, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                  adcs_vec3(0.0, 0.0, 1.0), 1.0),
                  ADCS_ERR_NANINF);
    assert_status(adcs_com_update(&com, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                  adcs_vec3(0.0, 0.0, 0.0), 1.0),
                  ADCS_ERR_DEGENERATE);
    assert_status(adcs_com_update(&com, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                  adcs_vec3(0.0, 0.0, 1.0), 0.0),
                  ADCS_ERR_RANGE);
    assert_status(adcs_com_update(NULL, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                  adcs_vec3(0.0, 0.0, 1.0), 1.0),
                  ADCS_ERR_NULL);
    assert_memory_equal(&com, &before, sizeof(com));
    c.balance_mass_kg = 0.0;
    assert_status(adcs_com_init(&com, &c), ADCS_ERR_RANGE);
    c = adcs_com_config_default;
    c.mass_kg = NAN;
    assert_status(adcs_com_init(&com, &c), ADCS_ERR_NANINF);
}

/* a skipped interval gives no measurement: the sample after it only starts the next interval */
static void test_skip_drops_the_interval(void **state)
{
    adcs_com_t com;
    adcs_com_t before;
    adcs_mat3_t j = adcs_mat3_identity();
    adcs_vec3_t down = adcs_vec3(0.0, 0.0, 1.0);
    (void)state;
    assert_status(adcs_com_init(&com, NULL), ADCS_OK);
    assert_status(adcs_com_update(&com, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j, down, 1.0), ADCS_OK);
    adcs_com_skip(&com);
    before = com;
    /* a large change of rate over the interval (a slew's acceleration): not measured */
    assert_status(adcs_com_update(&com, adcs_vec3(0.01, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j, down, 1.0), ADCS_OK);
    assert_vec3_close(com.r_cm_B_m, before.r_cm_B_m, 0.0);
    assert_memory_equal(&com.P_m2, &before.P_m2, sizeof(com.P_m2));
    assert_true(com.have_prev);
    /* the next interval is measured again: the same change of rate now moves the estimate */
    assert_status(adcs_com_update(&com, adcs_vec3(0.02, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j, down, 1.0), ADCS_OK);
    assert_true(adcs_vec3_norm(com.r_cm_B_m) > 0.0);
    adcs_com_skip(NULL);
}

/* every bound of the configuration, one case each from the defaults (each term of each check made
 * true alone): refused with its status */
static void test_every_config_bound_refused(void **state)
{
    static const test_bound_t CASES[] = {
        {"mass_kg = NaN", offsetof(adcs_com_config_t, mass_kg), false, NAN, ADCS_ERR_NANINF},
        {"mass_kg = -1", offsetof(adcs_com_config_t, mass_kg), false, -1.0, ADCS_ERR_RANGE},
        {"g_mps2 = NaN", offsetof(adcs_com_config_t, g_mps2), false, NAN, ADCS_ERR_NANINF},
        {"g_mps2 = -1", offsetof(adcs_com_config_t, g_mps2), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_torque_Nm = NaN", offsetof(adcs_com_config_t, sigma_torque_Nm), false, NAN, ADCS_ERR_NANINF},
        {"sigma_torque_Nm = -1", offsetof(adcs_com_config_t, sigma_torque_Nm), false, -1.0, ADCS_ERR_RANGE},
        {"q_m2_per_s = NaN", offsetof(adcs_com_config_t, q_m2_per_s), false, NAN, ADCS_ERR_NANINF},
        {"q_m2_per_s = -1", offsetof(adcs_com_config_t, q_m2_per_s), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_r0_m = NaN", offsetof(adcs_com_config_t, sigma_r0_m), false, NAN, ADCS_ERR_NANINF},
        {"sigma_r0_m = -1", offsetof(adcs_com_config_t, sigma_r0_m), false, -1.0, ADCS_ERR_RANGE},
        {"balance_mass_kg = NaN", offsetof(adcs_com_config_t, balance_mass_kg), false, NAN, ADCS_ERR_NANINF},
        {"balance_mass_kg = -1", offsetof(adcs_com_config_t, balance_mass_kg), false, -1.0, ADCS_ERR_RANGE},
        {"max_dt_s = NaN", offsetof(adcs_com_config_t, max_dt_s), false, NAN, ADCS_ERR_NANINF},
        {"max_dt_s = -1", offsetof(adcs_com_config_t, max_dt_s), false, -1.0, ADCS_ERR_RANGE},
        {"move_sigma_frac = NaN", offsetof(adcs_com_config_t, move_sigma_frac), false, NAN, ADCS_ERR_NANINF},
        {"move_sigma_frac = -1", offsetof(adcs_com_config_t, move_sigma_frac), false, -1.0, ADCS_ERR_RANGE},
    };
    static adcs_com_t self;
    adcs_com_config_t c;
    size_t i;
    (void)state;

    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        c = adcs_com_config_default;
        test_bound_apply(&c, &CASES[i]);
        if (adcs_com_init(&self, &c) != CASES[i].want) {
            fail_msg("%s: not refused as it must be", CASES[i].name);
        }
    }
}

/* each function's arguments, each bad one alone: a NULL, an estimator not initialised, each
 * number non-finite, each out of range; refused with its status and the state untouched; the
 * accessors of one not initialised give zero */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_com_t c;
    static adcs_com_t before;
    static const adcs_com_t none;
    const adcs_vec3_t w = adcs_vec3(0.0, 0.0, 0.01);
    const adcs_vec3_t h = adcs_vec3(0.0, 0.0, 0.0);
    const adcs_vec3_t down = adcs_vec3(0.0, 0.0, 1.0);
    const adcs_vec3_t bad = adcs_vec3(NAN, 0.0, 0.0);
    const adcs_mat3_t J = adcs_mat3_identity();
    adcs_mat3_t bad_J = J;
    adcs_com_t cold = none;
    adcs_vec3_t z;
    (void)state;

    bad_J.m[1][2] = INFINITY;
    assert_status(adcs_com_init(NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_com_init(&c, NULL), ADCS_OK);
    assert_status(adcs_com_update(&c, w, h, J, down, 0.1), ADCS_OK); /* it has a previous sample now */
    before = c;
    assert_status(adcs_com_update(NULL, w, h, J, down, 0.1), ADCS_ERR_NULL);
    assert_status(adcs_com_update(&cold, w, h, J, down, 0.1), ADCS_ERR_NOT_INIT);
    assert_status(adcs_com_update(&c, bad, h, J, down, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_com_update(&c, w, bad, J, down, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_com_update(&c, w, h, bad_J, down, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_com_update(&c, w, h, J, bad, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_com_update(&c, w, h, J, down, NAN), ADCS_ERR_NANINF);
    assert_status(adcs_com_update(&c, w, h, J, down, 0.0), ADCS_ERR_RANGE);
    assert_status(adcs_com_update(&c, w, h, J, down, c.config.max_dt_s * 2.0), ADCS_ERR_RANGE);
    assert_memory_equal(&c, &before, sizeof(c));
    /* moves */
    assert_status(adcs_com_masses_moved(NULL, h), ADCS_ERR_NULL);
    assert_status(adcs_com_masses_moved(&cold, h), ADCS_ERR_NOT_INIT);
    assert_status(adcs_com_masses_moved(&c, bad), ADCS_ERR_NANINF);
    assert_status(adcs_com_masses_moved(&c, adcs_vec3(1000.5, 0.0, 0.0)), ADCS_ERR_RANGE);
    assert_status(adcs_com_masses_moved(&c, adcs_vec3(0.0, -1000.5, 0.0)), ADCS_ERR_RANGE);
    assert_status(adcs_com_masses_moved(&c, adcs_vec3(0.0, 0.0, 1000.5)), ADCS_ERR_RANGE);
    assert_status(adcs_com_move_started(&c, bad), ADCS_ERR_NANINF);
    assert_status(adcs_com_masses_stepped(&c, bad), ADCS_ERR_NANINF);
    assert_memory_equal(&c, &before, sizeof(c));
    /* accessors: zero without an estimator */
    z = adcs_com_torque(NULL, down);
    assert_true((z.v[0] == 0.0) && (z.v[1] == 0.0) && (z.v[2] == 0.0));
    z = adcs_com_torque(&cold, down);
    assert_true(z.v[0] == 0.0);
    z = adcs_com_offset_known(&cold);
    assert_true(z.v[0] == 0.0);
    z = adcs_com_offset_known(NULL);
    assert_true(z.v[0] == 0.0);
    z = adcs_com_torque_known(&cold, down);
    assert_true(z.v[0] == 0.0);
    z = adcs_com_torque_known(NULL, down);
    assert_true(z.v[0] == 0.0);
    z = adcs_com_balance_mm(&cold);
    assert_true(z.v[0] == 0.0);
    z = adcs_com_balance_mm(NULL);
    assert_true(z.v[0] == 0.0);
    adcs_com_skip(NULL); /* nothing to do, and no crash */
}

/* the initial covariance is sigma_r0^2 on each axis and nothing off the diagonal */
static void test_initial_covariance(void **state)
{
    adcs_com_config_t c = adcs_com_config_default;
    adcs_com_t self;
    size_t i;
    size_t j;

    (void)state;
    c.sigma_r0_m = 3e-4;
    assert_status(adcs_com_init(&self, &c), ADCS_OK);
    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            assert_close(self.P_m2.m[i][j], (i == j) ? (3e-4 * 3e-4) : 0.0, 1e-22);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_every_config_bound_refused),
        cmocka_unit_test(test_skip_drops_the_interval),
        cmocka_unit_test(test_paper_offset_estimated_while_tilting),
        cmocka_unit_test(test_torque_known_weights_by_sigma),
        cmocka_unit_test(test_level_table_cannot_see_the_vertical_offset),
        cmocka_unit_test(test_com_statuses),
        cmocka_unit_test(test_initial_covariance),
    };

    return cmocka_run_group_tests_name("com", tests, NULL, NULL);
}
