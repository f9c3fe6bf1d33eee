/**
 * @file test_adcs.c
 * @brief Unit and closed-loop tests of the executive: configuration, time,
 *        input validation, the command gate, every mode transition, the
 *        paper's maneuver through adcs_step with each estimator, CoM
 *        estimation, bounded torques under garbage input, determinism.
 */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "adcs/adcs.h"
#include "sim_plant.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

/* 2024-06-20 09:00 UTC: the Sun high over the lab (seconds since J2000) */
static const double T0_S = (2460481.875 - 2451545.0) * 86400.0;

typedef struct {
    sim_plant_t plant;
    sim_rng_t rng;
    adcs_igrf_coeffs_t igrf;
    adcs_vec3_t mag_N_nT;
    adcs_vec3_t mag_bias_nT;
    adcs_vec3_t gyro_bias_radps;
    bool sun_hidden; /* the Sun sensor sees no Sun (night) */
    double t_s;
    adcs_geodetic_t site; /* the lab's (adcs_config_defaults'), or another's with world_move_to */
} world_t;

/** The world's field at its site and time. */
static void world_field(world_t *w)
{
    double year = 0.0;

    assert_status(adcs_time_decimal_year(ADCS_JD_J2000 + (w->t_s / 86400.0), &year), ADCS_OK);
    assert_status(adcs_igrf_set_time(&w->igrf, year), ADCS_OK);
    assert_status(adcs_igrf_geodetic(&w->igrf, w->site, &w->mag_N_nT), ADCS_OK);
}

static void world_init(world_t *w, adcs_vec3_t r_cm, unsigned int seed)
{
    sim_plant_params_t pp;

    sim_plant_params_ideal(&pp, r_cm);
    assert_int_equal(sim_plant_init(&w->plant, &pp, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), 500.0 * ADCS_RADPS_PER_RPM), 0);
    sim_rng_seed(&w->rng, seed);
    w->site = (adcs_geodetic_t){41.1055 * DEG, 29.0235 * DEG, 100.0};
    w->t_s = T0_S;
    world_field(w);
    w->mag_bias_nT = adcs_vec3(0.0, 0.0, 0.0);
    w->gyro_bias_radps = adcs_vec3(0.0, 0.0, 0.0);
    w->sun_hidden = false;
}

static adcs_vec3_t noise3(sim_rng_t *rng, double sigma)
{
    adcs_vec3_t v;
    size_t i;

    for (i = 0U; i < 3U; i++) {
        v.v[i] = sigma * sim_rng_normal(rng);
    }
    return v;
}

/** This step's samples from the world. */
static void sense(world_t *w, adcs_input_t *in)
{
    adcs_geodetic_t site = w->site;
    adcs_mat3_t a = adcs_quat_to_dcm(w->plant.q_BN);
    adcs_sun_site_t sun;
    size_t i;

    (void)memset(in, 0, sizeof(*in));
    in->t_s = w->t_s;
    /* the gyro senses the Earth's rotation too (the executive removes it by default) */
    adcs_vec3_t earth_B = adcs_mat3_mul_vec(a, adcs_vec3_scale(adcs_vec3(cos(site.lat_rad), 0.0, -sin(site.lat_rad)),
                                                               ADCS_EARTH_RATE_RADPS));
    in->gyro_B_radps = adcs_vec3_add(adcs_vec3_add(w->plant.omega_BN_B_radps, w->gyro_bias_radps), noise3(&w->rng, 1e-4));
    in->gyro_B_radps = adcs_vec3_add(in->gyro_B_radps, earth_B);
    in->accel_B_mps2 = adcs_vec3_add(adcs_vec3_scale(adcs_mat3_mul_vec(a, adcs_vec3(0.0, 0.0, 1.0)), -9.80665),
                                     noise3(&w->rng, 0.01));
    in->mag_B_nT = adcs_vec3_add(adcs_vec3_add(adcs_mat3_mul_vec(a, w->mag_N_nT), w->mag_bias_nT),
                                 noise3(&w->rng, 100.0));
    assert_status(adcs_sun_site(ADCS_JD_J2000 + (w->t_s / 86400.0), site, &sun), ADCS_OK);
    in->sun_B = adcs_mat3_mul_vec(a, sun.u_NED);
    in->sun_B = adcs_vec3_add(in->sun_B, noise3(&w->rng, 0.002));
    for (i = 0U; i < 3U; i++) {
        in->wheel_radps[i] = w->plant.wheel_radps[i];
    }
    in->gyro_t_s = w->t_s;
    in->accel_t_s = w->t_s;
    in->mag_t_s = w->t_s;
    in->sun_t_s = w->t_s;
    in->wheel_t_s = w->t_s;
    in->gyro_valid = true;
    in->accel_valid = true;
    in->mag_valid = true;
    in->sun_valid = !sun.below_horizon && !w->sun_hidden;
    in->wheel_valid = true;
}

/** One 0.1 s step of the closed loop on the input in (sensed, then changed by the caller). */
static adcs_output_t step_on(world_t *w, adcs_t *adcs, const adcs_input_t *in)
{
    adcs_output_t out;

    assert_status(adcs_step(adcs, in, &out), ADCS_OK);
    if (out.masses_drive) {
        sim_plant_drive_masses(&w->plant, out.masses_target_B_mm); /* the motorised masses */
    }
    sim_plant_advance(&w->plant, out.wheel_torque_Nm, 0.1);
    w->t_s += 0.1;
    return out;
}

/** One 0.1 s step of the closed loop; returns the output. */
static adcs_output_t loop_step(world_t *w, adcs_t *adcs, const adcs_command_t *cmd)
{
    adcs_input_t in;

    sense(w, &in);
    if (cmd != NULL) {
        in.has_command = true;
        in.command = *cmd;
    }
    return step_on(w, adcs, &in);
}

static adcs_command_t mode_cmd(adcs_mode_t m, uint32_t id)
{
    adcs_command_t c;

    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_SET_MODE;
    c.mode = m;
    c.id = id;
    return c;
}

static adcs_command_t target_cmd(double roll, double pitch, double yaw, uint32_t id)
{
    adcs_command_t c;

    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_TARGET_EULER;
    c.euler_target = (adcs_euler321_t){roll, pitch, yaw};
    c.id = id;
    return c;
}

/* ---- configuration and time ----------------------------------------------------- */

/* a bound of the executive's own configuration, and the field adcs_init names for it */
typedef struct {
    test_bound_t b;
    adcs_config_field_t field;
} exec_bound_t;

#define XD(f, v, st, fld) {{#f, offsetof(adcs_config_t, f), false, (v), (st)}, (fld)}
#define XU(f, v, fld) {{#f, offsetof(adcs_config_t, f), true, (v), ADCS_ERR_RANGE}, (fld)}
#define XR(f, v, fld) XD(f, v, ADCS_ERR_RANGE, fld)

/*
 * Every bound adcs_init checks of the executive's own fields, one case each (each term of each
 * check made true alone, from the defaults): refused with the status and the field named, the
 * state untouched. And the values just inside the bounds that are not the defaults' are accepted.
 */
static void test_every_bound_of_the_configuration_refused(void **state)
{
    static const exec_bound_t CASES[] = {
        XR(site.lat_rad, 2.0, ADCS_CFG_SITE),
        XR(site.lon_rad, 7.0, ADCS_CFG_SITE),
        XR(site.alt_m, ADCS_SITE_ALT_MIN_M - 0.5, ADCS_CFG_SITE),
        XR(site.alt_m, ADCS_SITE_ALT_MAX_M + 0.5, ADCS_CFG_SITE),
        XR(control_period_s, 0.0, ADCS_CFG_CONTROL_PERIOD),
        XR(control_period_s, INFINITY, ADCS_CFG_CONTROL_PERIOD),
        XR(estimator_period_s, 0.05, ADCS_CFG_ESTIMATOR_PERIOD),
        XR(estimator_period_s, INFINITY, ADCS_CFG_ESTIMATOR_PERIOD),
        XR(sigma_mag_dir_rad, 0.0, ADCS_CFG_SIGMA_DIRECTIONS),
        XR(sigma_sun_dir_rad, 0.0, ADCS_CFG_SIGMA_DIRECTIONS),
        XR(sigma_grav_dir_rad, 0.0, ADCS_CFG_SIGMA_DIRECTIONS),
        XR(sigma_mag_dir_rad, INFINITY, ADCS_CFG_SIGMA_DIRECTIONS),
        XR(sigma_sun_dir_rad, INFINITY, ADCS_CFG_SIGMA_DIRECTIONS),
        XR(sigma_grav_dir_rad, INFINITY, ADCS_CFG_SIGMA_DIRECTIONS),
        XR(limits.gyro_max_radps, INFINITY, ADCS_CFG_LIMITS), /* each real-valued limit infinite */
        XR(limits.accel_max_mps2, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.mag_max_nT, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.sun_norm_tol, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.max_time_jump_s, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.safe_wheel_fraction, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.max_slew_rate_radps, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.max_target_tilt_rad, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.max_sample_age_s, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.max_sample_lead_s, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.safe_recover_s, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.safe_after_no_tach_s, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.masses_travel_mm, INFINITY, ADCS_CFG_LIMITS),
        XR(limits.masses_travel_mm, 0.0, ADCS_CFG_LIMITS),
        XR(limits.masses_travel_mm, 1000.5, ADCS_CFG_LIMITS),
        XR(limits.gyro_max_radps, 0.0, ADCS_CFG_LIMITS),
        XR(limits.accel_max_mps2, 0.0, ADCS_CFG_LIMITS),
        XR(limits.mag_max_nT, 0.0, ADCS_CFG_LIMITS),
        XR(limits.sun_norm_tol, 0.0, ADCS_CFG_LIMITS),
        XR(limits.max_time_jump_s, 0.5, ADCS_CFG_LIMITS),
        XR(limits.safe_wheel_fraction, 0.0, ADCS_CFG_LIMITS),
        XR(limits.safe_wheel_fraction, 1.01, ADCS_CFG_LIMITS),
        XR(limits.max_slew_rate_radps, 0.0, ADCS_CFG_LIMITS),
        XR(limits.max_target_tilt_rad, 0.0, ADCS_CFG_LIMITS),
        XU(limits.safe_after_invalid_steps, 0.0, ADCS_CFG_LIMITS),
        XU(limits.safe_after_invalid_estimates, 0.0, ADCS_CFG_LIMITS),
        XR(limits.max_sample_age_s, 0.0, ADCS_CFG_LIMITS),
        XR(limits.max_sample_lead_s, -0.01, ADCS_CFG_LIMITS),
        XU(limits.stamp_resync_samples, 1.0, ADCS_CFG_LIMITS),
        XR(limits.safe_recover_s, -1.0, ADCS_CFG_LIMITS),
        XR(limits.safe_after_no_tach_s, 0.0, ADCS_CFG_LIMITS),
        XR(slew_rate_radps, 0.0, ADCS_CFG_SLEW_RATE),
        XR(slew_rate_radps, 0.1, ADCS_CFG_SLEW_RATE), /* beyond limits.max_slew_rate_radps */
        XR(gyro_cal.duration_s, -1.0, ADCS_CFG_GYRO_CAL),
        XR(gyro_cal.duration_s, 86401.0, ADCS_CFG_GYRO_CAL),
        XR(gyro_cal.rest_tol_rad, 3.2, ADCS_CFG_GYRO_CAL),
        XR(balance.tilt_rad, 0.0, ADCS_CFG_BALANCE),
        XR(balance.tilt_rad, 0.8, ADCS_CFG_BALANCE), /* beyond max_target_tilt_rad */
        XR(balance.hold_s, 0.0, ADCS_CFG_BALANCE),
        XR(balance.hold_s, 3601.0, ADCS_CFG_BALANCE),
        XR(balance.roll_hold_s, 0.0, ADCS_CFG_BALANCE),
        XR(balance.roll_hold_s, 3601.0, ADCS_CFG_BALANCE),
        XR(balance.tol_m, 0.0, ADCS_CFG_BALANCE),
        XR(balance.tol_m, 2e-3, ADCS_CFG_BALANCE),
        XR(balance.masses_speed_mmps, 0.0, ADCS_CFG_BALANCE),
        XR(balance.masses_speed_mmps, 1001.0, ADCS_CFG_BALANCE),
        XR(balance.settle_s, -1.0, ADCS_CFG_BALANCE),
        XR(balance.settle_s, 3601.0, ADCS_CFG_BALANCE),
        XR(balance.max_torque_fraction, 0.0, ADCS_CFG_BALANCE),
        XR(balance.max_torque_fraction, 1.01, ADCS_CFG_BALANCE),
        XR(balance.max_error_rad, 0.0, ADCS_CFG_BALANCE),
        XR(balance.max_error_rad, 3.2, ADCS_CFG_BALANCE),
        XU(balance.max_moves, 0.0, ADCS_CFG_BALANCE),
        XR(earth_rate_radps, -1e-6, ADCS_CFG_EARTH_RATE),
        XR(earth_rate_radps, 1e-3, ADCS_CFG_EARTH_RATE),
        XD(earth_rate_radps, NAN, ADCS_ERR_NANINF, ADCS_CFG_EARTH_RATE),
        /* a module's configuration refused by its initialisation, named by its field */
        XR(wahba.min_ratio, -1.0, ADCS_CFG_WAHBA),
        XD(biaskf.sigma_meas_nT, NAN, ADCS_ERR_NANINF, ADCS_CFG_BIASKF),
        XR(ekf_svd.core.mass_kg, -1.0, ADCS_CFG_EKF_SVD),
        XR(ekf_conv.sigma_gyro_radps, -1.0, ADCS_CFG_EKF_CONV),
        XR(com.mass_kg, -1.0, ADCS_CFG_COM),
        XR(dob.time_constant_s, -1.0, ADCS_CFG_DOB),
        XR(pd.kp_Nm_per_rad.v[1], -1.0, ADCS_CFG_PD),
        XR(pd.kd_Nms_per_rad.v[2], -1.0, ADCS_CFG_PD),
        XR(pd.kd_Nms_per_rad.v[0], INFINITY, ADCS_CFG_PD),
        XR(J_B_kgm2.m[0][2], 0.05, ADCS_CFG_INERTIA), /* each pair of the triangles unequal alone */
        XR(J_B_kgm2.m[2][1], 0.05, ADCS_CFG_INERTIA),
        XD(J_B_kgm2.m[1][1], NAN, ADCS_ERR_NANINF, ADCS_CFG_INERTIA),
    };
    static const test_bound_t INSIDE[] = {
        {"estimator", offsetof(adcs_config_t, estimator), true, (double)ADCS_EST_CONV_EKF, ADCS_OK},
        {"estimator", offsetof(adcs_config_t, estimator), true, (double)ADCS_EST_MEKF, ADCS_OK},
        {"limits.masses_travel_mm", offsetof(adcs_config_t, limits.masses_travel_mm), false, 1000.0, ADCS_OK},
        {"limits.safe_wheel_fraction", offsetof(adcs_config_t, limits.safe_wheel_fraction), false, 1.0, ADCS_OK},
        {"earth_rate_radps", offsetof(adcs_config_t, earth_rate_radps), false, 0.0, ADCS_OK},
        {"gyro_cal.duration_s", offsetof(adcs_config_t, gyro_cal.duration_s), false, 0.0, ADCS_OK},
        {"balance.max_error_rad", offsetof(adcs_config_t, balance.max_error_rad), false, ADCS_PI, ADCS_OK},
    };
    static adcs_t a;
    static adcs_t before;
    adcs_config_t c;
    adcs_config_field_t bad = ADCS_CFG_OK;
    size_t i;
    (void)state;

    assert_status(adcs_init(&a, NULL, &bad), ADCS_OK);
    before = a;
    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        adcs_config_defaults(&c);
        test_bound_apply(&c, &CASES[i].b);
        bad = ADCS_CFG_OK;
        if ((adcs_init(&a, &c, &bad) != CASES[i].b.want) || (bad != CASES[i].field)) {
            fail_msg("%s = %g: not refused as %s", CASES[i].b.name, CASES[i].b.value,
                     adcs_config_field_name(CASES[i].field));
        }
        assert_memory_equal(&a, &before, sizeof(a));
    }
    for (i = 0U; i < (sizeof(INSIDE) / sizeof(INSIDE[0])); i++) {
        adcs_config_defaults(&c);
        test_bound_apply(&c, &INSIDE[i]);
        if (adcs_init(&a, &c, &bad) != ADCS_OK) {
            fail_msg("%s = %g: refused at %s", INSIDE[i].name, INSIDE[i].value, adcs_config_field_name(bad));
        }
    }
    adcs_config_defaults(NULL); /* nothing to fill, and no crash */
}

/*
 * The executive's inertia is the one its EKFs use, whatever their own configurations hold (a zero and
 * a NaN one here, which the EKFs alone refuse); the caller's configuration is not written; and a state
 * initialised again from its own configuration is byte for byte a fresh one (or, refused, untouched).
 */
