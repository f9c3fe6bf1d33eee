/**
 * @file adcs.c
 * @brief The executive: adcs_init() and adcs_step() (see adcs.h).
 */
#include "adcs/adcs.h"

#include <math.h>
#include <string.h>

#define DEG (ADCS_PI / 180.0)
/** Sensor indices of adcs_t.t_sensor_s and of the validity array. */
#define S_GYRO 0U
#define S_ACCEL 1U
#define S_MAG 2U
#define S_SUN 3U
#define S_WHEEL 4U
#define N_SENSORS 5U
/** The IGRF field at the site is recomputed when the date moved by a day. */
#define IGRF_REFRESH_YEARS (1.0 / 365.25)

/* cppcheck-suppress misra-c2012-8.7 ; deviation D-02: public API */
void adcs_config_defaults(adcs_config_t *config)
{
    if (config != NULL) {
        adcs_config_t c;
        (void)memset(&c, 0, sizeof(c));
        c.site.lat_rad = 41.1055 * DEG;
        c.site.lon_rad = 29.0235 * DEG;
        c.site.alt_m = 100.0;
        c.J_B_kgm2 = adcs_ekf_euler_config_default.J_B_kgm2;
        c.control_period_s = 0.1;
        c.estimator_period_s = 1.0;
        c.estimator = ADCS_EST_SVD_EKF;
        c.sigma_mag_dir_rad = 0.01;
        c.sigma_sun_dir_rad = 0.005;
        c.sigma_grav_dir_rad = 0.002;
        c.slew_rate_radps = 1.0 * DEG;
        c.slew_accel_radps2 = 0.5 * DEG;
        c.com_feedforward = true;
        c.wahba = adcs_wahba_config_default;
        c.biaskf = adcs_biaskf_config_default;
        c.ekf_svd = adcs_ekf_svd_config_default;
        c.ekf_conv = adcs_ekf_conv_config_default;
        c.mekf = adcs_mekf_config_default;
        c.com = adcs_com_config_default;
        c.pd = adcs_pd_config_default;
        c.wheels = adcs_wheels_config_default;
        c.limits.gyro_max_radps = 5.0;
        c.limits.accel_max_mps2 = 50.0;
        c.limits.mag_max_nT = 100000.0;
        c.limits.sun_norm_tol = 0.1;
        c.limits.max_time_jump_s = 10.0;
        c.limits.safe_after_invalid_steps = 20U;
        c.limits.safe_after_invalid_estimates = 30U;
        c.limits.safe_wheel_fraction = 0.95;
        c.limits.max_slew_rate_radps = 5.0 * DEG;
        c.limits.max_target_tilt_rad = 42.0 * DEG;
        *config = c;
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
    default: name = "unknown"; break;
    }
    return name;
}

