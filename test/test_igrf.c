/**
 * @file test_igrf.c
 * @brief Unit tests of adcs_igrf: the IAGA program's published test values,
 *        the field as the gradient of an independently computed potential,
 *        a hand-computed dipole, the poles, the time interpolation, the
 *        geodetic/geocentric/ECEF identities and every error status.
 */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "adcs/adcs_frames.h"
#include "adcs/adcs_igrf.h"
#include "adcs_igrf_table.h"
#include "sim_rng.h"

#ifndef ADCS_TEST_DATA
#define ADCS_TEST_DATA "test/data"
#endif

#define DEG (ADCS_PI / 180.0)

/* ---- the published test values (test/data/README.md) ---------------------- */

typedef struct {
    double year;
    double r_or_alt_km;
    double colat_deg;
    double lon_deg;
    double x_nT;
    double y_nT;
    double z_nT;
} ref_row_t;

static size_t load_rows(const char *name, ref_row_t *rows, size_t cap)
{
    char path[512];
    FILE *f;
    size_t n = 0U;
    double total;

    (void)snprintf(path, sizeof(path), "%s/%s", ADCS_TEST_DATA, name);
    f = fopen(path, "r");
    assert_non_null(f);
    while ((n < cap) && (fscanf(f, "%lf %lf %lf %lf %lf %lf %lf %lf", &rows[n].year,
                                &rows[n].r_or_alt_km, &rows[n].colat_deg, &rows[n].lon_deg,
                                &rows[n].x_nT, &rows[n].y_nT, &rows[n].z_nT, &total) == 8)) {
        n++;
    }
    (void)fclose(f);
    return n;
}

/** What igrf14syn does with a value it holds as a Fortran default real. */
static double sp(double x)
{
    return (double)(float)x;
}

/**
 * The coefficients as igrf14syn holds and interpolates them: every value a
 * single-precision literal, t = 0.2 (single) * (date - 1900).
 */
static void reference_coeffs(double date, adcs_igrf_coeffs_t *c)
{
    size_t k;

    assert_status(adcs_igrf_set_time(c, date), ADCS_OK); /* nmax, ready, year */
    if (date >= 2025.0) {
        for (k = 0U; k < ADCS_IGRF_NGH; k++) {
            double g = sp((double)adcs_igrf_main_cnT[ADCS_IGRF_N_EPOCHS - 1][k] / 100.0);
            double sv = sp((double)adcs_igrf_sv_cnT_per_yr[k] / 100.0);
            c->gh_nT[k] = g + ((date - 2025.0) * sv);
        }
    } else {
        double x = sp(0.2) * (date - 1900.0);
        double i = floor(x);
        double t = x - i;
        size_t e = (size_t)i - (size_t)((ADCS_IGRF_FIRST_EPOCH - 1900) / 5);
        for (k = 0U; k < ADCS_IGRF_NGH; k++) {
            double g0 = sp((double)adcs_igrf_main_cnT[e][k] / 100.0);
            double g1 = sp((double)adcs_igrf_main_cnT[e + 1U][k] / 100.0);
            c->gh_nT[k] = ((1.0 - t) * g0) + (t * g1);
        }
    }
}

static void test_published_geocentric_values(void **state)
{
    ref_row_t rows[128];
    size_t n = load_rows("igrf14_geocentric.txt", rows, 128U);
    size_t used = 0U;
    size_t i;
    double worst = 0.0;
    (void)state;
    assert_true(n >= 100U);
    for (i = 0U; i < n; i++) {
        adcs_igrf_coeffs_t c;
        adcs_vec3_t b;
        double date = sp(rows[i].year);
        /* igrf14syn: colat * 0.017453292 (single), ratio = 6371.2 (single) / r */
        double r_m = sp(rows[i].r_or_alt_km) * 1000.0 * (6371.2 / sp(6371.2));
        if (date > 2030.0) {
            continue; /* beyond the model: igrf14syn extrapolates */
        }
        reference_coeffs(date, &c);
        assert_status(adcs_igrf_geocentric(&c, r_m, sp(rows[i].colat_deg) * sp(0.017453292),
                                           sp(rows[i].lon_deg) * sp(0.017453292), &b),
                      ADCS_OK);
        assert_close(-b.v[1], rows[i].x_nT, 1e-4);
        assert_close(b.v[2], rows[i].y_nT, 1e-4);
        assert_close(-b.v[0], rows[i].z_nT, 1e-4);
        worst = fmax(worst, fabs(-b.v[0] - rows[i].z_nT));
        used++;
    }
    assert_true(used >= 95U);
    print_message("published geocentric values: %zu rows, largest |dZ| %.2g nT\n", used, worst);
}

