/**
 * @file test_math.c
 * @brief Unit tests of adcs_math: scalars, 3-vectors, 3x3 and n x m matrices.
 */
#include "test_util.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "adcs/adcs_math.h"
#include "adcs_kalman.h"
#include "sim_rng.h"

static const double TOL = 1e-15;

/* ---- scalars ---------------------------------------------------------- */

static void test_adcs_isfinite(void **state)
{
    const double a[3] = {1.0, -DBL_MAX, DBL_MIN};
    const double b[3] = {1.0, NAN, 2.0};
    const double c[2] = {INFINITY, 0.0};
    (void)state;
    assert_true(adcs_isfinite(0.0));
    assert_true(adcs_isfinite(DBL_MAX));
    assert_false(adcs_isfinite(NAN));
    assert_false(adcs_isfinite(-INFINITY));
    assert_true(adcs_array_isfinite(a, 3U));
    assert_false(adcs_array_isfinite(b, 3U));
    assert_false(adcs_array_isfinite(c, 2U));
    assert_true(adcs_array_isfinite(NULL, 0U));
    assert_true(adcs_vec3_isfinite(adcs_vec3(1.0, 2.0, 3.0)));
    assert_false(adcs_vec3_isfinite(adcs_vec3(1.0, INFINITY, 3.0)));
    assert_false(adcs_vec3_isfinite(adcs_vec3(NAN, 2.0, 3.0)));
    assert_false(adcs_vec3_isfinite(adcs_vec3(1.0, 2.0, -INFINITY)));
    assert_true(adcs_mat3_isfinite(adcs_mat3_identity()));
}

static void test_adcs_wrap_pi(void **state)
{
    (void)state;
    assert_close(adcs_wrap_pi(0.0), 0.0, TOL);
    assert_close(adcs_wrap_pi(ADCS_PI), ADCS_PI, TOL);     /* pi is inside (-pi, pi] */
    assert_close(adcs_wrap_pi(-ADCS_PI), ADCS_PI, TOL);    /* -pi maps to +pi */
    assert_close(adcs_wrap_pi(1.5 * ADCS_PI), -0.5 * ADCS_PI, 1e-15);
    assert_close(adcs_wrap_pi(-1.5 * ADCS_PI), 0.5 * ADCS_PI, 1e-15);
    assert_close(adcs_wrap_pi(-3.0 * ADCS_PI), ADCS_PI, 1e-15);
    assert_close(adcs_wrap_pi(10.0), 10.0 - (4.0 * ADCS_PI), 1e-14);
}

/* ---- 3-vectors -------------------------------------------------------- */

static void test_adcs_vec3_ops(void **state)
{
    adcs_vec3_t x = adcs_vec3(1.0, 0.0, 0.0);
    adcs_vec3_t y = adcs_vec3(0.0, 1.0, 0.0);
    adcs_vec3_t a = adcs_vec3(1.0, 2.0, 3.0);
    adcs_vec3_t b = adcs_vec3(-4.0, 5.0, 0.5);
    (void)state;
    /* right-handed: x cross y = z */
    assert_vec3_close(adcs_vec3_cross(x, y), adcs_vec3(0.0, 0.0, 1.0), TOL);
    /* (1,2,3) x (-4,5,0.5) = (2*0.5-3*5, 3*(-4)-1*0.5, 1*5-2*(-4)) */
    assert_vec3_close(adcs_vec3_cross(a, b), adcs_vec3(-14.0, -12.5, 13.0), TOL);
    assert_close(adcs_vec3_dot(a, b), -4.0 + 10.0 + 1.5, TOL);
    assert_vec3_close(adcs_vec3_add(a, b), adcs_vec3(-3.0, 7.0, 3.5), TOL);
    assert_vec3_close(adcs_vec3_sub(a, b), adcs_vec3(5.0, -3.0, 2.5), TOL);
    assert_vec3_close(adcs_vec3_scale(a, -2.0), adcs_vec3(-2.0, -4.0, -6.0), TOL);
    assert_close(adcs_vec3_norm(adcs_vec3(3.0, 4.0, 12.0)), 13.0, TOL);
}

static void test_adcs_vec3_normalise(void **state)
{
    adcs_vec3_t u = adcs_vec3(9.0, 9.0, 9.0);
    (void)state;
    assert_status(adcs_vec3_normalise(adcs_vec3(3.0, 4.0, 12.0), &u), ADCS_OK);
    assert_vec3_close(u, adcs_vec3(3.0 / 13.0, 4.0 / 13.0, 12.0 / 13.0), TOL);
    /* failures leave the output untouched */
    u = adcs_vec3(9.0, 9.0, 9.0);
    assert_status(adcs_vec3_normalise(adcs_vec3(0.0, 0.0, 0.0), &u), ADCS_ERR_DEGENERATE);
    assert_status(adcs_vec3_normalise(adcs_vec3(NAN, 0.0, 1.0), &u), ADCS_ERR_NANINF);
    assert_status(adcs_vec3_normalise(adcs_vec3(DBL_MAX, DBL_MAX, 0.0), &u), ADCS_ERR_NANINF);
    assert_status(adcs_vec3_normalise(adcs_vec3(1.0, 0.0, 0.0), NULL), ADCS_ERR_NULL);
    assert_vec3_close(u, adcs_vec3(9.0, 9.0, 9.0), 0.0);
}