/** The executive's own fields. */
static adcs_status_t check_own(const adcs_config_t *c, adcs_config_field_t *bad)
{
    adcs_status_t st = ADCS_OK;
    adcs_vec3_t r;
    const adcs_limits_t *l = &c->limits;
    const double lim[8] = {l->gyro_max_radps, l->accel_max_mps2, l->mag_max_nT, l->sun_norm_tol,
                           l->max_time_jump_s, l->safe_wheel_fraction, l->max_slew_rate_radps,
                           l->max_target_tilt_rad};

    if (adcs_frames_geodetic_to_ecef(c->site, &r) != ADCS_OK) {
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
    } else if (!adcs_array_isfinite(lim, 8U) || !(l->gyro_max_radps > 0.0) || !(l->accel_max_mps2 > 0.0) ||
               !(l->mag_max_nT > 0.0) || !(l->sun_norm_tol > 0.0) ||
               !(l->max_time_jump_s >= c->estimator_period_s) || !(l->safe_wheel_fraction > 0.0) ||
               !(l->safe_wheel_fraction <= 1.0) || !(l->max_slew_rate_radps > 0.0) ||
               !(l->max_target_tilt_rad > 0.0) || (l->safe_after_invalid_steps < 1U) ||
               (l->safe_after_invalid_estimates < 1U)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_LIMITS;
    } else if (!(c->slew_rate_radps > 0.0) || !(c->slew_rate_radps <= l->max_slew_rate_radps) ||
               !(c->slew_accel_radps2 >= 0.0) || !adcs_isfinite(c->slew_accel_radps2)) {
        st = ADCS_ERR_RANGE;
        *bad = ADCS_CFG_SLEW_RATE;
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

/** The estimation modules' configurations, validated by initialising them into `next`. */
static adcs_status_t init_estimation(adcs_t *next, adcs_config_field_t *bad)
{
    adcs_wahba_result_t probe;
    const adcs_vec3_t b[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}};
    const double sig[2] = {1.0, 1.0};
    adcs_status_t st = noted(adcs_wahba_solve(&next->config.wahba, b, b, sig, 2U, &probe), ADCS_CFG_WAHBA, bad);

    if (st == ADCS_OK) {
        st = noted(adcs_biaskf_init(&next->biaskf, &next->config.biaskf), ADCS_CFG_BIASKF, bad);
    }
    if (st == ADCS_OK) {
        st = noted(adcs_ekf_svd_init(&next->ekf_svd, &next->config.ekf_svd), ADCS_CFG_EKF_SVD, bad);
    }
    if (st == ADCS_OK) {
        st = noted(adcs_ekf_conv_init(&next->ekf_conv, &next->config.ekf_conv), ADCS_CFG_EKF_CONV, bad);
    }
    if (st == ADCS_OK) {
        st = noted(adcs_mekf_init(&next->mekf, &next->config.mekf), ADCS_CFG_MEKF, bad);
    }
    if (st == ADCS_OK) {
        st = noted(adcs_com_init(&next->com, &next->config.com), ADCS_CFG_COM, bad);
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

/** Validate every module's configuration by initialising it into `next`. */
static adcs_status_t init_modules(adcs_t *next, adcs_config_field_t *bad)
{
    adcs_status_t st = ADCS_OK;
    double l[9];

    if (!adcs_mat3_isfinite(next->config.J_B_kgm2) ||
        (adcs_matn_cholesky(&next->config.J_B_kgm2.m[0][0], 3U, l) != ADCS_OK)) {
        st = ADCS_ERR_SINGULAR;
        *bad = ADCS_CFG_INERTIA;
    }
    /* the one inertia into the estimators */
    next->config.ekf_svd.core.J_B_kgm2 = next->config.J_B_kgm2;
    next->config.ekf_conv.core.J_B_kgm2 = next->config.J_B_kgm2;
    if (st == ADCS_OK) {
        st = init_estimation(next, bad);
    }
    if (st == ADCS_OK) {
        st = noted(pd_ok(&next->config.pd) ? ADCS_OK : ADCS_ERR_RANGE, ADCS_CFG_PD, bad);
    }
    if (st == ADCS_OK) {
        st = noted(adcs_wheels_init(&next->wheels, &next->config.wheels), ADCS_CFG_WHEELS, bad);
    }
    return st;
}

adcs_status_t adcs_init(adcs_t *self, const adcs_config_t *config, adcs_config_field_t *bad_field)
{
    adcs_config_field_t bad = ADCS_CFG_OK;
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        /* build the new state beside the old one: nothing changes on failure */
        adcs_t next;
        (void)memset(&next, 0, sizeof(next));
        if (config != NULL) {
            next.config = *config;
        } else {
            adcs_config_defaults(&next.config);
        }
        st = check_own(&next.config, &bad);
        if (st == ADCS_OK) {
            st = init_modules(&next, &bad);
        }
        if (st == ADCS_OK) {
            next.ready = true;
            next.mode = ADCS_MODE_STANDBY;
            next.estimator = next.config.estimator;
            next.slew_rate_radps = next.config.slew_rate_radps;
            next.q_target_RN = adcs_quat_identity();
            next.q_cmd_RN = adcs_quat_identity();
            next.q_est_BN = adcs_quat_identity();
            next.dq_gyro = adcs_quat_identity();
            next.igrf_year = -1.0;
            next.last_cmd_result = ADCS_CMD_ACCEPTED;
            *self = next;
        }
    }
    if (bad_field != NULL) {
        *bad_field = bad;
    }
    return st;
}

/* ---- one step ---------------------------------------------------------------------- */

static bool all_within(adcs_vec3_t v, double max_abs)
{
    return adcs_vec3_isfinite(v) && (fabs(v.v[0]) <= max_abs) && (fabs(v.v[1]) <= max_abs) &&
           (fabs(v.v[2]) <= max_abs);
}

/** Validate the samples; count the rejected ones; remember the accepted times and wheel speeds. */
static void validate_inputs(adcs_t *s, const adcs_input_t *in, bool *valid)
{
    const adcs_limits_t *l = &s->config.limits;
    const bool flags[N_SENSORS] = {in->gyro_valid, in->accel_valid, in->mag_valid, in->sun_valid, in->wheel_valid};
    const double times[N_SENSORS] = {in->gyro_t_s, in->accel_t_s, in->mag_t_s, in->sun_t_s, in->wheel_t_s};
    uint32_t *count[N_SENSORS] = {&s->counters.gyro, &s->counters.accel, &s->counters.mag, &s->counters.sun,
                                  &s->counters.wheel};
    bool range[N_SENSORS];
    double wheel_max = 1.5 * s->config.wheels.max_speed_radps;

    range[S_GYRO] = all_within(in->gyro_B_radps, l->gyro_max_radps);
    range[S_ACCEL] = all_within(in->accel_B_mps2, l->accel_max_mps2);
    range[S_MAG] = all_within(in->mag_B_nT, l->mag_max_nT);
    range[S_SUN] = adcs_vec3_isfinite(in->sun_B) && (fabs(adcs_vec3_norm(in->sun_B) - 1.0) <= l->sun_norm_tol);
    range[S_WHEEL] = adcs_array_isfinite(in->wheel_radps, s->wheels.config.n);
    for (size_t i = 0U; range[S_WHEEL] && (i < s->wheels.config.n); i++) {
        range[S_WHEEL] = fabs(in->wheel_radps[i]) <= wheel_max;
    }
    for (size_t k = 0U; k < N_SENSORS; k++) {
        bool fresh = adcs_isfinite(times[k]) && (!s->have_time || (times[k] > s->t_sensor_s[k]));
        valid[k] = flags[k] && range[k] && fresh;
        if (flags[k] && !valid[k]) {
            (*count[k])++;
        }
        if (valid[k]) {
            s->t_sensor_s[k] = times[k];
        }
    }
    if (valid[S_WHEEL]) {
        (void)memcpy(s->wheel_radps, in->wheel_radps, sizeof(s->wheel_radps));
    }
}

/** Tilt of an attitude from the vertical: the angle between body z and N z. */
static double tilt_of(adcs_quat_t q)
{
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_mat3_t a = adcs_quat_to_dcm(q);

    return acos(fmax(-1.0, fmin(1.0, a.m[2][2])));
}

/**
 * Re-initialise the estimators (SAFE entry, estimator switch, a new time base). Beside an
 * Euler-angle EKF the gyro-bias tracker keeps its bias while its state is finite: a fault of
 * the executive does not change the gyro's bias. Its attitude restarts from the next
 * measurement (dq_gyro_ok is down until then).
 */
static void reset_estimators(adcs_t *s)
{
    bool keep_tracker = (s->estimator != ADCS_EST_MEKF) && s->mekf.started &&
                        adcs_array_isfinite(s->mekf.q_BN.q, 4U) && adcs_vec3_isfinite(s->mekf.bias_gyro_radps) &&
                        adcs_array_isfinite(s->mekf.P, ADCS_MEKF_NX * ADCS_MEKF_NX);

    /* the configurations were validated by adcs_init */
    (void)adcs_ekf_svd_init(&s->ekf_svd, &s->config.ekf_svd);
    (void)adcs_ekf_conv_init(&s->ekf_conv, &s->config.ekf_conv);
    if (!keep_tracker) {
        (void)adcs_mekf_init(&s->mekf, &s->config.mekf);
    }
    s->dq_gyro_ok = false;
    s->estimate_ok = false;
    s->counters.estimator_resets++;
    s->att_invalid_run = 0U;
}

/** The unit eigenaxis from the set point to a target, in set-point components (zero when they coincide). */
static adcs_vec3_t slew_axis(adcs_quat_t q_target_RN, adcs_quat_t q_cmd_RN)
{
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t axis = adcs_vec3(0.0, 0.0, 0.0);
    double angle = 0.0;

    if (adcs_quat_to_axis_angle(adcs_quat_error(q_target_RN, q_cmd_RN), &axis, &angle) != ADCS_OK) {
        axis = adcs_vec3(0.0, 0.0, 0.0);
    }
    return axis;
}

/** A target attitude: within the table's tilt limit? */
static adcs_cmd_result_t set_target(adcs_t *s, adcs_quat_t q)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if (!(tilt_of(q) <= s->config.limits.max_target_tilt_rad)) {
        r = ADCS_CMD_REJ_TILT;
    } else {
        /* a new target mid-slew: the set point keeps the part of its rate that points to it */
        double along = adcs_vec3_dot(slew_axis(s->q_target_RN, s->q_cmd_RN), slew_axis(q, s->q_cmd_RN));
        s->slew_w_radps = fmax(0.0, s->slew_w_radps * along);
        s->q_target_RN = q;
    }
    return r;
}

static adcs_cmd_result_t gate_mode(adcs_t *s, adcs_mode_t mode)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if ((mode != ADCS_MODE_STANDBY) && (mode != ADCS_MODE_RATE_DAMP) && (mode != ADCS_MODE_POINT)) {
        r = ADCS_CMD_REJ_MODE; /* SAFE is the executive's to enter */
    } else {
        if ((mode == ADCS_MODE_POINT) && (s->mode != ADCS_MODE_POINT)) {
            /* the slew starts where the table is, at its rate toward the target (from rest if it
             * turns away): a set point started at rest behind a turning table would let it run past */
            s->q_cmd_RN = s->q_est_BN;
            s->slew_w_radps = fmin(s->slew_rate_radps,
                                   fmax(0.0, adcs_vec3_dot(slew_axis(s->q_target_RN, s->q_cmd_RN), s->omega_est_B)));
        }
        s->mode = mode;
    }
    return r;
}

