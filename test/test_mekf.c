/**
 * @file test_mekf.c
 * @brief Unit tests of adcs_mekf: a single vector corrects only the axes it
 *        sees, the gate, bias estimation (from vectors and from whole attitudes),
 *        NEES consistency, statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_math.h"
#include "adcs/adcs_mekf.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

/* the lab's field (NED, 2024.5) [nT] and a Sun 40 deg up */
static adcs_vec3_t mag_n(void)
{
    return adcs_vec3(24605.1, 2576.5, 41180.6);
}

static adcs_vec3_t sun_n(void)
{
    adcs_vec3_t s;

    (void)adcs_vec3_normalise(adcs_vec3(-0.5, -0.4, -sin(40.0 * DEG)), &s);
    return s;
}

/** P_ij of the filter's covariance. */
static double cov(const adcs_mekf_t *f, size_t i, size_t j)
{
    double p[81];
    assert_status(adcs_mekf_covariance(f, p), ADCS_OK);
    return p[(i * 9U) + j];
}

/** u^T P_aa u over the attitude block. */
static double quad_form(const adcs_mekf_t *f, adcs_vec3_t u)
{
    double p[81];
    double v = 0.0;
    size_t i;
    size_t j;

    assert_status(adcs_mekf_covariance(f, p), ADCS_OK);
    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            v += u.v[i] * p[(i * 9U) + j] * u.v[j];
        }
    }
    return v;
}

static void test_single_vector_corrects_two_axes(void **state)
{
    adcs_mekf_t f;
    adcs_quat_t q = adcs_euler321_to_quat((adcs_euler321_t){0.2, -0.1, 1.0});
    adcs_vec3_t s_b = adcs_mat3_mul_vec(adcs_quat_to_dcm(q), sun_n());
    adcs_vec3_t perp;
    bool accepted = false;
    double along0;
    double perp0;
    (void)state;
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    assert_status(adcs_mekf_start(&f, q, adcs_mat3_scale(adcs_mat3_identity(), 0.01)), ADCS_OK);
    (void)adcs_vec3_normalise(adcs_vec3_cross(s_b, adcs_vec3(0.0, 0.0, 1.0)), &perp);
    along0 = quad_form(&f, s_b);
    perp0 = quad_form(&f, perp);
    assert_status(adcs_mekf_update_sun(&f, s_b, sun_n(), &accepted), ADCS_OK);
    assert_true(accepted);
    /* rotations about the Sun line are not seen; those across it are */
    assert_close(quad_form(&f, s_b), along0, 1e-12);
    assert_true(quad_form(&f, perp) < 0.01 * perp0);
    assert_close(adcs_quat_angle_between(f.q_BN, q), 0.0, 1e-12); /* no error, no change */
}

/* The covariance is stored as its upper triangle: what comes out is the whole matrix, each element
 * where the start put it, symmetric to the bit after a propagation and an update, and SPD. */
static void test_covariance_whole_and_symmetric(void **state)
{
    adcs_mekf_t f;
    adcs_quat_t q = adcs_euler321_to_quat((adcs_euler321_t){0.2, -0.1, 1.0});
    adcs_mat3_t p0 = {{{0.01, 0.002, -0.001}, {0.002, 0.02, 0.003}, {-0.001, 0.003, 0.03}}};
    double p[81];
    double l[81];
    bool ok = false;
    size_t i;
    size_t j;
    (void)state;
    assert_status(adcs_mekf_covariance(NULL, p), ADCS_ERR_NULL);
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    assert_status(adcs_mekf_covariance(&f, NULL), ADCS_ERR_NULL);
    assert_status(adcs_mekf_start(&f, q, p0), ADCS_OK);
    assert_status(adcs_mekf_covariance(&f, p), ADCS_OK);
    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            assert_close(p[(i * 9U) + j], p0.m[i][j], 0.0);
        }
        assert_close(p[((3U + i) * 9U) + 3U + i], 5e-4 * 5e-4, 0.0);
        assert_close(p[((6U + i) * 9U) + 6U + i], 5000.0 * 5000.0, 0.0);
        assert_close(p[((6U + i) * 9U) + i], 0.0, 0.0);
    }
    assert_status(adcs_mekf_predict(&f, adcs_vec3(0.01, -0.02, 0.03), 1.0), ADCS_OK);
    assert_status(adcs_mekf_update_mag(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(q), mag_n()), mag_n(), &ok),
                  ADCS_OK);
    assert_true(ok);
    assert_status(adcs_mekf_covariance(&f, p), ADCS_OK);
    for (i = 0U; i < 9U; i++) {
        for (j = 0U; j < 9U; j++) {
            assert_true(p[(i * 9U) + j] == p[(j * 9U) + i]);
        }
    }
    assert_true(fabs(p[(6U * 9U) + 0U]) > 0.0); /* the update correlated the attitude and the mag bias */
    assert_status(adcs_matn_cholesky(p, 9U, l), ADCS_OK);
}

static void test_gate_rejects_an_outlier(void **state)
{
    adcs_mekf_t f;
    adcs_mekf_t before;
    adcs_quat_t q = adcs_quat_identity();
    adcs_quat_t off;
    bool accepted = true;
    (void)state;
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    assert_status(adcs_mekf_start(&f, q, adcs_mat3_scale(adcs_mat3_identity(), 1e-4)), ADCS_OK);
    before = f;
    /* a Sun vector 30 deg off, with sigma_s 0.005 rad and the attitude known to 0.01 rad */
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 0.0, 0.0), 30.0 * DEG, &off), ADCS_OK);
    assert_status(adcs_mekf_update_sun(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(off), sun_n()), sun_n(), &accepted),
                  ADCS_OK);
    assert_false(accepted);
    assert_int_equal(f.rejected_sun, 1U);
    f.rejected_sun = 0U;
    assert_memory_equal(&f, &before, sizeof(f));
    /* and a magnetometer reading 5,000 nT off on an axis the filter trusts */
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    {
        adcs_mekf_config_t c = adcs_mekf_config_default;
        c.sigma_mag_bias0_nT = 10.0;
        assert_status(adcs_mekf_init(&f, &c), ADCS_OK);
    }
    assert_status(adcs_mekf_start(&f, q, adcs_mat3_scale(adcs_mat3_identity(), 1e-6)), ADCS_OK);
    assert_status(adcs_mekf_update_mag(&f, adcs_vec3_add(mag_n(), adcs_vec3(0.0, 5000.0, 0.0)), mag_n(), &accepted),
                  ADCS_OK);
    assert_false(accepted);
    assert_int_equal(f.rejected_mag, 1U);
}

/*
 * The magnetometer's model to second order in the attitude error. With the attitude known to
 * s = 0.2 rad per axis and the bias to 10 nT, the field a rotated by a random error has the mean
 * E[exp(-[dtheta x])] a, about (1 - s^2) a (2,000 nT shorter than a here), and a spread along a of
 * |a| s^2 (1,900 nT), which no first-order term carries (H's attitude columns are [a x], square to a).
 * Both are measured here by sampling the rotation itself (20,000 draws, seeded), not taken from the
 * filter's formula: a sample at that mean is taken in (a first-order filter would see a 2,000-nT
 * innovation against 100 nT of noise and refuse it), so are samples 3 spreads beyond it along a and
 * 3.5 short of it (without the mean's shift that one would be 4.6 spreads off, past the gate's 4.03),
 * and one 12 spreads beyond is refused.
 */
