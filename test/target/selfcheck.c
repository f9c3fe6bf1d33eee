/**
 * @file selfcheck.c
 * @brief Self-checks of the flight library for the host and the target.
 *
 * Formatting is done here by hand (no printf) so that the target image
 * needs nothing from the C library but memcpy/memset and libm.
 */
#include "selfcheck.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "adcs/adcs_biaskf.h"
#include "adcs/adcs_ekf_conv.h"
#include "adcs/adcs_ekf_svd.h"
#include "adcs/adcs_frames.h"
#include "adcs/adcs_igrf.h"
#include "adcs/adcs_math.h"
#include "adcs/adcs_mekf.h"
#include "adcs/adcs_quat.h"
#include "adcs/adcs_sun.h"
#include "adcs/adcs_time.h"
#include "adcs/adcs_wahba.h"
#include "replay.h"
#include "sim_rng.h"

#define LINE_MAX_CHARS 96U

typedef struct {
    selfcheck_emit_t emit;
    int checks;
    int failed;
} ctx_t;

/** Append s to line at *pos, truncating at LINE_MAX_CHARS - 1. */
static void append(char *line, size_t *pos, const char *s)
{
    while ((*s != '\0') && (*pos < (LINE_MAX_CHARS - 1U))) {
        line[*pos] = *s;
        (*pos)++;
        s++;
    }
    line[*pos] = '\0';
}

/** A result line: `kind NAME HEX16`, the IEEE-754 bits of x. */
static void emit_bits(ctx_t *c, const char *kind, const char *name, double x);

static void emit_value(ctx_t *c, const char *name, double x)
{
    emit_bits(c, "value ", name, x);
}

/** A diagnostic that differs between platforms by nature: shown, not compared. */
static void emit_info(ctx_t *c, const char *name, double x)
{
    emit_bits(c, "info ", name, x);
}

static void emit_bits(ctx_t *c, const char *kind, const char *name, double x)
{
    static const char hex[] = "0123456789abcdef";
    char line[LINE_MAX_CHARS];
    char digits[17];
    uint64_t bits;
    size_t pos = 0U;
    int i;

    (void)memcpy(&bits, &x, sizeof(bits));
    for (i = 15; i >= 0; i--) {
        digits[i] = hex[bits & 0xFU];
        bits >>= 4;
    }
    digits[16] = '\0';
    append(line, &pos, kind);
    append(line, &pos, name);
    append(line, &pos, " ");
    append(line, &pos, digits);
    c->emit(line);
}

static void emit_check(ctx_t *c, const char *name, int ok)
{
    char line[LINE_MAX_CHARS];
    size_t pos = 0U;

    append(line, &pos, "check ");
    append(line, &pos, name);
    append(line, &pos, ok ? " pass" : " fail");
    c->emit(line);
    c->checks++;
    if (!ok) {
        c->failed++;
    }
}

static void utoa_append(char *line, size_t *pos, unsigned int v)
{
    char buf[12];
    int n = 0;

    do {
        buf[n] = (char)('0' + (int)(v % 10U));
        n++;
        v /= 10U;
    } while ((v > 0U) && (n < 11));
    while (n > 0) {
        char one[2];
        n--;
        one[0] = buf[n];
        one[1] = '\0';
        append(line, pos, one);
    }
}

/* ---- the checks -------------------------------------------------------- */

static void check_libm(ctx_t *c)
{
    /* reference values to 17 digits (correctly rounded) */
    int ok = (fabs(sin(1.0) - 0.84147098480789650) < 1e-15) &&
             (fabs(cos(1.0) - 0.54030230586813977) < 1e-15) &&
             (fabs(atan2(1.0, -1.0) - (0.75 * ADCS_PI)) < 1e-15) &&
             (fabs(sqrt(2.0) - 1.4142135623730951) < 1e-15) &&
             (fabs(hypot(3e200, 4e200) - 5e200) < 1e186);
    emit_value(c, "libm_sin_1", sin(1.0));
    emit_value(c, "libm_atan2", atan2(-0.3, 0.7));
    emit_check(c, "libm", ok);
}

static void check_quat_dcm(ctx_t *c)
{
    sim_rng_t rng;
    double worst = 0.0;
    double digest = 0.0;
    int ok = 1;
    int i;

    sim_rng_seed(&rng, 101U);
    for (i = 0; i < 2000; i++) {
        adcs_quat_t q = sim_rng_quat(&rng);
        adcs_quat_t back;
        adcs_mat3_t a = adcs_quat_to_dcm(q);
        ok = ok && (adcs_dcm_to_quat(a, &back) == ADCS_OK);
        worst = fmax(worst, adcs_quat_angle_between(back, q));
        digest += a.m[0][1] + (2.0 * a.m[2][0]) + back.q[3];
    }
    emit_value(c, "quat_dcm_digest", digest);
    emit_check(c, "quat_dcm_round_trip", ok && (worst < 1e-12));
}