static adcs_cmd_result_t gate_quat(adcs_t *s, adcs_quat_t q_target)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;
    adcs_quat_t q;

    if (!adcs_array_isfinite(q_target.q, 4U)) {
        r = ADCS_CMD_REJ_NANINF;
    } else if (!(fabs(adcs_quat_norm(q_target) - 1.0) <= 1e-6) || (adcs_quat_normalise(q_target, &q) != ADCS_OK)) {
        r = ADCS_CMD_REJ_QUAT_NORM;
    } else {
        r = set_target(s, q);
    }
    return r;
}

static adcs_cmd_result_t gate_euler(adcs_t *s, adcs_euler321_t e)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if (!adcs_isfinite(e.roll_rad) || !adcs_isfinite(e.pitch_rad) || !adcs_isfinite(e.yaw_rad)) {
        r = ADCS_CMD_REJ_NANINF;
    } else if (!(fabs(e.roll_rad) <= ADCS_PI) || !(fabs(e.pitch_rad) <= (0.5 * ADCS_PI)) ||
               !(fabs(e.yaw_rad) <= ADCS_PI)) {
        r = ADCS_CMD_REJ_EULER_RANGE;
    } else {
        r = set_target(s, adcs_euler321_to_quat(e));
    }
    return r;
}

static adcs_cmd_result_t gate_slew(adcs_t *s, double rate)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if (!adcs_isfinite(rate)) {
        r = ADCS_CMD_REJ_NANINF;
    } else if (!(rate > 0.0) || !(rate <= s->config.limits.max_slew_rate_radps)) {
        r = ADCS_CMD_REJ_SLEW_RANGE;
    } else {
        s->slew_rate_radps = rate;
    }
    return r;
}

static adcs_cmd_result_t gate_estimator(adcs_t *s, adcs_estimator_t e)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if ((e != ADCS_EST_SVD_EKF) && (e != ADCS_EST_CONV_EKF) && (e != ADCS_EST_MEKF)) {
        r = ADCS_CMD_REJ_ESTIMATOR;
    } else {
        s->estimator = e;
        reset_estimators(s);
    }
    return r;
}

static adcs_cmd_result_t gate_masses(adcs_t *s, adcs_vec3_t d_mm)
{
    adcs_status_t st = adcs_com_masses_moved(&s->com, d_mm);
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if (st == ADCS_ERR_NANINF) {
        r = ADCS_CMD_REJ_NANINF;
    } else if (st != ADCS_OK) {
        r = ADCS_CMD_REJ_MASSES_RANGE;
    } else {
        /* applied */
    }
    return r;
}

/** The command gate: check, then apply; a rejected command changes nothing but the counters. */
static void gate(adcs_t *s, const adcs_command_t *c)
{
    adcs_cmd_result_t r;

    switch (c->kind) {
    case ADCS_CMD_SET_MODE:
        r = gate_mode(s, c->mode);
        break;
    case ADCS_CMD_TARGET_QUAT:
        r = gate_quat(s, c->q_target_RN);
        break;
    case ADCS_CMD_TARGET_EULER:
        r = gate_euler(s, c->euler_target);
        break;
    case ADCS_CMD_SLEW_RATE:
        r = gate_slew(s, c->slew_rate_radps);
        break;
    case ADCS_CMD_ESTIMATOR:
        r = gate_estimator(s, c->estimator);
        break;
    case ADCS_CMD_MASSES_MOVED:
        r = gate_masses(s, c->masses_moved_mm);
        break;
    default:
        r = ADCS_CMD_REJ_KIND;
        break;
    }
    if (r == ADCS_CMD_ACCEPTED) {
        s->counters.accepted++;
    } else {
        s->counters.commands++;
    }
    s->last_cmd_id = c->id;
    s->last_cmd_result = r;
}

