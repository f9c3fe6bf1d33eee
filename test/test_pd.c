/**
 * @file test_pd.c
 * @brief Unit tests of adcs_pd: the law by hand, the gains helper, the
 *        attitude error, and the paper's 30/30 deg maneuver closed around the
 *        simulator's ideal table (Figs. 5-6: steady within 60 s, wheels below 1000 RPM).
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_ekf_euler.h"
#include "adcs/adcs_pd.h"
#include "adcs/adcs_wheels.h"
#include "sim_plant.h"

#define DEG (ADCS_PI / 180.0)

static void test_law_by_hand(void **state)
{
    adcs_pd_config_t c;
    adcs_vec3_t t;
    adcs_quat_t q_cmd = adcs_quat_identity();
    adcs_quat_t q;
    adcs_mat3_t j = adcs_mat3_scale(adcs_mat3_identity(), 2.0);
    (void)state;
    c.kp_Nm_per_rad = adcs_vec3(1.0, 2.0, 3.0);
    c.kd_Nms_per_rad = adcs_vec3(10.0, 20.0, 30.0);
    c.compensate_gyroscopic = false;
    /* 0.1 rad about +z ahead of the command: a restoring torque -Kp 2 sin(0.05) about z */
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(0.0, 0.0, 1.0), 0.1, &q), ADCS_OK);
    assert_status(adcs_pd_torque(&c, q, q_cmd, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                 adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &t),
                  ADCS_OK);
    assert_vec3_close(t, adcs_vec3(0.0, 0.0, -3.0 * 2.0 * sin(0.05)), 1e-15);
    /* rate feedback, and the commanded rate subtracts */
    assert_status(adcs_pd_torque(&c, q_cmd, q_cmd, adcs_vec3(0.01, 0.0, 0.0), adcs_vec3(0.004, 0.0, 0.0), j,
                                 adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.5, 0.0, 0.0), &t),
                  ADCS_OK);
    assert_vec3_close(t, adcs_vec3(0.5 - (10.0 * 0.006), 0.0, 0.0), 1e-15);
    /* the gyroscopic term: w x (J w + h_w) */
    c.compensate_gyroscopic = true;
    assert_status(adcs_pd_torque(&c, q_cmd, q_cmd, adcs_vec3(0.0, 0.0, 0.1), adcs_vec3(0.0, 0.0, 0.1), j,
                                 adcs_vec3(0.3, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &t),
                  ADCS_OK);
    assert_vec3_close(t, adcs_vec3_cross(adcs_vec3(0.0, 0.0, 0.1), adcs_vec3(0.3, 0.0, 0.2)), 1e-15);
    /* a 180 deg error stays bounded: |2 sin(90 deg)| = 2 */
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 0.0, 0.0), ADCS_PI, &q), ADCS_OK);
    c.compensate_gyroscopic = false;
    assert_status(adcs_pd_torque(&c, q, q_cmd, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                 adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &t),
                  ADCS_OK);
    assert_close(adcs_vec3_norm(t), 2.0, 1e-12);
    /* statuses */
    assert_status(adcs_pd_torque(NULL, q, q_cmd, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                 adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &t),
                  ADCS_ERR_NULL);
    assert_status(adcs_pd_torque(&c, q, q_cmd, adcs_vec3(NAN, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), j,
                                 adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &t),
                  ADCS_ERR_NANINF);
}

