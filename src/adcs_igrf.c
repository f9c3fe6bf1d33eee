/**
 * @file adcs_igrf.c
 * @brief IGRF-14 synthesis to degree 13 (see adcs_igrf.h).
 *
 * The Schmidt semi-normalised P(n,m)(cos theta) and dP/dtheta come from the
 * standard recursions in n at fixed m. For m >= 1 the recursion runs on
 * Q(n,m) = P(n,m) / sin(theta) instead, which is a polynomial: it starts at
 * Q(1,1) = 1 and obeys the same linear recursion, so B_phi, which needs
 * P / sin(theta), is computed without a division and is exact at the poles.
 * Recursion in n is stable for these functions (Holmes and Featherstone,
 * J. Geodesy 76, 2002) and degree 13 is far from any underflow.
 */
#include "adcs/adcs_igrf.h"

#include <math.h>

#include "adcs_igrf_table.h"

/** Geocentric radius domain [m]: polar radius - 10 km .. equatorial radius + 10,000 km. */
#define R_MIN_M 6346752.0
#define R_MAX_M 16378137.0
/** Geodetic height domain [m]. */
#define ALT_MIN_M (-10.0e3)
#define ALT_MAX_M 10000.0e3

adcs_status_t adcs_igrf_set_time(adcs_igrf_coeffs_t *coeffs, double decimal_year)
{
    adcs_status_t st = ADCS_OK;

    if (coeffs == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_isfinite(decimal_year)) {
        st = ADCS_ERR_NANINF;
    } else if ((decimal_year < (double)ADCS_IGRF_FIRST_EPOCH) ||
               (decimal_year > ADCS_IGRF_LAST_YEAR)) {
        st = ADCS_ERR_RANGE;
    } else {
        const double last = (double)ADCS_IGRF_LAST_EPOCH;
        if (decimal_year >= last) {
            /* 2025.0 .. 2030.0: main field plus secular variation */
            const int32_t *g0 = adcs_igrf_main_cnT[ADCS_IGRF_N_EPOCHS - 1];
            double dt = decimal_year - last;
            /*@ loop unroll ADCS_IGRF_NGH; */ /* make proof: every coefficient written (doc/proof.md) */
            for (size_t k = 0U; k < ADCS_IGRF_NGH; k++) {
                coeffs->gh_nT[k] =
                    ((double)g0[k] + ((double)adcs_igrf_sv_cnT_per_yr[k] * dt)) / 100.0;
            }
        } else {
            /* between the 5-year epochs i and i + 1, linear in decimal year */
            double x = (decimal_year - (double)ADCS_IGRF_FIRST_EPOCH) / 5.0;
            size_t i = (size_t)floor(x);
            double f = x - (double)i;
            const int32_t *g0 = adcs_igrf_main_cnT[i];
            const int32_t *g1 = adcs_igrf_main_cnT[i + 1U];
            /*@ loop unroll ADCS_IGRF_NGH; */
            for (size_t k = 0U; k < ADCS_IGRF_NGH; k++) {
                coeffs->gh_nT[k] =
                    (((1.0 - f) * (double)g0[k]) + (f * (double)g1[k])) / 100.0;
            }
        }
        /* the models before 1995.0 end at degree 10; 1995..2000 blends into 13 */
        coeffs->nmax = (decimal_year < 1995.0) ? (int32_t)10 : (int32_t)ADCS_IGRF_NMAX;
        coeffs->decimal_year = decimal_year;
        coeffs->ready = true;
    }
    return st;
}

/**
 * The synthesis itself, on checked arguments: the field at geocentric radius
 * r_m, colatitude (ct = cos, st = sin) and longitude (cp = cos, sp = sin).
 * Order m = 0 recurses on P; orders m >= 1 on Q = P / sin(theta), with the
 * sums that need P = sin(theta) Q multiplied by sin(theta) once at the end.
 */
