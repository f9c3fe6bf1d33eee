/**
 * @file adcs_dob.h
 * @brief A disturbance-torque observer: the torque on the table that the control did not
 *        command (unknown wheel friction, the CoM residual's gravity torque, drag, the
 *        bearing's torque, the inertia's error), estimated from the gyro and cancelled.
 *
 * The body's equation, J the inertia, h_w the wheels' momentum, tau the body torque the
 * wheels were commanded to make over the last step and d the disturbance:
 *   J domega/dt = tau + d - omega x (J omega + h_w).
 * Between two gyro samples omega_k-1, omega_k (dt apart) that gives a sample of d,
 *   z = J (omega_k - omega_k-1) / dt + omega_m x (J omega_m + h_w) - tau_k-1,
 * omega_m their mean, and the estimate follows it through a first-order low-pass of time
 * constant T: d += dt / (T + dt) (z - d), each component held within +-max_torque_Nm. A
 * constant gyro bias b cancels in the difference but leaves b x h_w in the gyroscopic term:
 * the rate given is the bias-corrected one. The gyro's noise sigma (per sample) leaves
 * about J sqrt(2) sigma / T of noise in d: T trades that against how fast a new disturbance
 * (a wheel's friction changing sign) is cancelled.
 *
 * A gyro axis that repeats its raw reading exactly (stuck_samples samples in a row; a live
 * MEMS gyro's noise does not) would make every commanded torque look cancelled by a
 * disturbance, and the observer would integrate the command away: while one does, d is held.
 *
 * The controller adds -d to its torque (adcs_modes.c); the estimator's model adds +d to the
 * known torque. Every torque is in body components [N m].
 */
#ifndef ADCS_DOB_H
#define ADCS_DOB_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_math.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Tunables of the observer. */
typedef struct {
    double time_constant_s; /**< [s] the low-pass's time constant T, > 0 */
    double max_torque_Nm;   /**< [N m] each component of d within +- this, > 0 */
    double max_dt_s;        /**< [s] a longer gap between samples starts again (no sample), > 0 */
    uint32_t stuck_samples; /**< an axis repeating its reading this many samples in a row holds d, >= 2 */
} adcs_dob_config_t;

/** Defaults: T = 5 s, 5 mN m, 1 s, 5 samples. */
extern const adcs_dob_config_t adcs_dob_config_default;

/** Observer state; caller-owned. */
typedef struct {
    adcs_dob_config_t config;       /**< tunables */
    adcs_vec3_t d_B_Nm;             /**< [N m] the disturbance estimate, body frame */
    adcs_vec3_t omega_prev_B_radps; /**< [rad/s] the previous rate */
    adcs_vec3_t raw_prev_B_radps;   /**< [rad/s] the previous raw gyro reading (the stuck-axis test) */
    adcs_vec3_t torque_B_Nm;        /**< [N m] the body torque commanded since that sample */
    uint32_t repeat_run;            /**< samples in a row in which an axis repeated its reading */
    bool have_prev;                 /**< a previous sample is held */
    bool ready;                     /**< set by adcs_dob_init() */
} adcs_dob_t;

/**
 * @brief Initialise: d = 0, no previous sample.
 * @param[out] self   observer
 * @param[in]  config tunables, or NULL for the defaults
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_RANGE (self untouched)
 */
adcs_status_t adcs_dob_init(adcs_dob_t *self, const adcs_dob_config_t *config);

/**
 * @brief One gyro sample: the disturbance sample since the previous one, and the low-pass.
 * @param[in,out] self          observer; on a non-finite result d is kept and the sample dropped
 * @param[in]     omega_B_radps body rate [rad/s], the gyro corrected by its bias estimate
 * @param[in]     raw_B_radps   the gyro's reading as it came [rad/s], for the stuck-axis test
 * @param[in]     h_w_B_Nms     wheels' momentum [N m s]
 * @param[in]     J_B_kgm2      inertia [kg m^2]
 * @param[in]     dt_s          [s] since the previous sample, > 0
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF for a non-finite input;
 *         ADCS_ERR_RANGE for dt_s not in (0, max_dt_s] (the sample starts again, d kept)
 */
adcs_status_t adcs_dob_update(adcs_dob_t *self, adcs_vec3_t omega_B_radps, adcs_vec3_t raw_B_radps,
                              adcs_vec3_t h_w_B_Nms, adcs_mat3_t J_B_kgm2, double dt_s);

/**
 * @brief The body torque commanded from now to the next sample [N m] (what the wheels make).
 * @param[in,out] self        observer (nothing happens for NULL or a non-finite torque, which
 *                            drops the held sample instead)
 * @param[in]     torque_B_Nm the torque
 */
void adcs_dob_commanded(adcs_dob_t *self, adcs_vec3_t torque_B_Nm);

/**
 * @brief Forget the previous sample (a gap in the gyro): the next one starts again; d is kept.
 * @param[in,out] self observer (nothing happens for NULL)
 */
void adcs_dob_gap(adcs_dob_t *self);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_DOB_H */
