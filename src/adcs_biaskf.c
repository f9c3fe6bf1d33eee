/**
 * @file adcs_biaskf.c
 * @brief Magnetometer bias Kalman filter (see adcs_biaskf.h).
 */
#include "adcs/adcs_biaskf.h"
#include "adcs_kalman.h"

#include <math.h>

const adcs_biaskf_config_t adcs_biaskf_config_default = {
    100.0,                    /* sigma_meas_nT */
    0.014518 * 100.0 * 100.0, /* q_ub_nT2_per_s2 */
    5000.0 * 5000.0,          /* p0_nT2: biases of several uT, as the paper injects, within 1 sigma */
    {{0.0, 0.0, 0.0}},        /* bias0_B_nT */
    10.0,                     /* max_dt_s */
};

static adcs_status_t biaskf_check_config(const adcs_biaskf_config_t *c)
{
    adcs_status_t st = ADCS_OK;

    if (!adcs_isfinite(c->sigma_meas_nT) || !adcs_isfinite(c->q_ub_nT2_per_s2) ||
        !adcs_isfinite(c->p0_nT2) || !adcs_vec3_isfinite(c->bias0_B_nT) ||
        !adcs_isfinite(c->max_dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if (!(c->sigma_meas_nT > 0.0) || !(c->q_ub_nT2_per_s2 >= 0.0) || !(c->p0_nT2 > 0.0) ||
               !(c->max_dt_s > 0.0)) {
        st = ADCS_ERR_RANGE;
    } else {
        /* valid */
    }
    return st;
}

adcs_status_t adcs_biaskf_init(adcs_biaskf_t *self, const adcs_biaskf_config_t *config)
{
    const adcs_biaskf_config_t *cfg = (config != NULL) ? config : &adcs_biaskf_config_default;
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        st = biaskf_check_config(cfg);
    }
    if (st == ADCS_OK) {
        self->config = *cfg;
        self->bias_B_nT = cfg->bias0_B_nT;
        self->P_nT2 = adcs_mat3_scale(adcs_mat3_identity(), cfg->p0_nT2);
        self->ready = true;
        self->anchored = false;
    }
    return st;
}

/** Write a symmetrised update into the state when it is finite; the status of the attempt. */
static adcs_status_t biaskf_commit(adcs_biaskf_t *self, adcs_vec3_t b_new, adcs_mat3_t p_new)
{
    adcs_status_t st = adcs_kalman_symmetrise(&p_new.m[0][0], 3U);

    if ((st == ADCS_OK) && adcs_vec3_isfinite(b_new)) { /* p_new: finite, or symmetrise refused it */
        self->bias_B_nT = b_new;
        self->P_nT2 = p_new;
    } else if (st == ADCS_OK) {
        st = ADCS_ERR_NANINF;
    } else {
        /* reported by symmetrise */
    }
    return st;
}

adcs_status_t adcs_biaskf_update(adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT,
                                 adcs_vec3_t mag_model_B_nT, double dt_s)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(mag_meas_B_nT) || !adcs_vec3_isfinite(mag_model_B_nT) ||
               !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if ((dt_s < 0.0) || (dt_s > self->config.max_dt_s)) {
        st = ADCS_ERR_RANGE;
    } else {
        const double r = self->config.sigma_meas_nT * self->config.sigma_meas_nT;
        adcs_mat3_t p_pred = adcs_mat3_add(
            self->P_nT2, adcs_mat3_scale(adcs_mat3_identity(), dt_s * dt_s * self->config.q_ub_nT2_per_s2));
        adcs_mat3_t s = adcs_mat3_add(p_pred, adcs_mat3_scale(adcs_mat3_identity(), r));
        adcs_mat3_t s_inv;
        st = adcs_matn_spd_inverse(&s.m[0][0], 3U, &s_inv.m[0][0]);
        if (st == ADCS_OK) {
            adcs_mat3_t k = adcs_mat3_mul(p_pred, s_inv);
            adcs_mat3_t i_k = adcs_mat3_add(adcs_mat3_identity(), adcs_mat3_scale(k, -1.0));
            adcs_vec3_t innov = adcs_vec3_sub(adcs_vec3_sub(mag_meas_B_nT, mag_model_B_nT), self->bias_B_nT);
            adcs_mat3_t p_new = adcs_mat3_add(
                adcs_mat3_mul(i_k, adcs_mat3_mul(p_pred, adcs_mat3_transpose(i_k))),
                adcs_mat3_scale(adcs_mat3_mul(k, adcs_mat3_transpose(k)), r));
            st = biaskf_commit(self, adcs_vec3_add(self->bias_B_nT, adcs_mat3_mul_vec(k, innov)), p_new);
            if (st == ADCS_OK) {
                self->anchored = true;
            }
        }
    }
    return st;
}

/** The attitude-free updates' prediction over dt: P + dt^2 Q_ub I, or P once anchored (no random walk). */
static adcs_mat3_t predicted(const adcs_biaskf_t *self, double dt_s)
{
    return self->anchored ? self->P_nT2
                          : adcs_mat3_add(self->P_nT2, adcs_mat3_scale(adcs_mat3_identity(),
                                                                       dt_s * dt_s * self->config.q_ub_nT2_per_s2));
}

/**
 * One scalar measurement with H = h^T, innovation nu and variance r on the predicted P, in
 * Joseph form; the state is written only when the result is finite.
 */