static void test_init_inertia_and_its_own_configuration(void **state)
{
    static adcs_t a;
    static adcs_t fresh;
    static adcs_t before;
    adcs_config_t c;
    adcs_config_t c_copy;
    adcs_config_field_t bad = ADCS_CFG_LIMITS;
    (void)state;

    adcs_config_defaults(&c);
    c.J_B_kgm2 = adcs_mat3_scale(c.J_B_kgm2, 1.3);
    c.estimator = ADCS_EST_CONV_EKF;
    (void)memset(&c.ekf_svd.core.J_B_kgm2, 0, sizeof(c.ekf_svd.core.J_B_kgm2));
    c.ekf_conv.core.J_B_kgm2.m[1][2] = NAN;
    c_copy = c;
    assert_status(adcs_init(&fresh, &c, &bad), ADCS_OK);
    assert_int_equal(bad, ADCS_CFG_OK);
    assert_memory_equal(&c, &c_copy, sizeof(c));
    assert_memory_equal(&fresh.config.ekf_svd.core.J_B_kgm2, &c.J_B_kgm2, sizeof(c.J_B_kgm2));
    assert_memory_equal(&fresh.config.ekf_conv.core.J_B_kgm2, &c.J_B_kgm2, sizeof(c.J_B_kgm2));
    assert_memory_equal(&fresh.ekf.conv.core.config.J_B_kgm2, &c.J_B_kgm2, sizeof(c.J_B_kgm2));

    a = fresh;
    a.mode = ADCS_MODE_SAFE; /* a state that has run: the re-initialisation must clear it */
    a.t_last_s = 12.5;
    a.ekf.conv.core.x[0] = 0.3;
    a.counters.gyro = 40U;
    assert_status(adcs_init(&a, &a.config, &bad), ADCS_OK);
    assert_memory_equal(&a, &fresh, sizeof(a));

    a.t_last_s = 3.0;
    a.config.control_period_s = 0.0; /* its own configuration, now bad: refused, nothing changed */
    before = a;
    assert_status(adcs_init(&a, &a.config, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_CONTROL_PERIOD);
    assert_memory_equal(&a, &before, sizeof(a));
}

/* every field has a name of its own, and a value that is none has "unknown" */
static void test_config_field_names(void **state)
{
    const char *names[ADCS_CFG_BALANCE + 1];
    int i;
    int j;
    (void)state;

    for (i = 0; i <= (int)ADCS_CFG_BALANCE; i++) {
        names[i] = adcs_config_field_name((adcs_config_field_t)i);
        assert_true(strlen(names[i]) > 1U);
        assert_string_not_equal(names[i], "unknown");
        for (j = 0; j < i; j++) {
            assert_string_not_equal(names[i], names[j]);
        }
    }
    assert_string_equal(adcs_config_field_name(ADCS_CFG_ESTIMATOR), "estimator");
    assert_string_equal(adcs_config_field_name((adcs_config_field_t)99), "unknown");
}

static void test_config_validation(void **state)
{
    static adcs_t a;
    static adcs_t before;
    adcs_config_t c;
    adcs_config_field_t bad = ADCS_CFG_LIMITS;
    (void)state;
    assert_status(adcs_init(&a, NULL, &bad), ADCS_OK);
    assert_int_equal(bad, ADCS_CFG_OK);
    before = a;
    adcs_config_defaults(&c);
    c.control_period_s = 0.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_CONTROL_PERIOD);
    assert_string_equal(adcs_config_field_name(bad), "control_period_s");
    adcs_config_defaults(&c);
    c.site.lat_rad = 2.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_SITE);
    adcs_config_defaults(&c);
    c.site.alt_m = 1e300; /* finite, but no lab's */
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_SITE);
    adcs_config_defaults(&c);
    c.site.alt_m = ADCS_SITE_ALT_MIN_M - 1.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    adcs_config_defaults(&c);
    c.site.lon_rad = 100.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_SITE);
    adcs_config_defaults(&c);
    c.site.alt_m = ADCS_SITE_ALT_MAX_M;
    c.site.lon_rad = -2.0 * ADCS_PI;
    assert_status(adcs_init(&a, &c, &bad), ADCS_OK); /* the bounds themselves are accepted */
    assert_status(adcs_init(&a, NULL, &bad), ADCS_OK);
    before = a;
    adcs_config_defaults(&c);
    c.J_B_kgm2.m[1][1] = -1.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_SINGULAR);
    assert_int_equal(bad, ADCS_CFG_INERTIA);
    adcs_config_defaults(&c);
    c.J_B_kgm2.m[0][1] = 0.05; /* the upper triangle differs from the lower: one would be ignored */
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_INERTIA);
    adcs_config_defaults(&c);
    c.wheels.n = 7U;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_WHEELS);
    adcs_config_defaults(&c);
    c.mekf.sigma_sun_rad = -1.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_MEKF);
    adcs_config_defaults(&c);
    c.pd.kp_Nm_per_rad.v[2] = NAN;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_PD);
    adcs_config_defaults(&c);
    c.limits.max_time_jump_s = 0.5; /* shorter than the estimator period */
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_LIMITS);
    adcs_config_defaults(&c);
    c.estimator = (adcs_estimator_t)9;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_ESTIMATOR);
    adcs_config_defaults(&c);
    c.slew_accel_radps2 = -1e-3;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_SLEW_RATE);
    c.slew_accel_radps2 = INFINITY;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_SLEW_RATE);
    adcs_config_defaults(&c);
    c.gyro_cal.rest_tol_rad = 0.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_GYRO_CAL);
    assert_string_equal(adcs_config_field_name(bad), "gyro_cal");
    c.gyro_cal.rest_tol_rad = 0.03;
    c.gyro_cal.duration_s = NAN;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_GYRO_CAL);
    adcs_config_defaults(&c);
    c.balance.tilt_rad = 50.0 * DEG; /* beyond max_target_tilt_rad */
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_BALANCE);
    assert_string_equal(adcs_config_field_name(bad), "balance");
    adcs_config_defaults(&c);
    c.balance.max_moves = 0U;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_BALANCE);
    adcs_config_defaults(&c);
    c.balance.masses_speed_mmps = NAN;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_BALANCE);
    adcs_config_defaults(&c);
    c.limits.masses_travel_mm = 2000.0;
    assert_status(adcs_init(&a, &c, &bad), ADCS_ERR_RANGE);
    assert_int_equal(bad, ADCS_CFG_LIMITS);
    /* a failed init leaves the state it had */
    assert_memory_equal(&a, &before, sizeof(a));
    assert_status(adcs_init(NULL, NULL, &bad), ADCS_ERR_NULL);
}

static void test_time_rules(void **state)
{
    static adcs_t a;
    static adcs_t before;
    world_t w;
    adcs_input_t in;
    adcs_output_t out;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 1U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    /* the configuration check initialised both Euler-angle EKFs in their shared storage, the
     * conventional one last: init leaves the SVD-aided one there, the default estimator's */
    assert_true(a.ekf.svd.core.ready);
    assert_close(a.ekf.svd.sigma_gyro_radps, a.config.ekf_svd.sigma_gyro_radps, 0.0);
    assert_int_equal(a.ekf.svd.r_att_is_p_svd, a.config.ekf_svd.r_att_is_p_svd);
    assert_close(a.ekf.svd.core.config.max_dt_s, a.config.ekf_svd.core.max_dt_s, 0.0);
    (void)loop_step(&w, &a, NULL);
    before = a;
    sense(&w, &in);
    in.t_s = w.t_s - 0.5; /* backwards */
    assert_status(adcs_step(&a, &in, &out), ADCS_ERR_RANGE);
    in.t_s = a.t_last_s; /* standing still */
    assert_status(adcs_step(&a, &in, &out), ADCS_ERR_RANGE);
    in.t_s = w.t_s + 60.0; /* a jump beyond 10 s */
    assert_status(adcs_step(&a, &in, &out), ADCS_ERR_RANGE);
    in.t_s = NAN;
    assert_status(adcs_step(&a, &in, &out), ADCS_ERR_NANINF);
    assert_memory_equal(&a, &before, sizeof(a));
    /* the clock was set: a new time base, the attitude filters restarted, the rest kept */
    assert_status(adcs_resync_time(NULL), ADCS_ERR_NULL);
    {
        static adcs_t fresh;
        (void)memset(&fresh, 0, sizeof(fresh));
        assert_status(adcs_resync_time(&fresh), ADCS_ERR_NOT_INIT);
    }
    assert_true(before.gyro_prev_ok);
    assert_status(adcs_resync_time(&a), ADCS_OK);
    assert_false(a.estimate_ok);
    assert_false(a.have_time);
    assert_false(a.gyro_prev_ok); /* nothing of the old time base in the next step's gyro integration */
    assert_int_equal(a.counters.estimator_resets, before.counters.estimator_resets + 1U);
    assert_memory_equal(&a.biaskf, &before.biaskf, sizeof(a.biaskf));
    assert_memory_equal(&a.com, &before.com, sizeof(a.com));
    sense(&w, &in);
    in.t_s = w.t_s + 60.0; /* the jump that was refused is now the new base */
    in.gyro_t_s = in.accel_t_s = in.mag_t_s = in.sun_t_s = in.wheel_t_s = in.t_s;
    assert_status(adcs_step(&a, &in, &out), ADCS_OK);
    assert_int_equal(a.mode, before.mode);
    a = before;
    assert_status(adcs_step(NULL, &in, &out), ADCS_ERR_NULL);
    {
        static adcs_t fresh;
        (void)memset(&fresh, 0, sizeof(fresh));
        in.t_s = w.t_s;
        assert_status(adcs_step(&fresh, &in, &out), ADCS_ERR_NOT_INIT);
    }
}

/* ---- input validation and the gate ---------------------------------------------- */

/* the names of modes, estimators, health bits and statuses: each value its own, "?" for the rest */
static void test_names(void **state)
{
    const char *modes[5] = {"standby", "rate_damp", "point", "safe", "balance"};
    const char *estimators[3] = {"svd_ekf", "conv_ekf", "mekf"};
    const char *bits[13] = {"gyro_ok",         "accel_ok",     "mag_ok",   "sun_ok",         "wheels_ok",
                            "estimate_ok",     "svd_degenerate", "torque_limited", "gyro_calibrated",
                            "wheel_failed",    "balanced",     "balance_failed", "stamp_refused"};
    const char *statuses[7] = {"ok", "null", "naninf", "range", "singular", "degenerate", "not_init"};
    int i;
    (void)state;
    for (i = 0; i < 5; i++) {
        assert_string_equal(adcs_mode_name((adcs_mode_t)i), modes[i]);
    }
    assert_string_equal(adcs_mode_name((adcs_mode_t)5), "?");
    assert_string_equal(adcs_mode_name((adcs_mode_t)-1), "?");
    for (i = 0; i < 3; i++) {
        assert_string_equal(adcs_estimator_name((adcs_estimator_t)i), estimators[i]);
    }
    assert_string_equal(adcs_estimator_name((adcs_estimator_t)3), "?");
    for (i = 0; i < 13; i++) {
        assert_string_equal(adcs_health_bit_name(1U << (unsigned int)i), bits[i]);
    }
    assert_string_equal(adcs_health_bit_name(0U), "?");
    assert_string_equal(adcs_health_bit_name(ADCS_HEALTH_GYRO_OK | ADCS_HEALTH_MAG_OK), "?"); /* two bits */
    assert_string_equal(adcs_health_bit_name(1U << 13), "?");
    for (i = 0; i < 7; i++) {
        assert_string_equal(adcs_status_name((adcs_status_t)i), statuses[i]);
    }
    assert_string_equal(adcs_status_name((adcs_status_t)7), "?");
    assert_string_equal(adcs_version(), ADCS_VERSION);
    {
        /* MAJOR.MINOR.PATCH, nothing else (the Makefile's VERSION and pkg-config read it) */
        unsigned int v[3];
        char tail = '\0';
        assert_int_equal(sscanf(adcs_version(), "%u.%u.%u%c", &v[0], &v[1], &v[2], &tail), 3);
    }
}

/* a tachometer sample no wheel can have made (one wheel 9,000 RPM from 500 in a step, twice the motors'
 * torque limit allows 13 rad/s) is refused and counted, the speeds carried instead; a change the motors can
 * make is taken; ADCS_TACH_JUMP_SAMPLES such samples in a row are believed */
static void test_tachometer_glitch_refused(void **state)
{
    static adcs_t a;
    world_t w;
    adcs_input_t in;
    adcs_output_t out;
    uint32_t refused;
    int k;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 3U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 10; k++) {
        out = loop_step(&w, &a, NULL);
    }
    refused = out.counters.wheel;
    sense(&w, &in);
    in.wheel_radps[1] = 9000.0 * ADCS_RADPS_PER_RPM;
    out = step_on(&w, &a, &in);
    assert_true((out.health & ADCS_HEALTH_WHEELS_OK) == 0U);
    assert_int_equal(out.counters.wheel, refused + 1U);
    assert_close(out.wheel_radps[1], w.plant.wheel_radps[1], 1.0); /* carried, not the glitch */
    out = loop_step(&w, &a, NULL);
    assert_true((out.health & ADCS_HEALTH_WHEELS_OK) != 0U);
    /* 10 rad/s in a step: within 2 tau_max dt / I_w = 13.3 rad/s, taken */
    sense(&w, &in);
    in.wheel_radps[0] += 10.0;
    out = step_on(&w, &a, &in);
    assert_true((out.health & ADCS_HEALTH_WHEELS_OK) != 0U);
    /* a jump that persists is believed at the third sample */
    w.plant.wheel_radps[2] += 300.0;
    for (k = 1; k <= (int)ADCS_TACH_JUMP_SAMPLES; k++) {
        out = loop_step(&w, &a, NULL);
        assert_int_equal((out.health & ADCS_HEALTH_WHEELS_OK) != 0U, k == (int)ADCS_TACH_JUMP_SAMPLES);
    }
    assert_close(out.wheel_radps[2], w.plant.wheel_radps[2], 15.0);
}

/* an input whose per-sensor stamps are left at 0 (a common first mistake): every sample refused and
 * counted, and health says why (STAMP_REFUSED); stamps filled in, it clears */
static void test_stamps_left_at_zero_say_so(void **state)
{
    static adcs_t a;
    world_t w;
    adcs_input_t in;
    adcs_output_t out;
    int k;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 2U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 3; k++) {
        sense(&w, &in);
        in.gyro_t_s = 0.0;
        in.accel_t_s = 0.0;
        in.mag_t_s = 0.0;
        in.sun_t_s = 0.0;
        in.wheel_t_s = 0.0;
        out = step_on(&w, &a, &in);
        assert_true((out.health & ADCS_HEALTH_STAMP_REFUSED) != 0U);
        assert_true((out.health & (ADCS_HEALTH_GYRO_OK | ADCS_HEALTH_MAG_OK | ADCS_HEALTH_WHEELS_OK)) == 0U);
    }
    assert_int_equal(out.counters.gyro, 3U);
    out = loop_step(&w, &a, NULL);
    assert_true((out.health & ADCS_HEALTH_STAMP_REFUSED) == 0U);
    assert_true((out.health & ADCS_HEALTH_GYRO_OK) != 0U);
    /* a sample said invalid is not looked at: its stamp refuses nothing */
    sense(&w, &in);
    in.sun_valid = false;
    in.sun_t_s = 0.0;
    out = step_on(&w, &a, &in);
    assert_true((out.health & ADCS_HEALTH_STAMP_REFUSED) == 0U);
}

static void test_input_validation(void **state)
{
    static adcs_t a;
    world_t w;
    adcs_input_t in;
    adcs_output_t out;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 2U);
    assert_status(adcs_init(NULL, NULL, NULL), ADCS_ERR_NULL);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    (void)loop_step(&w, &a, NULL);
    /* a NULL for each pointer */
    sense(&w, &in);
    assert_status(adcs_step(NULL, &in, &out), ADCS_ERR_NULL);
    assert_status(adcs_step(&a, NULL, &out), ADCS_ERR_NULL);
    assert_status(adcs_step(&a, &in, NULL), ADCS_ERR_NULL);
    /* NaN gyro, a magnetometer beyond its range, a stale Sun sample, an unnormalised Sun vector */
    sense(&w, &in);
    in.gyro_B_radps.v[1] = NAN;
    in.mag_B_nT.v[0] = 3e5;
    in.sun_t_s = a.t_sensor_s[3];
    assert_status(adcs_step(&a, &in, &out), ADCS_OK);
    assert_int_equal(out.counters.gyro, 1U);
    assert_int_equal(out.counters.mag, 1U);
    assert_int_equal(out.counters.sun, 1U);
    assert_int_equal(out.health & ADCS_HEALTH_GYRO_OK, 0U);
    assert_int_equal(out.health & ADCS_HEALTH_MAG_OK, 0U);
    assert_int_equal(out.health & ADCS_HEALTH_SUN_OK, 0U);
    assert_true((out.health & ADCS_HEALTH_ACCEL_OK) != 0U);
    w.t_s += 0.1;
    sense(&w, &in);
    in.sun_B = adcs_vec3_scale(in.sun_B, 2.0);
    in.wheel_radps[2] = INFINITY;
    assert_status(adcs_step(&a, &in, &out), ADCS_OK);
    assert_int_equal(out.counters.sun, 2U);
    assert_int_equal(out.counters.wheel, 1U);
    /* a sensor that says it is invalid is not counted as rejected */
    w.t_s += 0.1;
    sense(&w, &in);
    in.accel_valid = false;
    assert_status(adcs_step(&a, &in, &out), ADCS_OK);
    assert_int_equal(out.counters.accel, 0U);
    assert_int_equal(out.health & ADCS_HEALTH_ACCEL_OK, 0U);
}

