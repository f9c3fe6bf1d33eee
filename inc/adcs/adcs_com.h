/**
 * @file adcs_com.h
 * @brief Online estimation of the table's centre-of-mass offset, its
 *        gravity torque, and the balancing correction.
 *
 * The table's total angular momentum H = J omega + h_w (body frame) changes
 * only by external torque; on the air bearing that is the gravity torque of
 * the centre-of-mass offset r_cm from the rotation centre (and small
 * disturbances):
 *   dH/dt + omega x H = m r_cm x g_B = -m g [u_B x] r_cm,   u_B = A_BN (0, 0, 1),
 * linear in r_cm. Between two samples, y = (H_k - H_k-1)/dt + omega x H (at
 * the midpoint) is a measurement of it, and a 3-state Kalman filter (random
 * walk q) estimates r_cm with its covariance. The wheels' torque is internal
 * and does not enter. At one attitude only the two components across gravity
 * are seen; tilting the table (a maneuver) makes the third observable.
 *
 * The torque m r_cm x g_B is fed forward to the controller (cancelled), and
 * the balancing correction is how far to move a fine balance mass m_b along
 * each body axis to bring the centre of mass to the rotation centre:
 * d = -r_cm M / m_b, M the table's mass.
 */
#ifndef ADCS_COM_H
#define ADCS_COM_H

#include <stdbool.h>

#include "adcs/adcs_math.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Tunables of the CoM estimator. */
typedef struct {
    double mass_kg;           /**< [kg] the table's mass, > 0 */
    double g_mps2;            /**< [m/s^2] gravity, > 0 */
    double sigma_torque_Nm;   /**< [N m] noise of the torque measurement y per axis, > 0 */
    double q_m2_per_s;        /**< [m^2/s] random walk of r_cm, >= 0 */
    double sigma_r0_m;        /**< [m] initial uncertainty of r_cm per axis, > 0 */
    double balance_mass_kg;   /**< [kg] one fine balance mass, > 0 */
    double max_dt_s;          /**< [s] longest interval between samples, > 0 */
    double move_sigma_frac;   /**< a mass move's uncertainty as a fraction of the CoM shift it makes, per axis:
                                   its square adds to the covariance, so that what was learnt before a move
                                   gives way to what is learnt after it, >= 0 */
} adcs_com_config_t;

/** Defaults: 22.61 kg, 9.80665 m/s^2, 2e-3 N m, q = (1e-7 m)^2/s, 100 um, 0.1 kg, 10 s, a move known to 20 %. */
extern const adcs_com_config_t adcs_com_config_default;

/** Estimator state; caller-owned. */
typedef struct {
    adcs_com_config_t config; /**< tunables */
    adcs_vec3_t r_cm_B_m;     /**< [m] centre-of-mass offset estimate, body frame */
    adcs_mat3_t P_m2;         /**< [m^2] its covariance */
    adcs_vec3_t H_prev_Nms;   /**< [N m s] total angular momentum at the previous sample */
    adcs_vec3_t omega_prev;   /**< [rad/s] body rate at the previous sample */
    adcs_vec3_t u_prev_B;     /**< gravity direction in body at the previous sample */
    bool have_prev;           /**< a previous sample is held */
    bool ready;               /**< set by adcs_com_init() */
} adcs_com_t;

/**
 * @brief Initialise: r_cm = 0 with sigma_r0.
 * @param[out] self   estimator
 * @param[in]  config tunables, or NULL for the defaults
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_RANGE (self untouched)
 */
adcs_status_t adcs_com_init(adcs_com_t *self, const adcs_com_config_t *config);

/**
 * @brief Drop the interval since the last sample: the next sample starts a new one and
 *        gives no measurement. For an interval in which the table was driven to
 *        accelerate (a slew's acceleration or braking): an inertia error dJ enters the
 *        measurement as dJ domega/dt, a false gravity torque, and fed forward, 1 um of
 *        r_cm error is about 2e-4 N m on the paper's table (1.8 deg against its PD).
 * @param[in,out] self estimator (nothing happens for NULL)
 */
