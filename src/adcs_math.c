/**
 * @file adcs_math.c
 * @brief Status codes, 3-vectors, 3x3 matrices and small fixed-size matrices.
 *
 * The n x m routines build every result in a local buffer of
 * ADCS_MATN_MAX^2 doubles and copy it out only when it is complete and
 * finite, so that outputs may alias inputs and a failed call writes nothing.
 */
#include "adcs/adcs_math.h"
#include "adcs_kalman.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/** Elements of the largest n x m matrix. */
#define MATN_CAP (ADCS_MATN_MAX * ADCS_MATN_MAX)

/* ---- scalars ---------------------------------------------------------- */

bool adcs_isfinite(double x)
{
    return isfinite(x) != 0;
}

bool adcs_array_isfinite(const double *a, size_t n)
{
    /* x - x is +0.0 for a finite x and NaN for an infinity or a NaN; a sum of +0.0s stays +0.0 and a
     * NaN stays NaN: one subtraction and one addition an element, no branch */
    double zero = 0.0;

    for (size_t i = 0U; i < n; i++) {
        zero += a[i] - a[i];
    }
    return zero == 0.0;
}

double adcs_wrap_pi(double angle_rad)
{
    double r = fmod(angle_rad, 2.0 * ADCS_PI); /* (-2pi, 2pi), sign of angle */

    if (r > ADCS_PI) {
        r -= 2.0 * ADCS_PI;
    } else if (r <= -ADCS_PI) {
        r += 2.0 * ADCS_PI;
    } else {
        /* already in (-pi, pi] */
    }
    return r;
}

/* ---- 3-vectors -------------------------------------------------------- */

adcs_vec3_t adcs_vec3(double x, double y, double z)
{
    adcs_vec3_t r;

    r.v[0] = x;
    r.v[1] = y;
    r.v[2] = z;
    return r;
}

adcs_vec3_t adcs_vec3_add(adcs_vec3_t a, adcs_vec3_t b)
{
    return adcs_vec3(a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]);
}

adcs_vec3_t adcs_vec3_sub(adcs_vec3_t a, adcs_vec3_t b)
{
    return adcs_vec3(a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]);
}

adcs_vec3_t adcs_vec3_scale(adcs_vec3_t a, double s)
{
    return adcs_vec3(s * a.v[0], s * a.v[1], s * a.v[2]);
}

double adcs_vec3_dot(adcs_vec3_t a, adcs_vec3_t b)
{
    return (a.v[0] * b.v[0]) + (a.v[1] * b.v[1]) + (a.v[2] * b.v[2]);
}

adcs_vec3_t adcs_vec3_cross(adcs_vec3_t a, adcs_vec3_t b)
{
    return adcs_vec3((a.v[1] * b.v[2]) - (a.v[2] * b.v[1]), (a.v[2] * b.v[0]) - (a.v[0] * b.v[2]),
                     (a.v[0] * b.v[1]) - (a.v[1] * b.v[0]));
}

double adcs_vec3_norm(adcs_vec3_t a)
{
    return sqrt(adcs_vec3_dot(a, a));
}

bool adcs_vec3_isfinite(adcs_vec3_t a)
{
    return adcs_array_isfinite(a.v, 3U);
}

adcs_status_t adcs_vec3_normalise(adcs_vec3_t a, adcs_vec3_t *unit)
{
    adcs_status_t st = ADCS_OK;

    if (unit == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_vec3_isfinite(a)) {
        st = ADCS_ERR_NANINF;
    } else {
        double n = adcs_vec3_norm(a);
        if (!adcs_isfinite(n)) {
            st = ADCS_ERR_NANINF; /* components near DBL_MAX */
        } else if (n <= 0.0) {
            st = ADCS_ERR_DEGENERATE;
        } else {
            *unit = adcs_vec3_scale(a, 1.0 / n);
        }
    }
    return st;
}

/* ---- 3x3 matrices ----------------------------------------------------- */

adcs_mat3_t adcs_mat3_identity(void)
{
    adcs_mat3_t r;

    (void)memset(&r, 0, sizeof(r));
    r.m[0][0] = 1.0;
    r.m[1][1] = 1.0;
    r.m[2][2] = 1.0;
    return r;
}