static void test_published_geodetic_values(void **state)
{
    ref_row_t geo[128];
    ref_row_t gc[128];
    size_t n = load_rows("igrf14_geodetic.txt", geo, 128U);
    size_t m = load_rows("igrf14_geocentric.txt", gc, 128U);
    size_t i;
    double worst_exact = 0.0;
    (void)state;
    assert_int_equal(n, m);
    for (i = 0U; i < n; i++) {
        adcs_igrf_coeffs_t c;
        adcs_vec3_t b;
        adcs_geodetic_t site;
        adcs_vec3_t ned;
        double date = sp(geo[i].year);
        /* the row's height: the generator's h = r (single) - 6378.137 */
        double alt = sp(gc[i].r_or_alt_km) - 6378.137;
        double ct = cos(sp(geo[i].colat_deg) * sp(0.017453292));
        double st = sin(sp(geo[i].colat_deg) * sp(0.017453292));
        /* igrf14syn's geodetic -> geocentric, on its ellipsoid (README) */
        double a2 = sp(40680631.6);
        double b2 = 40408296.0;
        double one = a2 * st * st;
        double two = b2 * ct * ct;
        double three = one + two;
        double rho = sqrt(three);
        double r = sqrt((alt * (alt + (2.0 * rho))) + (((a2 * one) + (b2 * two)) / three));
        double cd = (alt + rho) / r;
        double sd = (((a2 - b2) / rho) * ct * st) / r;
        double ct_gc = (ct * cd) - (st * sd);
        double st_gc = (st * cd) + (ct * sd);
        assert_close(geo[i].colat_deg, gc[i].colat_deg, 0.0);
        if (date > 2030.0) {
            continue;
        }
        reference_coeffs(date, &c);
        assert_status(adcs_igrf_geocentric(&c, r * 1000.0 * (6371.2 / sp(6371.2)), atan2(st_gc, ct_gc),
                                           sp(geo[i].lon_deg) * sp(0.017453292), &b),
                      ADCS_OK);
        assert_close((-b.v[1] * cd) + (-b.v[0] * sd), geo[i].x_nT, 1e-4);
        assert_close(b.v[2], geo[i].y_nT, 1e-4);
        assert_close((-b.v[0] * cd) + (b.v[1] * sd), geo[i].z_nT, 1e-4);
        /* the library's own path (exact WGS-84, double inputs, exact coefficients)
         * differs from the Fortran's only through those single-precision quirks */
        assert_status(adcs_igrf_set_time(&c, date), ADCS_OK);
        site.lat_rad = (90.0 - geo[i].colat_deg) * DEG;
        site.lon_rad = geo[i].lon_deg * DEG;
        site.alt_m = alt * 1000.0;
        assert_status(adcs_igrf_geodetic(&c, site, &ned), ADCS_OK);
        worst_exact = fmax(worst_exact, fabs(ned.v[0] - geo[i].x_nT));
        worst_exact = fmax(worst_exact, fabs(ned.v[1] - geo[i].y_nT));
        worst_exact = fmax(worst_exact, fabs(ned.v[2] - geo[i].z_nT));
    }
    print_message("exact WGS-84 path vs igrf14syn: largest difference %.3g nT\n", worst_exact);
    assert_true(worst_exact < 0.05);
}

/* ---- an independent potential, and B = -grad V by finite differences ------------ */

