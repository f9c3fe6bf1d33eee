/**
 * @file adcs_time.c
 * @brief Julian dates, decimal years and GMST (see adcs_time.h).
 */
#include "adcs/adcs_time.h"

#include <math.h>

/** Julian date of 1583-01-01 00:00 and of 10000-01-01 00:00: the supported span. */
#define JD_FIRST 2299238.5
#define JD_END 5373484.5

static bool is_leap(int32_t year)
{
    return (((year % 4) == 0) && ((year % 100) != 0)) || ((year % 400) == 0);
}

static int32_t days_in_month(int32_t year, int32_t month)
{
    static const int32_t days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    int32_t d = days[month - 1];

    if ((month == 2) && is_leap(year)) {
        d = 29;
    }
    return d;
}

/** True when every field of a (finite) calendar date is in its range. */
static bool utc_in_range(const adcs_utc_t *utc)
{
    bool ok = (utc->year >= 1583) && (utc->year <= 9999) && (utc->month >= 1) &&
              (utc->month <= 12) && (utc->hour >= 0) && (utc->hour <= 23) && (utc->minute >= 0) &&
              (utc->minute <= 59) && (utc->second >= 0.0) && (utc->second < 60.0);

    /* the day last: days_in_month needs a valid month */
    return ok && (utc->day >= 1) && (utc->day <= days_in_month(utc->year, utc->month));
}

/** Julian day number of the civil date (noon), Fliegel and Van Flandern (1968). */
static int32_t julian_day_number(int32_t y, int32_t m, int32_t d)
{
    int32_t a = (m - 14) / 12; /* -1 for January and February, else 0 */

    return ((((1461 * ((y + 4800) + a)) / 4) + ((367 * ((m - 2) - (12 * a))) / 12)) -
            ((3 * (((y + 4900) + a) / 100)) / 4)) +
           (d - 32075);
}

adcs_status_t adcs_time_jd_from_utc(const adcs_utc_t *utc, double *jd_utc)
{
    adcs_status_t st = ADCS_OK;

    if ((utc == NULL) || (jd_utc == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_isfinite(utc->second)) {
        st = ADCS_ERR_NANINF;
    } else if (!utc_in_range(utc)) {
        st = ADCS_ERR_RANGE;
    } else {
        double day_s = ((double)utc->hour * 3600.0) + ((double)utc->minute * 60.0) + utc->second;
        *jd_utc = ((double)julian_day_number(utc->year, utc->month, utc->day) - 0.5) +
                  (day_s / ADCS_SECONDS_PER_DAY);
    }
    return st;
}

adcs_status_t adcs_time_utc_from_jd(double jd_utc, adcs_utc_t *utc)
{
    adcs_status_t st = ADCS_OK;

    if (utc == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_isfinite(jd_utc)) {
        st = ADCS_ERR_NANINF;
    } else if ((jd_utc < JD_FIRST) || (jd_utc >= JD_END)) {
        st = ADCS_ERR_RANGE;
    } else {
        /* the inverse of julian_day_number (Fliegel and Van Flandern, 1968) */
        double jd_noon = floor(jd_utc + 0.5);
        double day_s = ((jd_utc + 0.5) - jd_noon) * ADCS_SECONDS_PER_DAY;
        int32_t l = (int32_t)jd_noon + 68569;
        int32_t n = (4 * l) / 146097;
        int32_t i;
        int32_t j;
        int32_t h;
        int32_t mi;

        l -= ((146097 * n) + 3) / 4;
        i = (4000 * (l + 1)) / 1461001;
        l = (l - ((1461 * i) / 4)) + 31;
        j = (80 * l) / 2447;
        utc->day = l - ((2447 * j) / 80);
        l = j / 11;
        utc->month = (j + 2) - (12 * l);
        utc->year = (100 * (n - 49)) + i + l;
        h = (int32_t)floor(day_s / 3600.0);
        mi = (int32_t)floor((day_s - ((double)h * 3600.0)) / 60.0);
        utc->hour = h;
        utc->minute = mi;
        utc->second = (day_s - ((double)h * 3600.0)) - ((double)mi * 60.0);
    }
    return st;
}

adcs_status_t adcs_time_decimal_year(double jd_utc, double *decimal_year)
{
    adcs_utc_t utc = {0, 0, 0, 0, 0, 0.0};
    adcs_status_t st = ADCS_OK;

    if (decimal_year == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        st = adcs_time_utc_from_jd(jd_utc, &utc);
    }
    if (st == ADCS_OK) {
        double jd_jan1 = (double)julian_day_number(utc.year, 1, 1) - 0.5;
        double days = is_leap(utc.year) ? 366.0 : 365.0;
        *decimal_year = (double)utc.year + ((jd_utc - jd_jan1) / days);
    }
    return st;
}

double adcs_time_j2000_s(double jd_utc)
{
    return (jd_utc - ADCS_JD_J2000) * ADCS_SECONDS_PER_DAY;
}

double adcs_time_gmst_rad(double jd_utc)
{
    double d = jd_utc - ADCS_JD_J2000;
    double t = d / 36525.0;
    /* reduce the large linear term first: 360.98564736629 = 360 + 0.98564736629 */
    double frac_day = fmod(d, 1.0);
    double deg = 280.46061837 + (360.0 * frac_day) + (0.98564736629 * d) +
                 (0.000387933 * t * t) - ((t * t * t) / 38710000.0);

    deg = fmod(deg, 360.0);
    if (deg < 0.0) {
        deg += 360.0;
    }
    if (deg >= 360.0) {
        deg = 0.0; /* GCOVR_EXCL_LINE -1e-14 + 360 rounds to 360: no Julian date found that gives it */
    }
    return deg * (ADCS_PI / 180.0);
}
