/**
 * @file test_wahba.c
 * @brief Unit tests of adcs_wahba: the SVD, noise-free recovery of 10,000
 *        attitudes, the covariance against Monte Carlo, degenerate
 *        geometries, reflections, error statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_wahba.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

static adcs_mat3_t random_matrix(sim_rng_t *rng, double scale)
{
    adcs_mat3_t m;
    size_t i;
    size_t j;

    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            m.m[i][j] = scale * sim_rng_normal(rng);
        }
    }
    return m;
}

static adcs_mat3_t diag3(adcs_vec3_t d)
{
    adcs_mat3_t m;

    (void)memset(&m, 0, sizeof(m));
    m.m[0][0] = d.v[0];
    m.m[1][1] = d.v[1];
    m.m[2][2] = d.v[2];
    return m;
}

/** Check M = U diag(s) V^T, U and V orthogonal, s sorted. */
static void check_svd(adcs_mat3_t m, double tol)
{
    adcs_mat3_t u;
    adcs_mat3_t v;
    adcs_vec3_t s;
    double scale = 0.0;
    size_t i;
    size_t j;

    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            scale = fmax(scale, fabs(m.m[i][j]));
        }
    }
    assert_status(adcs_svd3(m, &u, &s, &v), ADCS_OK);
    assert_true((s.v[0] >= s.v[1]) && (s.v[1] >= s.v[2]) && (s.v[2] >= 0.0));
    assert_close(test_mat3_maxdiff(adcs_mat3_mul(u, adcs_mat3_mul(diag3(s), adcs_mat3_transpose(v))), m),
                 0.0, tol * scale);
    assert_close(test_mat3_maxdiff(adcs_mat3_mul(adcs_mat3_transpose(u), u), adcs_mat3_identity()), 0.0, 1e-14);
    assert_close(test_mat3_maxdiff(adcs_mat3_mul(adcs_mat3_transpose(v), v), adcs_mat3_identity()), 0.0, 1e-14);
}

static void test_svd_examples_and_random(void **state)
{
    sim_rng_t rng;
    unsigned int k;
    adcs_mat3_t u;
    adcs_mat3_t v;
    adcs_vec3_t s;
    adcs_mat3_t m;
    (void)state;
    /* diag(1, 3, 2): singular values 3, 2, 1 */
    assert_status(adcs_svd3(diag3(adcs_vec3(1.0, 3.0, 2.0)), &u, &s, &v), ADCS_OK);
    assert_vec3_close(s, adcs_vec3(3.0, 2.0, 1.0), 1e-15);
    /* a negative entry goes into U or V, not into s */
    assert_status(adcs_svd3(diag3(adcs_vec3(-4.0, 1.0, 2.0)), &u, &s, &v), ADCS_OK);
    assert_vec3_close(s, adcs_vec3(4.0, 2.0, 1.0), 1e-15);
    check_svd(diag3(adcs_vec3(-4.0, 1.0, 2.0)), 1e-15);
    /* rank 2: the outer-product sum of two vectors */
    m = adcs_mat3_add(adcs_mat3_scale(adcs_mat3_identity(), 0.0), adcs_mat3_identity());
    m.m[2][2] = 0.0;
    assert_status(adcs_svd3(m, &u, &s, &v), ADCS_OK);
    assert_close(s.v[2], 0.0, 0.0);
    check_svd(m, 1e-15);
    sim_rng_seed(&rng, 41U);
    for (k = 0U; k < 10000U; k++) {
        m = random_matrix(&rng, (k % 2U == 0U) ? 1.0 : 1e6);
        if ((k % 5U) == 0U) {
            /* a rank-2 matrix: two outer products */
            adcs_vec3_t a = sim_rng_vec3(&rng, 1.0);
            adcs_vec3_t b = sim_rng_vec3(&rng, 1.0);
            adcs_vec3_t c = sim_rng_vec3(&rng, 1.0);
            adcs_vec3_t d = sim_rng_vec3(&rng, 1.0);
            size_t i;
            size_t j;
            for (i = 0U; i < 3U; i++) {
                for (j = 0U; j < 3U; j++) {
                    m.m[i][j] = (a.v[i] * b.v[j]) + (c.v[i] * d.v[j]);
                }
            }
        }
        check_svd(m, 1e-14);
    }
}

