/**
 * @file adcs_mekf.c
 * @brief Multiplicative EKF with gyro and magnetometer biases (see adcs_mekf.h).
 */
#include "adcs/adcs_mekf.h"
#include "adcs_kalman.h"

#include <math.h>
#include <string.h>

#define NX ADCS_MEKF_NX
#define NX2 (ADCS_MEKF_NX * ADCS_MEKF_NX)
/** The leading states, the attitude and the gyro bias; the magnetometer bias's follow. */
#define NL ((size_t)6U)

const adcs_mekf_config_t adcs_mekf_config_default = {
    100.0,   /* sigma_mag_nT */
    0.005,   /* sigma_sun_rad */
    1e-4,    /* sigma_v_rad_per_rts */
    1e-6,    /* sigma_u_radps_per_rts */
    1.0,     /* sigma_b_nT_per_rts */
    5e-4,    /* sigma_gyro_bias0_radps */
    5000.0,  /* sigma_mag_bias0_nT */
    16.27,   /* gate_chi2: 99.9% for 3 dof */
    10.0,    /* max_dt_s */
};

/** The position of P_ij (i <= j) in the stored upper triangle. */
static size_t upper_index(size_t i, size_t j)
{
    return ((i * ((2U * NX) + 1U - i)) / 2U) + (j - i); /* row i starts after the rows of NX, NX - 1, ... */
}

/** The whole 9 x 9 from the stored triangle. */
static void unpack(const double *upper, double *p)
{
    for (size_t i = 0U; i < NX; i++) {
        for (size_t j = i; j < NX; j++) {
            double v = upper[upper_index(i, j)];
            p[(i * NX) + j] = v;
            p[(j * NX) + i] = v;
        }
    }
}

/** The stored triangle of a symmetric 9 x 9 (every update leaves it symmetric to the bit). */
static void pack(const double *p, double *upper)
{
    for (size_t i = 0U; i < NX; i++) {
        for (size_t j = i; j < NX; j++) {
            upper[upper_index(i, j)] = p[(i * NX) + j];
        }
    }
}

static adcs_status_t mekf_check_config(const adcs_mekf_config_t *c)
{
    adcs_status_t st = ADCS_OK;
    const double v[9] = {c->sigma_mag_nT,          c->sigma_sun_rad,         c->sigma_v_rad_per_rts,
                         c->sigma_u_radps_per_rts, c->sigma_b_nT_per_rts,    c->sigma_gyro_bias0_radps,
                         c->sigma_mag_bias0_nT,    c->gate_chi2,             c->max_dt_s};

    if (!adcs_array_isfinite(v, 9U)) {
        st = ADCS_ERR_NANINF;
    } else if (!(c->sigma_mag_nT > 0.0) || !(c->sigma_sun_rad > 0.0) ||
               !(c->sigma_v_rad_per_rts > 0.0) || !(c->sigma_u_radps_per_rts >= 0.0) ||
               !(c->sigma_b_nT_per_rts >= 0.0) || !(c->sigma_gyro_bias0_radps > 0.0) ||
               !(c->sigma_mag_bias0_nT > 0.0) || !(c->gate_chi2 > 0.0) || !(c->max_dt_s > 0.0)) {
        st = ADCS_ERR_RANGE;
    } else {
        /* valid */
    }
    return st;
}

adcs_status_t adcs_mekf_init(adcs_mekf_t *self, const adcs_mekf_config_t *config)
{
    const adcs_mekf_config_t *cfg = (config != NULL) ? config : &adcs_mekf_config_default;
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        st = mekf_check_config(cfg);
    }
    if (st == ADCS_OK) {
        (void)memset(self, 0, sizeof(*self));
        self->config = *cfg;
        self->q_BN = adcs_quat_identity();
        self->ready = true;
    }
    return st;
}

