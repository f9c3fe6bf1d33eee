/**
 * @file test_biaskf.c
 * @brief Unit tests of adcs_biaskf: the paper's Table 1 (noise-free), the
 *        noise floor and the honesty of the filter's sigma, error statuses.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_biaskf.h"
#include "adcs/adcs_quat.h"
#include "sim_rng.h"

/* The paper's Table 1: absolute error [nT] at t = 10, 20, ... 60 s. */
static const double TABLE1_X[6] = {-5.4249, -1.4951, -0.4452, -0.1334, -0.0400, -0.0120};
static const double TABLE1_Y[6] = {-8.1374, -2.2428, -0.6679, -0.2002, -0.0601, -0.0180};
static const double TABLE1_Z[6] = {1.0850, 0.2990, 0.0890, 0.0267, 0.0080, 0.0024};

/** Run a noise-free filter against a constant bias for 60 s at 1 Hz; errors at 10..60 s. */
static void run_noise_free(const adcs_biaskf_config_t *cfg, adcs_vec3_t bias, adcs_vec3_t err[6])
{
    adcs_biaskf_t f;
    const adcs_vec3_t model = adcs_vec3(20000.0, -3000.0, 40000.0); /* A B_o, any */
    int k;

    assert_status(adcs_biaskf_init(&f, cfg), ADCS_OK);
    for (k = 1; k <= 60; k++) {
        assert_status(adcs_biaskf_update(&f, adcs_vec3_add(model, bias), model, 1.0), ADCS_OK);
        if ((k % 10) == 0) {
            err[(k / 10) - 1] = adcs_vec3_sub(f.bias_B_nT, bias);
        }
    }
}

static void test_table1_reproduced_with_the_papers_ratios(void **state)
{
    /* P0 / R = 29.17, Q_ub / R = 0.014518 / s^2, the first sample at t = 1 s */
    adcs_biaskf_config_t cfg = adcs_biaskf_config_default;
    adcs_vec3_t err[6];
    adcs_vec3_t err_z400[6];
    int i;
    (void)state;
    cfg.p0_nT2 = 29.17 * cfg.sigma_meas_nT * cfg.sigma_meas_nT;
    run_noise_free(&cfg, adcs_vec3(2000.0, 3000.0, 1000.0), err);
    /* Table 1's z column is -0.2 x: an initial z error of -400 nT (a z bias of 400 nT
     * seen from an estimate of 0 gives -400; the table's z is positive, so +400) */
    run_noise_free(&cfg, adcs_vec3(2000.0, 3000.0, -400.0), err_z400);
    for (i = 0; i < 6; i++) {
        /* doc/validation.md's Table 1 columns "here" (test/doc_figures.txt reads this line) */
        print_message("table 1 at %d s: x %.4f y %.4f z(+400) %.4f z(1000) %.4f\n", 10 * (i + 1), err[i].v[0],
                      err[i].v[1], err_z400[i].v[2], err[i].v[2]);
        assert_close(err[i].v[0], TABLE1_X[i], 0.01 * fabs(TABLE1_X[i]));
        assert_close(err[i].v[1], TABLE1_Y[i], 0.01 * fabs(TABLE1_Y[i]));
        assert_close(err_z400[i].v[2], TABLE1_Z[i], 0.01 * fabs(TABLE1_Z[i]));
        /* with the stated 1000 nT the z column would be 2.5 times larger */
        assert_close(err[i].v[2], -2.5 * TABLE1_Z[i], 0.01 * 2.5 * fabs(TABLE1_Z[i]));
    }
}

static void test_defaults_at_or_below_table1(void **state)
{
    /* relative error |error| / |bias| per axis, noise-free, the paper's biases */
    adcs_vec3_t bias = adcs_vec3(2000.0, 3000.0, 1000.0);
    adcs_vec3_t err[6];
    int i;
    int j;
    (void)state;
    run_noise_free(NULL, bias, err);
    for (i = 0; i < 6; i++) {
        double table_rel = fabs(TABLE1_X[i]) / 2000.0; /* 0.27% at 10 s ... 0.0006% at 60 s */
        double worst = 0.0;
        for (j = 0; j < 3; j++) {
            assert_true(fabs(err[i].v[j]) / bias.v[j] <= table_rel);
            worst = fmax(worst, fabs(err[i].v[j]) / bias.v[j]);
        }
        /* doc/validation.md quotes 10, 40 and 60 s (test/doc_figures.txt reads this line) */
        print_message("defaults at %d s: relative error %.2g%%, table 1 %.2g%%\n", 10 * (i + 1), 100.0 * worst,
                      100.0 * table_rel);
    }
}

