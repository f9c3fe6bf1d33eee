/**
 * @file adcs_wheels.h
 * @brief Reaction-wheel torque allocation with torque and speed limits.
 *
 * N wheels (3 or 4) with unit spin axes a_i in body components, the columns
 * of the 3 x N matrix A. A wheel torque tau_i (about a_i, accelerating the
 * wheel) reacts on the body as -A tau. For a wanted body torque T the wheel
 * torques are the minimum-norm tau = -A^T (A A^T)^-1 T.
 *
 * Limits: |tau_i| <= max_torque and, over the control period dt,
 * |w_i + tau_i dt / I_w| <= max_speed. When a command exceeds either, the
 * whole torque vector is scaled by the largest s in [0, 1] that satisfies
 * every limit, so that its direction is kept (no axis-by-axis clipping); the
 * shortfall T - s T is reported.
 *
 * Bearing friction: the motor must also overcome the friction that brakes each
 * wheel, f(w) = c w / sqrt(w^2 + w0^2) + v w (Coulomb c, smoothed below
 * w0 = 1 rad/s, and viscous v), or the wheels give the body less than it asked
 * and the PD holds the difference as an attitude error (f / K_p: 1.6 deg per
 * axis for the simulated table's 2e-4 N m). With a calibrated c and v the motor
 * command is tau_i + f(w_i), clamped to the torque limit; c = v = 0 (the
 * defaults) is no compensation.
 *
 * Online friction (friction_time_constant_s > 0): what the calibration leaves is
 * observed from the tachometers. Rotor i's inertial rate about a_i is w_i + a_i . omega
 * (w_i relative to the body), so over a step of dt the torque that did not accelerate it,
 *   f_i = tau_cmd,i - I_w ((w_i - w_i,prev) + a_i . (omega - omega_prev)) / dt,
 * less the calibrated f(w), is a sample of the residual friction (and of a motor
 * driver's lost torque, a dead band near zero speed), low-passed with that time constant
 * into r_i, each within +- max_torque (a sample implying more than twice max_torque is more than
 * any motor and friction make: a tachometer glitch, not learnt). The motor command is then tau_i + f(w_i) + r_i,
 * while the observer is current (its last step learnt; without the tachometers or the
 * gyro the stale r_i is held back, and the command is tau_i + f(w_i)).
 *
 * A failed wheel (fail_residual_Nm > 0): a dead driver makes no torque, so its r_i is the
 * command itself plus its friction, and the compensation adds r_i to the next command: r_i
 * grows by about (tau_i + friction) every time constant, toward the torque limit. A wheel
 * whose |r_i| reaches fail_residual_Nm is failed, latched until the next init: its bit is set
 * in `failed`, its r_i is no longer learnt or added. A healthy wheel's r_i is its unknown
 * friction (the simulated table's 2e-4 N m) or half a command inside a driver's dead band;
 * the default, a fifth of the torque limit, is well above both.
 */
#ifndef ADCS_WHEELS_H
#define ADCS_WHEELS_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_math.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most wheels. */
#define ADCS_WHEELS_MAX 4U
/** rad/s per RPM. */
#define ADCS_RADPS_PER_RPM (ADCS_PI / 30.0)

/** Tunables of the wheel set. */
typedef struct {
    uint32_t n;                           /**< number of wheels, 3..4 */
    adcs_vec3_t axis_B[ADCS_WHEELS_MAX];  /**< spin axes, body frame (normalised at init) */
    double inertia_kgm2;                  /**< [kg m^2] each wheel's inertia about its axis, > 0 */
    double max_torque_Nm;                 /**< [N m] each wheel's torque limit, > 0 */
    double max_speed_radps;               /**< [rad/s] each wheel's speed limit, > 0 */
    double friction_coulomb_Nm;           /**< [N m] each wheel's calibrated Coulomb friction, >= 0 (0: none) */
    double friction_viscous_Nms_per_rad;  /**< [N m s/rad] each wheel's calibrated viscous friction, >= 0 */
    double friction_time_constant_s;      /**< [s] the online friction observer's low-pass, >= 0 (0: none) */
    double fail_residual_Nm;              /**< [N m] an observed residual r_i this large marks wheel i failed,
                                               >= 0 (0: no detection) */
} adcs_wheels_config_t;

/** Defaults: three wheels on the body axes, 7.5e-4 kg m^2, 0.05 N m, 9240 RPM, no calibrated friction,
 *  the online friction observer at 1 s, a wheel failed at a residual of 0.01 N m. */