adcs_status_t adcs_mekf_start(adcs_mekf_t *self, adcs_quat_t q_BN, adcs_mat3_t P_B_rad2)
{
    adcs_status_t st = ADCS_OK;
    adcs_quat_t q;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_mat3_isfinite(P_B_rad2)) {
        st = ADCS_ERR_NANINF;
    } else {
        st = adcs_quat_normalise(q_BN, &q);
    }
    if (st == ADCS_OK) {
        double l[9];
        st = adcs_kalman_cholesky(&P_B_rad2.m[0][0], 3U, l); /* SPD? (finite) */
    }
    if (st == ADCS_OK) {
        const double sb = self->config.sigma_gyro_bias0_radps;
        const double sm = self->config.sigma_mag_bias0_nT;
        self->q_BN = q;
        self->bias_gyro_radps = adcs_vec3(0.0, 0.0, 0.0);
        self->bias_mag_nT = adcs_vec3(0.0, 0.0, 0.0);
        (void)memset(self->P_upper, 0, sizeof(self->P_upper));
        for (size_t i = 0U; i < 3U; i++) {
            for (size_t j = i; j < 3U; j++) {
                self->P_upper[upper_index(i, j)] = 0.5 * (P_B_rad2.m[i][j] + P_B_rad2.m[j][i]);
            }
            self->P_upper[upper_index(3U + i, 3U + i)] = sb * sb;
            self->P_upper[upper_index(6U + i, 6U + i)] = sm * sm;
        }
        self->started = true;
    }
    return st;
}

/**
 * Phi P Phi^T for Phi = [[A, -dt I, 0], [0, I, 0], [0, 0, I]], by blocks: only the attitude
 * rows and columns change. With X = A P_a. - dt P_b. (the new attitude rows):
 * P'_aa = X_a A^T - dt X_b, P'_ab = X_b, P'_am = X_m, and the other attitude columns
 * P'_ia = P_ia A^T - dt P_ib for the bias rows i (160 products instead of 1,458).
 */
static void phi_p_phi_t(const double *p_in, adcs_mat3_t a, double dt_s, double *p)
{
    double x[3U * NX];

    (void)memcpy(p, p_in, NX2 * sizeof(double));
    for (size_t r = 0U; r < 3U; r++) {
        for (size_t c = 0U; c < NX; c++) {
            double v = -dt_s * p_in[((3U + r) * NX) + c];
            for (size_t k = 0U; k < 3U; k++) {
                v += a.m[r][k] * p_in[(k * NX) + c];
            }
            x[(r * NX) + c] = v;
        }
    }
    for (size_t r = 0U; r < NX; r++) {
        /* the source of row r: X for the attitude rows, P for the others */
        const double *row = (r < 3U) ? &x[r * NX] : &p_in[r * NX];
        for (size_t c = 0U; c < 3U; c++) {
            double v = -dt_s * row[3U + c];
            for (size_t k = 0U; k < 3U; k++) {
                v += row[k] * a.m[c][k];
            }
            p[(r * NX) + c] = v;
        }
        if (r < 3U) {
            for (size_t c = 3U; c < NX; c++) {
                p[(r * NX) + c] = row[c];
            }
        }
    }
}

/** P_ij of the stored triangle, in either order. */
static double p_at(const double *upper, size_t i, size_t j)
{
    return (i <= j) ? upper[upper_index(i, j)] : upper[upper_index(j, i)];
}

/** G = P_rb P_bb^-1 (NL x 3) and G P_o, from the stored triangle and P_bb^-1. */
static void bias_regression(const double *upper, const adcs_mat3_t *inv, const adcs_mat3_t *p_o, double g[NL][3],
                            double gp[NL][3])
{
    for (size_t i = 0U; i < NL; i++) {
        for (size_t j = 0U; j < 3U; j++) {
            g[i][j] = ((p_at(upper, i, NL) * inv->m[0][j]) + (p_at(upper, i, NL + 1U) * inv->m[1][j])) +
                      (p_at(upper, i, NL + 2U) * inv->m[2][j]);
        }
    }
    for (size_t i = 0U; i < NL; i++) {
        for (size_t j = 0U; j < 3U; j++) {
            gp[i][j] = ((g[i][0] * p_o->m[0][j]) + (g[i][1] * p_o->m[1][j])) + (g[i][2] * p_o->m[2][j]);
        }
    }
}