/**
 * 100 seeded runs of 40 s at 1 Hz with sigma = 100 nT; the truth bias starts at
 * the paper's values and, when walk is set, follows the filter's own random walk.
 * Returns the RMS error at 40 s and the fraction of errors within the filter's 1 sigma.
 */
static void monte_carlo(bool walk, double *rms, double *frac)
{
    const adcs_vec3_t model = adcs_vec3(20000.0, -3000.0, 40000.0);
    const double sigma = adcs_biaskf_config_default.sigma_meas_nT;
    const double q = adcs_biaskf_config_default.q_ub_nT2_per_s2;
    sim_rng_t rng;
    double sum_sq = 0.0;
    int inside = 0;
    int run;

    sim_rng_seed(&rng, walk ? 52U : 51U);
    for (run = 0; run < 100; run++) {
        adcs_biaskf_t f;
        adcs_vec3_t bias = adcs_vec3(2000.0, 3000.0, 1000.0);
        int k;
        int j;
        assert_status(adcs_biaskf_init(&f, NULL), ADCS_OK);
        for (k = 1; k <= 40; k++) {
            adcs_vec3_t noise;
            for (j = 0; j < 3; j++) {
                noise.v[j] = sigma * sim_rng_normal(&rng);
                if (walk) {
                    bias.v[j] += sqrt(q) * sim_rng_normal(&rng); /* Ts u_b, Ts = 1 s */
                }
            }
            assert_status(adcs_biaskf_update(&f, adcs_vec3_add(adcs_vec3_add(model, bias), noise), model, 1.0),
                          ADCS_OK);
        }
        for (j = 0; j < 3; j++) {
            double e = f.bias_B_nT.v[j] - bias.v[j];
            sum_sq += e * e;
            inside += (fabs(e) <= sqrt(f.P_nT2.m[j][j])) ? 1 : 0;
        }
    }
    *rms = sqrt(sum_sq / 300.0);
    *frac = (double)inside / 300.0;
}

static void test_noise_floor_and_honest_sigma(void **state)
{
    /* steady state of the scalar filter: p = P(k/k-1)/R solves p^2 - q p - q = 0,
     * K = p / (1 + p); a constant bias is then estimated to sqrt(K / (2 - K)) sigma */
    const double sigma = adcs_biaskf_config_default.sigma_meas_nT;
    const double q = adcs_biaskf_config_default.q_ub_nT2_per_s2 / (sigma * sigma);
    const double p_ss = 0.5 * (q + sqrt((q * q) + (4.0 * q)));
    const double k_ss = p_ss / (1.0 + p_ss);
    const double floor_nT = sqrt(k_ss / (2.0 - k_ss)) * sigma;
    double rms;
    double frac;
    (void)state;
    /* a constant bias: RMS at the floor; the filter, expecting a random walk, is conservative */
    monte_carlo(false, &rms, &frac);
    print_message("constant bias: steady state %.2f nT, RMS at 40 s %.2f nT, %.0f%% within 1 sigma\n",
                  floor_nT, rms, 100.0 * frac);
    assert_true((rms <= 1.5 * floor_nT) && (rms >= floor_nT / 1.5));
    assert_true(frac >= 0.68);
    /* a bias that walks as the filter assumes: its sigma is honest, about 68% inside.
     * 300 samples: the fraction's standard error is 2.7%; three of them either side */
    monte_carlo(true, &rms, &frac);
    print_message("random-walk bias: RMS at 40 s %.2f nT, %.0f%% within 1 sigma\n", rms, 100.0 * frac);
    assert_true((frac > 0.60) && (frac < 0.76));
    assert_true(rms <= 1.5 * floor_nT);
}