adcs_mat3_t adcs_mat3_skew(adcs_vec3_t a)
{
    adcs_mat3_t r;

    r.m[0][0] = 0.0;
    r.m[0][1] = -a.v[2];
    r.m[0][2] = a.v[1];
    r.m[1][0] = a.v[2];
    r.m[1][1] = 0.0;
    r.m[1][2] = -a.v[0];
    r.m[2][0] = -a.v[1];
    r.m[2][1] = a.v[0];
    r.m[2][2] = 0.0;
    return r;
}

adcs_mat3_t adcs_mat3_mul(adcs_mat3_t a, adcs_mat3_t b)
{
    adcs_mat3_t r;
    size_t i;
    size_t j;

    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            r.m[i][j] = (a.m[i][0] * b.m[0][j]) + (a.m[i][1] * b.m[1][j]) + (a.m[i][2] * b.m[2][j]);
        }
    }
    return r;
}

adcs_vec3_t adcs_mat3_mul_vec(adcs_mat3_t a, adcs_vec3_t x)
{
    adcs_vec3_t r;
    size_t i;

    for (i = 0U; i < 3U; i++) {
        r.v[i] = (a.m[i][0] * x.v[0]) + (a.m[i][1] * x.v[1]) + (a.m[i][2] * x.v[2]);
    }
    return r;
}

adcs_mat3_t adcs_mat3_transpose(adcs_mat3_t a)
{
    adcs_mat3_t r;
    size_t i;
    size_t j;

    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            r.m[i][j] = a.m[j][i];
        }
    }
    return r;
}

adcs_mat3_t adcs_mat3_add(adcs_mat3_t a, adcs_mat3_t b)
{
    adcs_mat3_t r;
    size_t i;
    size_t j;

    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            r.m[i][j] = a.m[i][j] + b.m[i][j];
        }
    }
    return r;
}

adcs_mat3_t adcs_mat3_scale(adcs_mat3_t a, double s)
{
    adcs_mat3_t r;
    size_t i;
    size_t j;

    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            r.m[i][j] = s * a.m[i][j];
        }
    }
    return r;
}

double adcs_mat3_det(adcs_mat3_t a)
{
    return (a.m[0][0] * ((a.m[1][1] * a.m[2][2]) - (a.m[1][2] * a.m[2][1]))) -
           (a.m[0][1] * ((a.m[1][0] * a.m[2][2]) - (a.m[1][2] * a.m[2][0]))) +
           (a.m[0][2] * ((a.m[1][0] * a.m[2][1]) - (a.m[1][1] * a.m[2][0])));
}

bool adcs_mat3_isfinite(adcs_mat3_t a)
{
    return adcs_array_isfinite(&a.m[0][0], 9U);
}

adcs_status_t adcs_mat3_inverse(adcs_mat3_t a, adcs_mat3_t *inv)
{
    adcs_status_t st = ADCS_OK;
    adcs_mat3_t adj;
    double amax = 0.0;
    double det;
    size_t i;
    size_t j;

    if (inv == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_mat3_isfinite(a)) {
        st = ADCS_ERR_NANINF;
    } else {
        for (i = 0U; i < 3U; i++) {
            for (j = 0U; j < 3U; j++) {
                amax = fmax(amax, fabs(a.m[i][j]));
            }
        }
        /* adjugate: transpose of the cofactor matrix */
        adj.m[0][0] = (a.m[1][1] * a.m[2][2]) - (a.m[1][2] * a.m[2][1]);
        adj.m[0][1] = (a.m[0][2] * a.m[2][1]) - (a.m[0][1] * a.m[2][2]);
        adj.m[0][2] = (a.m[0][1] * a.m[1][2]) - (a.m[0][2] * a.m[1][1]);
        adj.m[1][0] = (a.m[1][2] * a.m[2][0]) - (a.m[1][0] * a.m[2][2]);
        adj.m[1][1] = (a.m[0][0] * a.m[2][2]) - (a.m[0][2] * a.m[2][0]);
        adj.m[1][2] = (a.m[0][2] * a.m[1][0]) - (a.m[0][0] * a.m[1][2]);
        adj.m[2][0] = (a.m[1][0] * a.m[2][1]) - (a.m[1][1] * a.m[2][0]);
        adj.m[2][1] = (a.m[0][1] * a.m[2][0]) - (a.m[0][0] * a.m[2][1]);
        adj.m[2][2] = (a.m[0][0] * a.m[1][1]) - (a.m[0][1] * a.m[1][0]);
        det = (a.m[0][0] * adj.m[0][0]) + (a.m[0][1] * adj.m[1][0]) + (a.m[0][2] * adj.m[2][0]);
        if (!adcs_isfinite(det)) {
            st = ADCS_ERR_NANINF;
        } else if (fabs(det) <= (1e-14 * amax * amax * amax)) {
            st = ADCS_ERR_SINGULAR;
        } else {
            adj = adcs_mat3_scale(adj, 1.0 / det);
            if (adcs_mat3_isfinite(adj)) {
                *inv = adj;
            } else {
                st = ADCS_ERR_NANINF; /* GCOVR_EXCL_LINE defensive: |det| > 1e-14 max|a|^3 keeps adj/det finite */
            }
        }
    }
    return st;
}