/* ---- 3x3 matrices ----------------------------------------------------- */

static adcs_mat3_t mat3(double a00, double a01, double a02, double a10, double a11, double a12,
                        double a20, double a21, double a22)
{
    adcs_mat3_t r;

    r.m[0][0] = a00;
    r.m[0][1] = a01;
    r.m[0][2] = a02;
    r.m[1][0] = a10;
    r.m[1][1] = a11;
    r.m[1][2] = a12;
    r.m[2][0] = a20;
    r.m[2][1] = a21;
    r.m[2][2] = a22;
    return r;
}

static void test_adcs_mat3_ops(void **state)
{
    adcs_mat3_t a = mat3(1.0, 2.0, 3.0, 0.0, 1.0, 4.0, 5.0, 6.0, 0.0);
    adcs_mat3_t b = mat3(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 2.0);
    adcs_vec3_t v = adcs_vec3(1.0, -1.0, 2.0);
    adcs_vec3_t w = adcs_vec3(0.3, -0.7, 1.1);
    (void)state;
    assert_close(adcs_mat3_det(a), 1.0, TOL);
    assert_close(adcs_mat3_det(b), 2.0, TOL);
    /* A B by hand: row i of A times the columns of B */
    assert_mat3_close(adcs_mat3_mul(a, b), mat3(-2.0, 1.0, 6.0, -1.0, 0.0, 8.0, -6.0, 5.0, 0.0), TOL);
    assert_vec3_close(adcs_mat3_mul_vec(a, v), adcs_vec3(5.0, 7.0, -1.0), TOL);
    assert_mat3_close(adcs_mat3_transpose(a), mat3(1.0, 0.0, 5.0, 2.0, 1.0, 6.0, 3.0, 4.0, 0.0), TOL);
    assert_mat3_close(adcs_mat3_add(a, b), mat3(1.0, 3.0, 3.0, -1.0, 1.0, 4.0, 5.0, 6.0, 2.0), TOL);
    assert_mat3_close(adcs_mat3_scale(b, 3.0), mat3(0.0, 3.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.0, 6.0), TOL);
    /* [v x] w = v x w */
    assert_vec3_close(adcs_mat3_mul_vec(adcs_mat3_skew(v), w), adcs_vec3_cross(v, w), TOL);
    assert_mat3_close(adcs_mat3_mul(adcs_mat3_identity(), a), a, 0.0);
}

static void test_adcs_mat3_inverse(void **state)
{
    /* a classic integer example: det = 1, inverse integral */
    adcs_mat3_t a = mat3(1.0, 2.0, 3.0, 0.0, 1.0, 4.0, 5.0, 6.0, 0.0);
    adcs_mat3_t sentinel = mat3(7.0, 7.0, 7.0, 7.0, 7.0, 7.0, 7.0, 7.0, 7.0);
    adcs_mat3_t inv = sentinel;
    (void)state;
    assert_status(adcs_mat3_inverse(a, &inv), ADCS_OK);
    assert_mat3_close(inv, mat3(-24.0, 18.0, 5.0, 20.0, -15.0, -4.0, -5.0, 4.0, 1.0), 1e-13);
    assert_mat3_close(adcs_mat3_mul(a, inv), adcs_mat3_identity(), 1e-13);

    inv = sentinel;
    /* rank 2: third row = first + second */
    assert_status(adcs_mat3_inverse(mat3(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 5.0, 7.0, 9.0), &inv),
                  ADCS_ERR_SINGULAR);
    assert_status(adcs_mat3_inverse(mat3(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), &inv),
                  ADCS_ERR_SINGULAR);
    assert_status(adcs_mat3_inverse(mat3(1.0, 0.0, 0.0, 0.0, NAN, 0.0, 0.0, 0.0, 1.0), &inv),
                  ADCS_ERR_NANINF);
    /* det overflows */
    assert_status(adcs_mat3_inverse(adcs_mat3_scale(adcs_mat3_identity(), 1e200), &inv),
                  ADCS_ERR_NANINF);
    /* subnormal elements: det underflows to 0 */
    assert_status(adcs_mat3_inverse(adcs_mat3_scale(adcs_mat3_identity(), 1e-310), &inv),
                  ADCS_ERR_SINGULAR);
    assert_status(adcs_mat3_inverse(a, NULL), ADCS_ERR_NULL);
    assert_mat3_close(inv, sentinel, 0.0);
}

/* ---- n x m matrices --------------------------------------------------- */

