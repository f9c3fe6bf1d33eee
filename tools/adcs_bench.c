/**
 * @file adcs_bench.c
 * @brief adcs-bench: the cost of the library's hot functions. Host only.
 *
 * For each benchmark one line `NAME: N instructions/call, M ns/call`:
 * - instructions: counted by valgrind's callgrind (deterministic), the
 *   benchmark's loop run under `--toggle-collect` and the count divided by
 *   its calls; the loop's own few instructions per call are included. When
 *   valgrind is not installed the line says so.
 * - ns/call: wall-clock time of many calls on this machine (noisy; a
 *   benchmark, never a test).
 * Inputs are seeded and varied: a table of points and dates drawn before the
 * measured loop.
 *
 * Usage: adcs-bench [--iterations N]   all benchmarks
 *        adcs-bench --instructions      the instruction counts alone (no timed loop: the gate's check)
 *        adcs-bench --run NAME N        one loop of N calls (used under callgrind)
 * `make bench` runs it with glibc's libm and string functions pinned to their baseline x86-64 code
 * (GLIBC_TUNABLES, set in the Makefile), so that a count does not depend on the CPU's FMA or AVX.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, popen */

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "adcs/adcs.h"

#define N_INPUTS 1024U

typedef struct {
    adcs_geodetic_t site[N_INPUTS];
    double year[N_INPUTS];
    double jd[N_INPUTS];
    adcs_quat_t q[N_INPUTS];
    adcs_igrf_coeffs_t model;
    adcs_vec3_t mag_N;
    adcs_vec3_t sun_N;
    adcs_wahba_result_t svd;
    adcs_ekf_svd_t ekf_svd;
    adcs_ekf_conv_t ekf_conv;
    adcs_mekf_t mekf;
    adcs_biaskf_t biaskf;
    adcs_t adcs;
    adcs_input_t step_in;
} inputs_t;

static inputs_t in;
static volatile double sink;
static long failures; /* benchmarked calls that did not return ADCS_OK */

/** splitmix64 (the tests' generator), for the input table. */
static uint64_t next_u64(uint64_t *s)
{
    uint64_t z;

    *s += 0x9E3779B97F4A7C15ULL;
    z = *s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *s, double lo, double hi)
{
    return lo + ((hi - lo) * ((double)(next_u64(s) >> 11) * 0x1.0p-53));
}

static void make_inputs(void)
{
    uint64_t s = 20261212U;
    size_t i;

    for (i = 0U; i < N_INPUTS; i++) {
        in.site[i].lat_rad = uniform(&s, -0.5 * ADCS_PI, 0.5 * ADCS_PI);
        in.site[i].lon_rad = uniform(&s, -ADCS_PI, ADCS_PI);
        in.site[i].alt_m = uniform(&s, 0.0, 1000e3);
        in.year[i] = uniform(&s, 2000.0, 2030.0);
        in.jd[i] = uniform(&s, 2447892.5, 2473459.5); /* 1990..2060 */
    }
    (void)adcs_igrf_set_time(&in.model, 2026.0);
    for (i = 0U; i < N_INPUTS; i++) {
        adcs_quat_t q = adcs_quat(uniform(&s, -1.0, 1.0), uniform(&s, -1.0, 1.0), uniform(&s, -1.0, 1.0),
                                  uniform(&s, -1.0, 1.0));
        (void)adcs_quat_normalise(q, &in.q[i]);
    }
    /* the lab's field and a Sun 40 deg up, as in the tests */
    in.mag_N = adcs_vec3(24605.1, 2576.5, 41180.6);
    (void)adcs_vec3_normalise(adcs_vec3(-0.5, -0.4, -0.64), &in.sun_N);
    {
        adcs_vec3_t b[2];
        adcs_vec3_t r[2] = {in.mag_N, in.sun_N};
        double sig[2] = {0.01, 0.005};
        adcs_mat3_t a = adcs_quat_to_dcm(in.q[0]);
        adcs_vec3_t gyro = adcs_vec3(0.001, -0.002, 0.003);
        adcs_vec3_t acc = adcs_vec3(0.5, -0.3, -9.78);
        adcs_ekf_used_t used;
        b[0] = adcs_mat3_mul_vec(a, r[0]);
        b[1] = adcs_mat3_mul_vec(a, r[1]);
        (void)adcs_wahba_solve(NULL, b, r, sig, 2U, &in.svd);
        (void)adcs_ekf_svd_init(&in.ekf_svd, NULL);
        (void)adcs_ekf_svd_update(&in.ekf_svd, &in.svd, &gyro, &used);
        (void)adcs_ekf_conv_init(&in.ekf_conv, NULL);
        (void)adcs_ekf_conv_update(&in.ekf_conv, &acc, &gyro, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &used);
        (void)adcs_mekf_init(&in.mekf, NULL);
        (void)adcs_mekf_start(&in.mekf, in.svd.q_BN, in.svd.P_B_rad2);
        (void)adcs_biaskf_init(&in.biaskf, NULL);
    }
    /* the executive at the lab, level, at rest, the Sun up (2024-06-20 09:00 UTC), in POINT */
    {
        adcs_input_t *x = &in.step_in;
        adcs_output_t out;
        adcs_vec3_t sun = adcs_vec3(-0.33, 0.20, -0.92);
        (void)adcs_vec3_normalise(sun, &x->sun_B);
        (void)adcs_init(&in.adcs, NULL, NULL);
        x->t_s = (2460481.875 - ADCS_JD_J2000) * ADCS_SECONDS_PER_DAY;
        x->gyro_B_radps = adcs_vec3(1e-4, -2e-4, 1e-4);
        x->accel_B_mps2 = adcs_vec3(0.0, 0.0, -9.80665);
        x->mag_B_nT = in.mag_N;
        for (i = 0U; i < 3U; i++) {
            x->wheel_radps[i] = 52.36;
        }
        x->gyro_valid = x->accel_valid = x->mag_valid = x->sun_valid = x->wheel_valid = true;
        x->has_command = true;
        x->command.kind = ADCS_CMD_SET_MODE;
        x->command.mode = ADCS_MODE_POINT;
        for (i = 0U; i < 20U; i++) {
            x->t_s += 1.0;
            x->gyro_t_s = x->accel_t_s = x->mag_t_s = x->sun_t_s = x->wheel_t_s = x->t_s;
            (void)adcs_step(&in.adcs, x, &out);
            x->has_command = false;
        }
    }
}