static void test_command_gate(void **state)
{
    static adcs_t a;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    adcs_quat_t target_before;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 3U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    (void)loop_step(&w, &a, NULL);
    target_before = a.q_target_RN;
    /* each rejection: its reason, counted, nothing changed */
    c = mode_cmd(ADCS_MODE_SAFE, 1U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_MODE);
    assert_int_equal(out.mode, ADCS_MODE_STANDBY);
    c = mode_cmd((adcs_mode_t)7, 2U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_MODE);
    c = target_cmd(NAN, 0.0, 0.0, 3U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_NANINF);
    c = target_cmd(0.0, 2.0, 0.0, 4U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_EULER_RANGE);
    c = target_cmd(40.0 * DEG, 40.0 * DEG, 0.0, 5U); /* 55 deg of tilt */
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_TILT);
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_TARGET_QUAT;
    c.q_target_RN = adcs_quat(0.0, 0.0, 0.0, 1.1);
    c.id = 6U;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_QUAT_NORM);
    c.kind = ADCS_CMD_SLEW_RATE;
    c.slew_rate_radps = 10.0 * DEG;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_SLEW_RANGE);
    c.kind = ADCS_CMD_ESTIMATOR;
    c.estimator = (adcs_estimator_t)5;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_ESTIMATOR);
    c.kind = ADCS_CMD_MASSES_MOVED;
    c.masses_moved_mm = adcs_vec3(0.0, 1500.0, 0.0);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_MASSES_RANGE);
    c.masses_moved_mm = adcs_vec3(NAN, 0.0, 0.0);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_NANINF);
    c.kind = (adcs_cmd_kind_t)42;
    c.id = 77U;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_KIND);
    assert_int_equal(out.last_cmd_id, 77U);
    assert_int_equal(out.counters.commands, 11U);
    assert_int_equal(out.counters.accepted, 0U);
    assert_quat_close(a.q_target_RN, target_before, 0.0);
    assert_close(a.slew_rate_radps, 1.0 * DEG, 0.0);
    /* accepted ones */
    c = target_cmd(30.0 * DEG, 30.0 * DEG, 0.0, 10U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_quat_close(out.q_target_RN, adcs_euler321_to_quat((adcs_euler321_t){30.0 * DEG, 30.0 * DEG, 0.0}), 1e-15);
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_SLEW_RATE;
    c.slew_rate_radps = 2.0 * DEG;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_close(a.slew_rate_radps, 2.0 * DEG, 0.0);
    assert_int_equal(out.counters.accepted, 2U);
    /* the masses' moves are bounded in total by their travel (1000 mm): 600 + 600 along y is refused
     * and changes nothing, 600 - 900 is within it */
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_MASSES_MOVED;
    c.masses_moved_mm = adcs_vec3(0.0, 600.0, 0.0);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    {
        adcs_vec3_t com_before = a.com.r_cm_B_m;
        out = loop_step(&w, &a, &c);
        assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_MASSES_RANGE);
        assert_close(a.masses_B_mm.v[1], 600.0, 0.0);
        assert_close(a.com.r_cm_B_m.v[1], com_before.v[1], 1e-9); /* only the estimator's own step moved it */
    }
    c.masses_moved_mm = adcs_vec3(0.0, -900.0, 0.0);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_close(a.masses_B_mm.v[1], -300.0, 0.0);
    /* and on each axis alone, just outside the travel in total and just inside: +600 then +400.5 refused,
     * +400 accepted (x and z; y above) */
    for (int axis = 0; axis < 3; axis += 2) {
        double d[3] = {0.0, 0.0, 0.0};
        d[axis] = 600.0;
        c.masses_moved_mm = adcs_vec3(d[0], d[1], d[2]);
        out = loop_step(&w, &a, &c);
        assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
        d[axis] = 400.5;
        c.masses_moved_mm = adcs_vec3(d[0], d[1], d[2]);
        out = loop_step(&w, &a, &c);
        assert_int_equal(out.last_cmd_result, ADCS_CMD_REJ_MASSES_RANGE);
        d[axis] = 400.0;
        c.masses_moved_mm = adcs_vec3(d[0], d[1], d[2]);
        out = loop_step(&w, &a, &c);
        assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
        assert_close(a.masses_B_mm.v[axis], 1000.0, 0.0);
    }
}

/* a command for the table of gate cases */
static adcs_command_t gate_case(adcs_cmd_kind_t kind, double x, double y, double z, double w)
{
    adcs_command_t c;

    (void)memset(&c, 0, sizeof(c));
    c.kind = kind;
    c.euler_target = (adcs_euler321_t){x, y, z};
    c.q_target_RN = adcs_quat(x, y, z, w);
    c.slew_rate_radps = x;
    c.masses_moved_mm = adcs_vec3(x, y, z);
    return c;
}

/*
 * Each term of each check of the command gate made true alone, and the bounds themselves: a NaN
 * or an infinity in each component, each angle just beyond its range, a target quaternion just off
 * unit (and just within 1e-6), a slew rate of zero, negative, or just beyond the limit (and the
 * limit itself), an unknown estimator and each known one, a mass move beyond the travel on each
 * axis alone. Each answered with its reason; a refused one changes nothing.
 */
static void test_command_gate_each_term(void **state)
{
    static adcs_t a;
    static adcs_t before;
    const double max_rate = 5.0 * DEG;
    const struct {
        adcs_command_t c;
        adcs_cmd_result_t want;
    } CASES[] = {
        {gate_case(ADCS_CMD_TARGET_EULER, INFINITY, 0.0, 0.0, 0.0), ADCS_CMD_REJ_NANINF},
        {gate_case(ADCS_CMD_TARGET_EULER, 0.0, NAN, 0.0, 0.0), ADCS_CMD_REJ_NANINF},
        {gate_case(ADCS_CMD_TARGET_EULER, 0.0, 0.0, -INFINITY, 0.0), ADCS_CMD_REJ_NANINF},
        {gate_case(ADCS_CMD_TARGET_EULER, ADCS_PI + 1e-9, 0.0, 0.0, 0.0), ADCS_CMD_REJ_EULER_RANGE},
        {gate_case(ADCS_CMD_TARGET_EULER, 0.0, (0.5 * ADCS_PI) + 1e-9, 0.0, 0.0), ADCS_CMD_REJ_EULER_RANGE},
        {gate_case(ADCS_CMD_TARGET_EULER, 0.0, 0.0, -ADCS_PI - 1e-9, 0.0), ADCS_CMD_REJ_EULER_RANGE},
        {gate_case(ADCS_CMD_TARGET_EULER, 0.0, 0.0, ADCS_PI, 0.0), ADCS_CMD_ACCEPTED}, /* yaw at its bound */
        {gate_case(ADCS_CMD_TARGET_EULER, 0.0, 42.1 * DEG, 0.0, 0.0), ADCS_CMD_REJ_TILT},
        {gate_case(ADCS_CMD_TARGET_EULER, 0.0, 41.9 * DEG, 0.0, 0.0), ADCS_CMD_ACCEPTED},
        {gate_case(ADCS_CMD_TARGET_EULER, 42.1 * DEG, 0.0, 0.0, 0.0), ADCS_CMD_REJ_TILT},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, NAN, 1.0), ADCS_CMD_REJ_NANINF},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 0.0, 1.0 + 2e-6), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 0.0, 1.0 - 2e-6), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 0.0, 1.0 + 5e-7), ADCS_CMD_ACCEPTED},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 0.0, 1.0 - 5e-7), ADCS_CMD_ACCEPTED},
        /* a component beyond +-2 alone (its norm beyond 2), and one whose square overflows */
        {gate_case(ADCS_CMD_TARGET_QUAT, 2.5, 0.0, 0.0, 0.0), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, -2.5, 0.0, 0.0, 0.0), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 2.5, 0.0, 0.0), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, -2.5, 0.0, 0.0), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 2.5, 0.0), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, -2.5, 0.0), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 0.0, 2.5), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 0.0, -2.5), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 1e200, 0.0, 1.0), ADCS_CMD_REJ_QUAT_NORM},
        {gate_case(ADCS_CMD_TARGET_QUAT, 0.0, 0.0, 2.0, 0.0), ADCS_CMD_REJ_QUAT_NORM}, /* within 2, norm 2 */
        {gate_case(ADCS_CMD_SLEW_RATE, NAN, 0.0, 0.0, 0.0), ADCS_CMD_REJ_NANINF},
        {gate_case(ADCS_CMD_SLEW_RATE, 0.0, 0.0, 0.0, 0.0), ADCS_CMD_REJ_SLEW_RANGE},
        {gate_case(ADCS_CMD_SLEW_RATE, -1e-3, 0.0, 0.0, 0.0), ADCS_CMD_REJ_SLEW_RANGE},
        {gate_case(ADCS_CMD_SLEW_RATE, max_rate * (1.0 + 1e-12), 0.0, 0.0, 0.0), ADCS_CMD_REJ_SLEW_RANGE},
        {gate_case(ADCS_CMD_SLEW_RATE, max_rate, 0.0, 0.0, 0.0), ADCS_CMD_ACCEPTED},
        {gate_case(ADCS_CMD_MASSES_MOVED, 1000.5, 0.0, 0.0, 0.0), ADCS_CMD_REJ_MASSES_RANGE},
        {gate_case(ADCS_CMD_MASSES_MOVED, 0.0, -1000.5, 0.0, 0.0), ADCS_CMD_REJ_MASSES_RANGE},
        {gate_case(ADCS_CMD_MASSES_MOVED, 0.0, 0.0, 1000.5, 0.0), ADCS_CMD_REJ_MASSES_RANGE},
        {gate_case(ADCS_CMD_MASSES_MOVED, -1000.5, 0.0, 0.0, 0.0), ADCS_CMD_REJ_MASSES_RANGE},
        {gate_case(ADCS_CMD_MASSES_MOVED, 0.0, 1000.5, 0.0, 0.0), ADCS_CMD_REJ_MASSES_RANGE},
        {gate_case(ADCS_CMD_MASSES_MOVED, 0.0, 0.0, -1000.5, 0.0), ADCS_CMD_REJ_MASSES_RANGE},
        {gate_case(ADCS_CMD_MASSES_MOVED, 0.0, 0.0, -1e300, 0.0), ADCS_CMD_REJ_MASSES_RANGE},
        {gate_case(ADCS_CMD_MASSES_MOVED, 0.0, 0.0, INFINITY, 0.0), ADCS_CMD_REJ_NANINF},
    };
    world_t w;
    adcs_output_t out;
    size_t i;
    (void)state;

    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 5U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    (void)loop_step(&w, &a, NULL);
    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        adcs_command_t c = CASES[i].c;
        c.id = (uint32_t)(100U + i);
        before = a;
        out = loop_step(&w, &a, &c);
        if (out.last_cmd_result != CASES[i].want) {
            fail_msg("gate case %zu: result %d, not %d", i, (int)out.last_cmd_result, (int)CASES[i].want);
        }
        if (CASES[i].want != ADCS_CMD_ACCEPTED) {
            assert_memory_equal(&a.q_target_RN, &before.q_target_RN, sizeof(a.q_target_RN));
            assert_memory_equal(&a.masses_B_mm, &before.masses_B_mm, sizeof(a.masses_B_mm));
            assert_true(a.slew_rate_radps == before.slew_rate_radps);
        }
    }
    /* each estimator is accepted (and an unknown one is not: test_command_gate) */
    for (i = 0U; i < 3U; i++) {
        adcs_command_t c = gate_case(ADCS_CMD_ESTIMATOR, 0.0, 0.0, 0.0, 0.0);
        c.estimator = (adcs_estimator_t)i;
        out = loop_step(&w, &a, &c);
        assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
        assert_int_equal(out.estimator, (int)i);
    }
}

/* ---- modes ------------------------------------------------------------------------------ */

static void test_modes_and_transitions(void **state)
{
    static adcs_t a;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    int k;
    size_t i;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 4U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    /* STANDBY: no torque, whatever the rates */
    w.plant.omega_BN_B_radps = adcs_vec3(0.02, -0.01, 0.03);
    for (k = 0; k < 20; k++) {
        out = loop_step(&w, &a, NULL);
        assert_int_equal(out.mode, ADCS_MODE_STANDBY);
        for (i = 0U; i < 3U; i++) {
            assert_close(out.wheel_torque_Nm[i], 0.0, 0.0);
        }
    }
    /* STANDBY -> RATE_DAMP: the rates are nulled */
    c = mode_cmd(ADCS_MODE_RATE_DAMP, 1U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.mode, ADCS_MODE_RATE_DAMP);
    for (k = 0; k < 600; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true(adcs_vec3_norm(w.plant.omega_BN_B_radps) < 1e-3);
    /* RATE_DAMP -> POINT: to 20 deg of roll through the slew */
    c = target_cmd(20.0 * DEG, 0.0, 0.0, 2U);
    (void)loop_step(&w, &a, &c);
    c = mode_cmd(ADCS_MODE_POINT, 3U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.mode, ADCS_MODE_POINT);
    for (k = 0; k < 900; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) < 0.5 * DEG);
    /* POINT -> SAFE: the gyro lost for safe_after_invalid_steps (20) steps, at the 20th and not before */
    for (k = 0; k < (int)a.config.limits.safe_after_invalid_steps; k++) {
        adcs_input_t in;
        sense(&w, &in);
        in.gyro_valid = false;
        assert_status(adcs_step(&a, &in, &out), ADCS_OK);
        sim_plant_advance(&w.plant, out.wheel_torque_Nm, 0.1);
        w.t_s += 0.1;
        if ((k + 1) < (int)a.config.limits.safe_after_invalid_steps) {
            assert_int_equal(out.mode, ADCS_MODE_POINT);
        }
    }
    assert_int_equal(a.config.limits.safe_after_invalid_steps, 20U);
    assert_int_equal(out.mode, ADCS_MODE_SAFE);
    {
        /* SAFE ends by itself safe_recover_s (10 s) after its causes have cleared: the gyro back, the
         * estimate restarted at the next estimator step (within 1 s, 2 with the interval's start) */
        static adcs_t copy;
        world_t w2 = w;
        adcs_output_t o2 = out;
        int steps = 0;
        copy = a;
        while ((o2.mode == ADCS_MODE_SAFE) && (steps < 400)) {
            o2 = loop_step(&w2, &copy, NULL);
            steps++;
        }
        print_message("SAFE ended by itself %d steps after the gyro came back (safe_recover_s %.0f s)\n", steps,
                      copy.config.limits.safe_recover_s);
        assert_int_equal(o2.mode, ADCS_MODE_RATE_DAMP);
        assert_int_equal(o2.counters.safe_recoveries, 1U);
        assert_true((steps >= 100) && (steps <= 120));
    }
    assert_int_equal(out.counters.safe_entries, 1U);
    assert_true(out.counters.estimator_resets >= 1U);
    /* SAFE -> STANDBY by command */
    c = mode_cmd(ADCS_MODE_STANDBY, 4U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.mode, ADCS_MODE_STANDBY);
    /* a wheel near its speed limit: SAFE from STANDBY too. Set there at once (no motor can), its tachometer is
     * refused as a glitch twice and believed the third time (ADCS_TACH_JUMP_SAMPLES) */
    w.plant.wheel_radps[1] = 0.97 * 9240.0 * ADCS_RADPS_PER_RPM;
    for (k = 1; k < (int)ADCS_TACH_JUMP_SAMPLES; k++) {
        out = loop_step(&w, &a, NULL);
        assert_int_equal(out.mode, ADCS_MODE_STANDBY);
        assert_true((out.health & ADCS_HEALTH_WHEELS_OK) == 0U);
    }
    out = loop_step(&w, &a, NULL);
    assert_true((out.health & ADCS_HEALTH_WHEELS_OK) != 0U);
    assert_int_equal(out.mode, ADCS_MODE_SAFE);
    assert_int_equal(out.counters.safe_entries, 2U);
    /* in SAFE only damping: with the table at rest, the torque is the rate damping's, small */
    print_message("SAFE, the table at rest: body torque %.2e N m\n", adcs_vec3_norm(out.torque_B_Nm));
    assert_true(adcs_vec3_norm(out.torque_B_Nm) < 5e-4); /* 1.5e-4 N m measured */
    w.plant.wheel_radps[1] = 500.0 * ADCS_RADPS_PER_RPM; /* back at once: believed the third time */
    for (k = 0; k < (int)ADCS_TACH_JUMP_SAMPLES; k++) {
        out = loop_step(&w, &a, NULL);
    }
    c = mode_cmd(ADCS_MODE_RATE_DAMP, 5U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.mode, ADCS_MODE_RATE_DAMP);
}

