/**
 * @file adcs_config.c
 * @brief The executive's configuration: the defaults, the field names for messages, and the
 *        validation of a whole configuration (the executive's own fields, then every module's
 *        by initialising it).
 */
#include "adcs_exec.h"
#include "adcs_kalman.h"

#include <math.h>

#include <string.h>

#define DEG (ADCS_PI / 180.0)

void adcs_config_defaults(adcs_config_t *config)
{
    if (config != NULL) {
        adcs_config_t *c = config; /* written in place: every field is set, nothing is read */
        (void)memset(c, 0, sizeof(*c));
        c->site.lat_rad = 41.1055 * DEG;
        c->site.lon_rad = 29.0235 * DEG;
        c->site.alt_m = 100.0;
        c->J_B_kgm2 = adcs_ekf_euler_config_default.J_B_kgm2;
        c->control_period_s = 0.1;
        c->estimator_period_s = 1.0;
        c->estimator = ADCS_EST_SVD_EKF;
        c->sigma_mag_dir_rad = 0.01;
        c->sigma_sun_dir_rad = 0.005;
        c->sigma_grav_dir_rad = 0.005;
        c->slew_rate_radps = 1.0 * DEG;
        c->slew_accel_radps2 = 0.5 * DEG;
        c->com_feedforward = true;
        c->disturbance_observer = true;
        c->earth_rate_radps = ADCS_EARTH_RATE_RADPS;
        c->gyro_cal.duration_s = 10.0;
        c->gyro_cal.rest_tol_rad = 0.03;
        c->balance.tilt_rad = 10.0 * DEG;
        c->balance.hold_s = 15.0;
        c->balance.roll_hold_s = 30.0;
        c->balance.tol_m = 0.2e-6;
        c->balance.masses_speed_mmps = 2.0;
        c->balance.settle_s = 2.0;
        c->balance.max_torque_fraction = 0.8;
        c->balance.max_error_rad = 20.0 * DEG;
        c->balance.max_moves = 20U;
        c->dob = adcs_dob_config_default;
        c->wahba = adcs_wahba_config_default;
        c->biaskf = adcs_biaskf_config_default;
        c->ekf_svd = adcs_ekf_svd_config_default;
        c->ekf_conv = adcs_ekf_conv_config_default;
        c->mekf = adcs_mekf_config_default;
        c->com = adcs_com_config_default;
        c->pd = adcs_pd_config_default;
        c->wheels = adcs_wheels_config_default;
        c->limits.gyro_max_radps = 5.0;
        c->limits.accel_max_mps2 = 50.0;
        c->limits.mag_max_nT = 100000.0;
        c->limits.sun_norm_tol = 0.1;
        c->limits.max_time_jump_s = 10.0;
        c->limits.safe_after_invalid_steps = 20U;
        c->limits.safe_after_invalid_estimates = 30U;
        c->limits.safe_wheel_fraction = 0.95;
        c->limits.max_slew_rate_radps = 5.0 * DEG;
        c->limits.max_target_tilt_rad = 42.0 * DEG;
        c->limits.max_sample_age_s = 1.0;
        c->limits.max_sample_lead_s = 0.1;
        c->limits.stamp_resync_samples = 5U;
        c->limits.safe_recover_s = 10.0;
        c->limits.safe_after_no_tach_s = 600.0;
        c->limits.masses_travel_mm = 1000.0;
    }
}

