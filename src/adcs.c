/**
 * @file adcs.c
 * @brief The executive: adcs_init() and adcs_step() (see adcs.h), the step's order.
 *
 * The rooms of the executive, each a file with one concern (their shared declarations in
 * the private adcs_exec.h):
 *  - adcs_config.c   the defaults and the validation of a configuration;
 *  - adcs_gate.c     the command gate;
 *  - adcs_estimate.c the estimation step and the propagation between its steps;
 *  - adcs_guidance.c the slew's set point;
 *  - adcs_balance.c  automatic balancing (mode BALANCE);
 *  - adcs_modes.c    SAFE entry and each mode's torque;
 *  - adcs_output.c   the output stage.
 * Input validation and the step's order are here.
 */
#include "adcs_exec.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/**
 * Zero the whole state but its configuration, the first member (which may be the configuration
 * adcs_init() was given).
 */
static void zero_but_config(adcs_t *self)
{
    unsigned char *bytes = (unsigned char *)self; /* the state's own bytes */
    const size_t start = (size_t)offsetof(adcs_t, config) + sizeof(self->config);

    (void)memset(&bytes[start], 0, sizeof(*self) - start);
}

adcs_status_t adcs_init(adcs_t *self, const adcs_config_t *config, adcs_config_field_t *bad_field)
{
    adcs_config_field_t bad = ADCS_CFG_OK;
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        if (config != NULL) {
            /* validated where it is, before anything is written: nothing changes on failure */
            st = adcs_config_check(config, NULL, &bad);
        }
        if (st == ADCS_OK) {
            if (config == NULL) {
                adcs_config_defaults(&self->config); /* valid by construction, checked below */
            } else if (config != &self->config) {
                self->config = *config;
            } else {
                /* re-initialised from its own configuration */
            }
            zero_but_config(self);
            /* the one inertia in the estimators' configurations, as they were validated */
            self->config.ekf_svd.core.J_B_kgm2 = self->config.J_B_kgm2;
            self->config.ekf_conv.core.J_B_kgm2 = self->config.J_B_kgm2;
            /* the same configuration again, now into the state's own modules: it cannot fail */
            st = adcs_config_check(&self->config, self, &bad);
        }
        if (st == ADCS_OK) {
            self->ready = true;
            self->mode = ADCS_MODE_STANDBY;
            self->estimator = self->config.estimator;
            if (self->estimator == ADCS_EST_SVD_EKF) {
                /* both EKFs were initialised in one storage, the conventional last: the SVD-aided one again */
                (void)adcs_ekf_svd_init(&self->ekf.svd, &self->config.ekf_svd);
            }
            self->slew_rate_radps = self->config.slew_rate_radps;
            self->q_target_RN = adcs_quat_identity();
            self->q_cmd_RN = adcs_quat_identity();
            self->q_est_BN = adcs_quat_identity();
            self->dq_gyro = adcs_quat_identity();
            self->igrf_year = -1.0;
            self->last_cmd_result = ADCS_CMD_ACCEPTED;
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

/**
 * A sample's time in the step's time base, *t_k: its stamp less the sensor's learnt clock
 * offset, usable only within [t - max_sample_age_s, t + max_sample_lead_s] of the step's time
 * t. A new stamp outside that window counts toward a clock restart when it shows the same
 * offset (within max_sample_age_s) as the ones before it; stamp_resync_samples of them in a row
 * and the offset is learnt (the sensor's last accepted time starts again). A single glitch
 * (an hour ahead, 1e300) is refused and changes nothing else.
 */
static bool sample_time(adcs_t *s, size_t k, double stamp, double t, double *t_k)
{
    const adcs_limits_t *l = &s->config.limits;
    double tc = stamp - s->stamp_offset_s[k];
    bool ok = adcs_isfinite(tc) && (tc >= (t - l->max_sample_age_s)) && (tc <= (t + l->max_sample_lead_s));

    if (ok) {
        s->stamp_run[k] = 0U;
    } else if (adcs_isfinite(stamp) && (stamp != s->stamp_last_s[k])) {
        double off = stamp - t;
        bool same = (s->stamp_run[k] > 0U) && (fabs(off - s->stamp_cand_s[k]) <= l->max_sample_age_s);
        s->stamp_run[k] = same ? (s->stamp_run[k] + 1U) : 1U;
        s->stamp_cand_s[k] = same ? s->stamp_cand_s[k] : off;
        s->stamp_last_s[k] = stamp;
        if (s->stamp_run[k] >= l->stamp_resync_samples) {
            /* the sensor's clock restarted: its stamps are used from the new offset on */
            s->stamp_offset_s[k] = off;
            s->stamp_run[k] = 0U;
            s->t_sensor_s[k] = -HUGE_VAL;
            s->counters.stamp_resyncs++;
            tc = stamp - off;
            ok = true;
        }
    } else {
        /* a stamp seen before, or not a number: nothing to learn */
    }
    *t_k = tc;
    return ok;
}

/**
 * Whether a tachometer sample is one the wheels can have made: each speed within twice the
 * largest change the motors' torque limit allows since the last valid sample (2 tau_max dt /
 * I_w, dt at least one step) of the speed the executive carries. A sample beyond it (a
 * glitch: a wheel at 9,000 RPM from 500 in one step) is refused; ADCS_TACH_JUMP_SAMPLES of
 * them in a row are believed (the carried speeds were wrong, as after a long outage).
 */
static bool tach_plausible(adcs_t *s, const adcs_input_t *in, double t_k)
{
    const adcs_wheels_config_t *w = &s->wheels.config;
    double since = fmax(t_k - s->t_sensor_s[S_WHEEL], s->config.control_period_s);
    double most = (2.0 * w->max_torque_Nm * since) / w->inertia_kgm2;
    bool ok = true;

    if (s->have_time && (s->t_sensor_s[S_WHEEL] > -HUGE_VAL)) {
        for (size_t i = 0U; i < w->n; i++) {
            ok = ok && (fabs(in->wheel_radps[i] - s->wheel_radps[i]) <= most);
        }
    }
    if (ok) {
        s->tach_jump_run = 0U;
    } else {
        s->tach_jump_run++;
        if (s->tach_jump_run >= ADCS_TACH_JUMP_SAMPLES) {
            s->tach_jump_run = 0U;
            ok = true;
        }
    }
    return ok;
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
    s->stamp_refused = false;
    for (size_t k = 0U; k < N_SENSORS; k++) {
        double t_k = 0.0;
        bool timed = flags[k] && sample_time(s, k, times[k], in->t_s, &t_k);
        bool fresh = timed && (!s->have_time || (t_k > s->t_sensor_s[k]));
        s->stamp_refused = s->stamp_refused || (flags[k] && !fresh);
        valid[k] = flags[k] && range[k] && fresh;
        if ((k == S_WHEEL) && valid[k]) {
            valid[k] = tach_plausible(s, in, t_k);
        }
        if (flags[k] && !valid[k]) {
            (*count[k])++;
        }
        if (valid[k]) {
            s->t_sensor_s[k] = t_k;
        }
    }
    if (valid[S_WHEEL]) {
        (void)memcpy(s->wheel_radps, in->wheel_radps, sizeof(s->wheel_radps));
    }
}

/**
 * The gyro less the Earth's rate at the site, in body components by the attitude estimate
 * (without one, and for a rate of 0, the gyro as it is).
 */
static adcs_vec3_t gyro_less_earth_rate(const adcs_t *s, adcs_vec3_t gyro_B_radps)
{
    adcs_vec3_t g = gyro_B_radps;

    if (s->estimate_ok && (s->config.earth_rate_radps > 0.0)) {
        double lat = s->config.site.lat_rad;
        adcs_vec3_t e_N = adcs_vec3_scale(adcs_vec3(cos(lat), 0.0, -sin(lat)), s->config.earth_rate_radps);
        g = adcs_vec3_sub(g, adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN), e_N));
    }
    return g;
}