static void check_euler(ctx_t *c)
{
    sim_rng_t rng;
    double worst = 0.0;
    double digest = 0.0;
    int i;

    sim_rng_seed(&rng, 102U);
    for (i = 0; i < 2000; i++) {
        adcs_quat_t q = sim_rng_quat(&rng);
        adcs_euler321_t e = adcs_quat_to_euler321(q);
        worst = fmax(worst, adcs_quat_angle_between(adcs_euler321_to_quat(e), q));
        digest += e.roll_rad + (2.0 * e.pitch_rad) + (3.0 * e.yaw_rad);
    }
    emit_value(c, "euler_digest", digest);
    emit_check(c, "euler321_round_trip", worst < 1e-12);
}

static void check_composition(ctx_t *c)
{
    sim_rng_t rng;
    double worst = 0.0;
    int i;
    int r;
    int k;

    sim_rng_seed(&rng, 103U);
    for (i = 0; i < 2000; i++) {
        adcs_quat_t qa = sim_rng_quat(&rng);
        adcs_quat_t qb = sim_rng_quat(&rng);
        adcs_mat3_t lhs = adcs_quat_to_dcm(adcs_quat_mul(qa, qb));
        adcs_mat3_t rhs = adcs_mat3_mul(adcs_quat_to_dcm(qa), adcs_quat_to_dcm(qb));
        for (r = 0; r < 3; r++) {
            for (k = 0; k < 3; k++) {
                worst = fmax(worst, fabs(lhs.m[r][k] - rhs.m[r][k]));
            }
        }
    }
    emit_check(c, "composition_is_matrix_product", worst < 1e-12);
}

static void check_propagation(ctx_t *c)
{
    sim_rng_t rng;
    adcs_quat_t q0;
    adcs_quat_t big;
    adcs_quat_t small;
    adcs_vec3_t w;
    int ok;
    int k;

    sim_rng_seed(&rng, 104U);
    q0 = sim_rng_quat(&rng);
    w = sim_rng_vec3(&rng, 0.5);
    small = q0;
    ok = (adcs_quat_propagate(q0, w, 100.0, &big) == ADCS_OK);
    for (k = 0; k < 10000; k++) {
        ok = ok && (adcs_quat_propagate(small, w, 0.01, &small) == ADCS_OK);
    }
    emit_value(c, "propagate_q1", small.q[0]);
    emit_value(c, "propagate_q4", small.q[3]);
    emit_check(c, "propagation_steps",
               ok && (adcs_quat_angle_between(small, big) < 1e-11) &&
                   (fabs(adcs_quat_norm(small) - 1.0) < 1e-12));
}

static void check_spd_inverse(ctx_t *c)
{
    sim_rng_t rng;
    double m[81];
    double a[81];
    double inv[81];
    double prod[81];
    double worst = 0.0;
    int ok;
    int i;

    sim_rng_seed(&rng, 105U);
    for (i = 0; i < 81; i++) {
        m[i] = sim_rng_range(&rng, -1.0, 1.0);
    }
    ok = (adcs_matn_mul_bt(m, m, 9U, 9U, 9U, a) == ADCS_OK);
    for (i = 0; i < 9; i++) {
        a[(i * 9) + i] += 9.0;
    }
    ok = ok && (adcs_matn_spd_inverse(a, 9U, inv) == ADCS_OK);
    ok = ok && (adcs_matn_mul(a, inv, 9U, 9U, 9U, prod) == ADCS_OK);
    for (i = 0; i < 81; i++) {
        worst = fmax(worst, fabs(prod[i] - (((i % 10) == 0) ? 1.0 : 0.0)));
    }
    emit_value(c, "spd_inverse_00", inv[0]);
    emit_value(c, "spd_inverse_47", inv[47]);
    emit_check(c, "spd_inverse_9x9", ok && (worst < 1e-13));
}