static void test_correct_and_errors(void **state)
{
    adcs_biaskf_t f;
    adcs_biaskf_t fresh;
    adcs_biaskf_t before;
    adcs_biaskf_config_t bad = adcs_biaskf_config_default;
    adcs_vec3_t out = adcs_vec3(7.0, 7.0, 7.0);
    (void)state;
    (void)memset(&fresh, 0, sizeof(fresh));
    assert_status(adcs_biaskf_init(&f, NULL), ADCS_OK);
    f.bias_B_nT = adcs_vec3(1.0, 2.0, 3.0);
    assert_status(adcs_biaskf_correct(&f, adcs_vec3(10.0, 10.0, 10.0), &out), ADCS_OK);
    assert_vec3_close(out, adcs_vec3(9.0, 8.0, 7.0), 0.0);
    before = f;
    assert_status(adcs_biaskf_update(&f, adcs_vec3(NAN, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, INFINITY, 0.0), 1.0), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), -1.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 11.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), NAN), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update(NULL, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0), ADCS_ERR_NULL);
    assert_memory_equal(&f, &before, sizeof(f)); /* nothing half-changed */
    assert_status(adcs_biaskf_update(&fresh, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0),
                  ADCS_ERR_NOT_INIT);
    assert_status(adcs_biaskf_correct(&fresh, adcs_vec3(0.0, 0.0, 0.0), &out), ADCS_ERR_NOT_INIT);
    assert_status(adcs_biaskf_correct(&f, adcs_vec3(0.0, NAN, 0.0), &out), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_correct(&f, adcs_vec3(0.0, 0.0, 0.0), NULL), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_init(NULL, NULL), ADCS_ERR_NULL);
    bad.sigma_meas_nT = 0.0;
    assert_status(adcs_biaskf_init(&fresh, &bad), ADCS_ERR_RANGE);
    bad = adcs_biaskf_config_default;
    bad.q_ub_nT2_per_s2 = -1.0;
    assert_status(adcs_biaskf_init(&fresh, &bad), ADCS_ERR_RANGE);
    bad = adcs_biaskf_config_default;
    bad.bias0_B_nT.v[1] = NAN;
    assert_status(adcs_biaskf_init(&fresh, &bad), ADCS_ERR_NANINF);
    assert_false(fresh.ready);
    /* dt = 0: no growth of P, a valid update */
    assert_status(adcs_biaskf_update(&f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 0.0), ADCS_OK);
}

/*
 * The filter's estimate weighted with another's by their covariances (adcs_biaskf_weighted): equal
 * covariances give the midpoint, a far more certain other estimate gives it, a far less certain one
 * the filter's own, each axis by its own variances; two estimates further apart than their covariances
 * allow are not weighted (the gate on d' (P + P_o)^-1 d); the statuses.
 */