/* ---- n x m matrices, row-major arrays --------------------------------- */

/** True when 1 <= d <= ADCS_MATN_MAX. */
static bool dim_ok(size_t d)
{
    return (d >= 1U) && (d <= ADCS_MATN_MAX);
}

/** Copy a finished result out when it is finite; the common last step. */
static adcs_status_t commit(const double *tmp, size_t count, double *out)
{
    adcs_status_t st = ADCS_OK;

    if (adcs_array_isfinite(tmp, count)) {
        (void)memcpy(out, tmp, count * sizeof(double));
    } else {
        st = ADCS_ERR_NANINF;
    }
    return st;
}

/**
 * Common argument check: pointers, the dimensions d1, d2, d3, finiteness of
 * the na elements of a and the nb of b. b may be NULL when nb == 0.
 */
static adcs_status_t check_args(const double *a, const double *b, const double *out, size_t d1,
                                size_t d2, size_t d3, size_t na, size_t nb)
{
    adcs_status_t st = ADCS_OK;

    if ((a == NULL) || (out == NULL) || ((nb > 0U) && (b == NULL))) {
        st = ADCS_ERR_NULL;
    } else if (!dim_ok(d1) || !dim_ok(d2) || !dim_ok(d3)) {
        st = ADCS_ERR_RANGE;
    } else if (!adcs_array_isfinite(a, na) || !adcs_array_isfinite(b, nb)) {
        st = ADCS_ERR_NANINF;
    } else {
        /* arguments valid */
    }
    return st;
}

/**
 * C = A B' into c (n x p), where element (k, j) of the m x p matrix B' is b[k * sk + j * sj]: B itself
 * (sk = p, sj = 1) or the transpose of a p x m B (sk = 1, sj = m). Each element is summed over k in
 * order from 0.0. No checks (arguments already checked); c must not alias a or b.
 */
static void strided_into(const double *a, const double *b, size_t n, size_t m, size_t p, size_t sk,
                         size_t sj, double *c)
{
    for (size_t i = 0U; i < n; i++) {
        for (size_t j = 0U; j < p; j++) {
            double s = 0.0;
            for (size_t k = 0U; k < m; k++) {
                s += a[(i * m) + k] * b[(k * sk) + (j * sj)];
            }
            c[(i * p) + j] = s;
        }
    }
}

/** strided_into() through a local buffer, written to c only when finite (c may alias a or b). */
static adcs_status_t mul_strided(const double *a, const double *b, size_t n, size_t m, size_t p,
                                 size_t sk, size_t sj, double *c)
{
    double tmp[MATN_CAP];

    (void)memset(tmp, 0, n * p * sizeof(double)); /* the analyser cannot see the loops fill it */
    strided_into(a, b, n, m, p, sk, sj, tmp);
    return commit(tmp, n * p, c);
}

adcs_status_t adcs_matn_mul(const double *a, const double *b, size_t n, size_t m, size_t p,
                            double *c)
{
    adcs_status_t st = check_args(a, b, c, n, m, p, n * m, m * p);

    if (st == ADCS_OK) {
        st = mul_strided(a, b, n, m, p, p, 1U, c);
    }
    return st;
}

adcs_status_t adcs_matn_mul_bt(const double *a, const double *b, size_t n, size_t m, size_t p,
                               double *c)
{
    adcs_status_t st = check_args(a, b, c, n, m, p, n * m, p * m);

    if (st == ADCS_OK) {
        st = mul_strided(a, b, n, m, p, 1U, m, c);
    }
    return st;
}

adcs_status_t adcs_matn_transpose(const double *a, size_t n, size_t m, double *at)
{
    adcs_status_t st = check_args(a, NULL, at, n, m, 1U, n * m, 0U);

    if (st == ADCS_OK) {
        double tmp[MATN_CAP];
        for (size_t i = 0U; i < n; i++) {
            for (size_t j = 0U; j < m; j++) {
                tmp[(j * n) + i] = a[(i * m) + j];
            }
        }
        st = commit(tmp, n * m, at);
    }
    return st;
}