static void check_statuses(ctx_t *c)
{
    const double indefinite[4] = {1.0, 2.0, 2.0, 1.0};
    double out[4];
    adcs_quat_t q;
    adcs_mat3_t reflection = adcs_mat3_identity();
    int ok;

    reflection.m[2][2] = -1.0;
    ok = (adcs_quat_normalise(adcs_quat(0.0, 0.0, 0.0, 0.0), &q) == ADCS_ERR_DEGENERATE) &&
         (adcs_quat_normalise(adcs_quat(NAN, 0.0, 0.0, 1.0), &q) == ADCS_ERR_NANINF) &&
         (adcs_dcm_to_quat(reflection, &q) == ADCS_ERR_RANGE) &&
         (adcs_matn_cholesky(indefinite, 2U, out) == ADCS_ERR_SINGULAR) &&
         (adcs_matn_mul(indefinite, indefinite, 2U, 10U, 2U, out) == ADCS_ERR_RANGE) &&
         (adcs_vec3_normalise(adcs_vec3(INFINITY, 0.0, 0.0), NULL) == ADCS_ERR_NULL);
    emit_check(c, "error_statuses", ok);
}

static void check_time_frames(ctx_t *c)
{
    adcs_utc_t utc = {2024, 7, 2, 10, 30, 15.5};
    adcs_utc_t back;
    adcs_geodetic_t lab = {41.1055 * (ADCS_PI / 180.0), 29.0235 * (ADCS_PI / 180.0), 100.0};
    adcs_geodetic_t lab_back;
    adcs_vec3_t r_E;
    double jd = 0.0;
    double year = 0.0;
    int ok;

    ok = (adcs_time_jd_from_utc(&utc, &jd) == ADCS_OK) &&
         (adcs_time_utc_from_jd(jd, &back) == ADCS_OK) && (back.day == 2) && (back.minute == 30) &&
         (adcs_time_decimal_year(jd, &year) == ADCS_OK) &&
         (adcs_frames_geodetic_to_ecef(lab, &r_E) == ADCS_OK) &&
         (adcs_frames_ecef_to_geodetic(r_E, &lab_back) == ADCS_OK) &&
         (fabs(lab_back.alt_m - 100.0) < 1e-8) && (fabs(lab_back.lat_rad - lab.lat_rad) < 1e-15);
    emit_value(c, "jd_2024_07_02", jd);
    emit_value(c, "gmst_rad", adcs_time_gmst_rad(jd));
    emit_value(c, "lab_ecef_x_m", r_E.v[0]);
    emit_value(c, "lab_ecef_z_m", r_E.v[2]);
    emit_value(c, "gcrs_to_ecef_01", adcs_frames_A_E_GCRS(jd).m[0][1]);
    emit_check(c, "time_and_frames", ok);
}

static void check_igrf(ctx_t *c)
{
    /* within the OBC build's epochs (2020 on) */
    adcs_igrf_coeffs_t model;
    adcs_geodetic_t lab = {41.1055 * (ADCS_PI / 180.0), 29.0235 * (ADCS_PI / 180.0), 100.0};
    adcs_vec3_t b_lab;
    adcs_vec3_t b_pole;
    sim_rng_t rng;
    double digest = 0.0;
    int ok;
    int i;

    ok = (adcs_igrf_set_time(&model, 2024.5) == ADCS_OK) &&
         (adcs_igrf_geodetic(&model, lab, &b_lab) == ADCS_OK) &&
         (adcs_igrf_geocentric(&model, 6.4e6, 0.0, 1.0, &b_pole) == ADCS_OK) &&
         (fabs(adcs_vec3_norm(b_lab) - 48000.0) < 3000.0) &&
         (adcs_igrf_set_time(&model, (double)ADCS_IGRF_FIRST_EPOCH - 0.1) == ADCS_ERR_RANGE);
    sim_rng_seed(&rng, 106U);
    for (i = 0; (i < 200) && ok; i++) {
        adcs_geodetic_t p;
        adcs_vec3_t b;
        double year = sim_rng_range(&rng, 2020.0, 2030.0);
        p.lat_rad = sim_rng_range(&rng, -0.5 * ADCS_PI, 0.5 * ADCS_PI);
        p.lon_rad = sim_rng_range(&rng, -ADCS_PI, ADCS_PI);
        p.alt_m = sim_rng_range(&rng, -10e3, 1000e3);
        ok = (adcs_igrf_set_time(&model, year) == ADCS_OK) &&
             (adcs_igrf_geodetic(&model, p, &b) == ADCS_OK);
        digest += b.v[0] + (2.0 * b.v[1]) + (3.0 * b.v[2]);
    }
    emit_value(c, "igrf_lab_x_nT", b_lab.v[0]);
    emit_value(c, "igrf_lab_y_nT", b_lab.v[1]);
    emit_value(c, "igrf_lab_z_nT", b_lab.v[2]);
    emit_value(c, "igrf_pole_bphi_nT", b_pole.v[2]);
    emit_value(c, "igrf_digest", digest);
    emit_check(c, "igrf", ok);
}

