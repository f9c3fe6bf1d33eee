/**
 * @file sim_plant.h
 * @brief The simulated air-bearing table: rigid-body dynamics with three
 *        body-axis reaction wheels, the gravity torque of the centre-of-mass
 *        offset, a constant disturbance torque and the bearing's tilt limit.
 *
 * Frames: N is local NED at the lab site (Earth rate neglected), B the body;
 * the attitude is q_BN (scalar last, A_BN maps N to B, doc/conventions.md).
 *
 * Dynamics (B components; W_i the speed of rotor i relative to the body, as its
 * tachometer reads it, a_i = e_i its axis):
 *   (J - I_w 1) dw/dt = -w x (J w + h_w) - sum_i tau_i a_i + N_g + N_d
 *   I_w (dW_i/dt + a_i . dw/dt) = tau_i,   tau_i = tau_m,i - f_i(W_i)   (the torque on rotor i)
 *   h_w = I_w sum_i W_i a_i,   dq/dt = 1/2 [w; 0] (x) q
 *   N_g = r_cm x (m g_B),  g_B = A_BN (0, 0, g)
 * J is the whole table's inertia, rotors included; the rotor's inertial rate about
 * its axis is W_i + w_i. The rotor's net torque tau_i reacts on the body (minus
 * sign), so with N_g = N_d = 0 the total angular momentum A_BN^T (J w + h_w) is
 * constant. Friction, the back-EMF and the dead band act on the relative W_i.
 *
 * Wheel motor (the T-Motor U7 KV420 figures of doc/validation.md): the
 * driver's torque set point tau_m follows the command through a first-order
 * lag (motor_time_constant_s), limited by the driver's current limit,
 * |tau_m| <= kt I_max; the torque the motor makes is tau_m further limited by
 * the back-EMF when it drives the wheel faster, I <= (V_bus - kt |W|) / R
 * (instantly: the electrical time constant is far below the step), so the
 * wheel cannot exceed V_bus / kt (9240 RPM at
 * 22 V and kt = 1/KV = 22.74 mN m/A). Friction f(W) = s_i (c_v W + c_c u / sqrt(1 + u^2)),
 * u = W / w_c (viscous plus a Coulomb term whose sign change is smoothed over w_c,
 * coulomb_smooth_radps, so RK4 sees a smooth right side; s_i the wheel's friction_scale).
 * Below deadband_radps a sensorless driver cannot commutate: it runs open loop and
 * makes deadband_gain of its torque there.
 *
 * Disturbances: N_d constant; the table's aerodynamic drag -c |w| w; the air
 * bearing's residual torque about the local vertical, tau_b A_BN (0, 0, 1).
 *
 * CoM offset: r_cm = r_cm0 + (m_b / M) d_balance, d_balance the displacement of
 * the fine balance masses along each body axis, moved by sim_plant_move_balance().
 *
 * Integration: fixed-step RK4 at dt_s, the wheel command held over a call,
 * the quaternion normalised after each step. The tilt of the body z axis from
 * the local vertical reaching tilt_limit_rad ends the run (touched_down).
 */
#ifndef SIM_PLANT_H
#define SIM_PLANT_H

#include <stdbool.h>

#include "adcs/adcs_quat.h"

#define SIM_WHEELS 3U  /**< wheels, one per body axis x, y, z */
#define SIM_G_MPS2 9.80665 /**< [m/s^2] standard gravity */

/** Wheel and motor parameters (one set for the three wheels). */
typedef struct {
    double inertia_kgm2;          /**< [kg m^2] rotor inertia about its axis */
    double kt_NmpA;               /**< [N m/A] torque constant (= back-EMF constant, V s/rad) */
    double current_max_A;         /**< [A] driver current limit */
    double bus_V;                 /**< [V] supply voltage */
    double resistance_ohm;        /**< [ohm] winding resistance */
    double viscous_Nm_per_radps;  /**< [N m/(rad/s)] viscous friction */
    double coulomb_Nm;            /**< [N m] Coulomb friction */
    double time_constant_s;       /**< [s] torque response, > 0 */
    double coulomb_smooth_radps;  /**< [rad/s] the Coulomb term's sign change is smoothed over this speed, > 0 */
    double deadband_radps;        /**< [rad/s] below this speed a sensorless driver cannot commutate (0: none) */
    double deadband_gain;         /**< inside the dead band the driver runs open loop: this fraction of its torque */
    double friction_scale[3];     /**< each wheel's true friction over the nominal (1: nominal) */
} sim_wheel_params_t;