/** The conditional's covariance into the stored triangle: P_rr - G P_br + G P_o G^T, G P_o, P_o. */
static void condition_covariance(double *upper, double g[NL][3], double gp[NL][3], const adcs_mat3_t *p_o)
{
    /* P_rr first: it reads P_br, which is written after it */
    for (size_t i = 0U; i < NL; i++) {
        for (size_t j = i; j < NL; j++) {
            double v = upper[upper_index(i, j)];
            for (size_t k = 0U; k < 3U; k++) {
                v = (v - (g[i][k] * p_at(upper, NL + k, j))) + (gp[i][k] * g[j][k]);
            }
            upper[upper_index(i, j)] = v;
        }
    }
    for (size_t i = 0U; i < NL; i++) {
        for (size_t j = 0U; j < 3U; j++) {
            upper[upper_index(i, NL + j)] = gp[i][j];
        }
    }
    for (size_t i = 0U; i < 3U; i++) {
        for (size_t j = i; j < 3U; j++) {
            upper[upper_index(NL + i, NL + j)] = 0.5 * (p_o->m[i][j] + p_o->m[j][i]);
        }
    }
}

/**
 * The magnetometer bias's marginal replaced by N(b_o, P_o), the leading states' distribution given the
 * bias kept (a Gaussian's conditional): with G = P_rb P_bb^-1 (6 x 3, their regression on the bias),
 * x_r += G (b_o - b^), P_rr <- P_rr - G P_br + G P_o G^T, P_rb <- G P_o, P_bb <- P_o. A heading learnt
 * together with the filter's own bias moves with the new one; with no correlation (G = 0) only the
 * bias's states change. Nothing changes on failure (a P_bb that cannot be inverted: ADCS_ERR_SINGULAR).
 */
static adcs_status_t take_bias_marginal(adcs_mekf_t *self, adcs_vec3_t bias_nT, const adcs_mat3_t *p_o)
{
    adcs_mat3_t p_bb;
    adcs_mat3_t inv;
    adcs_status_t st;

    (void)adcs_mekf_covariance_block(self, NL, &p_bb); /* the bias block: a valid first state */
    st = adcs_mat3_inverse(p_bb, &inv);
    if (st == ADCS_OK) {
        double g[NL][3];  /* G = P_rb P_bb^-1 */
        double gp[NL][3]; /* G P_o */
        double dx[NL];    /* G (b_o - b^) */
        const adcs_vec3_t d = adcs_vec3_sub(bias_nT, self->bias_mag_nT);
        adcs_quat_t q;
        bias_regression(self->P_upper, &inv, p_o, g, gp);
        for (size_t i = 0U; i < NL; i++) {
            dx[i] = ((g[i][0] * d.v[0]) + (g[i][1] * d.v[1])) + (g[i][2] * d.v[2]);
        }
        st = adcs_quat_normalise(adcs_quat_mul(adcs_quat_from_rotvec(adcs_vec3(dx[0], dx[1], dx[2])), self->q_BN), &q);
        if (st == ADCS_OK) {
            condition_covariance(self->P_upper, g, gp, p_o);
            self->q_BN = q;
            self->bias_gyro_radps = adcs_vec3_add(self->bias_gyro_radps, adcs_vec3(dx[3], dx[4], dx[5]));
            self->bias_mag_nT = bias_nT;
        }
    }
    return st;
}

adcs_status_t adcs_mekf_set_mag_bias(adcs_mekf_t *self, adcs_vec3_t bias_nT, adcs_mat3_t P_b_nT2)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready || !self->started) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(bias_nT) || !adcs_mat3_isfinite(P_b_nT2)) {
        st = ADCS_ERR_NANINF;
    } else {
        double l[9];
        st = adcs_kalman_cholesky(&P_b_nT2.m[0][0], 3U, l); /* SPD? (finite) */
    }
    if ((st == ADCS_OK) &&
        (((P_b_nT2.m[0][0] + P_b_nT2.m[1][1]) + P_b_nT2.m[2][2]) <
         ((self->P_upper[upper_index(6U, 6U)] + self->P_upper[upper_index(7U, 7U)]) +
          self->P_upper[upper_index(8U, 8U)]))) {
        st = take_bias_marginal(self, bias_nT, &P_b_nT2);
    }
    return st;
}