static void check_sun(ctx_t *c)
{
    adcs_geodetic_t lab = {41.1055 * (ADCS_PI / 180.0), 29.0235 * (ADCS_PI / 180.0), 100.0};
    adcs_sun_site_t at_lab;
    adcs_vec3_t u;
    adcs_vec3_t u_E;
    double d = 0.0;
    bool shadow = true;
    int ok;

    ok = (adcs_sun_gcrs(2461021.5, &u, &d) == ADCS_OK) && (adcs_sun_ecef(2461021.5, &u_E) == ADCS_OK) &&
         (adcs_sun_site(2460482.0, lab, &at_lab) == ADCS_OK) && !at_lab.below_horizon &&
         (fabs(adcs_vec3_norm(u) - 1.0) < 1e-15) && (d > 0.98) && (d < 1.02) &&
         (adcs_sun_in_shadow(adcs_vec3(0.0, 0.0, 7e6), u, &shadow) == ADCS_OK);
    emit_value(c, "sun_gcrs_x", u.v[0]);
    emit_value(c, "sun_gcrs_z", u.v[2]);
    emit_value(c, "sun_dist_au", d);
    emit_value(c, "sun_ecef_y", u_E.v[1]);
    emit_value(c, "sun_lab_az_rad", at_lab.az_rad);
    emit_value(c, "sun_lab_el_rad", at_lab.el_rad);
    emit_check(c, "sun", ok);
}

/** A noisy direction: b plus sigma-scaled Gaussian noise (first order is enough here). */
static adcs_vec3_t noisy(sim_rng_t *rng, adcs_vec3_t b, double sigma)
{
    adcs_vec3_t n;

    n.v[0] = sigma * sim_rng_normal(rng);
    n.v[1] = sigma * sim_rng_normal(rng);
    n.v[2] = sigma * sim_rng_normal(rng);
    return adcs_vec3_add(b, n);
}

static void check_estimators(ctx_t *c)
{
    const adcs_vec3_t mag_n = adcs_vec3(24605.1, 2576.5, 41180.6);
    const adcs_vec3_t sun_n = adcs_vec3(-0.5, -0.4, -0.64);
    const double sig[2] = {0.01, 0.005};
    adcs_quat_t q = adcs_euler321_to_quat((adcs_euler321_t){0.5, 0.4, -1.2});
    adcs_vec3_t w = adcs_vec3(0.01, -0.005, 0.008);
    adcs_ekf_svd_t svd_f;
    adcs_ekf_conv_t conv_f;
    adcs_mekf_t mekf;
    adcs_biaskf_t bkf;
    adcs_wahba_result_t res;
    sim_rng_t rng;
    int ok;
    int k;

    sim_rng_seed(&rng, 107U);
    ok = (adcs_ekf_svd_init(&svd_f, NULL) == ADCS_OK) && (adcs_ekf_conv_init(&conv_f, NULL) == ADCS_OK) &&
         (adcs_mekf_init(&mekf, NULL) == ADCS_OK) && (adcs_biaskf_init(&bkf, NULL) == ADCS_OK);
    for (k = 0; (k < 30) && ok; k++) {
        adcs_mat3_t a = adcs_quat_to_dcm(q);
        adcs_vec3_t b[2];
        adcs_vec3_t r[2];
        adcs_vec3_t gyro = noisy(&rng, w, 1e-3);
        adcs_vec3_t acc;
        adcs_vec3_t m_b;
        adcs_ekf_used_t used;
        bool accepted;
        r[0] = mag_n;
        r[1] = sun_n;
        m_b = noisy(&rng, adcs_vec3_add(adcs_mat3_mul_vec(a, mag_n), adcs_vec3(2000.0, 3000.0, 1000.0)), 100.0);
        b[0] = noisy(&rng, adcs_mat3_mul_vec(a, mag_n), 0.01 * 48000.0);
        b[1] = noisy(&rng, adcs_mat3_mul_vec(a, sun_n), 0.005);
        acc = noisy(&rng, adcs_vec3_scale(adcs_mat3_mul_vec(a, adcs_vec3(0.0, 0.0, 1.0)), -9.80665), 0.01);
        ok = (adcs_wahba_solve(NULL, b, r, sig, 2U, &res) == ADCS_OK);
        if (ok && (k > 0)) {
            ok = (adcs_ekf_svd_predict(&svd_f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0) == ADCS_OK) &&
                 (adcs_ekf_conv_predict(&conv_f, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), 1.0) == ADCS_OK) &&
                 (adcs_mekf_predict(&mekf, gyro, 1.0) == ADCS_OK);
        } else if (ok) {
            ok = (adcs_mekf_start(&mekf, res.q_BN, res.P_B_rad2) == ADCS_OK);
        } else {
            /* reported below */
        }
        ok = ok && (adcs_ekf_svd_update(&svd_f, &res, &gyro, &used) == ADCS_OK) &&
             (adcs_ekf_conv_update(&conv_f, &acc, &gyro, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &used) ==
              ADCS_OK) &&
             (adcs_mekf_update_mag(&mekf, m_b, mag_n, &accepted) == ADCS_OK) &&
             (adcs_mekf_update_sun(&mekf, b[1], sun_n, &accepted) == ADCS_OK) &&
             (adcs_biaskf_update(&bkf, m_b, adcs_mat3_mul_vec(a, mag_n), 1.0) == ADCS_OK) &&
             (adcs_quat_propagate(q, w, 1.0, &q) == ADCS_OK);
    }
    emit_value(c, "wahba_q1", res.q_BN.q[0]);
    emit_value(c, "wahba_p00", res.P_B_rad2.m[0][0]);
    emit_value(c, "ekf_svd_yaw", svd_f.core.x[2]);
    emit_value(c, "ekf_svd_p11", svd_f.core.P[7]);
    emit_value(c, "ekf_conv_roll", conv_f.core.x[0]);
    emit_value(c, "mekf_q4", mekf.q_BN.q[3]);
    emit_value(c, "mekf_bias_mag_y", mekf.bias_mag_nT.v[1]);
    emit_value(c, "biaskf_bias_x", bkf.bias_B_nT.v[0]);
    emit_check(c, "estimators", ok && (adcs_quat_angle_between(mekf.q_BN, q) < 0.05) &&
                                     (fabs(bkf.bias_B_nT.v[0] - 2000.0) < 100.0));
}