static void test_mag_second_order_in_the_attitude(void **state)
{
    const double s = 0.2;
    const size_t draws = 20000U;
    const double spreads[4] = {0.0, 3.0, -3.5, 12.0};
    const bool taken[4] = {true, true, true, false};
    adcs_quat_t q = adcs_euler321_to_quat((adcs_euler321_t){0.1, -0.2, 0.7});
    adcs_vec3_t a = adcs_mat3_mul_vec(adcs_quat_to_dcm(q), mag_n());
    adcs_vec3_t a_unit;
    adcs_vec3_t mean = adcs_vec3(0.0, 0.0, 0.0);
    double var_along = 0.0;
    sim_rng_t rng;
    adcs_mekf_config_t c = adcs_mekf_config_default;
    (void)state;
    c.sigma_mag_bias0_nT = 10.0;
    assert_status(adcs_vec3_normalise(a, &a_unit), ADCS_OK);
    sim_rng_seed(&rng, 7U);
    for (size_t k = 0U; k < draws; k++) {
        adcs_vec3_t d = adcs_vec3(s * sim_rng_normal(&rng), s * sim_rng_normal(&rng), s * sim_rng_normal(&rng));
        /* the true field in the body frame when the estimate is off by d: exp(-[d x]) a */
        adcs_vec3_t rotated = adcs_mat3_mul_vec(adcs_quat_to_dcm(adcs_quat_from_rotvec(d)), a);
        double along = adcs_vec3_dot(rotated, a_unit) - adcs_vec3_norm(a);
        mean = adcs_vec3_add(mean, adcs_vec3_scale(rotated, 1.0 / (double)draws));
        var_along += (along * along) / (double)draws;
    }
    /* the sampled shift along a, and the spread about it */
    {
        double shift = adcs_vec3_dot(mean, a_unit) - adcs_vec3_norm(a);
        double spread = sqrt(var_along - (shift * shift));
        assert_true(fabs(shift + (s * s * adcs_vec3_norm(a))) < 150.0);
        assert_true(fabs(spread - (s * s * adcs_vec3_norm(a))) < 150.0);
        for (size_t i = 0U; i < 4U; i++) {
            adcs_mekf_t f;
            bool accepted = !taken[i];
            adcs_vec3_t z = adcs_vec3_add(mean, adcs_vec3_scale(a_unit, spreads[i] * spread));
            assert_status(adcs_mekf_init(&f, &c), ADCS_OK);
            assert_status(adcs_mekf_start(&f, q, adcs_mat3_scale(adcs_mat3_identity(), s * s)), ADCS_OK);
            assert_status(adcs_mekf_update_mag(&f, z, mag_n(), &accepted), ADCS_OK);
            assert_int_equal(accepted, taken[i]);
            if (i == 0U) {
                /* at the mean: neither the bias nor the attitude is pulled (the first order would take the
                 * 2,000 nT into them, had the gate let it in) */
                assert_true(adcs_vec3_norm(f.bias_mag_nT) < 5.0);
                assert_true(adcs_quat_angle_between(f.q_BN, q) < 0.01);
            }
        }
    }
}

/* ---- a truth with the filter's own noise model --------------------------------- */

typedef struct {
    adcs_quat_t q_BN;
    adcs_vec3_t w_B;
    adcs_vec3_t bias_gyro;
    adcs_vec3_t bias_mag;
} truth_t;

static adcs_vec3_t gaussian3(sim_rng_t *rng, double sigma)
{
    adcs_vec3_t v;
    size_t i;

    for (i = 0U; i < 3U; i++) {
        v.v[i] = sigma * sim_rng_normal(rng);
    }
    return v;
}

/** Run one filter for n seconds at 1 Hz; returns the final NEES (9 dof). */
static double run_once(sim_rng_t *rng, const adcs_mekf_config_t *cfg, adcs_vec3_t w, int n, adcs_mekf_t *f,
                       truth_t *t)
{
    const double p_att0 = 0.02 * 0.02;
    adcs_quat_t q0;
    double e[9];
    double pinv[81];
    double p[81];
    double v = 0.0;
    int k;
    size_t i;
    size_t j;

    t->q_BN = sim_rng_quat(rng);
    t->w_B = w;
    t->bias_gyro = gaussian3(rng, cfg->sigma_gyro_bias0_radps);
    t->bias_mag = gaussian3(rng, cfg->sigma_mag_bias0_nT);
    assert_status(adcs_mekf_init(f, cfg), ADCS_OK);
    /* start 0.02 rad off the truth, with that covariance */
    q0 = adcs_quat_mul(adcs_quat_conj(adcs_quat_from_rotvec(gaussian3(rng, 0.02))), t->q_BN);
    assert_status(adcs_mekf_start(f, q0, adcs_mat3_scale(adcs_mat3_identity(), p_att0)), ADCS_OK);
    for (k = 1; k <= n; k++) {
        /* the gyro averages the true rate over the step: sigma_v / sqrt(dt) of white noise */
        adcs_vec3_t gyro = adcs_vec3_add(adcs_vec3_add(t->w_B, t->bias_gyro), gaussian3(rng, cfg->sigma_v_rad_per_rts));
        adcs_vec3_t m_b;
        adcs_vec3_t s_b;
        bool ok;
        assert_status(adcs_quat_propagate(t->q_BN, t->w_B, 1.0, &t->q_BN), ADCS_OK);
        assert_status(adcs_mekf_predict(f, gyro, 1.0), ADCS_OK);
        t->bias_gyro = adcs_vec3_add(t->bias_gyro, gaussian3(rng, cfg->sigma_u_radps_per_rts));
        t->bias_mag = adcs_vec3_add(t->bias_mag, gaussian3(rng, cfg->sigma_b_nT_per_rts));
        m_b = adcs_vec3_add(adcs_vec3_add(adcs_mat3_mul_vec(adcs_quat_to_dcm(t->q_BN), mag_n()), t->bias_mag),
                            gaussian3(rng, cfg->sigma_mag_nT));
        s_b = adcs_vec3_add(adcs_mat3_mul_vec(adcs_quat_to_dcm(t->q_BN), sun_n()), gaussian3(rng, cfg->sigma_sun_rad));
        assert_status(adcs_mekf_update_mag(f, m_b, mag_n(), &ok), ADCS_OK);
        assert_status(adcs_mekf_update_sun(f, s_b, sun_n(), &ok), ADCS_OK);
    }
    /* the error in the filter's convention: q = dq(dtheta) (x) q^ */
    {
        adcs_vec3_t dth = adcs_quat_to_rotvec(adcs_quat_mul(t->q_BN, adcs_quat_conj(f->q_BN)));
        adcs_vec3_t db = adcs_vec3_sub(t->bias_gyro, f->bias_gyro_radps);
        adcs_vec3_t dm = adcs_vec3_sub(t->bias_mag, f->bias_mag_nT);
        for (i = 0U; i < 3U; i++) {
            e[i] = dth.v[i];
            e[3U + i] = db.v[i];
            e[6U + i] = dm.v[i];
        }
    }
    assert_status(adcs_mekf_covariance(f, p), ADCS_OK);
    assert_status(adcs_matn_spd_inverse(p, 9U, pinv), ADCS_OK);
    for (i = 0U; i < 9U; i++) {
        for (j = 0U; j < 9U; j++) {
            v += e[i] * pinv[(i * 9U) + j] * e[j];
        }
    }
    return v;
}