/** Table parameters. */
typedef struct {
    adcs_mat3_t J_B_kgm2;         /**< [kg m^2] inertia of the whole table about the rotation centre, rotors
                                       included (the paper's figure, the flight software's J) */
    double mass_kg;               /**< [kg] table mass M */
    double balance_mass_kg;       /**< [kg] one fine balance mass m_b */
    bool gravity_torque;          /**< model N_g */
    adcs_vec3_t r_cm0_B_m;        /**< [m] CoM offset from the rotation centre with the masses at zero */
    adcs_vec3_t disturbance_B_Nm; /**< [N m] constant disturbance N_d */
    double drag_Nms2;             /**< [N m s^2] aerodynamic drag of the table: N_drag = -c |w| w */
    double bearing_torque_Nm;     /**< [N m] the air bearing's residual torque about the local vertical (down, z_N) */
    double tilt_limit_rad;        /**< [rad] the bearing touches down at this tilt from vertical */
    double masses_speed_mmps;     /**< [mm/s] the motorised fine masses' speed toward their target, > 0 */
    double masses_travel_mm;      /**< [mm] their travel, +- this per axis from zero */
    double rest_s;                /**< [s] until this time the table rests on its supports: the body held still
                                       at its initial attitude (its torques go to the ground), the rotors free;
                                       then the air lifts it, at rest (0: floating from the start) */
    double dt_s;                  /**< [s] RK4 step */
    sim_wheel_params_t wheel;     /**< the wheels */
} sim_plant_params_t;

/** Plant state. */
typedef struct {
    sim_plant_params_t p;            /**< parameters */
    adcs_mat3_t J_inv;               /**< (J - I_w 1)^-1: the body's inertia without the rotors' spin inertia */
    double inv_inertia;              /**< [1/(kg m^2)] 1 / I_w */
    double inv_time_constant;        /**< [1/s] 1 / the motor's time constant */
    double inv_resistance;           /**< [1/ohm] 1 / R */
    adcs_quat_t q_BN;                /**< attitude */
    adcs_vec3_t omega_BN_B_radps;    /**< [rad/s] body rate */
    adcs_vec3_t omega_dot_B_radps2;  /**< [rad/s^2] body angular acceleration, the last step's RK4 mean */
    double wheel_radps[SIM_WHEELS];  /**< [rad/s] rotor speeds relative to the body */
    double motor_Nm[SIM_WHEELS];     /**< [N m] the drivers' torque set points tau_m (before the back-EMF limit) */
    adcs_vec3_t balance_B_m;         /**< [m] balance-mass displacement d_balance */
    adcs_vec3_t balance_target_B_m;  /**< [m] where the motorised masses are driven (sim_plant_drive_masses) */
    double t_s;                      /**< [s] time since the start */
    bool touched_down;               /**< the tilt limit was reached */
    bool wheel_failed[SIM_WHEELS];   /**< an injected driver failure: no motor torque */
} sim_plant_t;

/** The paper's table and the wheel model's documented figures. */
void sim_plant_params_default(sim_plant_params_t *p);

/**
 * The defaults without wheel friction and without the tilt limit, with the CoM
 * offset r_cm_B_m (zero: no gravity torque): the ideal table of the library's
 * closed-loop tests.
 */
void sim_plant_params_ideal(sim_plant_params_t *p, adcs_vec3_t r_cm_B_m);

/**
 * @brief Start the plant at q_BN, w_B, all wheels at wheel_radps, masses at zero.
 * @return 0, or -1 for a singular J or a non-positive step, time constant, wheel inertia or resistance
 */
int sim_plant_init(sim_plant_t *s, const sim_plant_params_t *p, adcs_quat_t q_BN, adcs_vec3_t omega_B_radps,
                   double wheel_radps);

/**
 * @brief Advance by duration_s (a whole number of RK4 steps, at least one) with the
 *        wheel torque commands held. Stops early when the table touches down.
 * @param[in] cmd_Nm wheel torque commands [N m], SIM_WHEELS of them
 */
void sim_plant_advance(sim_plant_t *s, const double *cmd_Nm, double duration_s);

/** Current CoM offset r_cm [m], B. */
adcs_vec3_t sim_plant_r_cm_B_m(const sim_plant_t *s);
/** Move the fine balance masses by d_mm [mm] along the body axes, at once (by hand). */
void sim_plant_move_balance(sim_plant_t *s, adcs_vec3_t d_mm);
/** Drive the motorised masses toward target_mm [mm] per body axis (within their travel), at their speed. */
void sim_plant_drive_masses(sim_plant_t *s, adcs_vec3_t target_mm);
/** The wheels' momentum in body components [N m s]. */
adcs_vec3_t sim_plant_h_w_B_Nms(const sim_plant_t *s);
/** The direction of gravity (local down) in body components, A_BN (0, 0, 1). */
adcs_vec3_t sim_plant_down_B(const sim_plant_t *s);
/** Total angular momentum in N [N m s]. */
adcs_vec3_t sim_plant_H_N_Nms(const sim_plant_t *s);
/** Tilt of the body z axis from the local vertical [rad]. */
double sim_plant_tilt_rad(const sim_plant_t *s);

#endif /* SIM_PLANT_H */