/**
 * The recorded adcs_step() sequence (a maneuver with each estimator) replayed,
 * every compared output against the host's: |t - h| <= 1e-9 max(|h|, floor), the
 * floor 1 for the unit quaternion's four components (an element near zero has no
 * relative figure: 1e-9 of the unit is 2e-9 rad) and 1e-6 for the others.
 */
static void check_replay(ctx_t *c)
{
    static adcs_t adcs; /* 6 kB: not on the stack */
    double worst = 0.0;
    uint32_t worst_at = 0U; /* step * 100 + output index */
    uint32_t bad = 0U;
    int ok = (adcs_init(&adcs, NULL, NULL) == ADCS_OK);
    double last[REPLAY_OUT_DOUBLES];

    for (uint32_t k = 0U; (k < replay_count) && ok; k++) {
        adcs_input_t in;
        adcs_output_t out;
        replay_unpack(&replay_steps[k], &in);
        ok = (adcs_step(&adcs, &in, &out) == ADCS_OK);
        replay_out_values(&out, last);
        for (uint32_t j = 0U; j < REPLAY_OUT_DOUBLES; j++) {
            double h = replay_steps[k].out[j];
            double scale = fmax(fabs(h), ((j >= 3U) && (j <= 6U)) ? 1.0 : 1e-6); /* q_BN at 3..6 */
            double rel = fabs(last[j] - h) / scale;
            if (rel > worst) {
                worst = rel;
                worst_at = (k * 100U) + j;
            }
            if (!(rel <= 1e-9)) {
                bad++;
            }
        }
    }
    emit_value(c, "replay_steps", (double)replay_count);
    emit_value(c, "replay_last_q1", last[3]);
    emit_value(c, "replay_last_torque_x", last[0]);
    emit_info(c, "replay_worst_rel", worst);
    emit_info(c, "replay_worst_at", (double)worst_at);
    emit_check(c, "replay_matches_host_1e-9", ok && (bad == 0U) && (replay_count >= 600U));
}

int selfcheck_run(selfcheck_emit_t emit)
{
    ctx_t c;
    char line[LINE_MAX_CHARS];
    size_t pos = 0U;

    c.emit = emit;
    c.checks = 0;
    c.failed = 0;
    check_libm(&c);
    check_quat_dcm(&c);
    check_euler(&c);
    check_composition(&c);
    check_propagation(&c);
    check_spd_inverse(&c);
    check_statuses(&c);
    check_time_frames(&c);
    check_igrf(&c);
    check_sun(&c);
    check_estimators(&c);
    check_replay(&c);
    append(line, &pos, "selfcheck: ");
    utoa_append(line, &pos, (unsigned int)c.checks);
    append(line, &pos, " checks, ");
    utoa_append(line, &pos, (unsigned int)c.failed);
    append(line, &pos, " failed");
    emit(line);
    return c.failed;
}
