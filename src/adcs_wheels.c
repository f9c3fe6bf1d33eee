/**
 * @file adcs_wheels.c
 * @brief Reaction-wheel allocation and limits (see adcs_wheels.h).
 */
#include "adcs/adcs_wheels.h"

#include <math.h>
#include <string.h>

const adcs_wheels_config_t adcs_wheels_config_default = {
    3U,
    {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}, {{0.0, 0.0, 1.0}}, {{0.0, 0.0, 0.0}}},
    7.5e-4,                      /* inertia_kgm2 */
    0.05,                        /* max_torque_Nm */
    9240.0 * ADCS_RADPS_PER_RPM, /* max_speed_radps */
    0.0,                         /* friction_coulomb_Nm */
    0.0,                         /* friction_viscous_Nms_per_rad */
    1.0,                         /* friction_time_constant_s */
    0.01,                        /* fail_residual_Nm */
};

/** The speed below which Coulomb friction is smoothed to zero [rad/s]. */
#define FRICTION_SMOOTH_RADPS 1.0

/** The calibrated friction f(w) [N m] at speed w [rad/s]. */
static double calibrated_friction(const adcs_wheels_config_t *c, double w)
{
    return ((c->friction_coulomb_Nm * w) / sqrt((w * w) + (FRICTION_SMOOTH_RADPS * FRICTION_SMOOTH_RADPS))) +
           (c->friction_viscous_Nms_per_rad * w);
}

/** Check a configuration and copy it into c with unit axes. */
static adcs_status_t wheels_check_config(const adcs_wheels_config_t *cfg, adcs_wheels_config_t *c)
{
    adcs_status_t st = ADCS_OK;

    *c = *cfg;
    if (!adcs_isfinite(cfg->inertia_kgm2) || !adcs_isfinite(cfg->max_torque_Nm) ||
        !adcs_isfinite(cfg->max_speed_radps) || !adcs_isfinite(cfg->friction_coulomb_Nm) ||
        !adcs_isfinite(cfg->friction_viscous_Nms_per_rad) || !adcs_isfinite(cfg->friction_time_constant_s) ||
        !adcs_isfinite(cfg->fail_residual_Nm)) {
        st = ADCS_ERR_NANINF;
    } else if ((cfg->n < 3U) || (cfg->n > ADCS_WHEELS_MAX) || !(cfg->inertia_kgm2 > 0.0) ||
               !(cfg->max_torque_Nm > 0.0) || !(cfg->max_speed_radps > 0.0) ||
               !(cfg->friction_coulomb_Nm >= 0.0) || !(cfg->friction_viscous_Nms_per_rad >= 0.0) ||
               !(cfg->friction_time_constant_s >= 0.0) || !(cfg->fail_residual_Nm >= 0.0)) {
        st = ADCS_ERR_RANGE;
    } else {
        for (size_t i = 0U; (i < c->n) && (st == ADCS_OK); i++) {
            st = adcs_vec3_normalise(cfg->axis_B[i], &c->axis_B[i]);
        }
        if (st == ADCS_ERR_DEGENERATE) {
            st = ADCS_ERR_RANGE; /* a zero axis */
        }
    }
    return st;
}

/**
 * (A A^T)^-1 of the spin axes of a checked configuration (A: 3 x N, the axes its columns), for the
 * allocation -A^T (A A^T)^-1; SINGULAR when the axes do not span three dimensions.
 */
static adcs_status_t axes_gram_inverse(const adcs_wheels_config_t *c, adcs_mat3_t *inv)
{
    adcs_mat3_t aat;

    (void)memset(&aat, 0, sizeof(aat));
    for (size_t i = 0U; i < c->n; i++) {
        for (size_t r = 0U; r < 3U; r++) {
            for (size_t k = 0U; k < 3U; k++) {
                aat.m[r][k] += c->axis_B[i].v[r] * c->axis_B[i].v[k];
            }
        }
    }
    return adcs_mat3_inverse(aat, inv);
}