/** The angle between two vectors [rad]; pi when either is zero (never "unchanged"). */
static double angle_between(adcs_vec3_t a, adcs_vec3_t b)
{
    double angle = ADCS_PI;

    if ((adcs_vec3_norm(a) > 0.0) && (adcs_vec3_norm(b) > 0.0)) {
        angle = atan2(adcs_vec3_norm(adcs_vec3_cross(a, b)), adcs_vec3_dot(a, b));
    }
    return angle;
}

/** The calibration's end: the window's mean is the turn-on bias; what was built on the old gyro starts again. */
static void apply_gyro_calibration(adcs_t *s)
{
    s->gyro_cal_B_radps =
        adcs_vec3_add(s->gyro_cal_B_radps, adcs_vec3_scale(s->cal_sum_B_radps, 1.0 / (double)s->cal_n));
    s->gyro_calibrated = true;
    s->cal_n = 0U;
    /* the tracker, the CoM and the disturbance were learnt on the old gyro; the magnetometer bias KF is
     * kept: no gyro fed it (while the calibration was awaited the interval means were not carried by the
     * gyro, and its attitudes are the Sun's and gravity's or none) */
    (void)adcs_mekf_init(&s->mekf, &s->config.mekf);
    (void)adcs_com_init(&s->com, &s->config.com);
    (void)adcs_dob_init(&s->dob, &s->config.dob);
    adcs_estimate_reset(s);
    adcs_wheels_commanded(&s->wheels, NULL);
    s->gyro_prev_ok = false;
}

