/**
 * @file test_time.c
 * @brief Unit tests of adcs_time: published Julian dates and sidereal times,
 *        decimal years with leap years, round trips, error statuses.
 */
#include "test_util.h"

#include <math.h>

#include "adcs/adcs_time.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

static adcs_utc_t utc(int32_t y, int32_t mo, int32_t d, int32_t h, int32_t mi, double s)
{
    adcs_utc_t u;

    u.year = y;
    u.month = mo;
    u.day = d;
    u.hour = h;
    u.minute = mi;
    u.second = s;
    return u;
}

static double jd_of(adcs_utc_t u)
{
    double jd = 0.0;

    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_OK);
    return jd;
}

static void test_jd_published_values(void **state)
{
    (void)state;
    /* Meeus, Astronomical Algorithms (2nd ed.), chapter 7 */
    assert_close(jd_of(utc(2000, 1, 1, 12, 0, 0.0)), 2451545.0, 0.0);
    assert_close(jd_of(utc(1999, 1, 1, 0, 0, 0.0)), 2451179.5, 0.0);
    assert_close(jd_of(utc(1987, 1, 27, 0, 0, 0.0)), 2446822.5, 0.0);
    assert_close(jd_of(utc(1987, 6, 19, 12, 0, 0.0)), 2446966.0, 0.0);
    assert_close(jd_of(utc(1988, 1, 27, 0, 0, 0.0)), 2447187.5, 0.0);
    assert_close(jd_of(utc(1988, 6, 19, 12, 0, 0.0)), 2447332.0, 0.0);
    assert_close(jd_of(utc(1900, 1, 1, 0, 0, 0.0)), 2415020.5, 0.0);
    assert_close(jd_of(utc(1600, 1, 1, 0, 0, 0.0)), 2305447.5, 0.0);
    assert_close(jd_of(utc(1600, 12, 31, 0, 0, 0.0)), 2305812.5, 0.0);
    /* Example 7.a: 1957 October 4.81 (Sputnik 1) */
    assert_close(jd_of(utc(1957, 10, 4, 19, 26, 24.0)), 2436116.31, 1e-8);
}

static void test_jd_round_trip(void **state)
{
    sim_rng_t rng;
    unsigned int i;
    (void)state;
    sim_rng_seed(&rng, 11U);
    for (i = 0U; i < 10000U; i++) {
        /* random instants 1583..9999 */
        double jd = sim_rng_range(&rng, 2299238.5, 5373484.0);
        adcs_utc_t u;
        double back;
        assert_status(adcs_time_utc_from_jd(jd, &u), ADCS_OK);
        assert_true((u.second >= 0.0) && (u.second < 60.0));
        assert_true((u.minute >= 0) && (u.minute < 60) && (u.hour >= 0) && (u.hour < 24));
        back = jd_of(u);
        /* the date resolves 1e-9 day at JD 5e6 */
        assert_close(back, jd, 2e-9);
    }
    /* and a civil date survives the trip to the microsecond */
    {
        adcs_utc_t u;
        assert_status(adcs_time_utc_from_jd(jd_of(utc(2024, 2, 29, 23, 59, 59.25)), &u), ADCS_OK);
        assert_int_equal(u.year, 2024);
        assert_int_equal(u.month, 2);
        assert_int_equal(u.day, 29);
        assert_int_equal(u.hour, 23);
        assert_int_equal(u.minute, 59);
        assert_close(u.second, 59.25, 1e-4);
    }
}

static void test_decimal_year_counts_leap_years(void **state)
{
    double y = 0.0;
    (void)state;
    /* 2024 is a leap year: 2 July 0h is day 183 of 366, exactly half way */
    assert_status(adcs_time_decimal_year(jd_of(utc(2024, 7, 2, 0, 0, 0.0)), &y), ADCS_OK);
    assert_close(y, 2024.5, 1e-12);
    /* 2025 is not: 2 July 12h is day 182.5 of 365 */
    assert_status(adcs_time_decimal_year(jd_of(utc(2025, 7, 2, 12, 0, 0.0)), &y), ADCS_OK);
    assert_close(y, 2025.5, 1e-12);
    assert_status(adcs_time_decimal_year(jd_of(utc(1900, 1, 1, 0, 0, 0.0)), &y), ADCS_OK);
    assert_close(y, 1900.0, 0.0);
    /* 1900 is not a leap year (century), 2000 is (400) */
    assert_status(adcs_time_decimal_year(jd_of(utc(1900, 12, 31, 12, 0, 0.0)), &y), ADCS_OK);
    assert_close(y, 1900.0 + (364.5 / 365.0), 1e-12);
    assert_status(adcs_time_decimal_year(jd_of(utc(2000, 12, 31, 12, 0, 0.0)), &y), ADCS_OK);
    assert_close(y, 2000.0 + (365.5 / 366.0), 1e-12);
}