static adcs_status_t scalar_update(adcs_biaskf_t *self, adcs_mat3_t p_pred, adcs_vec3_t h, double nu, double r)
{
    adcs_vec3_t ph = adcs_mat3_mul_vec(p_pred, h);
    double s_inn = adcs_vec3_dot(h, ph) + r;
    adcs_status_t st = (s_inn > 0.0) ? ADCS_OK : ADCS_ERR_SINGULAR;

    if (st == ADCS_OK) {
        adcs_vec3_t k = adcs_vec3_scale(ph, 1.0 / s_inn);
        adcs_vec3_t b_new = adcs_vec3_add(self->bias_B_nT, adcs_vec3_scale(k, nu));
        adcs_mat3_t i_kh = adcs_mat3_identity();
        adcs_mat3_t p_new;
        for (size_t i = 0U; i < 3U; i++) {
            for (size_t j = 0U; j < 3U; j++) {
                i_kh.m[i][j] -= k.v[i] * h.v[j];
            }
        }
        p_new = adcs_mat3_mul(i_kh, adcs_mat3_mul(p_pred, adcs_mat3_transpose(i_kh)));
        for (size_t i = 0U; i < 3U; i++) {
            for (size_t j = 0U; j < 3U; j++) {
                p_new.m[i][j] += k.v[i] * k.v[j] * r;
            }
        }
        st = biaskf_commit(self, b_new, p_new);
    }
    return st;
}

adcs_status_t adcs_biaskf_update_magnitude(adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT, double ref_norm_nT,
                                           double dt_s)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(mag_meas_B_nT) || !adcs_isfinite(ref_norm_nT) || !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if ((dt_s < 0.0) || (dt_s > self->config.max_dt_s) || !(ref_norm_nT > 0.0)) {
        st = ADCS_ERR_RANGE;
    } else {
        adcs_mat3_t p_pred = predicted(self, dt_s);
        adcs_vec3_t d = adcs_vec3_sub(mag_meas_B_nT, self->bias_B_nT); /* the field as the estimate has it */
        double d2 = adcs_vec3_dot(d, d);
        /* the error e = b - b^ enters as nu = H e - |e|^2: its second-order term's variance,
         * 2 tr P^2 (a Gaussian e), is taken into R; its mean, tr P, is not added to the
         * innovation (with the prior's P it pushed the first updates thousands of nT along the
         * field, and at a site whose field is nearly vertical the estimate ran to the mirror
         * solution) */
        adcs_mat3_t p2 = adcs_mat3_mul(p_pred, p_pred);
        double tr_p2 = (p2.m[0][0] + p2.m[1][1]) + p2.m[2][2];
        double r = (4.0 * d2 * self->config.sigma_meas_nT * self->config.sigma_meas_nT) + (2.0 * tr_p2);
        st = (d2 > 0.0) ? scalar_update(self, p_pred, adcs_vec3_scale(d, 2.0),
                                        (d2 - (ref_norm_nT * ref_norm_nT)), r)
                        : ADCS_ERR_SINGULAR;
    }
    return st;
}

adcs_status_t adcs_biaskf_update_along(adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT, adcs_vec3_t u_B,
                                       double along_nT, double sigma_c_nT, double dt_s)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(mag_meas_B_nT) || !adcs_vec3_isfinite(u_B) || !adcs_isfinite(along_nT) ||
               !adcs_isfinite(sigma_c_nT) || !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if ((dt_s < 0.0) || (dt_s > self->config.max_dt_s) || !(sigma_c_nT >= 0.0) ||
               (fabs(adcs_vec3_norm(u_B) - 1.0) > 1e-6)) {
        st = ADCS_ERR_RANGE;
    } else {
        double r = (self->config.sigma_meas_nT * self->config.sigma_meas_nT) + (sigma_c_nT * sigma_c_nT);
        double nu = adcs_vec3_dot(adcs_vec3_sub(mag_meas_B_nT, self->bias_B_nT), u_B) - along_nT;
        st = scalar_update(self, predicted(self, dt_s), u_B, nu, r);
    }
    return st;
}

adcs_status_t adcs_biaskf_weighted(const adcs_biaskf_t *self, adcs_vec3_t other_B_nT, const adcs_mat3_t *P_other_nT2,
                                   double chi2_max, adcs_vec3_t *bias_B_nT)
{
    adcs_status_t st = ADCS_OK;
    adcs_mat3_t inv;

    if ((self == NULL) || (P_other_nT2 == NULL) || (bias_B_nT == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(other_B_nT) || !adcs_mat3_isfinite(*P_other_nT2) || !adcs_isfinite(chi2_max)) {
        st = ADCS_ERR_NANINF;
    } else if (chi2_max <= 0.0) {
        st = ADCS_ERR_RANGE;
    } else {
        st = adcs_mat3_inverse(adcs_mat3_add(self->P_nT2, *P_other_nT2), &inv);
    }
    if (st == ADCS_OK) {
        /* b^ + P ((P + P_o)^-1 d), d = b_o - b^, once d' (P + P_o)^-1 d is within the gate */
        adcs_vec3_t d = adcs_vec3_sub(other_B_nT, self->bias_B_nT);
        adcs_vec3_t w = adcs_mat3_mul_vec(inv, d);
        if (adcs_vec3_dot(d, w) > chi2_max) {
            st = ADCS_ERR_RANGE;
        } else {
            *bias_B_nT = adcs_vec3_add(self->bias_B_nT, adcs_mat3_mul_vec(self->P_nT2, w));
        }
    }
    return st;
}

adcs_status_t adcs_biaskf_correct(const adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT,
                                  adcs_vec3_t *mag_corr_B_nT)
{
    adcs_status_t st = ADCS_OK;

    if ((self == NULL) || (mag_corr_B_nT == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(mag_meas_B_nT)) {
        st = ADCS_ERR_NANINF;
    } else {
        *mag_corr_B_nT = adcs_vec3_sub(mag_meas_B_nT, self->bias_B_nT);
    }
    return st;
}