static void test_weighted_with_another_estimate(void **state)
{
    const double GATE = 16.27; /* the executive's: chi-square, 3 degrees of freedom, 0.999 */
    adcs_biaskf_t f;
    adcs_biaskf_t before;
    adcs_vec3_t b = adcs_vec3(0.0, 0.0, 0.0);
    adcs_mat3_t p_o = adcs_mat3_scale(adcs_mat3_identity(), 1e4);
    const adcs_vec3_t other = adcs_vec3(300.0, -200.0, 50.0);
    (void)state;
    assert_status(adcs_biaskf_weighted(NULL, other, &p_o, GATE, &b), ADCS_ERR_NULL);
    (void)memset(&f, 0, sizeof(f));
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, GATE, &b), ADCS_ERR_NOT_INIT);
    assert_status(adcs_biaskf_init(&f, NULL), ADCS_OK);
    f.bias_B_nT = adcs_vec3(100.0, 0.0, 10.0);
    f.P_nT2 = adcs_mat3_scale(adcs_mat3_identity(), 1e4);
    before = f;
    assert_status(adcs_biaskf_weighted(&f, other, NULL, GATE, &b), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, GATE, NULL), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, GATE, &b), ADCS_OK);
    assert_memory_equal(&f, &before, sizeof(f));
    assert_true(fabs(b.v[0] - 200.0) < 1e-9);
    assert_true(fabs(b.v[1] + 100.0) < 1e-9);
    assert_true(fabs(b.v[2] - 30.0) < 1e-9);
    /* the gate: d = (200, -200, 40) nT against P + P_o = 2e4 I nT^2 is d' (P + P_o)^-1 d = 4.08; a gate
     * just below refuses it and leaves the output as it was, one just above takes it */
    b = adcs_vec3(7.0, 7.0, 7.0);
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, 4.07, &b), ADCS_ERR_RANGE);
    assert_true((b.v[0] == 7.0) && (b.v[1] == 7.0) && (b.v[2] == 7.0));
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, 4.09, &b), ADCS_OK);
    assert_true(fabs(b.v[0] - 200.0) < 1e-9);
    b = adcs_vec3(7.0, 7.0, 7.0);
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, 0.0, &b), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_weighted(&f, f.bias_B_nT, &p_o, 0.0, &b), ADCS_ERR_RANGE); /* even at d = 0 */
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, -1.0, &b), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, NAN, &b), ADCS_ERR_NANINF);
    assert_true((b.v[0] == 7.0) && (b.v[1] == 7.0) && (b.v[2] == 7.0));
    /* the other estimate far more certain on x, far less on y, as certain on z */
    p_o.m[0][0] = 1e-2;
    p_o.m[1][1] = 1e10;
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, GATE, &b), ADCS_OK);
    assert_true(fabs(b.v[0] - 300.0) < 1e-3);
    assert_true(fabs(b.v[1] - 0.0) < 1e-3);
    assert_true(fabs(b.v[2] - 30.0) < 1e-9);
    /* statuses: non-finite inputs, a sum that cannot be inverted; the output untouched */
    b = adcs_vec3(7.0, 7.0, 7.0);
    assert_status(adcs_biaskf_weighted(&f, adcs_vec3(NAN, 0.0, 0.0), &p_o, GATE, &b), ADCS_ERR_NANINF);
    p_o.m[2][2] = INFINITY;
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, GATE, &b), ADCS_ERR_NANINF);
    f.P_nT2 = adcs_mat3_scale(adcs_mat3_identity(), 0.0);
    p_o = adcs_mat3_scale(adcs_mat3_identity(), 0.0);
    assert_status(adcs_biaskf_weighted(&f, other, &p_o, GATE, &b), ADCS_ERR_SINGULAR);
    assert_true((b.v[0] == 7.0) && (b.v[1] == 7.0) && (b.v[2] == 7.0));
}

/* the prediction adds dt^2 Q_ub to P (the paper's bias random walk over the interval), in closed form per axis:
 * p = (p0 + dt^2 q) r / (p0 + dt^2 q + r) after one update, for intervals other than the 1 s of every other test */
static void test_process_noise_grows_with_dt_squared(void **state)
{
    const double dts[3] = {0.25, 0.5, 3.0};
    adcs_biaskf_config_t cfg = adcs_biaskf_config_default;
    (void)state;
    cfg.p0_nT2 = 1.0; /* the random walk's share of P large, so that dt against dt^2 shows */
    cfg.q_ub_nT2_per_s2 = 100.0;
    for (size_t i = 0U; i < 3U; i++) {
        adcs_biaskf_t f;
        const adcs_biaskf_config_t *c = &cfg;
        double p_pred = c->p0_nT2 + (dts[i] * dts[i] * c->q_ub_nT2_per_s2);
        double r = c->sigma_meas_nT * c->sigma_meas_nT;
        assert_status(adcs_biaskf_init(&f, &cfg), ADCS_OK);
        assert_status(adcs_biaskf_update(&f, adcs_vec3(100.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), dts[i]), ADCS_OK);
        for (size_t k = 0U; k < 3U; k++) {
            assert_close(f.P_nT2.m[k][k], (p_pred * r) / (p_pred + r), 1e-9 * r);
        }
        assert_close(f.bias_B_nT.v[0], 100.0 * p_pred / (p_pred + r), 1e-9);
    }
}

/*
 * With no attitude at all (night): the paper's bias (2000, 3000, 1000) nT learnt from the field's
 * magnitude and its up component along gravity, the table turning slowly through +-30 deg of
 * tilt and a full turn of yaw, 100 nT of noise, 1 Hz for 10 minutes: within 4 sigma and 100 nT
 * per axis. From the magnitude alone a level table cannot see the bias across the vertical;
 * the up component alone sees only the vertical one.
 */
