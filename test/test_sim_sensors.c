/**
 * @file test_sim_sensors.c
 * @brief Tests of the simulator's sensor models (sim/sim_sensors) and the table's new
 *        disturbances (sim/sim_plant): the gyro's Allan deviation against its preset's
 *        angle random walk and bias instability, each bus sensor's noise and step, Earth's
 *        rate, the drag, the bearing's torque and the motor's dead band by hand, and the
 *        runs the simulator refuses.
 */
#include "test_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_plant.h"
#include "sim_run.h"
#include "sim_scenario.h"
#include "sim_sensors.h"

#define DEG (ADCS_PI / 180.0)
#define T0_J2000_S 772200000.0 /* 2024-06-20 around 00:00 UTC */

static const adcs_geodetic_t SITE = {41.1055 * DEG, 29.0235 * DEG, 100.0};

/** A level table at rest, its clock set to t_s (the sensors only read the plant). */
static void static_plant(sim_plant_t *pl)
{
    sim_plant_params_t p;
    sim_plant_params_default(&p);
    assert_int_equal(sim_plant_init(pl, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 0.0), 0);
}

/** The overlapping Allan deviation of y (n samples at period tau0) at m samples per cluster. */
static double allan(const double *cum, size_t n, size_t m, double tau0)
{
    /* cum[k] = sum of y[0..k-1]: theta(k) = tau0 cum[k] */
    double s = 0.0;
    size_t k;
    size_t count = 0U;
    double tau = (double)m * tau0;

    for (k = 0U; (k + (2U * m)) <= n; k++) {
        double d = ((cum[k + (2U * m)] - (2.0 * cum[k + m])) + cum[k]) * tau0;
        s += d * d;
        count++;
    }
    return sqrt(s / (2.0 * tau * tau * (double)count));
}

static void test_gyro_allan_matches_preset(void **state)
{
    /* the MPU-6050 preset at 100 Hz (its density and bias instability; a shorter record's
     * worth of samples), read by the driver at 10 Hz for 40,000 s */
    static sim_sensors_t s;
    static sim_plant_t pl;
    sim_sensor_params_t p;
    const double read_s = 0.1;
    const size_t n = 400000U;
    double *cum = malloc((n + 1U) * sizeof(double));
    double arw;
    double b;
    double at1;
    double floor_min = 1.0;
    size_t k;
    size_t m;
    adcs_input_t in;
    (void)state;
    assert_non_null(cum);
    sim_sensor_params_default(&p);
    assert_int_equal(sim_sensor_preset(&p, "imu", "mpu6050"), 0);
    p.gyro_rate_hz = 100.0;
    p.gyro_dlpf_hz = 20.0;
    p.gyro_lsb_radps = 0.0; /* the quantisation's own noise is not the preset's ARW */
    arw = p.gyro_noise_density_radps_rthz / sqrt(2.0);
    b = p.gyro_bias_instability_radps;
    static_plant(&pl);
    assert_int_equal(sim_sensors_init(&s, &p, SITE, T0_J2000_S, 7U), 0);
    sim_sensors_tick(&s, &pl);
    cum[0] = 0.0;
    for (k = 0U; k < n; k++) {
        pl.t_s = (double)(k + 1U) * read_s;
        sim_sensors_tick(&s, &pl);
        sim_sensors_sample(&s, &pl, &in);
        cum[k + 1U] = cum[k] + in.gyro_B_radps.v[0];
    }
    at1 = allan(cum, n, 10U, read_s);
    for (m = 300U; m <= 3000U; m += 300U) { /* tau 30 ... 300 s */
        floor_min = fmin(floor_min, allan(cum, n, m, read_s));
    }
    print_message("ADEV(1 s) %.3e (ARW %.3e), floor %.3e (0.664 B %.3e)\n", at1, arw, floor_min, 0.664 * b);
    /* ARW from the one-sided density (the datasheets'): N = density / sqrt(2), ADEV(1 s) = N; the
     * flicker part adds 0.47 B there (+6 % for this part) */
    assert_true(fabs((at1 / arw) - 1.0) < 0.10);
    assert_true(fabs((floor_min / (0.664 * b)) - 1.0) < 0.10);
    free(cum);
}