/** n random unit reference vectors and their body images under A(q). */
static void make_pairs(sim_rng_t *rng, adcs_quat_t q, size_t n, adcs_vec3_t *b, adcs_vec3_t *r)
{
    adcs_mat3_t a = adcs_quat_to_dcm(q);
    size_t i;

    for (i = 0U; i < n; i++) {
        adcs_vec3_t x;
        do {
            x = sim_rng_vec3(rng, 1.0);
        } while (adcs_vec3_normalise(x, &r[i]) != ADCS_OK);
        b[i] = adcs_mat3_mul_vec(a, r[i]);
    }
}

static void test_noise_free_recovery(void **state)
{
    sim_rng_t rng;
    unsigned int k;
    double worst = 0.0;
    unsigned int refused = 0U;
    (void)state;
    sim_rng_seed(&rng, 42U);
    for (k = 0U; k < 10000U; k++) {
        adcs_quat_t q = sim_rng_quat(&rng);
        size_t n = 2U + (k % (ADCS_WAHBA_MAX_VECTORS - 1U));
        adcs_vec3_t b[ADCS_WAHBA_MAX_VECTORS];
        adcs_vec3_t r[ADCS_WAHBA_MAX_VECTORS];
        double sigma[ADCS_WAHBA_MAX_VECTORS];
        adcs_wahba_result_t res;
        size_t i;
        adcs_status_t st;
        make_pairs(&rng, q, n, b, r);
        for (i = 0U; i < n; i++) {
            /* weights within a factor 100 of each other: the gate compares s2 with s1 */
            sigma[i] = sim_rng_range(&rng, 1e-3, 1e-2);
            b[i] = adcs_vec3_scale(b[i], sim_rng_range(&rng, 0.5, 5e4)); /* any length */
        }
        st = adcs_wahba_solve(NULL, b, r, sigma, n, &res);
        if (st == ADCS_ERR_DEGENERATE) {
            /* two random vectors within a few degrees of each other */
            assert_int_equal(n, 2U);
            refused++;
            continue;
        }
        assert_status(st, ADCS_OK);
        worst = fmax(worst, adcs_quat_angle_between(res.q_BN, q));
        assert_close(adcs_quat_angle_between(res.q_BN, q), 0.0, 1e-12);
        assert_close(adcs_mat3_det(res.A_BN), 1.0, 1e-14);
        assert_close(res.loss, 0.0, 1e-9 * (res.s.v[0] + res.s.v[1]));
    }
    assert_true(refused < 100U);
    print_message("noise-free recovery: worst error %.2g rad, %u near-parallel pairs refused\n", worst,
                  refused);
}

static void test_two_vectors_exact_and_covariance_by_hand(void **state)
{
    /* x and y measured with sigma 0.01 and 0.02 rad at the identity:
     * B = diag(1e4, 2500, 0); P = diag(1/2500, 1/1e4, 1/12500) rad^2
     * (the x vector pins rotations about y and z, the y vector those about x and z) */
    adcs_vec3_t b[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}};
    adcs_vec3_t r[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}};
    double sigma[2] = {0.01, 0.02};
    adcs_wahba_result_t res;
    (void)state;
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_OK);
    assert_quat_close(res.q_BN, adcs_quat_identity(), 1e-15);
    assert_vec3_close(res.s, adcs_vec3(1e4, 2500.0, 0.0), 1e-9);
    assert_close(res.P_B_rad2.m[0][0], 1.0 / 2500.0, 1e-18);
    assert_close(res.P_B_rad2.m[1][1], 1.0 / 1e4, 1e-18);
    assert_close(res.P_B_rad2.m[2][2], 1.0 / 12500.0, 1e-18);
    assert_close(res.P_B_rad2.m[0][1], 0.0, 1e-18);
    assert_close(res.ratio, 0.25, 1e-15);
    assert_close(res.loss, 0.0, 1e-9);
}

