/**
 * @file adcs_estimate.c
 * @brief The estimation step of the executive: the reference vectors, the calibration
 *        attitude, the magnetometer bias, the Wahba attitude, the gyro-bias tracker, the
 *        attitude filter in use and the CoM estimator (at the estimator's rate), and the
 *        attitude's propagation with the gyro between estimator steps (every step).
 */
#include "adcs_exec.h"

#include <math.h>

/** The IGRF field at the site is recomputed when the date moved by a day. */
#define IGRF_REFRESH_YEARS (1.0 / 365.25)

/** [rad] The MEKF's heading sigma at a night start at most: a Gaussian heading wider than a radian is no
 *  heading at all (near a dip pole the bias over the field's horizontal component is far beyond it). */
#define ADCS_NIGHT_HEADING_SIGMA_MAX_RAD 1.0

/** The night's two magnetometer-bias estimates (the bias KF's, the gyro-bias tracker's) are weighted only
 *  while they agree within their covariances, d' (P_K + P_T)^-1 d at most this. Wider than the 0.999
 *  quantile of a chi-square of 3 degrees of freedom (16.27): both filters are overconfident at night,
 *  and that gate refused pairs that were right (doc/validation.md, McMurdo's seed 9). */
#define ADCS_NIGHT_BIAS_GATE_CHI2 50.0

/**
 * Re-initialise the estimators (SAFE entry, estimator switch, a new time base). Beside an
 * Euler-angle EKF the gyro-bias tracker keeps its bias while its state is finite: a fault of
 * the executive does not change the gyro's bias. Its attitude restarts from the next
 * measurement (dq_gyro_ok is down until then).
 */
