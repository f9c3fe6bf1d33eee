/**
 * @file adcs_sun.h
 * @brief A low-precision analytical solar ephemeris and the Sun as seen from
 *        a site and from an orbit.
 *
 * The ephemeris is the Astronomical Almanac's low-precision formula (as in
 * Vallado, "Fundamentals of Astrodynamics and Applications", algorithm 29):
 *   L = 280.460 + 36000.771 T deg, M = 357.5291092 + 35999.05034 T deg,
 *   lambda = L + 1.914666471 sin M + 0.019994643 sin 2M deg,
 *   r = 1.000140612 - 0.016708617 cos M - 0.000139589 cos 2M AU,
 *   eps = 23.439291 - 0.0130042 T deg, T in Julian centuries from J2000,
 * which gives the Sun's direction in the mean equator and equinox of date
 * (MOD), annual aberration included, nutation not. It is then precessed to
 * GCRS (IAU 1976): the MOD vector itself is not J2000 and drifts 0.014 deg
 * a year. Accuracy, about 0.01 deg in direction and 1e-5 AU in distance
 * over 1950-2050, is stated in doc/validation.md with the checks behind it.
 *
 * Time is a UTC Julian date, TT and UT1 taken as UTC (adcs_time.h); domain
 * 1900-01-01 to 2100-01-01, outside of which a call returns ADCS_ERR_RANGE.
 */
#ifndef ADCS_SUN_H
#define ADCS_SUN_H

#include <stdbool.h>

#include "adcs/adcs_frames.h"
#include "adcs/adcs_math.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Astronomical unit [m] (IAU 2012). */
#define ADCS_AU_M 149597870700.0

/** The Sun seen from a site on the Earth. */
typedef struct {
    adcs_vec3_t u_NED; /**< unit vector from the site to the Sun, local NED */
    double az_rad;     /**< [rad] azimuth from north toward east, 0..2 pi */
    double el_rad;     /**< [rad] elevation above the ellipsoid's tangent plane, no refraction */
    bool below_horizon; /**< elevation < 0: a Sun sensor on the site sees nothing */
} adcs_sun_site_t;

/**
 * @brief Geocentric Sun direction and distance in GCRS.
 * @param[in]  jd_utc  Julian date [day]
 * @param[out] u_gcrs  unit vector from the Earth's centre to the Sun, GCRS
 * @param[out] dist_au distance [AU]
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_RANGE outside 1900-2100
 */
adcs_status_t adcs_sun_gcrs(double jd_utc, adcs_vec3_t *u_gcrs, double *dist_au);

/**
 * @brief Geocentric Sun direction in ECEF: GMST applied to the mean-of-date direction.
 * @param[in]  jd_utc Julian date [day]
 * @param[out] u_E    unit vector from the Earth's centre to the Sun, ECEF
 * @return as adcs_sun_gcrs()
 */
adcs_status_t adcs_sun_ecef(double jd_utc, adcs_vec3_t *u_E);

/**
 * @brief The Sun seen from a site: topocentric direction in NED, azimuth, elevation.
 * @param[in]  jd_utc Julian date [day]
 * @param[in]  site   WGS-84 geodetic position of the site
 * @param[out] sun    direction, azimuth, elevation and horizon flag; untouched on failure
 * @return as adcs_sun_gcrs(), and the statuses of adcs_frames_geodetic_to_ecef(); ADCS_ERR_RANGE
 *         for a site so far out (an altitude of 1e300 m) that the direction cannot be formed
 */
adcs_status_t adcs_sun_site(double jd_utc, adcs_geodetic_t site, adcs_sun_site_t *sun);

/**
 * @brief Whether a satellite is in the Earth's shadow, cylindrical model.
 *
 * In shadow when it is on the night side (r . u < 0) and within one
 * equatorial radius of the Earth-Sun line. Penumbra and oblateness neglected.
 * @param[in]  r_sat_m    satellite position, any Earth-centred frame [m]
 * @param[in]  u_sun      unit vector to the Sun in the same frame
 * @param[out] in_shadow  true in the shadow
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_DEGENERATE for a zero u_sun
 */
adcs_status_t adcs_sun_in_shadow(adcs_vec3_t r_sat_m, adcs_vec3_t u_sun, bool *in_shadow);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_SUN_H */