adcs_status_t adcs_mekf_restart_attitude(adcs_mekf_t *self, adcs_quat_t q_BN, adcs_mat3_t P_B_rad2)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready || !self->started) {
        st = ADCS_ERR_NOT_INIT;
    } else {
        adcs_mekf_t next = *self;
        st = adcs_mekf_start(&next, q_BN, P_B_rad2); /* checks the arguments, writes nothing on failure */
        if (st == ADCS_OK) {
            /* the biases and their covariance as they were; no correlation with the new attitude */
            next.bias_gyro_radps = self->bias_gyro_radps;
            next.bias_mag_nT = self->bias_mag_nT;
            for (size_t i = 3U; i < NX; i++) {
                for (size_t j = i; j < NX; j++) {
                    next.P_upper[upper_index(i, j)] = self->P_upper[upper_index(i, j)];
                }
            }
            *self = next;
        }
    }
    return st;
}

adcs_status_t adcs_mekf_predict(adcs_mekf_t *self, adcs_vec3_t gyro_radps, double dt_s)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready || !self->started) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(gyro_radps) || !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if (!(dt_s > 0.0) || (dt_s > self->config.max_dt_s)) {
        st = ADCS_ERR_RANGE;
    } else {
        const double sv2 = self->config.sigma_v_rad_per_rts * self->config.sigma_v_rad_per_rts;
        const double su2 = self->config.sigma_u_radps_per_rts * self->config.sigma_u_radps_per_rts;
        const double sb2 = self->config.sigma_b_nT_per_rts * self->config.sigma_b_nT_per_rts;
        adcs_vec3_t w = adcs_vec3_sub(gyro_radps, self->bias_gyro_radps);
        adcs_quat_t q;
        adcs_mat3_t a_step = adcs_quat_to_dcm(adcs_quat_from_rotvec(adcs_vec3_scale(w, dt_s)));
        double p[NX2];
        st = adcs_quat_propagate(self->q_BN, w, dt_s, &q);
        if (st == ADCS_OK) {
            double p_in[NX2];
            unpack(self->P_upper, p_in);
            phi_p_phi_t(p_in, a_step, dt_s, p);
            for (size_t i = 0U; i < 3U; i++) {
                p[(i * NX) + i] += (sv2 * dt_s) + ((su2 * dt_s * dt_s * dt_s) / 3.0);
                p[(i * NX) + 3U + i] -= 0.5 * su2 * dt_s * dt_s;
                p[((3U + i) * NX) + i] -= 0.5 * su2 * dt_s * dt_s;
                p[((3U + i) * NX) + 3U + i] += su2 * dt_s;
                p[((6U + i) * NX) + 6U + i] += sb2 * dt_s;
            }
            st = adcs_kalman_symmetrise(p, NX);
        }
        if (st == ADCS_OK) {
            self->q_BN = q;
            pack(p, self->P_upper);
        }
    }
    return st;
}

/** Apply dx = K nu to the global state and take the new covariance (the reset). */
static adcs_status_t apply_correction(adcs_mekf_t *self, const double *k, const double *nu, const double *p)
{
    double dx[NX];
    adcs_quat_t q;
    adcs_status_t st;

    for (size_t i = 0U; i < NX; i++) {
        dx[i] = (k[i * 3U] * nu[0]) + (k[(i * 3U) + 1U] * nu[1]) + (k[(i * 3U) + 2U] * nu[2]);
    }
    /* fold the attitude error into q^: q^ <- dq(dtheta) (x) q^ */
    st = adcs_quat_normalise(adcs_quat_mul(adcs_quat_from_rotvec(adcs_vec3(dx[0], dx[1], dx[2])), self->q_BN), &q);
    if (st == ADCS_OK) {
        self->q_BN = q;
        self->bias_gyro_radps = adcs_vec3_add(self->bias_gyro_radps, adcs_vec3(dx[3], dx[4], dx[5]));
        self->bias_mag_nT = adcs_vec3_add(self->bias_mag_nT, adcs_vec3(dx[6], dx[7], dx[8]));
        pack(p, self->P_upper);
    }
    return st;
}

