/**
 * @file test_sim_scenario.c
 * @brief Tests of the simulator's scenario files (sim/sim_scenario): every
 *        shipped scenario loads; unknown keys, bad values, bad events are
 *        rejected with file:line and the reason; units are converted.
 */
#define _POSIX_C_SOURCE 200809L

#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "adcs/adcs_wheels.h"
#include "sim_scenario.h"

#define DEG (ADCS_PI / 180.0)

static const char *const SHIPPED[] = {"maneuver",        "successive",       "svd_ekf", "mag_calibration",
                                      "mag_calibration_noise", "conventional_ekf", "mekf",    "balance",
                                      "monte_carlo", "soak", "faults"};

/** Write text to a fresh temporary file; its path in path[64]. */
static void write_tmp(const char *text, char *path)
{
    int fd;
    FILE *f;
    (void)strcpy(path, "/tmp/adcs_scn_XXXXXX");
    fd = mkstemp(path);
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    assert_non_null(f);
    assert_true(fputs(text, f) >= 0);
    assert_int_equal(fclose(f), 0);
}

static int load_text(const char *text, sim_scenario_t *sc, char *err, size_t n)
{
    char path[64];
    int rc;
    write_tmp(text, path);
    sim_scenario_default(sc);
    rc = sim_scenario_load(sc, path, err, n);
    (void)unlink(path);
    return rc;
}

static void test_shipped_scenarios_load(void **state)
{
    static sim_scenario_t sc;
    char err[256];
    char path[512];
    size_t i;
    (void)state;
    for (i = 0U; i < (sizeof(SHIPPED) / sizeof(SHIPPED[0])); i++) {
        (void)snprintf(path, sizeof(path), "%s/%s.scn", ADCS_SIM_SCENARIOS, SHIPPED[i]);
        sim_scenario_default(&sc);
        if (sim_scenario_load(&sc, path, err, sizeof(err)) != 0) {
            fail_msg("%s", err);
        }
        /* the file's name key is the file's name: the logs are named after it */
        assert_string_equal(sc.name, SHIPPED[i]);
    }
}

static void test_units_converted(void **state)
{
    static sim_scenario_t sc;
    char err[256];
    (void)state;
    assert_int_equal(load_text("# comment\n\nname = unit_check  # trailing comment\n"
                               "com_offset_um = 28 22 17\ninitial_attitude_deg = 10 -20 30\n"
                               "initial_wheel_rpm = 1000\ndynamics_rate_hz = 200\nestimator_rate_hz = 2\n"
                               "gravity_torque = off\nestimator = mekf\nstart_utc = 2025-03-01T12:30:00\n"
                               "event = 5 target 30 30 0\nevent = 5 mode point\nevent = 60 balance\n"
                               "event = 70 masses 1.5 -2 0\nevent = 80 fault gyro_stuck z 12.5\n",
                               &sc, err, sizeof(err)),
                     0);
    assert_string_equal(sc.name, "unit_check");
    assert_vec3_close(sc.plant.r_cm0_B_m, adcs_vec3(28e-6, 22e-6, 17e-6), 1e-18);
    assert_close(sc.initial_rad.pitch_rad, -20.0 * DEG, 1e-15);
    assert_close(sc.initial_wheel_radps, 1000.0 * ADCS_RADPS_PER_RPM, 1e-12);
    assert_close(sc.plant.dt_s, 0.005, 1e-15);
    assert_close(sc.adcs.estimator_period_s, 0.5, 1e-15);
    assert_false(sc.plant.gravity_torque);
    assert_int_equal(sc.adcs.estimator, ADCS_EST_MEKF);
    assert_int_equal(sc.start_utc.month, 3);
    assert_int_equal(sc.start_utc.minute, 30);
    assert_int_equal(sc.n_events, 5U);
    /* the table's inertia is the flight software's too */
    assert_int_equal(sim_scenario_set(&sc, "inertia_kgm2", "1 0 0 0 2 0 0 0 3", err, sizeof(err)), 0);
    assert_close(sc.plant.J_B_kgm2.m[1][1], 2.0, 0.0);
    assert_mat3_close(sc.adcs.J_B_kgm2, sc.plant.J_B_kgm2, 0.0);
    assert_int_equal(sc.events[4].kind, SIM_EV_FAULT);
    assert_int_equal(sc.events[4].fault, SIM_FAULT_GYRO_STUCK);
    assert_int_equal(sc.events[4].axis, 2U);
    assert_close(sc.events[4].duration_s, 12.5, 0.0);
    assert_int_equal(sc.events[3].kind, SIM_EV_MASSES);
    assert_vec3_close(sc.events[3].masses_mm, adcs_vec3(1.5, -2.0, 0.0), 0.0);
    assert_int_equal(sc.events[0].kind, SIM_EV_TARGET);
    assert_close(sc.events[0].target_rad.roll_rad, 30.0 * DEG, 1e-15);
    assert_int_equal(sc.events[1].mode, ADCS_MODE_POINT);
    assert_int_equal(sc.events[2].kind, SIM_EV_BALANCE);
}

static void expect_error(const char *text, const char *line, const char *reason)
{
    static sim_scenario_t sc;
    char err[256];
    assert_int_equal(load_text(text, &sc, err, sizeof(err)), -1);
    if ((strstr(err, line) == NULL) || (strstr(err, reason) == NULL)) {
        fail_msg("'%s' lacks '%s' or '%s'", err, line, reason);
    }
}

