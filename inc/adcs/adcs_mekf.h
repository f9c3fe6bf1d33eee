/**
 * @file adcs_mekf.h
 * @brief Markley's multiplicative EKF: the attitude quaternion with gyro and
 *        magnetometer biases, measured by the magnetometer and Sun vectors
 *        directly (Markley and Crassidis, "Fundamentals of Spacecraft
 *        Attitude Determination and Control", 2014, section 6.2).
 *
 * The global state is q_BN (scalar last, adcs_quat.h), the gyro bias
 * beta_B [rad/s] and the magnetometer bias b_B [nT]. The filter works on the
 * 9 error states dx = [dtheta, dbeta, db]: the true attitude is
 * A(q_BN) = exp(-[dtheta x]) A(q^_BN), i.e. q = dq(dtheta) (x) q^.
 *
 * Propagation, with the gyro as the input: omega^ = omega_meas - beta^, q^
 * propagated exactly (adcs_quat_propagate), and for the covariance
 *   Phi = [[exp(-[omega^ x] dt), -I dt, 0], [0, I, 0], [0, 0, I]],
 *   Q = [[(sv^2 dt + su^2 dt^3/3) I, -(su^2 dt^2/2) I, 0],
 *        [-(su^2 dt^2/2) I, su^2 dt I, 0], [0, 0, sb^2 dt I]]
 * with sv the gyro's angle random walk, su its bias random walk and sb the
 * magnetometer bias random walk.
 *
 * Measurements, each a 3-vector processed on its own (so a single vector
 * still corrects the two axes it sees):
 * - magnetometer m_B = A B_N + b + v [nT]: H = [[(A B_N) x], 0, I], R = sm^2 I, with the model
 *   taken to second order in the attitude error (the Gaussian second-order filter, Gelb, "Applied
 *   Optimal Estimation", 1974, section 6.1): with a = A B_N and P_t the attitude block of P, the
 *   predicted measurement is a + (1/2) (P_t - tr(P_t) I) a + b, and R adds the covariance of the
 *   second-order term (1/2) [dtheta x]^2 a, (1/2) tr(M_i P_t M_j P_t) with M_i = sym(e_i a^T) - a_i I.
 *   Both vanish as the attitude becomes known; at night, with the heading unknown to tens of degrees,
 *   the first-order model took the circle on which the heading and the bias lie for its tangent;
 * - Sun unit vector s_B = A s_N + v: H = [[(A s_N) x], 0, 0], R = ss^2 I
 *   (Shuster's model; the component along s is second order);
 * - gravity's direction (the accelerometer's specific force, up), the same way;
 * - a whole attitude (a Wahba solution): H = [I, 0, 0], R its covariance.
 * Each innovation is gated: d^2 = nu^T S^-1 nu above the chi-square gate
 * rejects the measurement, which is counted and not used. After each update
 * the attitude error is folded into q^ (reset) and dtheta is zero again; the
 * covariance update is in Joseph form and kept symmetric.
 */
#ifndef ADCS_MEKF_H
#define ADCS_MEKF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs/adcs_math.h"
#include "adcs/adcs_quat.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of error states. */
#define ADCS_MEKF_NX ((size_t)9U)

/** The covariance's stored elements: its upper triangle (it is symmetric to the bit). */
#define ADCS_MEKF_NP ((size_t)45U)

/** Tunables of the MEKF. */
typedef struct {
    double sigma_mag_nT;            /**< [nT] magnetometer noise per axis, > 0 */
    double sigma_sun_rad;           /**< [rad] Sun-sensor direction noise, > 0 */
    double sigma_v_rad_per_rts;     /**< [rad/sqrt(s)] gyro angle random walk, > 0 */
    double sigma_u_radps_per_rts;   /**< [rad/s/sqrt(s)] gyro bias random walk, >= 0 */
    double sigma_b_nT_per_rts;      /**< [nT/sqrt(s)] magnetometer bias random walk, >= 0 */
    double sigma_gyro_bias0_radps;  /**< [rad/s] initial gyro-bias sigma, > 0 */
    double sigma_mag_bias0_nT;      /**< [nT] initial magnetometer-bias sigma, > 0 */
    double gate_chi2;               /**< innovation gate on d^2 (3 degrees of freedom), > 0 */
    double max_dt_s;                /**< [s] longest propagation accepted, > 0 */
} adcs_mekf_config_t;