static void chi2_mean_interval(int n, int dof, double *lo, double *hi)
{
    double k = (double)(n * dof);
    double a = 2.0 / (9.0 * k);
    *lo = k * pow(1.0 - a - (1.959964 * sqrt(a)), 3.0) / (double)n;
    *hi = k * pow(1.0 - a + (1.959964 * sqrt(a)), 3.0) / (double)n;
}

static void test_nees_static_and_slewing(void **state)
{
    adcs_mekf_config_t cfg = adcs_mekf_config_default;
    double lo;
    double hi;
    int c;
    (void)state;
    /* biases of 1e-3 rad/s and 500 nT: inside the linear regime from the first update */
    cfg.sigma_gyro_bias0_radps = 1e-3;
    cfg.sigma_mag_bias0_nT = 500.0;
    chi2_mean_interval(200, 9, &lo, &hi);
    for (c = 0; c < 2; c++) {
        sim_rng_t rng;
        double sum = 0.0;
        unsigned int rejected = 0U;
        int run;
        adcs_vec3_t w = (c == 0) ? adcs_vec3(0.0, 0.0, 0.0) : adcs_vec3(0.01, -0.015, 0.02);
        sim_rng_seed(&rng, (c == 0) ? 81U : 82U);
        for (run = 0; run < 200; run++) {
            adcs_mekf_t f;
            truth_t t;
            sum += run_once(&rng, &cfg, w, 60, &f, &t);
            rejected += f.rejected_mag + f.rejected_sun;
        }
        print_message("NEES %s: %.2f (95%% interval %.2f..%.2f), %u of 24000 samples gated out\n",
                      (c == 0) ? "static" : "slewing", sum / 200.0, lo, hi, rejected);
        /* a 99.9% gate refuses 0.1% of good samples: 24 expected */
        assert_true(rejected < 60U);
        assert_true((sum / 200.0 > lo) && (sum / 200.0 < hi));
    }
}

static void test_biases_converge_while_slewing(void **state)
{
    /* the paper's magnetometer bias and a 0.005 rad/s gyro bias, 10 minutes of slewing */
    adcs_mekf_config_t cfg = adcs_mekf_config_default;
    sim_rng_t rng;
    adcs_mekf_t f;
    truth_t t;
    (void)state;
    sim_rng_seed(&rng, 83U);
    (void)run_once(&rng, &cfg, adcs_vec3(0.02, -0.03, 0.025), 0, &f, &t);
    t.bias_gyro = adcs_vec3(0.005, -0.003, 0.002);
    t.bias_mag = adcs_vec3(2000.0, 3000.0, 1000.0);
    {
        int k;
        for (k = 1; k <= 600; k++) {
            adcs_vec3_t gyro = adcs_vec3_add(adcs_vec3_add(t.w_B, t.bias_gyro), gaussian3(&rng, cfg.sigma_v_rad_per_rts));
            adcs_vec3_t m_b;
            adcs_vec3_t s_b;
            bool ok;
            assert_status(adcs_quat_propagate(t.q_BN, t.w_B, 1.0, &t.q_BN), ADCS_OK);
            assert_status(adcs_mekf_predict(&f, gyro, 1.0), ADCS_OK);
            m_b = adcs_vec3_add(adcs_vec3_add(adcs_mat3_mul_vec(adcs_quat_to_dcm(t.q_BN), mag_n()), t.bias_mag),
                                gaussian3(&rng, cfg.sigma_mag_nT));
            s_b = adcs_vec3_add(adcs_mat3_mul_vec(adcs_quat_to_dcm(t.q_BN), sun_n()), gaussian3(&rng, cfg.sigma_sun_rad));
            assert_status(adcs_mekf_update_mag(&f, m_b, mag_n(), &ok), ADCS_OK);
            assert_status(adcs_mekf_update_sun(&f, s_b, sun_n(), &ok), ADCS_OK);
        }
    }
    print_message("after 600 s: gyro bias error %.2g rad/s, mag bias error %.1f nT, attitude error %.3f deg\n",
                  adcs_vec3_norm(adcs_vec3_sub(f.bias_gyro_radps, t.bias_gyro)),
                  adcs_vec3_norm(adcs_vec3_sub(f.bias_mag_nT, t.bias_mag)),
                  adcs_quat_angle_between(f.q_BN, t.q_BN) / DEG);
    assert_true(adcs_vec3_norm(adcs_vec3_sub(f.bias_gyro_radps, t.bias_gyro)) < 1e-4);
    assert_true(adcs_vec3_norm(adcs_vec3_sub(f.bias_mag_nT, t.bias_mag)) < 100.0);
    assert_true(adcs_quat_angle_between(f.q_BN, t.q_BN) < 0.5 * DEG);
}

static void test_attitude_measurement_learns_the_gyro_bias(void **state)
{
    /* slewing at about 2.5 deg/s, a gyro bias of the Monte Carlo's size, 0.005 rad attitude
     * measurements (a Wahba solution of the Sun and gravity) once a second for 90 s */
    const double sigma_att = 0.005;
    adcs_mekf_config_t cfg = adcs_mekf_config_default;
    sim_rng_t rng;
    adcs_mekf_t f;
    truth_t t;
    size_t i;
    int k;
    (void)state;
    sim_rng_seed(&rng, 84U);
    (void)run_once(&rng, &cfg, adcs_vec3(0.02, -0.03, 0.025), 0, &f, &t);
    t.bias_gyro = adcs_vec3(2e-4, -1.5e-4, 1e-4);
    for (k = 1; k <= 90; k++) {
        adcs_vec3_t gyro = adcs_vec3_add(adcs_vec3_add(t.w_B, t.bias_gyro), gaussian3(&rng, cfg.sigma_v_rad_per_rts));
        bool ok = false;
        assert_status(adcs_quat_propagate(t.q_BN, t.w_B, 1.0, &t.q_BN), ADCS_OK);
        assert_status(adcs_mekf_predict(&f, gyro, 1.0), ADCS_OK);
        assert_status(adcs_mekf_update_attitude(&f, adcs_quat_mul(adcs_quat_from_rotvec(gaussian3(&rng, sigma_att)), t.q_BN),
                                                adcs_mat3_scale(adcs_mat3_identity(), sigma_att * sigma_att), &ok),
                      ADCS_OK);
        assert_true(ok);
    }
    print_message("after 90 s: gyro bias error (%.2g, %.2g, %.2g) rad/s, sigma %.2g rad/s\n",
                  f.bias_gyro_radps.v[0] - t.bias_gyro.v[0], f.bias_gyro_radps.v[1] - t.bias_gyro.v[1],
                  f.bias_gyro_radps.v[2] - t.bias_gyro.v[2], sqrt(cov(&f, 3U, 3U)));
    for (i = 0U; i < 3U; i++) {
        double sigma = sqrt(cov(&f, 3U + i, 3U + i));
        /* the slope of 90 noisy attitudes: 0.005 rad sqrt(12 / 90^3) = 2e-5 rad/s */
        assert_true(sigma < 4e-5);
        assert_true(fabs(f.bias_gyro_radps.v[i] - t.bias_gyro.v[i]) < 3.0 * sigma);
    }
    assert_int_equal(f.rejected_att, 0U);
}