void adcs_estimate_reset(adcs_t *s)
{
    bool keep_tracker = (s->estimator != ADCS_EST_MEKF) && s->mekf.started &&
                        adcs_array_isfinite(s->mekf.q_BN.q, 4U) && adcs_vec3_isfinite(s->mekf.bias_gyro_radps) &&
                        adcs_array_isfinite(s->mekf.P_upper, ADCS_MEKF_NP);

    /* the configurations were validated by adcs_init; only the estimator's own EKF is kept */
    if (s->estimator == ADCS_EST_CONV_EKF) {
        (void)adcs_ekf_conv_init(&s->ekf.conv, &s->config.ekf_conv);
    } else {
        (void)adcs_ekf_svd_init(&s->ekf.svd, &s->config.ekf_svd);
    }
    if (!keep_tracker) {
        (void)adcs_mekf_init(&s->mekf, &s->config.mekf);
    }
    s->dq_gyro_ok = false;
    s->estimate_ok = false;
    s->counters.estimator_resets++;
    s->att_invalid_run = 0U;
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
 * This estimator step's direction noise [rad]: k = 0 gravity's mean, 1 the magnetometer's mean
 * (the configured per-sample sigma over sqrt n), 2 the Sun's latest sample.
 */
static double dir_sigma(const adcs_t *s, uint32_t k)
{
    double sigma = s->config.sigma_sun_dir_rad;

    if (k < 2U) {
        uint32_t n = (s->vec_n[k] > 0U) ? s->vec_n[k] : 1U;
        sigma = ((k == 0U) ? s->config.sigma_grav_dir_rad : s->config.sigma_mag_dir_rad) / sqrt((double)n);
    }
    return sigma;
}

/**
 * A Wahba solution of the magnetometer or the Sun (first) and gravity (second), whose
 * directions have the noise sig_first_rad and sigma_grav_dir_rad.
 */
static bool with_gravity(const adcs_t *s, adcs_vec3_t first_B, adcs_vec3_t first_N, double sig_first_rad,
                         adcs_vec3_t up_B, adcs_wahba_result_t *w)
{
    adcs_vec3_t b[2];
    adcs_vec3_t r[2];
    const double sig[2] = {sig_first_rad, dir_sigma(s, 0U)};

    b[0] = first_B;
    b[1] = up_B;
    r[0] = first_N;
    r[1] = adcs_vec3(0.0, 0.0, -1.0);
    return adcs_wahba_solve(&s->config.wahba, b, r, sig, 2U, w) == ADCS_OK;
}

/** The SVD-aided or conventional EKF's step; the estimate out of it. */
static bool run_euler_filter(adcs_t *s, const adcs_input_t *in, const bool *valid, const adcs_wahba_result_t *svd,
                             const adcs_vec3_t *gyro, adcs_vec3_t torque, adcs_vec3_t h_w, double dt)
{
    adcs_ekf_euler_t *core;
    bool measured;

    if (s->estimator == ADCS_EST_SVD_EKF) {
        if (s->ekf.svd.core.started) {
            (void)adcs_ekf_svd_predict(&s->ekf.svd, torque, h_w, dt);
        }
        (void)adcs_ekf_svd_update(&s->ekf.svd, svd, gyro, NULL);
        core = &s->ekf.svd.core;
        measured = (svd != NULL);
    } else {
        const adcs_vec3_t *acc = valid[S_ACCEL] ? &in->accel_B_mps2 : NULL;
        if (s->ekf.conv.core.started) {
            (void)adcs_ekf_conv_predict(&s->ekf.conv, torque, h_w, dt);
        }
        (void)adcs_ekf_conv_update(&s->ekf.conv, acc, gyro, torque, h_w, NULL);
        core = &s->ekf.conv.core;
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

/**
 * The MEKF's magnetometer update. Without the Sun the bias KF's attitude-independent estimate is
 * taken over first when it is the more certain: the MEKF's own, the heading and the bias learnt
 * together from the magnetometer, can settle on a wrong pair of the two (doc/validation.md,
 * night). After ADCS_MEKF_LOST_STEPS refused samples in a row the filter is lost: its attitude
 * restarts from the Wahba solution. Returns whether there was a sample.
 */
static bool mekf_magnetometer(adcs_t *s, const adcs_input_t *in, const bool *valid, const adcs_wahba_result_t *svd,
                              bool sun_usable)
{
    bool ok = false;

    if (!sun_usable) {
        (void)adcs_mekf_set_mag_bias(&s->mekf, s->biaskf.bias_B_nT, s->biaskf.P_nT2);
    }
    if (valid[S_MAG]) {
        (void)adcs_mekf_update_mag(&s->mekf, in->mag_B_nT, s->mag_N_nT, &ok);
        s->mag_refused_run = ok ? 0U : (uint8_t)((s->mag_refused_run < 255U) ? (s->mag_refused_run + 1U) : 255U);
    }
    if ((s->mag_refused_run >= ADCS_MEKF_LOST_STEPS) && (svd != NULL)) {
        (void)adcs_mekf_restart_attitude(&s->mekf, svd->q_BN, svd->P_B_rad2);
        s->mag_refused_run = 0U;
    }
    return valid[S_MAG];
}

/**
 * The MEKF's start: the Wahba solution's attitude with its covariance, which by day (the Sun's
 * pair) is the attitude's. At night the solution's heading comes from the magnetometer, whose bias
 * is not yet known: its error is the bias's, not the directions' noise, and a start that took the
 * noise's sigma for it held a wrong heading as certain and learnt a bias to match it (doc/validation.md,
 * night). The bias's sigma over the field's strength (sigma_mag_bias0_nT / |B|, 0.1 rad for 5,000 nT of
 * 50,000) is added on every axis, the tilt's share of the solution's error (gravity's first update
 * takes it back); about the vertical, where the heading turns, the bias moves the solution by the bias
 * over the field's horizontal component, and that axis's sigma is sigma_mag_bias0_nT / |B_h|, at most
 * ADCS_NIGHT_HEADING_SIGMA_MAX_RAD (a field near the vertical gives no heading at all) unless the other
 * axes' is more.
 */
static void mekf_start(adcs_t *s, const adcs_wahba_result_t *svd, bool sun_usable)
{
    adcs_mat3_t p0;

    p0 = svd->P_B_rad2;
    if (!sun_usable) {
        const double sb = s->config.mekf.sigma_mag_bias0_nT;
        const double k = sb / adcs_vec3_norm(s->mag_N_nT);
        const double horizontal = sqrt((s->mag_N_nT.v[0] * s->mag_N_nT.v[0]) + (s->mag_N_nT.v[1] * s->mag_N_nT.v[1]));
        /* the vertical in the body frame: NED's down (0, 0, 1) through the solution's attitude */
        const adcs_vec3_t down_B = adcs_mat3_mul_vec(svd->A_BN, adcs_vec3(0.0, 0.0, 1.0));
        const double cap = fmax(ADCS_NIGHT_HEADING_SIGMA_MAX_RAD, k); /* never below the other axes' */
        double k_heading = cap;
        if ((sb / cap) < horizontal) {
            k_heading = sb / horizontal;
        }
        for (size_t i = 0U; i < 3U; i++) {
            p0.m[i][i] += k * k;
            for (size_t j = 0U; j < 3U; j++) {
                /* the heading's sigma on the vertical, in place of k there (k_heading >= k: |B_h| <= |B|) */
                p0.m[i][j] += ((k_heading * k_heading) - (k * k)) * down_B.v[i] * down_B.v[j];
            }
        }
    }
    (void)adcs_mekf_start(&s->mekf, svd->q_BN, p0);
}

/** The MEKF's start, or its propagation and updates; returns whether it was measured. */
static bool mekf_step(adcs_t *s, const adcs_input_t *in, const bool *valid, const adcs_wahba_result_t *svd,
                      adcs_vec3_t sun_N, bool sun_usable, const adcs_vec3_t *up_B, double dt)
{
    bool measured = false;
    bool ok;

    if (!s->mekf.started) {
        if (svd != NULL) {
            mekf_start(s, svd, sun_usable);
            measured = true;
        }
    } else {
        mekf_predict(s, valid, dt);
        if (up_B != NULL) {
            /* gravity first: roll and pitch, which the magnetometer's bias does not enter, known before
             * the magnetometer's model is linearised (after it, a tilt that its first update had moved
             * was taken back by gravity and the heading took a certainty it did not have: doc/validation.md,
             * night), and at night (the magnetometer alone leaves the rotation about the field free) the
             * second vector */
            (void)adcs_mekf_update_gravity(&s->mekf, *up_B, dir_sigma(s, 0U), &ok);
            measured = true;
        }
        measured = mekf_magnetometer(s, in, valid, svd, sun_usable) || measured;
        if (sun_usable) {
            (void)adcs_mekf_update_sun(&s->mekf, in->sun_B, sun_N, &ok);
            measured = true;
        }
    }
    return measured;
}

/** The MEKF as the estimator: its attitude and rate into the estimate (after mekf_step). */
static void mekf_estimate(adcs_t *s, const adcs_input_t *in, const bool *valid)
{
    if (s->mekf.started && adcs_array_isfinite(s->mekf.q_BN.q, 4U)) {
        s->q_est_BN = s->mekf.q_BN;
        if (valid[S_GYRO]) {
            s->omega_est_B = adcs_vec3_sub(in->gyro_B_radps, s->mekf.bias_gyro_radps);
        }
        s->estimate_ok = true;
    } else {
        s->estimate_ok = false;
    }
}

/**
 * Beside the Euler-angle EKFs, which have no gyro-bias state, the MEKF tracks the gyro bias:
 * propagated with the gyro, measured by the calibration attitude (the Sun and gravity, which
 * the magnetometer and its bias, still being learnt, do not enter). At night (no calibration
 * attitude, and no turn-on gyro calibration awaited) it runs instead as the MEKF does, on the
 * magnetometer and gravity (adcs_estimate_step), so that the gyro's bias is followed through the
 * night too: it waited for the Sun before, and the Euler-angle EKFs took the gyro raw. Its
 * magnetometer bias, weighted with the bias KF's, corrects the Wahba solution's magnetometer at night
 * (mag_bias_step). Without the gyro through the interval it is not propagated (the held rate would be learnt as a
 * bias): its attitude restarts from the next calibration attitude and the bias is kept.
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

bool adcs_estimate_awaiting_gyro_cal(const adcs_t *s)
{
    return (s->config.gyro_cal.duration_s > 0.0) && !s->gyro_calibrated && (s->mode == ADCS_MODE_STANDBY);
}

/** The gyro bias estimate in use [rad/s]: the MEKF's (as the estimator or beside the Euler-angle EKFs), else zero. */
adcs_vec3_t adcs_estimate_gyro_bias(const adcs_t *s)
{
    return s->mekf.started ? s->mekf.bias_gyro_radps : adcs_vec3(0.0, 0.0, 0.0);
}

/**
 * The magnetometer bias KF's step, and the measurement corrected by it into *mag: measured
 * against the calibration attitude when there is one; else, while the Sun is seen and no turn-on
 * gyro calibration is awaited, against the filter's estimate (the paper's scheme); else (night, or
 * the gyro's turn-on bias unknown) with no attitude at all: the
 * field's up component along gravity's up (up_B, when the accelerometer has it) and the
 * field's magnitude. Without the Sun, beside the Euler-angle EKFs, *mag is corrected instead by the
 * bias KF's estimate and the gyro-bias tracker's weighted by their covariances (as if independent,
 * b_K + P_K (P_K + P_T)^-1 (b_T - b_K)): at night the tracker runs as the MEKF, whose samples the gyro
 * ties together, which the bias KF's attitude-free updates do not (doc/validation.md, night). While
 * the two disagree beyond their covariances (ADCS_NIGHT_BIAS_GATE_CHI2) the bias KF's alone corrects it.
 */
static void mag_bias_step(adcs_t *s, const adcs_input_t *in, bool sun_usable, const adcs_wahba_result_t *cal,
                          const adcs_vec3_t *up_B, double dt, adcs_vec3_t *mag)
{
    if (cal != NULL) {
        (void)adcs_biaskf_update(&s->biaskf, in->mag_B_nT, adcs_mat3_mul_vec(cal->A_BN, s->mag_N_nT), dt);
    } else if (s->estimate_ok && sun_usable && !adcs_estimate_awaiting_gyro_cal(s)) {
        adcs_vec3_t model = adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN), s->mag_N_nT);
        (void)adcs_biaskf_update(&s->biaskf, in->mag_B_nT, model, dt);
    } else {
        /* no attitude yet, or one made of the magnetometer and gravity alone (no Sun), against
         * which the bias would wander unobserved, or one the uncalibrated gyro carried: what needs
         * no attitude */
        double dt_mag = dt;
        if (up_B != NULL) {
            double field = adcs_vec3_norm(s->mag_N_nT);
            (void)adcs_biaskf_update_along(&s->biaskf, in->mag_B_nT, *up_B, -s->mag_N_nT.v[2],
                                           field * dir_sigma(s, 0U), dt);
            dt_mag = 0.0;
        }
        (void)adcs_biaskf_update_magnitude(&s->biaskf, in->mag_B_nT, adcs_vec3_norm(s->mag_N_nT), dt_mag);
    }
    (void)adcs_biaskf_correct(&s->biaskf, in->mag_B_nT, mag);
    if (!sun_usable && (s->estimator != ADCS_EST_MEKF) && s->mekf.started) {
        adcs_mat3_t p_tracker;
        adcs_vec3_t bias;
        (void)adcs_mekf_covariance_block(&s->mekf, 6U, &p_tracker);
        if (adcs_biaskf_weighted(&s->biaskf, s->mekf.bias_mag_nT, &p_tracker, ADCS_NIGHT_BIAS_GATE_CHI2, &bias) ==
            ADCS_OK) {
            *mag = adcs_vec3_sub(in->mag_B_nT, bias);
        }
    }
}

/**
 * The attitude measurement, a Wahba solution: the corrected magnetometer and the Sun (the
 * paper's pair; sun_N NULL when the Sun is not usable), else the magnetometer and gravity
 * (up_B NULL without it). The magnetometer and gravity are also the fallback when the gate
 * refuses the Sun's pair: where the Sun stands along the field (at mid-southern latitudes the
 * noon Sun can stand within a few degrees of a field that points north and up) the pair holds
 * no rotation about it. Sets svd_degenerate when the gate refused a pair (the Sun's, even when
 * gravity's then gave the solution).
 */
static bool attitude_measurement(adcs_t *s, const adcs_input_t *in, adcs_vec3_t mag, const adcs_vec3_t *sun_N,
                                 const adcs_vec3_t *up_B, adcs_wahba_result_t *svd)
{
    bool have = false;

    if (sun_N != NULL) {
        adcs_vec3_t b[2];
        adcs_vec3_t r[2];
        const double sig[2] = {dir_sigma(s, 1U), dir_sigma(s, 2U)};
        adcs_status_t st;
        b[0] = mag;
        b[1] = in->sun_B;
        r[0] = s->mag_N_nT;
        r[1] = *sun_N;
        st = adcs_wahba_solve(&s->config.wahba, b, r, sig, 2U, svd);
        have = (st == ADCS_OK);
        s->svd_degenerate = (st == ADCS_ERR_DEGENERATE);
    }
    if (!have && (up_B != NULL)) {
        /* without the Sun (night, an outage), or with the Sun along the field */
        have = with_gravity(s, mag, s->mag_N_nT, dir_sigma(s, 1U), *up_B, svd);
        s->svd_degenerate = s->svd_degenerate || !have;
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
        adcs_vec3_t u = adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN), adcs_vec3(0.0, 0.0, 1.0));
        (void)adcs_com_update(&s->com, gyro, h_w, s->config.J_B_kgm2, u, dt);
    }
}