/** Schmidt semi-normalised P(n,m)(x) from the unnormalised recursion and factorials. */
static double schmidt_p(int n, int m, double x)
{
    double s = sqrt(1.0 - (x * x));
    double pmm = 1.0;
    double p0;
    double p1;
    double norm = 1.0;
    int k;

    for (k = 1; k <= m; k++) {
        pmm *= (double)((2 * k) - 1) * s; /* (2m-1)!! s^m */
    }
    p0 = pmm;
    if (n > m) {
        p1 = x * (double)((2 * m) + 1) * pmm;
        for (k = m + 2; k <= n; k++) {
            double p2 = (((double)((2 * k) - 1) * x * p1) - ((double)(k + m - 1) * p0)) / (double)(k - m);
            p0 = p1;
            p1 = p2;
        }
        p0 = p1;
    }
    if (m > 0) {
        /* sqrt(2 (n-m)! / (n+m)!) */
        for (k = n - m + 1; k <= n + m; k++) {
            norm /= (double)k;
        }
        norm = sqrt(2.0 * norm);
    }
    return norm * p0;
}

static double potential(const adcs_igrf_coeffs_t *c, double r_m, double theta, double phi)
{
    const double a = ADCS_IGRF_RADIUS_M;
    double v = 0.0;
    int n;
    int m;

    for (n = 1; n <= c->nmax; n++) {
        double ar = pow(a / r_m, (double)(n + 1));
        for (m = 0; m <= n; m++) {
            size_t ig = (size_t)((n * n) - 1) + (size_t)((m > 0) ? ((2 * m) - 1) : 0);
            double g = c->gh_nT[ig];
            double h = (m > 0) ? c->gh_nT[ig + 1U] : 0.0;
            v += a * ar * ((g * cos(m * phi)) + (h * sin(m * phi))) * schmidt_p(n, m, cos(theta));
        }
    }
    return v;
}

static void test_field_is_minus_gradient_of_potential(void **state)
{
    sim_rng_t rng;
    adcs_igrf_coeffs_t c;
    unsigned int i;
    double worst = 0.0;
    (void)state;
    sim_rng_seed(&rng, 31U);
    for (i = 0U; i < 200U; i++) {
        double year = sim_rng_range(&rng, 1900.0, 2030.0);
        double r = sim_rng_range(&rng, 6.36e6, 1.6e7);
        double th = sim_rng_range(&rng, 0.1, ADCS_PI - 0.1);
        double ph = sim_rng_range(&rng, -ADCS_PI, ADCS_PI);
        const double hr = 10.0;  /* [m] */
        const double ht = 1e-6; /* [rad] */
        adcs_vec3_t b;
        double br;
        double bt;
        double bp;
        assert_status(adcs_igrf_set_time(&c, year), ADCS_OK);
        assert_status(adcs_igrf_geocentric(&c, r, th, ph, &b), ADCS_OK);
        br = -(potential(&c, r + hr, th, ph) - potential(&c, r - hr, th, ph)) / (2.0 * hr);
        bt = -(potential(&c, r, th + ht, ph) - potential(&c, r, th - ht, ph)) / (2.0 * ht * r);
        bp = -(potential(&c, r, th, ph + ht) - potential(&c, r, th, ph - ht)) / (2.0 * ht * r * sin(th));
        /* difference error ~1e-5 nT (rounding of V ~ 3e11 nT m over the step) */
        assert_close(b.v[0], br, 2e-4);
        assert_close(b.v[1], bt, 2e-4);
        assert_close(b.v[2], bp, 2e-4);
        worst = fmax(worst, fmax(fabs(b.v[0] - br), fmax(fabs(b.v[1] - bt), fabs(b.v[2] - bp))));
    }
    print_message("field vs -grad V: largest difference %.2g nT\n", worst);
}

/* ---- a hand-computed dipole and the poles -------------------------------------- */

