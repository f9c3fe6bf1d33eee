/**
 * @file adcs_biaskf.h
 * @brief The magnetometer bias Kalman filter of the paper (its equations 9-15).
 *
 * Model, per sample k at interval Ts [s] (body frame B, nT):
 *   b(k) = b(k-1) + Ts u_b(k-1),         u_b white, covariance Q_ub = q I [nT^2/s^2]
 *   z(k) = B_m(k) - A(k) B_o(k) = b(k) + v(k),   v white, covariance R_v = sigma^2 I [nT^2]
 * with B_m the magnetometer's measurement and A B_o the reference field
 * (IGRF) rotated into the body by the attitude. The filter:
 *   P(k/k-1) = P(k-1) + Ts^2 Q_ub
 *   K(k) = P(k/k-1) [P(k/k-1) + R_v]^-1
 *   b^(k) = b^(k-1) + K(k) [z(k) - b^(k-1)]
 *   P(k) = [I - K] P(k/k-1) [I - K]^T + K R_v K^T   (Joseph form of the paper's (I - K) P)
 * The ratios that reproduce the paper's Table 1 at Ts = 1 s are P0 = 29.17 sigma^2
 * and Q_ub = 0.014518 sigma^2 / s^2 (doc/validation.md). The defaults keep that
 * Q_ub (a steady-state gain of 0.113 at 1 Hz, an error floor of 0.25 sigma) but
 * start from P0 = (5000 nT)^2: the paper's own injected biases (2000, 3000,
 * 1000 nT) are 4 to 6 sigma of its P0, which a prior should not be.
 */
#ifndef ADCS_BIASKF_H
#define ADCS_BIASKF_H

#include <stdbool.h>

#include "adcs/adcs_math.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Tunables of the bias filter. */
typedef struct {
    double sigma_meas_nT;     /**< [nT] magnetometer noise per axis: R_v = sigma^2 I, > 0 */
    double q_ub_nT2_per_s2;   /**< [nT^2/s^2] bias random-walk intensity per axis: Q_ub = q I, >= 0 */
    double p0_nT2;            /**< [nT^2] initial bias variance per axis, > 0 */
    adcs_vec3_t bias0_B_nT;   /**< [nT] initial bias estimate */
    double max_dt_s;          /**< [s] longest sample interval accepted, > 0 */
} adcs_biaskf_config_t;

/** Defaults: sigma 100 nT, P0 = (5000 nT)^2, Q_ub = 0.014518 sigma^2 per s^2, bias 0, dt <= 10 s. */
extern const adcs_biaskf_config_t adcs_biaskf_config_default;

/** Filter state; caller-owned. */
typedef struct {
    adcs_biaskf_config_t config; /**< the tunables it was initialised with */
    adcs_vec3_t bias_B_nT;       /**< [nT] bias estimate, body frame */
    adcs_mat3_t P_nT2;           /**< [nT^2] its covariance */
    bool ready;                  /**< set by a successful adcs_biaskf_init() */
    bool anchored;               /**< set by the first successful adcs_biaskf_update() (a measurement
                                      against an attitude); from then on the attitude-free updates
                                      hold the bias constant (no random walk) */
} adcs_biaskf_t;

/**
 * @brief Initialise the filter.
 * @param[out] self   filter state
 * @param[in]  config tunables, or NULL for the defaults
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF or ADCS_ERR_RANGE for a bad config
 *         (self untouched)
 */
adcs_status_t adcs_biaskf_init(adcs_biaskf_t *self, const adcs_biaskf_config_t *config);

/**
 * @brief Predict over dt and update with one magnetometer sample.
 * @param[in,out] self           filter state; untouched on failure
 * @param[in]     mag_meas_B_nT  magnetometer measurement B_m, body frame [nT]
 * @param[in]     mag_model_B_nT the reference field rotated into the body, A B_o [nT]
 * @param[in]     dt_s           time since the previous sample [s], 0..max_dt_s
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE for dt;
 *         ADCS_ERR_SINGULAR if the innovation covariance could not be inverted
 */
adcs_status_t adcs_biaskf_update(adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT,
                                 adcs_vec3_t mag_model_B_nT, double dt_s);