const char *adcs_config_field_name(adcs_config_field_t field)
{
    /* a switch, not a table of pointers: a pointer table is relocated data */
    const char *name;

    switch (field) {
    case ADCS_CFG_OK: name = "ok"; break;
    case ADCS_CFG_SITE: name = "site"; break;
    case ADCS_CFG_INERTIA: name = "J_B_kgm2"; break;
    case ADCS_CFG_CONTROL_PERIOD: name = "control_period_s"; break;
    case ADCS_CFG_ESTIMATOR_PERIOD: name = "estimator_period_s"; break;
    case ADCS_CFG_ESTIMATOR: name = "estimator"; break;
    case ADCS_CFG_SIGMA_DIRECTIONS: name = "sigma_*_dir_rad"; break;
    case ADCS_CFG_SLEW_RATE: name = "slew_rate_radps"; break;
    case ADCS_CFG_WAHBA: name = "wahba"; break;
    case ADCS_CFG_BIASKF: name = "biaskf"; break;
    case ADCS_CFG_EKF_SVD: name = "ekf_svd"; break;
    case ADCS_CFG_EKF_CONV: name = "ekf_conv"; break;
    case ADCS_CFG_MEKF: name = "mekf"; break;
    case ADCS_CFG_COM: name = "com"; break;
    case ADCS_CFG_PD: name = "pd"; break;
    case ADCS_CFG_WHEELS: name = "wheels"; break;
    case ADCS_CFG_LIMITS: name = "limits"; break;
    case ADCS_CFG_DOB: name = "dob"; break;
    case ADCS_CFG_EARTH_RATE: name = "earth_rate_radps"; break;
    case ADCS_CFG_GYRO_CAL: name = "gyro_cal"; break;
    case ADCS_CFG_BALANCE: name = "balance"; break;
    default: name = "unknown"; break;
    }
    return name;
}

/** The balancing's tunables (NaN fails every comparison). */
static bool balance_ok(const adcs_balance_config_t *b, const adcs_limits_t *l)
{
    return (b->tilt_rad > 0.0) && (b->tilt_rad <= l->max_target_tilt_rad) && (b->hold_s > 0.0) &&
           (b->hold_s <= 3600.0) && (b->roll_hold_s > 0.0) && (b->roll_hold_s <= 3600.0) && (b->tol_m > 0.0) &&
           (b->tol_m <= 1e-3) && (b->masses_speed_mmps > 0.0) && (b->masses_speed_mmps <= 1e3) &&
           (b->settle_s >= 0.0) && (b->settle_s <= 3600.0) && (b->max_torque_fraction > 0.0) &&
           (b->max_torque_fraction <= 1.0) && (b->max_error_rad > 0.0) && (b->max_error_rad <= ADCS_PI) &&
           (b->max_moves >= 1U);
}

/** Every real-valued limit finite (no array of them on the stack). */
static bool limits_finite(const adcs_limits_t *l)
{
    return adcs_isfinite(l->gyro_max_radps) && adcs_isfinite(l->accel_max_mps2) && adcs_isfinite(l->mag_max_nT) &&
           adcs_isfinite(l->sun_norm_tol) && adcs_isfinite(l->max_time_jump_s) &&
           adcs_isfinite(l->safe_wheel_fraction) && adcs_isfinite(l->max_slew_rate_radps) &&
           adcs_isfinite(l->max_target_tilt_rad) && adcs_isfinite(l->max_sample_age_s) &&
           adcs_isfinite(l->max_sample_lead_s) && adcs_isfinite(l->safe_recover_s) &&
           adcs_isfinite(l->safe_after_no_tach_s) && adcs_isfinite(l->masses_travel_mm);
}