/** Bring a fresh executive to a mode (the estimator started first). */
static void reach(adcs_t *a, world_t *w, adcs_mode_t m)
{
    adcs_command_t c;
    adcs_output_t out;
    int k;

    assert_status(adcs_init(a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 15; k++) {
        (void)loop_step(w, a, NULL);
    }
    if (m != ADCS_MODE_STANDBY) {
        c = mode_cmd(m, 100U);
        out = loop_step(w, a, &c);
        assert_int_equal(out.mode, m);
    }
}

static void test_every_transition(void **state)
{
    static adcs_t a;
    const adcs_mode_t commandable[3] = {ADCS_MODE_STANDBY, ADCS_MODE_RATE_DAMP, ADCS_MODE_POINT};
    world_t w;
    adcs_output_t out;
    adcs_command_t c;
    size_t i;
    size_t j;
    int k;
    (void)state;
    /* every commanded transition between STANDBY, RATE_DAMP and POINT, and out of SAFE */
    for (i = 0U; i < 4U; i++) {
        for (j = 0U; j < 3U; j++) {
            world_init(&w, adcs_vec3(0.0, 0.0, 0.0), (unsigned int)(200U + (i * 3U) + j));
            if (i < 3U) {
                reach(&a, &w, commandable[i]);
            } else {
                reach(&a, &w, ADCS_MODE_STANDBY);
                w.plant.wheel_radps[0] = 0.99 * 9240.0 * ADCS_RADPS_PER_RPM; /* into SAFE (believed the third time) */
                for (k = 0; k < (int)ADCS_TACH_JUMP_SAMPLES; k++) {
                    out = loop_step(&w, &a, NULL);
                }
                assert_int_equal(out.mode, ADCS_MODE_SAFE);
                w.plant.wheel_radps[0] = 50.0;
                for (k = 0; k < (int)ADCS_TACH_JUMP_SAMPLES; k++) {
                    out = loop_step(&w, &a, NULL);
                }
            }
            c = mode_cmd(commandable[j], 101U);
            out = loop_step(&w, &a, &c);
            assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
            assert_int_equal(out.mode, commandable[j]);
        }
    }
    /* into SAFE from each commandable mode, by each trigger */
    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            world_init(&w, adcs_vec3(0.0, 0.0, 0.0), (unsigned int)(300U + (i * 3U) + j));
            reach(&a, &w, commandable[i]);
            for (k = 0; k < 400; k++) {
                adcs_input_t in;
                sense(&w, &in);
                if (j == 0U) {
                    in.gyro_valid = false; /* the gyro lost */
                } else if (j == 1U) {
                    in.mag_valid = false; /* no attitude measurement for the SVD-aided EKF */
                    in.sun_valid = false;
                } else {
                    in.wheel_radps[2] = 0.99 * 9240.0 * ADCS_RADPS_PER_RPM; /* a wheel at its limit */
                }
                assert_status(adcs_step(&a, &in, &out), ADCS_OK);
                sim_plant_advance(&w.plant, out.wheel_torque_Nm, 0.1);
                w.t_s += 0.1;
                if (out.mode == ADCS_MODE_SAFE) {
                    break;
                }
            }
            assert_int_equal(out.mode, ADCS_MODE_SAFE);
            assert_int_equal(out.counters.safe_entries, 1U);
        }
    }
    /* a non-finite estimate: SAFE, and the estimator re-initialised */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 400U);
    reach(&a, &w, ADCS_MODE_POINT);
    a.ekf.svd.core.x[4] = NAN;
    a.ekf.svd.core.P[0] = NAN;
    for (k = 0; k < 15; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_int_equal(out.mode, ADCS_MODE_SAFE);
    assert_true(out.counters.estimator_resets >= 1U);
    for (k = 0U; k < 3; k++) {
        assert_true(isfinite(out.wheel_torque_Nm[k]));
    }
}

/* ---- the paper's maneuver through adcs_step ---------------------------------------- */

static void fly_maneuver(adcs_estimator_t est, adcs_vec3_t gyro_bias_radps, unsigned int seed, double *err_deg,
                         double *max_rpm, adcs_output_t *last)
{
    static adcs_t a;
    adcs_config_t cfg;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    double worst = 0.0;
    double rpm = 0.0;
    int k;
    size_t i;

    adcs_config_defaults(&cfg);
    cfg.estimator = est;
    cfg.slew_rate_radps = 2.0 * DEG;
    cfg.sigma_grav_dir_rad = 0.002; /* this world's accelerometer: 0.01 m/s^2, 1e-3 rad per sample */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), seed);
    w.gyro_bias_radps = gyro_bias_radps;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 50; k++) { /* let the estimator start */
        (void)loop_step(&w, &a, NULL);
    }
    c = target_cmd(30.0 * DEG, 30.0 * DEG, 0.0, 1U);
    (void)loop_step(&w, &a, &c);
    c = mode_cmd(ADCS_MODE_POINT, 2U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 900; k++) {
        out = loop_step(&w, &a, NULL);
        for (i = 0U; i < 3U; i++) {
            rpm = fmax(rpm, fabs(w.plant.wheel_radps[i]) / ADCS_RADPS_PER_RPM);
        }
        if (k >= 600) {
            worst = fmax(worst, adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) / DEG);
        }
    }
    assert_int_equal(out.mode, ADCS_MODE_POINT);
    *err_deg = worst;
    *max_rpm = rpm;
    *last = out;
}

static void test_paper_maneuver_with_every_estimator(void **state)
{
    const char *names[3] = {"SVD-aided EKF", "conventional EKF", "MEKF"};
    int e;
    (void)state;
    for (e = 0; e < 3; e++) {
        double worst_err = 0.0;
        double worst_rpm = 0.0;
        for (unsigned int seed = 5U; seed < 15U; seed++) {
            double err;
            double rpm;
            adcs_output_t out;
            fly_maneuver((adcs_estimator_t)e, adcs_vec3(0.0, 0.0, 0.0), seed, &err, &rpm, &out);
            worst_err = fmax(worst_err, err);
            worst_rpm = fmax(worst_rpm, rpm);
        }
        print_message("30/30 deg with the %s, seeds 5-14: pointing error (truth) <= %.3f deg from 60 s, wheels <= %.0f "
                      "RPM\n", names[e], worst_err, worst_rpm);
        assert_true(worst_rpm < 1000.0);
        /* within half as much again as the worst of the ten seeds measured (0.257, 0.217 and 0.167 deg; the
         * conventional EKF's yaw, which it cannot see, drifts with the gyro over the 90 s) */
        assert_true(worst_err < ((const double[3]){0.40, 0.35, 0.25})[e]);
    }
}

/*
 * The attitude covariance in the output is the filter's own: the leading 3 x 3 block of the
 * estimator's P (the Euler-angle EKFs' 6 x 6, the MEKF's 9 x 9), its diagonal the sigmas; and
 * `estimated` marks the steps that ran the estimator: the first and then every tenth of the
 * 0.1 s steps (1 Hz), where q_BN is the filter's own posterior.
 */
static void test_output_covariance_and_estimator_instants(void **state)
{
    static adcs_t a;
    int e;
    (void)state;
    for (e = 0; e < 3; e++) {
        adcs_config_t cfg;
        world_t w;
        int k;
        int n_est = 0;
        adcs_config_defaults(&cfg);
        cfg.estimator = (adcs_estimator_t)e;
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 11U);
        assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
        for (k = 0; k < 60; k++) {
            adcs_output_t out = loop_step(&w, &a, NULL);
            double p_mekf[81];
            const double *p = (e == (int)ADCS_EST_SVD_EKF)    ? a.ekf.svd.core.P
                              : (e == (int)ADCS_EST_CONV_EKF) ? a.ekf.conv.core.P
                                                              : p_mekf;
            size_t nx = (e == (int)ADCS_EST_MEKF) ? ADCS_MEKF_NX : ADCS_EKF_EULER_NX;
            size_t i;
            size_t j;
            assert_status(adcs_mekf_covariance(&a.mekf, p_mekf), ADCS_OK);
            assert_true(out.estimated == ((k % 10) == 0));
            n_est += out.estimated ? 1 : 0;
            for (i = 0U; i < 3U; i++) {
                for (j = 0U; j < 3U; j++) {
                    assert_close(out.att_cov_rad2.m[i][j], p[(i * nx) + j], 0.0);
                    assert_close(out.att_cov_rad2.m[i][j], out.att_cov_rad2.m[j][i], 1e-18);
                }
                assert_close(out.att_sigma_rad.v[i] * out.att_sigma_rad.v[i], out.att_cov_rad2.m[i][i],
                             1e-12 * out.att_cov_rad2.m[i][i]);
            }
            if (out.estimated && (k > 0) && (e != (int)ADCS_EST_MEKF)) {
                const double *xs = (e == (int)ADCS_EST_SVD_EKF) ? a.ekf.svd.core.x : a.ekf.conv.core.x;
                adcs_euler321_t x = {xs[0], xs[1], xs[2]};
                assert_true(adcs_quat_angle_between(out.q_BN, adcs_euler321_to_quat(x)) < 1e-12);
            }
        }
        assert_int_equal(n_est, 6);
    }
}

/*
 * A gyro bias of the Monte Carlo's size (2e-4 rad/s is 41 deg/h): with the SVD-aided and the
 * conventional EKF the tracker beside them (the MEKF on the Sun-and-gravity attitude) learns
 * it within the 90 s, as the MEKF estimator does itself; the bias-corrected gyro keeps the
 * SVD-aided EKF's pointing within the 0.5 deg of the Monte Carlo. Without the correction the
 * PD's derivative term would offset the attitude by 2 zeta / omega_n times the bias (0.2 deg
 * per axis).
 */
static void test_gyro_bias_learnt_in_the_loop(void **state)
{
    const char *names[3] = {"SVD-aided EKF", "conventional EKF", "MEKF"};
    const adcs_vec3_t bias = {{2e-4, -1.5e-4, 1e-4}};
    int e;
    (void)state;
    for (e = 0; e < 3; e++) {
        double err;
        double rpm;
        double worst_sigmas = 0.0;
        adcs_output_t out;
        size_t i;
        fly_maneuver((adcs_estimator_t)e, bias, 5U + (unsigned int)e, &err, &rpm, &out);
        for (i = 0U; i < 3U; i++) {
            double d = out.gyro_bias_B_radps.v[i] - bias.v[i];
            assert_true(out.gyro_bias_sigma_radps.v[i] > 0.0);
            worst_sigmas = fmax(worst_sigmas, fabs(d) / out.gyro_bias_sigma_radps.v[i]);
            assert_true(fabs(d) < 5e-5);
        }
        print_message("%s, gyro bias (2, -1.5, 1)e-4 rad/s: learnt to (%.1f, %.1f, %.1f)e-5 rad/s "
                      "(at most %.1f sigma), pointing error <= %.2f deg from 60 s\n",
                      names[e], (out.gyro_bias_B_radps.v[0] - bias.v[0]) * 1e5,
                      (out.gyro_bias_B_radps.v[1] - bias.v[1]) * 1e5, (out.gyro_bias_B_radps.v[2] - bias.v[2]) * 1e5,
                      worst_sigmas, err);
        assert_true(worst_sigmas < 3.0);
        if (e == 0) {
            assert_true(err < 0.5);
        }
    }
}

/* Run n steps of STANDBY; whether the turn-on gyro calibration has run. */
static bool standby_calibrates(adcs_t *a, world_t *w, const adcs_config_t *cfg, int n, adcs_output_t *out)
{
    int k;

    assert_status(adcs_init(a, cfg, NULL), ADCS_OK);
    for (k = 0; k < n; k++) {
        *out = loop_step(w, a, NULL);
    }
    return (out->health & ADCS_HEALTH_GYRO_CALIBRATED) != 0U;
}

/*
 * The turn-on gyro calibration. A table resting in STANDBY with a MEMS gyro's turn-on bias
 * (0.3 rad/s, far beyond the tracker's 5e-4 rad/s prior) is calibrated once the 10-s window
 * closes: the bias comes out within 1e-4 rad/s (the window's mean of 100 samples of 1e-4 rad/s
 * noise, the Earth's rate removed with an attitude the uncalibrated gyro smeared, the tracker's
 * own start: 4.3e-5 measured), and the table, lifted, then points. A floating table
 * turning at 0.01 rad/s fails the rest test (its accelerometer and magnetometer turn 0.1 rad
 * over the window); STANDBY left before the window closes, or a duration of 0, calibrates
 * nothing.
 */
static void test_gyro_turn_on_calibration(void **state)
{
    static adcs_t a;
    const adcs_vec3_t bias = {{0.3, -0.25, 0.2}};
    adcs_config_t cfg;
    adcs_output_t out;
    adcs_command_t c;
    world_t w;
    double worst = 0.0;
    int k;
    size_t i;
    (void)state;
    adcs_config_defaults(&cfg);
    cfg.sigma_grav_dir_rad = 0.002;
    /* at rest: calibrated, then pointing */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 31U);
    w.plant.p.rest_s = 1e12;
    w.gyro_bias_radps = bias;
    assert_false(standby_calibrates(&a, &w, &cfg, 95, &out)); /* the window is not yet closed */
    assert_true(standby_calibrates(&a, &w, &cfg, 120, &out));
    for (i = 0U; i < 3U; i++) {
        assert_true(fabs(out.gyro_bias_B_radps.v[i] - bias.v[i]) < 1e-4);
    }
    print_message("turn-on gyro bias (0.3, -0.25, 0.2) rad/s, calibrated at rest to (%.1f, %.1f, %.1f)e-6 rad/s\n",
                  (out.gyro_bias_B_radps.v[0] - bias.v[0]) * 1e6, (out.gyro_bias_B_radps.v[1] - bias.v[1]) * 1e6,
                  (out.gyro_bias_B_radps.v[2] - bias.v[2]) * 1e6);
    w.plant.p.rest_s = 0.0; /* the air on */
    c = target_cmd(20.0 * DEG, 10.0 * DEG, 0.0, 1U);
    (void)loop_step(&w, &a, &c);
    c = mode_cmd(ADCS_MODE_POINT, 2U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 900; k++) {
        out = loop_step(&w, &a, NULL);
        if (k >= 600) {
            worst = fmax(worst, adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) / DEG);
        }
    }
    assert_int_equal(out.mode, ADCS_MODE_POINT);
    assert_true(worst < 0.5);
    /* turning: never at rest */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 32U);
    w.plant.omega_BN_B_radps = adcs_vec3(0.006, 0.0, 0.008);
    w.gyro_bias_radps = bias;
    assert_false(standby_calibrates(&a, &w, &cfg, 300, &out));
    assert_close(adcs_vec3_norm(a.gyro_cal_B_radps), 0.0, 0.0);
    /* STANDBY left after 5 s: the window dropped, nothing calibrated */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 33U);
    w.plant.p.rest_s = 1e12;
    w.gyro_bias_radps = bias;
    (void)standby_calibrates(&a, &w, &cfg, 50, &out);
    c = mode_cmd(ADCS_MODE_RATE_DAMP, 3U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 150; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & ADCS_HEALTH_GYRO_CALIBRATED) == 0U);
    /* no calibration configured */
    cfg.gyro_cal.duration_s = 0.0;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 34U);
    w.plant.p.rest_s = 1e12;
    assert_false(standby_calibrates(&a, &w, &cfg, 200, &out));
}

/* a table resting on its supports at turn-on: a MEMS gyro's turn-on bias (0.3 rad/s), the paper's
 * magnetometer bias */
static void resting_at_turn_on(world_t *w, unsigned int seed)
{
    world_init(w, adcs_vec3(0.0, 0.0, 0.0), seed);
    w->plant.p.rest_s = 1e12;
    w->gyro_bias_radps = adcs_vec3(0.3, -0.25, 0.2);
    w->mag_bias_nT = adcs_vec3(2000.0, 3000.0, 1000.0);
}

/*
 * At night, resting in STANDBY with a turn-on gyro bias of 0.3 rad/s and the paper's magnetometer bias:
 * while the calibration is awaited the interval means are not carried by that gyro, so the bias KF's
 * attitude-free updates (the field's magnitude, its up component) are sound, and the calibration's end
 * keeps what they learnt; the bias along the field and along the vertical (what a table at rest shows)
 * is known when the table is lifted. (Carried by the uncalibrated gyro and reset at the calibration's end,
 * it was learnt again from the prior.)
 */