static void night_run(bool magnitude, bool along, adcs_vec3_t *err, adcs_mat3_t *P)
{
    adcs_biaskf_t kf;
    sim_rng_t rng;
    const adcs_vec3_t b = {{2000.0, 3000.0, 1000.0}};
    const adcs_vec3_t B_N = {{24605.1, 2576.5, 41180.6}}; /* the lab's IGRF field, NED [nT] */
    const double deg = ADCS_PI / 180.0;
    assert_status(adcs_biaskf_init(&kf, NULL), ADCS_OK);
    sim_rng_seed(&rng, 7U);
    for (int k = 0; k < 600; k++) {
        double t = (double)k;
        adcs_euler321_t e = {30.0 * deg * sin(2.0 * ADCS_PI * t / 200.0), 30.0 * deg * cos(2.0 * ADCS_PI * t / 150.0),
                             2.0 * ADCS_PI * t / 600.0};
        adcs_mat3_t A = adcs_quat_to_dcm(adcs_euler321_to_quat(e));
        adcs_vec3_t m = adcs_vec3_add(adcs_mat3_mul_vec(A, B_N), b);
        adcs_vec3_t up = adcs_mat3_mul_vec(A, adcs_vec3(0.0, 0.0, -1.0));
        for (size_t i = 0U; i < 3U; i++) {
            m.v[i] += 100.0 * sim_rng_normal(&rng);
        }
        if (along) {
            assert_status(adcs_biaskf_update_along(&kf, m, up, -B_N.v[2], 0.0, 1.0), ADCS_OK);
        }
        if (magnitude) {
            assert_status(adcs_biaskf_update_magnitude(&kf, m, adcs_vec3_norm(B_N), along ? 0.0 : 1.0), ADCS_OK);
        }
    }
    *err = adcs_vec3_sub(kf.bias_B_nT, b);
    *P = kf.P_nT2;
}

static void test_night_without_attitude(void **state)
{
    adcs_vec3_t err;
    adcs_mat3_t P;
    (void)state;
    night_run(true, true, &err, &P);
    print_message("night, magnitude and up component: bias error %.1f %.1f %.1f nT (sigma %.1f %.1f %.1f)\n", err.v[0],
                  err.v[1], err.v[2], sqrt(P.m[0][0]), sqrt(P.m[1][1]), sqrt(P.m[2][2]));
    for (size_t i = 0U; i < 3U; i++) {
        assert_true(fabs(err.v[i]) < 100.0);
        assert_true(fabs(err.v[i]) < 4.0 * sqrt(P.m[i][i]));
    }
    night_run(true, false, &err, &P);
    print_message("night, magnitude alone: bias error %.1f %.1f %.1f nT\n", err.v[0], err.v[1], err.v[2]);
    assert_true(adcs_vec3_norm(err) < 500.0); /* the turning table makes it observable, more slowly */
}

/*
 * Once a measurement against an attitude has anchored the filter, the attitude-free updates add no
 * random walk: an anchored update over dt is exactly an unanchored one over 0 s. A table at rest
 * sees the bias along the field and the vertical only; through a night of 7 h at 1 Hz the third
 * component's variance does not grow and its estimate stays where the day left it, while the
 * random walk (an unanchored filter from the same state) takes its sigma from 34 to 908 nT
 * (the magnitude update's direction, jittered by the noise, sees a little of it) and the
 * estimate 316 nT away.
 */
