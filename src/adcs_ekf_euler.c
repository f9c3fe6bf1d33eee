/**
 * @file adcs_ekf_euler.c
 * @brief The Euler-angle EKF core shared by the SVD-aided and the
 *        conventional filters (see adcs_ekf_euler.h).
 */
#include "adcs/adcs_ekf_euler.h"
#include "adcs_kalman.h"

#include <math.h>
#include <string.h>

#define NX 6U
#define NX2 36U

const adcs_ekf_euler_config_t adcs_ekf_euler_config_default = ADCS_EKF_EULER_CONFIG_DEFAULT;

static adcs_status_t euler_check_config(const adcs_ekf_euler_config_t *c, adcs_mat3_t *j_inv)
{
    adcs_status_t st = ADCS_OK;

    if (!adcs_mat3_isfinite(c->J_B_kgm2) || !adcs_isfinite(c->mass_kg) ||
        !adcs_vec3_isfinite(c->r_cm_B_m) || !adcs_isfinite(c->g_mps2) || !adcs_isfinite(c->p0) ||
        !adcs_isfinite(c->q_per_s) || !adcs_isfinite(c->max_pitch_rad) ||
        !adcs_isfinite(c->max_dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if (!(c->mass_kg >= 0.0) || !(c->g_mps2 >= 0.0) || !(c->p0 > 0.0) ||
               !(c->q_per_s >= 0.0) || !(c->max_pitch_rad > 0.0) ||
               !(c->max_pitch_rad < (0.5 * ADCS_PI)) ||
               (c->substeps < 1U) || (c->substeps > 100U) || !(c->max_dt_s > 0.0)) {
        st = ADCS_ERR_RANGE;
    } else {
        /* positive definite (Cholesky), then the inverse */
        double l[9];
        st = adcs_kalman_cholesky(&c->J_B_kgm2.m[0][0], 3U, l);
        if (st == ADCS_OK) {
            st = adcs_mat3_inverse(c->J_B_kgm2, j_inv);
        }
    }
    return st;
}

adcs_status_t adcs_ekf_euler_init(adcs_ekf_euler_t *self, const adcs_ekf_euler_config_t *config)
{
    const adcs_ekf_euler_config_t *cfg = (config != NULL) ? config : &adcs_ekf_euler_config_default;
    adcs_mat3_t j_inv;
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        st = euler_check_config(cfg, &j_inv);
    }
    if (st == ADCS_OK) {
        (void)memset(self, 0, sizeof(*self));
        self->config = *cfg;
        self->J_inv = j_inv;
        self->ready = true;
        self->started = false;
    }
    return st;
}

/** Whether roll and pitch are finite and the pitch inside its limit: the rate matrix's conditions. */
static adcs_status_t rate_matrix_check(double roll_rad, double pitch_rad, double max_pitch_rad)
{
    adcs_status_t st = ADCS_OK;

    if (!adcs_isfinite(roll_rad) || !adcs_isfinite(pitch_rad)) {
        st = ADCS_ERR_NANINF;
    } else if (!(fabs(pitch_rad) <= max_pitch_rad)) {
        st = ADCS_ERR_SINGULAR;
    } else {
        /* usable */
    }
    return st;
}

/** The rate matrix from the sine and cosine of the roll, the cosine and tangent of the pitch. */
static void rate_matrix_of(double sr, double cr, double cp, double tp, adcs_mat3_t *m)
{
    m->m[0][0] = 1.0;
    m->m[0][1] = sr * tp;
    m->m[0][2] = cr * tp;
    m->m[1][0] = 0.0;
    m->m[1][1] = cr;
    m->m[1][2] = -sr;
    m->m[2][0] = 0.0;
    m->m[2][1] = sr / cp;
    m->m[2][2] = cr / cp;
}

adcs_status_t adcs_ekf_euler_rate_matrix(adcs_euler321_t e, double max_pitch_rad, adcs_mat3_t *m)
{
    adcs_status_t st = (m == NULL) ? ADCS_ERR_NULL : rate_matrix_check(e.roll_rad, e.pitch_rad, max_pitch_rad);

    if (st == ADCS_OK) {
        rate_matrix_of(sin(e.roll_rad), cos(e.roll_rad), cos(e.pitch_rad), tan(e.pitch_rad), m);
    }
    return st;
}

/** f(x) and, when jac is not NULL, F = df/dx; on checked arguments. */
static adcs_status_t model(const adcs_ekf_euler_t *self, const double *x, adcs_vec3_t torque,
                           adcs_vec3_t h_w, double *f, double *jac)
{
    adcs_status_t st = rate_matrix_check(x[0], x[1], self->config.max_pitch_rad);

    if (st == ADCS_OK) {
        const adcs_mat3_t *j = &self->config.J_B_kgm2;
        const adcs_vec3_t *r_cm = &self->config.r_cm_B_m;
        const double mg = self->config.mass_kg * self->config.g_mps2;
        const double sr = sin(x[0]);
        const double cr = cos(x[0]);
        const double sp = sin(x[1]);
        const double cp = cos(x[1]);
        adcs_mat3_t m;
        adcs_vec3_t w;
        adcs_vec3_t l;
        adcs_vec3_t g_b;
        adcs_vec3_t edot;
        adcs_vec3_t wdot;
        rate_matrix_of(sr, cr, cp, tan(x[1]), &m); /* the trigonometry once per evaluation */
        w = adcs_vec3(x[3], x[4], x[5]);
        l = adcs_vec3_add(adcs_mat3_mul_vec(*j, w), h_w); /* J w + h_w */
        /* gravity in body components, g_B = A_BN (0, 0, g) / g: NED "down" is +z */
        g_b = adcs_vec3(-sp, sr * cp, cr * cp);
        edot = adcs_mat3_mul_vec(m, w);
        wdot = adcs_mat3_mul_vec(self->J_inv,
                                 adcs_vec3_sub(adcs_vec3_add(torque, adcs_vec3_scale(adcs_vec3_cross(*r_cm, g_b), mg)),
                                               adcs_vec3_cross(w, l)));
        for (size_t i = 0U; i < 3U; i++) {
            f[i] = edot.v[i];
            f[i + 3U] = wdot.v[i];
        }
        if (jac != NULL) {
            const double a = (sr * w.v[1]) + (cr * w.v[2]); /* sin r wy + cos r wz */
            const double b = (cr * w.v[1]) - (sr * w.v[2]); /* cos r wy - sin r wz */
            adcs_mat3_t dw;
            adcs_vec3_t dwr;
            adcs_vec3_t dwp;
            /* d(omega dot)/d(omega) = -J^-1 ([w x] J - [L x]) */
            dw = adcs_mat3_scale(
                adcs_mat3_mul(self->J_inv, adcs_mat3_add(adcs_mat3_mul(adcs_mat3_skew(w), *j),
                                                         adcs_mat3_scale(adcs_mat3_skew(l), -1.0))),
                -1.0);
            /* d(omega dot)/d(roll, pitch) = J^-1 m g [r_cm x] d(g_B)/d(roll, pitch) */
            dwr = adcs_mat3_mul_vec(self->J_inv,
                                    adcs_vec3_scale(adcs_vec3_cross(*r_cm, adcs_vec3(0.0, cr * cp, -sr * cp)), mg));
            dwp = adcs_mat3_mul_vec(self->J_inv,
                                    adcs_vec3_scale(adcs_vec3_cross(*r_cm, adcs_vec3(-cp, -sr * sp, -cr * sp)), mg));
            (void)memset(jac, 0, NX2 * sizeof(double));
            jac[0] = (sp / cp) * b;         /* d roll dot / d roll */
            jac[1] = a / (cp * cp);         /* d roll dot / d pitch */
            jac[6] = -a;                    /* d pitch dot / d roll */
            jac[12] = b / cp;               /* d yaw dot / d roll */
            jac[13] = (a * sp) / (cp * cp); /* d yaw dot / d pitch */
            for (size_t r = 0U; r < 3U; r++) {
                for (size_t c = 0U; c < 3U; c++) {
                    jac[(r * NX) + 3U + c] = m.m[r][c];
                    jac[((r + 3U) * NX) + 3U + c] = dw.m[r][c];
                }
                jac[(r + 3U) * NX] = dwr.v[r];
                jac[((r + 3U) * NX) + 1U] = dwp.v[r];
            }
        }
    }
    return st;
}

adcs_status_t adcs_ekf_euler_model(const adcs_ekf_euler_t *self, const double x[6],
                                 adcs_vec3_t torque_B_Nm, adcs_vec3_t h_w_B_Nms, double f[6],
                                 double jac[36])
{
    adcs_status_t st = ADCS_OK;
    double f_local[NX];

    if ((self == NULL) || (x == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else {
        st = model(self, x, torque_B_Nm, h_w_B_Nms, (f != NULL) ? f : f_local, jac);
    }
    return st;
}

/** x + s k, 6-vectors. */
static void axpy6(const double *x, double s, const double *k, double *out)
{
    for (size_t i = 0U; i < NX; i++) {
        out[i] = x[i] + (s * k[i]);
    }
}

/**
 * C = A B (b_transposed false) or A B^T (true), 6 x 6, into c, which may alias a or b: each element
 * summed over k in order from 0.0, adcs_matn_mul()'s and adcs_matn_mul_bt()'s arithmetic without their
 * checks (the prediction checks its result once).
 */
static void mul6(const double *a, const double *b, bool b_transposed, double *c)
{
    double tmp[NX2];
    size_t sk = NX; /* element (k, j) of the right factor at b[k * sk + j * sj] */
    size_t sj = 1U;

    if (b_transposed) {
        sk = 1U;
        sj = NX;
    }

    for (size_t i = 0U; i < NX; i++) {
        for (size_t j = 0U; j < NX; j++) {
            double s = 0.0;
            for (size_t k = 0U; k < NX; k++) {
                s += a[(i * NX) + k] * b[(k * sk) + (j * sj)];
            }
            tmp[(i * NX) + j] = s;
        }
    }
    (void)memcpy(c, tmp, sizeof(tmp));
}

/** One RK4 substep of length h from x into x_next, and its transition I + F h + (F h)^2 / 2. */
static adcs_status_t rk4_step(const adcs_ekf_euler_t *self, const double *x, adcs_vec3_t torque,
                              adcs_vec3_t h_w, double h, double *x_next, double *phi)
{
    double k1[NX];
    double k2[NX];
    double k3[NX];
    double k4[NX];
    double tmp[NX];
    double fh[NX2];
    adcs_status_t st = model(self, x, torque, h_w, k1, fh);

    if (st == ADCS_OK) {
        axpy6(x, 0.5 * h, k1, tmp);
        st = model(self, tmp, torque, h_w, k2, NULL);
    }
    if (st == ADCS_OK) {
        axpy6(x, 0.5 * h, k2, tmp);
        st = model(self, tmp, torque, h_w, k3, NULL);
    }
    if (st == ADCS_OK) {
        axpy6(x, h, k3, tmp);
        st = model(self, tmp, torque, h_w, k4, NULL);
    }
    if (st == ADCS_OK) {
        for (size_t i = 0U; i < NX; i++) {
            x_next[i] = x[i] + ((h / 6.0) * (k1[i] + (2.0 * k2[i]) + (2.0 * k3[i]) + k4[i]));
        }
        for (size_t i = 0U; i < NX2; i++) {
            fh[i] *= h;
        }
        mul6(fh, fh, false, phi); /* (F h)^2 */
        for (size_t i = 0U; i < NX2; i++) {
            phi[i] = fh[i] + (0.5 * phi[i]);
        }
        for (size_t i = 0U; i < NX; i++) {
            phi[(i * NX) + i] += 1.0;
        }
    }
    return st;
}

/** x and P propagated over dt into x_out, p_out (arguments checked). */
static adcs_status_t propagate(const adcs_ekf_euler_t *self, adcs_vec3_t torque, adcs_vec3_t h_w,
                               double dt_s, double *x_out, double *p_out)
{
    double phi[NX2];
    double step[NX2];
    double h = dt_s / (double)self->config.substeps;
    adcs_status_t st = ADCS_OK;

    (void)memcpy(x_out, self->x, NX * sizeof(double));
    (void)memset(phi, 0, sizeof(phi));
    for (size_t i = 0U; i < NX; i++) {
        phi[(i * NX) + i] = 1.0;
    }
    for (uint32_t k = 0U; (k < self->config.substeps) && (st == ADCS_OK); k++) {
        st = rk4_step(self, x_out, torque, h_w, h, x_out, step);
        if (st == ADCS_OK) {
            mul6(step, phi, false, phi);
        }
    }
    if (st == ADCS_OK) {
        mul6(phi, self->P, false, p_out);
        mul6(p_out, phi, true, p_out); /* Phi P Phi^T */
        for (size_t i = 0U; i < NX; i++) {
            p_out[(i * NX) + i] += self->config.q_per_s * dt_s;
        }
        st = adcs_kalman_symmetrise(p_out, NX); /* refuses a P that is no longer finite */
    }
    if ((st == ADCS_OK) && !adcs_array_isfinite(x_out, NX)) {
        st = ADCS_ERR_NANINF; /* GCOVR_EXCL_LINE defensive: the state overflows only for inputs near 1e308,
                                 which the model's own checks refuse first (test_prediction_overflow_refused) */
    }
    return st;
}

/** Take a new state and covariance, roll and yaw wrapped into (-pi, pi]. */
static void take_state(adcs_ekf_euler_t *self, const double *x, const double *p)
{
    (void)memcpy(self->x, x, NX * sizeof(double));
    self->x[0] = adcs_wrap_pi(x[0]);
    self->x[2] = adcs_wrap_pi(x[2]);
    (void)memcpy(self->P, p, NX2 * sizeof(double));
}

adcs_status_t adcs_ekf_euler_predict(adcs_ekf_euler_t *self, adcs_vec3_t torque_B_Nm,
                                   adcs_vec3_t h_w_B_Nms, double dt_s)
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready || !self->started) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_vec3_isfinite(torque_B_Nm) || !adcs_vec3_isfinite(h_w_B_Nms) ||
               !adcs_isfinite(dt_s)) {
        st = ADCS_ERR_NANINF;
    } else if (!(dt_s > 0.0) || (dt_s > self->config.max_dt_s)) {
        st = ADCS_ERR_RANGE;
    } else {
        double x[NX];
        double p[NX2];
        st = propagate(self, torque_B_Nm, h_w_B_Nms, dt_s, x, p);
        if (st == ADCS_OK) {
            take_state(self, x, p);
        }
    }
    return st;
}