static void test_gains_and_attitude_error(void **state)
{
    adcs_pd_config_t c;
    adcs_mat3_t j = adcs_mat3_identity();
    adcs_att_error_t e;
    adcs_quat_t a = adcs_euler321_to_quat((adcs_euler321_t){0.0, 0.0, 10.0 * DEG});
    adcs_quat_t b = adcs_euler321_to_quat((adcs_euler321_t){0.0, 0.0, 4.0 * DEG});
    (void)state;
    j.m[1][1] = 2.0;
    assert_status(adcs_pd_gains(j, 0.1, 0.9, true, &c), ADCS_OK);
    assert_vec3_close(c.kp_Nm_per_rad, adcs_vec3(0.01, 0.02, 0.01), 1e-17);
    assert_vec3_close(c.kd_Nms_per_rad, adcs_vec3(0.18, 0.36, 0.18), 1e-16);
    assert_status(adcs_pd_gains(j, 0.0, 0.9, true, &c), ADCS_ERR_RANGE);
    assert_status(adcs_pd_gains(j, 0.1, NAN, true, &c), ADCS_ERR_NANINF);
    assert_status(adcs_pd_gains(j, 0.1, 0.9, true, NULL), ADCS_ERR_NULL);
    /* the default gains are those of wn = 0.1 rad/s, zeta = 0.9 on the paper's inertia */
    {
        adcs_mat3_t jp = adcs_mat3_identity();
        jp.m[0][0] = 0.6953;
        jp.m[1][1] = 0.6075;
        jp.m[2][2] = 1.1724;
        assert_status(adcs_pd_gains(jp, 0.1, 0.9, true, &c), ADCS_OK);
        assert_vec3_close(c.kp_Nm_per_rad, adcs_pd_config_default.kp_Nm_per_rad, 1e-17);
        assert_vec3_close(c.kd_Nms_per_rad, adcs_pd_config_default.kd_Nms_per_rad, 1e-16);
    }
    e = adcs_attitude_error(a, b);
    assert_close(e.yaw_rad, 6.0 * DEG, 1e-15);
    assert_close(e.roll_rad, 0.0, 1e-15);
    assert_close(e.eigenangle_rad, 6.0 * DEG, 1e-15);
}

/** Fly the paper's maneuver with truth feedback: 10 Hz control, the ideal simulated table at 100 Hz. */
static void maneuver(adcs_vec3_t r_cm, bool cancel_gravity, double *final_err_deg, double *max_rpm)
{
    sim_plant_t p;
    sim_plant_params_t pp;
    adcs_wheels_t w;
    adcs_quat_t q_cmd = adcs_euler321_to_quat((adcs_euler321_t){30.0 * DEG, 30.0 * DEG, 0.0});
    double worst_after_60 = 0.0;
    double rpm = 0.0;
    int k;
    size_t i;

    sim_plant_params_ideal(&pp, r_cm);
    assert_int_equal(sim_plant_init(&p, &pp, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 500.0 * ADCS_RADPS_PER_RPM), 0);
    assert_status(adcs_wheels_init(&w, NULL), ADCS_OK);
    for (k = 0; k < 900; k++) { /* 90 s */
        adcs_vec3_t h_w = sim_plant_h_w_B_Nms(&p);
        adcs_vec3_t ff = adcs_vec3(0.0, 0.0, 0.0);
        adcs_vec3_t t;
        adcs_wheels_cmd_t cmd;
        if (cancel_gravity) {
            /* the gravity torque m g r_cm x u, cancelled (adcs_com estimates it in flight) */
            ff = adcs_vec3_scale(adcs_vec3_cross(r_cm, sim_plant_down_B(&p)), -22.61 * 9.80665);
        }
        assert_status(adcs_pd_torque(&adcs_pd_config_default, p.q_BN, q_cmd, p.omega_BN_B_radps, adcs_vec3(0.0, 0.0, 0.0),
                                     p.p.J_B_kgm2, h_w, ff, &t),
                      ADCS_OK);
        assert_status(adcs_wheels_allocate(&w, t, p.wheel_radps, 0.1, &cmd), ADCS_OK);
        sim_plant_advance(&p, cmd.torque_Nm, 0.1);
        for (i = 0U; i < 3U; i++) {
            rpm = fmax(rpm, fabs(p.wheel_radps[i]) / ADCS_RADPS_PER_RPM);
        }
        if (k >= 600) {
            worst_after_60 = fmax(worst_after_60, adcs_quat_angle_between(p.q_BN, q_cmd) / DEG);
        }
    }
    *final_err_deg = worst_after_60;
    *max_rpm = rpm;
}

static void test_paper_maneuver_closed_loop(void **state)
{
    double err;
    double rpm;
    (void)state;
    /* the paper's idealised setting: no CoM torque */
    maneuver(adcs_vec3(0.0, 0.0, 0.0), false, &err, &rpm);
    print_message("30/30 deg, no CoM torque: error after 60 s <= %.3f deg, wheels <= %.0f RPM\n", err, rpm);
    /* the loop has no noise (the truth fed back): the figures are the law's, held within about 10% of what
     * it gives (0.091 deg, 775 RPM; the paper's requirement is 0.5 deg and 1000 RPM) */
    assert_true(err <= 0.10);
    assert_true(rpm < 800.0);
    /* the paper's CoM offset (0.028, 0.022, 0.017) mm: 8.75 mN m the PD cannot hold alone */
    maneuver(adcs_vec3(28e-6, 22e-6, 17e-6), false, &err, &rpm);
    print_message("30/30 deg, paper's CoM offset, no feed-forward: error after 60 s up to %.1f deg\n", err);
    assert_true((err > 40.0) && (err < 46.0)); /* 43.0 deg (doc/paper.md: 16-43 deg) */
    /* with the gravity torque fed forward it is held again */
    maneuver(adcs_vec3(28e-6, 22e-6, 17e-6), true, &err, &rpm);
    print_message("30/30 deg, CoM torque fed forward: error after 60 s <= %.3f deg, wheels <= %.0f RPM\n", err, rpm);
    assert_true(err <= 0.10); /* 0.085 deg */
}