/**
 * @brief Predict over dt and update with one sample by the field's magnitude alone, with no
 *        attitude: the constraint |B_m - b| = |B_o| (the IGRF field's strength at the site).
 *
 * The scalar measurement y = |B_m|^2 - |B_o|^2 = 2 B_m . b - |b|^2 + v is linearised at the
 * estimate (an extended Kalman update, the sequential form of the attitude-independent
 * calibration of Alonso and Shuster, "TWOSTEP", J. Astronaut. Sci. 50(4), 2002, and of
 * Crassidis, Lai and Harman, J. Guid. Control Dyn. 28(1), 2005, reduced to the bias):
 *   innovation  nu = |B_m - b^|^2 - |B_o|^2,   H = 2 (B_m - b^)^T,
 *   R = 4 |B_m - b^|^2 sigma^2 + 2 tr P^2
 * (the estimate's error e enters as H e - |e|^2, whose variance 2 tr P^2 is taken into R; the
 * noise's own sigma^4 term is dropped),
 * with the same Joseph form as adcs_biaskf_update(), and its prediction until the filter is
 * anchored: once a measurement against an attitude has set `anchored`, the attitude-free updates
 * add no random walk (dt is checked, not used). One sample sees the bias along the field only,
 * and a table at rest sees it along the field and the vertical only: a random walk would let the
 * third component wander as far as the walk allows, and the heading with it (a night of 7 h at
 * the lab took it 1,100 nT and 2.6 deg), while before any attitude has measured the bias the walk
 * lets the extended update recover from a large initial error. The table's turning makes the
 * other components observable.
 * @param[in,out] self          filter state; untouched on failure
 * @param[in]     mag_meas_B_nT magnetometer measurement B_m, body frame [nT]
 * @param[in]     ref_norm_nT   the reference field's magnitude |B_o| [nT], > 0
 * @param[in]     dt_s          time since the previous sample [s], 0..max_dt_s
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE for dt or
 *         a reference that is not positive; ADCS_ERR_SINGULAR for a measurement at the bias
 *         itself (B_m = b^: no direction to learn along)
 */
adcs_status_t adcs_biaskf_update_magnitude(adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT, double ref_norm_nT,
                                           double dt_s);

/**
 * @brief Predict over dt and update with the field's component along one known body direction,
 *        with no attitude: (B_m - b) . u = c, for example u gravity's up from the accelerometer
 *        and c the reference field's up component (the dip of the field, which a rotation about
 *        the vertical does not change). Linear in b: H = u^T, nu = (B_m - b^) . u - c,
 *        R = sigma^2 + sigma_c^2. Once `anchored`, no random walk, as for
 *        adcs_biaskf_update_magnitude().
 * @param[in,out] self          filter state; untouched on failure
 * @param[in]     mag_meas_B_nT magnetometer measurement B_m, body frame [nT]
 * @param[in]     u_B           the direction, body frame, unit
 * @param[in]     along_nT      c, the reference field's component along it [nT]
 * @param[in]     sigma_c_nT    [nT] c's own uncertainty (the direction's error times the field), >= 0
 * @param[in]     dt_s          time since the previous sample [s], 0..max_dt_s
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE for dt, sigma_c or
 *         a direction that is not unit (within 1e-6)
 */
adcs_status_t adcs_biaskf_update_along(adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT, adcs_vec3_t u_B,
                                       double along_nT, double sigma_c_nT, double dt_s);

/**
 * @brief The filter's bias estimate weighted with another estimate of the same bias by their
 *        covariances, as if the two were independent: b^ + P (P + P_o)^-1 (b_o - b^). A far more
 *        certain other estimate gives it, a far less certain one gives the filter's own. Two
 *        estimates that differ by more than their covariances allow, d' (P + P_o)^-1 d > chi2_max
 *        with d = b_o - b^, are not both right, and are not weighted (ADCS_ERR_RANGE): one of them
 *        has gone wrong, and which is not known here.
 * @param[in]  self          filter state (not changed)
 * @param[in]  other_B_nT    the other estimate, body frame [nT]
 * @param[in]  P_other_nT2   its covariance [nT^2], symmetric positive semi-definite
 * @param[in]  chi2_max      the largest d' (P + P_o)^-1 d accepted, > 0 (a chi-square quantile of
 *                           3 degrees of freedom: 16.27 is its 0.999)
 * @param[out] bias_B_nT     the weighted estimate [nT]; untouched on failure
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_SINGULAR for a
 *         P + P_o that cannot be inverted; ADCS_ERR_RANGE for a chi2_max that is not positive, or
 *         two estimates further apart than it
 */
adcs_status_t adcs_biaskf_weighted(const adcs_biaskf_t *self, adcs_vec3_t other_B_nT, const adcs_mat3_t *P_other_nT2,
                                   double chi2_max, adcs_vec3_t *bias_B_nT);

/**
 * @brief The measurement corrected for the estimated bias: B_m - b^.
 * @param[in]  self          filter state
 * @param[in]  mag_meas_B_nT magnetometer measurement [nT]
 * @param[out] mag_corr_B_nT corrected measurement [nT]
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF
 */
adcs_status_t adcs_biaskf_correct(const adcs_biaskf_t *self, adcs_vec3_t mag_meas_B_nT,
                                  adcs_vec3_t *mag_corr_B_nT);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_BIASKF_H */
