/**
 * @file adcs_gate.c
 * @brief The command gate: a ground command is checked whole, then applied; a rejected
 *        command changes nothing but the counters and the last command's result.
 */
#include "adcs_exec.h"

#include <math.h>

/** Tilt of an attitude from the vertical: the angle between body z and N z. */
static double tilt_of(adcs_quat_t q)
{
    adcs_mat3_t a = adcs_quat_to_dcm(q);

    return acos(fmax(-1.0, fmin(1.0, a.m[2][2])));
}

/** A target attitude: within the table's tilt limit? */
static adcs_cmd_result_t set_target(adcs_t *s, adcs_quat_t q)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if (!(tilt_of(q) <= s->config.limits.max_target_tilt_rad)) {
        r = ADCS_CMD_REJ_TILT;
    } else {
        adcs_guidance_retarget(s, q);
    }
    return r;
}

static adcs_cmd_result_t gate_mode(adcs_t *s, adcs_mode_t mode)
{
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if ((mode != ADCS_MODE_STANDBY) && (mode != ADCS_MODE_RATE_DAMP) && (mode != ADCS_MODE_POINT) &&
        (mode != ADCS_MODE_BALANCE)) {
        r = ADCS_CMD_REJ_MODE; /* SAFE is the executive's to enter */
    } else {
        if ((mode == ADCS_MODE_POINT) && (s->mode != ADCS_MODE_POINT)) {
            adcs_guidance_start(s);
        }
        s->bal_failed = false; /* the ground has seen it */
        if (mode == ADCS_MODE_BALANCE) {
            adcs_balance_start(s);
        }
        s->mode = mode;
    }
    return r;
}

static adcs_cmd_result_t gate_quat(adcs_t *s, adcs_quat_t q_target)
{
    const double *c = q_target.q;
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    /* the bounds as comparisons, not fabs(): make proof follows them (doc/proof.md) */
    if (!adcs_array_isfinite(c, 4U)) {
        r = ADCS_CMD_REJ_NANINF;
    } else if (!((c[0] <= 2.0) && (c[0] >= -2.0) && (c[1] <= 2.0) && (c[1] >= -2.0) && (c[2] <= 2.0) &&
                 (c[2] >= -2.0) && (c[3] <= 2.0) && (c[3] >= -2.0))) {
        r = ADCS_CMD_REJ_QUAT_NORM; /* its norm beyond 2: refused before its squares could overflow */
    } else {
        const double n = adcs_quat_norm(q_target);
        if (!(((n - 1.0) <= 1e-6) && ((n - 1.0) >= -1e-6))) {
            r = ADCS_CMD_REJ_QUAT_NORM;
        } else {
            /* adcs_quat_normalise()'s numbers, by the norm just checked */
            r = set_target(s, adcs_quat(c[0] / n, c[1] / n, c[2] / n, c[3] / n));
        }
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
        adcs_estimate_reset(s);
    }
    return r;
}

bool adcs_gate_masses_within_travel(const adcs_t *s, adcs_vec3_t total_mm)
{
    bool within = true;

    for (size_t i = 0U; i < 3U; i++) {
        within = within && (fabs(total_mm.v[i]) <= s->config.limits.masses_travel_mm);
    }
    return within;
}

/** The masses moved: within 1000 mm per command and, summed with the moves before, within their travel. */
static adcs_cmd_result_t gate_masses(adcs_t *s, adcs_vec3_t d_mm)
{
    const double *d = d_mm.v;
    adcs_cmd_result_t r = ADCS_CMD_ACCEPTED;

    if (!adcs_vec3_isfinite(d_mm)) {
        r = ADCS_CMD_REJ_NANINF;
    } else if (!((d[0] <= 1e3) && (d[0] >= -1e3) && (d[1] <= 1e3) && (d[1] >= -1e3) && (d[2] <= 1e3) &&
                 (d[2] >= -1e3))) {
        r = ADCS_CMD_REJ_MASSES_RANGE; /* what adcs_com_masses_moved refuses, before the sum below */
    } else {
        adcs_vec3_t total = adcs_vec3_add(s->masses_B_mm, d_mm);
        if (!adcs_gate_masses_within_travel(s, total) || (adcs_com_masses_moved(&s->com, d_mm) != ADCS_OK)) {
            r = ADCS_CMD_REJ_MASSES_RANGE;
        } else {
            s->masses_B_mm = total;
            s->masses_at_B_mm = adcs_vec3_add(s->masses_at_B_mm, d_mm); /* moved by hand, already */
        }
    }
    return r;
}

/** The command gate: check, then apply; a rejected command changes nothing but the counters. */
void adcs_gate_command(adcs_t *s, const adcs_command_t *c)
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