static void test_gyro_calibration_keeps_the_magnetometer_bias(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_output_t out;
    world_t w;
    adcs_vec3_t err;
    adcs_vec3_t field_B;
    adcs_vec3_t up_B;
    (void)state;
    adcs_config_defaults(&cfg);
    resting_at_turn_on(&w, 35U);
    w.sun_hidden = true;
    assert_true(standby_calibrates(&a, &w, &cfg, 125, &out));
    err = adcs_vec3_sub(a.biaskf.bias_B_nT, w.mag_bias_nT);
    assert_status(adcs_vec3_normalise(adcs_mat3_mul_vec(adcs_quat_to_dcm(w.plant.q_BN), w.mag_N_nT), &field_B), ADCS_OK);
    up_B = adcs_mat3_mul_vec(adcs_quat_to_dcm(w.plant.q_BN), adcs_vec3(0.0, 0.0, -1.0));
    print_message("night turn-on: the bias KF at the calibration's end %.0f nT off along the field, %.0f nT along the "
                  "vertical (sigma %.1f, %.1f nT)\n",
                  adcs_vec3_dot(err, field_B), adcs_vec3_dot(err, up_B),
                  sqrt(adcs_vec3_dot(field_B, adcs_mat3_mul_vec(a.biaskf.P_nT2, field_B))),
                  sqrt(adcs_vec3_dot(up_B, adcs_mat3_mul_vec(a.biaskf.P_nT2, up_B))));
    /* measured: 73 and -12 nT, sigma 288 and 42 nT; carried by the uncalibrated gyro the field's component
     * came out 205 nT off, and reset at the calibration's end the vertical's sigma was 89 nT (one update) */
    assert_true(fabs(adcs_vec3_dot(err, field_B)) < 150.0);
    assert_true(fabs(adcs_vec3_dot(err, up_B)) < 100.0);
    assert_true(adcs_vec3_dot(up_B, adcs_mat3_mul_vec(a.biaskf.P_nT2, up_B)) < 60.0 * 60.0);
}

/** A fresh executive (cfg, or NULL for the defaults) on a world with CoM offset r_cm, put in BALANCE. */
static adcs_output_t balance_started(world_t *w, adcs_t *a, adcs_vec3_t r_cm, unsigned int seed,
                                     const adcs_config_t *cfg)
{
    adcs_command_t c;

    world_init(w, r_cm, seed);
    assert_status(adcs_init(a, cfg, NULL), ADCS_OK);
    (void)loop_step(w, a, NULL);
    c = mode_cmd(ADCS_MODE_BALANCE, 1U);
    return loop_step(w, a, &c);
}

/** The loop until BALANCE ends (BALANCED or BALANCE_FAILED) or max_steps; the last output. */
static adcs_output_t balance_ended(world_t *w, adcs_t *a, adcs_output_t out, int max_steps, int *steps)
{
    int k;

    for (k = 0; (k < max_steps) && ((out.health & (ADCS_HEALTH_BALANCED | ADCS_HEALTH_BALANCE_FAILED)) == 0U); k++) {
        out = loop_step(w, a, NULL);
    }
    if (steps != NULL) {
        *steps = k;
    }
    return out;
}

/*
 * BALANCE on this file's idealised world with a CoM offset of (20, -10, 30) um: the executive
 * drives the masses (the output's targets are the sum of its moves, and the world's motorised
 * masses follow them) until it reports BALANCED, within 900 s, the true residual within 1 um;
 * then it holds level in POINT.
 */
static void test_balance_mode(void **state)
{
    static adcs_t a;
    adcs_output_t out;
    world_t w;
    int k;
    double residual_um;
    (void)state;
    out = balance_started(&w, &a, adcs_vec3(20e-6, -10e-6, 30e-6), 41U, NULL);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_int_equal(out.mode, ADCS_MODE_BALANCE);
    for (k = 0; (k < 9000) && ((out.health & ADCS_HEALTH_BALANCED) == 0U); k++) {
        out = loop_step(&w, &a, NULL);
        assert_true(out.mode != ADCS_MODE_SAFE);
    }
    residual_um = adcs_vec3_norm(sim_plant_r_cm_B_m(&w.plant)) * 1e6;
    print_message("BALANCE from (20, -10, 30) um: balanced after %.1f s, %u moves, residual %.3f um\n", 0.1 * k,
                  out.balance_moves, residual_um);
    assert_true((out.health & ADCS_HEALTH_BALANCED) != 0U);
    assert_int_equal(out.mode, ADCS_MODE_POINT);
    assert_true(out.masses_drive);
    assert_true(out.balance_moves >= 2U);
    assert_close(out.masses_target_B_mm.v[2], a.masses_B_mm.v[2], 0.0);
    assert_true(residual_um <= 1.0);
    for (k = 0; k < 300; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) < 0.5 * DEG);
    assert_true(acos(fmin(1.0, adcs_quat_to_dcm(out.q_target_RN).m[2][2])) < 1e-7); /* level (acos near 1: 1e-8 of rounding) */
}

/*
 * BALANCE on a table balanced about its vertical whose masses the ground has lowered by hand by 22.6 mm
 * (told with MASSES_MOVED): the CoM is 100 um above the rotation centre, an inverted pendulum 3.6
 * times stiffer than the PD's K_p, and the executive knows it from the move. The level hold's decision
 * moves the vertical offset first (rolled, the table would not hold), with nothing horizontal to
 * move, and balancing goes on to BALANCED within 1 um.
 */
static void test_balance_top_heavy_moves_the_vertical_first(void **state)
{
    static adcs_t a;
    const adcs_vec3_t lowered_mm = {{0.0, 0.0, -22.61}}; /* -100 um x 22.61 kg / 0.1 kg */
    adcs_command_t c;
    adcs_output_t out;
    world_t w;
    int k;
    bool first_seen = false;
    adcs_vec3_t first_mm = adcs_vec3(0.0, 0.0, 0.0);
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 45U);
    w.plant.p.gravity_torque = true; /* (the ideal table has none at a zero offset) */
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    (void)loop_step(&w, &a, NULL);
    sim_plant_move_balance(&w.plant, lowered_mm);
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_MASSES_MOVED;
    c.masses_moved_mm = lowered_mm;
    c.id = 1U;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_true(fabs((sim_plant_r_cm_B_m(&w.plant).v[2] * 1e6) + 100.0) < 0.01);
    c = mode_cmd(ADCS_MODE_BALANCE, 2U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.mode, ADCS_MODE_BALANCE);
    for (k = 0; (k < 9000) && ((out.health & (ADCS_HEALTH_BALANCED | ADCS_HEALTH_BALANCE_FAILED)) == 0U); k++) {
        out = loop_step(&w, &a, NULL);
        if (!first_seen && (out.balance_moves == 1U)) {
            first_seen = true;
            first_mm = adcs_vec3_sub(out.masses_target_B_mm, lowered_mm);
        }
    }
    print_message("BALANCE from (0, 0, -100) um: first move (%.4f, %.4f, %.4f) mm, balanced after %.1f s, %u moves, "
                  "residual %.3f um\n",
                  first_mm.v[0], first_mm.v[1], first_mm.v[2], 0.1 * k, out.balance_moves,
                  adcs_vec3_norm(sim_plant_r_cm_B_m(&w.plant)) * 1e6);
    assert_true(first_seen);
    assert_true(first_mm.v[2] > 10.0); /* up, most of the way */
    assert_true(fabs(first_mm.v[2]) > (100.0 * fmax(fabs(first_mm.v[0]), fabs(first_mm.v[1]))));
    assert_true((out.health & ADCS_HEALTH_BALANCED) != 0U);
    assert_true((adcs_vec3_norm(sim_plant_r_cm_B_m(&w.plant)) * 1e6) <= 1.0);
}

/*
 * A target commanded during BALANCE's level hold (3 deg of roll): the set point turns toward it from
 * rest (the hold waits while it slews, and holds there), and balancing still ends BALANCED within 1 um,
 * level again.
 */
static void test_balance_through_a_commanded_target(void **state)
{
    static adcs_t a;
    adcs_command_t c;
    adcs_output_t out;
    world_t w;
    adcs_quat_t q_ground;
    int k;
    (void)state;
    out = balance_started(&w, &a, adcs_vec3(20e-6, -10e-6, 30e-6), 41U, NULL);
    for (k = 0; k < 30; k++) {
        out = loop_step(&w, &a, NULL);
    }
    c = target_cmd(3.0 * DEG, 0.0, adcs_quat_to_euler321(out.q_BN).yaw_rad, 2U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_int_equal(out.mode, ADCS_MODE_BALANCE);
    q_ground = out.q_target_RN;
    assert_true(fabs(adcs_quat_to_euler321(q_ground).roll_rad - (3.0 * DEG)) < 1e-9);
    for (k = 0; k < 200; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_int_equal(out.mode, ADCS_MODE_BALANCE);
    assert_true(adcs_quat_angle_between(w.plant.q_BN, q_ground) < 0.5 * DEG);
    out = balance_ended(&w, &a, out, 9000, NULL);
    assert_true((out.health & ADCS_HEALTH_BALANCED) != 0U);
    assert_true((adcs_vec3_norm(sim_plant_r_cm_B_m(&w.plant)) * 1e6) <= 1.0);
    assert_true(acos(fmin(1.0, adcs_quat_to_dcm(out.q_target_RN).m[2][2])) < 1e-7);
}

/* BALANCE balances to its tolerance on every axis: with tol_m = 2 um, from (15, 0, 0) um it moves the masses
 * (15 um is beyond it on x alone) and ends BALANCED with the true residual within the 2 um */
static void test_balance_to_its_tolerance(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_output_t out;
    world_t w;
    (void)state;
    adcs_config_defaults(&cfg);
    cfg.balance.tol_m = 2e-6;
    out = balance_started(&w, &a, adcs_vec3(15e-6, 0.0, 0.0), 46U, &cfg);
    out = balance_ended(&w, &a, out, 9000, NULL);
    print_message("BALANCE to 2 um from (15, 0, 0) um: %u moves, residual %.3f um\n", out.balance_moves,
                  adcs_vec3_norm(sim_plant_r_cm_B_m(&w.plant)) * 1e6);
    assert_true((out.health & ADCS_HEALTH_BALANCED) != 0U);
    assert_true(out.balance_moves >= 1U);
    assert_true(fabs(sim_plant_r_cm_B_m(&w.plant).v[0]) <= cfg.balance.tol_m);
}

/* BALANCE whose move would pass the masses' travel (1 mm here) fails, says so in health, and moves
 * nothing: the masses stay where they were */
static void test_balance_fails_beyond_the_travel(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_command_t c;
    adcs_output_t out;
    world_t w;
    int k;
    (void)state;
    adcs_config_defaults(&cfg);
    cfg.limits.masses_travel_mm = 1.0;
    out = balance_started(&w, &a, adcs_vec3(20e-6, -10e-6, 30e-6), 43U, &cfg);
    assert_int_equal(out.mode, ADCS_MODE_BALANCE);
    out = balance_ended(&w, &a, out, 9000, NULL);
    assert_true((out.health & ADCS_HEALTH_BALANCE_FAILED) != 0U);
    assert_true((out.health & ADCS_HEALTH_BALANCED) == 0U);
    assert_int_equal(out.balance_moves, 0U);
    assert_vec3_close(a.masses_B_mm, adcs_vec3(0.0, 0.0, 0.0), 0.0);
    /* and one allowed move where the offset needs more (test_balance_mode takes at least 2): failed
     * after it */
    adcs_config_defaults(&cfg);
    cfg.balance.max_moves = 1U;
    out = balance_started(&w, &a, adcs_vec3(20e-6, -10e-6, 30e-6), 41U, &cfg);
    out = balance_ended(&w, &a, out, 9000, NULL);
    assert_true((out.health & ADCS_HEALTH_BALANCE_FAILED) != 0U);
    assert_int_equal(out.balance_moves, 1U);
    /* a held attitude error beyond max_error_rad (1e-5 rad here) once level: failed, nothing moved */
    adcs_config_defaults(&cfg);
    cfg.balance.max_error_rad = 1e-5;
    out = balance_started(&w, &a, adcs_vec3(20e-6, -10e-6, 30e-6), 42U, &cfg);
    out = balance_ended(&w, &a, out, 3000, NULL);
    assert_true((out.health & ADCS_HEALTH_BALANCE_FAILED) != 0U);
    assert_int_equal(out.balance_moves, 0U);
    /* BALANCE with no estimate (no field model in 2040): it waits, nothing moved, no failure */
    world_init(&w, adcs_vec3(20e-6, -10e-6, 30e-6), 44U);
    w.t_s += 16.0 * 365.25 * 86400.0;
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    c = mode_cmd(ADCS_MODE_BALANCE, 1U);
    out = loop_step(&w, &a, &c);
    for (k = 0; k < 100; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_int_equal(out.mode, ADCS_MODE_BALANCE);
    assert_true((out.health & (ADCS_HEALTH_BALANCE_FAILED | ADCS_HEALTH_ESTIMATE_OK)) == 0U);
    assert_int_equal(out.balance_moves, 0U);
}

/* n steps of the loop with a noiseless magnetometer and a Sun sensor that reports the field's direction */
static adcs_output_t steps_with_the_sun_along_the_field(world_t *w, adcs_t *adcs, int n)
{
    adcs_output_t out;
    int k;

    (void)memset(&out, 0, sizeof(out));
    for (k = 0; k < n; k++) {
        adcs_input_t in;
        adcs_vec3_t field_B = adcs_mat3_mul_vec(adcs_quat_to_dcm(w->plant.q_BN), w->mag_N_nT);
        sense(w, &in);
        in.mag_B_nT = field_B;
        in.sun_B = adcs_vec3_scale(field_B, 1.0 / adcs_vec3_norm(field_B));
        out = step_on(w, adcs, &in);
    }
    return out;
}

/* one step of the loop with some sensors withheld (false: that sensor's sample invalid) */
static adcs_output_t loop_step_with(world_t *w, adcs_t *adcs, bool gyro, bool accel, bool mag, bool sun)
{
    adcs_input_t in;

    sense(w, &in);
    in.gyro_valid = in.gyro_valid && gyro;
    in.accel_valid = in.accel_valid && accel;
    in.mag_valid = in.mag_valid && mag;
    in.sun_valid = in.sun_valid && sun;
    return step_on(w, adcs, &in);
}

/*
 * By day without the accelerometer (no gravity: no Sun-and-gravity attitude, and no calibration, which
 * needs it), resting in STANDBY with a turn-on gyro bias of 0.3 rad/s: the filter's estimate, carried by
 * that gyro, is not the bias KF's attitude; it measures the field's magnitude alone, and nothing it
 * learns is the spinning estimate's.
 */
static void test_bias_kf_not_taught_by_an_uncalibrated_gyro(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_output_t out;
    world_t w;
    adcs_vec3_t err;
    adcs_vec3_t field_B;
    int k;
    (void)state;
    adcs_config_defaults(&cfg);
    resting_at_turn_on(&w, 36U);
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 200; k++) {
        out = loop_step_with(&w, &a, true, false, true, true);
    }
    assert_int_equal(out.mode, ADCS_MODE_STANDBY);
    assert_true((out.health & ADCS_HEALTH_GYRO_CALIBRATED) == 0U);
    err = adcs_vec3_sub(a.biaskf.bias_B_nT, w.mag_bias_nT);
    assert_status(adcs_vec3_normalise(adcs_mat3_mul_vec(adcs_quat_to_dcm(w.plant.q_BN), w.mag_N_nT), &field_B), ADCS_OK);
    print_message("day, no accelerometer, uncalibrated gyro: the bias KF %.0f nT off along the field, %.0f nT in all\n",
                  adcs_vec3_dot(err, field_B), adcs_vec3_norm(err));
    assert_true(fabs(adcs_vec3_dot(err, field_B)) < 200.0);
    assert_true(adcs_vec3_norm(err) <= adcs_vec3_norm(w.mag_bias_nT) * 1.01); /* nothing learnt across the field */
}

/* the MEKF with nothing to start from has no estimate (and says so); started, it carries the
 * attitude through a gyro outage on its own rate estimate and keeps the estimate */
static void test_mekf_without_references_and_through_a_gyro_outage(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_output_t out;
    world_t w;
    int k;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 47U);
    adcs_config_defaults(&cfg);
    cfg.estimator = ADCS_EST_MEKF;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 30; k++) {
        out = loop_step_with(&w, &a, true, true, false, false);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) == 0U);
    for (k = 0; k < 300; k++) {
        out = loop_step_with(&w, &a, true, true, true, true);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
    for (k = 0; k < 15; k++) { /* 1.5 s: not long enough for SAFE */
        out = loop_step_with(&w, &a, false, true, true, true);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
    assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < 1.0 * DEG);
}

/** adcs_init with cfg, then closed-loop steps (at most max_steps) until the MEKF has started. */
static void run_until_mekf_started(world_t *w, adcs_t *a, const adcs_config_t *cfg, int max_steps)
{
    assert_status(adcs_init(a, cfg, NULL), ADCS_OK);
    for (int k = 0; (k < max_steps) && !a->mekf.started; k++) {
        (void)loop_step(w, a, NULL);
    }
    assert_true(a->mekf.started);
}

/*
 * The night's path (no Sun): the MEKF's start takes the bias's prior over the field's strength into its
 * attitude covariance (the heading comes from a magnetometer whose bias is not yet known); beside the
 * SVD-aided EKF the gyro-bias tracker, which without the Sun never started before, starts and runs
 * on the magnetometer and gravity, and the maneuver with the paper's bias holds (test_sim_run's
 * night runs show what following the gyro's bias at night changes in the realistic setting).
 */