static void test_attitude_measurement_gate_and_statuses(void **state)
{
    adcs_mekf_t f;
    adcs_mekf_t before;
    adcs_quat_t off;
    adcs_mat3_t p = adcs_mat3_scale(adcs_mat3_identity(), 1e-6);
    bool ok = true;
    (void)state;
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    assert_status(adcs_mekf_update_attitude(&f, adcs_quat_identity(), p, &ok), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_start(&f, adcs_quat_identity(), p), ADCS_OK);
    before = f;
    /* 10 deg off an attitude known to 1 mrad, measured to 1 mrad: refused, counted, nothing else */
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(0.0, 1.0, 0.0), 10.0 * DEG, &off), ADCS_OK);
    assert_status(adcs_mekf_update_attitude(&f, off, p, &ok), ADCS_OK);
    assert_false(ok);
    assert_int_equal(f.rejected_att, 1U);
    f.rejected_att = 0U;
    assert_memory_equal(&f, &before, sizeof(f));
    assert_status(adcs_mekf_update_attitude(&f, adcs_quat(NAN, 0.0, 0.0, 1.0), p, &ok), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_attitude(&f, off, adcs_mat3_scale(adcs_mat3_identity(), INFINITY), &ok),
                  ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_attitude(&f, adcs_quat(0.0, 0.0, 0.0, 0.0), p, &ok), ADCS_ERR_DEGENERATE);
    assert_status(adcs_mekf_update_attitude(NULL, off, p, &ok), ADCS_ERR_NULL);
    assert_memory_equal(&f, &before, sizeof(f));
    /* a measurement that agrees, of any norm, is taken; NULL for `accepted` is allowed */
    assert_status(adcs_mekf_update_attitude(&f, adcs_quat(0.0, 0.0, 0.0, 2.0), p, NULL), ADCS_OK);
    assert_true(cov(&f, 0U, 0U) < cov(&before, 0U, 0U));
}

static void test_gravity_corrects_roll_and_pitch(void **state)
{
    /* gravity's direction, as the accelerometer sees it: up, N (0, 0, -1) */
    adcs_mekf_t f;
    adcs_mekf_t before;
    adcs_quat_t q = adcs_euler321_to_quat((adcs_euler321_t){0.2, -0.1, 1.0});
    adcs_vec3_t up_b = adcs_mat3_mul_vec(adcs_quat_to_dcm(q), adcs_vec3(0.0, 0.0, -1.0));
    adcs_vec3_t across;
    bool accepted = false;
    double along0;
    double across0;
    (void)state;
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    assert_status(adcs_mekf_update_gravity(&f, up_b, 0.002, &accepted), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_start(&f, q, adcs_mat3_scale(adcs_mat3_identity(), 0.01)), ADCS_OK);
    (void)adcs_vec3_normalise(adcs_vec3_cross(up_b, adcs_vec3(1.0, 0.0, 0.0)), &across);
    along0 = quad_form(&f, up_b);
    across0 = quad_form(&f, across);
    before = f;
    assert_status(adcs_mekf_update_gravity(&f, up_b, 0.0, &accepted), ADCS_ERR_RANGE);
    assert_status(adcs_mekf_update_gravity(&f, up_b, NAN, &accepted), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_gravity(&f, adcs_vec3(0.0, 0.0, 0.0), 0.002, &accepted), ADCS_ERR_DEGENERATE);
    assert_status(adcs_mekf_update_gravity(&f, adcs_vec3(NAN, 0.0, 1.0), 0.002, &accepted), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_gravity(NULL, up_b, 0.002, &accepted), ADCS_ERR_NULL);
    assert_memory_equal(&f, &before, sizeof(f));
    /* any length: the direction counts */
    assert_status(adcs_mekf_update_gravity(&f, adcs_vec3_scale(up_b, 9.81), 0.002, &accepted), ADCS_OK);
    assert_true(accepted);
    /* rotations about the vertical (yaw) are not seen; roll and pitch are */
    assert_close(quad_form(&f, up_b), along0, 1e-12);
    assert_true(quad_form(&f, across) < 0.01 * across0);
    assert_close(adcs_quat_angle_between(f.q_BN, q), 0.0, 1e-12);
    /* 20 deg off with the attitude known to 0.1 rad and sigma 0.002 rad: gated out, counted */
    {
        adcs_quat_t off;
        assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 0.0, 0.0), 20.0 * DEG, &off), ADCS_OK);
        before = f;
        assert_status(adcs_mekf_update_gravity(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(off), up_b), 0.002, &accepted),
                      ADCS_OK);
        assert_false(accepted);
        assert_int_equal(f.rejected_grav, 1U);
        f.rejected_grav = 0U;
        assert_memory_equal(&f, &before, sizeof(f));
    }
}

/* the gate at its chi-square: with the attitude block sigma_a^2 I and a direction of sigma, S = sigma_a^2 (I - a a^T)
 * + sigma^2 I, so a direction turned by theta has d2 = sin^2(theta) / (sigma_a^2 + sigma^2) + (1 - cos(theta))^2 /
 * sigma^2; a turn with d2 at 0.95 of gate_chi2 is taken, one at 1.05 refused */
static double gate_d2(double theta, double sa, double sg)
{
    return ((sin(theta) * sin(theta)) / ((sa * sa) + (sg * sg))) + (((1.0 - cos(theta)) * (1.0 - cos(theta))) / (sg * sg));
}

static void test_gate_at_its_chi2(void **state)
{
    const double sa = 0.01;
    const double sg = 0.002;
    const double fractions[2] = {0.95, 1.05};
    (void)state;
    for (size_t i = 0U; i < 2U; i++) {
        adcs_mekf_t f;
        adcs_quat_t turn;
        bool accepted = false;
        double lo = 0.0;
        double hi = 0.5;
        double target = fractions[i] * adcs_mekf_config_default.gate_chi2;
        for (int k = 0; k < 60; k++) { /* d2 rises with theta on (0, 0.5) rad */
            double mid = 0.5 * (lo + hi);
            if (gate_d2(mid, sa, sg) < target) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
        assert_status(adcs_mekf_start(&f, adcs_quat_identity(), adcs_mat3_scale(adcs_mat3_identity(), sa * sa)),
                      ADCS_OK);
        assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 0.0, 0.0), 0.5 * (lo + hi), &turn), ADCS_OK);
        assert_status(adcs_mekf_update_gravity(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(turn), adcs_vec3(0.0, 0.0, -1.0)),
                                               sg, &accepted),
                      ADCS_OK);
        assert_int_equal(accepted, i == 0U);
        assert_int_equal(f.rejected_grav, (i == 0U) ? 0U : 1U);
    }
}

/*
 * An outside magnetometer-bias estimate is taken over only when it is the more certain; then the
 * bias states are it with its covariance, and the attitude and the gyro bias their distribution given
 * the bias as it was (a Gaussian's conditional): against the same formulas through the generic matrix
 * functions on the whole covariance, x_r + G d and P_rr - G P_br + G P_o G^T, P_rb = G P_o, with
 * G = P_rb P_bb^-1 and d the new bias less the old.
 */