extern const adcs_wheels_config_t adcs_wheels_config_default;

/** The wheel set: its configuration and allocation matrix; caller-owned. */
typedef struct {
    adcs_wheels_config_t config;              /**< with unit axes */
    double alloc[ADCS_WHEELS_MAX * 3U];       /**< -A^T (A A^T)^-1, N x 3 row-major */
    double friction_Nm[ADCS_WHEELS_MAX];      /**< [N m] the observed residual friction r_i (online friction) */
    double speed_prev_radps[ADCS_WHEELS_MAX]; /**< [rad/s] the previous tachometer sample */
    double cmd_prev_Nm[ADCS_WHEELS_MAX];      /**< [N m] the motor commands since then */
    adcs_vec3_t omega_prev_B_radps;           /**< [rad/s] the body rate at that sample */
    bool have_prev;                           /**< a previous sample and command are held */
    bool observed;                            /**< the last tachometer step updated friction_Nm: only then is
                                                   it added to the commands (a gap holds it back, stale) */
    uint32_t failed;                          /**< bit i: wheel i failed (latched until init) */
    bool ready;                               /**< set by adcs_wheels_init() */
} adcs_wheels_t;

/** An allocation. */
typedef struct {
    double torque_Nm[ADCS_WHEELS_MAX]; /**< [N m] motor torque commands (first n used), friction compensation included */
    double net_Nm[ADCS_WHEELS_MAX];    /**< [N m] the torque that accelerates each wheel: the command less the
                                            friction it is to overcome (the speeds carried forward without
                                            tachometers) */
    adcs_vec3_t torque_B_Nm;           /**< [N m] the body torque they make */
    adcs_vec3_t shortfall_B_Nm;        /**< [N m] wanted minus made */
    double scale;                      /**< the common scale applied, 0..1 */
    bool limited;                      /**< scale < 1 */
} adcs_wheels_cmd_t;

/**
 * @brief Initialise the wheel set.
 * @param[out] self   wheel set
 * @param[in]  config tunables, or NULL for the defaults
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF; ADCS_ERR_RANGE (n, limits, a zero axis);
 *         ADCS_ERR_SINGULAR when the axes do not span three dimensions (self untouched)
 */
adcs_status_t adcs_wheels_init(adcs_wheels_t *self, const adcs_wheels_config_t *config);

/**
 * @brief Allocate a body torque to the wheels within their limits.
 * @param[in]  self        wheel set
 * @param[in]  torque_B_Nm wanted torque on the body [N m]
 * @param[in]  speed_radps the wheels' speeds [rad/s], n values
 * @param[in]  dt_s        control period [s], > 0
 * @param[out] cmd         the allocation
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE for dt
 */
adcs_status_t adcs_wheels_allocate(const adcs_wheels_t *self, adcs_vec3_t torque_B_Nm,
                                   const double *speed_radps, double dt_s, adcs_wheels_cmd_t *cmd);

/**
 * @brief Online friction: one tachometer sample against the motor commands since the
 *        previous one (adcs_wheels_commanded), and the low-pass of the residual friction.
 * @param[in,out] self          wheel set; nothing is learnt without a previous sample, or
 *                              when friction_time_constant_s is 0
 * @param[in]     speed_radps   the wheels' speeds relative to the body [rad/s], n values
 * @param[in]     omega_B_radps the body rate [rad/s]
 * @param[in]     dt_s          [s] since the previous sample, in (0, 1]
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF; ADCS_ERR_RANGE for dt
 *         (then the sample starts again)
 */
adcs_status_t adcs_wheels_observe(adcs_wheels_t *self, const double *speed_radps, adcs_vec3_t omega_B_radps,
                                  double dt_s);

/**
 * @brief The motor commands sent until the next tachometer sample (for adcs_wheels_observe).
 * @param[in,out] self wheel set (nothing happens for NULL)
 * @param[in]     cmd  the allocation sent, or NULL for none (a gap: the next sample starts again)
 */
void adcs_wheels_commanded(adcs_wheels_t *self, const adcs_wheels_cmd_t *cmd);

/**
 * @brief The wheels' angular momentum in body components: I_w sum w_i a_i [N m s].
 * @param[in] self        wheel set
 * @param[in] speed_radps the wheels' speeds [rad/s], n values
 * @return h_w in body components; zero when self or speeds are NULL
 */
adcs_vec3_t adcs_wheels_momentum(const adcs_wheels_t *self, const double *speed_radps);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_WHEELS_H */