/** The standard deviation of n samples of one axis of a bus sensor read at each of its samples. */
static void bus_noise(const char *kind, const char *preset, double *std_out, double *lsb_out, int which)
{
    static sim_sensors_t s;
    static sim_plant_t pl;
    sim_sensor_params_t p;
    const size_t n = 20000U;
    double sum = 0.0;
    double sq = 0.0;
    double period;
    size_t k;
    adcs_input_t in;

    sim_sensor_params_default(&p);
    assert_int_equal(sim_sensor_preset(&p, kind, preset), 0);
    p.gyro_bias_instability_radps = 0.0;
    period = 1.0 / ((which == 0) ? p.gyro_rate_hz : ((which == 1) ? p.accel_rate_hz : p.mag_rate_hz));
    static_plant(&pl);
    assert_int_equal(sim_sensors_init(&s, &p, SITE, T0_J2000_S, 3U), 0);
    sim_sensors_tick(&s, &pl);
    for (k = 0U; k < n; k++) {
        double x;
        pl.t_s = (double)(k + 1U) * period;
        sim_sensors_tick(&s, &pl);
        sim_sensors_sample(&s, &pl, &in);
        x = (which == 0) ? in.gyro_B_radps.v[0] : ((which == 1) ? in.accel_B_mps2.v[0] : in.mag_B_nT.v[0]);
        if ((k > 0U) && (k < 2000U)) { /* every output a whole number of steps (one sample a read) */
            double lsb = (which == 0) ? p.gyro_lsb_radps : ((which == 1) ? p.accel_lsb_mps2 : p.mag_lsb_nT);
            assert_true(fabs((x / lsb) - round(x / lsb)) < 1e-6);
        }
        if (k >= 1000U) { /* past the filter's start */
            sum += x;
            sq += x * x;
        }
    }
    *std_out = sqrt((sq - ((sum * sum) / (double)(n - 1000U))) / (double)(n - 1001U));
    *lsb_out = (which == 0) ? p.gyro_lsb_radps : ((which == 1) ? p.accel_lsb_mps2 : p.mag_lsb_nT);
}

static void test_bus_noise_and_step(void **state)
{
    /* a first-order filter of gain a on white noise of sigma w: sigma w sqrt(a / (2 - a));
     * w = density sqrt(rate / 2); the magnetometer's noise is its RMS, plus the step's lsb^2 / 12 */
    sim_sensor_params_t p;
    double sd;
    double lsb;
    double a;
    double expect;
    (void)state;
    sim_sensor_params_default(&p);
    assert_int_equal(sim_sensor_preset(&p, "imu", "mpu6050"), 0);
    bus_noise("imu", "mpu6050", &sd, &lsb, 0);
    a = 1.0 - exp(-2.0 * ADCS_PI * p.gyro_dlpf_hz / p.gyro_rate_hz);
    expect = p.gyro_noise_density_radps_rthz * sqrt(0.5 * p.gyro_rate_hz) * sqrt(a / (2.0 - a));
    expect = sqrt((expect * expect) + ((lsb * lsb) / 12.0));
    print_message("mpu6050 gyro: %.3e rad/s per sample (model %.3e), step %.3e rad/s\n", sd, expect, lsb);
    assert_true(fabs((sd / expect) - 1.0) < 0.05);
    assert_close(lsb, 1.3323e-4, 1e-7); /* 131 LSB/(deg/s) */
    bus_noise("imu", "mpu6050", &sd, &lsb, 1);
    a = 1.0 - exp(-2.0 * ADCS_PI * p.accel_dlpf_hz / p.accel_rate_hz);
    expect = p.accel_noise_density_mps2_rthz * sqrt(0.5 * p.accel_rate_hz) * sqrt(a / (2.0 - a));
    print_message("mpu6050 accelerometer: %.3e m/s^2 per sample (model %.3e)\n", sd, expect);
    assert_true(fabs((sd / expect) - 1.0) < 0.05);
    bus_noise("magnetometer", "hmc5883l", &sd, &lsb, 2);
    expect = sqrt((200.0 * 200.0) + ((lsb * lsb) / 12.0));
    print_message("hmc5883l: %.1f nT per sample (model %.1f), step %.1f nT\n", sd, expect, lsb);
    assert_true(fabs((sd / expect) - 1.0) < 0.05);
    assert_close(lsb, 73.0, 1e-9);
}