static void test_anchored_night_holds_the_unseen_component(void **state)
{
    const adcs_vec3_t b = {{2000.0, 3000.0, 1000.0}};
    const adcs_vec3_t B_N = {{24605.1, 2576.5, 41180.6}}; /* the lab's IGRF field, NED [nT]; level, heading 0 */
    const adcs_vec3_t up = {{0.0, 0.0, -1.0}};
    adcs_vec3_t unseen; /* square to the field and the vertical */
    adcs_biaskf_t kf;
    adcs_biaskf_t walking;
    adcs_biaskf_t a;
    adcs_biaskf_t w;
    sim_rng_t rng;
    double var0;
    double est0;
    (void)state;
    assert_status(adcs_vec3_normalise(adcs_vec3_cross(up, B_N), &unseen), ADCS_OK);
    assert_status(adcs_biaskf_init(&kf, NULL), ADCS_OK);
    assert_false(kf.anchored);
    sim_rng_seed(&rng, 11U);
    for (int k = 0; k < 600; k++) { /* the day: the attitude known */
        adcs_vec3_t m = adcs_vec3_add(B_N, b);
        for (size_t i = 0U; i < 3U; i++) {
            m.v[i] += 100.0 * sim_rng_normal(&rng);
        }
        assert_status(adcs_biaskf_update(&kf, m, B_N, 1.0), ADCS_OK);
    }
    assert_true(kf.anchored);
    /* one anchored update over 1 s is an unanchored one over 0 s, bit for bit */
    a = kf;
    w = kf;
    w.anchored = false;
    assert_status(adcs_biaskf_update_along(&a, adcs_vec3_add(B_N, b), up, -B_N.v[2], 50.0, 1.0), ADCS_OK);
    assert_status(adcs_biaskf_update_along(&w, adcs_vec3_add(B_N, b), up, -B_N.v[2], 50.0, 0.0), ADCS_OK);
    w.anchored = true;
    assert_memory_equal(&a, &w, sizeof(a));
    a = kf;
    w = kf;
    w.anchored = false;
    assert_status(adcs_biaskf_update_magnitude(&a, adcs_vec3_add(B_N, b), adcs_vec3_norm(B_N), 1.0), ADCS_OK);
    assert_status(adcs_biaskf_update_magnitude(&w, adcs_vec3_add(B_N, b), adcs_vec3_norm(B_N), 0.0), ADCS_OK);
    w.anchored = true;
    assert_memory_equal(&a, &w, sizeof(a));
    /* the night */
    walking = kf;
    walking.anchored = false;
    var0 = adcs_vec3_dot(unseen, adcs_mat3_mul_vec(kf.P_nT2, unseen));
    est0 = adcs_vec3_dot(unseen, kf.bias_B_nT);
    for (int k = 0; k < 7 * 3600; k++) {
        adcs_vec3_t m = adcs_vec3_add(B_N, b);
        for (size_t i = 0U; i < 3U; i++) {
            m.v[i] += 100.0 * sim_rng_normal(&rng);
        }
        assert_status(adcs_biaskf_update_along(&kf, m, up, -B_N.v[2], 200.0, 1.0), ADCS_OK);
        assert_status(adcs_biaskf_update_magnitude(&kf, m, adcs_vec3_norm(B_N), 1.0), ADCS_OK);
        assert_status(adcs_biaskf_update_along(&walking, m, up, -B_N.v[2], 200.0, 1.0), ADCS_OK);
        assert_status(adcs_biaskf_update_magnitude(&walking, m, adcs_vec3_norm(B_N), 1.0), ADCS_OK);
    }
    {
        double var_held = adcs_vec3_dot(unseen, adcs_mat3_mul_vec(kf.P_nT2, unseen));
        double var_walked = adcs_vec3_dot(unseen, adcs_mat3_mul_vec(walking.P_nT2, unseen));
        print_message("night at rest: unseen component's sigma %.1f nT at dusk, %.1f held, %.1f with the walk; "
                      "its estimate moved %.1f and %.1f nT\n",
                      sqrt(var0), sqrt(var_held), sqrt(var_walked), adcs_vec3_dot(unseen, kf.bias_B_nT) - est0,
                      adcs_vec3_dot(unseen, walking.bias_B_nT) - est0);
        assert_true(var_held <= var0 * (1.0 + 1e-9));
        assert_true(fabs(adcs_vec3_dot(unseen, kf.bias_B_nT) - est0) < 3.0 * sqrt(var0));
        assert_true(var_walked > 100.0 * var0); /* the walk, seen by almost nothing: sigma 27 times dusk's */
    }
}