/** Defaults: sigma_m 100 nT, sigma_s 0.005 rad, gyro ARW 1e-4 rad/sqrt(s) (about three times
 *  what 1e-4 rad/s of white noise per sample, integrated at 10 Hz, gives: 3.1e-5), bias RW 1e-6,
 *  magnetometer-bias RW 1 nT/sqrt(s), initial sigmas 5e-4 rad/s (about 100 deg/h: a MEMS
 *  gyro's turn-on bias; a wider prior lets the first seconds' noisy estimate into the
 *  control, doc/validation.md) and 5000 nT, gate 16.27 (chi-square 99.9% for 3 dof), dt <= 10 s. */
extern const adcs_mekf_config_t adcs_mekf_config_default;

/** Filter state; caller-owned. */
typedef struct {
    adcs_mekf_config_t config;   /**< tunables */
    adcs_quat_t q_BN;            /**< attitude estimate, unit */
    adcs_vec3_t bias_gyro_radps; /**< [rad/s] gyro bias estimate, body frame */
    adcs_vec3_t bias_mag_nT;     /**< [nT] magnetometer bias estimate, body frame */
    double P_upper[ADCS_MEKF_NP]; /**< covariance of [dtheta (rad), dbeta (rad/s), db (nT)], 9 x 9 and exactly
                                       symmetric: its upper triangle row by row (adcs_mekf_covariance) */
    uint32_t rejected_mag;       /**< magnetometer samples refused by the gate */
    uint32_t rejected_sun;       /**< Sun samples refused by the gate */
    uint32_t rejected_grav;      /**< gravity directions refused by the gate */
    uint32_t rejected_att;       /**< attitude measurements refused by the gate */
    bool ready;                  /**< set by adcs_mekf_init() */
    bool started;                /**< set by adcs_mekf_start() */
} adcs_mekf_t;

/**
 * @brief Initialise (not started).
 * @param[out] self   filter state
 * @param[in]  config tunables, or NULL for the defaults
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_RANGE (self untouched)
 */
adcs_status_t adcs_mekf_init(adcs_mekf_t *self, const adcs_mekf_config_t *config);

/**
 * @brief Start from an attitude and its covariance (e.g. the Wahba solution), biases zero.
 * @param[in,out] self     initialised filter
 * @param[in]     q_BN     attitude, any non-zero norm
 * @param[in]     P_B_rad2 its covariance, body rotation-vector error [rad^2], SPD
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_DEGENERATE
 *         for a zero quaternion; ADCS_ERR_SINGULAR for a covariance that is not SPD
 */
adcs_status_t adcs_mekf_start(adcs_mekf_t *self, adcs_quat_t q_BN, adcs_mat3_t P_B_rad2);

/**
 * @brief Take over an outside magnetometer-bias estimate (for example an attitude-independent
 *        calibration's) when it is the more certain: the trace of its covariance below that of
 *        the filter's own bias block. The bias states become it with the covariance P_b, and the
 *        attitude and the gyro bias keep their distribution given the bias (a Gaussian's
 *        conditional): with G = P_rb P_bb^-1 their regression on the bias and d the new bias less
 *        the old, they move by G d, their covariance becomes P_rr - G P_br + G P_b G^T and their
 *        correlation with the bias G P_b. A heading learnt together with the filter's own bias
 *        moves with the new one.
 * @param[in,out] self    started filter; untouched on failure or when its own estimate is the
 *                        more certain
 * @param[in]     bias_nT the estimate [nT]
 * @param[in]     P_b_nT2 its covariance [nT^2], SPD
 * @return ADCS_OK (also when not taken); ADCS_ERR_NULL; ADCS_ERR_NOT_INIT (also before the
 *         start); ADCS_ERR_NANINF; ADCS_ERR_SINGULAR for a P_b that is not SPD, or a filter whose own
 *         bias block cannot be inverted
 */
adcs_status_t adcs_mekf_set_mag_bias(adcs_mekf_t *self, adcs_vec3_t bias_nT, adcs_mat3_t P_b_nT2);

/**
 * @brief Restart the attitude from a measurement, keeping the biases and their covariance
 *        (their correlation with the attitude is dropped): for when the attitude could not be
 *        propagated, as without the gyro, but the biases still hold.
 * @param[in,out] self     started filter; untouched on failure
 * @param[in]     q_BN     attitude, any non-zero norm
 * @param[in]     P_B_rad2 its covariance, body rotation-vector error [rad^2], SPD
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT (also before the start); otherwise as
 *         adcs_mekf_start()
 */
adcs_status_t adcs_mekf_restart_attitude(adcs_mekf_t *self, adcs_quat_t q_BN, adcs_mat3_t P_B_rad2);