static void test_earth_rate_sensed(void **state)
{
    /* a level table at rest at 41.1 N: the gyro senses (Omega cos lat, 0, -Omega sin lat) */
    static sim_sensors_t s;
    static sim_plant_t pl;
    sim_sensor_params_t p;
    adcs_input_t in;
    const double om = 7.292115e-5;
    (void)state;
    sim_sensor_params_default(&p);
    p.gyro_noise_radps = 0.0;
    p.gyro_lsb_radps = 0.0;
    p.earth_rate = true;
    static_plant(&pl);
    assert_int_equal(sim_sensors_init(&s, &p, SITE, T0_J2000_S, 1U), 0);
    sim_sensors_sample(&s, &pl, &in);
    assert_close(in.gyro_B_radps.v[0], om * cos(SITE.lat_rad), 1e-15);
    assert_close(in.gyro_B_radps.v[1], 0.0, 1e-15);
    assert_close(in.gyro_B_radps.v[2], -om * sin(SITE.lat_rad), 1e-15);
}

static void test_drag_bearing_deadband_by_hand(void **state)
{
    static sim_plant_t s;
    sim_plant_params_t p;
    const double zero[3] = {0.0, 0.0, 0.0};
    const double w0 = 0.1;
    double j_body;
    double expect;
    adcs_vec3_t w;
    (void)state;
    /* drag alone, diagonal J, spinning about z: (J_zz - I_w) dw/dt = -c w^2 over one 10-ms step (the
     * free rotors keep their inertial rate: the body decelerates without their spin inertia) */
    sim_plant_params_default(&p);
    p.J_B_kgm2 = adcs_mat3_identity();
    p.gravity_torque = false;
    p.wheel.coulomb_Nm = 0.0;
    p.wheel.viscous_Nm_per_radps = 0.0;
    p.drag_Nms2 = 1e-3;
    assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, w0), 0.0), 0);
    sim_plant_advance(&s, zero, 0.01);
    j_body = 1.0 - p.wheel.inertia_kgm2;
    expect = w0 / (1.0 + (p.drag_Nms2 * w0 * 0.01 / j_body)); /* dw/dt = -(c / J) w^2: w0 / (1 + c w0 t / J) */
    assert_close(s.omega_BN_B_radps.v[2], expect, 1e-12);
    /* the bearing's torque about the vertical, level and at rest: dw_z/dt = tau_b / (J_zz - I_w) */
    p.drag_Nms2 = 0.0;
    p.bearing_torque_Nm = 1e-5;
    assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 0.0), 0);
    sim_plant_advance(&s, zero, 1.0);
    w = s.omega_BN_B_radps;
    assert_close(w.v[2], 1e-5 / j_body, 1e-12);
    assert_close(w.v[0], 0.0, 1e-15);
    /* the dead band: a wheel inside it makes deadband_gain of the torque, outside all of it */
    p.bearing_torque_Nm = 0.0;
    p.wheel.deadband_radps = 100.0 * ADCS_RADPS_PER_RPM;
    p.wheel.deadband_gain = 0.5;
    {
        /* 1e-3 N m: 1.33 rad/s^2 outside the band, half inside, measured from 0.2 s (the driver's
         * 20-ms lag settled) to 0.6 s; the wheel stays inside (50 RPM + 2.5 RPM). Relative to the body,
         * which turns the other way at tau / (J_xx - I_w) */
        const double cmd[3] = {1e-3, 0.0, 0.0};
        const double w_start[2] = {50.0 * ADCS_RADPS_PER_RPM, 500.0 * ADCS_RADPS_PER_RPM};
        const double gain[2] = {0.5, 1.0};
        size_t c;
        for (c = 0U; c < 2U; c++) {
            double w1;
            assert_int_equal(sim_plant_init(&s, &p, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), w_start[c]), 0);
            sim_plant_advance(&s, cmd, 0.2);
            w1 = s.wheel_radps[0];
            sim_plant_advance(&s, cmd, 0.4);
            assert_close((s.wheel_radps[0] - w1) / 0.4,
                         gain[c] * cmd[0] * ((1.0 / p.wheel.inertia_kgm2) + (1.0 / j_body)), 1e-3);
        }
    }
}