/**
 * Whether an update leaves the magnetometer-bias states apart: H's columns of them zero, and P's
 * correlations of them with the leading states zero (exactly, as the gyro-bias tracker keeps them:
 * started, propagated and measured by an attitude alone, it never correlates them).
 */
static bool bias_states_apart(const double *p, const double *h)
{
    bool apart = true;

    for (size_t j = NL; j < NX; j++) {
        for (size_t i = 0U; i < 3U; i++) {
            apart = apart && (h[(i * NX) + j] == 0.0);
        }
        for (size_t i = 0U; i < NL; i++) {
            apart = apart && (p[(i * NX) + j] == 0.0);
        }
    }
    return apart;
}

/**
 * P's leading 6 x 6 block moved in place to the start of p (row-major, 6 columns: each element moves
 * down, so that copying in order never overwrites one still to move), its bias block kept in bb;
 * H's leading 3 x 6 into h6.
 */
static void to_leading(double *p, const double *h, double *bb, double *h6)
{
    for (size_t i = 0U; i < 3U; i++) {
        for (size_t j = 0U; j < 3U; j++) {
            bb[(i * 3U) + j] = p[((NL + i) * NX) + NL + j];
        }
        for (size_t j = 0U; j < NL; j++) {
            h6[(i * NL) + j] = h[(i * NX) + j];
        }
    }
    for (size_t i = 0U; i < NL; i++) {
        for (size_t j = 0U; j < NL; j++) {
            p[(i * NL) + j] = p[(i * NX) + j];
        }
    }
}

/**
 * The inverse of to_leading(): the leading block moved back to its 9-column places (each element
 * moves up: copied from the last), the bias block from bb as bb + 0.0 and its correlations +0.0, as the
 * 9-state Joseph form writes them (a -0.0 comes out +0.0).
 */
static void from_leading(double *p, const double *bb)
{
    for (size_t n = NL * NL; n > 0U; n--) {
        size_t i = (n - 1U) / NL;
        size_t j = (n - 1U) % NL;
        p[(i * NX) + j] = p[n - 1U];
    }
    for (size_t i = 0U; i < NX; i++) {
        for (size_t j = 0U; j < NX; j++) {
            if ((i >= NL) && (j >= NL)) {
                p[(i * NX) + j] = bb[((i - NL) * 3U) + (j - NL)] + 0.0;
            } else if ((i >= NL) || (j >= NL)) {
                p[(i * NX) + j] = 0.0;
            } else {
                /* the leading block, moved back above */
            }
        }
    }
}

/**
 * The Kalman gain into k (9 x 3) and S's factor into l. With the magnetometer-bias states apart
 * (bias_states_apart; lead) p and h are the leading blocks (to_leading) and the gain's last three rows
 * come out +0.0: the 9-state kernel's numbers to the bit, since its sums leave out the exact zeros that
 * make the difference.
 */
static adcs_status_t mekf_gain(const double *p, const double *h, const double *r, bool lead, double *k, double *l)
{
    adcs_status_t st = adcs_kalman_gain(p, h, r, lead ? NL : NX, 3U, k, l); /* the leading gain: k's first rows */

    if ((st == ADCS_OK) && lead) {
        for (size_t i = NL * 3U; i < (NX * 3U); i++) {
            k[i] = 0.0;
        }
    }
    return st;
}

/**
 * Gate and apply one 3-vector measurement: innovation nu, Jacobian h (3 x 9),
 * noise covariance r (3 x 3). *accepted tells whether the gate let it in.
 */