static void test_covariance_matches_monte_carlo(void **state)
{
    /* a fixed geometry (a magnetometer and a Sun sensor 60 deg apart, and a third
     * weak vector), noise perpendicular to each measured direction; the sample
     * covariance of the rotation-vector error against the predicted P.
     * 20,000 runs: the sample variance's relative standard error is 1%. */
    const unsigned int runs = 20000U;
    sim_rng_t rng;
    adcs_quat_t q = adcs_euler321_to_quat((adcs_euler321_t){30.0 * DEG, 30.0 * DEG, -70.0 * DEG});
    adcs_vec3_t r[3];
    adcs_vec3_t b_true[3];
    double sigma[3] = {0.01, 0.004, 0.05};
    double sum[3][3] = {{0.0}};
    adcs_mat3_t p_pred;
    unsigned int k;
    size_t i;
    size_t j;
    (void)state;
    r[0] = adcs_vec3(0.6, 0.0, 0.8);
    (void)adcs_vec3_normalise(adcs_vec3(0.6 * cos(60.0 * DEG) - 0.8 * sin(60.0 * DEG), 0.3,
                                        0.8 * cos(60.0 * DEG) + 0.6 * sin(60.0 * DEG)),
                              &r[1]);
    (void)adcs_vec3_normalise(adcs_vec3(0.0, 1.0, 0.2), &r[2]);
    for (i = 0U; i < 3U; i++) {
        b_true[i] = adcs_mat3_mul_vec(adcs_quat_to_dcm(q), r[i]);
    }
    {
        adcs_wahba_result_t res;
        assert_status(adcs_wahba_solve(NULL, b_true, r, sigma, 3U, &res), ADCS_OK);
        p_pred = res.P_B_rad2;
    }
    sim_rng_seed(&rng, 43U);
    for (k = 0U; k < runs; k++) {
        adcs_vec3_t b[3];
        adcs_wahba_result_t res;
        adcs_vec3_t err;
        for (i = 0U; i < 3U; i++) {
            /* a small rotation of b_true about a random axis perpendicular to it */
            adcs_vec3_t e1;
            adcs_vec3_t e2;
            adcs_vec3_t helper = (fabs(b_true[i].v[0]) < 0.9) ? adcs_vec3(1.0, 0.0, 0.0) : adcs_vec3(0.0, 1.0, 0.0);
            double n1 = sigma[i] * sim_rng_normal(&rng);
            double n2 = sigma[i] * sim_rng_normal(&rng);
            (void)adcs_vec3_normalise(adcs_vec3_cross(b_true[i], helper), &e1);
            e2 = adcs_vec3_cross(b_true[i], e1);
            b[i] = adcs_vec3_add(b_true[i], adcs_vec3_add(adcs_vec3_scale(e1, n1), adcs_vec3_scale(e2, n2)));
        }
        assert_status(adcs_wahba_solve(NULL, b, r, sigma, 3U, &res), ADCS_OK);
        err = adcs_quat_to_rotvec(adcs_quat_error(res.q_BN, q));
        for (i = 0U; i < 3U; i++) {
            for (j = 0U; j < 3U; j++) {
                sum[i][j] += err.v[i] * err.v[j];
            }
        }
    }
    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            double sample = sum[i][j] / (double)runs;
            double scale = sqrt(p_pred.m[i][i] * p_pred.m[j][j]);
            /* diagonal within 5%; off-diagonal within 5% of the geometric-mean scale */
            assert_close(sample, p_pred.m[i][j], 0.05 * ((i == j) ? p_pred.m[i][i] : scale));
        }
    }
}

