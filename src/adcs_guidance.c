/**
 * @file adcs_guidance.c
 * @brief Guidance: the set point q_cmd_RN that POINT tracks, moved toward the target along
 *        the eigenaxis of the rotation between them through a rate profile, and what a new
 *        target or the entry into POINT does to it.
 */
#include "adcs_exec.h"

#include <math.h>

/** The unit eigenaxis from the set point to a target, in set-point components (zero when they coincide). */
static adcs_vec3_t slew_axis(adcs_quat_t q_target_RN, adcs_quat_t q_cmd_RN)
{
    adcs_vec3_t axis = adcs_vec3(0.0, 0.0, 0.0);
    double angle = 0.0;

    if (adcs_quat_to_axis_angle(adcs_quat_error(q_target_RN, q_cmd_RN), &axis, &angle) != ADCS_OK) {
        axis = adcs_vec3(0.0, 0.0, 0.0); /* GCOVR_EXCL_LINE defensive: set points are unit (the gate) */
    }
    return axis;
}

void adcs_guidance_start(adcs_t *s)
{
    /* the slew starts where the table is, at its rate toward the target (from rest if it
     * turns away): a set point started at rest behind a turning table would let it run past */
    s->q_cmd_RN = s->q_est_BN;
    s->slew_w_radps = fmin(s->slew_rate_radps,
                           fmax(0.0, adcs_vec3_dot(slew_axis(s->q_target_RN, s->q_cmd_RN), s->omega_est_B)));
}

void adcs_guidance_retarget(adcs_t *s, adcs_quat_t q_target_RN)
{
    /* a new target mid-slew: the set point keeps the part of its rate that points to it */
    double along = adcs_vec3_dot(slew_axis(s->q_target_RN, s->q_cmd_RN), slew_axis(q_target_RN, s->q_cmd_RN));

    s->slew_w_radps = fmax(0.0, s->slew_w_radps * along);
    s->q_target_RN = q_target_RN;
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
bool adcs_guidance_slew(adcs_t *s, double dt, adcs_vec3_t *omega_RN_R, adcs_vec3_t *alpha_RN_R)
{
    adcs_quat_t dq = adcs_quat_error(s->q_target_RN, s->q_cmd_RN); /* target relative to set point */
    adcs_vec3_t axis;
    double angle;
    double a = s->config.slew_accel_radps2;
    double w_prev = s->slew_w_radps;
    double w = s->slew_rate_radps;
    bool feed = false;

    if (adcs_quat_to_axis_angle(dq, &axis, &angle) != ADCS_OK) {
        angle = 0.0; /* GCOVR_EXCL_LINE defensive: set points are unit (the gate) */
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