static adcs_vec3_t synthesise(const adcs_igrf_coeffs_t *coeffs, double r_m, double ct, double st,
                              double cp, double sp)
{
    const double *gh = coeffs->gh_nT;
    const size_t nmax = (size_t)coeffs->nmax;
    const double ratio = ADCS_IGRF_RADIUS_M / r_m;
    double ar[ADCS_IGRF_NMAX + 1]; /* (a/r)^(n+2) */
    double fr[ADCS_IGRF_NMAX + 1]; /* (n+1) (a/r)^(n+2) */
    double br = 0.0;
    double bt = 0.0;
    double bp = 0.0;
    double br_q = 0.0; /* sum of the m >= 1 radial terms, times sin(theta) at the end */

    ar[0] = ratio * ratio;
    fr[0] = ar[0];
    for (size_t n = 1U; n <= nmax; n++) {
        ar[n] = ar[n - 1U] * ratio;
        fr[n] = ((double)n + 1.0) * ar[n];
    }

    /* m = 0: P(n,0) from P(0,0) = 1 */
    {
        double p1 = 1.0;
        double p2 = 0.0;
        double dp1 = 0.0;
        double dp2 = 0.0;
        size_t ig = 0U; /* g(1,0) */
        for (size_t n = 1U; n <= nmax; n++) {
            size_t k = n * ADCS_IGRF_ROW;
            double a = adcs_igrf_rec_a[k];
            double b = adcs_igrf_rec_b[k];
            double p = (a * ct * p1) - (b * p2);
            double dp = (a * ((ct * dp1) - (st * p1))) - (b * dp2);
            double g = gh[ig];
            br += fr[n] * g * p;
            bt -= ar[n] * g * dp;
            p2 = p1;
            p1 = p;
            dp2 = dp1;
            dp1 = dp;
            ig += (2U * n) + 1U; /* g(n+1,0) at (n+1)^2 - 1 */
        }
    }

    /* m >= 1: Q(n,m) from Q(1,1) = 1; dP(n,m) = n cos Q(n,m) - f(n,m) Q(n-1,m) */
    {
        double q_diag = 1.0;
        double cm = cp; /* cos(m phi) */
        double sm = sp; /* sin(m phi) */
        for (size_t m = 1U; m <= nmax; m++) {
            double q1;
            double q2 = 0.0;
            double sum_r;
            double sum_t;
            double sum_p;
            size_t ig = ((m * m) + (2U * m)) - 2U; /* g(m,m) */
            size_t k = (m * ADCS_IGRF_ROW) + m;
            if (m >= 2U) {
                /* Q(m,m) = k(m) sin(theta) Q(m-1,m-1) */
                double cm_next = (cm * cp) - (sm * sp);
                q_diag = adcs_igrf_diag_k[m] * st * q_diag;
                sm = (sm * cp) + (cm * sp);
                cm = cm_next;
            }
            q1 = q_diag;
            {
                /* n = m: f(m,m) = 0 */
                double g = gh[ig];
                double h = gh[ig + 1U];
                double gc = (g * cm) + (h * sm);
                sum_r = fr[m] * gc * q1;
                sum_t = ar[m] * gc * ((double)m * ct * q1);
                sum_p = ar[m] * ((g * sm) - (h * cm)) * q1;
            }
            for (size_t n = m + 1U; n <= nmax; n++) {
                double q;
                double dp;
                double g;
                double h;
                double gc;
                k += ADCS_IGRF_ROW;
                q = (adcs_igrf_rec_a[k] * ct * q1) - (adcs_igrf_rec_b[k] * q2);
                dp = ((double)n * ct * q) - (adcs_igrf_rec_f[k] * q1);
                ig += (2U * n) - 1U; /* g(n,m) at n^2 + 2m - 2 */
                g = gh[ig];
                h = gh[ig + 1U];
                gc = (g * cm) + (h * sm);
                sum_r += fr[n] * gc * q;
                sum_t += ar[n] * gc * dp;
                sum_p += ar[n] * ((g * sm) - (h * cm)) * q;
                q2 = q1;
                q1 = q;
            }
            br_q += sum_r;
            bt -= sum_t;
            bp += (double)m * sum_p;
        }
    }
    br += st * br_q;
    return adcs_vec3(br, bt, bp);
}

/** Common checks of the coefficients and the output pointer. */
static adcs_status_t check_common(const adcs_igrf_coeffs_t *coeffs, const adcs_vec3_t *out)
{
    adcs_status_t st = ADCS_OK;

    if ((coeffs == NULL) || (out == NULL)) {
        st = ADCS_ERR_NULL;
    } else if (!coeffs->ready) {
        st = ADCS_ERR_NOT_INIT;
    } else {
        /* valid */
    }
    return st;
}