/** The reference vectors at time t: the IGRF field at the site (cached by day) and the Sun. */
static bool references(adcs_t *s, double t_s, adcs_vec3_t *sun_N, bool *sun_up)
{
    double jd = ADCS_JD_J2000 + (t_s / ADCS_SECONDS_PER_DAY);
    double year = 0.0;
    bool ok = (adcs_time_decimal_year(jd, &year) == ADCS_OK);
    adcs_sun_site_t sun;

    if (ok && (!(s->igrf_year > 0.0) || (fabs(year - s->igrf_year) > IGRF_REFRESH_YEARS))) {
        /* once a day; the coefficients are not kept */
        ok = (adcs_igrf_geodetic_at(year, s->config.site, &s->mag_N_nT) == ADCS_OK);
        s->igrf_year = ok ? year : -1.0;
    }
    ok = ok && (s->igrf_year > 0.0);
    ok = ok && (adcs_sun_site(jd, s->config.site, &sun) == ADCS_OK);
    if (ok) {
        *sun_N = sun.u_NED;
        *sun_up = !sun.below_horizon;
    }
    return ok;
}

/**
 * Gravity's direction: the accelerometer's specific force, which points up (N (0, 0, -1)),
 * as a unit vector in the body. Refused while it is more than 5% off 1 g (the table
 * accelerating) or the accelerometer is invalid.
 */
static bool gravity_up(const adcs_t *s, const adcs_input_t *in, const bool *valid, adcs_vec3_t *up_B)
{
    double f = adcs_vec3_norm(in->accel_B_mps2);
    bool ok = valid[S_ACCEL] && (fabs(f - s->config.com.g_mps2) < (0.05 * s->config.com.g_mps2));

    if (ok) {
        *up_B = adcs_vec3_scale(in->accel_B_mps2, 1.0 / f);
    }
    return ok;
}

/**
 * A Wahba solution of the magnetometer or the Sun (first) and gravity (second), whose
 * directions have the noise sig_first_rad and sigma_grav_dir_rad.
 */
static bool with_gravity(const adcs_t *s, adcs_vec3_t first_B, adcs_vec3_t first_N, double sig_first_rad,
                         adcs_vec3_t up_B, adcs_wahba_result_t *w)
{
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    const adcs_vec3_t b[2] = {first_B, up_B};
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    const adcs_vec3_t r[2] = {first_N, adcs_vec3(0.0, 0.0, -1.0)};
    const double sig[2] = {sig_first_rad, s->config.sigma_grav_dir_rad};

    return adcs_wahba_solve(&s->config.wahba, b, r, sig, 2U, w) == ADCS_OK;
}

/** The SVD-aided or conventional EKF's step; the estimate out of it. */
static bool run_euler_filter(adcs_t *s, const adcs_input_t *in, const bool *valid, const adcs_wahba_result_t *svd,
                             const adcs_vec3_t *gyro, adcs_vec3_t torque, adcs_vec3_t h_w, double dt)
{
    adcs_ekf_euler_t *core;
    bool measured;

    if (s->estimator == ADCS_EST_SVD_EKF) {
        if (s->ekf_svd.core.started) {
            (void)adcs_ekf_svd_predict(&s->ekf_svd, torque, h_w, dt);
        }
        (void)adcs_ekf_svd_update(&s->ekf_svd, svd, gyro, NULL);
        core = &s->ekf_svd.core;
        measured = (svd != NULL);
    } else {
        const adcs_vec3_t *acc = valid[S_ACCEL] ? &in->accel_B_mps2 : NULL;
        if (s->ekf_conv.core.started) {
            (void)adcs_ekf_conv_predict(&s->ekf_conv, torque, h_w, dt);
        }
        (void)adcs_ekf_conv_update(&s->ekf_conv, acc, gyro, torque, h_w, NULL);
        core = &s->ekf_conv.core;
        measured = (acc != NULL);
    }
    if (core->started && adcs_array_isfinite(core->x, 6U)) {
        adcs_euler321_t e;
        e.roll_rad = core->x[0];
        e.pitch_rad = core->x[1];
        e.yaw_rad = core->x[2];
        s->q_est_BN = adcs_euler321_to_quat(e);
        s->omega_est_B = adcs_vec3(core->x[3], core->x[4], core->x[5]);
        s->estimate_ok = true;
    } else {
        s->estimate_ok = false;
    }
    return measured;
}

/**
 * The MEKF's propagation over the estimator interval, with the interval's mean raw gyro rate
 * (the rotation the control-rate integration of every sample found, over dt: one sample held
 * for the whole interval would turn the table's angular acceleration into a false gyro bias);
 * without the gyro throughout, the last rate estimate is held.
 */
static void mekf_predict(adcs_t *s, const bool *valid, double dt)
{
    if (valid[S_GYRO] && s->dq_gyro_ok) {
        (void)adcs_mekf_predict(&s->mekf, adcs_vec3_scale(adcs_quat_to_rotvec(s->dq_gyro), 1.0 / dt), dt);
    } else {
        (void)adcs_mekf_predict(&s->mekf, adcs_vec3_add(s->omega_est_B, s->mekf.bias_gyro_radps), dt);
    }
}