static void test_set_mag_bias_takes_the_more_certain(void **state)
{
    adcs_mekf_t f;
    adcs_mekf_t before;
    adcs_quat_t q = adcs_euler321_to_quat((adcs_euler321_t){0.2, -0.1, 1.0});
    adcs_vec3_t b = adcs_vec3(1200.0, -800.0, 300.0);
    adcs_mat3_t pb = {{{400.0, 50.0, 0.0}, {50.0, 900.0, -20.0}, {0.0, -20.0, 100.0}}};
    double p0[81];
    double p_rb[18]; /* P_rb, 6 x 3 */
    double p_bb[9];
    double inv[9];
    double g[18];    /* G = P_rb P_bb^-1 */
    double gp[18];   /* G P_o */
    double d[3];
    double dx[6];
    bool ok = false;
    (void)state;
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    assert_status(adcs_mekf_set_mag_bias(&f, b, pb), ADCS_ERR_NOT_INIT); /* before the start */
    assert_status(adcs_mekf_start(&f, q, adcs_mat3_scale(adcs_mat3_identity(), 1e-4)), ADCS_OK);
    assert_status(adcs_mekf_predict(&f, adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_OK);
    assert_status(adcs_mekf_update_mag(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(q), mag_n()), mag_n(), &ok),
                  ADCS_OK);
    assert_true(ok && (fabs(cov(&f, 6U, 0U)) > 0.0)); /* correlated by the update */
    before = f;
    assert_status(adcs_mekf_set_mag_bias(NULL, b, pb), ADCS_ERR_NULL);
    assert_status(adcs_mekf_set_mag_bias(&f, adcs_vec3(NAN, 0.0, 0.0), pb), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_set_mag_bias(&f, b, adcs_mat3_scale(pb, -1.0)), ADCS_ERR_SINGULAR);
    assert_memory_equal(&f, &before, sizeof(f));
    /* less certain than the filter's own (5000 nT a priori, less after one update): not taken */
    assert_status(adcs_mekf_set_mag_bias(&f, b, adcs_mat3_scale(adcs_mat3_identity(), 1e8)), ADCS_OK);
    assert_memory_equal(&f, &before, sizeof(f));
    /* nor one far more certain on two axes and far less on the third: certainty is the whole trace */
    {
        adcs_mat3_t lopsided = {{{1.0, 0.0, 0.0}, {0.0, 2e8, 0.0}, {0.0, 0.0, 1.0}}};
        assert_status(adcs_mekf_set_mag_bias(&f, b, lopsided), ADCS_OK);
        assert_memory_equal(&f, &before, sizeof(f));
    }
    /* the expected state, through the generic functions */
    assert_status(adcs_mekf_covariance(&before, p0), ADCS_OK);
    for (size_t i = 0U; i < 3U; i++) {
        d[i] = b.v[i] - before.bias_mag_nT.v[i];
        for (size_t j = 0U; j < 3U; j++) {
            p_bb[(i * 3U) + j] = p0[((6U + i) * 9U) + 6U + j];
        }
    }
    for (size_t i = 0U; i < 6U; i++) {
        for (size_t j = 0U; j < 3U; j++) {
            p_rb[(i * 3U) + j] = p0[(i * 9U) + 6U + j];
        }
    }
    assert_status(adcs_matn_spd_inverse(p_bb, 3U, inv), ADCS_OK);
    assert_status(adcs_matn_mul(p_rb, inv, 6U, 3U, 3U, g), ADCS_OK);
    assert_status(adcs_matn_mul(g, d, 6U, 3U, 1U, dx), ADCS_OK);
    assert_status(adcs_matn_mul(g, &pb.m[0][0], 6U, 3U, 3U, gp), ADCS_OK);
    assert_status(adcs_mekf_set_mag_bias(&f, b, pb), ADCS_OK);
    {
        adcs_quat_t q_expected = adcs_quat_mul(adcs_quat_from_rotvec(adcs_vec3(dx[0], dx[1], dx[2])), before.q_BN);
        double gpbr[36]; /* G P_br */
        double gpgt[36]; /* G P_o G^T */
        assert_true(adcs_vec3_norm(adcs_vec3(dx[0], dx[1], dx[2])) > 1e-4); /* the attitude moves */
        assert_true(adcs_quat_angle_between(f.q_BN, q_expected) < 1e-12);
        for (size_t i = 0U; i < 3U; i++) {
            assert_close(f.bias_gyro_radps.v[i], before.bias_gyro_radps.v[i] + dx[3U + i], 1e-15);
        }
        assert_status(adcs_matn_mul_bt(g, p_rb, 6U, 3U, 6U, gpbr), ADCS_OK); /* G (P_rb)^T = G P_br */
        assert_status(adcs_matn_mul_bt(gp, g, 6U, 3U, 6U, gpgt), ADCS_OK);
        for (size_t i = 0U; i < 6U; i++) {
            for (size_t j = 0U; j < 6U; j++) {
                double expected = (p0[(i * 9U) + j] - gpbr[(i * 6U) + j]) + gpgt[(i * 6U) + j];
                assert_close(cov(&f, i, j), expected, 1e-9 * fabs(p0[(i * 9U) + i]));
            }
            for (size_t j = 0U; j < 3U; j++) {
                assert_close(cov(&f, i, 6U + j), gp[(i * 3U) + j], 1e-9 * fabs(gp[(i * 3U) + j]) + 1e-300);
            }
        }
    }
    for (size_t i = 0U; i < 3U; i++) {
        assert_close(f.bias_mag_nT.v[i], b.v[i], 0.0);
        for (size_t j = 0U; j < 3U; j++) {
            assert_close(cov(&f, 6U + i, 6U + j), pb.m[i][j], 0.0);
        }
    }
}

/*
 * What the conditional is for: at rest at night the magnetometer and gravity leave the heading and the
 * bias's horizontal part on one ridge (the heading the biased field gives): started 6 deg off, 20 s at
 * rest leave the filter 2.7 deg off, its prior on the bias holding it there. Told the true bias, it moves
 * its heading with it, to 0.002 deg; a replacement of the bias alone would leave it 2.7 deg off.
 */