adcs_status_t adcs_matn_add_scaled(const double *a, const double *b, double s, size_t n, size_t m,
                                   double *c)
{
    adcs_status_t st = check_args(a, b, c, n, m, 1U, n * m, n * m);

    if ((st == ADCS_OK) && !adcs_isfinite(s)) {
        st = ADCS_ERR_NANINF;
    }
    if (st == ADCS_OK) {
        double tmp[MATN_CAP];
        for (size_t i = 0U; i < (n * m); i++) {
            tmp[i] = a[i] + (s * b[i]);
        }
        st = commit(tmp, n * m, c);
    }
    return st;
}

/** (A + A^T) / 2 of an n x n A in place (no checks): each pair's sum once, the same either way round. */
static void symmetrise_in_place(double *a, size_t n)
{
    for (size_t i = 0U; i < n; i++) {
        for (size_t j = 0U; j <= i; j++) {
            double s = 0.5 * (a[(i * n) + j] + a[(j * n) + i]);
            a[(i * n) + j] = s;
            a[(j * n) + i] = s;
        }
    }
}

adcs_status_t adcs_matn_symmetrise(double *a, size_t n)
{
    adcs_status_t st = check_args(a, NULL, a, n, n, 1U, n * n, 0U);

    if (st == ADCS_OK) {
        double tmp[MATN_CAP];
        (void)memcpy(tmp, a, n * n * sizeof(double));
        symmetrise_in_place(tmp, n);
        st = commit(tmp, n * n, a);
    }
    return st;
}

/**
 * Cholesky factorisation into a caller's n x n buffer (no argument checks), its upper triangle zero.
 * Reads only the lower triangle of a, each element before it writes that place: l may be a itself.
 */
static adcs_status_t cholesky_into(const double *a, size_t n, double *l)
{
    adcs_status_t st = ADCS_OK;
    size_t i;
    size_t j;
    size_t k;

    for (j = 0U; (j < n) && (st == ADCS_OK); j++) {
        double d = a[(j * n) + j];
        for (k = 0U; k < j; k++) {
            d -= l[(j * n) + k] * l[(j * n) + k];
        }
        if (!(d > 0.0) || !adcs_isfinite(d)) {
            st = ADCS_ERR_SINGULAR;
        } else {
            double ljj = sqrt(d);
            for (k = 0U; k < j; k++) {
                l[(k * n) + j] = 0.0; /* above the diagonal */
            }
            l[(j * n) + j] = ljj;
            for (i = j + 1U; i < n; i++) {
                double s = a[(i * n) + j];
                for (k = 0U; k < j; k++) {
                    s -= l[(i * n) + k] * l[(j * n) + k];
                }
                l[(i * n) + j] = s / ljj;
            }
        }
    }
    return st;
}

/**
 * Solve L L^T x = b in place for `count` right-hand sides of n elements each, element i of right-hand
 * side r at x[r * s_rhs + i * s_elem]: the columns of a row-major n x count matrix (s_rhs = 1, s_elem =
 * count) or its rows (s_rhs = n, s_elem = 1). Two right-hand sides at a time, each with its own sums in
 * the same order, so that they share the loads of L (an odd last one is solved twice, alike). No
 * argument checks; the diagonal of l must be positive.
 */
static void cholesky_solve_in_place(const double *l, size_t n, size_t count, size_t s_rhs, size_t s_elem, double *x)
{
    for (size_t r = 0U; r < count; r += 2U) {
        double *x0 = &x[r * s_rhs];
        double *x1 = ((r + 1U) < count) ? &x[(r + 1U) * s_rhs] : x0;
        /* forward substitution: L y = b */
        for (size_t i = 0U; i < n; i++) {
            double s0 = x0[i * s_elem];
            double s1 = x1[i * s_elem];
            for (size_t k = 0U; k < i; k++) {
                s0 -= l[(i * n) + k] * x0[k * s_elem];
                s1 -= l[(i * n) + k] * x1[k * s_elem];
            }
            x1[i * s_elem] = s1 / l[(i * n) + i];
            x0[i * s_elem] = s0 / l[(i * n) + i];
        }
        /* back substitution: L^T x = y */
        for (size_t i = n; i > 0U; i--) {
            size_t q = i - 1U;
            double s0 = x0[q * s_elem];
            double s1 = x1[q * s_elem];
            for (size_t k = q + 1U; k < n; k++) {
                s0 -= l[(k * n) + q] * x0[k * s_elem];
                s1 -= l[(k * n) + q] * x1[k * s_elem];
            }
            x1[q * s_elem] = s1 / l[(q * n) + q];
            x0[q * s_elem] = s0 / l[(q * n) + q];
        }
    }
}

