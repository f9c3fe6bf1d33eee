/**
 * @file adcs_com.c
 * @brief Centre-of-mass offset estimation (see adcs_com.h).
 */
#include "adcs/adcs_com.h"
#include "adcs_kalman.h"

#include <math.h>
#include <string.h>

const adcs_com_config_t adcs_com_config_default = {
    22.61,   /* mass_kg */
    9.80665, /* g_mps2 */
    2e-3,    /* sigma_torque_Nm */
    1e-14,   /* q_m2_per_s */
    1e-4,    /* sigma_r0_m */
    0.1,     /* balance_mass_kg */
    10.0,    /* max_dt_s */
    0.2,     /* move_sigma_frac */
};

adcs_status_t adcs_com_init(adcs_com_t *self, const adcs_com_config_t *config)
{
    const adcs_com_config_t *c = (config != NULL) ? config : &adcs_com_config_default;
    const double v[8] = {c->mass_kg, c->g_mps2, c->sigma_torque_Nm, c->q_m2_per_s,
                         c->sigma_r0_m, c->balance_mass_kg, c->max_dt_s, c->move_sigma_frac};
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_array_isfinite(v, 8U)) {
        st = ADCS_ERR_NANINF;
    } else if (!(c->mass_kg > 0.0) || !(c->g_mps2 > 0.0) || !(c->sigma_torque_Nm > 0.0) ||
               !(c->q_m2_per_s >= 0.0) || !(c->sigma_r0_m > 0.0) || !(c->balance_mass_kg > 0.0) ||
               !(c->max_dt_s > 0.0) || !(c->move_sigma_frac >= 0.0)) {
        st = ADCS_ERR_RANGE;
    } else {
        (void)memset(self, 0, sizeof(*self));
        self->config = *c;
        self->P_m2 = adcs_mat3_scale(adcs_mat3_identity(), c->sigma_r0_m * c->sigma_r0_m);
        self->ready = true;
    }
    return st;
}

/** The KF update with y = H_meas r + noise, H_meas = -m g [u x]. */
static adcs_status_t com_kf_update(adcs_com_t *self, adcs_vec3_t y, adcs_vec3_t u, double dt)
{
    const double mg = self->config.mass_kg * self->config.g_mps2;
    const double r_var = self->config.sigma_torque_Nm * self->config.sigma_torque_Nm;
    const double r[9] = {r_var, 0.0, 0.0, 0.0, r_var, 0.0, 0.0, 0.0, r_var};
    adcs_mat3_t h = adcs_mat3_scale(adcs_mat3_skew(u), -mg);
    adcs_mat3_t p = adcs_mat3_add(self->P_m2, adcs_mat3_scale(adcs_mat3_identity(), self->config.q_m2_per_s * dt));
    double k[9];
    double p_new[9];
    adcs_status_t st = adcs_kalman_gain(&p.m[0][0], &h.m[0][0], r, 3U, 3U, k, NULL);

    if (st == ADCS_OK) {
        st = adcs_kalman_joseph(&p.m[0][0], k, &h.m[0][0], r, 3U, 3U, p_new);
    }
    if (st == ADCS_OK) {
        adcs_vec3_t nu = adcs_vec3_sub(y, adcs_mat3_mul_vec(h, self->r_cm_B_m));
        adcs_vec3_t dr;
        for (size_t i = 0U; i < 3U; i++) {
            dr.v[i] = (k[i * 3U] * nu.v[0]) + (k[(i * 3U) + 1U] * nu.v[1]) + (k[(i * 3U) + 2U] * nu.v[2]);
        }
        self->r_cm_B_m = adcs_vec3_add(self->r_cm_B_m, dr);
        (void)memcpy(&self->P_m2.m[0][0], p_new, sizeof(p_new));
    }
    return st;
}

adcs_status_t adcs_com_update(adcs_com_t *self, adcs_vec3_t omega_BN_B, adcs_vec3_t h_w_B_Nms,
                              adcs_mat3_t J_B_kgm2, adcs_vec3_t u_down_B, double dt_s)
{
    adcs_status_t st = ADCS_OK;
    adcs_vec3_t u;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(omega_BN_B) || !adcs_vec3_isfinite(h_w_B_Nms) ||
               !adcs_mat3_isfinite(J_B_kgm2) || !adcs_vec3_isfinite(u_down_B) || !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if (self->have_prev && (!(dt_s > 0.0) || (dt_s > self->config.max_dt_s))) {
        st = ADCS_ERR_RANGE;
    } else {
        st = adcs_vec3_normalise(u_down_B, &u);
    }
    if (st == ADCS_OK) {
        adcs_com_t next = *self;
        adcs_vec3_t h_now = adcs_vec3_add(adcs_mat3_mul_vec(J_B_kgm2, omega_BN_B), h_w_B_Nms);
        if (self->have_prev) {
            /* the midpoint rule for omega x H and for the gravity direction */
            adcs_vec3_t h_mid = adcs_vec3_scale(adcs_vec3_add(h_now, self->H_prev_Nms), 0.5);
            adcs_vec3_t w_mid = adcs_vec3_scale(adcs_vec3_add(omega_BN_B, self->omega_prev), 0.5);
            adcs_vec3_t u_mid;
            adcs_vec3_t y = adcs_vec3_add(adcs_vec3_scale(adcs_vec3_sub(h_now, self->H_prev_Nms), 1.0 / dt_s),
                                          adcs_vec3_cross(w_mid, h_mid));
            st = adcs_vec3_normalise(adcs_vec3_add(u, self->u_prev_B), &u_mid);
            if (st == ADCS_OK) {
                st = com_kf_update(&next, y, u_mid, dt_s);
            }
        }
        if (st == ADCS_OK) {
            next.H_prev_Nms = h_now;
            next.omega_prev = omega_BN_B;
            next.u_prev_B = u;
            next.have_prev = true;
            *self = next;
        }
    }
    return st;
}