static adcs_status_t gated_update(adcs_mekf_t *self, const double *nu, const double *h, const double *r,
                                  bool *accepted)
{
    double k[NX * 3U];
    double l[9];
    double sinv_nu[3];
    double p_now[NX2];
    double bb[9];       /* the magnetometer-bias block, while p_now holds the leading block alone */
    double h6[3U * NL]; /* H's leading block */
    bool lead;
    adcs_status_t st;

    unpack(self->P_upper, p_now);
    lead = bias_states_apart(p_now, h);
    if (lead) {
        to_leading(p_now, h, bb, h6);
    }
    st = mekf_gain(p_now, lead ? h6 : h, r, lead, k, l);

    if (st == ADCS_OK) {
        st = adcs_matn_cholesky_solve(l, nu, 3U, 1U, sinv_nu);
    }
    if (st == ADCS_OK) {
        double d2 = (nu[0] * sinv_nu[0]) + (nu[1] * sinv_nu[1]) + (nu[2] * sinv_nu[2]);
        *accepted = (d2 <= self->config.gate_chi2);
    }
    if ((st == ADCS_OK) && *accepted) {
        /* in place, written only on success; with the leading block, moved back with the bias block */
        st = adcs_kalman_joseph(p_now, k, lead ? h6 : h, r, lead ? NL : NX, 3U, p_now);
        if ((st == ADCS_OK) && lead) {
            from_leading(p_now, bb);
        }
        if (st == ADCS_OK) {
            st = apply_correction(self, k, nu, p_now);
        }
    }
    return st;
}

/** H for a vector measurement: [[(A r) x], 0, I or 0]. */
static void vector_jacobian(adcs_vec3_t a_r, bool with_mag_bias, double *h)
{
    adcs_mat3_t sk = adcs_mat3_skew(a_r);

    (void)memset(h, 0, sizeof(double) * 3U * NX);
    for (size_t i = 0U; i < 3U; i++) {
        for (size_t j = 0U; j < 3U; j++) {
            h[(i * NX) + j] = sk.m[i][j];
        }
        if (with_mag_bias) {
            h[(i * NX) + 6U + i] = 1.0;
        }
    }
}

/** Common checks of an update. */
static adcs_status_t check_update(const adcs_mekf_t *self, adcs_vec3_t meas, adcs_vec3_t ref)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready || !self->started) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(meas) || !adcs_vec3_isfinite(ref)) {
        st = ADCS_ERR_NANINF;
    } else {
        /* valid */
    }
    return st;
}

/** M_i P_t into mp (3 x 3) for the component i (mag_second_order): (1/2) (delta_xi w_y + a_x P_t,iy) - a_i P_t,xy. */
static void m_times_p(const adcs_mat3_t *pt, adcs_vec3_t a_r, const double *w, size_t i, adcs_mat3_t *mp)
{
    for (size_t x = 0U; x < 3U; x++) {
        for (size_t y = 0U; y < 3U; y++) {
            double d = (x == i) ? w[y] : 0.0;
            mp->m[x][y] = (0.5 * (d + (a_r.v[x] * pt->m[i][y]))) - (a_r.v[i] * pt->m[x][y]);
        }
    }
}

/** tr(A B) of two 3 x 3. */
static double trace_of_product(const adcs_mat3_t *a, const adcs_mat3_t *b)
{
    double t = 0.0;

    for (size_t x = 0U; x < 3U; x++) {
        for (size_t y = 0U; y < 3U; y++) {
            t += a->m[x][y] * b->m[y][x];
        }
    }
    return t;
}

/**
 * The magnetometer's model to second order in the attitude error (adcs_mekf.h): with a_r = A B_N and
 * P_t the attitude block of P, the predicted measurement's mean a_r + (1/2) (P_t - tr(P_t) I) a_r, its
 * shift returned in *shift_nT, and the covariance of the second-order term (1/2) [dtheta x]^2 a_r added
 * to r (3 x 3, row-major). That term's component i is (1/2) dtheta^T M_i dtheta, M_i = sym(e_i a_r^T)
 * - a_i I, so that Cov_ij = (1/2) tr(M_i P_t M_j P_t), with
 * (M_i P_t)_xy = (1/2) (delta_xi w_y + a_x P_t,iy) - a_i P_t,xy and w = P_t a_r.
 */