static void test_adcs_matn_mul(void **state)
{
    const double a[6] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};       /* 2 x 3 */
    const double b[6] = {7.0, 8.0, 9.0, 10.0, 11.0, 12.0};    /* 3 x 2 */
    const double bt[6] = {7.0, 9.0, 11.0, 8.0, 10.0, 12.0};   /* B^T, 2 x 3 */
    const double ab[4] = {58.0, 64.0, 139.0, 154.0};          /* by hand */
    double c[4] = {0.0};
    double at[6] = {0.0};
    double sq[4] = {1.0, 2.0, 3.0, 4.0};
    size_t i;
    (void)state;
    assert_status(adcs_matn_mul(a, b, 2U, 3U, 2U, c), ADCS_OK);
    for (i = 0U; i < 4U; i++) {
        assert_close(c[i], ab[i], 0.0);
    }
    (void)memset(c, 0, sizeof(c));
    assert_status(adcs_matn_mul_bt(a, bt, 2U, 3U, 2U, c), ADCS_OK);
    for (i = 0U; i < 4U; i++) {
        assert_close(c[i], ab[i], 0.0);
    }
    assert_status(adcs_matn_transpose(a, 2U, 3U, at), ADCS_OK);
    assert_close(at[0], 1.0, 0.0);
    assert_close(at[1], 4.0, 0.0);
    assert_close(at[2], 2.0, 0.0);
    assert_close(at[5], 6.0, 0.0);
    /* the output may alias an input: S = S S in place */
    assert_status(adcs_matn_mul(sq, sq, 2U, 2U, 2U, sq), ADCS_OK);
    assert_close(sq[0], 7.0, 0.0);
    assert_close(sq[1], 10.0, 0.0);
    assert_close(sq[2], 15.0, 0.0);
    assert_close(sq[3], 22.0, 0.0);
    /* a 9 x 9 times the identity is itself */
    {
        double big[81];
        double eye[81] = {0.0};
        double out[81];
        for (i = 0U; i < 81U; i++) {
            big[i] = (double)i - 40.0;
        }
        for (i = 0U; i < 9U; i++) {
            eye[(i * 9U) + i] = 1.0;
        }
        assert_status(adcs_matn_mul(big, eye, 9U, 9U, 9U, out), ADCS_OK);
        assert_memory_equal(big, out, sizeof(big));
    }
}

static void test_adcs_matn_add_symmetrise(void **state)
{
    const double a[4] = {1.0, 2.0, 3.0, 4.0};
    const double b[4] = {0.5, -1.0, 2.0, 0.0};
    double c[4];
    double s[9] = {1.0, 2.0, 4.0, 0.0, 5.0, 6.0, 0.0, 8.0, 9.0};
    (void)state;
    assert_status(adcs_matn_add_scaled(a, b, -2.0, 2U, 2U, c), ADCS_OK);
    assert_close(c[0], 0.0, 0.0);
    assert_close(c[1], 4.0, 0.0);
    assert_close(c[2], -1.0, 0.0);
    assert_close(c[3], 4.0, 0.0);
    assert_status(adcs_matn_symmetrise(s, 3U), ADCS_OK);
    assert_close(s[1], 1.0, 0.0);
    assert_close(s[3], 1.0, 0.0);
    assert_close(s[2], 2.0, 0.0);
    assert_close(s[6], 2.0, 0.0);
    assert_close(s[5], 7.0, 0.0);
    assert_close(s[7], 7.0, 0.0);
    assert_close(s[4], 5.0, 0.0);
}

static void test_adcs_matn_cholesky(void **state)
{
    /* a classic example with an integral factor */
    const double a[9] = {4.0, 12.0, -16.0, 12.0, 37.0, -43.0, -16.0, -43.0, 98.0};
    const double l_expect[9] = {2.0, 0.0, 0.0, 6.0, 1.0, 0.0, -8.0, 5.0, 3.0};
    const double b[3] = {1.0, 2.0, 3.0};
    double l[9];
    double x[3];
    double ax[3];
    double ainv[9];
    double prod[9];
    size_t i;
    (void)state;
    assert_status(adcs_matn_cholesky(a, 3U, l), ADCS_OK);
    for (i = 0U; i < 9U; i++) {
        assert_close(l[i], l_expect[i], 1e-14);
    }
    assert_status(adcs_matn_cholesky_solve(l, b, 3U, 1U, x), ADCS_OK);
    assert_status(adcs_matn_mul(a, x, 3U, 3U, 1U, ax), ADCS_OK);
    for (i = 0U; i < 3U; i++) {
        assert_close(ax[i], b[i], 1e-11);
    }
    assert_status(adcs_matn_spd_inverse(a, 3U, ainv), ADCS_OK);
    assert_status(adcs_matn_mul(a, ainv, 3U, 3U, 3U, prod), ADCS_OK);
    for (i = 0U; i < 9U; i++) {
        assert_close(prod[i], ((i % 4U) == 0U) ? 1.0 : 0.0, 1e-11);
    }
    assert_close(ainv[1], ainv[3], 0.0); /* exactly symmetric */
    assert_close(ainv[2], ainv[6], 0.0);
    assert_close(ainv[5], ainv[7], 0.0);
}

/** Random symmetric positive-definite n x n: M M^T + n I, M uniform in [-1, 1). */
static void random_spd(sim_rng_t *rng, size_t n, double *a)
{
    double m[81];
    size_t i;

    for (i = 0U; i < (n * n); i++) {
        m[i] = sim_rng_range(rng, -1.0, 1.0);
    }
    assert_status(adcs_matn_mul_bt(m, m, n, n, n, a), ADCS_OK);
    for (i = 0U; i < n; i++) {
        a[(i * n) + i] += (double)n;
    }
}

