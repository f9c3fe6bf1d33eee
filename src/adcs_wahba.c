/**
 * @file adcs_wahba.c
 * @brief One-sided Jacobi SVD of a 3x3 matrix and the SVD solution of
 *        Wahba's problem (see adcs_wahba.h).
 */
#include "adcs/adcs_wahba.h"

#include <math.h>
#include <string.h>

/** Columns p and q of a rotated matrix count as orthogonal below this |cos|. */
#define JACOBI_TOL 1e-15
/** A singular value below this fraction of s1 counts as zero. */
#define RANK_TOL 1e-14

const adcs_wahba_config_t adcs_wahba_config_default = {1e-3};

/** Column j of m. */
static adcs_vec3_t column(const adcs_mat3_t *m, size_t j)
{
    return adcs_vec3(m->m[0][j], m->m[1][j], m->m[2][j]);
}

/** Set column j of m. */
static void set_column(adcs_mat3_t *m, size_t j, adcs_vec3_t c)
{
    m->m[0][j] = c.v[0];
    m->m[1][j] = c.v[1];
    m->m[2][j] = c.v[2];
}

/** The dot product of columns p and q of m: adcs_vec3_dot() of the two, term for term. */
static double column_dot(const adcs_mat3_t *m, size_t p, size_t q)
{
    return (m->m[0][p] * m->m[0][q]) + (m->m[1][p] * m->m[1][q]) + (m->m[2][p] * m->m[2][q]);
}

/** Rotate columns p and q of m: p <- c p - s q, q <- s p + c q. */
static void rotate_columns(adcs_mat3_t *m, size_t p, size_t q, double c, double s)
{
    for (size_t i = 0U; i < 3U; i++) {
        double mp = m->m[i][p];
        double mq = m->m[i][q];
        m->m[i][p] = (c * mp) - (s * mq);
        m->m[i][q] = (s * mp) + (c * mq);
    }
}

/** One sweep over the three column pairs of w; returns whether any rotation was needed. */
static bool jacobi_sweep(adcs_mat3_t *w, adcs_mat3_t *v)
{
    static const size_t pairs[3][2] = {{0U, 1U}, {0U, 2U}, {1U, 2U}};
    bool rotated = false;

    for (size_t k = 0U; k < 3U; k++) {
        size_t p = pairs[k][0];
        size_t q = pairs[k][1];
        double alpha = column_dot(w, p, p);
        double beta = column_dot(w, q, q);
        double gamma = column_dot(w, p, q);
        if (fabs(gamma) > (JACOBI_TOL * sqrt(alpha * beta))) {
            /* the rotation that makes columns p and q orthogonal (Hestenes) */
            double zeta = (beta - alpha) / (2.0 * gamma);
            double t = 1.0 / (fabs(zeta) + sqrt(1.0 + (zeta * zeta)));
            double c;
            double s;
            if (zeta < 0.0) {
                t = -t;
            }
            c = 1.0 / sqrt(1.0 + (t * t));
            s = c * t;
            rotate_columns(w, p, q, c, s);
            rotate_columns(v, p, q, c, s);
            rotated = true;
        }
    }
    return rotated;
}

/** Swap columns i and j of m. */
static void swap_columns(adcs_mat3_t *m, size_t i, size_t j)
{
    adcs_vec3_t ci = column(m, i);

    set_column(m, i, column(m, j));
    set_column(m, j, ci);
}

/** Sort the singular values descending, permuting the columns of w and v alike. */
static void sort_descending(adcs_vec3_t *sv, adcs_mat3_t *w, adcs_mat3_t *v)
{
    for (size_t i = 0U; i < 2U; i++) {
        for (size_t j = 2U; j > i; j--) {
            if (sv->v[j] > sv->v[j - 1U]) {
                double tmp = sv->v[j];
                sv->v[j] = sv->v[j - 1U];
                sv->v[j - 1U] = tmp;
                swap_columns(w, j, j - 1U);
                swap_columns(v, j, j - 1U);
            }
        }
    }
}

/**
 * The left singular vectors from W = M V = U S (rank >= 2): the first two
 * normalised, the third their cross product, signed as w3 when s3 is not
 * negligible, so that U is orthogonal by construction.
 */