/**
 * The model's known torque over the estimator interval of dt [s]: the wheels' mean body torque,
 * the CoM offset's as estimated so far (as fed forward) and the disturbance the observer found.
 */
static adcs_vec3_t model_torque(const adcs_t *s, double dt)
{
    adcs_vec3_t torque = adcs_vec3_add(adcs_vec3_scale(s->torque_sum_B, 1.0 / dt), adcs_modes_known_torque(s));

    if (s->config.disturbance_observer) {
        torque = adcs_vec3_add(torque, s->dob.d_B_Nm);
    }
    return torque;
}

/** The magnetometer bias estimate in use [nT]: the MEKF's as the estimator, else the bias KF's. */
static adcs_vec3_t mag_bias(const adcs_t *s)
{
    return (s->estimator == ADCS_EST_MEKF) ? (s->mekf.started ? s->mekf.bias_mag_nT : adcs_vec3(0.0, 0.0, 0.0))
                                           : s->biaskf.bias_B_nT;
}

/**
 * The interval's means in place of this step's accelerometer and magnetometer samples (in this
 * step's body frame, the magnetometer's bias added back; adcs_estimate_accumulate). The Sun stays
 * this step's sample: it moves in N (15 deg/h), and a mean would lag its reference.
 */
static void interval_means(const adcs_t *s, adcs_input_t *in)
{
    if ((s->vec_n[0] > 0U) && in->accel_valid) {
        in->accel_B_mps2 = adcs_vec3_scale(s->vec_sum_B[0], 1.0 / (double)s->vec_n[0]);
    }
    if ((s->vec_n[1] > 0U) && in->mag_valid) {
        in->mag_B_nT = adcs_vec3_add(adcs_vec3_scale(s->vec_sum_B[1], 1.0 / (double)s->vec_n[1]), mag_bias(s));
    }
}