/** Solve L L^T X = B into a caller's n x m buffer x, which may alias b (no argument checks). */
static void cholesky_solve_into(const double *l, const double *b, size_t n, size_t m, double *x)
{
    if (x != b) {
        (void)memcpy(x, b, n * m * sizeof(double));
    }
    cholesky_solve_in_place(l, n, m, 1U, m, x);
}

adcs_status_t adcs_matn_cholesky(const double *a, size_t n, double *l)
{
    double tmp[MATN_CAP];
    adcs_status_t st = check_args(a, NULL, l, n, n, 1U, n * n, 0U);

    if (st == ADCS_OK) {
        st = cholesky_into(a, n, tmp);
    }
    if (st == ADCS_OK) {
        st = commit(tmp, n * n, l);
    }
    return st;
}

adcs_status_t adcs_matn_cholesky_solve(const double *l, const double *b, size_t n, size_t m,
                                       double *x)
{
    adcs_status_t st = check_args(l, b, x, n, m, 1U, n * n, n * m);

    for (size_t i = 0U; (i < n) && (st == ADCS_OK); i++) {
        if (!(l[(i * n) + i] > 0.0)) {
            st = ADCS_ERR_SINGULAR;
        }
    }
    if (st == ADCS_OK) {
        double tmp[MATN_CAP];
        cholesky_solve_into(l, b, n, m, tmp);
        st = commit(tmp, n * m, x);
    }
    return st;
}

adcs_status_t adcs_matn_spd_inverse(const double *a, size_t n, double *ainv)
{
    double l[MATN_CAP];
    adcs_status_t st = check_args(a, NULL, ainv, n, n, 1U, n * n, 0U);

    if (st == ADCS_OK) {
        st = cholesky_into(a, n, l);
    }
    if (st == ADCS_OK) {
        double tmp[MATN_CAP];
        (void)memset(tmp, 0, n * n * sizeof(double));
        for (size_t i = 0U; i < n; i++) {
            tmp[(i * n) + i] = 1.0;
        }
        cholesky_solve_into(l, tmp, n, n, tmp);
        for (size_t i = 0U; i < n; i++) {
            for (size_t j = 0U; j < i; j++) {
                double s = 0.5 * (tmp[(i * n) + j] + tmp[(j * n) + i]);
                tmp[(i * n) + j] = s;
                tmp[(j * n) + i] = s;
            }
        }
        st = commit(tmp, n * n, ainv);
    }
    return st;
}

/*
 * The Kalman kernels' products, without the generic functions' checks and copies (the caller has
 * checked the arguments, and checks the result once). Each element is adcs_matn_mul()'s sum over k in
 * order from 0.0, with the terms whose factor is an exact zero left out: such a term is +0.0 or -0.0
 * (the factors are finite), and adding either to a sum that started at +0.0 leaves it as it was (a
 * sum started at +0.0 is never -0.0 under round-to-nearest), so the results are the generic
 * functions' bit for bit. What is skipped is the structure of H (rows of an identity, columns of zeros),
 * of I - K H and of R, found from the values themselves: no filter states its structure.
 */

/** The places of the elements that are not exact zeros, line by line, in ascending order. */
typedef struct {
    uint8_t count[ADCS_MATN_MAX];  /**< non-zeros of line i */
    uint8_t index[MATN_CAP];       /**< their places: index[i * ADCS_MATN_MAX + q], q < count[i] */
} nonzeros_t;

/**
 * The non-zeros of each of the `lines` lines of `len` elements, element q of line i at
 * a[i * s_line + q * s_elem]: the rows of a row-major matrix (s_line = its columns, s_elem = 1) or
 * its columns (s_line = 1, s_elem = its columns).
 */
static void find_nonzeros(const double *a, size_t lines, size_t len, size_t s_line, size_t s_elem,
                          nonzeros_t *nz)
{
    for (size_t i = 0U; i < lines; i++) {
        uint8_t c = 0U;
        for (size_t q = 0U; q < len; q++) {
            if (a[(i * s_line) + (q * s_elem)] != 0.0) {
                nz->index[(i * ADCS_MATN_MAX) + c] = (uint8_t)q;
                c++;
            }
        }
        nz->count[i] = c;
    }
}