/** The executive's own fields. */
static adcs_status_t check_own(const adcs_config_t *c, adcs_config_field_t *bad)
{
    adcs_status_t st = ADCS_OK;
    adcs_vec3_t r;
    const adcs_limits_t *l = &c->limits;

    if ((adcs_frames_geodetic_to_ecef(c->site, &r) != ADCS_OK) || !(fabs(c->site.lon_rad) <= (2.0 * ADCS_PI)) ||
        !(c->site.alt_m >= ADCS_SITE_ALT_MIN_M) || !(c->site.alt_m <= ADCS_SITE_ALT_MAX_M)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_SITE;
    } else if (!(c->control_period_s > 0.0) || !adcs_isfinite(c->control_period_s)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_CONTROL_PERIOD;
    } else if (!(c->estimator_period_s >= c->control_period_s) || !adcs_isfinite(c->estimator_period_s)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_ESTIMATOR_PERIOD;
    } else if ((c->estimator != ADCS_EST_SVD_EKF) && (c->estimator != ADCS_EST_CONV_EKF) &&
               (c->estimator != ADCS_EST_MEKF)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_ESTIMATOR;
    } else if (!(c->sigma_mag_dir_rad > 0.0) || !(c->sigma_sun_dir_rad > 0.0) || !(c->sigma_grav_dir_rad > 0.0) ||
               !adcs_isfinite(c->sigma_mag_dir_rad) || !adcs_isfinite(c->sigma_sun_dir_rad) ||
               !adcs_isfinite(c->sigma_grav_dir_rad)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_SIGMA_DIRECTIONS;
    } else if (!limits_finite(l) || !(l->masses_travel_mm > 0.0) || !(l->masses_travel_mm <= 1000.0) ||
               !(l->gyro_max_radps > 0.0) || !(l->accel_max_mps2 > 0.0) ||
               !(l->mag_max_nT > 0.0) || !(l->sun_norm_tol > 0.0) ||
               !(l->max_time_jump_s >= c->estimator_period_s) || !(l->safe_wheel_fraction > 0.0) ||
               !(l->safe_wheel_fraction <= 1.0) || !(l->max_slew_rate_radps > 0.0) ||
               !(l->max_target_tilt_rad > 0.0) || (l->safe_after_invalid_steps < 1U) ||
               (l->safe_after_invalid_estimates < 1U) || !(l->max_sample_age_s > 0.0) ||
               !(l->max_sample_lead_s >= 0.0) || (l->stamp_resync_samples < 2U) || !(l->safe_recover_s >= 0.0) ||
               !(l->safe_after_no_tach_s > 0.0)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_LIMITS;
    } else if (!(c->slew_rate_radps > 0.0) || !(c->slew_rate_radps <= l->max_slew_rate_radps) ||
               !(c->slew_accel_radps2 >= 0.0) || !adcs_isfinite(c->slew_accel_radps2)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_SLEW_RATE;
    } else if (!(c->gyro_cal.duration_s >= 0.0) || !(c->gyro_cal.duration_s <= 86400.0) ||
               !(c->gyro_cal.rest_tol_rad > 0.0) || !(c->gyro_cal.rest_tol_rad <= ADCS_PI)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_GYRO_CAL;
    } else if (!balance_ok(&c->balance, l)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_BALANCE;
    } else {
        /* valid */
    }
    return st;
}

/** Record the field of a failed module initialisation. */
static adcs_status_t noted(adcs_status_t st, adcs_config_field_t field, adcs_config_field_t *bad)
{
    if (st != ADCS_OK) {
        *bad = field;
    }
    return st;
}

/**
 * The estimation modules' configurations in c, validated by initialising them: into `into`'s own
 * modules, or (into NULL: validation only, no second state on the stack) each into a local of its
 * own type in a scope of its own, which the compiler may lay over the others'. The two EKFs are given
 * the executive's inertia, each from a copy of its own configuration (c is not written).
 */