static void test_night_start_and_tracker(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_output_t out;
    world_t w;
    double p[ADCS_MEKF_NX * ADCS_MEKF_NX];
    double k2;
    double worst = 0.0;
    int k;
    (void)state;

    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 74U);
    w.sun_hidden = true;
    adcs_config_defaults(&cfg);
    cfg.estimator = ADCS_EST_MEKF;
    run_until_mekf_started(&w, &a, &cfg, 30);
    assert_status(adcs_mekf_covariance(&a.mekf, p), ADCS_OK);
    k2 = pow(cfg.mekf.sigma_mag_bias0_nT / adcs_vec3_norm(w.mag_N_nT), 2.0);
    for (k = 0; k < 3; k++) {
        assert_true(p[(k * (int)ADCS_MEKF_NX) + k] >= k2);
    }

    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 75U);
    w.sun_hidden = true;
    w.mag_bias_nT = adcs_vec3(2000.0, 3000.0, 1000.0);
    adcs_config_defaults(&cfg);
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 900; k++) {
        adcs_command_t c = (k == 0) ? target_cmd(30.0 * DEG, 30.0 * DEG, 0.0, 1U) : mode_cmd(ADCS_MODE_POINT, 2U);
        out = loop_step(&w, &a, (k < 2) ? &c : NULL);
        if (k >= 600) {
            worst = fmax(worst, adcs_quat_angle_between(w.plant.q_BN, out.q_BN));
        }
    }
    assert_true(a.mekf.started);
    printf("night, SVD-aided EKF, paper's bias: estimate error <= %.2f deg from 60 s\n", worst / DEG);
    assert_true(worst < 1.0 * DEG);
}

/** The MEKF's heading variance [rad^2]: its attitude covariance about the vertical (NED down in the body frame). */
static double mekf_heading_variance(const adcs_t *a)
{
    adcs_mat3_t p;
    adcs_vec3_t down_B = adcs_mat3_mul_vec(adcs_quat_to_dcm(a->mekf.q_BN), adcs_vec3(0.0, 0.0, 1.0));

    assert_status(adcs_mekf_covariance_block(&a->mekf, 0U, &p), ADCS_OK);
    return adcs_vec3_dot(down_B, adcs_mat3_mul_vec(p, down_B));
}

/*
 * At night, at rest, with the paper's magnetometer bias, at the lab and at Cape Town (a field of
 * 25,600 nT, 10,000 nT of it horizontal): the heading cannot be known (the magnetometer and gravity fix
 * the heading and the bias's horizontal part together, and only a turn tells them apart), so the
 * MEKF's heading sigma must stay the bias's over the field's horizontal component. Its start holds that
 * sigma about the vertical (sigma_mag_bias0_nT / |B_h|: 11.4 deg at the lab, where over the whole field
 * it was 6.0 deg), and 30 estimator steps at rest keep at least half of it, the error within 3 of it.
 * With the magnetometer's update before gravity's, at Cape Town the heading's sigma fell to a fraction
 * within two steps while the estimate stayed off by what the bias makes it: the tilt that the
 * magnetometer's first update had moved (a start's tilt sigma of 0.2 rad there), taken back by gravity,
 * took the heading along.
 */
static void test_night_heading_sigma_at_rest(void **state)
{
    static adcs_t a;
    const adcs_geodetic_t cape_town = {-33.92 * DEG, 18.42 * DEG, 0.0};
    (void)state;
    for (int site = 0; site < 2; site++) {
        adcs_config_t cfg;
        world_t w;
        double horizontal;
        double start;
        double err;
        int k;
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 76U);
        w.sun_hidden = true;
        w.mag_bias_nT = adcs_vec3(2000.0, 3000.0, 1000.0);
        adcs_config_defaults(&cfg);
        cfg.estimator = ADCS_EST_MEKF;
        if (site == 1) {
            w.site = cape_town;
            world_field(&w);
            cfg.site = cape_town;
        }
        run_until_mekf_started(&w, &a, &cfg, 30);
        horizontal = sqrt((w.mag_N_nT.v[0] * w.mag_N_nT.v[0]) + (w.mag_N_nT.v[1] * w.mag_N_nT.v[1]));
        start = mekf_heading_variance(&a);
        assert_true(start >= pow(cfg.mekf.sigma_mag_bias0_nT / horizontal, 2.0));
        for (k = 0; k < 300; k++) { /* 30 estimator steps */
            (void)loop_step(&w, &a, NULL);
        }
        err = adcs_quat_angle_between(w.plant.q_BN, a.mekf.q_BN);
        print_message("night at rest, %s: heading sigma %.2f deg at the start, %.2f deg after 30 s; error %.2f deg\n",
                      (site == 0) ? "the lab" : "Cape Town", sqrt(start) / DEG, sqrt(mekf_heading_variance(&a)) / DEG,
                      err / DEG);
        assert_true(mekf_heading_variance(&a) >= (0.25 * start));
        assert_true(err <= (3.0 * sqrt(mekf_heading_variance(&a))));
    }
    {
        /* a bias prior of 50,000 nT: over the lab's horizontal field 2 rad, capped at the other axes'
         * sigma over the whole field (1.04 rad; the cap alone is 1 rad) */
        adcs_config_t cfg;
        world_t w;
        double k;
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 77U);
        w.sun_hidden = true;
        adcs_config_defaults(&cfg);
        cfg.estimator = ADCS_EST_MEKF;
        cfg.mekf.sigma_mag_bias0_nT = 50000.0;
        run_until_mekf_started(&w, &a, &cfg, 30);
        k = cfg.mekf.sigma_mag_bias0_nT / adcs_vec3_norm(w.mag_N_nT);
        assert_true(mekf_heading_variance(&a) >= (k * k));
        assert_true(mekf_heading_variance(&a) < (1.05 * k * k));
    }
}

/*
 * The MEKF through a magnetometer outage of 5 estimator steps, by day and at night: gravity (and by day
 * the Sun) still measure it at every step, so that no step counts as one without an attitude
 * measurement (the count that ends in SAFE), and it keeps its estimate; at night with the accelerometer
 * out as well, each of 3 estimator steps counts.
 */
static void test_mekf_through_a_magnetometer_outage(void **state)
{
    static adcs_t a;
    (void)state;
    for (int night = 0; night < 2; night++) {
        adcs_config_t cfg;
        world_t w;
        adcs_output_t out;
        int k;
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 78U);
        w.sun_hidden = (night == 1);
        adcs_config_defaults(&cfg);
        cfg.estimator = ADCS_EST_MEKF;
        run_until_mekf_started(&w, &a, &cfg, 40);
        for (k = 0; k < 50; k++) {
            out = loop_step_with(&w, &a, true, true, false, true);
            assert_int_equal(a.att_invalid_run, 0U);
        }
        assert_true(a.estimate_ok);
        assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < (20.0 * DEG));
        if (night == 1) {
            /* with gravity gone too nothing measures it: each estimator step counts */
            for (k = 0; k < 30; k++) {
                (void)loop_step_with(&w, &a, true, false, false, true);
            }
            assert_int_equal(a.att_invalid_run, 3U);
        }
    }
}

/*
 * Corners of the executive in the closed loop, each a branch no other test takes: POINT with the
 * CoM feed-forward off still points; SAFE with safe_recover_s = 0 ends only by command; POINT
 * without an estimate damps the rates instead, on the gyro (it damped the estimator's rate, held at
 * its last value while there was no estimate: nothing, or a constant push); the conventional EKF
 * through a gyro outage at its estimator steps; the SVD-aided EKF with the magnetometer out at its
 * steps.
 */
static void test_executive_corners(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_command_t c;
    adcs_output_t out;
    world_t w;
    int k;
    (void)state;

    /* the feed-forward off */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 51U);
    adcs_config_defaults(&cfg);
    cfg.com_feedforward = false;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    (void)loop_step(&w, &a, NULL);
    c = mode_cmd(ADCS_MODE_POINT, 1U);
    (void)loop_step(&w, &a, &c);
    c = target_cmd(10.0 * DEG, 0.0, 0.0, 2U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 600; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) < 1.0 * DEG);
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);

    /* SAFE that ends only by command */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 52U);
    adcs_config_defaults(&cfg);
    cfg.limits.safe_recover_s = 0.0;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    (void)loop_step(&w, &a, NULL);
    c = mode_cmd(ADCS_MODE_POINT, 1U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 30; k++) { /* the gyro out beyond safe_after_invalid_steps */
        out = loop_step_with(&w, &a, false, true, true, true);
    }
    assert_int_equal(out.mode, ADCS_MODE_SAFE);
    for (k = 0; k < 300; k++) { /* 30 s with every sensor back: still SAFE */
        out = loop_step(&w, &a, NULL);
    }
    assert_int_equal(out.mode, ADCS_MODE_SAFE);
    c = mode_cmd(ADCS_MODE_POINT, 2U);
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.mode, ADCS_MODE_POINT);

    /* POINT without an estimate: the rates damped */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 53U);
    w.plant.omega_BN_B_radps = adcs_vec3(0.0, 0.0, 0.02);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    (void)loop_step_with(&w, &a, true, true, false, false);
    c = mode_cmd(ADCS_MODE_POINT, 1U);
    {
        adcs_input_t in;
        sense(&w, &in);
        in.mag_valid = false;
        in.sun_valid = false;
        in.has_command = true;
        in.command = c;
        out = step_on(&w, &a, &in);
    }
    for (k = 0; k < 200; k++) {
        out = loop_step_with(&w, &a, true, true, false, false);
    }
    print_message("POINT without an estimate: |w| %.5f rad/s after 20 s (from 0.02)\n",
                  adcs_vec3_norm(w.plant.omega_BN_B_radps));
    assert_int_equal(out.mode, ADCS_MODE_POINT);
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) == 0U);
    assert_true(adcs_vec3_norm(w.plant.omega_BN_B_radps) < 0.004); /* damped (it was not: 0.026 after 30 s) */
    for (k = 0; k < 150; k++) { /* 30 estimator steps without a measurement: SAFE, still damping */
        out = loop_step_with(&w, &a, true, true, false, false);
    }
    assert_int_equal(out.mode, ADCS_MODE_SAFE);
    assert_true(adcs_vec3_norm(w.plant.omega_BN_B_radps) < 0.001);

    /* the conventional EKF through a 1.5-s gyro outage, the SVD-aided EKF through a magnetometer one */
    for (k = 0; k < 2; k++) {
        int j;
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 55U + (unsigned)k);
        adcs_config_defaults(&cfg);
        cfg.estimator = (k == 0) ? ADCS_EST_CONV_EKF : ADCS_EST_SVD_EKF;
        assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
        for (j = 0; j < 200; j++) {
            out = loop_step(&w, &a, NULL);
        }
        for (j = 0; j < 15; j++) {
            out = loop_step_with(&w, &a, k != 0, true, k == 0, true);
        }
        assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
        assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < 1.0 * DEG);
    }
}

/*
 * The estimator's corners in the closed loop: a date beyond the field model's years (2040: the IGRF
 * refuses it) gives no reference, so no estimate and SAFE after safe_after_invalid_estimates; an
 * estimator switch before the gyro-bias tracker has started; the conventional EKF with the
 * accelerometer out at its steps; the MEKF through a gyro gap inside an estimator interval, with the
 * magnetometer out, and with the accelerometer out, each keeping its estimate.
 */
static void test_estimator_corners(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_command_t c;
    adcs_output_t out;
    world_t w;
    int k;
    int j;
    (void)state;

    /* 2040: no field model */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 61U);
    w.t_s += 16.0 * 365.25 * 86400.0;
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    c = mode_cmd(ADCS_MODE_POINT, 1U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 200; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) == 0U);
    /* POINT without an estimate damps the rate on the gyro; with the gyro's sample invalid there is
     * no rate to damp: no torque */
    w.plant.omega_BN_B_radps = adcs_vec3(0.0, 0.0, 0.01);
    out = loop_step(&w, &a, NULL);
    assert_int_equal(out.mode, ADCS_MODE_POINT);
    assert_true(out.torque_B_Nm.v[2] < 0.0);
    out = loop_step_with(&w, &a, false, true, true, true);
    assert_int_equal(out.mode, ADCS_MODE_POINT);
    assert_true((out.health & ADCS_HEALTH_GYRO_OK) == 0U);
    assert_vec3_close(out.torque_B_Nm, adcs_vec3(0.0, 0.0, 0.0), 0.0);
    for (k = 0; k < 150; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_int_equal(out.mode, ADCS_MODE_SAFE);

    /* the clock re-based a day on (adcs_resync_time): the field is refreshed for the new day; and a
     * day on again past the model's last year (2030.0): the refresh fails, no reference, no estimate */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 67U);
    w.t_s = (2462501.0 - ADCS_JD_J2000) * 86400.0; /* 2029-12-30 12:00 UTC; the model ends at 2030.0 */
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 100; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
    for (j = 0; j < 2; j++) {
        double year_before = a.igrf_year;
        w.t_s += 86400.0;
        assert_status(adcs_resync_time(&a), ADCS_OK);
        for (k = 0; k < 100; k++) {
            out = loop_step(&w, &a, NULL);
        }
        if (j == 0) {
            assert_true(a.igrf_year > year_before); /* refreshed for 2029-12-31 */
            assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
        } else {
            assert_true(a.igrf_year < 0.0); /* 2030-01-01 12:00: beyond the model */
            assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) == 0U);
        }
    }

    /* at night, a Sun sensor that says valid (a lamp, a reflection): the model's Sun is below the
     * horizon, the sample is not used, and the estimate is the field's and gravity's */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 66U);
    w.t_s += 12.0 * 3600.0;
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 300; k++) {
        adcs_input_t in;
        sense(&w, &in);
        in.sun_valid = true;
        in.sun_B = adcs_vec3(0.0, 0.6, -0.8);
        in.sun_t_s = in.t_s;
        out = step_on(&w, &a, &in);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
    assert_true((out.health & ADCS_HEALTH_SUN_OK) != 0U); /* the sample is valid; the Sun is not up */
    assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < 1.0 * DEG); /* a bogus Sun used would not be */

    /* no field model (2040), so the gyro-bias tracker never starts: an estimator switch then resets
     * without a tracker to keep, and the executive goes on without an estimate */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 68U);
    w.t_s += 16.0 * 365.25 * 86400.0;
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 30; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_false(a.mekf.started);
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_ESTIMATOR;
    c.estimator = ADCS_EST_CONV_EKF;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) == 0U);
    /* a Sun sensor reporting the field's direction (a reflection, a swapped cable) with a noiseless
     * magnetometer whose bias is known (no bias to learn): the Wahba pair is parallel, the gate refuses
     * it and says so in health, the filter carries on by the gyro, and the next sound pair clears it */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 70U);
    adcs_config_defaults(&cfg);
    cfg.biaskf.p0_nT2 = 1e-6;
    cfg.biaskf.q_ub_nT2_per_s2 = 0.0;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 50; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & (ADCS_HEALTH_ESTIMATE_OK | ADCS_HEALTH_SUN_OK)) ==
                (ADCS_HEALTH_ESTIMATE_OK | ADCS_HEALTH_SUN_OK));
    assert_true((out.health & ADCS_HEALTH_SVD_DEGENERATE) == 0U);
    out = steps_with_the_sun_along_the_field(&w, &a, 20); /* two estimator intervals (1 s) of them */
    assert_true((out.health & ADCS_HEALTH_SVD_DEGENERATE) != 0U);
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
    for (k = 0; k < 10; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & ADCS_HEALTH_SVD_DEGENERATE) == 0U);
    /* the same Sun from the first step (as the noon Sun standing along a field that points north and
     * up): the estimator starts from the magnetometer and gravity, which the gate lets through, and
     * health still says the Sun's pair was refused; without that fallback nothing ever started */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 71U);
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    out = steps_with_the_sun_along_the_field(&w, &a, 30);
    assert_true((out.health & ADCS_HEALTH_SVD_DEGENERATE) != 0U);
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
    assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < 1.0 * DEG);
    /* and at a dip pole without the Sun (the field along gravity): the gate refuses the magnetometer's
     * and gravity's pair too, health says so, and no estimator starts (doc/validation.md) */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 72U);
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 30; k++) {
        adcs_input_t in;
        sense(&w, &in);
        in.mag_B_nT = adcs_vec3_scale(in.accel_B_mps2, -50000.0 / adcs_vec3_norm(in.accel_B_mps2));
        in.sun_valid = false;
        out = step_on(&w, &a, &in);
    }
    assert_true((out.health & ADCS_HEALTH_SVD_DEGENERATE) != 0U);
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) == 0U);

    /* the sample stamps: a NaN stamp, a refused stamp seen again, and two refused stamps of
     * different offsets (the resync's run starts again): each sample refused and counted, nothing
     * learnt, and the stream goes on */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 69U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 50; k++) {
        out = loop_step(&w, &a, NULL);
    }
    {
        const double offsets[4] = {NAN, 3600.0, 3600.0, 7200.0};
        uint32_t refused = out.counters.mag;
        for (k = 0; k < 4; k++) {
            adcs_input_t in;
            sense(&w, &in);
            in.mag_t_s = (k == 2) ? in.mag_t_s : (in.t_s + offsets[k]);
            if (k == 2) {
                in.mag_t_s = w.t_s - 0.1 + 3600.0; /* the same stamp as the one before */
            }
            out = step_on(&w, &a, &in);
        }
        assert_int_equal(out.counters.mag, refused + 4U);
        assert_int_equal(out.counters.stamp_resyncs, 0U);
        out = loop_step(&w, &a, NULL);
        assert_true((out.health & ADCS_HEALTH_MAG_OK) != 0U);
    }

    /* the MEKF at night with gravity gone and every magnetometer sample refused by its gate (20,000 nT
     * added): no Wahba solution to restart from, and the count of refused samples saturates at 255
     * (it does not wrap to 0, which would read as "accepted again") */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 70U);
    w.t_s += 12.0 * 3600.0;
    adcs_config_defaults(&cfg);
    cfg.estimator = ADCS_EST_MEKF;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 600; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true(a.mekf.started);
    for (k = 0; k < 2700; k++) {
        adcs_input_t in;
        sense(&w, &in);
        in.accel_valid = false;
        in.mag_B_nT.v[0] += 20000.0;
        out = step_on(&w, &a, &in);
    }
    assert_int_equal(a.mag_refused_run, 255U);
    /* the same jump with gravity there, so that a Wahba solution is: the lost filter restarts its
     * attitude from it after ADCS_MEKF_LOST_STEPS refused samples, and the run starts again */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 70U);
    w.t_s += 12.0 * 3600.0;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 600; k++) {
        out = loop_step(&w, &a, NULL);
    }
    {
        unsigned most = 0U;
        for (k = 0; k < 300; k++) {
            adcs_input_t in;
            sense(&w, &in);
            in.mag_B_nT.v[0] += 20000.0;
            out = step_on(&w, &a, &in);
            most = (a.mag_refused_run > most) ? a.mag_refused_run : most;
            assert_true(a.mag_refused_run < ADCS_MEKF_LOST_STEPS);
        }
        assert_int_equal(most, ADCS_MEKF_LOST_STEPS - 1U);
    }

    /* an estimator switch at the very start, before the tracker has anything */
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 62U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_ESTIMATOR;
    c.estimator = ADCS_EST_CONV_EKF;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    for (k = 0; k < 100; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);

    /* the conventional EKF (running from above) with the accelerometer out for 2.5 s */
    for (k = 0; k < 25; k++) {
        out = loop_step_with(&w, &a, true, false, true, true);
    }
    assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
    assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < 1.0 * DEG);

    /* the MEKF: a gyro gap of 3 steps inside an interval, the magnetometer out, the accelerometer out */
    for (j = 0; j < 3; j++) {
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 63U + (unsigned)j);
        adcs_config_defaults(&cfg);
        cfg.estimator = ADCS_EST_MEKF;
        assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
        for (k = 0; k < 300; k++) {
            out = loop_step(&w, &a, NULL);
        }
        assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
        for (k = 0; k < 25; k++) {
            if (j == 0) {
                out = loop_step_with(&w, &a, (k % 10) < 7, true, true, true); /* out for 3 of each 10 steps */
            } else if (j == 1) {
                out = loop_step_with(&w, &a, true, true, false, true);
            } else {
                out = loop_step_with(&w, &a, true, false, true, true);
            }
        }
        assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
        assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < 1.0 * DEG);
    }
}