/**
 * C = A B into c (n x p; A n x m, B m x p), each sum over the non-zeros of A's row i only (the gain's
 * H (P H^T): a few elements, no pairing).
 */
static void sparse_rows_into(const double *a, const double *b, size_t n, size_t m, size_t p, const nonzeros_t *a_rows,
                             double *c)
{
    for (size_t i = 0U; i < n; i++) {
        const uint8_t *ks = &a_rows->index[i * ADCS_MATN_MAX];
        for (size_t j = 0U; j < p; j++) {
            double s = 0.0;
            for (size_t q = 0U; q < a_rows->count[i]; q++) {
                s += a[(i * m) + ks[q]] * b[(ks[q] * p) + j];
            }
            c[(i * p) + j] = s;
        }
    }
}

/**
 * C = A B' into c (n x p), element (k, j) of B' at b[k * sk + j * sj] (as strided_into()), each sum
 * over the non-zeros of B''s column j only. Two elements of a column at a time, each its own sum in order.
 */
static void sparse_cols_into(const double *a, const double *b, size_t n, size_t m, size_t p, size_t sk,
                             size_t sj, const nonzeros_t *b_cols, double *c)
{
    for (size_t j = 0U; j < p; j++) {
        const uint8_t *ks = &b_cols->index[j * ADCS_MATN_MAX];
        const size_t count = b_cols->count[j];
        double bv[ADCS_MATN_MAX];
        size_t i = 0U;
        for (size_t q = 0U; q < count; q++) {
            bv[q] = b[(ks[q] * sk) + (j * sj)];
        }
        for (; (i + 1U) < n; i += 2U) {
            const double *a0 = &a[i * m];
            const double *a1 = &a[(i + 1U) * m];
            double s0 = 0.0;
            double s1 = 0.0;
            for (size_t q = 0U; q < count; q++) {
                s0 += a0[ks[q]] * bv[q];
                s1 += a1[ks[q]] * bv[q];
            }
            c[(i * p) + j] = s0;
            c[((i + 1U) * p) + j] = s1;
        }
        if (i < n) {
            const double *ai = &a[i * m];
            double s = 0.0;
            for (size_t q = 0U; q < count; q++) {
                s += ai[ks[q]] * bv[q];
            }
            c[(i * p) + j] = s;
        }
    }
}

/**
 * (I - K H)^T into ikht (n x n; K n x m, H m x n), h_cols the non-zeros of H's columns: element (i, j) of I - K H is
 * 1.0 - s on the diagonal and -s off it, s the sum of K H's element; (-s) + 1.0, the negated product
 * with the identity added, is the same number.
 */
static void i_minus_kh_into(const double *k, const double *h, size_t n, size_t m, const nonzeros_t *h_cols,
                            double *ikht)
{
    for (size_t j = 0U; j < n; j++) {
        const uint8_t *ks = &h_cols->index[j * ADCS_MATN_MAX];
        size_t count = h_cols->count[j];
        for (size_t i = 0U; i < n; i++) {
            double s = 0.0;
            for (size_t q = 0U; q < count; q++) {
                s += k[(i * m) + ks[q]] * h[(ks[q] * n) + j];
            }
            if (i == j) {
                ikht[(j * n) + i] = 1.0 - s;
            } else {
                ikht[(j * n) + i] = -s;
            }
        }
    }
}

/** Pairs of lanes: two elements computed side by side, each its own sum in order (a compiler may pair them). */
#define LANES 2U

/** Row i of (I - K H) P into ikh_p (n): each element a sum over the non-zeros of row i of I - K H. */
static void ikh_p_row(const double *p, const double *ikht, size_t n, size_t i, const nonzeros_t *ikh_rows,
                      double *ikh_p)
{
    double av[ADCS_MATN_MAX]; /* the non-zeros of row i of I - K H */
    const double *prow[ADCS_MATN_MAX];
    const uint8_t *ls = &ikh_rows->index[i * ADCS_MATN_MAX];
    const size_t nl = ikh_rows->count[i];
    size_t j;

    for (size_t q = 0U; q < nl; q++) {
        av[q] = ikht[(ls[q] * n) + i];
        prow[q] = &p[ls[q] * n];
    }
    for (j = 0U; (j + LANES) <= n; j += LANES) {
        double acc[LANES] = {0.0, 0.0};
        for (size_t q = 0U; q < nl; q++) {
            for (size_t t = 0U; t < LANES; t++) {
                acc[t] += av[q] * prow[q][j + t];
            }
        }
        for (size_t t = 0U; t < LANES; t++) {
            ikh_p[j + t] = acc[t];
        }
    }
    for (; j < n; j++) {
        double s = 0.0;
        for (size_t q = 0U; q < nl; q++) {
            s += av[q] * prow[q][j];
        }
        ikh_p[j] = s;
    }
}