/* ---- the measured loops: non-static so that callgrind can find them ---- */

void bench_igrf_cached(long n);
void bench_igrf_new_time(long n);
void bench_sun_gcrs(long n);
void bench_sun_site(long n);

void bench_igrf_cached(long n)
{
    adcs_vec3_t b;
    double acc = 0.0;
    long k;

    for (k = 0; k < n; k++) {
        (void)adcs_igrf_geodetic(&in.model, in.site[(size_t)k % N_INPUTS], &b);
        acc += b.v[0];
    }
    sink = acc;
}

void bench_igrf_new_time(long n)
{
    adcs_igrf_coeffs_t model;
    adcs_vec3_t b;
    double acc = 0.0;
    long k;

    for (k = 0; k < n; k++) {
        size_t i = (size_t)k % N_INPUTS;
        (void)adcs_igrf_set_time(&model, in.year[i]);
        (void)adcs_igrf_geodetic(&model, in.site[i], &b);
        acc += b.v[0];
    }
    sink = acc;
}

void bench_sun_gcrs(long n)
{
    adcs_vec3_t u;
    double d;
    double acc = 0.0;
    long k;

    for (k = 0; k < n; k++) {
        (void)adcs_sun_gcrs(in.jd[(size_t)k % N_INPUTS], &u, &d);
        acc += u.v[0];
    }
    sink = acc;
}

void bench_sun_site(long n)
{
    adcs_sun_site_t s;
    double acc = 0.0;
    long k;

    for (k = 0; k < n; k++) {
        size_t i = (size_t)k % N_INPUTS;
        (void)adcs_sun_site(in.jd[i], in.site[i], &s);
        acc += s.el_rad;
    }
    sink = acc;
}

void bench_wahba(long n);
void bench_ekf_svd_predict(long n);
void bench_ekf_svd_update(long n);
void bench_ekf_conv_predict(long n);
void bench_ekf_conv_update(long n);
void bench_mekf_predict(long n);
void bench_mekf_update(long n);
void bench_biaskf(long n);
void bench_adcs_step(long n);

/* Every call is an estimator step (time advances by the estimator period): the whole chain.
 * The site field is cached by day, so IGRF is not re-evaluated in these calls. */
void bench_adcs_step(long n)
{
    adcs_output_t out;
    long k;

    for (k = 0; k < n; k++) {
        adcs_input_t *x = &in.step_in;
        x->t_s += 1.0;
        x->gyro_t_s = x->accel_t_s = x->mag_t_s = x->sun_t_s = x->wheel_t_s = x->t_s;
        if (adcs_step(&in.adcs, x, &out) != ADCS_OK) {
            failures++;
        }
    }
    sink = out.wheel_torque_Nm[0];
}