adcs_status_t adcs_wheels_init(adcs_wheels_t *self, const adcs_wheels_config_t *config)
{
    const adcs_wheels_config_t *cfg = (config != NULL) ? config : &adcs_wheels_config_default;
    adcs_wheels_config_t c;
    adcs_mat3_t inv;
    adcs_status_t st = (self == NULL) ? ADCS_ERR_NULL : wheels_check_config(cfg, &c);

    if (st == ADCS_OK) {
        st = axes_gram_inverse(&c, &inv);
    }
    if (st == ADCS_OK) {
        (void)memset(self, 0, sizeof(*self));
        self->config = c;
        /* the allocation -A^T (A A^T)^-1, a row per wheel ((A A^T)^-1 is symmetric) */
        for (size_t i = 0U; i < c.n; i++) {
            adcs_vec3_t row = adcs_mat3_mul_vec(inv, c.axis_B[i]);
            for (size_t k = 0U; k < 3U; k++) {
                self->alloc[(i * 3U) + k] = -row.v[k];
            }
        }
        self->ready = true;
    }
    return st;
}

/**
 * The largest s in [0, 1] with -w_max <= w + s a <= w_max, a being the speed
 * change the full command would make over the period (0 when it only accelerates
 * a wheel already beyond the limit; deceleration is always allowed).
 */
static double speed_scale(double w, double a, double w_max)
{
    double s = 1.0;

    if (a > 0.0) {
        s = (w_max - w) / a;
    } else if (a < 0.0) {
        s = (w_max + w) / -a;
    } else {
        /* no change of speed */
    }
    return fmin(1.0, fmax(0.0, s));
}