/**
 * @brief Propagate over dt with the gyro measurement.
 * @param[in,out] self       filter state; untouched on failure
 * @param[in]     gyro_radps gyro measurement omega_BN_B [rad/s]
 * @param[in]     dt_s       step [s], 0 < dt <= max_dt_s
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT (also before the start); ADCS_ERR_NANINF;
 *         ADCS_ERR_RANGE for dt
 */
adcs_status_t adcs_mekf_predict(adcs_mekf_t *self, adcs_vec3_t gyro_radps, double dt_s);

/**
 * @brief Update with a magnetometer sample.
 * @param[in,out] self       filter state; untouched on failure or rejection (but the counter)
 * @param[in]     mag_B_nT   measured field, body frame [nT]
 * @param[in]     mag_N_nT   reference field (IGRF), reference frame [nT]
 * @param[out]    accepted   whether the gate let it in (may be NULL)
 * @return ADCS_OK (accepted or rejected); ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF;
 *         ADCS_ERR_SINGULAR for an innovation covariance that cannot be inverted
 */
adcs_status_t adcs_mekf_update_mag(adcs_mekf_t *self, adcs_vec3_t mag_B_nT, adcs_vec3_t mag_N_nT,
                                   bool *accepted);

/**
 * @brief Update with a Sun-sensor direction.
 * @param[in,out] self     filter state; untouched on failure or rejection (but the counter)
 * @param[in]     sun_B    measured direction, body frame (any non-zero length)
 * @param[in]     sun_N    reference direction (the ephemeris), reference frame (any non-zero length)
 * @param[out]    accepted whether the gate let it in (may be NULL)
 * @return as adcs_mekf_update_mag(); ADCS_ERR_DEGENERATE for a zero-length vector
 */
adcs_status_t adcs_mekf_update_sun(adcs_mekf_t *self, adcs_vec3_t sun_B, adcs_vec3_t sun_N,
                                   bool *accepted);

/**
 * @brief Update with gravity's direction: the accelerometer's specific force, which points
 *        up, N (0, 0, -1) in the table's NED frame, as the Sun's direction is used
 *        (H = [[(A u_N) x], 0, 0], R = sigma^2 I).
 * @param[in,out] self      filter state; untouched on failure or rejection (but the counter)
 * @param[in]     up_B      the specific force's direction, body frame (any non-zero length)
 * @param[in]     sigma_rad its direction noise [rad], > 0
 * @param[out]    accepted  whether the gate let it in (may be NULL)
 * @return as adcs_mekf_update_sun(); ADCS_ERR_RANGE for sigma_rad
 */
adcs_status_t adcs_mekf_update_gravity(adcs_mekf_t *self, adcs_vec3_t up_B, double sigma_rad, bool *accepted);

/**
 * @brief Update with a whole attitude (for example the Wahba solution): the measured
 *        dtheta = rotvec(q_meas (x) conj(q^)), H = [I, 0, 0], R = P_B_rad2.
 * @param[in,out] self      filter state; untouched on failure or rejection (but the counter)
 * @param[in]     q_meas_BN measured attitude, any non-zero norm
 * @param[in]     P_B_rad2  its covariance, body rotation-vector error [rad^2], SPD
 * @param[out]    accepted  whether the gate let it in (may be NULL)
 * @return as adcs_mekf_update_mag(); ADCS_ERR_DEGENERATE for a zero quaternion
 */
adcs_status_t adcs_mekf_update_attitude(adcs_mekf_t *self, adcs_quat_t q_meas_BN, adcs_mat3_t P_B_rad2,
                                        bool *accepted);

/**
 * @brief The covariance, whole.
 * @param[in]  self filter
 * @param[out] P    [rad^2, rad^2/s, rad nT, ...] 9 x 9 row-major, the order of the state
 *                  [dtheta, dbeta, db] (zero before adcs_mekf_start)
 * @return ADCS_OK; ADCS_ERR_NULL
 */
adcs_status_t adcs_mekf_covariance(const adcs_mekf_t *self, double *P);

/**
 * @brief One 3 x 3 block on the covariance's diagonal, read from the stored triangle (no 9 x 9 copy).
 * @param[in]  self    filter
 * @param[in]  first   the block's first state: 0 attitude [rad^2], 3 gyro bias [(rad/s)^2],
 *                     6 magnetometer bias [nT^2]
 * @param[out] P_block the block, symmetric (zero before adcs_mekf_start)
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_RANGE for a first state other than 0, 3 or 6
 */
adcs_status_t adcs_mekf_covariance_block(const adcs_mekf_t *self, size_t first, adcs_mat3_t *P_block);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_MEKF_H */