static void mag_second_order(const adcs_mekf_t *self, adcs_vec3_t a_r, adcs_vec3_t *shift_nT, double *r)
{
    adcs_mat3_t pt;
    double w[3];
    adcs_mat3_t mp[3]; /* M_i P_t for each component i */
    double tr;

    (void)adcs_mekf_covariance_block(self, 0U, &pt); /* the attitude block: a valid first state */
    tr = (pt.m[0][0] + pt.m[1][1]) + pt.m[2][2];
    for (size_t i = 0U; i < 3U; i++) {
        w[i] = ((pt.m[i][0] * a_r.v[0]) + (pt.m[i][1] * a_r.v[1])) + (pt.m[i][2] * a_r.v[2]);
        shift_nT->v[i] = 0.5 * (w[i] - (tr * a_r.v[i]));
    }
    for (size_t i = 0U; i < 3U; i++) {
        m_times_p(&pt, a_r, w, i, &mp[i]);
    }
    for (size_t i = 0U; i < 3U; i++) {
        for (size_t j = 0U; j < 3U; j++) {
            /* symmetric to the bit: the upper triangle's products, mirrored */
            r[(i * 3U) + j] += 0.5 * ((i <= j) ? trace_of_product(&mp[i], &mp[j]) : trace_of_product(&mp[j], &mp[i]));
        }
    }
}

adcs_status_t adcs_mekf_update_mag(adcs_mekf_t *self, adcs_vec3_t mag_B_nT, adcs_vec3_t mag_N_nT,
                                   bool *accepted)
{
    adcs_status_t st = check_update(self, mag_B_nT, mag_N_nT);
    bool ok = false;

    if (st == ADCS_OK) {
        adcs_vec3_t a_r = adcs_mat3_mul_vec(adcs_quat_to_dcm(self->q_BN), mag_N_nT);
        adcs_vec3_t shift;
        adcs_vec3_t nu;
        double h[3U * NX];
        adcs_mat3_t r = adcs_mat3_scale(adcs_mat3_identity(), self->config.sigma_mag_nT * self->config.sigma_mag_nT);
        mag_second_order(self, a_r, &shift, &r.m[0][0]);
        nu = adcs_vec3_sub(mag_B_nT, adcs_vec3_add(adcs_vec3_add(a_r, shift), self->bias_mag_nT));
        vector_jacobian(a_r, true, h);
        st = gated_update(self, nu.v, h, &r.m[0][0], &ok);
        if ((st == ADCS_OK) && !ok) {
            self->rejected_mag++;
        }
    }
    if ((st == ADCS_OK) && (accepted != NULL)) {
        *accepted = ok;
    }
    return st;
}

/** A unit-direction measurement u_B of the reference u_N, noise sigma per axis (checked arguments). */
static adcs_status_t direction_update(adcs_mekf_t *self, adcs_vec3_t u_B, adcs_vec3_t u_N, double sigma_rad,
                                      uint32_t *rejected, bool *accepted)
{
    adcs_vec3_t u_b;
    adcs_vec3_t u_n;
    bool ok = false;
    adcs_status_t st = adcs_vec3_normalise(u_B, &u_b);

    if (st == ADCS_OK) {
        st = adcs_vec3_normalise(u_N, &u_n);
    }
    if (st == ADCS_OK) {
        adcs_vec3_t a_r = adcs_mat3_mul_vec(adcs_quat_to_dcm(self->q_BN), u_n);
        adcs_vec3_t nu = adcs_vec3_sub(u_b, a_r);
        double h[3U * NX];
        adcs_mat3_t r = adcs_mat3_scale(adcs_mat3_identity(), sigma_rad * sigma_rad);
        vector_jacobian(a_r, false, h);
        st = gated_update(self, nu.v, h, &r.m[0][0], &ok);
        if ((st == ADCS_OK) && !ok) {
            (*rejected)++;
        }
    }
    if ((st == ADCS_OK) && (accepted != NULL)) {
        *accepted = ok;
    }
    return st;
}