void adcs_com_skip(adcs_com_t *self)
{
    if (self != NULL) {
        self->have_prev = false;
    }
}

adcs_vec3_t adcs_com_torque(const adcs_com_t *self, adcs_vec3_t u_down_B)
{
    adcs_vec3_t t = adcs_vec3(0.0, 0.0, 0.0);

    if ((self != NULL) && self->ready) {
        t = adcs_vec3_scale(adcs_vec3_cross(self->r_cm_B_m, u_down_B), self->config.mass_kg * self->config.g_mps2);
    }
    return t;
}

adcs_vec3_t adcs_com_offset_known(const adcs_com_t *self)
{
    adcs_vec3_t r = adcs_vec3(0.0, 0.0, 0.0);

    if ((self != NULL) && self->ready) {
        for (size_t i = 0U; i < 3U; i++) {
            double e2 = self->r_cm_B_m.v[i] * self->r_cm_B_m.v[i];
            double d = e2 + self->P_m2.m[i][i];
            r.v[i] = (d > 0.0) ? (self->r_cm_B_m.v[i] * (e2 / d)) : 0.0;
        }
    }
    return r;
}

adcs_vec3_t adcs_com_torque_known(const adcs_com_t *self, adcs_vec3_t u_down_B)
{
    adcs_vec3_t t = adcs_vec3(0.0, 0.0, 0.0);

    if ((self != NULL) && self->ready) {
        t = adcs_vec3_scale(adcs_vec3_cross(adcs_com_offset_known(self), u_down_B),
                            self->config.mass_kg * self->config.g_mps2);
    }
    return t;
}

adcs_vec3_t adcs_com_balance_mm(const adcs_com_t *self)
{
    adcs_vec3_t d = adcs_vec3(0.0, 0.0, 0.0);

    if ((self != NULL) && self->ready) {
        d = adcs_vec3_scale(self->r_cm_B_m, -1000.0 * self->config.mass_kg / self->config.balance_mass_kg);
    }
    return d;
}

/** Whether a move can be taken: the status of its checks. */
static adcs_status_t check_move(const adcs_com_t *self, adcs_vec3_t d_mm)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_array_isfinite(d_mm.v, 3U)) {
        st = ADCS_ERR_NANINF;
    } else if ((fabs(d_mm.v[0]) > 1e3) || (fabs(d_mm.v[1]) > 1e3) || (fabs(d_mm.v[2]) > 1e3)) {
        st = ADCS_ERR_RANGE;
    } else {
        /* valid */
    }
    return st;
}

/** The CoM's shift [m] for a move of the masses by d_mm [mm]. */
static adcs_vec3_t shift_of(const adcs_com_t *self, adcs_vec3_t d_mm)
{
    return adcs_vec3_scale(d_mm, 1e-3 * self->config.balance_mass_kg / self->config.mass_kg);
}

adcs_status_t adcs_com_move_started(adcs_com_t *self, adcs_vec3_t d_mm)
{
    adcs_status_t st = check_move(self, d_mm);

    if (st == ADCS_OK) {
        adcs_vec3_t shift_m = shift_of(self, d_mm);
        for (size_t i = 0U; i < 3U; i++) {
            double s = self->config.move_sigma_frac * shift_m.v[i];
            self->P_m2.m[i][i] += s * s;
        }
    }
    return st;
}

adcs_status_t adcs_com_masses_stepped(adcs_com_t *self, adcs_vec3_t step_mm)
{
    adcs_status_t st = check_move(self, step_mm);

    if (st == ADCS_OK) {
        self->r_cm_B_m = adcs_vec3_add(self->r_cm_B_m, shift_of(self, step_mm));
    }
    return st;
}

adcs_status_t adcs_com_masses_moved(adcs_com_t *self, adcs_vec3_t d_mm)
{
    adcs_status_t st = adcs_com_move_started(self, d_mm);

    if (st == ADCS_OK) {
        st = adcs_com_masses_stepped(self, d_mm);
    }
    return st;
}