/**
 * The turn-on gyro calibration (adcs_gyro_cal_config_t). In STANDBY, until it has run, a window
 * opens on a step with the gyro, the accelerometer and the magnetometer (and, when the Earth's
 * rate is removed, an attitude estimate to remove it with) and sums the gyro less the Earth's
 * rate; after duration_s it closes on such a step: if the accelerometer's and the magnetometer's
 * samples lie within rest_tol_rad of the ones at its opening the table was at rest and the mean is
 * the turn-on bias, else a new window opens. Leaving STANDBY drops an open window. g is this
 * step's gyro less the Earth's rate [rad/s] (gyro_less_earth_rate).
 */
static void calibrate_gyro(adcs_t *s, const adcs_input_t *raw, adcs_vec3_t g, const bool *valid, double dt)
{
    const adcs_gyro_cal_config_t *c = &s->config.gyro_cal;
    bool all = valid[S_GYRO] && valid[S_ACCEL] && valid[S_MAG] &&
               (s->estimate_ok || !(s->config.earth_rate_radps > 0.0));

    if (!(c->duration_s > 0.0) || s->gyro_calibrated || (s->mode != ADCS_MODE_STANDBY)) {
        s->cal_n = 0U;
    } else if (s->cal_n == 0U) {
        if (all) {
            s->cal_sum_B_radps = g;
            s->cal_n = 1U;
            s->cal_window_s = 0.0;
            s->cal_accel0_B_mps2 = raw->accel_B_mps2;
            s->cal_mag0_B_nT = raw->mag_B_nT;
        }
    } else {
        s->cal_window_s += dt;
        if (valid[S_GYRO]) {
            s->cal_sum_B_radps = adcs_vec3_add(s->cal_sum_B_radps, g);
            s->cal_n++;
        }
        if ((s->cal_window_s >= (c->duration_s - 1e-9)) && all) {
            bool rest = (angle_between(raw->accel_B_mps2, s->cal_accel0_B_mps2) <= c->rest_tol_rad) &&
                        (angle_between(raw->mag_B_nT, s->cal_mag0_B_nT) <= c->rest_tol_rad);
            if (rest) {
                apply_gyro_calibration(s);
            } else {
                s->cal_n = 0U; /* it moved: the next step opens a new window */
            }
        }
    }
}

/**
 * Without a tachometer sample the wheel speeds are carried forward by the step's net
 * torques (a rotor's rate changes by tau dt / I_w), so that the wheel-speed SAFE rule and the
 * allocator's speed limit still see them; no_tach_s counts how long.
 */