static void test_adcs_matn_spd_property(void **state)
{
    sim_rng_t rng;
    double a[81];
    double ainv[81];
    double prod[81];
    double l[81];
    double llt[81];
    size_t trial;
    size_t n;
    size_t i;
    (void)state;
    sim_rng_seed(&rng, 20261212U);
    for (trial = 0U; trial < 2000U; trial++) {
        n = 1U + (trial % 9U);
        random_spd(&rng, n, a);
        assert_status(adcs_matn_cholesky(a, n, l), ADCS_OK);
        assert_status(adcs_matn_mul_bt(l, l, n, n, n, llt), ADCS_OK);
        assert_status(adcs_matn_spd_inverse(a, n, ainv), ADCS_OK);
        assert_status(adcs_matn_mul(a, ainv, n, n, n, prod), ADCS_OK);
        for (i = 0U; i < (n * n); i++) {
            /* entries of A are O(n); rounding of order n^2 eps */
            assert_close(llt[i], a[i], 1e-13);
            assert_close(prod[i], ((i % (n + 1U)) == 0U) ? 1.0 : 0.0, 1e-13);
        }
    }
}

static void test_adcs_matn_errors(void **state)
{
    const double a[4] = {1.0, 2.0, 2.0, 1.0}; /* symmetric, eigenvalues 3 and -1 */
    const double nan4[4] = {1.0, NAN, 0.0, 1.0};
    const double huge4[4] = {1e200, 1e200, 1e200, 1e200};
    const double zero_diag_l[4] = {0.0, 0.0, 1.0, 1.0};
    double out[4] = {-7.0, -7.0, -7.0, -7.0};
    double sym[4] = {1.0, INFINITY, 0.0, 1.0};
    const double sentinel[4] = {-7.0, -7.0, -7.0, -7.0};
    (void)state;
    assert_status(adcs_matn_mul(NULL, a, 2U, 2U, 2U, out), ADCS_ERR_NULL);
    assert_status(adcs_matn_mul(a, NULL, 2U, 2U, 2U, out), ADCS_ERR_NULL);
    assert_status(adcs_matn_mul(a, a, 2U, 2U, 2U, NULL), ADCS_ERR_NULL);
    assert_status(adcs_matn_mul(a, a, 0U, 2U, 2U, out), ADCS_ERR_RANGE);
    assert_status(adcs_matn_mul(a, a, 2U, 10U, 2U, out), ADCS_ERR_RANGE);
    assert_status(adcs_matn_mul(a, a, 2U, 2U, 10U, out), ADCS_ERR_RANGE);
    assert_status(adcs_matn_mul_bt(a, a, 2U, 2U, 0U, out), ADCS_ERR_RANGE);
    assert_status(adcs_matn_mul(nan4, a, 2U, 2U, 2U, out), ADCS_ERR_NANINF);
    assert_status(adcs_matn_mul(a, nan4, 2U, 2U, 2U, out), ADCS_ERR_NANINF);
    /* finite inputs whose product overflows */
    assert_status(adcs_matn_mul(huge4, huge4, 2U, 2U, 2U, out), ADCS_ERR_NANINF);
    assert_status(adcs_matn_transpose(nan4, 2U, 2U, out), ADCS_ERR_NANINF);
    assert_status(adcs_matn_transpose(a, 2U, 2U, NULL), ADCS_ERR_NULL);
    assert_status(adcs_matn_add_scaled(a, a, NAN, 2U, 2U, out), ADCS_ERR_NANINF);
    assert_status(adcs_matn_add_scaled(huge4, huge4, 1e200, 2U, 2U, out), ADCS_ERR_NANINF);
    assert_status(adcs_matn_add_scaled(a, NULL, 1.0, 2U, 2U, out), ADCS_ERR_NULL);
    assert_status(adcs_matn_symmetrise(sym, 2U), ADCS_ERR_NANINF);
    assert_close(sym[0], 1.0, 0.0);
    assert_status(adcs_matn_symmetrise(NULL, 2U), ADCS_ERR_NULL);
    assert_status(adcs_matn_symmetrise(sym, 10U), ADCS_ERR_RANGE);
    /* indefinite and singular matrices */
    assert_status(adcs_matn_cholesky(a, 2U, out), ADCS_ERR_SINGULAR);
    assert_status(adcs_matn_spd_inverse(a, 2U, out), ADCS_ERR_SINGULAR);
    {
        const double z[4] = {0.0, 0.0, 0.0, 0.0};
        assert_status(adcs_matn_cholesky(z, 2U, out), ADCS_ERR_SINGULAR);
    }
    assert_status(adcs_matn_cholesky(nan4, 2U, out), ADCS_ERR_NANINF);
    assert_status(adcs_matn_cholesky(a, 0U, out), ADCS_ERR_RANGE);
    assert_status(adcs_matn_cholesky(a, 2U, NULL), ADCS_ERR_NULL);
    assert_status(adcs_matn_cholesky_solve(zero_diag_l, a, 2U, 2U, out), ADCS_ERR_SINGULAR);
    assert_status(adcs_matn_cholesky_solve(a, nan4, 2U, 2U, out), ADCS_ERR_NANINF);
    assert_status(adcs_matn_cholesky_solve(a, a, 2U, 10U, out), ADCS_ERR_RANGE);
    assert_status(adcs_matn_spd_inverse(NULL, 2U, out), ADCS_ERR_NULL);
    assert_status(adcs_matn_spd_inverse(a, 10U, out), ADCS_ERR_RANGE);
    /* a failed call wrote nothing */
    assert_memory_equal(out, sentinel, sizeof(out));
}

