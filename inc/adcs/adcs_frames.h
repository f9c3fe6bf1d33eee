/**
 * @file adcs_frames.h
 * @brief Reference frames: WGS-84 geodetic <-> ECEF, local NED at a site,
 *        GCRS (ECI) <-> ECEF, and field components between the geocentric
 *        spherical and the geodetic local frames.
 *
 * Frames (doc/conventions.md):
 * - GCRS: the inertial frame, equator and equinox of J2000.0 (EME2000; the
 *   difference, 23 mas, is neglected). "ECI" in this library means GCRS.
 * - MOD: mean equator and equinox of date (IAU 1976 precession from GCRS).
 * - E: Earth-fixed (ECEF, ITRS): MOD rotated by GMST about the pole. Nutation
 *   (up to 17" in longitude, 9" in obliquity) and polar motion (< 0.5") are
 *   neglected, so GCRS -> ECEF is good to about 20" (0.006 deg).
 * - NED: local North-East-Down at a site, "down" along the WGS-84 ellipsoid
 *   normal (geodetic latitude), the table's reference frame N.
 * - RTP: geocentric spherical components (r up, theta south, phi east) at
 *   geocentric colatitude theta and longitude phi.
 * Lengths in m, angles in rad.
 */
#ifndef ADCS_FRAMES_H
#define ADCS_FRAMES_H

#include "adcs/adcs_math.h"

#ifdef __cplusplus
extern "C" {
#endif

/** WGS-84 semi-major axis [m]. */
#define ADCS_WGS84_A_M 6378137.0
/** WGS-84 inverse flattening. */
#define ADCS_WGS84_INV_F 298.257223563
/** The Earth's rotation rate, WGS-84 (NIMA TR8350.2) [rad/s]. */
#define ADCS_EARTH_RATE_RADPS 7.292115e-5

/** A point given by WGS-84 geodetic coordinates. */
typedef struct {
    double lat_rad; /**< [rad] geodetic latitude, -pi/2..pi/2 */
    double lon_rad; /**< [rad] east longitude */
    double alt_m;   /**< [m] height above the WGS-84 ellipsoid */
} adcs_geodetic_t;

/**
 * @brief ECEF position of a geodetic point.
 * @param[in]  site   geodetic point: finite, |lat| <= pi/2 (not clamped)
 * @param[out] r_E_m  position in ECEF [m]
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_RANGE for |lat| > pi/2
 */
adcs_status_t adcs_frames_geodetic_to_ecef(adcs_geodetic_t site, adcs_vec3_t *r_E_m);

/**
 * @brief Geodetic coordinates of an ECEF position, in closed form (Vermeille 2002).
 *
 * Exact to rounding, poles included, from below the surface to far beyond
 * geostationary altitude. On the polar axis the longitude is 0.
 * @param[in]  r_E_m position in ECEF [m], at least 1000 km from the centre
 * @param[out] site  geodetic coordinates
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_RANGE within 1000 km of the centre
 */
adcs_status_t adcs_frames_ecef_to_geodetic(adcs_vec3_t r_E_m, adcs_geodetic_t *site);

/**
 * @brief Attitude matrix of local NED relative to ECEF: v_NED = A v_E.
 * @param[in] lat_rad geodetic latitude [rad]
 * @param[in] lon_rad east longitude [rad]
 * @return A_NED_E, rows north, east, down in ECEF components
 */
adcs_mat3_t adcs_frames_A_NED_E(double lat_rad, double lon_rad);

/**
 * @brief IAU 1976 precession (Lieske et al. 1977): v_MOD = A v_GCRS.
 * @param[in] jd_utc Julian date [day] (TT taken as UTC)
 * @return A_MOD_GCRS = R3(-z) R2(theta) R3(-zeta)
 */
adcs_mat3_t adcs_frames_A_MOD_GCRS(double jd_utc);

/**
 * @brief GCRS to ECEF: v_E = A v_GCRS with A = R3(GMST) A_MOD_GCRS (nutation and
 *        polar motion neglected; UT1 = UTC).
 * @param[in] jd_utc Julian date [day]
 * @return A_E_GCRS
 */
adcs_mat3_t adcs_frames_A_E_GCRS(double jd_utc);

/**
 * @brief Geocentric spherical field components to geodetic NED.
 *
 * With delta = geodetic latitude - geocentric latitude:
 * X = -B_theta cos(delta) - B_r sin(delta), Y = B_phi,
 * Z = B_theta sin(delta) - B_r cos(delta).
 * @param[in] b_rtp       (B_r, B_theta, B_phi), any unit
 * @param[in] lat_rad     geodetic latitude of the point [rad]
 * @param[in] colat_rad   geocentric colatitude of the point [rad]
 * @return (X north, Y east, Z down) in the same unit
 */
adcs_vec3_t adcs_frames_rtp_to_ned(adcs_vec3_t b_rtp, double lat_rad, double colat_rad);

/**
 * @brief Geodetic NED components to geocentric spherical: the inverse of adcs_frames_rtp_to_ned().
 * @param[in] b_ned     (X north, Y east, Z down), any unit
 * @param[in] lat_rad   geodetic latitude of the point [rad]
 * @param[in] colat_rad geocentric colatitude of the point [rad]
 * @return (B_r, B_theta, B_phi) in the same unit
 */
adcs_vec3_t adcs_frames_ned_to_rtp(adcs_vec3_t b_ned, double lat_rad, double colat_rad);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_FRAMES_H */