adcs_status_t adcs_igrf_geocentric(const adcs_igrf_coeffs_t *coeffs, double r_m, double colat_rad,
                                   double lon_rad, adcs_vec3_t *b_rtp_nT)
{
    adcs_status_t st = check_common(coeffs, b_rtp_nT);

    if (st != ADCS_OK) {
        /* reported */
    } else if (!adcs_isfinite(r_m) || !adcs_isfinite(colat_rad) || !adcs_isfinite(lon_rad)) {
        st = ADCS_ERR_NANINF;
    } else if ((r_m < R_MIN_M) || (r_m > R_MAX_M) || (colat_rad < 0.0) || (colat_rad > ADCS_PI)) {
        st = ADCS_ERR_RANGE;
    } else {
        *b_rtp_nT = synthesise(coeffs, r_m, cos(colat_rad), sin(colat_rad), cos(lon_rad),
                               sin(lon_rad));
    }
    return st;
}

adcs_status_t adcs_igrf_geodetic(const adcs_igrf_coeffs_t *coeffs, adcs_geodetic_t site,
                                 adcs_vec3_t *b_NED_nT)
{
    adcs_status_t st = check_common(coeffs, b_NED_nT);
    adcs_vec3_t r_E_m;

    if (st != ADCS_OK) {
        /* reported */
    } else if (!adcs_isfinite(site.alt_m)) {
        st = ADCS_ERR_NANINF;
    } else if ((site.alt_m < ALT_MIN_M) || (site.alt_m > ALT_MAX_M)) {
        st = ADCS_ERR_RANGE;
    } else {
        st = adcs_frames_geodetic_to_ecef(site, &r_E_m); /* checks latitude, NaN */
    }
    if (st == ADCS_OK) {
        /* geocentric radius, colatitude and longitude from the ECEF position
         * (rho > 0 even at the poles: cos(pi/2) rounds to 6e-17) */
        double rho = hypot(r_E_m.v[0], r_E_m.v[1]);
        double r = hypot(rho, r_E_m.v[2]);
        double cp = (rho > 0.0) ? (r_E_m.v[0] / rho) : cos(site.lon_rad);
        double sp = (rho > 0.0) ? (r_E_m.v[1] / rho) : sin(site.lon_rad);
        adcs_vec3_t b_rtp = synthesise(coeffs, r, r_E_m.v[2] / r, rho / r, cp, sp);
        *b_NED_nT = adcs_frames_rtp_to_ned(b_rtp, site.lat_rad, atan2(rho, r_E_m.v[2]));
    }
    return st;
}

adcs_status_t adcs_igrf_ecef(const adcs_igrf_coeffs_t *coeffs, adcs_vec3_t r_E_m,
                             adcs_vec3_t *b_E_nT)
{
    adcs_status_t st = check_common(coeffs, b_E_nT);
    double rho = 0.0;
    double r = 0.0;

    if (st != ADCS_OK) {
        /* reported */
    } else if (!adcs_vec3_isfinite(r_E_m)) {
        st = ADCS_ERR_NANINF;
    } else {
        rho = hypot(r_E_m.v[0], r_E_m.v[1]);
        r = hypot(rho, r_E_m.v[2]);
        if ((r < R_MIN_M) || (r > R_MAX_M)) {
            st = ADCS_ERR_RANGE;
        }
    }
    if (st == ADCS_OK) {
        /* on the polar axis the longitude is 0 by convention */
        double cp = (rho > 0.0) ? (r_E_m.v[0] / rho) : 1.0;
        double sp = (rho > 0.0) ? (r_E_m.v[1] / rho) : 0.0;
        double ct = r_E_m.v[2] / r;
        double s = rho / r;
        adcs_vec3_t b = synthesise(coeffs, r, ct, s, cp, sp);
        /* r_hat, theta_hat, phi_hat in ECEF */
        adcs_vec3_t r_hat = adcs_vec3(s * cp, s * sp, ct);
        adcs_vec3_t t_hat = adcs_vec3(ct * cp, ct * sp, -s);
        adcs_vec3_t p_hat = adcs_vec3(-sp, cp, 0.0);
        *b_E_nT = adcs_vec3_add(adcs_vec3_add(adcs_vec3_scale(r_hat, b.v[0]),
                                              adcs_vec3_scale(t_hat, b.v[1])),
                                adcs_vec3_scale(p_hat, b.v[2]));
    }
    return st;
}

adcs_status_t adcs_igrf_geodetic_at(double decimal_year, adcs_geodetic_t site, adcs_vec3_t *b_NED_nT)
{
    adcs_igrf_coeffs_t coeffs;
    adcs_status_t st = adcs_igrf_set_time(&coeffs, decimal_year);

    if (st == ADCS_OK) {
        st = adcs_igrf_geodetic(&coeffs, site, b_NED_nT);
    }
    return st;
}