/**
 * A row of ((I - K H) P) (I - K H)^T into out_i (n) from that row of (I - K H) P: element j a sum over
 * the non-zeros of row j of I - K H, a pair of elements over the union of their rows' non-zeros.
 */
static void times_ikh_t_row(const double *ikh_p, const double *ikht, size_t n, const nonzeros_t *ikh_rows,
                            const nonzeros_t *ikh_pairs, double *out_i)
{
    size_t j;

    for (j = 0U; (j + LANES) <= n; j += LANES) {
        const uint8_t *ks = &ikh_pairs->index[(j / LANES) * ADCS_MATN_MAX];
        const size_t nk = ikh_pairs->count[j / LANES];
        double acc[LANES] = {0.0, 0.0};
        for (size_t q = 0U; q < nk; q++) {
            const double *row_l = &ikht[ks[q] * n];
            for (size_t t = 0U; t < LANES; t++) {
                acc[t] += ikh_p[ks[q]] * row_l[j + t];
            }
        }
        for (size_t t = 0U; t < LANES; t++) {
            out_i[j + t] = acc[t];
        }
    }
    for (; j < n; j++) {
        const uint8_t *ks = &ikh_rows->index[j * ADCS_MATN_MAX];
        const size_t nk = ikh_rows->count[j];
        double s = 0.0;
        for (size_t q = 0U; q < nk; q++) {
            s += ikh_p[ks[q]] * ikht[(ks[q] * n) + j];
        }
        out_i[j] = s;
    }
}

/** Row i of K R K^T added to out_i (n): row i of K R first (sums over the non-zeros of R's columns). */
static void add_krk_row(const double *k, const double *r, size_t n, size_t m, size_t i, const nonzeros_t *r_cols,
                        double *out_i)
{
    double kr[ADCS_MATN_MAX]; /* row i of K R */
    size_t j;

    for (size_t c = 0U; c < m; c++) {
        const uint8_t *ks = &r_cols->index[c * ADCS_MATN_MAX];
        const size_t nk = r_cols->count[c];
        double s = 0.0;
        for (size_t q = 0U; q < nk; q++) {
            s += k[(i * m) + ks[q]] * r[(ks[q] * m) + c];
        }
        kr[c] = s;
    }
    for (j = 0U; (j + LANES) <= n; j += LANES) {
        double acc[LANES] = {0.0, 0.0};
        for (size_t c = 0U; c < m; c++) {
            for (size_t t = 0U; t < LANES; t++) {
                acc[t] += kr[c] * k[((j + t) * m) + c];
            }
        }
        for (size_t t = 0U; t < LANES; t++) {
            out_i[j + t] = out_i[j + t] + acc[t];
        }
    }
    for (; j < n; j++) {
        double s = 0.0;
        for (size_t c = 0U; c < m; c++) {
            s += kr[c] * k[(j * m) + c];
        }
        out_i[j] = out_i[j] + s;
    }
}

adcs_status_t adcs_kalman_cholesky(const double *a, size_t n, double *l)
{
    /* for a finite a, a non-finite element of the factor makes a later pivot fail: the same status */
    return cholesky_into(a, n, l);
}

adcs_status_t adcs_kalman_symmetrise(double *p, size_t n)
{
    symmetrise_in_place(p, n);
    return adcs_array_isfinite(p, n * n) ? ADCS_OK : ADCS_ERR_NANINF;
}