static void test_dipole_by_hand(void **state)
{
    adcs_igrf_coeffs_t c;
    adcs_vec3_t b;
    const double a = ADCS_IGRF_RADIUS_M;
    const double r = 2.0 * a; /* (a/r)^3 = 1/8 */
    (void)state;
    assert_status(adcs_igrf_set_time(&c, 2020.0), ADCS_OK);
    (void)memset(c.gh_nT, 0, sizeof(c.gh_nT));
    /* axial dipole g10 = -30000 nT: B_r = 2 (a/r)^3 g10 cos(theta), B_theta = (a/r)^3 g10 sin(theta) */
    c.gh_nT[0] = -30000.0;
    assert_status(adcs_igrf_geocentric(&c, r, 60.0 * DEG, 1.0, &b), ADCS_OK);
    assert_vec3_close(b, adcs_vec3(2.0 * (-30000.0 / 8.0) * 0.5, (-30000.0 / 8.0) * sqrt(0.75), 0.0), 1e-10);
    /* at the north pole the axial dipole is vertical: Z = -B_r = -2 g10 (a/r)^3 */
    assert_status(adcs_igrf_geocentric(&c, r, 0.0, 0.3, &b), ADCS_OK);
    assert_vec3_close(b, adcs_vec3(-7500.0, 0.0, 0.0), 1e-10);
    /* equatorial dipole g11 = 2000, h11 = -1000 nT:
     * B_r = 2 (a/r)^3 (g11 cos phi + h11 sin phi) sin theta,
     * B_theta = -(a/r)^3 (g11 cos phi + h11 sin phi) cos theta,
     * B_phi = (a/r)^3 (g11 sin phi - h11 cos phi) */
    c.gh_nT[0] = 0.0;
    c.gh_nT[1] = 2000.0;
    c.gh_nT[2] = -1000.0;
    assert_status(adcs_igrf_geocentric(&c, r, 30.0 * DEG, 45.0 * DEG, &b), ADCS_OK);
    {
        double k = 1.0 / 8.0;
        double s = sqrt(0.5);
        assert_vec3_close(b, adcs_vec3(2.0 * k * (1000.0 * s) * 0.5, -k * (1000.0 * s) * sqrt(0.75),
                                       k * (3000.0 * s)),
                          1e-10);
    }
    /* at the pole (theta = 0 exactly) the limit: B_phi = (a/r)^3 (g11 sin phi - h11 cos phi) */
    assert_status(adcs_igrf_geocentric(&c, r, 0.0, 45.0 * DEG, &b), ADCS_OK);
    assert_vec3_close(b, adcs_vec3(0.0, -(1000.0 * sqrt(0.5)) / 8.0, (3000.0 * sqrt(0.5)) / 8.0), 1e-10);
}

static void test_poles_are_the_limit(void **state)
{
    adcs_igrf_coeffs_t c;
    unsigned int k;
    (void)state;
    assert_status(adcs_igrf_set_time(&c, 2026.0), ADCS_OK);
    for (k = 0U; k < 2U; k++) {
        double th0 = (k == 0U) ? 0.0 : ADCS_PI;
        double sgn = (k == 0U) ? 1.0 : -1.0;
        adcs_vec3_t at;
        adcs_vec3_t near;
        adcs_geodetic_t site;
        adcs_vec3_t ned_pole;
        adcs_vec3_t ned_near;
        assert_status(adcs_igrf_geocentric(&c, 6.5e6, th0, 0.7, &at), ADCS_OK);
        assert_status(adcs_igrf_geocentric(&c, 6.5e6, th0 + (sgn * 1e-9), 0.7, &near), ADCS_OK);
        assert_true(adcs_vec3_isfinite(at));
        /* 1e-9 rad is 6.5 mm: the field changes by less than 1e-3 nT */
        assert_vec3_close(at, near, 1e-3);
        /* and geodetic latitude exactly +-90 deg, no clamping */
        site.lat_rad = sgn * 0.5 * ADCS_PI;
        site.lon_rad = 0.7;
        site.alt_m = 0.0;
        assert_status(adcs_igrf_geodetic(&c, site, &ned_pole), ADCS_OK);
        site.lat_rad = sgn * ((0.5 * ADCS_PI) - 1e-9);
        assert_status(adcs_igrf_geodetic(&c, site, &ned_near), ADCS_OK);
        assert_vec3_close(ned_pole, ned_near, 1e-3);
    }
}

