/**
 * @file test_sun.c
 * @brief Unit tests of adcs_sun: published positions, the seasons at the lab
 *        site, ECEF/GCRS consistency, the cylindrical shadow, error statuses.
 */
#include "test_util.h"

#include <math.h>

#include "adcs/adcs_frames.h"
#include "adcs/adcs_sun.h"
#include "adcs/adcs_time.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

static adcs_geodetic_t lab_site(void)
{
    /* Istanbul Technical University (doc/paper.md) */
    adcs_geodetic_t s;

    s.lat_rad = 41.1055 * DEG;
    s.lon_rad = 29.0235 * DEG;
    s.alt_m = 100.0;
    return s;
}

static double jd_of(int32_t y, int32_t mo, int32_t d, int32_t h, int32_t mi)
{
    adcs_utc_t u;
    double jd = 0.0;

    u.year = y;
    u.month = mo;
    u.day = d;
    u.hour = h;
    u.minute = mi;
    u.second = 0.0;
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_OK);
    return jd;
}

static adcs_vec3_t mod_au(double jd)
{
    adcs_vec3_t u;
    double d;

    assert_status(adcs_sun_gcrs(jd, &u, &d), ADCS_OK);
    return adcs_vec3_scale(adcs_mat3_mul_vec(adcs_frames_A_MOD_GCRS(jd), u), d);
}

static void test_vallado_example_5_1(void **state)
{
    /* Vallado (4th ed.), example 5-1, 2 April 2006 0h UT1, the same algorithm:
     * r = (0.9771945, 0.1924424, 0.0834308) AU in the mean equator of date.
     * The example carries about 7 digits; 2e-6 AU is 0.0001 deg. */
    adcs_vec3_t r = mod_au(2453827.5);
    adcs_vec3_t d = adcs_vec3_sub(r, adcs_vec3(0.9771945, 0.1924424, 0.0834308));
    (void)state;
    print_message("vallado 5-1: largest component difference %.2g AU\n",
                  fmax(fabs(d.v[0]), fmax(fabs(d.v[1]), fabs(d.v[2]))));
    assert_vec3_close(r, adcs_vec3(0.9771945, 0.1924424, 0.0834308), 2e-6);
}

static void test_meeus_example_25(void **state)
{
    /* Meeus, Astronomical Algorithms (2nd ed.), example 25.b, 1992 October 13.0 TD,
     * from VSOP87: apparent longitude 199 deg 54' 21.818" (nutation +15.9" included),
     * R = 0.99760775 AU. The formula here has no nutation: 0.006 deg holds both. */
    double jd = 2448908.5;
    adcs_vec3_t r = mod_au(jd);
    double t = (jd - ADCS_JD_J2000) / 36525.0;
    double eps = (23.439291 - (0.0130042 * t)) * DEG;
    double y_ecl = (r.v[1] * cos(eps)) + (r.v[2] * sin(eps));
    double lambda_deg = (atan2(y_ecl, r.v[0]) / DEG) + 360.0;
    (void)state;
    double dlambda_deg = lambda_deg - (199.0 + (54.0 / 60.0) + (21.818 / 3600.0));
    double dr_au = adcs_vec3_norm(r) - 0.99760775;
    print_message("meeus 25.b: longitude %.2g deg from the published apparent one, distance %.2g AU from VSOP87\n",
                  fabs(dlambda_deg), fabs(dr_au));
    /* the published longitude includes nutation (+15.9" = 0.0044 deg), the formula does not:
     * the formula's own error is what is left, 0.0027 deg, within 0.001 deg of it either way */
    assert_close(dlambda_deg, -0.0027, 0.001);
    assert_close(dr_au, 0.0, 1e-4);
    /* and the Sun stays on the ecliptic of date */
    assert_close((-r.v[1] * sin(eps)) + (r.v[2] * cos(eps)), 0.0, 1e-15);
}