/** The estimator step: references, bias KF, Wahba, the attitude filter, the CoM estimator. */
void adcs_estimate_step(adcs_t *s, const adcs_input_t *sample, const bool *valid, double dt)
{
    adcs_input_t mean = *sample;
    const adcs_input_t *in = &mean;
    adcs_vec3_t sun_N = adcs_vec3(0.0, 0.0, -1.0);
    bool sun_up = false;
    bool refs = references(s, in->t_s, &sun_N, &sun_up);
    bool sun_usable = refs && valid[S_SUN] && sun_up;
    adcs_vec3_t h_w = adcs_wheels_momentum(&s->wheels, s->wheel_radps);
    adcs_vec3_t torque = model_torque(s, dt);
    adcs_vec3_t mag;
    adcs_wahba_result_t svd;
    adcs_wahba_result_t cal;
    adcs_vec3_t gyro;
    adcs_vec3_t up_B;
    const adcs_vec3_t *up;
    const adcs_wahba_result_t *cal_p;
    bool have_up;
    bool have_cal;
    bool have_svd;
    bool measured = false;
    /* no Sun, and the gyro's turn-on bias known: the tracker runs as the MEKF (track_gyro_bias) */
    bool night = refs && !sun_usable && !adcs_estimate_awaiting_gyro_cal(s);

    interval_means(s, &mean);
    mag = in->mag_B_nT;
    /* the calibration attitude, the Sun and gravity, which the magnetometer does not enter */
    have_up = gravity_up(s, in, valid, &up_B);
    have_cal = false;
    if (sun_usable && have_up) {
        have_cal = with_gravity(s, in->sun_B, sun_N, dir_sigma(s, 2U), up_B, &cal);
    }
    up = have_up ? &up_B : NULL;
    cal_p = have_cal ? &cal : NULL;
    s->svd_degenerate = false;
    have_svd = false;
    if (refs && valid[S_MAG]) {
        mag_bias_step(s, in, sun_usable, cal_p, up, dt, &mag);
        have_svd = attitude_measurement(s, in, mag, sun_usable ? &sun_N : NULL, up, &svd);
    }
    /* the MEKF's gyro bias before its step: the rate the CoM estimator takes with the MEKF */
    gyro = adcs_vec3_sub(in->gyro_B_radps, adcs_estimate_gyro_bias(s));
    /* the MEKF: the estimator, or the gyro-bias tracker at night (track_gyro_bias) */
    if ((s->estimator == ADCS_EST_MEKF) ||
        (night && ((valid[S_GYRO] && s->dq_gyro_ok) || !s->mekf.started))) {
        measured = mekf_step(s, in, valid, have_svd ? &svd : NULL, sun_N, sun_usable, up, dt);
    } else {
        track_gyro_bias(s, valid, cal_p, dt);
    }
    if (s->estimator == ADCS_EST_MEKF) {
        mekf_estimate(s, in, valid);
    } else {
        gyro = adcs_vec3_sub(in->gyro_B_radps, adcs_estimate_gyro_bias(s)); /* the tracker's, after its step */
        measured = run_euler_filter(s, in, valid, have_svd ? &svd : NULL, valid[S_GYRO] ? &gyro : NULL, torque,
                                    h_w, dt);
    }
    s->att_invalid_run = measured ? 0U : (s->att_invalid_run + 1U);
    com_step(s, valid, gyro, h_w, dt);
    s->torque_sum_B = adcs_vec3(0.0, 0.0, 0.0);
    s->dq_gyro = adcs_quat_identity();
    s->dq_gyro_ok = true;
    s->vec_n[0] = 0U; /* the means' sums start again */
    s->vec_n[1] = 0U;
}