static void test_attitude_free_updates_statuses(void **state)
{
    adcs_biaskf_t kf;
    adcs_biaskf_t before;
    const adcs_vec3_t m = adcs_vec3(20000.0, 0.0, 40000.0);
    const adcs_vec3_t up = adcs_vec3(0.0, 0.0, -1.0);
    (void)state;
    assert_status(adcs_biaskf_init(&kf, NULL), ADCS_OK);
    before = kf;
    assert_status(adcs_biaskf_update_magnitude(&kf, m, -1.0, 1.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_magnitude(&kf, m, NAN, 1.0), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_magnitude(&kf, m, 45000.0, 100.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_magnitude(&kf, adcs_vec3(0.0, 0.0, 0.0), 45000.0, 1.0), ADCS_ERR_SINGULAR);
    assert_status(adcs_biaskf_update_along(&kf, m, adcs_vec3(0.0, 0.0, -2.0), 40000.0, 0.0, 1.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_along(&kf, m, up, 40000.0, -1.0, 1.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_along(&kf, m, up, INFINITY, 0.0, 1.0), ADCS_ERR_NANINF);
    assert_memory_equal(&before, &kf, sizeof(kf));
    assert_status(adcs_biaskf_update_magnitude(NULL, m, 45000.0, 1.0), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_update_along(NULL, m, up, 0.0, 0.0, 1.0), ADCS_ERR_NULL);
    /* the up component by hand: a level table, P0 = (5000)^2, R = 100^2: the gain along z is
     * P0 / (P0 + R), the innovation (m - b) . up - c = -40000 + 41000 = 1000 nT */
    assert_status(adcs_biaskf_update_along(&kf, m, up, -41000.0, 0.0, 0.0), ADCS_OK);
    assert_close(kf.bias_B_nT.v[2], -1000.0 * (25e6 / (25e6 + 1e4)), 1e-6);
    assert_close(kf.bias_B_nT.v[0], 0.0, 0.0);
}

/* every bound of the configuration, one case each from the defaults (each term of each check made
 * true alone): refused with its status */
static void test_every_config_bound_refused(void **state)
{
    static const test_bound_t CASES[] = {
        {"sigma_meas_nT = NaN", offsetof(adcs_biaskf_config_t, sigma_meas_nT), false, NAN, ADCS_ERR_NANINF},
        {"sigma_meas_nT = -1", offsetof(adcs_biaskf_config_t, sigma_meas_nT), false, -1.0, ADCS_ERR_RANGE},
        {"q_ub_nT2_per_s2 = NaN", offsetof(adcs_biaskf_config_t, q_ub_nT2_per_s2), false, NAN, ADCS_ERR_NANINF},
        {"q_ub_nT2_per_s2 = -1", offsetof(adcs_biaskf_config_t, q_ub_nT2_per_s2), false, -1.0, ADCS_ERR_RANGE},
        {"p0_nT2 = NaN", offsetof(adcs_biaskf_config_t, p0_nT2), false, NAN, ADCS_ERR_NANINF},
        {"p0_nT2 = -1", offsetof(adcs_biaskf_config_t, p0_nT2), false, -1.0, ADCS_ERR_RANGE},
        {"max_dt_s = NaN", offsetof(adcs_biaskf_config_t, max_dt_s), false, NAN, ADCS_ERR_NANINF},
        {"max_dt_s = -1", offsetof(adcs_biaskf_config_t, max_dt_s), false, -1.0, ADCS_ERR_RANGE},
        {"bias0_B_nT.v[0] = NaN", offsetof(adcs_biaskf_config_t, bias0_B_nT.v[0]), false, NAN, ADCS_ERR_NANINF},
    };
    static adcs_biaskf_t self;
    adcs_biaskf_config_t c;
    size_t i;
    (void)state;

    for (i = 0U; i < (sizeof(CASES) / sizeof(CASES[0])); i++) {
        c = adcs_biaskf_config_default;
        test_bound_apply(&c, &CASES[i]);
        if (adcs_biaskf_init(&self, &c) != CASES[i].want) {
            fail_msg("%s: not refused as it must be", CASES[i].name);
        }
    }
}

/* each function's arguments, each bad one alone: a NULL, a filter not initialised, each number
 * non-finite, each out of range; refused with its status and the state untouched */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_biaskf_t kf;
    static adcs_biaskf_t before;
    static const adcs_biaskf_t none;
    const adcs_vec3_t m = adcs_vec3(20000.0, 3000.0, -40000.0);
    const adcs_vec3_t u = adcs_vec3(0.0, 0.0, 1.0);
    const adcs_vec3_t bad = adcs_vec3(0.0, INFINITY, 0.0);
    const double dt = 1.0;
    adcs_vec3_t out = adcs_vec3(1.0, 2.0, 3.0);
    adcs_biaskf_t cold = none;
    (void)state;

    assert_status(adcs_biaskf_init(&kf, NULL), ADCS_OK);
    assert_status(adcs_biaskf_init(NULL, NULL), ADCS_ERR_NULL);
    before = kf;
    /* update */
    assert_status(adcs_biaskf_update(NULL, m, m, dt), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_update(&cold, m, m, dt), ADCS_ERR_NOT_INIT);
    assert_status(adcs_biaskf_update(&kf, bad, m, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update(&kf, m, bad, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update(&kf, m, m, NAN), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update(&kf, m, m, -1.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update(&kf, m, m, kf.config.max_dt_s * 2.0), ADCS_ERR_RANGE);
    /* the magnitude update */
    assert_status(adcs_biaskf_update_magnitude(NULL, m, 45000.0, dt), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_update_magnitude(&cold, m, 45000.0, dt), ADCS_ERR_NOT_INIT);
    assert_status(adcs_biaskf_update_magnitude(&kf, bad, 45000.0, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_magnitude(&kf, m, NAN, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_magnitude(&kf, m, 45000.0, INFINITY), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_magnitude(&kf, m, 45000.0, -1.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_magnitude(&kf, m, 45000.0, kf.config.max_dt_s * 2.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_magnitude(&kf, m, 0.0, dt), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_magnitude(&kf, kf.bias_B_nT, 45000.0, dt), ADCS_ERR_SINGULAR); /* no field left */
    /* the update along one direction */
    assert_status(adcs_biaskf_update_along(NULL, m, u, 1.0, 10.0, dt), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_update_along(&cold, m, u, 1.0, 10.0, dt), ADCS_ERR_NOT_INIT);
    assert_status(adcs_biaskf_update_along(&kf, bad, u, 1.0, 10.0, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_along(&kf, m, bad, 1.0, 10.0, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_along(&kf, m, u, NAN, 10.0, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_along(&kf, m, u, 1.0, INFINITY, dt), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_along(&kf, m, u, 1.0, 10.0, NAN), ADCS_ERR_NANINF);
    assert_status(adcs_biaskf_update_along(&kf, m, u, 1.0, 10.0, -1.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_along(&kf, m, u, 1.0, 10.0, kf.config.max_dt_s * 2.0), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_along(&kf, m, u, 1.0, -1.0, dt), ADCS_ERR_RANGE);
    assert_status(adcs_biaskf_update_along(&kf, m, adcs_vec3(0.0, 0.0, 1.1), 1.0, 10.0, dt), ADCS_ERR_RANGE);
    /* the correction */
    assert_status(adcs_biaskf_correct(NULL, m, &out), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_correct(&kf, m, NULL), ADCS_ERR_NULL);
    assert_status(adcs_biaskf_correct(&cold, m, &out), ADCS_ERR_NOT_INIT);
    assert_status(adcs_biaskf_correct(&kf, bad, &out), ADCS_ERR_NANINF);
    assert_true((out.v[0] == 1.0) && (out.v[1] == 2.0) && (out.v[2] == 3.0));
    assert_memory_equal(&kf, &before, sizeof(kf));
}

/* finite inputs whose innovation overflows (a field of 1e300 nT against its opposite): the
 * update's result is not finite, refused as NANINF, the state untouched */
static void test_overflow_refused(void **state)
{
    static adcs_biaskf_t kf;
    static adcs_biaskf_t before;
    (void)state;

    assert_status(adcs_biaskf_init(&kf, NULL), ADCS_OK);
    before = kf;
    assert_status(adcs_biaskf_update(&kf, adcs_vec3(1.7e308, 0.0, 0.0), adcs_vec3(-1.7e308, 0.0, 0.0), 1.0),
                  ADCS_ERR_NANINF);
    assert_memory_equal(&kf, &before, sizeof(kf));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_overflow_refused),
        cmocka_unit_test(test_weighted_with_another_estimate),
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_every_config_bound_refused),
        cmocka_unit_test(test_table1_reproduced_with_the_papers_ratios),
        cmocka_unit_test(test_defaults_at_or_below_table1),
        cmocka_unit_test(test_noise_floor_and_honest_sigma),
        cmocka_unit_test(test_correct_and_errors),
        cmocka_unit_test(test_process_noise_grows_with_dt_squared),
        cmocka_unit_test(test_night_without_attitude),
        cmocka_unit_test(test_anchored_night_holds_the_unseen_component),
        cmocka_unit_test(test_attitude_free_updates_statuses),
    };

    return cmocka_run_group_tests_name("biaskf", tests, NULL, NULL);
}