/** The MEKF's step. */
static bool run_mekf(adcs_t *s, const adcs_input_t *in, const bool *valid, const adcs_wahba_result_t *svd,
                     adcs_vec3_t sun_N, bool sun_usable, const adcs_vec3_t *up_B, double dt)
{
    bool measured = false;
    bool ok;

    if (!s->mekf.started) {
        if (svd != NULL) {
            (void)adcs_mekf_start(&s->mekf, svd->q_BN, svd->P_B_rad2);
            measured = true;
        }
    } else {
        mekf_predict(s, valid, dt);
        if (valid[S_MAG]) {
            (void)adcs_mekf_update_mag(&s->mekf, in->mag_B_nT, s->mag_N_nT, &ok);
            measured = true;
        }
        if (sun_usable) {
            (void)adcs_mekf_update_sun(&s->mekf, in->sun_B, sun_N, &ok);
            measured = true;
        }
        if (up_B != NULL) {
            /* gravity: roll and pitch that the magnetometer's bias does not enter, and at night (the
             * magnetometer alone leaves the rotation about the field free) the second vector */
            (void)adcs_mekf_update_gravity(&s->mekf, *up_B, s->config.sigma_grav_dir_rad, &ok);
            measured = true;
        }
    }
    if (s->mekf.started && adcs_array_isfinite(s->mekf.q_BN.q, 4U)) {
        s->q_est_BN = s->mekf.q_BN;
        if (valid[S_GYRO]) {
            s->omega_est_B = adcs_vec3_sub(in->gyro_B_radps, s->mekf.bias_gyro_radps);
        }
        s->estimate_ok = true;
    } else {
        s->estimate_ok = false;
    }
    return measured;
}

/**
 * Beside the Euler-angle EKFs, which have no gyro-bias state, the MEKF tracks the gyro bias:
 * propagated with the gyro, measured by the calibration attitude (the Sun and gravity, which
 * the magnetometer and its bias, still being learnt, do not enter). Without the gyro through
 * the interval it is not propagated (the held rate would be learnt as a bias): its attitude
 * restarts from the next measurement and the bias is kept.
 */
static void track_gyro_bias(adcs_t *s, const bool *valid, const adcs_wahba_result_t *cal, double dt)
{
    bool ok;

    if (!s->mekf.started) {
        if (cal != NULL) {
            (void)adcs_mekf_start(&s->mekf, cal->q_BN, cal->P_B_rad2);
        }
    } else if (valid[S_GYRO] && s->dq_gyro_ok) {
        mekf_predict(s, valid, dt);
        if (cal != NULL) {
            (void)adcs_mekf_update_attitude(&s->mekf, cal->q_BN, cal->P_B_rad2, &ok);
        }
    } else if (cal != NULL) {
        (void)adcs_mekf_restart_attitude(&s->mekf, cal->q_BN, cal->P_B_rad2);
    } else {
        /* the attitude reference waits for a measurement */
    }
}

/** The gyro bias estimate in use [rad/s]: the MEKF's (as the estimator or beside the Euler-angle EKFs), else zero. */
static adcs_vec3_t gyro_bias(const adcs_t *s)
{
    return s->mekf.started ? s->mekf.bias_gyro_radps : adcs_vec3(0.0, 0.0, 0.0);
}

/**
 * The magnetometer bias KF's step, and the measurement corrected by it into *mag: measured
 * against the calibration attitude when there is one; else, while the Sun is seen, against
 * the filter's estimate (the paper's scheme); else held.
 */
static void mag_bias_step(adcs_t *s, const adcs_input_t *in, bool sun_usable, const adcs_wahba_result_t *cal,
                          double dt, adcs_vec3_t *mag)
{
    if (cal != NULL) {
        (void)adcs_biaskf_update(&s->biaskf, in->mag_B_nT, adcs_mat3_mul_vec(cal->A_BN, s->mag_N_nT), dt);
    } else if (s->estimate_ok && sun_usable) {
        /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
        adcs_vec3_t model = adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN), s->mag_N_nT);
        (void)adcs_biaskf_update(&s->biaskf, in->mag_B_nT, model, dt);
    } else {
        /* no attitude yet, or one made of the magnetometer and gravity alone (no Sun),
         * against which the bias would wander unobserved: the bias waits */
    }
    (void)adcs_biaskf_correct(&s->biaskf, in->mag_B_nT, mag);
}

/**
 * The attitude measurement, a Wahba solution: the corrected magnetometer and the Sun (the
 * paper's pair; sun_N NULL when the Sun is not usable), else the magnetometer and gravity
 * (up_B NULL without it). Sets svd_degenerate when the gate refused the pair.
 */
static bool attitude_measurement(adcs_t *s, const adcs_input_t *in, adcs_vec3_t mag, const adcs_vec3_t *sun_N,
                                 const adcs_vec3_t *up_B, adcs_wahba_result_t *svd)
{
    bool have = false;

    if (sun_N != NULL) {
        /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
        const adcs_vec3_t b[2] = {mag, in->sun_B};
        /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
        const adcs_vec3_t r[2] = {s->mag_N_nT, *sun_N};
        const double sig[2] = {s->config.sigma_mag_dir_rad, s->config.sigma_sun_dir_rad};
        adcs_status_t st = adcs_wahba_solve(&s->config.wahba, b, r, sig, 2U, svd);
        have = (st == ADCS_OK);
        s->svd_degenerate = (st == ADCS_ERR_DEGENERATE);
    } else if (up_B != NULL) {
        /* without the Sun (night, an outage) */
        have = with_gravity(s, mag, s->mag_N_nT, s->config.sigma_mag_dir_rad, *up_B, svd);
        s->svd_degenerate = !have;
    } else {
        /* one vector: no attitude measurement */
    }
    return have;
}

