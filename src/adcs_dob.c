/**
 * @file adcs_dob.c
 * @brief The disturbance-torque observer (see adcs_dob.h).
 */
#include "adcs/adcs_dob.h"

#include <string.h>

const adcs_dob_config_t adcs_dob_config_default = {
    5.0,   /* time_constant_s */
    5e-3,  /* max_torque_Nm */
    1.0,   /* max_dt_s */
    5U,    /* stuck_samples */
};

adcs_status_t adcs_dob_init(adcs_dob_t *self, const adcs_dob_config_t *config)
{
    adcs_status_t st = ADCS_OK;
    const adcs_dob_config_t *c = (config != NULL) ? config : &adcs_dob_config_default;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_isfinite(c->time_constant_s) || !adcs_isfinite(c->max_torque_Nm) ||
               !adcs_isfinite(c->max_dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if (!(c->time_constant_s > 0.0) || !(c->max_torque_Nm > 0.0) || !(c->max_dt_s > 0.0) ||
               (c->stuck_samples < 2U)) {
        st = ADCS_ERR_RANGE;
    } else {
        (void)memset(self, 0, sizeof(*self));
        self->config = *c;
        self->ready = true;
    }
    return st;
}

/** One disturbance sample since the previous rate, into the low-pass (a non-finite result is dropped). */
static void dob_learn(adcs_dob_t *self, adcs_vec3_t omega_B_radps, adcs_vec3_t h_w_B_Nms, adcs_mat3_t J_B_kgm2,
                      double dt_s)
{
    adcs_vec3_t w_m = adcs_vec3_scale(adcs_vec3_add(omega_B_radps, self->omega_prev_B_radps), 0.5);
    adcs_vec3_t H = adcs_vec3_add(adcs_mat3_mul_vec(J_B_kgm2, w_m), h_w_B_Nms);
    adcs_vec3_t dw = adcs_vec3_scale(adcs_vec3_sub(omega_B_radps, self->omega_prev_B_radps), 1.0 / dt_s);
    adcs_vec3_t z = adcs_vec3_sub(adcs_vec3_add(adcs_mat3_mul_vec(J_B_kgm2, dw), adcs_vec3_cross(w_m, H)),
                                  self->torque_B_Nm);
    double g = dt_s / (self->config.time_constant_s + dt_s);
    adcs_vec3_t d = adcs_vec3_add(self->d_B_Nm, adcs_vec3_scale(adcs_vec3_sub(z, self->d_B_Nm), g));

    if (adcs_vec3_isfinite(d)) {
        for (size_t i = 0U; i < 3U; i++) {
            double lim = self->config.max_torque_Nm;
            self->d_B_Nm.v[i] = (d.v[i] > lim) ? lim : ((d.v[i] < -lim) ? -lim : d.v[i]);
        }
    }
}

/** Whether an axis of the raw reading repeats the previous one exactly. */
static bool repeats(const adcs_dob_t *self, adcs_vec3_t raw_B_radps)
{
    return self->have_prev && ((raw_B_radps.v[0] == self->raw_prev_B_radps.v[0]) ||
                               (raw_B_radps.v[1] == self->raw_prev_B_radps.v[1]) ||
                               (raw_B_radps.v[2] == self->raw_prev_B_radps.v[2]));
}

adcs_status_t adcs_dob_update(adcs_dob_t *self, adcs_vec3_t omega_B_radps, adcs_vec3_t raw_B_radps,
                              adcs_vec3_t h_w_B_Nms, adcs_mat3_t J_B_kgm2, double dt_s)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(omega_B_radps) || !adcs_vec3_isfinite(raw_B_radps) ||
               !adcs_vec3_isfinite(h_w_B_Nms) || !adcs_mat3_isfinite(J_B_kgm2) || !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else {
        bool in_range = (dt_s > 0.0) && (dt_s <= self->config.max_dt_s);
        self->repeat_run = repeats(self, raw_B_radps) ? (self->repeat_run + 1U) : 0U;
        if (!in_range) {
            st = ADCS_ERR_RANGE;
        } else if (self->have_prev && ((self->repeat_run + 1U) < self->config.stuck_samples)) {
            dob_learn(self, omega_B_radps, h_w_B_Nms, J_B_kgm2, dt_s);
        } else {
            /* the first sample, or an axis stuck: d held */
        }
        self->omega_prev_B_radps = omega_B_radps;
        self->raw_prev_B_radps = raw_B_radps;
        self->have_prev = true;
    }
    return st;
}

void adcs_dob_commanded(adcs_dob_t *self, adcs_vec3_t torque_B_Nm)
{
    if (self != NULL) {
        if (adcs_vec3_isfinite(torque_B_Nm)) {
            self->torque_B_Nm = torque_B_Nm;
        } else {
            self->have_prev = false;
        }
    }
}

void adcs_dob_gap(adcs_dob_t *self)
{
    if (self != NULL) {
        self->have_prev = false;
    }
}