/* STANDBY with the magnetometer's reading made to turn, or zero, through the calibration window:
 * the rest test refuses it and the bias is not taken (the accelerometer alone at rest does not
 * pass it) */
static void test_gyro_calibration_refused_when_the_field_moves(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    adcs_input_t in;
    adcs_output_t out;
    world_t w;
    int k;
    int j;
    (void)state;

    for (j = 0; j < 4; j++) {
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 71U + (unsigned)j);
        w.plant.p.rest_s = 1e12;
        adcs_config_defaults(&cfg);
        assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
        for (k = 0; k < 120; k++) {
            sense(&w, &in);
            if (j == 0) { /* turned 0.1 rad about z over the window */
                adcs_quat_t turn = adcs_quat_from_rotvec(adcs_vec3(0.0, 0.0, 1e-3 * (double)k));
                in.mag_B_nT = adcs_mat3_mul_vec(adcs_quat_to_dcm(turn), in.mag_B_nT);
            } else if ((j == 1) && (k < 5)) { /* zero at the window's start */
                in.mag_B_nT = adcs_vec3(0.0, 0.0, 0.0);
            } else if ((j == 2) && (k >= 95)) { /* zero at its end */
                in.accel_B_mps2 = adcs_vec3(0.0, 0.0, 0.0);
            } else {
                /* as sensed */
            }
            out = step_on(&w, &a, &in);
        }
        /* the control case (j = 3, the readings as sensed) is calibrated */
        assert_int_equal((out.health & ADCS_HEALTH_GYRO_CALIBRATED) != 0U, j == 3);
    }
}

/*
 * The bias is the gyro's: a new time base (adcs_resync_time) or a switch between the
 * Euler-angle EKFs re-initialises the attitude filters but keeps it; the MEKF, switched to
 * as the estimator, starts afresh.
 */
static void test_gyro_bias_kept_across_resets(void **state)
{
    static adcs_t a;
    const adcs_vec3_t bias = {{2e-4, -1.5e-4, 1e-4}};
    adcs_config_t cfg;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    adcs_vec3_t learnt;
    int k;
    (void)state;
    adcs_config_defaults(&cfg);
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 11U);
    w.gyro_bias_radps = bias;
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    c = mode_cmd(ADCS_MODE_POINT, 1U);
    out = loop_step(&w, &a, &c);
    for (k = 0; k < 900; k++) {
        out = loop_step(&w, &a, NULL);
    }
    learnt = out.gyro_bias_B_radps;
    assert_true(adcs_vec3_norm(adcs_vec3_sub(learnt, bias)) < 5e-5);
    /* a new time base: the attitude filters start again, the bias stays */
    assert_status(adcs_resync_time(&a), ADCS_OK);
    out = loop_step(&w, &a, NULL);
    assert_int_equal(out.counters.estimator_resets, 1U);
    assert_memory_equal(&out.gyro_bias_B_radps, &learnt, sizeof(learnt));
    /* the other Euler-angle EKF: the same */
    c.kind = ADCS_CMD_ESTIMATOR;
    c.id = 2U;
    c.estimator = ADCS_EST_CONV_EKF;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
    assert_int_equal(out.counters.estimator_resets, 2U);
    assert_memory_equal(&out.gyro_bias_B_radps, &learnt, sizeof(learnt));
    for (k = 0; k < 100; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true(adcs_vec3_norm(adcs_vec3_sub(out.gyro_bias_B_radps, bias)) < 5e-5);
    /* the MEKF as the estimator starts from zero bias */
    c.id = 3U;
    c.estimator = ADCS_EST_MEKF;
    out = loop_step(&w, &a, &c);
    assert_int_equal(out.counters.estimator_resets, 3U);
    assert_true(adcs_vec3_norm(out.gyro_bias_B_radps) == 0.0);
    /* a tracker whose state is no longer finite (a memory upset: its attitude, its bias or its
     * covariance) is not kept: at the switch it starts again from zero bias, and the estimate goes on */
    for (int which = 0; which < 3; which++) {
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 11U);
        w.gyro_bias_radps = bias;
        assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
        c = mode_cmd(ADCS_MODE_POINT, 1U);
        out = loop_step(&w, &a, &c);
        for (k = 0; k < 900; k++) {
            out = loop_step(&w, &a, NULL);
        }
        assert_true(adcs_vec3_norm(adcs_vec3_sub(out.gyro_bias_B_radps, bias)) < 5e-5);
        if (which == 0) {
            a.mekf.q_BN.q[1] = NAN;
        } else if (which == 1) {
            a.mekf.bias_gyro_radps.v[2] = INFINITY;
        } else {
            a.mekf.P_upper[ADCS_MEKF_NP - 1U] = NAN;
        }
        c.kind = ADCS_CMD_ESTIMATOR;
        c.id = 2U;
        c.estimator = ADCS_EST_CONV_EKF;
        out = loop_step(&w, &a, &c);
        assert_int_equal(out.last_cmd_result, ADCS_CMD_ACCEPTED);
        assert_true(adcs_vec3_norm(out.gyro_bias_B_radps) == 0.0);
        for (k = 0; k < 100; k++) {
            out = loop_step(&w, &a, NULL);
        }
        assert_true(adcs_array_isfinite(a.mekf.P_upper, ADCS_MEKF_NP));
        assert_true((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U);
        assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_BN) < 1.0 * DEG);
    }
}

/*
 * Night (the Sun sensor sees nothing for 10 minutes): the executive stays in POINT. For the
 * SVD-aided EKF the Wahba solution is the magnetometer's and gravity's; the magnetometer bias
 * is not measured against that attitude (it is made of the magnetometer itself) but by the
 * field's magnitude and its up component, which need none: it stays within 150 nT of the truth
 * and of its value at dusk. The MEKF takes gravity's direction in the Sun's place.
 */
static void fly_night(adcs_estimator_t est, double *worst_deg)
{
    static adcs_t a;
    adcs_config_t cfg;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    adcs_vec3_t bias_at_dusk;
    double worst = 0.0;
    int k;
    adcs_config_defaults(&cfg);
    cfg.estimator = est;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 12U);
    w.mag_bias_nT = adcs_vec3(2000.0, 3000.0, 1000.0);
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    c = target_cmd(10.0 * DEG, -10.0 * DEG, 20.0 * DEG, 1U);
    (void)loop_step(&w, &a, &c);
    c = mode_cmd(ADCS_MODE_POINT, 2U);
    out = loop_step(&w, &a, &c);
    for (k = 0; k < 1200; k++) {
        out = loop_step(&w, &a, NULL);
    }
    bias_at_dusk = out.mag_bias_B_nT;
    w.sun_hidden = true;
    for (k = 0; k < 6000; k++) {
        out = loop_step(&w, &a, NULL);
        worst = fmax(worst, adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) / DEG);
        assert_int_equal(out.mode, ADCS_MODE_POINT);
        assert_int_equal(out.health & ADCS_HEALTH_SUN_OK, 0U);
        if (est == ADCS_EST_SVD_EKF) {
            assert_int_equal(out.health & ADCS_HEALTH_SVD_DEGENERATE, 0U);
            for (size_t i = 0U; i < 3U; i++) {
                assert_true(fabs(out.mag_bias_B_nT.v[i] - w.mag_bias_nT.v[i]) < 150.0);
                assert_true(fabs(out.mag_bias_B_nT.v[i] - bias_at_dusk.v[i]) < 150.0);
            }
        }
    }
    assert_int_equal(out.counters.safe_entries, 0U);
    *worst_deg = worst;
}

static void test_night_magnetometer_and_gravity(void **state)
{
    double svd;
    double mekf;
    (void)state;
    fly_night(ADCS_EST_SVD_EKF, &svd);
    fly_night(ADCS_EST_MEKF, &mekf);
    print_message("10 minutes without the Sun: POINT throughout, pointing error <= %.2f deg (SVD-aided EKF), "
                  "%.2f deg (MEKF)\n", svd, mekf);
    assert_true(svd < 0.5);
    assert_true(mekf < 0.5);
}

/*
 * At night (the attitude from the magnetometer and gravity), an accelerometer reading 1.2 g for 3 s (the
 * table knocked, a loose mount) and turned 10 deg from the vertical: beyond the 5% of g within which
 * the executive takes it for gravity, it is not used, and the estimate stays with the truth. Taken, it
 * would turn the Wahba solution by up to its 10 deg.
 */
static void test_night_accelerometer_beyond_g_not_used(void **state)
{
    static adcs_t a;
    adcs_command_t c;
    adcs_output_t out;
    world_t w;
    adcs_quat_t turn;
    double worst = 0.0;
    int k;
    (void)state;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 81U);
    w.t_s += 12.0 * 3600.0; /* night at the lab */
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    c = mode_cmd(ADCS_MODE_POINT, 1U);
    out = loop_step(&w, &a, &c);
    for (k = 0; k < 300; k++) {
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & (ADCS_HEALTH_ESTIMATE_OK | ADCS_HEALTH_SUN_OK)) == ADCS_HEALTH_ESTIMATE_OK);
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 0.0, 0.0), 10.0 * DEG, &turn), ADCS_OK);
    for (k = 0; k < 30; k++) {
        adcs_input_t in;
        sense(&w, &in);
        in.accel_B_mps2 = adcs_vec3_scale(adcs_mat3_mul_vec(adcs_quat_to_dcm(turn), in.accel_B_mps2), 1.2);
        out = step_on(&w, &a, &in);
        worst = fmax(worst, adcs_quat_angle_between(w.plant.q_BN, out.q_BN));
    }
    for (k = 0; k < 20; k++) {
        out = loop_step(&w, &a, NULL);
        worst = fmax(worst, adcs_quat_angle_between(w.plant.q_BN, out.q_BN));
    }
    print_message("night, the accelerometer at 1.2 g and 10 deg off for 3 s: estimate within %.3f deg of the truth\n",
                  worst / DEG);
    assert_true(worst < 0.5 * DEG);
}

/*
 * Between estimator steps the attitude is carried with the gyro, by the trapezoid of the last two samples
 * less the bias: under a constant unknown torque of 0.05 N m (the table accelerating at 0.07 rad/s^2) in
 * STANDBY, each step's rotation of the estimate is the table's within 5e-5 rad (a rectangle rule would be
 * 3.5e-4 rad off, half the rate's change over the step); with a gyro bias of 1e-3 rad/s learnt, the bias is
 * taken off, not added (2e-4 rad a step off otherwise).
 */
static void test_gyro_carried_between_estimator_steps(void **state)
{
    static adcs_t a;
    adcs_output_t out;
    world_t w;
    adcs_quat_t est_prev;
    adcs_quat_t true_prev;
    bool est_step_prev = true;
    double worst = 0.0;
    int compared = 0;
    int k;
    (void)state;
    adcs_config_t cfg;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 83U);
    w.gyro_bias_radps = adcs_vec3(1e-3, -1e-3, 5e-4);
    adcs_config_defaults(&cfg);
    cfg.gyro_cal.duration_s = 0.0; /* no turn-on calibration: the bias is the tracker's, learnt in the loop */
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 1200; k++) { /* the bias learnt at rest, in STANDBY */
        out = loop_step(&w, &a, NULL);
    }
    assert_true((out.health & ADCS_HEALTH_GYRO_CALIBRATED) == 0U);
    assert_true(adcs_vec3_norm(adcs_vec3_sub(out.gyro_bias_B_radps, w.gyro_bias_radps)) < 5e-5);
    w.plant.p.disturbance_B_Nm = adcs_vec3(0.05, 0.0, 0.0);
    est_prev = out.q_BN;
    true_prev = w.plant.q_BN; /* (the output of a step is the attitude at its samples' time, before the advance) */
    for (k = 0; k < 30; k++) {
        adcs_quat_t q_true = w.plant.q_BN;
        out = loop_step(&w, &a, NULL);
        if (!out.estimated && !est_step_prev) {
            adcs_quat_t d_est = adcs_quat_error(out.q_BN, est_prev);
            adcs_quat_t d_true = adcs_quat_error(q_true, true_prev);
            worst = fmax(worst, adcs_quat_angle_between(d_est, d_true));
            compared++;
        }
        est_step_prev = out.estimated;
        est_prev = out.q_BN;
        true_prev = q_true;
    }
    print_message("accelerating at 0.07 rad/s^2 with a 1e-3 rad/s gyro bias: each step carried within %.1e rad (%d "
                  "steps)\n", worst, compared);
    assert_true(compared >= 20);
    assert_true(worst < 5e-5);
}

/*
 * The CoM estimator skips the intervals in which the set point accelerates: there the inertia's error (the
 * table's true J 5% above the flight software's here) would show as a gravity torque. On a table with no
 * offset, through a 20 deg slew and its settling, the estimate stays within 3 um of zero (seeds 85-87).
 */
static void test_com_estimate_not_fooled_by_a_slew(void **state)
{
    (void)state;
    for (unsigned int seed = 85U; seed < 88U; seed++) {
        static adcs_t a;
        adcs_command_t c;
        adcs_output_t out;
        world_t w;
        sim_plant_params_t pp;
        double worst_um = 0.0;
        int k;
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), seed);
        sim_plant_params_ideal(&pp, adcs_vec3(0.0, 0.0, 0.0));
        pp.gravity_torque = true;
        pp.J_B_kgm2 = adcs_mat3_scale(pp.J_B_kgm2, 1.05);
        assert_int_equal(sim_plant_init(&w.plant, &pp, adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0),
                                        500.0 * ADCS_RADPS_PER_RPM), 0);
        assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
        (void)loop_step(&w, &a, NULL);
        c = target_cmd(20.0 * DEG, 0.0, 0.0, 1U);
        (void)loop_step(&w, &a, &c);
        c = mode_cmd(ADCS_MODE_POINT, 2U);
        out = loop_step(&w, &a, &c);
        for (k = 0; k < 900; k++) {
            out = loop_step(&w, &a, NULL);
            if (k > 100) {
                worst_um = fmax(worst_um, adcs_vec3_norm(out.com_B_m) * 1e6);
            }
        }
        print_message("seed %u, a 20 deg slew with the true J 5%% above the flight one: CoM estimate within %.3f um of "
                      "zero\n", seed, worst_um);
        assert_true(adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) < 0.5 * DEG);
        assert_true(worst_um < 3.0); /* 1.4 um measured; 6.6 um when the accelerating intervals are not skipped */
    }
}