/** The CoM estimator's step, with the bias-corrected gyro [rad/s] and the wheels' momentum [N m s]. */
static void com_step(adcs_t *s, const bool *valid, adcs_vec3_t gyro, adcs_vec3_t h_w, double dt)
{
    if (s->slew_accelerated) {
        adcs_com_skip(&s->com); /* the inertia's error would enter as a false gravity torque */
        s->slew_accelerated = false;
    }
    if (s->estimate_ok && valid[S_GYRO] && valid[S_WHEEL]) {
        /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
        adcs_vec3_t u = adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN), adcs_vec3(0.0, 0.0, 1.0));
        (void)adcs_com_update(&s->com, gyro, h_w, s->config.J_B_kgm2, u, dt);
    }
}

/** The estimator step: references, bias KF, Wahba, the attitude filter, the CoM estimator. */
static void estimate(adcs_t *s, const adcs_input_t *in, const bool *valid, double dt)
{
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t sun_N = adcs_vec3(0.0, 0.0, -1.0);
    bool sun_up = false;
    bool refs = references(s, in->t_s, &sun_N, &sun_up);
    bool sun_usable = refs && valid[S_SUN] && sun_up;
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t mag = in->mag_B_nT;
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t h_w = adcs_wheels_momentum(&s->wheels, s->wheel_radps);
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t torque = adcs_vec3_scale(s->torque_sum_B, 1.0 / dt); /* the wheels' mean body torque */
    adcs_wahba_result_t svd;
    adcs_wahba_result_t cal;
    adcs_vec3_t gyro;
    adcs_vec3_t up_B;
    bool have_up;
    bool have_cal;
    bool have_svd;
    bool measured;

    /* the model's known torque: the wheels', and the CoM offset's as estimated so far */
    torque = adcs_vec3_add(torque, adcs_com_torque(&s->com, adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN),
                                                                                adcs_vec3(0.0, 0.0, 1.0))));
    /* the calibration attitude, the Sun and gravity, which the magnetometer does not enter */
    have_up = gravity_up(s, in, valid, &up_B);
    have_cal = false;
    if (sun_usable && have_up) {
        have_cal = with_gravity(s, in->sun_B, sun_N, s->config.sigma_sun_dir_rad, up_B, &cal);
    }
    s->svd_degenerate = false;
    have_svd = false;
    if (refs && valid[S_MAG]) {
        mag_bias_step(s, in, sun_usable, have_cal ? &cal : NULL, dt, &mag);
        have_svd = attitude_measurement(s, in, mag, sun_usable ? &sun_N : NULL, have_up ? &up_B : NULL, &svd);
    }
    if (s->estimator != ADCS_EST_MEKF) {
        track_gyro_bias(s, valid, have_cal ? &cal : NULL, dt);
    }
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    gyro = adcs_vec3_sub(in->gyro_B_radps, gyro_bias(s));
    if (s->estimator == ADCS_EST_MEKF) {
        measured = run_mekf(s, in, valid, have_svd ? &svd : NULL, sun_N, sun_usable, have_up ? &up_B : NULL, dt);
    } else {
        measured = run_euler_filter(s, in, valid, have_svd ? &svd : NULL, valid[S_GYRO] ? &gyro : NULL, torque,
                                    h_w, dt);
    }
    s->att_invalid_run = measured ? 0U : (s->att_invalid_run + 1U);
    com_step(s, valid, gyro, h_w, dt);
    s->torque_sum_B = adcs_vec3(0.0, 0.0, 0.0);
    s->dq_gyro = adcs_quat_identity();
    s->dq_gyro_ok = true;
}

/**
 * Every step: the gyro's rotation over the step, by the trapezoid of the previous and this
 * sample (exact for a rate that changes linearly over the step, as under a held wheel torque),
 * accumulated into dq_gyro. Returns the step's mean raw rate [rad/s] (this sample alone when
 * the previous one is missing); zero without the gyro.
 */
static adcs_vec3_t integrate_gyro(adcs_t *s, const adcs_input_t *in, const bool *valid, double dt)
{
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t rate = adcs_vec3(0.0, 0.0, 0.0);

    if (valid[S_GYRO]) {
        adcs_quat_t dq;
        rate = s->gyro_prev_ok ? adcs_vec3_scale(adcs_vec3_add(s->gyro_prev_B_radps, in->gyro_B_radps), 0.5)
                               : in->gyro_B_radps;
        if (adcs_quat_propagate(s->dq_gyro, rate, dt, &dq) == ADCS_OK) {
            s->dq_gyro = dq;
        } else {
            s->dq_gyro_ok = false;
        }
        s->gyro_prev_B_radps = in->gyro_B_radps;
    } else {
        s->dq_gyro_ok = false;
    }
    s->gyro_prev_ok = valid[S_GYRO];
    return rate;
}

/** Between estimator steps: the attitude carried forward with the step's mean rate, bias removed. */
static void propagate_estimate(adcs_t *s, const adcs_input_t *in, const bool *valid, adcs_vec3_t rate, double dt)
{
    if (s->estimate_ok) {
        adcs_quat_t q;
        /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
        adcs_vec3_t bias = gyro_bias(s);
        /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
        adcs_vec3_t w = s->omega_est_B;
        if (valid[S_GYRO]) {
            s->omega_est_B = adcs_vec3_sub(in->gyro_B_radps, bias);
            w = adcs_vec3_sub(rate, bias);
        }
        if (adcs_quat_propagate(s->q_est_BN, w, dt, &q) == ADCS_OK) {
            s->q_est_BN = q;
        } else {
            s->estimate_ok = false;
        }
    }
}

/** Enter SAFE when a fault persists. */
static void safe_logic(adcs_t *s, bool estimator_started)
{
    const adcs_limits_t *l = &s->config.limits;
    bool wheel_high = false;
    bool fault;

    for (size_t i = 0U; i < s->wheels.config.n; i++) {
        wheel_high = wheel_high || (fabs(s->wheel_radps[i]) > (l->safe_wheel_fraction * s->wheels.config.max_speed_radps));
    }
    fault = (s->gyro_invalid_run >= l->safe_after_invalid_steps) ||
            (s->att_invalid_run >= l->safe_after_invalid_estimates) || (estimator_started && !s->estimate_ok) ||
            wheel_high;
    if (fault && (s->mode != ADCS_MODE_SAFE)) {
        s->mode = ADCS_MODE_SAFE;
        s->counters.safe_entries++;
        reset_estimators(s);
    }
}