static void test_gcrs_is_mod_at_j2000_and_drifts_after(void **state)
{
    adcs_vec3_t u;
    adcs_vec3_t m;
    double d;
    double jd = jd_of(2060, 6, 1, 0, 0);
    (void)state;
    assert_status(adcs_sun_gcrs(ADCS_JD_J2000, &u, &d), ADCS_OK);
    assert_vec3_close(u, adcs_vec3_scale(mod_au(ADCS_JD_J2000), 1.0 / d), 1e-16);
    /* by 2060 the mean-of-date direction is 0.8 deg from the J2000 one (doc/paper.md) */
    assert_status(adcs_sun_gcrs(jd, &u, &d), ADCS_OK);
    m = adcs_vec3_scale(mod_au(jd), 1.0 / d);
    assert_true(acos(adcs_vec3_dot(u, m)) / DEG > 0.5);
    assert_true(acos(adcs_vec3_dot(u, m)) / DEG < 0.9);
    assert_close(adcs_vec3_norm(u), 1.0, 1e-15);
    /* over the whole of 2060, daily: the largest angle (doc/paper.md's "up to") */
    {
        double worst = 0.0;
        double jd0 = jd_of(2060, 1, 1, 0, 0);
        for (int k = 0; k < 366; k++) {
            assert_status(adcs_sun_gcrs(jd0 + (double)k, &u, &d), ADCS_OK);
            m = adcs_vec3_scale(mod_au(jd0 + (double)k), 1.0 / d);
            worst = fmax(worst, acos(fmin(1.0, adcs_vec3_dot(u, m))) / DEG);
        }
        print_message("2060: mean of date against GCRS up to %.3f deg\n", worst);
        assert_true((worst > 0.8) && (worst < 0.9));
    }
}

static void test_seasons_at_the_lab(void **state)
{
    /* June solstice 2024 (20 June 20:51 UTC, declination +23.44 deg): the highest
     * Sun of 20 June stands 90 - 41.1055 + 23.44 = 72.33 deg high, due south */
    adcs_sun_site_t sun;
    double best_el = -1.0;
    double best_az = 0.0;
    double jd0 = jd_of(2024, 6, 20, 9, 30);
    int k;
    (void)state;
    for (k = 0; k <= 60; k++) {
        assert_status(adcs_sun_site(jd0 + ((double)k / 1440.0), lab_site(), &sun), ADCS_OK);
        if (sun.el_rad > best_el) {
            best_el = sun.el_rad;
            best_az = sun.az_rad;
        }
    }
    assert_close(best_el / DEG, 90.0 - 41.1055 + 23.44, 0.03);
    assert_close(best_az / DEG, 180.0, 1.0);
    assert_false(sun.below_horizon);
    /* at local midnight it is far below the horizon */
    assert_status(adcs_sun_site(jd_of(2024, 6, 20, 22, 4), lab_site(), &sun), ADCS_OK);
    assert_true(sun.below_horizon);
    assert_true(sun.el_rad / DEG < -20.0);
    assert_close(adcs_vec3_norm(sun.u_NED), 1.0, 1e-15);
    /* March equinox 2024 (20 March 03:06 UTC): declination 0 to within nutation */
    {
        adcs_vec3_t r = mod_au(jd_of(2024, 3, 20, 3, 6));
        assert_close(asin(r.v[2] / adcs_vec3_norm(r)) / DEG, 0.0, 0.01);
        assert_true(r.v[0] > 0.99); /* the Sun is at the equinox point, +x */
    }
}

static void test_distance_perihelion_aphelion(void **state)
{
    /* 2024 perihelion 3 January 00:39 UTC 0.983307 AU; aphelion 5 July 05:06 UTC 1.016725 AU */
    (void)state;
    assert_close(adcs_vec3_norm(mod_au(jd_of(2024, 1, 3, 0, 39))), 0.983307, 1e-4);
    assert_close(adcs_vec3_norm(mod_au(jd_of(2024, 7, 5, 5, 6))), 1.016725, 1e-4);
}

static void test_ecef_agrees_with_gcrs(void **state)
{
    double jd = jd_of(2026, 12, 12, 18, 0);
    adcs_vec3_t u;
    adcs_vec3_t u_E;
    double d;
    (void)state;
    assert_status(adcs_sun_gcrs(jd, &u, &d), ADCS_OK);
    assert_status(adcs_sun_ecef(jd, &u_E), ADCS_OK);
    assert_vec3_close(u_E, adcs_mat3_mul_vec(adcs_frames_A_E_GCRS(jd), u), 1e-14);
}

static void test_shadow(void **state)
{
    adcs_vec3_t u = adcs_vec3(0.0, 1.0, 0.0);
    bool shadow = false;
    (void)state;
    assert_status(adcs_sun_in_shadow(adcs_vec3(0.0, -7.0e6, 0.0), u, &shadow), ADCS_OK);
    assert_true(shadow);
    assert_status(adcs_sun_in_shadow(adcs_vec3(0.0, 7.0e6, 0.0), u, &shadow), ADCS_OK);
    assert_false(shadow);
    /* behind the Earth but off the cylinder */
    assert_status(adcs_sun_in_shadow(adcs_vec3(6.4e6, -1.0e6, 0.0), u, &shadow), ADCS_OK);
    assert_false(shadow);
    assert_status(adcs_sun_in_shadow(adcs_vec3(6.3e6, -1.0e6, 0.0), u, &shadow), ADCS_OK);
    assert_true(shadow);
    /* a Sun vector of any length */
    assert_status(adcs_sun_in_shadow(adcs_vec3(0.0, -7.0e6, 0.0), adcs_vec3(0.0, 1e11, 0.0), &shadow),
                  ADCS_OK);
    assert_true(shadow);
}