static void test_adcs_matn_kalman_gain_and_joseph(void **state)
{
    /* scalar by hand: P = 4, H = 1, R = 1: S = 5, K = 0.8, P+ = 0.2^2 4 + 0.8^2 1 = 0.8 */
    const double p1 = 4.0;
    const double h1 = 1.0;
    const double r1 = 1.0;
    double k1 = 0.0;
    double l1 = 0.0;
    double p1_new = 0.0;
    /* two states, one measurement of the first: the second is corrected through the covariance */
    const double p2[4] = {2.0, 1.0, 1.0, 3.0};
    const double h2[2] = {1.0, 0.0};
    const double r2 = 2.0;
    double k2[2];
    double p2_new[4];
    double sentinel[4] = {-7.0, -7.0, -7.0, -7.0};
    (void)state;
    assert_status(adcs_matn_kalman_gain(&p1, &h1, &r1, 1U, 1U, &k1, &l1), ADCS_OK);
    assert_close(k1, 0.8, 1e-15);
    assert_close(l1, sqrt(5.0), 1e-15);
    assert_status(adcs_matn_joseph(&p1, &k1, &h1, &r1, 1U, 1U, &p1_new), ADCS_OK);
    assert_close(p1_new, 0.8, 1e-15);
    /* S = 4, K = (0.5, 0.25), P+ = P - K S K^T = [[1, 0.5], [0.5, 2.75]] */
    assert_status(adcs_matn_kalman_gain(p2, h2, &r2, 2U, 1U, k2, NULL), ADCS_OK);
    assert_close(k2[0], 0.5, 1e-15);
    assert_close(k2[1], 0.25, 1e-15);
    assert_status(adcs_matn_joseph(p2, k2, h2, &r2, 2U, 1U, p2_new), ADCS_OK);
    assert_close(p2_new[0], 1.0, 1e-15);
    assert_close(p2_new[1], 0.5, 1e-15);
    assert_close(p2_new[2], 0.5, 1e-15);
    assert_close(p2_new[3], 2.75, 1e-15);
    /* statuses: S not positive definite, NULLs, NaN; nothing written */
    {
        const double r_bad = -10.0;
        const double nan_p[4] = {2.0, NAN, 1.0, 3.0};
        assert_status(adcs_matn_kalman_gain(p2, h2, &r_bad, 2U, 1U, sentinel, NULL), ADCS_ERR_SINGULAR);
        assert_status(adcs_matn_kalman_gain(p2, h2, NULL, 2U, 1U, sentinel, NULL), ADCS_ERR_NULL);
        assert_status(adcs_matn_kalman_gain(p2, h2, &r2, 2U, 1U, NULL, NULL), ADCS_ERR_NULL);
        assert_status(adcs_matn_kalman_gain(nan_p, h2, &r2, 2U, 1U, sentinel, NULL), ADCS_ERR_NANINF);
        assert_status(adcs_matn_joseph(p2, k2, h2, &r2, 2U, 1U, NULL), ADCS_ERR_NULL);
        assert_status(adcs_matn_joseph(nan_p, k2, h2, &r2, 2U, 1U, sentinel), ADCS_ERR_NANINF);
        assert_status(adcs_matn_joseph(p2, k2, h2, &r2, 10U, 1U, sentinel), ADCS_ERR_RANGE);
        /* a non-finite R, a missing P or R, and an S that overflows: refused, nothing written */
        {
            const double nan_r = NAN;
            const double big_p[4] = {1e300, 0.0, 0.0, 1e300};
            const double big_h[2] = {1e10, 0.0};
            assert_status(adcs_matn_kalman_gain(p2, h2, &nan_r, 2U, 1U, sentinel, NULL), ADCS_ERR_NANINF);
            assert_status(adcs_matn_kalman_gain(big_p, big_h, &r2, 2U, 1U, sentinel, NULL), ADCS_ERR_NANINF);
            assert_status(adcs_matn_joseph(p2, k2, h2, &nan_r, 2U, 1U, sentinel), ADCS_ERR_NANINF);
            assert_status(adcs_matn_joseph(NULL, k2, h2, &r2, 2U, 1U, sentinel), ADCS_ERR_NULL);
            assert_status(adcs_matn_joseph(p2, k2, h2, NULL, 2U, 1U, sentinel), ADCS_ERR_NULL);
        }
        assert_close(sentinel[0], -7.0, 0.0);
        assert_close(sentinel[3], -7.0, 0.0);
    }
}

/* (I - K H) P (I - K H)^T + K R K^T expanded, an identity for any K: P - C - C^T + K S K^T
 * with C = K H P and S = H P H^T + R */