static adcs_mat3_t left_vectors(const adcs_mat3_t *w, adcs_vec3_t sv)
{
    adcs_mat3_t uu;
    adcs_vec3_t u1 = adcs_vec3_scale(column(w, 0U), 1.0 / sv.v[0]);
    adcs_vec3_t u2 = adcs_vec3_scale(column(w, 1U), 1.0 / sv.v[1]);
    adcs_vec3_t u3 = adcs_vec3_cross(u1, u2);

    if ((sv.v[2] > (RANK_TOL * sv.v[0])) && (adcs_vec3_dot(u3, column(w, 2U)) < 0.0)) {
        u3 = adcs_vec3_scale(u3, -1.0);
    }
    set_column(&uu, 0U, u1);
    set_column(&uu, 1U, u2);
    set_column(&uu, 2U, u3);
    return uu;
}

adcs_status_t adcs_svd3(adcs_mat3_t m, adcs_mat3_t *u, adcs_vec3_t *s, adcs_mat3_t *v)
{
    adcs_status_t st = ADCS_OK;
    adcs_mat3_t w = m;
    adcs_mat3_t vv = adcs_mat3_identity();
    adcs_vec3_t sv;
    bool converged = false;

    if ((u == NULL) || (s == NULL) || (v == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_mat3_isfinite(m)) {
        st = ADCS_ERR_NANINF;
    } else {
        for (size_t k = 0U; (k < ADCS_SVD_MAX_SWEEPS) && !converged; k++) {
            converged = !jacobi_sweep(&w, &vv);
        }
        st = converged ? ADCS_OK : ADCS_ERR_SINGULAR;
    }
    if (st == ADCS_OK) {
        /* singular values are the column norms */
        for (size_t j = 0U; j < 3U; j++) {
            sv.v[j] = adcs_vec3_norm(column(&w, j));
        }
        sort_descending(&sv, &w, &vv);
        st = (sv.v[1] > (RANK_TOL * sv.v[0])) ? ADCS_OK : ADCS_ERR_DEGENERATE;
    }
    if (st == ADCS_OK) {
        *u = left_vectors(&w, sv);
        *s = sv;
        *v = vv;
    }
    return st;
}

/** Check the inputs of a solve; b_unit and r_unit receive the unit vectors. */
static adcs_status_t check_pairs(const adcs_vec3_t *b_B, const adcs_vec3_t *r_N,
                                 const double *sigma_rad, size_t n, adcs_vec3_t *b_unit,
                                 adcs_vec3_t *r_unit)
{
    adcs_status_t st = ADCS_OK;

    for (size_t i = 0U; (i < n) && (st == ADCS_OK); i++) {
        if (!adcs_vec3_isfinite(b_B[i]) || !adcs_vec3_isfinite(r_N[i]) ||
            !adcs_isfinite(sigma_rad[i])) {
            st = ADCS_ERR_NANINF;
        } else if (!(sigma_rad[i] > 0.0) || (adcs_vec3_normalise(b_B[i], &b_unit[i]) != ADCS_OK) ||
                   (adcs_vec3_normalise(r_N[i], &r_unit[i]) != ADCS_OK)) {
            st = ADCS_ERR_RANGE; /* zero length, or a sigma that is not positive */
        } else {
            /* this pair is good */
        }
    }
    return st;
}

/** The attitude profile matrix B = sum a_i b_i r_i^T, a_i = 1/sigma_i^2, and sum a_i. */
static adcs_mat3_t profile_matrix(const adcs_vec3_t *b_unit, const adcs_vec3_t *r_unit,
                                  const double *sigma_rad, size_t n, double *weight_sum)
{
    adcs_mat3_t bm;
    double total = 0.0;

    (void)memset(&bm, 0, sizeof(bm));
    for (size_t i = 0U; i < n; i++) {
        double a = 1.0 / (sigma_rad[i] * sigma_rad[i]);
        total += a;
        for (size_t r = 0U; r < 3U; r++) {
            for (size_t c = 0U; c < 3U; c++) {
                bm.m[r][c] += a * b_unit[i].v[r] * r_unit[i].v[c];
            }
        }
    }
    *weight_sum = total;
    return bm;
}

/** The solution from the SVD of B, or DEGENERATE when the gate refuses it. */
static adcs_status_t solution(const adcs_mat3_t *u, adcs_vec3_t s, const adcs_mat3_t *v,
                              double weight_sum, double min_ratio, adcs_wahba_result_t *out)
{
    adcs_status_t st = ADCS_OK;
    double d = ((adcs_mat3_det(*u) * adcs_mat3_det(*v)) < 0.0) ? -1.0 : 1.0;
    double s3 = d * s.v[2];
    double ratio = (s.v[1] + s3) / s.v[0];

    if (!(ratio >= min_ratio)) {
        st = ADCS_ERR_DEGENERATE;
    } else {
        adcs_mat3_t ud;
        adcs_mat3_t diag;
        adcs_quat_t q;
        adcs_mat3_t a_bn;
        ud = *u;
        set_column(&ud, 2U, adcs_vec3_scale(column(u, 2U), d));
        a_bn = adcs_mat3_mul(ud, adcs_mat3_transpose(*v));
        (void)memset(&diag, 0, sizeof(diag));
        diag.m[0][0] = 1.0 / (s.v[1] + s3);
        diag.m[1][1] = 1.0 / (s3 + s.v[0]);
        diag.m[2][2] = 1.0 / (s.v[0] + s.v[1]);
        st = adcs_dcm_to_quat(a_bn, &q);
        if (st == ADCS_OK) {
            out->q_BN = q;
            out->A_BN = a_bn;
            out->P_B_rad2 = adcs_mat3_mul(*u, adcs_mat3_mul(diag, adcs_mat3_transpose(*u)));
            out->s = adcs_vec3(s.v[0], s.v[1], s3);
            out->loss = fmax(0.0, weight_sum - (s.v[0] + s.v[1] + s3)); /* not -1e-16 */
            out->ratio = ratio;
        }
    }
    return st;
}

/** Whether the gate's threshold is finite and positive. */
static bool ratio_in_range(const adcs_wahba_config_t *c)
{
    return adcs_isfinite(c->min_ratio) && (c->min_ratio > 0.0);
}

adcs_status_t adcs_wahba_check_config(const adcs_wahba_config_t *config)
{
    adcs_status_t st = ADCS_OK;

    if (config == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!ratio_in_range(config)) {
        st = ADCS_ERR_RANGE;
    } else if (!(config->min_ratio <= 1.0)) {
        st = ADCS_ERR_DEGENERATE;
    } else {
        /* a gate that orthogonal pairs pass */
    }
    return st;
}

adcs_status_t adcs_wahba_solve(const adcs_wahba_config_t *config, const adcs_vec3_t *b_B,
                               const adcs_vec3_t *r_N, const double *sigma_rad, size_t n,
                               adcs_wahba_result_t *out)
{
    const adcs_wahba_config_t *cfg = (config != NULL) ? config : &adcs_wahba_config_default;
    adcs_vec3_t b_unit[ADCS_WAHBA_MAX_VECTORS];
    adcs_vec3_t r_unit[ADCS_WAHBA_MAX_VECTORS];
    adcs_status_t st = ADCS_OK;

    if ((b_B == NULL) || (r_N == NULL) || (sigma_rad == NULL) || (out == NULL)) {
        st = ADCS_ERR_NULL;
    } else if ((n < 1U) || (n > ADCS_WAHBA_MAX_VECTORS) || !ratio_in_range(cfg)) {
        st = ADCS_ERR_RANGE;
    } else {
        st = check_pairs(b_B, r_N, sigma_rad, n, b_unit, r_unit);
    }
    if (st == ADCS_OK) {
        double weight_sum;
        adcs_mat3_t bm = profile_matrix(b_unit, r_unit, sigma_rad, n, &weight_sum);
        adcs_mat3_t u;
        adcs_mat3_t v;
        adcs_vec3_t s;
        st = adcs_svd3(bm, &u, &s, &v); /* rank below 2: one direction, or all parallel */
        if (st == ADCS_OK) {
            st = solution(&u, s, &v, weight_sum, cfg->min_ratio, out);
        }
    }
    return st;
}