/**
 * The slew: move the set point toward the target along the eigenaxis of the rotation
 * between them. With an acceleration limit a > 0 the set point's rate w follows a
 * trapezoidal profile: w = min(w_prev + a dt, slew rate, sqrt(2 a angle)), the last the
 * braking curve that stops it on the target (so the final drop in w is at most 2 a dt);
 * its rate w n and acceleration (w - w_prev)/dt n, in set-point (R) components, are
 * returned for the feed-forward. With a = 0 it moves at the slew rate, with no feed-forward.
 * Returns whether there is a feed-forward (the profile is on and the set point moving).
 */
static bool slew(adcs_t *s, double dt, adcs_vec3_t *omega_RN_R, adcs_vec3_t *alpha_RN_R)
{
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_quat_t dq = adcs_quat_error(s->q_target_RN, s->q_cmd_RN); /* target relative to set point */
    adcs_vec3_t axis;
    double angle;
    double a = s->config.slew_accel_radps2;
    double w_prev = s->slew_w_radps;
    double w = s->slew_rate_radps;
    bool feed = false;

    if (adcs_quat_to_axis_angle(dq, &axis, &angle) != ADCS_OK) {
        angle = 0.0;
    }
    if (a > 0.0) {
        w = fmin(fmin(w_prev + (a * dt), s->slew_rate_radps), sqrt(2.0 * a * angle));
    }
    if (angle > (w * dt)) {
        adcs_quat_t turn;
        adcs_quat_t q;
        if ((adcs_quat_from_axis_angle(axis, w * dt, &turn) == ADCS_OK) &&
            (adcs_quat_normalise(adcs_quat_mul(turn, s->q_cmd_RN), &q) == ADCS_OK)) {
            s->q_cmd_RN = q;
        }
        if (a > 0.0) {
            *omega_RN_R = adcs_vec3_scale(axis, w);
            *alpha_RN_R = adcs_vec3_scale(axis, (w - w_prev) / dt);
            feed = true;
        }
        s->slew_accelerated = s->slew_accelerated || (w != w_prev);
    } else {
        s->q_cmd_RN = s->q_target_RN;
        w = 0.0;
        s->slew_accelerated = s->slew_accelerated || (w_prev != 0.0);
    }
    s->slew_w_radps = w;
    return feed;
}

/** The body torque the mode asks for. */
static adcs_vec3_t control(adcs_t *s, const bool *valid, double dt)
{
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t t = adcs_vec3(0.0, 0.0, 0.0);
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t h_w = adcs_wheels_momentum(&s->wheels, s->wheel_radps);
    /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
    adcs_vec3_t zero = adcs_vec3(0.0, 0.0, 0.0);
    bool pointing = (s->mode == ADCS_MODE_POINT) && s->estimate_ok;
    bool damping = ((s->mode == ADCS_MODE_RATE_DAMP) || (s->mode == ADCS_MODE_SAFE) ||
                    ((s->mode == ADCS_MODE_POINT) && !s->estimate_ok)) &&
                   valid[S_GYRO];

    if (pointing) {
        adcs_vec3_t ff = zero;
        adcs_vec3_t omega_RN_B = zero;
        adcs_vec3_t omega_RN_R;
        adcs_vec3_t alpha_RN_R;
        if (slew(s, dt, &omega_RN_R, &alpha_RN_R)) {
            /* the set point's rate and acceleration in body components; J alpha fed forward */
            /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
            adcs_mat3_t A_BR = adcs_quat_to_dcm(adcs_quat_error(s->q_est_BN, s->q_cmd_RN));
            omega_RN_B = adcs_mat3_mul_vec(A_BR, omega_RN_R);
            ff = adcs_mat3_mul_vec(s->config.J_B_kgm2, adcs_mat3_mul_vec(A_BR, alpha_RN_R));
        }
        if (s->config.com_feedforward) {
            /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
            adcs_vec3_t u = adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN), adcs_vec3(0.0, 0.0, 1.0));
            ff = adcs_vec3_sub(ff, adcs_com_torque(&s->com, u));
        }
        (void)adcs_pd_torque(&s->config.pd, s->q_est_BN, s->q_cmd_RN, s->omega_est_B, omega_RN_B,
                             s->config.J_B_kgm2, h_w, ff, &t);
    } else if (damping) {
        /* cppcheck-suppress misra-c2012-9.3 ; deviation D-01: whole-struct initialisation */
        adcs_pd_config_t d = s->config.pd;
        d.kp_Nm_per_rad = zero; /* rate feedback only */
        (void)adcs_pd_torque(&d, adcs_quat_identity(), adcs_quat_identity(), s->omega_est_B, zero,
                             s->config.J_B_kgm2, h_w, zero, &t);
    } else {
        /* STANDBY, or no rate to damp: no torque */
    }
    return adcs_vec3_isfinite(t) ? t : zero;
}