/**
 * Every step: the gyro's rotation over the step, by the trapezoid of the previous and this
 * sample (exact for a rate that changes linearly over the step, as under a held wheel torque),
 * accumulated into dq_gyro. Returns the step's mean raw rate [rad/s] (this sample alone when
 * the previous one is missing); zero without the gyro.
 */
adcs_vec3_t adcs_estimate_integrate_gyro(adcs_t *s, const adcs_input_t *in, const bool *valid, double dt)
{
    adcs_vec3_t rate = adcs_vec3(0.0, 0.0, 0.0);

    if (valid[S_GYRO]) {
        adcs_quat_t dq;
        rate = s->gyro_prev_ok ? adcs_vec3_scale(adcs_vec3_add(s->gyro_prev_B_radps, in->gyro_B_radps), 0.5)
                               : in->gyro_B_radps;
        if (adcs_quat_propagate(s->dq_gyro, rate, dt, &dq) == ADCS_OK) {
            s->dq_gyro = dq;
        } else {
            s->dq_gyro_ok = false; /* GCOVR_EXCL_LINE defensive: a gated rate over a gated dt cannot fail */
        }
        s->gyro_prev_B_radps = in->gyro_B_radps;
    } else {
        s->dq_gyro_ok = false;
    }
    s->gyro_prev_ok = valid[S_GYRO];
    return rate;
}