/* ---- time ------------------------------------------------------------------------ */

static void test_time_interpolation(void **state)
{
    adcs_igrf_coeffs_t c;
    adcs_igrf_coeffs_t c0;
    adcs_igrf_coeffs_t c1;
    size_t k;
    (void)state;
    /* g(1,0) at the epochs, from the file: 2020.0 -29403.41, 2025.0 -29350.0, SV 12.6/yr */
    assert_status(adcs_igrf_set_time(&c, 2020.0), ADCS_OK);
    assert_close(c.gh_nT[0], -29403.41, 1e-9);
    assert_status(adcs_igrf_set_time(&c, 2025.0), ADCS_OK);
    assert_close(c.gh_nT[0], -29350.0, 1e-9);
    assert_status(adcs_igrf_set_time(&c, 2030.0), ADCS_OK);
    assert_close(c.gh_nT[0], -29350.0 + (5.0 * 12.6), 1e-9);
    assert_status(adcs_igrf_set_time(&c, 1900.0), ADCS_OK);
    assert_close(c.gh_nT[0], -31543.0, 1e-9);
    assert_int_equal(c.nmax, 10);
    assert_status(adcs_igrf_set_time(&c, 2000.0), ADCS_OK);
    assert_int_equal(c.nmax, 13);
    /* linear in decimal year: the middle of an interval is the mean of its ends */
    assert_status(adcs_igrf_set_time(&c0, 1985.0), ADCS_OK);
    assert_status(adcs_igrf_set_time(&c1, 1990.0), ADCS_OK);
    assert_status(adcs_igrf_set_time(&c, 1987.5), ADCS_OK);
    for (k = 0U; k < ADCS_IGRF_NGH; k++) {
        assert_close(c.gh_nT[k], 0.5 * (c0.gh_nT[k] + c1.gh_nT[k]), 1e-9);
    }
    /* 1995..2000 blends the degree-10 model into degree 13: h(13,13) at 1997.5 */
    assert_status(adcs_igrf_set_time(&c, 1997.5), ADCS_OK);
    assert_close(c.gh_nT[194], 0.5 * -0.9, 1e-12);
    /* continuous at 2025.0 from below */
    assert_status(adcs_igrf_set_time(&c0, 2025.0 - 1e-9), ADCS_OK);
    assert_status(adcs_igrf_set_time(&c1, 2025.0), ADCS_OK);
    for (k = 0U; k < ADCS_IGRF_NGH; k++) {
        assert_close(c0.gh_nT[k], c1.gh_nT[k], 1e-7);
    }
}

/* ---- identities between the three entry points -------------------------------- */

static void test_geodetic_geocentric_ecef_agree(void **state)
{
    sim_rng_t rng;
    adcs_igrf_coeffs_t c;
    unsigned int i;
    (void)state;
    sim_rng_seed(&rng, 32U);
    assert_status(adcs_igrf_set_time(&c, 2024.3), ADCS_OK);
    for (i = 0U; i < 2000U; i++) {
        adcs_geodetic_t site;
        adcs_vec3_t r_E;
        adcs_vec3_t ned;
        adcs_vec3_t rtp;
        adcs_vec3_t b_E;
        double rho;
        double colat;
        site.lat_rad = asin(sim_rng_range(&rng, -1.0, 1.0));
        site.lon_rad = sim_rng_range(&rng, -ADCS_PI, ADCS_PI);
        site.alt_m = sim_rng_range(&rng, -10e3, 10000e3);
        assert_status(adcs_igrf_geodetic(&c, site, &ned), ADCS_OK);
        assert_status(adcs_frames_geodetic_to_ecef(site, &r_E), ADCS_OK);
        rho = hypot(r_E.v[0], r_E.v[1]);
        colat = atan2(rho, r_E.v[2]);
        assert_status(adcs_igrf_geocentric(&c, adcs_vec3_norm(r_E), colat, site.lon_rad, &rtp), ADCS_OK);
        assert_vec3_close(ned, adcs_frames_rtp_to_ned(rtp, site.lat_rad, colat), 1e-8);
        /* ECEF components rotate into the same NED vector */
        assert_status(adcs_igrf_ecef(&c, r_E, &b_E), ADCS_OK);
        assert_vec3_close(adcs_mat3_mul_vec(adcs_frames_A_NED_E(site.lat_rad, site.lon_rad), b_E), ned, 1e-8);
    }
}