static void joseph_expanded_form(const double *p, const double *k, const double *h, const double *r, size_t n,
                                 size_t m, double *out)
{
    double hp[81];
    double s[81];
    double c[81];
    double ks[81];
    double ksk[81];
    size_t i;
    size_t j;
    assert_status(adcs_matn_mul(h, p, m, n, n, hp), ADCS_OK);
    assert_status(adcs_matn_mul_bt(hp, h, m, n, m, s), ADCS_OK);
    for (i = 0U; i < (m * m); i++) {
        s[i] += r[i];
    }
    assert_status(adcs_matn_mul(k, hp, n, m, n, c), ADCS_OK);
    assert_status(adcs_matn_mul(k, s, n, m, m, ks), ADCS_OK);
    assert_status(adcs_matn_mul_bt(ks, k, n, m, n, ksk), ADCS_OK);
    for (i = 0U; i < n; i++) {
        for (j = 0U; j < n; j++) {
            out[(i * n) + j] = ((p[(i * n) + j] - c[(i * n) + j]) - c[(j * n) + i]) + ksk[(i * n) + j];
        }
    }
}

static void test_adcs_matn_joseph_any_gain(void **state)
{
    /* the Joseph form for a gain that is not the optimal one, against its expansion:
     * 9 states and 3 measurements (the MEKF's), 6 and 6 (the Euler-angle EKFs') */
    const size_t dims[2][2] = {{9U, 3U}, {6U, 6U}};
    uint32_t x = 12345U;
    size_t c;
    (void)state;
    for (c = 0U; c < 2U; c++) {
        const size_t n = dims[c][0];
        const size_t m = dims[c][1];
        double a[81];
        double p[81];
        double k[81];
        double h[81];
        double r[81];
        double got[81];
        double want[81];
        double scale = 0.0;
        size_t i;
        for (i = 0U; i < 81U; i++) {
            x ^= x << 13U;
            x ^= x >> 17U;
            x ^= x << 5U;
            a[i] = ((double)(x % 2001U) / 1000.0) - 1.0;
            k[i] = ((double)((x >> 11U) % 2001U) / 2000.0) - 0.5;
            h[i] = ((double)((x >> 5U) % 2001U) / 1000.0) - 1.0;
        }
        /* P = A A^T + I and R = 0.5 I + ..., symmetric positive definite */
        assert_status(adcs_matn_mul_bt(a, a, n, n, n, p), ADCS_OK);
        assert_status(adcs_matn_mul_bt(a, a, m, m, m, r), ADCS_OK);
        for (i = 0U; i < n; i++) {
            p[(i * n) + i] += 1.0;
        }
        for (i = 0U; i < m; i++) {
            r[(i * m) + i] += 0.5;
        }
        assert_status(adcs_matn_joseph(p, k, h, r, n, m, got), ADCS_OK);
        joseph_expanded_form(p, k, h, r, n, m, want);
        for (i = 0U; i < (n * n); i++) {
            scale = fmax(scale, fabs(want[i]));
        }
        for (i = 0U; i < (n * n); i++) {
            assert_close(got[i], 0.5 * (want[i] + want[((i % n) * n) + (i / n)]), 1e-12 * scale);
        }
    }
}

/* C = A B^T (n x p; A n x m, B p x m) summed over every k in order from 0.0: the plain product */
static void plain_mul_bt(const double *a, const double *b, size_t n, size_t m, size_t p, double *c)
{
    for (size_t i = 0U; i < n; i++) {
        for (size_t j = 0U; j < p; j++) {
            double s = 0.0;
            for (size_t k = 0U; k < m; k++) {
                s += a[(i * m) + k] * b[(j * m) + k];
            }
            c[(i * p) + j] = s;
        }
    }
}

static void plain_transpose(const double *a, size_t n, size_t m, double *at)
{
    for (size_t i = 0U; i < n; i++) {
        for (size_t j = 0U; j < m; j++) {
            at[(j * n) + i] = a[(i * m) + j];
        }
    }
}

/* The Joseph form as plain products over every term, in the order of the kernels' definition:
 * I - K H as -(K H) with 1.0 added on the diagonal, ((I - K H) P) (I - K H)^T, (K R) K^T, their sum,
 * then (A + A^T) / 2 */
static void plain_joseph(const double *p, const double *k, const double *h, const double *r, size_t n, size_t m,
                         double *out)
{
    double ht[81];
    double ikh[81];
    double pt[81];
    double tmp[81];
    double o[81];
    double rt[81];
    double kr[81];
    double krk[81];
    plain_transpose(h, m, n, ht);
    plain_mul_bt(k, ht, n, m, n, ikh);
    for (size_t i = 0U; i < (n * n); i++) {
        ikh[i] = -ikh[i];
    }
    for (size_t i = 0U; i < n; i++) {
        ikh[(i * n) + i] += 1.0;
    }
    plain_transpose(p, n, n, pt);
    plain_mul_bt(ikh, pt, n, n, n, tmp);
    plain_mul_bt(tmp, ikh, n, n, n, o);
    plain_transpose(r, m, m, rt);
    plain_mul_bt(k, rt, n, m, m, kr);
    plain_mul_bt(kr, k, n, m, n, krk);
    for (size_t i = 0U; i < (n * n); i++) {
        o[i] = o[i] + krk[i];
    }
    for (size_t i = 0U; i < n; i++) {
        for (size_t j = 0U; j < n; j++) {
            out[(i * n) + j] = 0.5 * (o[(i * n) + j] + o[(j * n) + i]);
        }
    }
}

