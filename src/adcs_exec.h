/**
 * @file adcs_exec.h
 * @brief The executive's rooms: what adcs.c and its room files share. Private to the
 *        library (not installed); the public API is adcs.h.
 *
 * A step (adcs.c) runs: input validation, the command gate (adcs_gate.c), the gyro's
 * integration and, at the estimator's rate, the estimation step, else the propagation
 * (adcs_estimate.c), the SAFE check and each mode's torque (adcs_modes.c, with the slew's
 * set point of adcs_guidance.c), the wheel allocation and the output (adcs_output.c).
 * Every function here takes a state whose configuration adcs_init() validated
 * (adcs_config.c) and non-NULL pointers: the checks are the public entry points'.
 */
#ifndef ADCS_EXEC_H
#define ADCS_EXEC_H

#include <stdbool.h>

#include "adcs/adcs.h"

/** Sensor indices of adcs_t.t_sensor_s and of a step's validity array. */
#define S_GYRO 0U
#define S_ACCEL 1U
#define S_MAG 2U
#define S_SUN 3U
#define S_WHEEL 4U
#define N_SENSORS 5U

/* ---- adcs_config.c ---------------------------------------------------------------- */

/**
 * @brief Validate a configuration (the executive's own fields, then each module's by initialising
 *        it): the whole of adcs_init()'s check, and with `into` the initialisation of its modules.
 * The two EKFs are initialised with the executive's inertia J_B_kgm2, whatever their own configs hold.
 * @param[in]  config the configuration (not written; it may be into's own)
 * @param[out] into   a zeroed state whose modules are initialised from config, or NULL: each module
 *                    is then initialised into a local of its own type, to be validated only
 * @param[out] bad    the first bad field, set only on failure
 * @return ADCS_OK, or the status of the first check that failed
 */
adcs_status_t adcs_config_check(const adcs_config_t *config, adcs_t *into, adcs_config_field_t *bad);

/* ---- adcs_gate.c ------------------------------------------------------------------ */

/**
 * @brief The command gate: check the command, apply it if it is accepted; count it and
 *        remember its id and result either way.
 * @param[in,out] s executive state
 * @param[in]     c the command
 */
void adcs_gate_command(adcs_t *s, const adcs_command_t *c);

/**
 * @brief Whether the fine masses at total_mm [mm] per body axis lie within their travel
 *        (limits.masses_travel_mm): the bound of a ground command's and of BALANCE's moves.
 * @param[in] s        executive state
 * @param[in] total_mm the positions the masses would have
 * @return true within +- the travel on every axis (false for a NaN)
 */
bool adcs_gate_masses_within_travel(const adcs_t *s, adcs_vec3_t total_mm);

/* ---- adcs_estimate.c -------------------------------------------------------------- */

/**
 * @brief Re-initialise the attitude estimators (SAFE entry, an estimator switch, a new
 *        time base); beside an Euler-angle EKF the gyro-bias tracker keeps its bias.
 * @param[in,out] s executive state
 */
void adcs_estimate_reset(adcs_t *s);

/**
 * @brief The estimator step: references, calibration attitude, magnetometer bias, the
 *        Wahba attitude, the gyro-bias tracker, the attitude filter, the CoM estimator, on
 *        the accelerometer's and magnetometer's means over the interval (their direction
 *        sigmas over sqrt n), whose sums then start again with the interval's other ones.
 * @param[in,out] s      executive state
 * @param[in]     sample this step's samples
 * @param[in]     valid  each sensor's validity this step (N_SENSORS)
 * @param[in]     dt     [s] the time since the last estimator step
 */
void adcs_estimate_step(adcs_t *s, const adcs_input_t *sample, const bool *valid, double dt);

/**
 * @brief The gyro's rotation over one step (the trapezoid), accumulated for the estimator.
 * @param[in,out] s     executive state
 * @param[in]     in    this step's samples
 * @param[in]     valid each sensor's validity this step
 * @param[in]     dt    [s] the step
 * @return [rad/s] the step's mean raw rate, body frame (zero without the gyro)
 */
adcs_vec3_t adcs_estimate_integrate_gyro(adcs_t *s, const adcs_input_t *in, const bool *valid, double dt);

/**
 * @brief Every step, after the gyro's integration: the accelerometer's and the magnetometer's valid sample added to
 *        its sum since the last estimator step, the sum first carried into this step's body
 *        frame by the step's gyro rotation (the magnetometer's less its bias estimate, which is
 *        fixed in the body), not carried while the turn-on gyro calibration is awaited (the table
 *        rests; adcs_estimate_awaiting_gyro_cal); a step without the gyro starts the sums again.
 * @param[in,out] s     executive state
 * @param[in]     in    this step's samples
 * @param[in]     valid each sensor's validity this step
 * @param[in]     rate  [rad/s] the step's mean raw rate (adcs_estimate_integrate_gyro)
 * @param[in]     dt    [s] the step
 */
void adcs_estimate_accumulate(adcs_t *s, const adcs_input_t *in, const bool *valid, adcs_vec3_t rate, double dt);