void adcs_estimate_accumulate(adcs_t *s, const adcs_input_t *in, const bool *valid, adcs_vec3_t rate, double dt)
{
    const uint32_t sensor[2] = {S_ACCEL, S_MAG};
    adcs_vec3_t x[2];
    adcs_mat3_t a_step;

    /* while the turn-on calibration is awaited the table rests and the gyro's bias is unknown: not carried */
    if (adcs_estimate_awaiting_gyro_cal(s)) {
        a_step = adcs_mat3_identity();
    } else {
        a_step = adcs_quat_to_dcm(adcs_quat_from_rotvec(adcs_vec3_scale(rate, dt)));
    }

    x[0] = in->accel_B_mps2;
    x[1] = adcs_vec3_sub(in->mag_B_nT, mag_bias(s));
    for (size_t k = 0U; k < 2U; k++) {
        if (!valid[S_GYRO] || !adcs_vec3_isfinite(s->vec_sum_B[k])) {
            s->vec_n[k] = 0U; /* nothing to carry the sum with: start again */
        }
        if (s->vec_n[k] == 0U) {
            s->vec_sum_B[k] = adcs_vec3(0.0, 0.0, 0.0);
        }
        /* a vector fixed in N moves in B as A(dq_step): the sum is carried along */
        s->vec_sum_B[k] = adcs_mat3_mul_vec(a_step, s->vec_sum_B[k]);
        if (valid[sensor[k]]) {
            s->vec_sum_B[k] = adcs_vec3_add(s->vec_sum_B[k], x[k]);
            s->vec_n[k]++;
        }
    }
}