static void test_degenerate_geometries(void **state)
{
    adcs_vec3_t b[3];
    adcs_vec3_t r[3];
    double sigma[3] = {0.01, 0.01, 0.01};
    adcs_wahba_result_t res;
    adcs_wahba_result_t untouched;
    (void)state;
    (void)memset(&res, 0x5a, sizeof(res));
    untouched = res;
    b[0] = adcs_vec3(1.0, 0.0, 0.0);
    r[0] = adcs_vec3(0.0, 1.0, 0.0);
    /* one vector */
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 1U, &res), ADCS_ERR_DEGENERATE);
    /* parallel and anti-parallel pairs */
    b[1] = adcs_vec3(2.0, 0.0, 0.0);
    r[1] = adcs_vec3(0.0, 3.0, 0.0);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_DEGENERATE);
    b[1] = adcs_vec3(-1.0, 0.0, 0.0);
    r[1] = adcs_vec3(0.0, -1.0, 0.0);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_DEGENERATE);
    /* 2 deg apart: below the default gate (3.6 deg) */
    b[1] = adcs_vec3(cos(2.0 * DEG), sin(2.0 * DEG), 0.0);
    r[1] = adcs_vec3(-sin(2.0 * DEG), cos(2.0 * DEG), 0.0);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_DEGENERATE);
    /* three copies of one direction */
    b[1] = b[0];
    r[1] = r[0];
    b[2] = b[0];
    r[2] = r[0];
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 3U, &res), ADCS_ERR_DEGENERATE);
    assert_memory_equal(&res, &untouched, sizeof(res));
    /* 10 deg apart passes, and so does 2 deg with a looser gate */
    {
        adcs_wahba_config_t loose = {1e-5};
        b[1] = adcs_vec3(cos(10.0 * DEG), sin(10.0 * DEG), 0.0);
        r[1] = adcs_vec3(-sin(10.0 * DEG), cos(10.0 * DEG), 0.0);
        assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_OK);
        assert_close(res.ratio, sin(10.0 * DEG) * sin(10.0 * DEG) / 4.0, 1e-3);
        b[1] = adcs_vec3(cos(2.0 * DEG), sin(2.0 * DEG), 0.0);
        r[1] = adcs_vec3(-sin(2.0 * DEG), cos(2.0 * DEG), 0.0);
        assert_status(adcs_wahba_solve(&loose, b, r, sigma, 2U, &res), ADCS_OK);
        /* b = A r with r0 = y, b0 = x: A = R3(+90 deg), a +90 deg yaw */
        assert_close(adcs_quat_to_euler321(res.q_BN).yaw_rad, 90.0 * DEG, 1e-12);
    }
}

static void test_never_a_reflection(void **state)
{
    /* body vectors that are the mirror image of the references: det B < 0, d = -1 */
    adcs_vec3_t r[3] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}, {{0.0, 0.0, 1.0}}};
    adcs_vec3_t b[3] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}, {{0.0, 0.0, -1.0}}};
    double sigma[3] = {0.01, 0.02, 0.03};
    adcs_wahba_result_t res;
    sim_rng_t rng;
    unsigned int k;
    (void)state;
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 3U, &res), ADCS_OK);
    assert_close(adcs_mat3_det(res.A_BN), 1.0, 1e-14);
    assert_true(res.s.v[2] < 0.0); /* s3' = d s3 */
    assert_true(res.loss > 0.0);
    /* and any very noisy set of vectors */
    sim_rng_seed(&rng, 44U);
    for (k = 0U; k < 10000U; k++) {
        size_t i;
        for (i = 0U; i < 3U; i++) {
            b[i] = sim_rng_vec3(&rng, 1.0);
            r[i] = sim_rng_vec3(&rng, 1.0);
        }
        if (adcs_wahba_solve(NULL, b, r, sigma, 3U, &res) == ADCS_OK) {
            assert_close(adcs_mat3_det(res.A_BN), 1.0, 1e-13);
            assert_close(test_mat3_maxdiff(adcs_mat3_mul(res.A_BN, adcs_mat3_transpose(res.A_BN)),
                                           adcs_mat3_identity()),
                         0.0, 1e-13);
        }
    }
}

