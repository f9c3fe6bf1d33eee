/**
 * @file test_sim_plant.c
 * @brief Tests of the simulator's table (sim/sim_plant): momentum conservation
 *        over an hour, the pendulum period of a vertical CoM offset, the
 *        wheel motor's current and back-EMF limits, friction, the touch-down.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_wheels.h"
#include "sim_plant.h"

#define DEG (ADCS_PI / 180.0)

static void torque_free(sim_plant_params_t *p)
{
    sim_plant_params_default(p);
    p->gravity_torque = false;
    p->disturbance_B_Nm = adcs_vec3(0.0, 0.0, 0.0);
    p->tilt_limit_rad = ADCS_PI; /* free rotation for this test */
}

static void test_momentum_conserved_over_an_hour(void **state)
{
    /* no external torque: the wheels' motors and friction are internal, so the total
     * angular momentum in N is constant; friction spins the wheels down meanwhile */
    static sim_plant_t s;
    sim_plant_params_t p;
    const double cmd[3] = {2e-4, -1e-4, 5e-5};
    adcs_vec3_t H0;
    adcs_vec3_t H;
    double worst = 0.0;
    int k;
    (void)state;
    torque_free(&p);
    assert_int_equal(sim_plant_init(&s, &p, adcs_euler321_to_quat((adcs_euler321_t){0.2, -0.1, 1.0}),
                                    adcs_vec3(0.02, -0.015, 0.03), 500.0 * ADCS_RADPS_PER_RPM),
                     0);
    H0 = sim_plant_H_N_Nms(&s);
    for (k = 0; k < 3600; k++) {
        sim_plant_advance(&s, (k < 600) ? cmd : (const double[3]){0.0, 0.0, 0.0}, 1.0);
        H = sim_plant_H_N_Nms(&s);
        worst = fmax(worst, adcs_vec3_norm(adcs_vec3_sub(H, H0)) / adcs_vec3_norm(H0));
    }
    print_message("|H_N - H_N(0)| / |H_N(0)| over 3600 s: %.2e; wheel x %.1f RPM at the end\n", worst,
                  s.wheel_radps[0] / ADCS_RADPS_PER_RPM);
    assert_true(worst < 1e-10);
    assert_false(s.touched_down);
    assert_close(s.t_s, 3600.0, 1e-6);
    /* the wheels spun down by friction: the exchange was real */
    assert_true(fabs(s.wheel_radps[0]) < 0.5 * 500.0 * ADCS_RADPS_PER_RPM);
}

static void test_pendulum_period(void **state)
{
    /* CoM L below the rotation centre, diagonal J, wheels at rest, roll 1 deg:
     * J_xx phi'' = -m g L sin(phi), T = 2 pi sqrt(J_xx / (m g L)) (1 + phi0^2/16) */
    static sim_plant_t s;
    sim_plant_params_t p;
    const double zero[3] = {0.0, 0.0, 0.0};
    const double L = 1e-3;
    double t_prev = 0.0;
    double roll_prev = 0.0;
    double crossings[8];
    int n = 0;
    double T_expected;
    double T_measured;
    int k;
    (void)state;
    sim_plant_params_default(&p);
    p.J_B_kgm2 = (adcs_mat3_t){{{0.6953, 0.0, 0.0}, {0.0, 0.6075, 0.0}, {0.0, 0.0, 1.1724}}};
    p.r_cm0_B_m = adcs_vec3(0.0, 0.0, L);
    p.dt_s = 0.001;
    p.wheel.coulomb_Nm = 0.0; /* free rotors: they keep their inertial rate and do not swing with the body, */
    p.wheel.viscous_Nm_per_radps = 0.0; /* so the pendulum's inertia is J_xx - I_w */
    assert_int_equal(sim_plant_init(&s, &p, adcs_euler321_to_quat((adcs_euler321_t){1.0 * DEG, 0.0, 0.0}),
                                    adcs_vec3(0.0, 0.0, 0.0), 0.0),
                     0);
    T_expected = 2.0 * ADCS_PI * sqrt((0.6953 - p.wheel.inertia_kgm2) / (p.mass_kg * SIM_G_MPS2 * L)) * (1.0 + ((DEG * DEG) / 16.0));
    roll_prev = adcs_quat_to_euler321(s.q_BN).roll_rad;
    for (k = 0; (k < 200000) && (n < 8); k++) {
        double roll;
        sim_plant_advance(&s, zero, p.dt_s);
        roll = adcs_quat_to_euler321(s.q_BN).roll_rad;
        if ((roll_prev > 0.0) && (roll <= 0.0)) { /* downward zero crossing, interpolated */
            crossings[n++] = t_prev + (p.dt_s * roll_prev / (roll_prev - roll));
        }
        t_prev = s.t_s;
        roll_prev = roll;
    }
    assert_int_equal(n, 8);
    T_measured = (crossings[7] - crossings[0]) / 7.0;
    print_message("pendulum period: %.6f s measured, %.6f s expected\n", T_measured, T_expected);
    assert_close(T_measured, T_expected, 1e-5 * T_expected);
}