static void carry_wheel_speeds(adcs_t *s, bool tach_valid, const adcs_wheels_cmd_t *cmd, double dt)
{
    if (tach_valid) {
        s->no_tach_s = 0.0;
    } else {
        for (size_t i = 0U; i < s->wheels.config.n; i++) {
            s->wheel_radps[i] += (cmd->net_Nm[i] * dt) / s->wheels.config.inertia_kgm2;
        }
        s->no_tach_s += dt;
    }
}

/** The step itself, on checked arguments and time. */
static void step_body(adcs_t *s, const adcs_input_t *raw, double dt, adcs_output_t *out)
{
    bool valid[N_SENSORS];
    adcs_wheels_cmd_t cmd;
    adcs_vec3_t rate;
    adcs_vec3_t gyro;
    adcs_input_t corrected = *raw;
    const adcs_input_t *in = &corrected;
    bool estimated = !s->have_time || ((raw->t_s - s->t_last_est_s) >= (s->config.estimator_period_s - 1e-9));

    validate_inputs(s, raw, valid);
    gyro = gyro_less_earth_rate(s, raw->gyro_B_radps);
    calibrate_gyro(s, raw, gyro, valid, dt);
    corrected.gyro_B_radps = adcs_vec3_sub(gyro, s->gyro_cal_B_radps);
    if (valid[S_WHEEL] && valid[S_GYRO]) {
        (void)adcs_wheels_observe(&s->wheels, s->wheel_radps, in->gyro_B_radps, dt);
    } else {
        adcs_wheels_commanded(&s->wheels, NULL); /* a gap: the next sample starts again */
    }
    if (valid[S_GYRO]) {
        (void)adcs_dob_update(&s->dob, adcs_vec3_sub(in->gyro_B_radps, adcs_estimate_gyro_bias(s)), raw->gyro_B_radps,
                              adcs_wheels_momentum(&s->wheels, s->wheel_radps), s->config.J_B_kgm2, dt);
    } else {
        adcs_dob_gap(&s->dob);
    }
    s->gyro_invalid_run = valid[S_GYRO] ? 0U : (s->gyro_invalid_run + 1U);
    if (in->has_command) {
        adcs_gate_command(s, &in->command);
    }
    rate = adcs_estimate_integrate_gyro(s, in, valid, dt);
    adcs_estimate_accumulate(s, in, valid, rate, dt);
    if (estimated) {
        double dt_est = s->have_time ? (in->t_s - s->t_last_est_s) : s->config.estimator_period_s;
        s->dq_gyro_ok = s->dq_gyro_ok && s->have_time;
        adcs_estimate_step(s, in, valid, dt_est);
        s->t_last_est_s = in->t_s;
    } else {
        adcs_estimate_propagate(s, in, valid, rate, dt);
    }
    adcs_balance_step(s, dt);
    adcs_modes_check_safe(s, adcs_estimate_started(s), dt);
    if ((s->mode == ADCS_MODE_STANDBY) ||
        (adcs_wheels_allocate(&s->wheels, adcs_modes_torque(s, valid, dt), s->wheel_radps, dt, &cmd) != ADCS_OK)) {
        (void)memset(&cmd, 0, sizeof(cmd));
    }
    /* what the observer should not find again: the wheels' torque and the CoM torque fed forward */
    adcs_dob_commanded(&s->dob, adcs_vec3_add(cmd.torque_B_Nm, adcs_modes_known_torque(s)));
    adcs_wheels_commanded(&s->wheels, &cmd);
    carry_wheel_speeds(s, valid[S_WHEEL], &cmd, dt);
    s->torque_sum_B = adcs_vec3_add(s->torque_sum_B, adcs_vec3_scale(cmd.torque_B_Nm, dt));
    s->t_last_s = in->t_s;
    s->have_time = true;
    adcs_output_fill(s, &cmd, valid, estimated, out);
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
        adcs_estimate_reset(self);
    }
    return st;
}