adcs_status_t adcs_kalman_gain(const double *p, const double *h, const double *r, size_t n, size_t m, double *k,
                               double *l_s)
{
    /* zero-initialised for the analyser, which cannot follow the dimensions */
    double ph_t[MATN_CAP] = {0};    /* P H^T, n x m; then K, n x m */
    double s[MATN_CAP] = {0};       /* H P H^T + R, m x m; then its Cholesky factor L */
    nonzeros_t h_rows = {{0}, {0}}; /* zeroed for the compiler, which cannot follow the counts */
    adcs_status_t st;

    find_nonzeros(h, m, n, n, 1U, &h_rows);
    sparse_cols_into(p, h, n, n, m, 1U, n, &h_rows, ph_t); /* P H^T: H's row j is column j */
    sparse_rows_into(h, ph_t, m, n, m, &h_rows, s);  /* H (P H^T) */
    for (size_t i = 0U; i < (m * m); i++) {
        s[i] = s[i] + r[i];
    }
    st = adcs_array_isfinite(s, m * m) ? cholesky_into(s, m, s) : ADCS_ERR_NANINF;
    if (st == ADCS_OK) {
        /* each row of K solves S K^T = H P = (P H^T)^T (P symmetric), in place in P H^T's row: an
         * m x 1 right-hand side of its own */
        cholesky_solve_in_place(s, m, n, m, 1U, ph_t);
        st = commit(ph_t, n * m, k);
    }
    if ((st == ADCS_OK) && (l_s != NULL)) {
        (void)memcpy(l_s, s, m * m * sizeof(double));
    }
    return st;
}

adcs_status_t adcs_matn_kalman_gain(const double *p, const double *h, const double *r, size_t n,
                                    size_t m, double *k, double *l_s)
{
    adcs_status_t st = ((k == NULL) || (r == NULL)) ? ADCS_ERR_NULL
                                                    : check_args(p, h, k, n, n, m, n * n, m * n);

    if ((st == ADCS_OK) && !adcs_array_isfinite(r, m * m)) {
        st = ADCS_ERR_NANINF;
    }
    if (st == ADCS_OK) {
        st = adcs_kalman_gain(p, h, r, n, m, k, l_s);
    }
    return st;
}

adcs_status_t adcs_kalman_joseph(const double *p, const double *k, const double *h, const double *r, size_t n,
                                 size_t m, double *p_out)
{
    double ikht[MATN_CAP] = {0}; /* (I - K H)^T; zeroed for the analyser, which cannot follow the dimensions */
    double updated[MATN_CAP] = {0}; /* (I - K H) P (I - K H)^T + K R K^T, then symmetrised */
    nonzeros_t nz = {{0}, {0}};     /* H's columns, then the rows of I - K H */
    nonzeros_t pairs = {{0}, {0}};
    nonzeros_t r_cols = {{0}, {0}};

    find_nonzeros(h, n, m, 1U, n, &nz);
    i_minus_kh_into(k, h, n, m, &nz, ikht);
    find_nonzeros(ikht, n, n, 1U, n, &nz); /* row i of I - K H is column i of its transpose */
    for (size_t b = 0U; ((b + 1U) * LANES) <= n; b++) {
        uint8_t c = 0U;
        for (size_t l = 0U; l < n; l++) {
            bool any = false;
            for (size_t t = 0U; t < LANES; t++) {
                any = any || (ikht[(l * n) + (b * LANES) + t] != 0.0);
            }
            if (any) {
                pairs.index[(b * ADCS_MATN_MAX) + c] = (uint8_t)l;
                c++;
            }
        }
        pairs.count[b] = c;
    }
    find_nonzeros(r, m, m, 1U, m, &r_cols);
    /* a row at a time: row i of (I - K H) P, times (I - K H)^T, plus row i of K R K^T */
    for (size_t i = 0U; i < n; i++) {
        double ikh_p[ADCS_MATN_MAX];
        ikh_p_row(p, ikht, n, i, &nz, ikh_p);
        times_ikh_t_row(ikh_p, ikht, n, &nz, &pairs, &updated[i * n]);
        add_krk_row(k, r, n, m, i, &r_cols, &updated[i * n]);
    }
    symmetrise_in_place(updated, n);
    return commit(updated, n * n, p_out);
}

adcs_status_t adcs_matn_joseph(const double *p, const double *k, const double *h, const double *r,
                               size_t n, size_t m, double *p_out)
{
    adcs_status_t st = ((p == NULL) || (r == NULL)) ? ADCS_ERR_NULL
                                                    : check_args(k, h, p_out, n, m, n, n * m, m * n);

    if ((st == ADCS_OK) && (!adcs_array_isfinite(p, n * n) || !adcs_array_isfinite(r, m * m))) {
        st = ADCS_ERR_NANINF;
    }
    if (st == ADCS_OK) {
        st = adcs_kalman_joseph(p, k, h, r, n, m, p_out);
    }
    return st;
}