static void test_wahba_errors(void **state)
{
    adcs_vec3_t b[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}};
    adcs_vec3_t r[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}};
    double sigma[2] = {0.01, 0.01};
    adcs_wahba_result_t res;
    adcs_wahba_result_t untouched;
    adcs_wahba_config_t bad = {0.0};
    adcs_mat3_t u;
    adcs_mat3_t v;
    adcs_vec3_t s;
    adcs_mat3_t nan_m = adcs_mat3_identity();
    (void)state;
    (void)memset(&res, 0x3c, sizeof(res));
    untouched = res;
    assert_status(adcs_wahba_solve(NULL, NULL, r, sigma, 2U, &res), ADCS_ERR_NULL);
    assert_status(adcs_wahba_solve(NULL, b, NULL, sigma, 2U, &res), ADCS_ERR_NULL);
    assert_status(adcs_wahba_solve(NULL, b, r, NULL, 2U, &res), ADCS_ERR_NULL);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, NULL), ADCS_ERR_NULL);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 0U, &res), ADCS_ERR_RANGE);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, ADCS_WAHBA_MAX_VECTORS + 1U, &res), ADCS_ERR_RANGE);
    assert_status(adcs_wahba_solve(&bad, b, r, sigma, 2U, &res), ADCS_ERR_RANGE);
    sigma[1] = 0.0;
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_RANGE);
    sigma[1] = NAN;
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_NANINF);
    sigma[1] = 0.01;
    b[1] = adcs_vec3(0.0, 0.0, 0.0);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_RANGE);
    b[1] = adcs_vec3(0.0, INFINITY, 0.0);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_NANINF);
    b[1] = adcs_vec3(0.0, 1.0, 0.0);
    r[0] = adcs_vec3(NAN, 0.0, 0.0);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, 2U, &res), ADCS_ERR_NANINF);
    assert_memory_equal(&res, &untouched, sizeof(res));
    nan_m.m[1][2] = NAN;
    assert_status(adcs_svd3(nan_m, &u, &s, &v), ADCS_ERR_NANINF);
    assert_status(adcs_svd3(adcs_mat3_identity(), NULL, &s, &v), ADCS_ERR_NULL);
    assert_status(adcs_svd3(adcs_mat3_scale(adcs_mat3_identity(), 0.0), &u, &s, &v), ADCS_ERR_DEGENERATE);
}

/* each argument of the solve and of the SVD, each bad one alone: refused with its status */
static void test_each_bad_argument_refused(void **state)
{
    const adcs_vec3_t b[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}};
    adcs_vec3_t bad[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 0.0, 0.0}}};
    double sig[2] = {0.01, 0.01};
    adcs_wahba_config_t cfg = adcs_wahba_config_default;
    adcs_wahba_result_t out;
    adcs_mat3_t u;
    adcs_mat3_t v;
    adcs_vec3_t s;
    adcs_mat3_t m = adcs_mat3_identity();
    (void)state;

    assert_status(adcs_wahba_solve(NULL, b, b, sig, 0U, &out), ADCS_ERR_RANGE);
    assert_status(adcs_wahba_solve(NULL, b, b, sig, ADCS_WAHBA_MAX_VECTORS + 1U, &out), ADCS_ERR_RANGE);
    cfg.min_ratio = NAN;
    assert_status(adcs_wahba_solve(&cfg, b, b, sig, 2U, &out), ADCS_ERR_RANGE);
    assert_status(adcs_wahba_solve(NULL, bad, b, sig, 2U, &out), ADCS_ERR_RANGE); /* a zero vector */
    assert_status(adcs_wahba_solve(NULL, b, bad, sig, 2U, &out), ADCS_ERR_RANGE);
    sig[1] = 0.0;
    assert_status(adcs_wahba_solve(NULL, b, b, sig, 2U, &out), ADCS_ERR_RANGE);
    sig[1] = 0.01;
    assert_status(adcs_svd3(m, NULL, &s, &v), ADCS_ERR_NULL);
    assert_status(adcs_svd3(m, &u, NULL, &v), ADCS_ERR_NULL);
    assert_status(adcs_svd3(m, &u, &s, NULL), ADCS_ERR_NULL);
    m.m[1][0] = NAN;
    assert_status(adcs_svd3(m, &u, &s, &v), ADCS_ERR_NANINF);
}

