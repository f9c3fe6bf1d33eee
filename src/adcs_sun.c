/**
 * @file adcs_sun.c
 * @brief Low-precision solar ephemeris (see adcs_sun.h).
 */
#include "adcs/adcs_sun.h"

#include <math.h>

#include "adcs/adcs_time.h"

#define DEG (ADCS_PI / 180.0)
/** The domain: 1900-01-01 0h and 2100-01-01 0h. */
#define JD_MIN 2415020.5
#define JD_MAX 2488069.5

/** Check a Julian date against the domain. */
static adcs_status_t check_jd(double jd_utc)
{
    adcs_status_t st = ADCS_OK;

    if (!adcs_isfinite(jd_utc)) {
        st = ADCS_ERR_NANINF;
    } else if ((jd_utc < JD_MIN) || (jd_utc > JD_MAX)) {
        st = ADCS_ERR_RANGE;
    } else {
        /* in the domain */
    }
    return st;
}

/** The Sun in the mean equator and equinox of date: unit vector and distance [AU]. */
static adcs_vec3_t sun_mod(double jd_utc, double *dist_au)
{
    double t = (jd_utc - ADCS_JD_J2000) / 36525.0;
    double l_deg = fmod(280.460 + (36000.771 * t), 360.0);
    double m_rad = fmod(357.5291092 + (35999.05034 * t), 360.0) * DEG;
    double sm = sin(m_rad);
    double cm = cos(m_rad);
    double s2m = 2.0 * sm * cm;
    double c2m = (cm * cm) - (sm * sm);
    double lambda = (l_deg + (1.914666471 * sm) + (0.019994643 * s2m)) * DEG;
    double eps = (23.439291 - (0.0130042 * t)) * DEG;
    double sl = sin(lambda);

    *dist_au = (1.000140612 - (0.016708617 * cm)) - (0.000139589 * c2m);
    return adcs_vec3(cos(lambda), cos(eps) * sl, sin(eps) * sl);
}

adcs_status_t adcs_sun_gcrs(double jd_utc, adcs_vec3_t *u_gcrs, double *dist_au)
{
    adcs_status_t st = ADCS_OK;

    if ((u_gcrs == NULL) || (dist_au == NULL)) {
        st = ADCS_ERR_NULL;
    } else {
        st = check_jd(jd_utc);
    }
    if (st == ADCS_OK) {
        double d;
        adcs_vec3_t u_mod = sun_mod(jd_utc, &d);
        *u_gcrs = adcs_mat3_mul_vec(adcs_mat3_transpose(adcs_frames_A_MOD_GCRS(jd_utc)), u_mod);
        *dist_au = d;
    }
    return st;
}

/** R3(GMST) applied to a mean-of-date vector: ECEF components. */
static adcs_vec3_t mod_to_ecef(double jd_utc, adcs_vec3_t v_mod)
{
    double g = adcs_time_gmst_rad(jd_utc);
    double c = cos(g);
    double s = sin(g);

    return adcs_vec3((c * v_mod.v[0]) + (s * v_mod.v[1]), (c * v_mod.v[1]) - (s * v_mod.v[0]),
                     v_mod.v[2]);
}

adcs_status_t adcs_sun_ecef(double jd_utc, adcs_vec3_t *u_E)
{
    adcs_status_t st = ADCS_OK;

    if (u_E == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        st = check_jd(jd_utc);
    }
    if (st == ADCS_OK) {
        double d;
        *u_E = mod_to_ecef(jd_utc, sun_mod(jd_utc, &d));
    }
    return st;
}

adcs_status_t adcs_sun_site(double jd_utc, adcs_geodetic_t site, adcs_sun_site_t *sun)
{
    adcs_status_t st = ADCS_OK;
    adcs_vec3_t r_site_E;

    if (sun == NULL) {
        st = ADCS_ERR_NULL;
    } else {
        st = check_jd(jd_utc);
    }
    if (st == ADCS_OK) {
        st = adcs_frames_geodetic_to_ecef(site, &r_site_E);
    }
    if (st == ADCS_OK) {
        double d_au;
        adcs_vec3_t u_E = mod_to_ecef(jd_utc, sun_mod(jd_utc, &d_au));
        /* topocentric: the site is 4e-5 AU from the centre (0.0024 deg of parallax) */
        adcs_vec3_t los_E = adcs_vec3_sub(adcs_vec3_scale(u_E, d_au * ADCS_AU_M), r_site_E);
        adcs_vec3_t u_NED;
        /* |los| is about 1 AU for any site near the Earth; one at an absurd altitude (1e300 m) has
         * no direction that can be formed (its norm overflows): refused, not a zero "unit" vector */
        if (adcs_vec3_normalise(adcs_mat3_mul_vec(adcs_frames_A_NED_E(site.lat_rad, site.lon_rad), los_E),
                                &u_NED) != ADCS_OK) {
            st = ADCS_ERR_RANGE;
        } else {
            double az = atan2(u_NED.v[1], u_NED.v[0]);
            if (az < 0.0) {
                az += 2.0 * ADCS_PI;
            }
            sun->u_NED = u_NED;
            sun->az_rad = az;
            sun->el_rad = atan2(-u_NED.v[2], hypot(u_NED.v[0], u_NED.v[1]));
            sun->below_horizon = sun->el_rad < 0.0;
        }
    }
    return st;
}

adcs_status_t adcs_sun_in_shadow(adcs_vec3_t r_sat_m, adcs_vec3_t u_sun, bool *in_shadow)
{
    adcs_status_t st = ADCS_OK;
    adcs_vec3_t u;

    if (in_shadow == NULL) {
        st = ADCS_ERR_NULL;
    } else if (!adcs_vec3_isfinite(r_sat_m)) {
        st = ADCS_ERR_NANINF;
    } else {
        st = adcs_vec3_normalise(u_sun, &u);
    }
    if (st == ADCS_OK) {
        double along = adcs_vec3_dot(r_sat_m, u);
        double across = adcs_vec3_norm(adcs_vec3_sub(r_sat_m, adcs_vec3_scale(u, along)));
        *in_shadow = (along < 0.0) && (across < ADCS_WGS84_A_M);
    }
    return st;
}