/* The gain as plain products: S = H (P H^T) + R, its Cholesky factor, each row of K solved alone */
static void plain_gain(const double *p, const double *h, const double *r, size_t n, size_t m, double *k)
{
    double s[81];
    double l[81];
    plain_mul_bt(p, h, n, n, m, k); /* P H^T */
    {
        double kt[81];
        plain_transpose(k, n, m, kt);
        plain_mul_bt(h, kt, m, n, m, s);
    }
    for (size_t i = 0U; i < (m * m); i++) {
        s[i] = s[i] + r[i];
    }
    assert_status(adcs_matn_cholesky(s, m, l), ADCS_OK);
    for (size_t c = 0U; c < n; c++) {
        assert_status(adcs_matn_cholesky_solve(l, &k[c * m], m, 1U, &k[c * m]), ADCS_OK);
    }
}

/* One seeded case: P = A A^T + I (n x n), R = B B^T + 0.5 I with some of B's elements zero, H and K
 * with exact zeros where the pattern puts them (0: none, 1: H = [I 0], 2: half of them at random) */
static void kernel_case(sim_rng_t *rng, size_t n, size_t m, int pattern, double *p, double *k, double *h, double *r)
{
    double a[81];
    double b[81];
    for (size_t i = 0U; i < 81U; i++) {
        a[i] = sim_rng_range(rng, -1.0, 1.0);
        b[i] = (sim_rng_uniform(rng) < 0.4) ? 0.0 : sim_rng_range(rng, -1.0, 1.0);
        k[i] = (sim_rng_uniform(rng) < 0.2) ? 0.0 : sim_rng_range(rng, -0.5, 0.5);
        h[i] = sim_rng_range(rng, -1.0, 1.0);
    }
    for (size_t i = 0U; i < m; i++) {
        for (size_t j = 0U; j < n; j++) {
            if (pattern == 1) {
                h[(i * n) + j] = (i == j) ? 1.0 : 0.0;
            } else if ((pattern == 2) && (sim_rng_uniform(rng) < 0.5)) {
                h[(i * n) + j] = 0.0;
            } else {
                /* dense */
            }
        }
    }
    plain_mul_bt(a, a, n, n, n, p);
    plain_mul_bt(b, b, m, m, m, r);
    for (size_t i = 0U; i < n; i++) {
        p[(i * n) + i] += 1.0;
    }
    for (size_t i = 0U; i < m; i++) {
        r[(i * m) + i] += 0.5;
    }
}

/* The Kalman kernels leave out the terms whose factor is an exact zero and pair their sums: the
 * results must be the plain products' bit for bit, for every size, with H dense, an identity's rows or
 * half zeros, R with zeros, K with zeros (600 seeded cases) */
static void test_kalman_kernels_bit_for_bit(void **state)
{
    sim_rng_t rng;
    size_t cases = 0U;
    (void)state;
    sim_rng_seed(&rng, 20261218U);
    for (size_t n = 1U; n <= 9U; n++) {
        for (size_t m = 1U; m <= n; m++) {
            for (int pattern = 0; pattern < 3; pattern++) {
                for (int rep = 0; rep < 4; rep++) {
                    double p[81];
                    double k[81];
                    double h[81];
                    double r[81];
                    double got[81];
                    double want[81];
                    double l[81];
                    kernel_case(&rng, n, m, pattern, p, k, h, r);
                    plain_joseph(p, k, h, r, n, m, want);
                    assert_status(adcs_matn_joseph(p, k, h, r, n, m, got), ADCS_OK);
                    assert_memory_equal(got, want, n * n * sizeof(double));
                    plain_gain(p, h, r, n, m, want);
                    assert_status(adcs_matn_kalman_gain(p, h, r, n, m, got, l), ADCS_OK);
                    assert_memory_equal(got, want, n * m * sizeof(double));
                    cases++;
                }
            }
        }
    }
    assert_int_equal(cases, 45U * 3U * 4U);
}

/* the filters' kernels check what they compute: a non-finite H P H^T + R, a singular one, a covariance
 * that is no longer finite; the gain and the Joseph form then write nothing */
static void test_kalman_kernels_check_their_results(void **state)
{
    const double p[4] = {2.0, 0.5, 0.5, 1.0};
    const double h[2] = {1.0, 0.0};
    const double r_nan = NAN;
    const double r_neg = -3.0;
    const double r_big = INFINITY;
    const double k[2] = {DBL_MAX, DBL_MAX};
    const double r_ok = 0.5;
    double out[4] = {7.0, 7.0, 7.0, 7.0};
    double sym[4] = {1.0, DBL_MAX, DBL_MAX, 1.0};
    const double sentinel[4] = {7.0, 7.0, 7.0, 7.0};
    (void)state;
    assert_status(adcs_kalman_gain(p, h, &r_nan, 2U, 1U, out, NULL), ADCS_ERR_NANINF);
    assert_status(adcs_kalman_gain(p, h, &r_big, 2U, 1U, out, NULL), ADCS_ERR_NANINF);
    assert_status(adcs_kalman_gain(p, h, &r_neg, 2U, 1U, out, NULL), ADCS_ERR_SINGULAR);
    assert_status(adcs_kalman_joseph(p, k, h, &r_ok, 2U, 1U, out), ADCS_ERR_NANINF); /* K R K^T overflows */
    assert_memory_equal(out, sentinel, sizeof(out));
    assert_status(adcs_kalman_gain(p, h, &r_ok, 2U, 1U, out, NULL), ADCS_OK);
    assert_status(adcs_kalman_symmetrise(sym, 2U), ADCS_ERR_NANINF); /* (DBL_MAX + DBL_MAX) / 2 overflows */
    sym[1] = 0.25;
    sym[2] = 0.75;
    assert_status(adcs_kalman_symmetrise(sym, 2U), ADCS_OK);
    assert_true((sym[1] == 0.5) && (sym[2] == 0.5));
}