/* n is refused one above its documented limit, and taken at it */
static void test_vector_count_limit(void **state)
{
    adcs_vec3_t b[ADCS_WAHBA_MAX_VECTORS + 1U];
    adcs_vec3_t r[ADCS_WAHBA_MAX_VECTORS + 1U];
    double sigma[ADCS_WAHBA_MAX_VECTORS + 1U];
    adcs_wahba_result_t res;
    size_t i;

    (void)state;
    for (i = 0U; i <= ADCS_WAHBA_MAX_VECTORS; i++) {
        double a = 0.7 * (double)i;
        r[i] = adcs_vec3(cos(a), sin(a), 0.3 * (double)(i % 3U) - 0.3);
        b[i] = r[i];
        sigma[i] = 0.01;
    }
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, ADCS_WAHBA_MAX_VECTORS, &res), ADCS_OK);
    assert_status(adcs_wahba_solve(NULL, b, r, sigma, ADCS_WAHBA_MAX_VECTORS + 1U, &res), ADCS_ERR_RANGE);
}

/* the configuration check says of each threshold what a solve of the best pair, two orthogonal vectors
 * of equal weight, says: the solve's statuses, without the solve */
static void test_check_config_is_the_best_pairs_solve(void **state)
{
    const double ratios[] = {NAN, INFINITY, -1.0, 0.0, 1e-300, 1e-3, 0.5, 1.0, 1.0 + 1e-15, 2.0};
    const adcs_vec3_t b[2] = {{{1.0, 0.0, 0.0}}, {{0.0, 1.0, 0.0}}};
    const double sig[2] = {1.0, 1.0};
    (void)state;
    for (size_t k = 0U; k < (sizeof(ratios) / sizeof(ratios[0])); k++) {
        adcs_wahba_config_t cfg = {ratios[k]};
        adcs_wahba_result_t out;
        adcs_status_t want = adcs_wahba_solve(&cfg, b, b, sig, 2U, &out);
        assert_status(adcs_wahba_check_config(&cfg), want);
    }
    assert_status(adcs_wahba_check_config(&adcs_wahba_config_default), ADCS_OK);
    assert_status(adcs_wahba_check_config(NULL), ADCS_ERR_NULL);
    {
        adcs_wahba_config_t above = {2.0};
        assert_status(adcs_wahba_check_config(&above), ADCS_ERR_DEGENERATE);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_svd_examples_and_random),
        cmocka_unit_test(test_noise_free_recovery),
        cmocka_unit_test(test_two_vectors_exact_and_covariance_by_hand),
        cmocka_unit_test(test_covariance_matches_monte_carlo),
        cmocka_unit_test(test_degenerate_geometries),
        cmocka_unit_test(test_never_a_reflection),
        cmocka_unit_test(test_wahba_errors),
        cmocka_unit_test(test_vector_count_limit),
        cmocka_unit_test(test_check_config_is_the_best_pairs_solve),
    };

    return cmocka_run_group_tests_name("wahba", tests, NULL, NULL);
}