static void test_j2000_seconds(void **state)
{
    (void)state;
    assert_close(adcs_time_j2000_s(ADCS_JD_J2000), 0.0, 0.0);
    /* through a Julian date: its 40 us resolution */
    assert_close(adcs_time_j2000_s(jd_of(utc(2000, 1, 2, 12, 0, 1.5))), 86401.5, 5e-5);
}

static void test_gmst_published_values(void **state)
{
    (void)state;
    /* Meeus, example 12.a: 1987 April 10, 0h UT: 13h10m46.3668s */
    assert_close(adcs_time_gmst_rad(2446895.5) / DEG, 197.693195, 1e-6);
    /* Meeus, example 12.b: 1987 April 10, 19h21m00s UT: 128.7378734 deg */
    assert_close(adcs_time_gmst_rad(jd_of(utc(1987, 4, 10, 19, 21, 0.0))) / DEG, 128.7378734, 1e-6);
    /* at J2000.0 it is the constant term */
    assert_close(adcs_time_gmst_rad(ADCS_JD_J2000) / DEG, 280.46061837, 1e-10);
    /* the range is [0, 2 pi) and one sidereal day later it repeats */
    {
        double g = adcs_time_gmst_rad(2461000.3);
        double sidereal_day = 360.0 / 360.98564736629;
        assert_true((g >= 0.0) && (g < 2.0 * ADCS_PI));
        assert_close(adcs_wrap_pi(adcs_time_gmst_rad(2461000.3 + sidereal_day) - g), 0.0, 1e-9);
    }
}

static void test_time_errors(void **state)
{
    double jd = -1.0;
    double y = -1.0;
    adcs_utc_t u = utc(2026, 2, 29, 0, 0, 0.0); /* not a leap year */
    adcs_utc_t out = utc(7, 7, 7, 7, 7, 7.0);
    (void)state;
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(2026, 13, 1, 0, 0, 0.0);
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(2026, 4, 31, 0, 0, 0.0);
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(2026, 1, 1, 24, 0, 0.0);
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(2026, 1, 1, 0, 60, 0.0);
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(2026, 1, 1, 0, 0, 60.0); /* leap seconds are not represented */
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(2026, 1, 1, 0, 0, -0.5);
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(1582, 12, 31, 0, 0, 0.0);
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
    u = utc(2026, 1, 1, 0, 0, NAN);
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_NANINF);
    assert_status(adcs_time_jd_from_utc(NULL, &jd), ADCS_ERR_NULL);
    assert_status(adcs_time_jd_from_utc(&u, NULL), ADCS_ERR_NULL);
    assert_close(jd, -1.0, 0.0);
    assert_status(adcs_time_utc_from_jd(INFINITY, &out), ADCS_ERR_NANINF);
    assert_status(adcs_time_utc_from_jd(2299238.0, &out), ADCS_ERR_RANGE);
    assert_status(adcs_time_utc_from_jd(5373484.5, &out), ADCS_ERR_RANGE);
    assert_status(adcs_time_utc_from_jd(2451545.0, NULL), ADCS_ERR_NULL);
    assert_int_equal(out.year, 7);
    assert_status(adcs_time_decimal_year(NAN, &y), ADCS_ERR_NANINF);
    assert_status(adcs_time_decimal_year(2451545.0, NULL), ADCS_ERR_NULL);
    assert_close(y, -1.0, 0.0);
}

/* each field of a calendar date just outside its range, alone: refused, nothing written; and each
 * bound itself accepted */
static void test_each_date_field_out_of_range(void **state)
{
    const adcs_utc_t ok = {2024, 6, 20, 12, 30, 15.0};
    adcs_utc_t u;
    double jd = 7.0;
    int k;
    (void)state;

    for (k = 0; k < 12; k++) {
        u = ok;
        switch (k) {
        case 0: u.year = 1582; break;
        case 1: u.year = 10000; break;
        case 2: u.month = 0; break;
        case 3: u.month = 13; break;
        case 4: u.hour = -1; break;
        case 5: u.hour = 24; break;
        case 6: u.minute = -1; break;
        case 7: u.minute = 60; break;
        case 8: u.second = -0.5; break;
        case 9: u.second = 60.0; break;
        case 10: u.day = 0; break;
        default: u.day = 31; break; /* June has 30 */
        }
        assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_ERR_RANGE);
        assert_true(jd == 7.0);
    }
    u = (adcs_utc_t){1583, 1, 1, 0, 0, 0.0};
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_OK);
    u = (adcs_utc_t){9999, 12, 31, 23, 59, 59.999};
    assert_status(adcs_time_jd_from_utc(&u, &jd), ADCS_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jd_published_values),
        cmocka_unit_test(test_each_date_field_out_of_range),
        cmocka_unit_test(test_jd_round_trip),
        cmocka_unit_test(test_decimal_year_counts_leap_years),
        cmocka_unit_test(test_j2000_seconds),
        cmocka_unit_test(test_gmst_published_values),
        cmocka_unit_test(test_time_errors),
    };

    return cmocka_run_group_tests_name("time", tests, NULL, NULL);
}