static void test_bad_input_rejected_with_line_and_reason(void **state)
{
    (void)state;
    expect_error("duration_s = 10\nspeed_of_light = 3\n", ":2: speed_of_light", "unknown key");
    expect_error("duration_s = ten\n", ":1: duration_s", "expected a number");
    expect_error("duration_s = -5\n", ":1: duration_s", "[0.1, 86400]");
    expect_error("duration_s = 5 6\n", ":1: duration_s", "expected a number");
    expect_error("\n\ncom_offset_um = 1 2\n", ":3: com_offset_um", "three numbers");
    expect_error("gravity_torque = yes\n", ":1: gravity_torque", "on or off");
    expect_error("estimator = kalman\n", ":1: estimator", "svd_ekf");
    expect_error("start_utc = 2024-02-30T00:00:00\n", ":1: start_utc", "valid UTC");
    expect_error("name = two words\n", ":1: name", "a word");
    expect_error("just some text\n", ":1:", "key = value");
    expect_error("event = 10 target 30 30 0\nevent = 5 mode point\n", ":2: event", "time order");
    expect_error("event = 1 target 30 100 0\n", ":1: event", "pitch");
    expect_error("event = 1 mode safe\n", ":1: event", "standby, rate_damp, point or balance");
    expect_error("event = 1 dance\n", ":1: event", "unknown kind");
    expect_error("event = 1 masses 1 2 2000\n", ":1: event", "within +-1000");
    expect_error("event = 1 fault gyro_melts\n", ":1: event", "fault needs");
    expect_error("event = 1 fault gyro_off 0\n", ":1: event", "SECONDS in (0, 86400]");
    expect_error("event = 1 fault gyro_stuck w 10\n", ":1: event", "axis x, y or z");
    expect_error("event = 1 fault wheel_fail y 3\n", ":1: event", "the axis only");
    expect_error("event = 1 fault mag_bias_jump 1 2\n", ":1: event", "DX DY DZ");
    expect_error("seed = -1\n", ":1: seed", "whole number");
    expect_error("mag_noise_nT = nan\n", ":1: mag_noise_nT", "expected a number");
}

/*
 * What the parser cannot read exactly it refuses, with the line and the reason: words after a
 * complete event, numbers strtod would take but a scenario does not mean (hex, infinity), a
 * signed count (" -1" once wrapped to 2^64 - 1), a NUL byte (the rest of the line was dropped),
 * a directory (it read as an empty file: the defaults ran and the program exited 0).
 */
static void test_parser_refuses_what_it_cannot_read(void **state)
{
    static sim_scenario_t sc;
    static sim_scenario_t before;
    static const char nul_line[] = "duration_s = 10\0 event = 1 mode point\n";
    char err[256];
    char path[64];
    FILE *f;
    (void)state;
    expect_error("event = 1 mode point now\n", ":1: event", "mode needs one of");
    expect_error("event = 1 estimator mekf svd_ekf\n", ":1: event", "estimator needs one of");
    expect_error("event = 1 target 30 30 0 10\n", ":1: event", "target needs");
    expect_error("duration_s = 0x10\n", ":1: duration_s", "expected a number");
    expect_error("event = 1 target 0x1e 0 0\n", ":1: event", "target needs");
    expect_error("mag_noise_nT = inf\n", ":1: mag_noise_nT", "expected a number");
    expect_error("seed = +7\n", ":1: seed", "whole number");
    sim_scenario_default(&sc);
    before = sc;
    assert_int_equal(sim_scenario_set(&sc, "seed", " -1", err, sizeof(err)), -1);
    assert_non_null(strstr(err, "whole number"));
    assert_memory_equal(&sc, &before, sizeof(sc));
    /* a NUL byte */
    (void)strcpy(path, "/tmp/adcs_scn_XXXXXX");
    f = fdopen(mkstemp(path), "w");
    assert_non_null(f);
    assert_int_equal(fwrite(nul_line, 1U, sizeof(nul_line) - 1U, f), sizeof(nul_line) - 1U);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(sim_scenario_load(&sc, path, err, sizeof(err)), -1);
    (void)unlink(path);
    assert_non_null(strstr(err, ":1: a NUL byte in the line"));
    /* a directory */
    assert_int_equal(sim_scenario_load(&sc, "/tmp", err, sizeof(err)), -1);
    assert_non_null(strstr(err, "/tmp:1: Is a directory"));
    /* what it did read still reads */
    assert_int_equal(load_text("event = 1 mode point  \nseed = 42\nduration_s = 1.5e1\n", &sc, err, sizeof(err)), 0);
    assert_int_equal(sc.seed, 42U);
    assert_close(sc.duration_s, 15.0, 0.0);
}

static void test_missing_file(void **state)
{
    static sim_scenario_t sc;
    char err[256];
    (void)state;
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_load(&sc, "/nonexistent/x.scn", err, sizeof(err)), -1);
    assert_non_null(strstr(err, "/nonexistent/x.scn: cannot open"));
}

static void test_set_overrides_and_is_atomic(void **state)
{
    static sim_scenario_t sc;
    static sim_scenario_t before;
    char err[256];
    (void)state;
    sim_scenario_default(&sc);
    assert_int_equal(sim_scenario_set(&sc, "mag_bias_nT", "2000 3000 1000", err, sizeof(err)), 0);
    assert_vec3_close(sc.sensors.mag_bias_nT, adcs_vec3(2000.0, 3000.0, 1000.0), 0.0);
    before = sc;
    /* a rejected value changes nothing */
    assert_int_equal(sim_scenario_set(&sc, "mag_bias_nT", "1 2 1e9", err, sizeof(err)), -1);
    assert_int_equal(sim_scenario_set(&sc, "initial_attitude_deg", "1 2", err, sizeof(err)), -1);
    assert_memory_equal(&before, &sc, sizeof(sc));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_scenarios_load),
        cmocka_unit_test(test_units_converted),
        cmocka_unit_test(test_bad_input_rejected_with_line_and_reason),
        cmocka_unit_test(test_parser_refuses_what_it_cannot_read),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_set_overrides_and_is_atomic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