/* ---- the slew's set point ------------------------------------------------------------ */

/*
 * The trapezoidal profile, from the set point the executive reports each step (the
 * table at rest, level, sensors exact enough for the SVD-aided EKF): its rate never
 * exceeds the slew rate, its rate changes by at most the acceleration limit per step,
 * it stops on the target, and the slew takes the time the profile says. With the
 * limit 0, the paper's set point: constant rate to the target.
 */
static void slew_profile(double accel_degps2, double *t_done_s, double *max_rate_degps, double *max_jump_degps)
{
    static adcs_t a;
    adcs_config_t cfg;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    adcs_quat_t prev;
    double rate_prev = 0.0;
    int k;

    adcs_config_defaults(&cfg);
    cfg.slew_rate_radps = 2.0 * DEG;
    cfg.slew_accel_radps2 = accel_degps2 * DEG;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 11U);
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 20; k++) {
        (void)loop_step(&w, &a, NULL);
    }
    c = target_cmd(0.0, 0.0, 20.0 * DEG, 1U);
    (void)loop_step(&w, &a, &c);
    c = mode_cmd(ADCS_MODE_POINT, 2U);
    out = loop_step(&w, &a, &c);
    prev = out.q_cmd_RN;
    *t_done_s = -1.0;
    *max_rate_degps = 0.0;
    *max_jump_degps = 0.0;
    for (k = 1; k <= 400; k++) {
        double rate;
        out = loop_step(&w, &a, NULL);
        rate = (adcs_quat_angle_between(out.q_cmd_RN, prev) / DEG) / 0.1;
        *max_rate_degps = fmax(*max_rate_degps, rate);
        if (*t_done_s < 0.0) {
            *max_jump_degps = fmax(*max_jump_degps, fabs(rate - rate_prev));
        }
        if ((*t_done_s < 0.0) && (adcs_quat_angle_between(out.q_cmd_RN, out.q_target_RN) == 0.0)) {
            *t_done_s = 0.1 * (double)k;
        }
        rate_prev = rate;
        prev = out.q_cmd_RN;
    }
}

static void test_slew_profile(void **state)
{
    double t_done;
    double max_rate;
    double max_jump;
    (void)state;

    /* 0.5 deg/s^2 to 2 deg/s: 4 s up (4 deg), 6 s at 2 deg/s (12 deg), 4 s down (4 deg): 14 s for
     * 20 deg, within a few steps (the set point starts at the estimate, and steps are 0.1 s) */
    slew_profile(0.5, &t_done, &max_rate, &max_jump);
    print_message("profile: 20 deg in %.1f s, rate <= %.4f deg/s, rate steps <= %.4f deg/s\n", t_done, max_rate,
                  max_jump);
    /* the set point moves by its rate times the step's own dt, the difference of two J2000 times
     * near 8e8 s (resolution 1.2e-7 s): measured over the nominal 0.1 s, within 2e-6 of the rate */
    assert_true(max_rate <= 2.0 * (1.0 + 2e-6));
    assert_true(max_rate >= 1.99);
    /* a step's change of rate at most a dt (0.05 deg/s), and at the very end at most 2 a dt */
    assert_true(max_jump <= (2.0 * 0.05) + 1e-5);
    assert_true((t_done >= 13.5) && (t_done <= 14.3));
    /* the paper's set point: 2 deg/s from the first step, 10 s for 20 deg */
    slew_profile(0.0, &t_done, &max_rate, &max_jump);
    assert_true(max_rate <= 2.0 * (1.0 + 2e-6));
    assert_true(max_jump >= 1.99); /* it starts at full rate */
    assert_true((t_done >= 9.9) && (t_done <= 10.2));
}

/*
 * POINT again while the table still turns (RATE_DAMP for 1 s in the middle of a 3 deg/s slew to
 * 30/30 deg, whose tilt of 41.4 deg is 3.6 deg short of the bearing's limit): the set point starts
 * at the table's rate toward the target, so the table does not run past it. Started from rest
 * behind the turning table, it ran 3.6 deg past and touched down.
 */
static void test_point_again_while_turning(void **state)
{
    static adcs_t a;
    adcs_config_t cfg;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    double max_tilt = 0.0;
    double worst = 0.0;
    int k;
    (void)state;

    adcs_config_defaults(&cfg);
    cfg.slew_rate_radps = 3.0 * DEG;
    world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 17U);
    assert_status(adcs_init(&a, &cfg, NULL), ADCS_OK);
    for (k = 0; k < 20; k++) {
        (void)loop_step(&w, &a, NULL);
    }
    c = target_cmd(30.0 * DEG, 30.0 * DEG, 0.0, 1U);
    (void)loop_step(&w, &a, &c);
    c = mode_cmd(ADCS_MODE_POINT, 2U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 900; k++) {
        if ((k == 100) || (k == 110)) {
            c = mode_cmd((k == 100) ? ADCS_MODE_RATE_DAMP : ADCS_MODE_POINT, 3U + (uint32_t)k);
            out = loop_step(&w, &a, &c);
        } else {
            out = loop_step(&w, &a, NULL);
        }
        max_tilt = fmax(max_tilt, sim_plant_tilt_rad(&w.plant) / DEG);
        if (k >= 600) {
            worst = fmax(worst, adcs_quat_angle_between(w.plant.q_BN, out.q_target_RN) / DEG);
        }
    }
    print_message("POINT again while turning: tilt <= %.2f deg (target 41.41), then <= %.2f deg off\n", max_tilt,
                  worst);
    assert_false(w.plant.touched_down);
    assert_true(max_tilt < 41.41 + 1.0);
    assert_true(worst < 0.5);
}

/* ---- CoM estimation in the loop ------------------------------------------------------ */

static void test_com_estimated_in_the_loop(void **state)
{
    static adcs_t a;
    world_t w;
    adcs_command_t c;
    adcs_output_t out;
    const adcs_euler321_t targets[4] = {{15.0 * DEG, 0.0, 0.0}, {0.0, 15.0 * DEG, 0.0}, {-10.0 * DEG, -10.0 * DEG, 0.0},
                                        {0.0, 0.0, 0.0}};
    int k;
    (void)state;
    world_init(&w, adcs_vec3(28e-6, 22e-6, 17e-6), 9U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < 30; k++) {
        (void)loop_step(&w, &a, NULL);
    }
    c = mode_cmd(ADCS_MODE_POINT, 1U);
    (void)loop_step(&w, &a, &c);
    for (k = 0; k < 1600; k++) {
        if ((k % 400) == 0) {
            c = target_cmd(targets[k / 400].roll_rad, targets[k / 400].pitch_rad, targets[k / 400].yaw_rad,
                           (uint32_t)(10 + k));
            out = loop_step(&w, &a, &c);
        } else {
            out = loop_step(&w, &a, NULL);
        }
    }
    print_message("CoM in the loop (um): %.1f %.1f %.1f (truth 28 22 17); balance (mm): %.2f %.2f %.2f\n",
                  out.com_B_m.v[0] * 1e6, out.com_B_m.v[1] * 1e6, out.com_B_m.v[2] * 1e6, out.balance_mm.v[0],
                  out.balance_mm.v[1], out.balance_mm.v[2]);
    assert_close(out.com_B_m.v[0], 28e-6, 1e-6); /* each within 0.1 um measured */
    assert_close(out.com_B_m.v[1], 22e-6, 1e-6);
    assert_close(out.com_B_m.v[2], 17e-6, 1e-6); /* the vertical too, which the slews' tilts show */
    assert_close(out.balance_mm.v[0], -out.com_B_m.v[0] * 226.1 * 1000.0, 1e-9);
    /* holding the uncorrected offset loads the wheels (doc/paper.md): by now one is near its
     * limit and the executive went to SAFE, which is why the table must be balanced */
    assert_int_equal(out.mode, ADCS_MODE_SAFE);
    assert_int_equal(out.counters.safe_entries, 1U);
}

/* ---- garbage in, bounded torque out; determinism ---------------------------------- */

static double garbage(sim_rng_t *rng)
{
    double u = sim_rng_uniform(rng);
    double r;

    if (u < 0.1) {
        r = NAN;
    } else if (u < 0.2) {
        r = (u < 0.15) ? INFINITY : -INFINITY;
    } else if (u < 0.3) {
        r = sim_rng_range(rng, -1e300, 1e300);
    } else if (u < 0.35) {
        r = 4.9e-324;
    } else if (u < 0.4) {
        r = 0.0;
    } else {
        r = sim_rng_range(rng, -2.0, 2.0);
    }
    return r;
}

static void test_garbage_in_bounded_torque_out(void **state)
{
    static adcs_t a;
    sim_rng_t rng;
    double t = T0_S;
    int k;
    size_t i;
    (void)state;
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    sim_rng_seed(&rng, 99U);
    for (k = 0; k < 5000; k++) {
        adcs_input_t in;
        adcs_output_t out;
        adcs_status_t st;
        double *f = &in.gyro_B_radps.v[0];
        (void)memset(&in, 0, sizeof(in));
        t += (sim_rng_uniform(&rng) < 0.05) ? -1.0 : 0.1; /* time sometimes goes backwards */
        in.t_s = t;
        for (i = 0U; i < 3U; i++) {
            in.gyro_B_radps.v[i] = garbage(&rng);
            in.accel_B_mps2.v[i] = garbage(&rng) * 10.0;
            in.mag_B_nT.v[i] = garbage(&rng) * 40000.0;
            in.sun_B.v[i] = garbage(&rng);
            in.wheel_radps[i] = garbage(&rng) * 500.0;
        }
        in.gyro_t_s = in.accel_t_s = in.mag_t_s = in.sun_t_s = in.wheel_t_s = t;
        in.gyro_valid = in.accel_valid = in.mag_valid = in.sun_valid = in.wheel_valid = true;
        if ((k % 50) == 0) {
            in.has_command = true;
            in.command = (k % 100 == 0) ? mode_cmd(ADCS_MODE_POINT, (uint32_t)k) : target_cmd(garbage(&rng), garbage(&rng), 0.0, 1U);
        }
        (void)f;
        st = adcs_step(&a, &in, &out);
        if (st == ADCS_OK) {
            for (i = 0U; i < 3U; i++) {
                assert_true(isfinite(out.wheel_torque_Nm[i]));
                assert_true(fabs(out.wheel_torque_Nm[i]) <= 0.05 + 1e-15);
            }
            assert_true(adcs_array_isfinite(out.q_BN.q, 4U));
        } else {
            assert_true((st == ADCS_ERR_RANGE) || (st == ADCS_ERR_NANINF));
            t = a.t_last_s; /* resume from the last good time */
        }
    }
    /* and garbage inside a sound closed loop, where POINT flies with an estimate: one step in ten, one
     * sensor's sample (said valid) replaced by garbage; the torque stays bounded and finite, and most steps
     * are still POINT with an estimate (the refusals and the gates keep the loop) */
    {
        world_t w;
        adcs_command_t c;
        int pointing = 0;
        world_init(&w, adcs_vec3(0.0, 0.0, 0.0), 98U);
        assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
        c = mode_cmd(ADCS_MODE_POINT, 1U);
        (void)loop_step(&w, &a, &c);
        for (k = 0; k < 3000; k++) {
            adcs_input_t in;
            adcs_output_t out;
            sense(&w, &in);
            if (sim_rng_uniform(&rng) < 0.1) {
                int which = (int)(5.0 * sim_rng_uniform(&rng));
                adcs_vec3_t g = adcs_vec3(garbage(&rng), garbage(&rng), garbage(&rng));
                if (which == 0) {
                    in.gyro_B_radps = g;
                } else if (which == 1) {
                    in.accel_B_mps2 = adcs_vec3_scale(g, 10.0);
                } else if (which == 2) {
                    in.mag_B_nT = adcs_vec3_scale(g, 40000.0);
                } else if (which == 3) {
                    in.sun_B = g;
                } else {
                    in.wheel_radps[0] = g.v[0] * 500.0;
                }
            }
            out = step_on(&w, &a, &in);
            for (i = 0U; i < 3U; i++) {
                assert_true(isfinite(out.wheel_torque_Nm[i]));
                assert_true(fabs(out.wheel_torque_Nm[i]) <= 0.05 + 1e-15);
            }
            pointing += ((out.mode == ADCS_MODE_POINT) && ((out.health & ADCS_HEALTH_ESTIMATE_OK) != 0U)) ? 1 : 0;
        }
        print_message("garbage in one step in ten of a closed loop: %d of 3000 steps in POINT with an estimate, %u SAFE "
                      "entries\n", pointing, a.counters.safe_entries);
        assert_int_equal(pointing, 3000); /* 367 when a tachometer glitch tripped the wheel-speed SAFE rule */
        assert_int_equal(a.counters.safe_entries, 0U);
        assert_false(w.plant.touched_down);
    }
}

static void run_sequence(adcs_output_t *outs, int n)
{
    static adcs_t a;
    world_t w;
    adcs_command_t c;
    int k;

    world_init(&w, adcs_vec3(28e-6, 22e-6, 17e-6), 123U);
    assert_status(adcs_init(&a, NULL, NULL), ADCS_OK);
    for (k = 0; k < n; k++) {
        if (k == 20) {
            c = target_cmd(20.0 * DEG, -10.0 * DEG, 5.0 * DEG, 1U);
            outs[k] = loop_step(&w, &a, &c);
        } else if (k == 21) {
            c = mode_cmd(ADCS_MODE_POINT, 2U);
            outs[k] = loop_step(&w, &a, &c);
        } else {
            outs[k] = loop_step(&w, &a, NULL);
        }
    }
}

static void test_deterministic(void **state)
{
    static adcs_output_t first[300];
    static adcs_output_t second[300];
    (void)state;
    run_sequence(first, 300);
    run_sequence(second, 300);
    assert_memory_equal(first, second, sizeof(first));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_validation),
        cmocka_unit_test(test_every_bound_of_the_configuration_refused),
        cmocka_unit_test(test_init_inertia_and_its_own_configuration),
        cmocka_unit_test(test_config_field_names),
        cmocka_unit_test(test_time_rules),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_stamps_left_at_zero_say_so),
        cmocka_unit_test(test_tachometer_glitch_refused),
        cmocka_unit_test(test_input_validation),
        cmocka_unit_test(test_command_gate),
        cmocka_unit_test(test_command_gate_each_term),
        cmocka_unit_test(test_modes_and_transitions),
        cmocka_unit_test(test_every_transition),
        cmocka_unit_test(test_paper_maneuver_with_every_estimator),
        cmocka_unit_test(test_output_covariance_and_estimator_instants),
        cmocka_unit_test(test_gyro_bias_learnt_in_the_loop),
        cmocka_unit_test(test_gyro_turn_on_calibration),
        cmocka_unit_test(test_gyro_calibration_keeps_the_magnetometer_bias),
        cmocka_unit_test(test_bias_kf_not_taught_by_an_uncalibrated_gyro),
        cmocka_unit_test(test_balance_mode),
        cmocka_unit_test(test_balance_top_heavy_moves_the_vertical_first),
        cmocka_unit_test(test_balance_through_a_commanded_target),
        cmocka_unit_test(test_balance_to_its_tolerance),
        cmocka_unit_test(test_balance_fails_beyond_the_travel),
        cmocka_unit_test(test_mekf_without_references_and_through_a_gyro_outage),
        cmocka_unit_test(test_night_start_and_tracker),
        cmocka_unit_test(test_night_heading_sigma_at_rest),
        cmocka_unit_test(test_mekf_through_a_magnetometer_outage),
        cmocka_unit_test(test_executive_corners),
        cmocka_unit_test(test_estimator_corners),
        cmocka_unit_test(test_gyro_calibration_refused_when_the_field_moves),
        cmocka_unit_test(test_gyro_bias_kept_across_resets),
        cmocka_unit_test(test_night_magnetometer_and_gravity),
        cmocka_unit_test(test_night_accelerometer_beyond_g_not_used),
        cmocka_unit_test(test_gyro_carried_between_estimator_steps),
        cmocka_unit_test(test_com_estimate_not_fooled_by_a_slew),
        cmocka_unit_test(test_slew_profile),
        cmocka_unit_test(test_point_again_while_turning),
        cmocka_unit_test(test_com_estimated_in_the_loop),
        cmocka_unit_test(test_garbage_in_bounded_torque_out),
        cmocka_unit_test(test_deterministic),
    };

    return cmocka_run_group_tests_name("adcs", tests, NULL, NULL);
}