static void test_set_mag_bias_moves_the_heading_with_it(void **state)
{
    adcs_mekf_t f;
    adcs_mekf_config_t c = adcs_mekf_config_default;
    const adcs_quat_t q_true = adcs_euler321_to_quat((adcs_euler321_t){0.02, -0.03, 0.7});
    const adcs_mat3_t a_true = adcs_quat_to_dcm(q_true);
    const adcs_vec3_t b_true = adcs_vec3(1500.0, -2000.0, 800.0);
    const adcs_vec3_t mag_B = adcs_vec3_add(adcs_mat3_mul_vec(a_true, mag_n()), b_true);
    const adcs_vec3_t up_B = adcs_mat3_mul_vec(a_true, adcs_vec3(0.0, 0.0, -1.0));
    const adcs_quat_t q_start = adcs_quat_mul(adcs_quat_from_rotvec(adcs_vec3_scale(up_B, 6.0 * DEG)), q_true);
    bool ok = false;
    double err_before;
    (void)state;
    c.sigma_mag_nT = 20.0;
    assert_status(adcs_mekf_init(&f, &c), ADCS_OK);
    assert_status(adcs_mekf_start(&f, q_start, adcs_mat3_scale(adcs_mat3_identity(), 0.04)), ADCS_OK);
    for (size_t k = 0U; k < 20U; k++) {
        assert_status(adcs_mekf_predict(&f, adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_OK);
        assert_status(adcs_mekf_update_gravity(&f, up_B, 1e-3, &ok), ADCS_OK);
        assert_status(adcs_mekf_update_mag(&f, mag_B, mag_n(), &ok), ADCS_OK);
    }
    err_before = adcs_quat_angle_between(f.q_BN, q_true);
    print_message("heading ridge at rest: %.3f deg off before the true bias, ", err_before / DEG);
    assert_true(err_before > 1.0 * DEG); /* the data alone have not resolved it */
    assert_status(adcs_mekf_set_mag_bias(&f, b_true, adcs_mat3_scale(adcs_mat3_identity(), 1.0)), ADCS_OK);
    print_message("%.3f deg after\n", adcs_quat_angle_between(f.q_BN, q_true) / DEG);
    assert_true(adcs_quat_angle_between(f.q_BN, q_true) < 0.1 * DEG);
}

static void test_mekf_statuses(void **state)
{
    adcs_mekf_t f;
    adcs_mekf_t before;
    adcs_mekf_config_t c = adcs_mekf_config_default;
    bool ok;
    (void)state;
    (void)memset(&f, 0, sizeof(f));
    assert_status(adcs_mekf_start(&f, adcs_quat_identity(), adcs_mat3_identity()), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    assert_status(adcs_mekf_predict(&f, adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_update_sun(&f, sun_n(), sun_n(), &ok), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_start(&f, adcs_quat(0.0, 0.0, 0.0, 0.0), adcs_mat3_identity()), ADCS_ERR_DEGENERATE);
    assert_status(adcs_mekf_start(&f, adcs_quat_identity(), adcs_mat3_scale(adcs_mat3_identity(), -1.0)),
                  ADCS_ERR_SINGULAR);
    assert_status(adcs_mekf_start(&f, adcs_quat_identity(), adcs_mat3_scale(adcs_mat3_identity(), 1e-4)), ADCS_OK);
    before = f;
    assert_status(adcs_mekf_predict(&f, adcs_vec3(NAN, 0.0, 0.0), 1.0), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_predict(&f, adcs_vec3(0.0, 0.0, 0.0), 0.0), ADCS_ERR_RANGE);
    assert_status(adcs_mekf_predict(&f, adcs_vec3(0.0, 0.0, 0.0), 11.0), ADCS_ERR_RANGE);
    assert_status(adcs_mekf_update_mag(&f, adcs_vec3(INFINITY, 0.0, 0.0), mag_n(), &ok), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_sun(&f, adcs_vec3(0.0, 0.0, 0.0), sun_n(), &ok), ADCS_ERR_DEGENERATE);
    assert_status(adcs_mekf_update_sun(NULL, sun_n(), sun_n(), &ok), ADCS_ERR_NULL);
    assert_memory_equal(&f, &before, sizeof(f));
    c.sigma_sun_rad = 0.0;
    assert_status(adcs_mekf_init(&f, &c), ADCS_ERR_RANGE);
    c = adcs_mekf_config_default;
    c.gate_chi2 = NAN;
    assert_status(adcs_mekf_init(&f, &c), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_init(NULL, NULL), ADCS_ERR_NULL);
}

/* every bound of the configuration, one case each from the defaults (each term of each check made
 * true alone): refused with its status */
static void test_every_config_bound_refused(void **state)
{
    static const test_bound_t CASES[] = {
        {"sigma_mag_nT = NaN", offsetof(adcs_mekf_config_t, sigma_mag_nT), false, NAN, ADCS_ERR_NANINF},
        {"sigma_mag_nT = -1", offsetof(adcs_mekf_config_t, sigma_mag_nT), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_sun_rad = NaN", offsetof(adcs_mekf_config_t, sigma_sun_rad), false, NAN, ADCS_ERR_NANINF},
        {"sigma_sun_rad = -1", offsetof(adcs_mekf_config_t, sigma_sun_rad), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_v_rad_per_rts = NaN", offsetof(adcs_mekf_config_t, sigma_v_rad_per_rts), false, NAN, ADCS_ERR_NANINF},
        {"sigma_v_rad_per_rts = -1", offsetof(adcs_mekf_config_t, sigma_v_rad_per_rts), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_u_radps_per_rts = NaN", offsetof(adcs_mekf_config_t, sigma_u_radps_per_rts), false, NAN, ADCS_ERR_NANINF},
        {"sigma_u_radps_per_rts = -1", offsetof(adcs_mekf_config_t, sigma_u_radps_per_rts), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_b_nT_per_rts = NaN", offsetof(adcs_mekf_config_t, sigma_b_nT_per_rts), false, NAN, ADCS_ERR_NANINF},
        {"sigma_b_nT_per_rts = -1", offsetof(adcs_mekf_config_t, sigma_b_nT_per_rts), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_gyro_bias0_radps = NaN", offsetof(adcs_mekf_config_t, sigma_gyro_bias0_radps), false, NAN, ADCS_ERR_NANINF},
        {"sigma_gyro_bias0_radps = -1", offsetof(adcs_mekf_config_t, sigma_gyro_bias0_radps), false, -1.0, ADCS_ERR_RANGE},
        {"sigma_mag_bias0_nT = NaN", offsetof(adcs_mekf_config_t, sigma_mag_bias0_nT), false, NAN, ADCS_ERR_NANINF},
        {"sigma_mag_bias0_nT = -1", offsetof(adcs_mekf_config_t, sigma_mag_bias0_nT), false, -1.0, ADCS_ERR_RANGE},
        {"gate_chi2 = NaN", offsetof(adcs_mekf_config_t, gate_chi2), false, NAN, ADCS_ERR_NANINF},
        {"gate_chi2 = -1", offsetof(adcs_mekf_config_t, gate_chi2), false, -1.0, ADCS_ERR_RANGE},
        {"max_dt_s = NaN", offsetof(adcs_mekf_config_t, max_dt_s), false, NAN, ADCS_ERR_NANINF},
        {"max_dt_s = -1", offsetof(adcs_mekf_config_t, max_dt_s), false, -1.0, ADCS_ERR_RANGE},
    };
    static adcs_mekf_t self;
    adcs_mekf_config_t c;
    size_t i;
    (void)state;

    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        c = adcs_mekf_config_default;
        test_bound_apply(&c, &CASES[i]);
        if (adcs_mekf_init(&self, &c) != CASES[i].want) {
            fail_msg("%s: not refused as it must be", CASES[i].name);
        }
    }
}

/* each function's arguments, each bad one alone: a NULL, a filter not initialised or not started,
 * each number non-finite, each out of range; refused with its status and the state untouched */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_mekf_t f;
    static adcs_mekf_t before;
    static adcs_mekf_t cold;
    static adcs_mekf_t unstarted;
    const adcs_quat_t q = adcs_quat_identity();
    const adcs_mat3_t P = adcs_mat3_scale(adcs_mat3_identity(), 1e-4);
    const adcs_vec3_t v = adcs_vec3(0.0, 0.0, 1.0);
    const adcs_vec3_t bad = adcs_vec3(0.0, NAN, 0.0);
    adcs_mat3_t bad_P = P;
    adcs_quat_t bad_q = q;
    bool acc = true;
    double cov[81];
    (void)state;

    bad_P.m[0][2] = INFINITY;
    bad_q.q[0] = NAN;
    (void)memset(&cold, 0, sizeof(cold));
    assert_status(adcs_mekf_init(&unstarted, NULL), ADCS_OK);
    assert_status(adcs_mekf_init(&f, NULL), ADCS_OK);
    /* start */
    assert_status(adcs_mekf_start(NULL, q, P), ADCS_ERR_NULL);
    assert_status(adcs_mekf_start(&cold, q, P), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_start(&f, q, bad_P), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_start(&f, adcs_quat(0.0, 0.0, 0.0, 0.0), P), ADCS_ERR_DEGENERATE);
    assert_status(adcs_mekf_start(&f, q, adcs_mat3_scale(P, -1.0)), ADCS_ERR_SINGULAR); /* not SPD */
    assert_status(adcs_mekf_start(&f, q, P), ADCS_OK);
    before = f;
    /* the magnetometer bias handed over */
    assert_status(adcs_mekf_set_mag_bias(NULL, v, P), ADCS_ERR_NULL);
    assert_status(adcs_mekf_set_mag_bias(&unstarted, v, P), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_set_mag_bias(&cold, v, P), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_set_mag_bias(&f, bad, P), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_set_mag_bias(&f, v, bad_P), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_set_mag_bias(&f, v, adcs_mat3_scale(P, -1.0)), ADCS_ERR_SINGULAR);
    /* the attitude restarted */
    assert_status(adcs_mekf_restart_attitude(NULL, q, P), ADCS_ERR_NULL);
    assert_status(adcs_mekf_restart_attitude(&unstarted, q, P), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_restart_attitude(&cold, q, P), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_predict(&cold, v, 0.1), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_update_mag(&cold, v, v, &acc), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_update_attitude(&cold, q, P, &acc), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_restart_attitude(&f, q, bad_P), ADCS_ERR_NANINF);
    /* predict */
    assert_status(adcs_mekf_predict(NULL, v, 0.1), ADCS_ERR_NULL);
    assert_status(adcs_mekf_predict(&unstarted, v, 0.1), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_predict(&f, bad, 0.1), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_predict(&f, v, NAN), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_predict(&f, v, 0.0), ADCS_ERR_RANGE);
    assert_status(adcs_mekf_predict(&f, v, f.config.max_dt_s * 2.0), ADCS_ERR_RANGE);
    /* the updates */
    assert_status(adcs_mekf_update_mag(NULL, v, v, &acc), ADCS_ERR_NULL);
    assert_status(adcs_mekf_update_mag(&unstarted, v, v, &acc), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_update_mag(&f, bad, v, &acc), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_mag(&f, v, bad, &acc), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_sun(NULL, v, v, &acc), ADCS_ERR_NULL);
    assert_status(adcs_mekf_update_sun(&f, bad, v, &acc), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_gravity(NULL, v, 0.01, &acc), ADCS_ERR_NULL);
    assert_status(adcs_mekf_update_gravity(&unstarted, v, 0.01, &acc), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_update_gravity(&f, bad, 0.01, &acc), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_attitude(NULL, q, P, &acc), ADCS_ERR_NULL);
    assert_status(adcs_mekf_update_attitude(&unstarted, q, P, &acc), ADCS_ERR_NOT_INIT);
    assert_status(adcs_mekf_update_attitude(&f, bad_q, P, &acc), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_attitude(&f, q, bad_P, &acc), ADCS_ERR_NANINF);
    assert_status(adcs_mekf_update_attitude(&f, adcs_quat(0.0, 0.0, 0.0, 0.0), P, &acc), ADCS_ERR_DEGENERATE);
    assert_status(adcs_mekf_covariance(NULL, cov), ADCS_ERR_NULL);
    assert_status(adcs_mekf_covariance(&f, NULL), ADCS_ERR_NULL);
    assert_memory_equal(&f, &before, sizeof(f));
}

/* a restarted attitude keeps the biases and their whole covariance block as they were, with no
 * correlation left between the new attitude and the biases */
static void test_restart_keeps_the_bias_covariance(void **state)
{
    adcs_mekf_config_t cfg = adcs_mekf_config_default;
    adcs_mekf_t f;
    double before[81];
    double after[81];
    adcs_mat3_t p_att = adcs_mat3_scale(adcs_mat3_identity(), 1e-4);
    adcs_quat_t q = adcs_quat_from_rotvec(adcs_vec3(0.1, -0.2, 0.3));
    bool ok;
    size_t i;
    size_t j;
    int k;

    (void)state;
    assert_status(adcs_mekf_init(&f, &cfg), ADCS_OK);
    assert_status(adcs_mekf_start(&f, adcs_quat_identity(), adcs_mat3_scale(adcs_mat3_identity(), 1e-2)), ADCS_OK);
    for (k = 0; k < 20; k++) { /* the biases' block filled by updates: rows and columns 3..8 all differ from P0 */
        assert_status(adcs_mekf_predict(&f, adcs_vec3(0.01, 0.02, -0.01), 1.0), ADCS_OK);
        assert_status(adcs_mekf_update_mag(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(f.q_BN), mag_n()), mag_n(), &ok),
                      ADCS_OK);
        assert_status(adcs_mekf_update_sun(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(f.q_BN), sun_n()), sun_n(), &ok),
                      ADCS_OK);
    }
    assert_status(adcs_mekf_covariance(&f, before), ADCS_OK);
    assert_status(adcs_mekf_restart_attitude(&f, q, p_att), ADCS_OK);
    assert_status(adcs_mekf_covariance(&f, after), ADCS_OK);
    for (i = 0U; i < 9U; i++) {
        for (j = 0U; j < 9U; j++) {
            double want = ((i >= 3U) && (j >= 3U)) ? before[(i * 9U) + j]
                          : ((i < 3U) && (j < 3U))  ? p_att.m[i][j]
                                                    : 0.0;
            assert_close(after[(i * 9U) + j], want, 0.0);
        }
    }
}

/* each 3 x 3 block on the diagonal is the whole covariance's, exactly, after updates have filled it;
 * a block that does not start at 0, 3 or 6 is refused and writes nothing */
static void test_covariance_block_is_the_whole_ones(void **state)
{
    adcs_mekf_t f;
    double whole[81];
    bool ok;
    int k;

    (void)state;
    assert_status(adcs_mekf_init(&f, &adcs_mekf_config_default), ADCS_OK);
    assert_status(adcs_mekf_start(&f, adcs_quat_identity(), adcs_mat3_scale(adcs_mat3_identity(), 1e-2)), ADCS_OK);
    for (k = 0; k < 5; k++) {
        assert_status(adcs_mekf_predict(&f, adcs_vec3(0.01, 0.02, -0.01), 1.0), ADCS_OK);
        assert_status(adcs_mekf_update_mag(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(f.q_BN), mag_n()), mag_n(), &ok),
                      ADCS_OK);
    }
    assert_status(adcs_mekf_covariance(&f, whole), ADCS_OK);
    for (size_t first = 0U; first <= 6U; first += 3U) {
        adcs_mat3_t b;
        assert_status(adcs_mekf_covariance_block(&f, first, &b), ADCS_OK);
        for (size_t i = 0U; i < 3U; i++) {
            for (size_t j = 0U; j < 3U; j++) {
                assert_close(b.m[i][j], whole[((first + i) * 9U) + first + j], 0.0);
            }
        }
    }
    {
        adcs_mat3_t sentinel = adcs_mat3_scale(adcs_mat3_identity(), 7.0);
        adcs_mat3_t b = sentinel;
        assert_status(adcs_mekf_covariance_block(&f, 1U, &b), ADCS_ERR_RANGE);
        assert_status(adcs_mekf_covariance_block(&f, 9U, &b), ADCS_ERR_RANGE);
        assert_memory_equal(&b, &sentinel, sizeof(b));
        assert_status(adcs_mekf_covariance_block(NULL, 0U, &b), ADCS_ERR_NULL);
        assert_status(adcs_mekf_covariance_block(&f, 0U, NULL), ADCS_ERR_NULL);
    }
}

/* One attitude update of f by q_meas with covariance pm, recomputed with the 9-state kernels of
 * adcs_math (H = [I 0 0], R = (P + P^T) / 2): the covariance and the gyro bias it must give */
static void attitude_update_by_hand(const adcs_mekf_t *f, adcs_quat_t q_meas, adcs_mat3_t pm, double *p_out,
                                    adcs_vec3_t *bias_out, adcs_vec3_t *mag_bias_out)
{
    double p[81];
    double h[27] = {0};
    double r[9];
    double k[27];
    adcs_quat_t q_unit;
    adcs_vec3_t nu;
    double dx[9];
    assert_status(adcs_quat_normalise(q_meas, &q_unit), ADCS_OK); /* as the filter takes it */
    nu = adcs_quat_to_rotvec(adcs_quat_error(q_unit, f->q_BN));
    for (size_t i = 0U; i < 3U; i++) {
        h[(i * 9U) + i] = 1.0;
        for (size_t j = 0U; j < 3U; j++) {
            r[(i * 3U) + j] = 0.5 * (pm.m[i][j] + pm.m[j][i]);
        }
    }
    assert_status(adcs_mekf_covariance(f, p), ADCS_OK);
    assert_status(adcs_matn_kalman_gain(p, h, r, 9U, 3U, k, NULL), ADCS_OK);
    assert_status(adcs_matn_joseph(p, k, h, r, 9U, 3U, p_out), ADCS_OK);
    for (size_t i = 0U; i < 9U; i++) {
        dx[i] = (k[i * 3U] * nu.v[0]) + (k[(i * 3U) + 1U] * nu.v[1]) + (k[(i * 3U) + 2U] * nu.v[2]);
    }
    *bias_out = adcs_vec3_add(f->bias_gyro_radps, adcs_vec3(dx[3], dx[4], dx[5]));
    *mag_bias_out = adcs_vec3_add(f->bias_mag_nT, adcs_vec3(dx[6], dx[7], dx[8]));
}

/* The gyro-bias tracker's attitude updates, whose magnetometer-bias states stay apart (no correlation,
 * H zero there), take the 6-state path; the MEKF's, whose states are correlated by its magnetometer
 * updates, the 9-state one. Both must give the 9-state kernels' numbers to the bit, and so must a state
 * apart whose zeros there are -0.0 (which the 9-state kernels turn into +0.0). */
static void test_attitude_update_leading_block_bit_for_bit(void **state)
{
    adcs_mekf_t f;
    adcs_mat3_t pm = adcs_mat3_scale(adcs_mat3_identity(), 4e-6);
    bool ok;
    (void)state;
    pm.m[0][1] = 1e-6;
    pm.m[1][0] = 1e-6;
    for (int coupled = 0; coupled < 3; coupled++) {
        assert_status(adcs_mekf_init(&f, &adcs_mekf_config_default), ADCS_OK);
        assert_status(adcs_mekf_start(&f, adcs_quat_identity(), adcs_mat3_scale(adcs_mat3_identity(), 1e-4)),
                      ADCS_OK);
        if (coupled == 2) {
            /* zeros of either sign where the states are apart: P(0, 6), P(2, 8) and P(6, 7) at -0.0, in the
             * stored triangle (row i starts after 9 + 8 + ... + (10 - i) elements) */
            f.P_upper[6] = -0.0;
            f.P_upper[23] = -0.0;
            f.P_upper[40] = -0.0;
        }
        for (int k = 0; k < 12; k++) {
            double p_want[81];
            double p_got[81];
            adcs_vec3_t bias_want;
            adcs_vec3_t mag_bias_want;
            adcs_quat_t q_meas;
            assert_status(adcs_mekf_predict(&f, adcs_vec3(0.01, -0.02, 0.005), 1.0), ADCS_OK);
            q_meas = adcs_quat_mul(adcs_quat_from_rotvec(adcs_vec3(1e-3 * (double)(k % 3), -2e-3, 1.5e-3)), f.q_BN);
            if (coupled == 1) {
                assert_status(
                    adcs_mekf_update_mag(&f, adcs_mat3_mul_vec(adcs_quat_to_dcm(f.q_BN), mag_n()), mag_n(), &ok),
                    ADCS_OK);
            }
            attitude_update_by_hand(&f, q_meas, pm, p_want, &bias_want, &mag_bias_want);
            assert_status(adcs_mekf_update_attitude(&f, q_meas, pm, &ok), ADCS_OK);
            assert_true(ok);
            assert_status(adcs_mekf_covariance(&f, p_got), ADCS_OK);
            assert_memory_equal(p_got, p_want, sizeof(p_got));
            assert_memory_equal(&f.bias_gyro_radps, &bias_want, sizeof(bias_want));
            assert_memory_equal(&f.bias_mag_nT, &mag_bias_want, sizeof(mag_bias_want));
        }
        /* the tracker's correlations stayed exactly zero; the MEKF's did not */
        assert_true((cov(&f, 0U, 6U) == 0.0) == (coupled != 1));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_every_config_bound_refused),
        cmocka_unit_test(test_single_vector_corrects_two_axes),
        cmocka_unit_test(test_covariance_whole_and_symmetric),
        cmocka_unit_test(test_gate_rejects_an_outlier),
        cmocka_unit_test(test_gate_at_its_chi2),
        cmocka_unit_test(test_mag_second_order_in_the_attitude),
        cmocka_unit_test(test_nees_static_and_slewing),
        cmocka_unit_test(test_biases_converge_while_slewing),
        cmocka_unit_test(test_gravity_corrects_roll_and_pitch),
        cmocka_unit_test(test_attitude_measurement_learns_the_gyro_bias),
        cmocka_unit_test(test_attitude_measurement_gate_and_statuses),
        cmocka_unit_test(test_set_mag_bias_takes_the_more_certain),
        cmocka_unit_test(test_set_mag_bias_moves_the_heading_with_it),
        cmocka_unit_test(test_mekf_statuses),
        cmocka_unit_test(test_restart_keeps_the_bias_covariance),
        cmocka_unit_test(test_covariance_block_is_the_whole_ones),
        cmocka_unit_test(test_attitude_update_leading_block_bit_for_bit),
    };

    return cmocka_run_group_tests_name("mekf", tests, NULL, NULL);
}