/** Joseph-form update with m measurements; new state into x, p. */
static adcs_status_t joseph_update(const adcs_ekf_euler_t *self, const double *nu, const double *r,
                                   const double *h, size_t m, double *x, double *p)
{
    double k[NX2];
    adcs_status_t st = adcs_kalman_gain(self->P, h, r, NX, m, k, NULL);

    if (st == ADCS_OK) {
        /* x + K nu */
        for (size_t i = 0U; i < NX; i++) {
            double dx = 0.0;
            for (size_t j = 0U; j < m; j++) {
                dx += k[(i * m) + j] * nu[j];
            }
            x[i] = self->x[i] + dx;
        }
        st = adcs_kalman_joseph(self->P, k, h, r, NX, m, p);
    }
    return st;
}

adcs_status_t adcs_ekf_euler_start(adcs_ekf_euler_t *self, adcs_euler321_t e, adcs_vec3_t w_B_radps,
                                   const double p_diag[6])
{
    adcs_status_t st = ADCS_OK;

    if (self == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else if (!adcs_isfinite(e.roll_rad) || !adcs_isfinite(e.pitch_rad) || !adcs_isfinite(e.yaw_rad) ||
               !adcs_vec3_isfinite(w_B_radps) || ((p_diag != NULL) && !adcs_array_isfinite(p_diag, NX))) {
        st = ADCS_ERR_NANINF;
    } else if (!(fabs(e.pitch_rad) <= self->config.max_pitch_rad)) {
        st = ADCS_ERR_SINGULAR;
    } else if (p_diag != NULL) {
        for (size_t i = 0U; i < NX; i++) {
            if (!(p_diag[i] > 0.0)) {
                st = ADCS_ERR_RANGE;
            }
        }
    } else {
        /* P0 = p0 I */
    }
    if (st == ADCS_OK) {
        self->x[0] = adcs_wrap_pi(e.roll_rad);
        self->x[1] = e.pitch_rad;
        self->x[2] = adcs_wrap_pi(e.yaw_rad);
        for (size_t i = 0U; i < 3U; i++) {
            self->x[3U + i] = w_B_radps.v[i];
        }
        (void)memset(self->P, 0, sizeof(self->P));
        for (size_t i = 0U; i < NX; i++) {
            self->P[(i * NX) + i] = (p_diag != NULL) ? p_diag[i] : self->config.p0;
        }
        self->started = true;
    }
    return st;
}

adcs_status_t adcs_ekf_euler_update(adcs_ekf_euler_t *self, const double *nu, const double *r,
                                    const double *h, size_t m)
{
    adcs_status_t st = ADCS_OK;

    if ((self == NULL) || (nu == NULL) || (r == NULL) || (h == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!self->ready || !self->started) {
        st = ADCS_ERR_NOT_INIT;
    } else if ((m < 1U) || (m > NX)) {
        st = ADCS_ERR_RANGE;
    } else if (!adcs_array_isfinite(nu, m) || !adcs_array_isfinite(r, m * m) ||
               !adcs_array_isfinite(h, m * NX)) {
        st = ADCS_ERR_NANINF;
    } else {
        double x[NX];
        double p[NX2];
        st = joseph_update(self, nu, r, h, m, x, p);
        if ((st == ADCS_OK) && !(fabs(x[1]) <= self->config.max_pitch_rad)) {
            st = ADCS_ERR_SINGULAR;
        }
        if (st == ADCS_OK) {
            take_state(self, x, p);
        }
    }
    return st;
}