static void test_wheel_motor_limits(void **state)
{
    static sim_plant_t s;
    sim_plant_params_t p;
    const double big[3] = {5.0, -5.0, 0.0};
    double limit_Nm;
    double top_radps;
    int k;
    (void)state;
    torque_free(&p);
    p.wheel.viscous_Nm_per_radps = 0.0;
    p.wheel.coulomb_Nm = 0.0;
    assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 0.0), 0);
    /* the current limit: 40 A of kt, reached through the motor's lag */
    sim_plant_advance(&s, big, 0.2);
    limit_Nm = p.wheel.kt_NmpA * p.wheel.current_max_A;
    assert_close(s.motor_Nm[0], limit_Nm, 1e-3 * limit_Nm);
    assert_close(s.motor_Nm[1], -limit_Nm, 1e-3 * limit_Nm);
    assert_close(s.motor_Nm[2], 0.0, 0.0);
    /* the back-EMF: full command for a minute, the wheel tops out at V / kt = 9240 RPM */
    for (k = 0; k < 60; k++) {
        sim_plant_advance(&s, big, 1.0);
    }
    top_radps = p.wheel.bus_V / p.wheel.kt_NmpA;
    print_message("top speed %.1f RPM (V/kt = %.1f RPM)\n", s.wheel_radps[0] / ADCS_RADPS_PER_RPM,
                  top_radps / ADCS_RADPS_PER_RPM);
    assert_close(top_radps / ADCS_RADPS_PER_RPM, 9240.0, 0.5);
    assert_true(s.wheel_radps[0] <= top_radps);
    assert_true(s.wheel_radps[0] > 0.99 * top_radps);
    assert_true(s.wheel_radps[1] >= -top_radps);
    /* braking is not limited by the back-EMF */
    {
        const double brake[3] = {-5.0, 5.0, 0.0};
        sim_plant_advance(&s, brake, 0.5);
        assert_true(s.wheel_radps[0] < 0.9 * top_radps);
    }
}

static void test_friction_decelerates(void **state)
{
    /* viscous + Coulomb at 500 RPM: dW/dt = -(c_v W + c_c W / sqrt(1 + W^2)) / I_w */
    static sim_plant_t s;
    sim_plant_params_t p;
    const double zero[3] = {0.0, 0.0, 0.0};
    double W0 = 500.0 * ADCS_RADPS_PER_RPM;
    double expected_rate;
    double W1;
    (void)state;
    torque_free(&p);
    assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), W0), 0);
    sim_plant_advance(&s, zero, 0.1);
    W1 = s.wheel_radps[2];
    expected_rate = -((p.wheel.viscous_Nm_per_radps * W0) + (p.wheel.coulomb_Nm * W0 / sqrt(1.0 + (W0 * W0)))) / p.wheel.inertia_kgm2;
    assert_close((W1 - W0) / 0.1, expected_rate, 0.01 * fabs(expected_rate));
}

static void test_touch_down(void **state)
{
    /* the paper's offset and no control: the table falls and touches down at 45 deg */
    static sim_plant_t s;
    sim_plant_params_t p;
    const double zero[3] = {0.0, 0.0, 0.0};
    (void)state;
    sim_plant_params_default(&p);
    assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 0.0), 0);
    sim_plant_advance(&s, zero, 120.0);
    print_message("touched down after %.2f s at %.2f deg\n", s.t_s, sim_plant_tilt_rad(&s) / DEG);
    assert_true(s.touched_down);
    assert_true(s.t_s < 60.0);
    assert_true(sim_plant_tilt_rad(&s) >= p.tilt_limit_rad);
    assert_true(sim_plant_tilt_rad(&s) < p.tilt_limit_rad + (1.0 * DEG));
    /* the balance masses move the CoM by m_b / M per mm */
    sim_plant_move_balance(&s, adcs_vec3(-6.33, 0.0, 0.0));
    assert_close(sim_plant_r_cm_B_m(&s).v[0], 28e-6 - (6.33e-3 * 0.1 / 22.61), 1e-15);
}

static void test_bad_parameters(void **state)
{
    static sim_plant_t s;
    sim_plant_params_t p;
    (void)state;
    sim_plant_params_default(&p);
    p.dt_s = 0.0;
    assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 0.0), -1);
    sim_plant_params_default(&p);
    p.J_B_kgm2 = (adcs_mat3_t){{{1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}}};
    assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 0.0), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_momentum_conserved_over_an_hour),
        cmocka_unit_test(test_pendulum_period),
        cmocka_unit_test(test_wheel_motor_limits),
        cmocka_unit_test(test_friction_decelerates),
        cmocka_unit_test(test_touch_down),
        cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