static void fill_output(const adcs_t *s, const adcs_wheels_cmd_t *cmd, const bool *valid, adcs_output_t *out)
{
    adcs_output_t o;
    const double *p = NULL;

    (void)memset(&o, 0, sizeof(o));
    (void)memcpy(o.wheel_torque_Nm, cmd->torque_Nm, sizeof(o.wheel_torque_Nm));
    o.mode = s->mode;
    o.estimator = s->estimator;
    o.q_BN = s->q_est_BN;
    o.euler = adcs_quat_to_euler321(s->q_est_BN);
    o.omega_B_radps = s->omega_est_B;
    if (s->estimator == ADCS_EST_SVD_EKF) {
        p = s->ekf_svd.core.P;
    } else if (s->estimator == ADCS_EST_CONV_EKF) {
        p = s->ekf_conv.core.P;
    } else {
        p = NULL;
    }
    for (size_t i = 0U; i < 3U; i++) {
        if (p != NULL) {
            o.att_sigma_rad.v[i] = sqrt(p[(i * 7U)]);
            o.rate_sigma_radps.v[i] = sqrt(p[((i + 3U) * 7U)]);
            o.mag_bias_B_nT.v[i] = s->biaskf.bias_B_nT.v[i];
            o.mag_bias_sigma_nT.v[i] = sqrt(s->biaskf.P_nT2.m[i][i]);
        } else {
            o.att_sigma_rad.v[i] = sqrt(s->mekf.P[i * 10U]);
            o.rate_sigma_radps.v[i] = sqrt(s->mekf.P[(i + 3U) * 10U]);
            o.mag_bias_B_nT.v[i] = s->mekf.bias_mag_nT.v[i];
            o.mag_bias_sigma_nT.v[i] = sqrt(s->mekf.P[(i + 6U) * 10U]);
        }
        o.com_sigma_m.v[i] = sqrt(s->com.P_m2.m[i][i]);
        o.gyro_bias_sigma_radps.v[i] = s->mekf.started ? sqrt(s->mekf.P[(i + 3U) * 10U]) : 0.0;
    }
    o.gyro_bias_B_radps = gyro_bias(s);
    o.com_B_m = s->com.r_cm_B_m;
    o.balance_mm = adcs_com_balance_mm(&s->com);
    o.q_cmd_RN = s->q_cmd_RN;
    o.q_target_RN = s->q_target_RN;
    o.att_error = adcs_attitude_error(s->q_est_BN, s->q_cmd_RN);
    o.torque_B_Nm = cmd->torque_B_Nm;
    o.torque_shortfall_B_Nm = cmd->shortfall_B_Nm;
    o.health = (valid[S_GYRO] ? ADCS_HEALTH_GYRO_OK : 0U) | (valid[S_ACCEL] ? ADCS_HEALTH_ACCEL_OK : 0U) |
               (valid[S_MAG] ? ADCS_HEALTH_MAG_OK : 0U) | (valid[S_SUN] ? ADCS_HEALTH_SUN_OK : 0U) |
               (valid[S_WHEEL] ? ADCS_HEALTH_WHEELS_OK : 0U) | (s->estimate_ok ? ADCS_HEALTH_ESTIMATE_OK : 0U) |
               (s->svd_degenerate ? ADCS_HEALTH_SVD_DEGENERATE : 0U) |
               (cmd->limited ? ADCS_HEALTH_TORQUE_LIMITED : 0U);
    o.counters = s->counters;
    o.last_cmd_id = s->last_cmd_id;
    o.last_cmd_result = s->last_cmd_result;
    *out = o;
}

/** Whether the estimator in use has started. */
static bool estimator_started(const adcs_t *s)
{
    bool started = s->mekf.started;

    if (s->estimator == ADCS_EST_SVD_EKF) {
        started = s->ekf_svd.core.started;
    } else if (s->estimator == ADCS_EST_CONV_EKF) {
        started = s->ekf_conv.core.started;
    } else {
        /* the MEKF */
    }
    return started;
}

/** The step itself, on checked arguments and time. */
static void step_body(adcs_t *s, const adcs_input_t *in, double dt, adcs_output_t *out)
{
    bool valid[N_SENSORS];
    adcs_wheels_cmd_t cmd;
    adcs_vec3_t rate;

    validate_inputs(s, in, valid);
    s->gyro_invalid_run = valid[S_GYRO] ? 0U : (s->gyro_invalid_run + 1U);
    if (in->has_command) {
        gate(s, &in->command);
    }
    rate = integrate_gyro(s, in, valid, dt);
    if (!s->have_time || ((in->t_s - s->t_last_est_s) >= (s->config.estimator_period_s - 1e-9))) {
        double dt_est = s->have_time ? (in->t_s - s->t_last_est_s) : s->config.estimator_period_s;
        s->dq_gyro_ok = s->dq_gyro_ok && s->have_time;
        estimate(s, in, valid, dt_est);
        s->t_last_est_s = in->t_s;
    } else {
        propagate_estimate(s, in, valid, rate, dt);
    }
    safe_logic(s, estimator_started(s));
    if (adcs_wheels_allocate(&s->wheels, control(s, valid, s->config.control_period_s), s->wheel_radps,
                             s->config.control_period_s, &cmd) != ADCS_OK) {
        (void)memset(&cmd, 0, sizeof(cmd));
    }
    s->torque_sum_B = adcs_vec3_add(s->torque_sum_B, adcs_vec3_scale(cmd.torque_B_Nm, dt));
    s->t_last_s = in->t_s;
    s->have_time = true;
    fill_output(s, &cmd, valid, out);
}

adcs_status_t adcs_step(adcs_t *self, const adcs_input_t *in, adcs_output_t *out)
{
    adcs_status_t st = ADCS_OK;
    double dt = 0.0;

    if ((self == NULL) || (in == NULL) || (out == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_isfinite(in->t_s)) {
        st = ADCS_ERR_NANINF;
    } else if (self->have_time) {
        dt = in->t_s - self->t_last_s;
        if (!(dt > 0.0) || (dt > self->config.limits.max_time_jump_s)) {
            st = ADCS_ERR_RANGE; /* backwards, standing still or a jump: no state change */
        }
    } else {
        dt = self->config.control_period_s;
    }
    if (st == ADCS_OK) {
        step_body(self, in, dt, out);
    }
    return st;
}

adcs_status_t adcs_resync_time(adcs_t *self)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else {
        self->have_time = false;
        self->torque_sum_B = adcs_vec3(0.0, 0.0, 0.0);
        self->gyro_prev_ok = false;
        reset_estimators(self);
    }
    return st;
}