static adcs_status_t init_estimation(const adcs_config_t *c, adcs_t *into, adcs_config_field_t *bad)
{
    adcs_status_t st = noted(adcs_wahba_check_config(&c->wahba), ADCS_CFG_WAHBA, bad);

    if (st == ADCS_OK) {
        adcs_biaskf_t t;
        st = noted(adcs_biaskf_init((into != NULL) ? &into->biaskf : &t, &c->biaskf), ADCS_CFG_BIASKF, bad);
    }
    if (st == ADCS_OK) {
        adcs_ekf_svd_t t;
        adcs_ekf_svd_config_t e;
        e = c->ekf_svd;
        e.core.J_B_kgm2 = c->J_B_kgm2;
        st = noted(adcs_ekf_svd_init((into != NULL) ? &into->ekf.svd : &t, &e), ADCS_CFG_EKF_SVD, bad);
    }
    if (st == ADCS_OK) {
        adcs_ekf_conv_t t;
        adcs_ekf_conv_config_t e;
        e = c->ekf_conv;
        e.core.J_B_kgm2 = c->J_B_kgm2;
        st = noted(adcs_ekf_conv_init((into != NULL) ? &into->ekf.conv : &t, &e), ADCS_CFG_EKF_CONV, bad);
    }
    if (st == ADCS_OK) {
        adcs_mekf_t t;
        st = noted(adcs_mekf_init((into != NULL) ? &into->mekf : &t, &c->mekf), ADCS_CFG_MEKF, bad);
    }
    if (st == ADCS_OK) {
        adcs_com_t t;
        st = noted(adcs_com_init((into != NULL) ? &into->com : &t, &c->com), ADCS_CFG_COM, bad);
    }
    if (st == ADCS_OK) {
        adcs_dob_t t;
        st = noted(adcs_dob_init((into != NULL) ? &into->dob : &t, &c->dob), ADCS_CFG_DOB, bad);
    }
    if ((st == ADCS_OK) && !((c->earth_rate_radps >= 0.0) && (c->earth_rate_radps < 1e-3))) {
        st = noted(adcs_isfinite(c->earth_rate_radps) ? ADCS_ERR_RANGE : ADCS_ERR_NANINF, ADCS_CFG_EARTH_RATE, bad);
    }
    return st;
}

/** The PD gains: finite and not negative. */
static bool pd_ok(const adcs_pd_config_t *pd)
{
    bool ok = adcs_vec3_isfinite(pd->kp_Nm_per_rad) && adcs_vec3_isfinite(pd->kd_Nms_per_rad);

    for (size_t i = 0U; i < 3U; i++) {
        ok = ok && (pd->kp_Nm_per_rad.v[i] >= 0.0) && (pd->kd_Nms_per_rad.v[i] >= 0.0);
    }
    return ok;
}

/** a = a^T within 1e-12 of its trace, element by element. */
static bool symmetric(adcs_mat3_t a)
{
    double tol = 1e-12 * fabs((a.m[0][0] + a.m[1][1]) + a.m[2][2]);

    return (fabs(a.m[0][1] - a.m[1][0]) <= tol) && (fabs(a.m[0][2] - a.m[2][0]) <= tol) &&
           (fabs(a.m[1][2] - a.m[2][1]) <= tol);
}

/** The executive's inertia: finite, positive definite and symmetric. */
static adcs_status_t inertia_check(const adcs_mat3_t *j)
{
    adcs_status_t st = ADCS_OK;
    double l[9];

    if (!adcs_mat3_isfinite(*j)) {
        st = ADCS_ERR_NANINF;
    } else if (adcs_kalman_cholesky(&j->m[0][0], 3U, l) != ADCS_OK) {
        st = ADCS_ERR_SINGULAR;
    } else if (!symmetric(*j)) {
        st = ADCS_ERR_RANGE; /* the factorisation reads one triangle: the other would be ignored */
    } else {
        /* valid */
    }
    return st;
}

/** Validate every module's configuration by initialising it (into `into`'s modules when not NULL). */
static adcs_status_t init_modules(const adcs_config_t *c, adcs_t *into, adcs_config_field_t *bad)
{
    adcs_status_t st = noted(inertia_check(&c->J_B_kgm2), ADCS_CFG_INERTIA, bad);

    if (st == ADCS_OK) {
        st = init_estimation(c, into, bad);
    }
    if (st == ADCS_OK) {
        st = noted(pd_ok(&c->pd) ? ADCS_OK : ADCS_ERR_RANGE, ADCS_CFG_PD, bad);
    }
    if (st == ADCS_OK) {
        adcs_wheels_t t;
        st = noted(adcs_wheels_init((into != NULL) ? &into->wheels : &t, &c->wheels), ADCS_CFG_WHEELS, bad);
    }
    return st;
}

adcs_status_t adcs_config_check(const adcs_config_t *config, adcs_t *into, adcs_config_field_t *bad)
{
    adcs_status_t st = check_own(config, bad);

    if (st == ADCS_OK) {
        st = init_modules(config, into, bad);
    }
    return st;
}