adcs_status_t adcs_mekf_update_sun(adcs_mekf_t *self, adcs_vec3_t sun_B, adcs_vec3_t sun_N,
                                   bool *accepted)
{
    adcs_status_t st = check_update(self, sun_B, sun_N);

    if (st == ADCS_OK) {
        st = direction_update(self, sun_B, sun_N, self->config.sigma_sun_rad, &self->rejected_sun, accepted);
    }
    return st;
}

adcs_status_t adcs_mekf_update_gravity(adcs_mekf_t *self, adcs_vec3_t up_B, double sigma_rad, bool *accepted)
{
    const adcs_vec3_t up_N = adcs_vec3(0.0, 0.0, -1.0);
    adcs_status_t st = check_update(self, up_B, up_N);

    if ((st == ADCS_OK) && !adcs_isfinite(sigma_rad)) {
        st = ADCS_ERR_NANINF;
    } else if ((st == ADCS_OK) && !(sigma_rad > 0.0)) {
        st = ADCS_ERR_RANGE;
    } else if (st == ADCS_OK) {
        st = direction_update(self, up_B, up_N, sigma_rad, &self->rejected_grav, accepted);
    } else {
        /* the status of the checks */
    }
    return st;
}

adcs_status_t adcs_mekf_update_attitude(adcs_mekf_t *self, adcs_quat_t q_meas_BN, adcs_mat3_t P_B_rad2,
                                        bool *accepted)
{
    adcs_status_t st = ADCS_OK;
    bool ok = false;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready || !self->started) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_array_isfinite(q_meas_BN.q, 4U) || !adcs_mat3_isfinite(P_B_rad2)) {
        st = ADCS_ERR_NANINF;
    } else if (!(adcs_quat_norm(q_meas_BN) > 0.0)) {
        st = ADCS_ERR_DEGENERATE;
    } else {
        adcs_quat_t q;
        st = adcs_quat_normalise(q_meas_BN, &q);
        if (st == ADCS_OK) {
            /* dtheta of the measurement: q_meas = dq(dtheta) (x) q^ */
            adcs_vec3_t nu = adcs_quat_to_rotvec(adcs_quat_error(q, self->q_BN));
            double h[3U * NX];
            double r[9];
            (void)memset(h, 0, sizeof(h));
            for (size_t i = 0U; i < 3U; i++) {
                h[(i * NX) + i] = 1.0;
                for (size_t j = 0U; j < 3U; j++) {
                    r[(i * 3U) + j] = 0.5 * (P_B_rad2.m[i][j] + P_B_rad2.m[j][i]);
                }
            }
            st = gated_update(self, nu.v, h, r, &ok);
        }
        if ((st == ADCS_OK) && !ok) {
            self->rejected_att++;
        }
    }
    if ((st == ADCS_OK) && (accepted != NULL)) {
        *accepted = ok;
    }
    return st;
}

adcs_status_t adcs_mekf_covariance(const adcs_mekf_t *self, double *P)
{
    adcs_status_t st = ADCS_OK;

    if ((self == NULL) || (P == NULL)) {
        st = ADCS_ERR_NULL;
    } else {
        unpack(self->P_upper, P);
    }
    return st;
}

adcs_status_t adcs_mekf_covariance_block(const adcs_mekf_t *self, size_t first, adcs_mat3_t *P_block)
{
    adcs_status_t st = ADCS_OK;

    if ((self == NULL) || (P_block == NULL)) {
        st = ADCS_ERR_NULL;
    } else if ((first != 0U) && (first != 3U) && (first != 6U)) {
        st = ADCS_ERR_RANGE;
    } else {
        for (size_t i = 0U; i < 3U; i++) {
            for (size_t j = i; j < 3U; j++) {
                double v = self->P_upper[upper_index(first + i, first + j)];
                P_block->m[i][j] = v;
                P_block->m[j][i] = v;
            }
        }
    }
    return st;
}