/**
 * Between estimator steps: the rate from the gyro, bias removed, and the attitude carried forward
 * with the step's mean rate. The rate is taken with or without an attitude estimate: the damping of
 * RATE_DAMP, SAFE and POINT without an estimate uses it (it was held at its last value while there was
 * no estimate, so a table that lost its estimate while turning was pushed by a constant torque).
 */
void adcs_estimate_propagate(adcs_t *s, const adcs_input_t *in, const bool *valid, adcs_vec3_t rate, double dt)
{
    adcs_vec3_t bias = adcs_estimate_gyro_bias(s);

    if (valid[S_GYRO]) {
        s->omega_est_B = adcs_vec3_sub(in->gyro_B_radps, bias);
    }
    if (s->estimate_ok) {
        adcs_quat_t q;
        adcs_vec3_t w;
        w = valid[S_GYRO] ? adcs_vec3_sub(rate, bias) : s->omega_est_B;
        if (adcs_quat_propagate(s->q_est_BN, w, dt, &q) == ADCS_OK) {
            s->q_est_BN = q;
        } else {
            s->estimate_ok = false; /* GCOVR_EXCL_LINE defensive: a gated rate over a gated dt cannot fail */
        }
    }
}

/** Whether the estimator in use has started. */
bool adcs_estimate_started(const adcs_t *s)
{
    bool started = s->mekf.started;

    if (s->estimator == ADCS_EST_SVD_EKF) {
        started = s->ekf.svd.core.started;
    } else if (s->estimator == ADCS_EST_CONV_EKF) {
        started = s->ekf.conv.core.started;
    } else {
        /* the MEKF */
    }
    return started;
}