adcs_status_t adcs_wheels_allocate(const adcs_wheels_t *self, adcs_vec3_t torque_B_Nm,
                                   const double *speed_radps, double dt_s, adcs_wheels_cmd_t *cmd)
{
    adcs_status_t st = ADCS_OK;

    if ((self == NULL) || (speed_radps == NULL) || (cmd == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(torque_B_Nm) || !adcs_array_isfinite(speed_radps, self->config.n) ||
               !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if (!(dt_s > 0.0)) {
        st = ADCS_ERR_RANGE;
    } else {
        const adcs_wheels_config_t *c = &self->config;
        adcs_wheels_cmd_t out;
        double s = 1.0;
        (void)memset(&out, 0, sizeof(out));
        for (size_t i = 0U; i < c->n; i++) {
            double t = (self->alloc[i * 3U] * torque_B_Nm.v[0]) + (self->alloc[(i * 3U) + 1U] * torque_B_Nm.v[1]) +
                       (self->alloc[(i * 3U) + 2U] * torque_B_Nm.v[2]);
            out.torque_Nm[i] = t;
            if (fabs(t) > c->max_torque_Nm) {
                s = fmin(s, c->max_torque_Nm / fabs(t));
            }
            s = fmin(s, speed_scale(speed_radps[i], (t * dt_s) / c->inertia_kgm2, c->max_speed_radps));
        }
        out.torque_B_Nm = adcs_vec3(0.0, 0.0, 0.0);
        for (size_t i = 0U; i < c->n; i++) {
            const double f = calibrated_friction(c, speed_radps[i]) + (self->observed ? self->friction_Nm[i] : 0.0);
            out.torque_Nm[i] *= s;
            out.torque_B_Nm = adcs_vec3_sub(out.torque_B_Nm, adcs_vec3_scale(c->axis_B[i], out.torque_Nm[i]));
            /* the motor also overcomes the bearing's friction, within the torque limit */
            out.torque_Nm[i] = fmax(-c->max_torque_Nm, fmin(c->max_torque_Nm, out.torque_Nm[i] + f));
            out.net_Nm[i] = out.torque_Nm[i] - f;
        }
        out.shortfall_B_Nm = adcs_vec3_sub(torque_B_Nm, out.torque_B_Nm);
        out.scale = s;
        out.limited = (s < 1.0);
        *cmd = out;
    }
    return st;
}

/**
 * Wheel i's residual over one sample: the command less what accelerated it (accel [rad/s^2],
 * inertial) less the calibrated friction at the mean speed w_mid, low-passed; the failure test.
 */
static void observe_one(adcs_wheels_t *self, size_t i, double w_mid, double accel, double dt_s)
{
    const adcs_wheels_config_t *c = &self->config;
    const uint32_t bit = (uint32_t)1U << (uint32_t)i;
    double r = (self->cmd_prev_Nm[i] - (c->inertia_kgm2 * accel)) - calibrated_friction(c, w_mid);

    if (fabs(r) <= (2.0 * c->max_torque_Nm)) {
        /* (beyond it, more than any motor and friction could: a tachometer glitch, not learnt) */
        double next = self->friction_Nm[i] + ((dt_s / (c->friction_time_constant_s + dt_s)) * (r - self->friction_Nm[i]));
        self->friction_Nm[i] = fmax(-c->max_torque_Nm, fmin(c->max_torque_Nm, next));
    }
    if ((c->fail_residual_Nm > 0.0) && (fabs(self->friction_Nm[i]) >= c->fail_residual_Nm)) {
        self->failed |= bit; /* commanded torque that does not accelerate it */
    }
    if ((self->failed & bit) != 0U) {
        self->friction_Nm[i] = 0.0;
    }
}

adcs_status_t adcs_wheels_observe(adcs_wheels_t *self, const double *speed_radps, adcs_vec3_t omega_B_radps,
                                  double dt_s)
{
    adcs_status_t st = ADCS_OK;

    if ((self == NULL) || (speed_radps == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_array_isfinite(speed_radps, self->config.n) || !adcs_vec3_isfinite(omega_B_radps) ||
               !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
        self->have_prev = false;
        self->observed = false;
    } else if (!(dt_s > 0.0) || (dt_s > 1.0)) {
        st = ADCS_ERR_RANGE;
        self->have_prev = false;
        self->observed = false;
    } else {
        const adcs_wheels_config_t *c = &self->config;
        self->observed = self->have_prev && (c->friction_time_constant_s > 0.0);
        if (self->observed) {
            adcs_vec3_t dw = adcs_vec3_sub(omega_B_radps, self->omega_prev_B_radps);
            for (size_t i = 0U; i < c->n; i++) {
                double accel = ((speed_radps[i] - self->speed_prev_radps[i]) + adcs_vec3_dot(c->axis_B[i], dw)) / dt_s;
                observe_one(self, i, 0.5 * (speed_radps[i] + self->speed_prev_radps[i]), accel, dt_s);
            }
        }
        for (size_t i = 0U; i < c->n; i++) {
            self->speed_prev_radps[i] = speed_radps[i];
        }
        self->omega_prev_B_radps = omega_B_radps;
        self->have_prev = true;
    }
    return st;
}

void adcs_wheels_commanded(adcs_wheels_t *self, const adcs_wheels_cmd_t *cmd)
{
    if (self != NULL) {
        if (cmd == NULL) {
            self->have_prev = false;
            self->observed = false;
        } else {
            (void)memcpy(self->cmd_prev_Nm, cmd->torque_Nm, sizeof(self->cmd_prev_Nm));
        }
    }
}

adcs_vec3_t adcs_wheels_momentum(const adcs_wheels_t *self, const double *speed_radps)
{
    adcs_vec3_t h = adcs_vec3(0.0, 0.0, 0.0);

    if ((self != NULL) && (speed_radps != NULL) && self->ready) {
        for (size_t i = 0U; i < self->config.n; i++) {
            h = adcs_vec3_add(h, adcs_vec3_scale(self->config.axis_B[i], self->config.inertia_kgm2 * speed_radps[i]));
        }
    }
    return h;
}