static void test_refused_runs(void **state)
{
    /* a control rate that does not divide the dynamics rate, and a non-finite wheel command */
    static sim_scenario_t sc;
    static sim_table_t tab;
    char err[256];
    adcs_input_t in;
    adcs_output_t out;
    (void)state;
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_set(&sc, "control_rate_hz", "30", err, sizeof(err)), 0);
    assert_int_equal(sim_table_init(&tab, &sc, NULL, err, sizeof(err)), -1);
    assert_non_null(strstr(err, "does not divide"));
    sim_scenario_default(&sc);
    assert_int_equal(sim_table_init(&tab, &sc, NULL, err, sizeof(err)), 0);
    assert_int_equal(sim_table_sample(&tab, &in), 0);
    (void)memset(&out, 0, sizeof(out));
    out.q_BN = adcs_quat_identity();
    out.q_target_RN = adcs_quat_identity();
    out.wheel_torque_Nm[1] = NAN;
    assert_int_equal(sim_table_apply(&tab, ADCS_OK, &out, err, sizeof(err)), -1);
    assert_non_null(strstr(err, "non-finite"));
    assert_close(tab.plant.t_s, 0.0, 0.0); /* the plant did not move */
}

static void test_presets_and_setting(void **state)
{
    static sim_scenario_t sc;
    char err[256];
    (void)state;
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_set(&sc, "imu", "bmi088", err, sizeof(err)), 0);
    assert_true(sc.sensors.imu_bus);
    assert_int_equal(sim_scenario_set(&sc, "imu", "mpu9999", err, sizeof(err)), -1);
    assert_int_equal(sim_scenario_set(&sc, "magnetometer", "rm3100", err, sizeof(err)), 0);
    assert_close(sc.sensors.mag_noise_nT, 15.0, 0.0);
    assert_int_equal(sim_scenario_set(&sc, "sun_sensor", "coarse", err, sizeof(err)), 0);
    assert_int_equal(sim_scenario_set(&sc, "setting", "realistic", err, sizeof(err)), 0);
    assert_string_equal(sc.sensors.imu_name, "mpu6050");
    assert_true(sc.plant.gravity_torque);
    assert_close(adcs_vec3_norm(sc.plant.r_cm0_B_m), 1e-6, 1e-15);
    assert_true(sc.plant.wheel.coulomb_Nm > 0.0);
    assert_true(sc.sensors.earth_rate);
    assert_int_equal(sim_scenario_set(&sc, "setting", "ideal", err, sizeof(err)), 0);
    assert_false(sc.sensors.imu_bus);
    assert_false(sc.sensors.earth_rate);
    assert_close(sc.sensors.gyro_noise_radps, 1e-4, 0.0);
    assert_close(sc.plant.drag_Nms2, 0.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gyro_allan_matches_preset),
        cmocka_unit_test(test_bus_noise_and_step),
        cmocka_unit_test(test_earth_rate_sensed),
        cmocka_unit_test(test_drag_bearing_deadband_by_hand),
        cmocka_unit_test(test_refused_runs),
        cmocka_unit_test(test_presets_and_setting),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