/*
 * adcs_kalman_cholesky() is adcs_matn_cholesky() for a finite matrix: the same status and, where it
 * succeeds, the same factor bit for bit (the validation of the configurations asks it alone). Seeded
 * cases of every size: positive definite, indefinite, with zeros, scaled to 1e+-300, and with a
 * pivot of 1e-300 under an element of 1e300, whose factor element overflows (an infinite element of
 * the factor must fail a later pivot, as the public function's check of its result does).
 */
static void test_kalman_cholesky_is_the_public_ones(void **state)
{
    static const double SCALE[4] = {1.0, 1e300, 1e-300, 1e150};
    sim_rng_t rng;
    size_t ok = 0U;
    size_t refused = 0U;
    (void)state;

    sim_rng_seed(&rng, 20261218U);
    for (size_t c = 0U; c < 800U; c++) {
        const size_t n = 1U + (c % 9U);
        double a[81];
        double l_public[81];
        double l_kernel[81];
        random_spd(&rng, n, a);
        for (size_t i = 0U; i < (n * n); i++) {
            a[i] *= SCALE[(c / 9U) % 4U];
        }
        if ((c % 3U) == 1U) { /* indefinite: one diagonal element made negative */
            const size_t d = (c / 3U) % n;
            a[(d * n) + d] = -a[(d * n) + d];
        }
        if ((c % 5U) == 2U) { /* an off-diagonal pair far larger than the diagonal (not SPD), or zeros */
            const size_t i = n - 1U;
            a[i] = (c % 2U == 0U) ? 1e3 * a[0] : 0.0;
            a[i * n] = a[i];
        }
        if (((c % 7U) == 3U) && (n > 1U)) { /* 1e300 / sqrt(1e-300): an infinite factor element */
            a[0] = 1e-300;
            a[n - 1U] = 1e300;
            a[(n - 1U) * n] = 1e300;
        }
        (void)memset(l_public, 0, sizeof(l_public));
        const adcs_status_t want = adcs_matn_cholesky(a, n, l_public);
        const adcs_status_t got = adcs_kalman_cholesky(a, n, l_kernel);
        if (got != want) {
            fail_msg("case %zu (n = %zu): kernel %d, public %d", c, n, (int)got, (int)want);
        }
        if (want == ADCS_OK) {
            assert_memory_equal(l_kernel, l_public, n * n * sizeof(double));
            ok++;
        } else {
            refused++;
        }
    }
    assert_true((ok > 200U) && (refused > 200U)); /* both sides of the check were taken */
}

/* a non-finite element anywhere in a matrix makes it non-finite, whichever element it is */
static void test_mat3_isfinite_every_element(void **state)
{
    const double bad[2] = {NAN, INFINITY};
    size_t k;
    size_t b;

    (void)state;
    assert_true(adcs_mat3_isfinite(adcs_mat3_identity()));
    for (b = 0U; b < 2U; b++) {
        for (k = 0U; k < 9U; k++) {
            adcs_mat3_t m = adcs_mat3_identity();
            m.m[k / 3U][k % 3U] = bad[b];
            assert_false(adcs_mat3_isfinite(m));
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_adcs_isfinite),
        cmocka_unit_test(test_adcs_wrap_pi),
        cmocka_unit_test(test_adcs_vec3_ops),
        cmocka_unit_test(test_adcs_vec3_normalise),
        cmocka_unit_test(test_adcs_mat3_ops),
        cmocka_unit_test(test_adcs_mat3_inverse),
        cmocka_unit_test(test_adcs_matn_mul),
        cmocka_unit_test(test_adcs_matn_add_symmetrise),
        cmocka_unit_test(test_adcs_matn_cholesky),
        cmocka_unit_test(test_adcs_matn_spd_property),
        cmocka_unit_test(test_adcs_matn_errors),
        cmocka_unit_test(test_adcs_matn_kalman_gain_and_joseph),
        cmocka_unit_test(test_adcs_matn_joseph_any_gain),
        cmocka_unit_test(test_kalman_kernels_bit_for_bit),
        cmocka_unit_test(test_kalman_kernels_check_their_results),
        cmocka_unit_test(test_kalman_cholesky_is_the_public_ones),
        cmocka_unit_test(test_mat3_isfinite_every_element),
    };

    return cmocka_run_group_tests_name("math", tests, NULL, NULL);
}