void bench_wahba(long n)
{
    double sig[2] = {0.01, 0.005};
    adcs_wahba_result_t res;
    double acc = 0.0;
    long k;

    for (k = 0; k < n; k++) {
        adcs_mat3_t a = adcs_quat_to_dcm(in.q[(size_t)k % N_INPUTS]);
        adcs_vec3_t b[2];
        adcs_vec3_t r[2];
        r[0] = in.mag_N;
        r[1] = in.sun_N;
        b[0] = adcs_mat3_mul_vec(a, r[0]);
        b[1] = adcs_mat3_mul_vec(a, r[1]);
        (void)adcs_wahba_solve(NULL, b, r, sig, 2U, &res);
        acc += res.q_BN.q[0];
    }
    sink = acc;
}

/* The filter loops restart each call from the same started filter (a struct copy,
 * counted), so that every call does the full work and none fails. */

void bench_ekf_svd_predict(long n)
{
    adcs_ekf_svd_t f;
    long k;

    for (k = 0; k < n; k++) {
        f = in.ekf_svd;
        if (adcs_ekf_svd_predict(&f, adcs_vec3(1e-4, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.02), 1.0) != ADCS_OK) {
            failures++;
        }
    }
}

void bench_ekf_svd_update(long n)
{
    adcs_vec3_t gyro = adcs_vec3(0.001, -0.002, 0.003);
    adcs_ekf_used_t used;
    long k;

    adcs_ekf_svd_t f;

    for (k = 0; k < n; k++) {
        f = in.ekf_svd;
        if (adcs_ekf_svd_update(&f, &in.svd, &gyro, &used) != ADCS_OK) {
            failures++;
        }
    }
}

void bench_ekf_conv_predict(long n)
{
    adcs_ekf_conv_t f;
    long k;

    for (k = 0; k < n; k++) {
        f = in.ekf_conv;
        if (adcs_ekf_conv_predict(&f, adcs_vec3(1e-4, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.02), 1.0) != ADCS_OK) {
            failures++;
        }
    }
}

void bench_ekf_conv_update(long n)
{
    adcs_vec3_t gyro = adcs_vec3(0.001, -0.002, 0.003);
    adcs_vec3_t acc = adcs_vec3(0.5, -0.3, -9.78);
    adcs_ekf_used_t used;
    long k;

    adcs_ekf_conv_t f;

    for (k = 0; k < n; k++) {
        f = in.ekf_conv;
        if (adcs_ekf_conv_update(&f, &acc, &gyro, adcs_vec3(0.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.02), &used) !=
            ADCS_OK) {
            failures++;
        }
    }
}

void bench_mekf_predict(long n)
{
    adcs_mekf_t f;
    long k;

    for (k = 0; k < n; k++) {
        f = in.mekf;
        if (adcs_mekf_predict(&f, adcs_vec3(0.001, -0.002, 0.003), 1.0) != ADCS_OK) {
            failures++;
        }
    }
}

void bench_mekf_update(long n)
{
    adcs_mat3_t a = adcs_quat_to_dcm(in.svd.q_BN);
    adcs_vec3_t m_b = adcs_mat3_mul_vec(a, in.mag_N);
    adcs_vec3_t s_b = adcs_mat3_mul_vec(a, in.sun_N);
    adcs_mekf_t f;
    bool ok;
    long k;

    for (k = 0; k < n; k++) {
        f = in.mekf;
        if ((adcs_mekf_update_mag(&f, m_b, in.mag_N, &ok) != ADCS_OK) ||
            (adcs_mekf_update_sun(&f, s_b, in.sun_N, &ok) != ADCS_OK)) {
            failures++;
        }
    }
}

void bench_biaskf(long n)
{
    adcs_biaskf_t f;
    long k;

    for (k = 0; k < n; k++) {
        f = in.biaskf;
        if (adcs_biaskf_update(&f, adcs_vec3(26605.1, 5576.5, 42180.6), in.mag_N, 1.0) != ADCS_OK) {
            failures++;
        }
    }
}

typedef struct {
    const char *name;   /* as printed */
    const char *symbol; /* the loop function */
    void (*loop)(long n);
} bench_t;

static const bench_t BENCHES[] = {
    {"igrf_geodetic (cached time)", "bench_igrf_cached", bench_igrf_cached},
    {"igrf_geodetic (time update)", "bench_igrf_new_time", bench_igrf_new_time},
    {"sun_gcrs", "bench_sun_gcrs", bench_sun_gcrs},
    {"sun_site", "bench_sun_site", bench_sun_site},
    {"wahba_solve (2 vectors, SVD and covariance)", "bench_wahba", bench_wahba},
    {"ekf_svd_predict (RK4, 2 substeps)", "bench_ekf_svd_predict", bench_ekf_svd_predict},
    {"ekf_svd_update (attitude and gyro)", "bench_ekf_svd_update", bench_ekf_svd_update},
    {"ekf_conv_predict (RK4, 2 substeps)", "bench_ekf_conv_predict", bench_ekf_conv_predict},
    {"ekf_conv_update (accelerometer and gyro)", "bench_ekf_conv_update", bench_ekf_conv_update},
    {"mekf_predict", "bench_mekf_predict", bench_mekf_predict},
    {"mekf_update (magnetometer and Sun)", "bench_mekf_update", bench_mekf_update},
    {"biaskf_update", "bench_biaskf", bench_biaskf},
    {"adcs_step (estimator cycle, SVD-aided EKF, POINT)", "bench_adcs_step", bench_adcs_step},
};
#define N_BENCHES (sizeof(BENCHES) / sizeof(BENCHES[0]))