static void test_lab_site_field(void **state)
{
    /* Istanbul Technical University, 41.1055 N 29.0235 E, 100 m, mid-2024:
     * a mid-latitude field of about 48,000 nT, dipping about 59 deg, declination about +6 deg */
    adcs_igrf_coeffs_t c;
    adcs_geodetic_t site;
    adcs_vec3_t b;
    double f;
    (void)state;
    site.lat_rad = 41.1055 * DEG;
    site.lon_rad = 29.0235 * DEG;
    site.alt_m = 100.0;
    assert_status(adcs_igrf_set_time(&c, 2024.5), ADCS_OK);
    assert_status(adcs_igrf_geodetic(&c, site, &b), ADCS_OK);
    f = adcs_vec3_norm(b);
    assert_true((f > 45000.0) && (f < 51000.0));
    assert_true((atan2(b.v[2], hypot(b.v[0], b.v[1])) / DEG > 54.0) &&
                (atan2(b.v[2], hypot(b.v[0], b.v[1])) / DEG < 60.0));
    assert_true((atan2(b.v[1], b.v[0]) / DEG > 4.0) && (atan2(b.v[1], b.v[0]) / DEG < 8.0));
}

static void test_geodetic_at_is_set_time_then_geodetic(void **state)
{
    adcs_igrf_coeffs_t c;
    adcs_geodetic_t site = {41.1055 * DEG, 29.0235 * DEG, 100.0};
    adcs_vec3_t a;
    adcs_vec3_t b = adcs_vec3(7.0, 7.0, 7.0);
    (void)state;
    assert_status(adcs_igrf_set_time(&c, 2024.5), ADCS_OK);
    assert_status(adcs_igrf_geodetic(&c, site, &a), ADCS_OK);
    assert_status(adcs_igrf_geodetic_at(2024.5, site, &b), ADCS_OK);
    assert_vec3_close(b, a, 0.0);
    b = adcs_vec3(7.0, 7.0, 7.0);
    assert_status(adcs_igrf_geodetic_at(2031.0, site, &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_geodetic_at(2024.5, site, NULL), ADCS_ERR_NULL);
    assert_vec3_close(b, adcs_vec3(7.0, 7.0, 7.0), 0.0);
}

static void test_igrf_errors(void **state)
{
    adcs_igrf_coeffs_t c;
    adcs_igrf_coeffs_t fresh;
    adcs_vec3_t b = adcs_vec3(7.0, 7.0, 7.0);
    adcs_geodetic_t site;
    (void)state;
    (void)memset(&fresh, 0, sizeof(fresh));
    site.lat_rad = 0.0;
    site.lon_rad = 0.0;
    site.alt_m = 0.0;
    assert_status(adcs_igrf_set_time(&c, 2026.0), ADCS_OK);
    assert_status(adcs_igrf_set_time(&fresh, 1899.999), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_set_time(&fresh, 2030.001), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_set_time(&fresh, NAN), ADCS_ERR_NANINF);
    assert_status(adcs_igrf_set_time(NULL, 2026.0), ADCS_ERR_NULL);
    assert_false(fresh.ready);
    assert_status(adcs_igrf_geodetic(&fresh, site, &b), ADCS_ERR_NOT_INIT);
    assert_status(adcs_igrf_geocentric(&fresh, 7e6, 1.0, 1.0, &b), ADCS_ERR_NOT_INIT);
    assert_status(adcs_igrf_ecef(&fresh, adcs_vec3(7e6, 0.0, 0.0), &b), ADCS_ERR_NOT_INIT);
    assert_status(adcs_igrf_geodetic(&c, site, NULL), ADCS_ERR_NULL);
    assert_status(adcs_igrf_geodetic(NULL, site, &b), ADCS_ERR_NULL);
    site.lat_rad = (0.5 * ADCS_PI) + 1e-12;
    assert_status(adcs_igrf_geodetic(&c, site, &b), ADCS_ERR_RANGE);
    site.lat_rad = 0.0;
    site.alt_m = -10.001e3;
    assert_status(adcs_igrf_geodetic(&c, site, &b), ADCS_ERR_RANGE);
    site.alt_m = 10000.001e3;
    assert_status(adcs_igrf_geodetic(&c, site, &b), ADCS_ERR_RANGE);
    site.alt_m = NAN;
    assert_status(adcs_igrf_geodetic(&c, site, &b), ADCS_ERR_NANINF);
    site.alt_m = 0.0;
    site.lon_rad = INFINITY;
    assert_status(adcs_igrf_geodetic(&c, site, &b), ADCS_ERR_NANINF);
    assert_status(adcs_igrf_geocentric(&c, 6.3e6, 1.0, 1.0, &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_geocentric(&c, 1.7e7, 1.0, 1.0, &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_geocentric(&c, 7e6, -1e-12, 1.0, &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_geocentric(&c, 7e6, ADCS_PI + 1e-12, 1.0, &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_geocentric(&c, 7e6, 1.0, NAN, &b), ADCS_ERR_NANINF);
    assert_status(adcs_igrf_ecef(&c, adcs_vec3(1e6, 0.0, 0.0), &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_ecef(&c, adcs_vec3(7e6, NAN, 0.0), &b), ADCS_ERR_NANINF);
    assert_vec3_close(b, adcs_vec3(7.0, 7.0, 7.0), 0.0);
    /* the ECEF entry point on the polar axis */
    assert_status(adcs_igrf_ecef(&c, adcs_vec3(0.0, 0.0, 6.4e6), &b), ADCS_OK);
    assert_true(adcs_vec3_isfinite(b));
}

/* each number of the geocentric and ECEF syntheses non-finite, or out of the model's shell
 * (6,346,752 m to 16,378,137 m from the centre), alone: refused with its status */
static void test_each_bad_argument_refused(void **state)
{
    static adcs_igrf_coeffs_t c;
    adcs_vec3_t b;
    (void)state;

    assert_status(adcs_igrf_set_time(&c, 2025.0), ADCS_OK);
    assert_status(adcs_igrf_geocentric(&c, NAN, 1.0, 0.5, &b), ADCS_ERR_NANINF);
    assert_status(adcs_igrf_geocentric(&c, 6.4e6, INFINITY, 0.5, &b), ADCS_ERR_NANINF);
    assert_status(adcs_igrf_geocentric(&c, 6.4e6, 1.0, NAN, &b), ADCS_ERR_NANINF);
    assert_status(adcs_igrf_ecef(&c, adcs_vec3(6.0e6, 0.0, 0.0), &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_ecef(&c, adcs_vec3(0.0, 0.0, 1.7e7), &b), ADCS_ERR_RANGE);
    assert_status(adcs_igrf_ecef(&c, adcs_vec3(0.0, 0.0, 6.4e6), &b), ADCS_OK); /* on the polar axis */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_bad_argument_refused),
        cmocka_unit_test(test_published_geocentric_values),
        cmocka_unit_test(test_published_geodetic_values),
        cmocka_unit_test(test_field_is_minus_gradient_of_potential),
        cmocka_unit_test(test_dipole_by_hand),
        cmocka_unit_test(test_poles_are_the_limit),
        cmocka_unit_test(test_time_interpolation),
        cmocka_unit_test(test_geodetic_geocentric_ecef_agree),
        cmocka_unit_test(test_lab_site_field),
        cmocka_unit_test(test_geodetic_at_is_set_time_then_geodetic),
        cmocka_unit_test(test_igrf_errors),
    };

    return cmocka_run_group_tests_name("igrf", tests, NULL, NULL);
}