/* each argument of the gains and of the law non-finite, or out of range, alone: refused with its
 * status, nothing written */
static void test_each_bad_argument_refused(void **state)
{
    const adcs_mat3_t J = adcs_ekf_euler_config_default.J_B_kgm2;
    const adcs_quat_t q = adcs_quat_identity();
    const adcs_vec3_t z = adcs_vec3(0.0, 0.0, 0.0);
    adcs_pd_config_t g;
    adcs_vec3_t t = adcs_vec3(7.0, 7.0, 7.0);
    adcs_mat3_t bad_J;
    adcs_quat_t bad_q = q;
    adcs_vec3_t bad_v = adcs_vec3(0.0, NAN, 0.0);
    size_t i;
    (void)state;

    assert_status(adcs_pd_gains(J, 0.1, 0.9, true, NULL), ADCS_ERR_NULL);
    bad_J = J;
    bad_J.m[2][1] = NAN;
    assert_status(adcs_pd_gains(bad_J, 0.1, 0.9, true, &g), ADCS_ERR_NANINF);
    assert_status(adcs_pd_gains(J, INFINITY, 0.9, true, &g), ADCS_ERR_NANINF);
    assert_status(adcs_pd_gains(J, 0.1, NAN, true, &g), ADCS_ERR_NANINF);
    assert_status(adcs_pd_gains(J, 0.0, 0.9, true, &g), ADCS_ERR_RANGE);
    assert_status(adcs_pd_gains(J, 0.1, 0.0, true, &g), ADCS_ERR_RANGE);
    for (i = 0U; i < 3U; i++) {
        bad_J = J;
        bad_J.m[i][i] = 0.0;
        assert_status(adcs_pd_gains(bad_J, 0.1, 0.9, true, &g), ADCS_ERR_RANGE);
    }
    bad_q.q[2] = NAN;
    bad_J = J;
    bad_J.m[0][0] = INFINITY;
    assert_status(adcs_pd_torque(&adcs_pd_config_default, q, q, z, z, J, z, z, NULL), ADCS_ERR_NULL);
    assert_status(adcs_pd_torque(NULL, q, q, z, z, J, z, z, &t), ADCS_ERR_NULL);
    assert_status(adcs_pd_torque(&adcs_pd_config_default, bad_q, q, z, z, J, z, z, &t), ADCS_ERR_NANINF);
    assert_status(adcs_pd_torque(&adcs_pd_config_default, q, bad_q, z, z, J, z, z, &t), ADCS_ERR_NANINF);
    assert_status(adcs_pd_torque(&adcs_pd_config_default, q, q, bad_v, z, J, z, z, &t), ADCS_ERR_NANINF);
    assert_status(adcs_pd_torque(&adcs_pd_config_default, q, q, z, bad_v, J, z, z, &t), ADCS_ERR_NANINF);
    assert_status(adcs_pd_torque(&adcs_pd_config_default, q, q, z, z, bad_J, z, z, &t), ADCS_ERR_NANINF);
    assert_status(adcs_pd_torque(&adcs_pd_config_default, q, q, z, z, J, bad_v, z, &t), ADCS_ERR_NANINF);
    assert_status(adcs_pd_torque(&adcs_pd_config_default, q, q, z, z, J, z, bad_v, &t), ADCS_ERR_NANINF);
    assert_true((t.v[0] == 7.0) && (t.v[1] == 7.0) && (t.v[2] == 7.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_law_by_hand),
        cmocka_unit_test(test_gains_and_attitude_error),
        cmocka_unit_test(test_paper_maneuver_closed_loop),
        cmocka_unit_test(test_each_bad_argument_refused),
    };

    return cmocka_run_group_tests_name("pd", tests, NULL, NULL);
}