static double now_s(void)
{
    struct timespec t;

    (void)clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (1e-9 * (double)t.tv_nsec);
}

/** Instructions per call from callgrind, or -1 when valgrind cannot be run. */
static double callgrind_per_call(const char *self, const bench_t *b, long calls)
{
    char out[256];
    char cmd[1024];
    char line[256];
    double result = -1.0;
    FILE *f;

    (void)snprintf(out, sizeof(out), "/tmp/adcs-bench-%ld-%s.cg", (long)getpid(), b->symbol);
    (void)snprintf(cmd, sizeof(cmd),
                   "valgrind --tool=callgrind --callgrind-out-file=%s --toggle-collect=%s "
                   "%s --run %s %ld > /dev/null 2>&1",
                   out, b->symbol, self, b->symbol, calls);
    if (system(cmd) == 0) {
        f = fopen(out, "r");
        if (f != NULL) {
            while (fgets(line, sizeof(line), f) != NULL) {
                if (strncmp(line, "summary:", 8) == 0) {
                    result = strtod(line + 8, NULL) / (double)calls;
                }
            }
            (void)fclose(f);
        }
    }
    (void)remove(out);
    return result;
}

int main(int argc, char **argv)
{
    long iterations = 200000;
    int status = 0;
    size_t i;
    int have_valgrind;
    int timed = 1;

    make_inputs();
    if ((argc == 4) && (strcmp(argv[1], "--run") == 0)) {
        long n = strtol(argv[3], NULL, 10);
        for (i = 0U; i < N_BENCHES; i++) {
            if (strcmp(argv[2], BENCHES[i].symbol) == 0) {
                BENCHES[i].loop(n);
                return 0;
            }
        }
        (void)fprintf(stderr, "adcs-bench: no benchmark '%s'\n", argv[2]);
        return 2;
    }
    if ((argc == 3) && (strcmp(argv[1], "--iterations") == 0)) {
        iterations = strtol(argv[2], NULL, 10);
    } else if ((argc == 2) && (strcmp(argv[1], "--instructions") == 0)) {
        timed = 0;
    } else if (argc != 1) {
        (void)fprintf(stderr, "usage: adcs-bench [--iterations N]\n       adcs-bench --instructions\n"
                              "       adcs-bench --run NAME N\n");
        return 2;
    }
    if (iterations < 1) {
        iterations = 1;
    }
    have_valgrind = (system("valgrind --version > /dev/null 2>&1") == 0);
    if ((timed == 0) && (have_valgrind == 0)) {
        (void)fprintf(stderr, "adcs-bench: --instructions needs valgrind\n");
        return 1;
    }
    for (i = 0U; i < N_BENCHES; i++) {
        double t0;
        double ns = 0.0;
        failures = 0;
        if (timed != 0) {
            BENCHES[i].loop(iterations / 10); /* warm up */
            t0 = now_s();
            BENCHES[i].loop(iterations);
            ns = 1e9 * (now_s() - t0) / (double)iterations;
        } else {
            BENCHES[i].loop(16); /* every benchmark's calls still checked for failure */
        }
        if (failures > 0) {
            (void)fprintf(stderr, "adcs-bench: %s: %ld calls failed; its figures are not valid\n",
                          BENCHES[i].name, failures);
            status = 1;
        }
        if (have_valgrind) {
            double ir = callgrind_per_call(argv[0], &BENCHES[i], 4096);
            if ((ir >= 0.0) && (timed == 0)) {
                (void)printf("%s: %.0f instructions/call\n", BENCHES[i].name, ir);
            } else if (ir < 0.0) {
                (void)printf("%s: (callgrind failed) instructions/call, %.0f ns/call\n",
                             BENCHES[i].name, ns);
                status = 1;
            } else {
                (void)printf("%s: %.0f instructions/call, %.0f ns/call\n", BENCHES[i].name, ir, ns);
            }
        } else {
            (void)printf("%s: (no valgrind) instructions/call, %.0f ns/call\n", BENCHES[i].name, ns);
        }
    }
    return status;
}