static void test_sun_errors(void **state)
{
    adcs_vec3_t u = adcs_vec3(7.0, 7.0, 7.0);
    double d = 7.0;
    adcs_sun_site_t sun;
    adcs_geodetic_t bad = lab_site();
    bool shadow = false;
    (void)state;
    bad.lat_rad = 2.0;
    sun.az_rad = 7.0;
    assert_status(adcs_sun_gcrs(2415020.0, &u, &d), ADCS_ERR_RANGE);
    assert_status(adcs_sun_gcrs(2488070.0, &u, &d), ADCS_ERR_RANGE);
    assert_status(adcs_sun_gcrs(NAN, &u, &d), ADCS_ERR_NANINF);
    assert_status(adcs_sun_gcrs(ADCS_JD_J2000, NULL, &d), ADCS_ERR_NULL);
    assert_status(adcs_sun_gcrs(ADCS_JD_J2000, &u, NULL), ADCS_ERR_NULL);
    assert_status(adcs_sun_ecef(INFINITY, &u), ADCS_ERR_NANINF);
    assert_status(adcs_sun_ecef(ADCS_JD_J2000, NULL), ADCS_ERR_NULL);
    assert_vec3_close(u, adcs_vec3(7.0, 7.0, 7.0), 0.0);
    assert_close(d, 7.0, 0.0);
    assert_status(adcs_sun_site(ADCS_JD_J2000, bad, &sun), ADCS_ERR_RANGE);
    assert_status(adcs_sun_site(1e9, lab_site(), &sun), ADCS_ERR_RANGE);
    assert_status(adcs_sun_site(ADCS_JD_J2000, lab_site(), NULL), ADCS_ERR_NULL);
    bad = lab_site();
    bad.alt_m = 1e300; /* finite, but no direction can be formed from there: not a zero "unit" vector */
    assert_status(adcs_sun_site(ADCS_JD_J2000, bad, &sun), ADCS_ERR_RANGE);
    assert_close(sun.az_rad, 7.0, 0.0);
    assert_status(adcs_sun_in_shadow(adcs_vec3(1.0, 0.0, 0.0), adcs_vec3(0.0, 0.0, 0.0), &shadow),
                  ADCS_ERR_DEGENERATE);
    assert_status(adcs_sun_in_shadow(adcs_vec3(NAN, 0.0, 0.0), adcs_vec3(1.0, 0.0, 0.0), &shadow),
                  ADCS_ERR_NANINF);
    assert_status(adcs_sun_in_shadow(adcs_vec3(1.0, 0.0, 0.0), adcs_vec3(1.0, 0.0, 0.0), NULL),
                  ADCS_ERR_NULL);
}

/* below_horizon is exactly the sign of the elevation, near the horizon too: a year of random instants
 * at the lab and at a high-latitude site (about one in thirty within 6 deg of the horizon) */
static void test_below_horizon_is_the_elevation_sign(void **state)
{
    const adcs_geodetic_t sites[2] = {{41.1055 * DEG, 29.0235 * DEG, 100.0}, {78.2 * DEG, 15.6 * DEG, 10.0}};
    double jd0 = jd_of(2024, 1, 1, 0, 0);
    sim_rng_t rng;
    int near = 0;
    int k;

    (void)state;
    sim_rng_seed(&rng, 19U);
    for (k = 0; k < 4000; k++) {
        adcs_sun_site_t sun;
        assert_status(adcs_sun_site(jd0 + sim_rng_range(&rng, 0.0, 366.0), sites[k % 2], &sun), ADCS_OK);
        assert_int_equal(sun.below_horizon, sun.el_rad < 0.0);
        if (fabs(sun.el_rad) < 0.1) {
            near++;
        }
    }
    assert_true(near > 50);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vallado_example_5_1),
        cmocka_unit_test(test_meeus_example_25),
        cmocka_unit_test(test_gcrs_is_mod_at_j2000_and_drifts_after),
        cmocka_unit_test(test_seasons_at_the_lab),
        cmocka_unit_test(test_distance_perihelion_aphelion),
        cmocka_unit_test(test_ecef_agrees_with_gcrs),
        cmocka_unit_test(test_shadow),
        cmocka_unit_test(test_sun_errors),
        cmocka_unit_test(test_below_horizon_is_the_elevation_sign),
    };

    return cmocka_run_group_tests_name("sun", tests, NULL, NULL);
}