/**
 * @brief Between estimator steps: the attitude carried forward with the step's mean rate,
 *        the gyro bias removed.
 * @param[in,out] s     executive state
 * @param[in]     in    this step's samples
 * @param[in]     valid each sensor's validity this step
 * @param[in]     rate  [rad/s] the step's mean raw rate (adcs_estimate_integrate_gyro)
 * @param[in]     dt    [s] the step
 */
void adcs_estimate_propagate(adcs_t *s, const adcs_input_t *in, const bool *valid, adcs_vec3_t rate, double dt);

/**
 * @brief The gyro-bias estimate in use.
 * @param[in] s executive state
 * @return [rad/s] the MEKF's bias (as the estimator or the tracker), zero before it starts
 */
adcs_vec3_t adcs_estimate_gyro_bias(const adcs_t *s);

/**
 * @brief Whether the turn-on gyro calibration is still to run (configured, not yet done, STANDBY):
 *        the gyro's bias is unknown (the MPU-6050 allows 20 deg/s) and the table held at rest, so
 *        that nothing the magnetometer bias KF learns may come through that gyro (the interval means
 *        are not carried by it, and the filter's estimate is not its attitude).
 * @param[in] s executive state
 * @return true while it is awaited
 */
bool adcs_estimate_awaiting_gyro_cal(const adcs_t *s);

/**
 * @brief Whether the attitude estimator in use has started.
 * @param[in] s executive state
 * @return true once it has
 */
bool adcs_estimate_started(const adcs_t *s);

/* ---- adcs_balance.c --------------------------------------------------------------- */

/**
 * @brief BALANCE entered: the first phase, level at the current yaw.
 * @param[in,out] s executive state
 */
void adcs_balance_start(adcs_t *s);

/**
 * @brief BALANCE's step, before the mode's torque: the phase's hold, its decision, a move of
 *        the masses (adcs_balance.c).
 * @param[in,out] s  executive state
 * @param[in]     dt [s] the step
 */
void adcs_balance_step(adcs_t *s, double dt);

/* ---- adcs_guidance.c -------------------------------------------------------------- */

/**
 * @brief Entry into POINT: the set point starts at the estimate, at the table's rate
 *        toward the target.
 * @param[in,out] s executive state
 */
void adcs_guidance_start(adcs_t *s);

/**
 * @brief A new target (already within the gate's limits): the set point keeps the part of
 *        its rate that points to it.
 * @param[in,out] s           executive state
 * @param[in]     q_target_RN the new target, unit, scalar last
 */
void adcs_guidance_retarget(adcs_t *s, adcs_quat_t q_target_RN);

/**
 * @brief One step of the slew: the set point moved toward the target.
 * @param[in,out] s          executive state
 * @param[in]     dt         [s] the step
 * @param[out]    omega_RN_R [rad/s] the set point's rate, set-point components (when true is returned)
 * @param[out]    alpha_RN_R [rad/s^2] its acceleration, set-point components (when true is returned)
 * @return whether there is a feed-forward (the profile is on and the set point moving)
 */
bool adcs_guidance_slew(adcs_t *s, double dt, adcs_vec3_t *omega_RN_R, adcs_vec3_t *alpha_RN_R);

/* ---- adcs_modes.c ----------------------------------------------------------------- */

/**
 * @brief Enter SAFE when a fault persists (the estimators are reset on entry); leave it, to
 *        RATE_DAMP, once no cause has held for limits.safe_recover_s (counted).
 * @param[in,out] s                 executive state
 * @param[in]     estimator_started whether the estimator in use has started
 * @param[in]     dt                [s] this step
 */
void adcs_modes_check_safe(adcs_t *s, bool estimator_started, double dt);

/**
 * @brief The body torque the mode asks for.
 * @param[in,out] s     executive state (POINT moves the set point)
 * @param[in]     valid each sensor's validity this step
 * @param[in]     dt    [s] the control period
 * @return [N m] the body torque, body frame; always finite (zero otherwise)
 */
adcs_vec3_t adcs_modes_torque(adcs_t *s, const bool *valid, double dt);

/**
 * @brief The torque the executive knows acts on the body besides the wheels': the CoM
 *        estimate's gravity torque, weighted by how well it is known, when it is fed forward
 *        (config.com_feedforward) and an attitude estimate exists; else zero.
 * @param[in] s executive state
 * @return [N m] body frame
 */
adcs_vec3_t adcs_modes_known_torque(const adcs_t *s);

/* ---- adcs_output.c ---------------------------------------------------------------- */

/**
 * @brief One step's output, written whole.
 * @param[in]  s     executive state after the step
 * @param[in]  cmd   the wheel command of the step
 * @param[in]  valid each sensor's validity this step
 * @param[in]  estimated whether this step ran the estimator
 * @param[out] out   the output
 */
void adcs_output_fill(const adcs_t *s, const adcs_wheels_cmd_t *cmd, const bool *valid, bool estimated,
                      adcs_output_t *out);

#endif /* ADCS_EXEC_H */