void adcs_com_skip(adcs_com_t *self);

/**
 * @brief One sample: the measurement from this and the previous sample, then the KF update.
 * @param[in,out] self        estimator; untouched on failure
 * @param[in]     omega_BN_B  body rate [rad/s]
 * @param[in]     h_w_B_Nms   wheels' momentum [N m s]
 * @param[in]     J_B_kgm2    inertia [kg m^2]
 * @param[in]     u_down_B    gravity direction in body components, A_BN (0, 0, 1) (normalised here)
 * @param[in]     dt_s        time since the previous sample [s] (ignored for the first), 0 < dt <= max_dt_s
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE for dt;
 *         ADCS_ERR_DEGENERATE for a zero u_down_B
 */
adcs_status_t adcs_com_update(adcs_com_t *self, adcs_vec3_t omega_BN_B, adcs_vec3_t h_w_B_Nms,
                              adcs_mat3_t J_B_kgm2, adcs_vec3_t u_down_B, double dt_s);

/**
 * @brief The estimated gravity torque m g r_cm x u_down_B [N m] (feed it forward negated).
 * @param[in] self     estimator
 * @param[in] u_down_B gravity direction in body components (unit)
 * @return the torque; zero before init
 */
adcs_vec3_t adcs_com_torque(const adcs_com_t *self, adcs_vec3_t u_down_B);

/**
 * @brief The estimate weighted by how well it is known: each component r_i shrunk to
 *        r_i r_i^2 / (r_i^2 + P_ii). A component known to well within its sigma is kept whole;
 *        one within its own sigma of zero hardly at all.
 * @param[in] self estimator
 * @return r' [m], body frame; zero before init
 */
adcs_vec3_t adcs_com_offset_known(const adcs_com_t *self);

/**
 * @brief The gravity torque of the estimate weighted by how well it is known
 *        (adcs_com_offset_known), to feed forward, so that a noisy estimate (31 um with a sigma
 *        of 74 um) does not push the table.
 * @param[in] self     estimator
 * @param[in] u_down_B gravity direction in body components (unit)
 * @return the torque m g r' x u_down_B [N m]; zero before init
 */
adcs_vec3_t adcs_com_torque_known(const adcs_com_t *self, adcs_vec3_t u_down_B);

/**
 * @brief The balancing correction: -r_cm M / m_b per body axis [mm].
 * @param[in] self estimator
 * @return how far to move a fine balance mass along x, y, z [mm]; zero before init
 */
adcs_vec3_t adcs_com_balance_mm(const adcs_com_t *self);

/**
 * @brief The fine balance masses were moved by d_mm along the body axes: the
 *        centre of mass moved by (m_b / M) d, and the estimate moves with it; the
 *        covariance grows by (move_sigma_frac (m_b / M) d_i)^2 on each axis (a
 *        move is known only so well, and the estimate from before it, whose errors
 *        are the larger the larger the offset was, gives way).
 * @param[in,out] self estimator; untouched on failure
 * @param[in]     d_mm how far each mass was moved [mm], |component| <= 1e3
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE
 */
adcs_status_t adcs_com_masses_moved(adcs_com_t *self, adcs_vec3_t d_mm);

/**
 * @brief A motorised move of the masses by d_mm begins: the covariance grows as for
 *        adcs_com_masses_moved(), the estimate does not move yet (adcs_com_masses_stepped()
 *        moves it with the masses).
 * @param[in,out] self estimator; untouched on failure
 * @param[in]     d_mm the whole move [mm], |component| <= 1e3
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE
 */
adcs_status_t adcs_com_move_started(adcs_com_t *self, adcs_vec3_t d_mm);

/**
 * @brief The masses made one step of a motorised move: the estimate moves with them, by
 *        (m_b / M) step, the covariance unchanged.
 * @param[in,out] self    estimator; untouched on failure
 * @param[in]     step_mm how far each mass moved [mm], |component| <= 1e3
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE
 */
adcs_status_t adcs_com_masses_stepped(adcs_com_t *self, adcs_vec3_t step_mm);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_COM_H */
