/**
 * @file adcs_balance.c
 * @brief Automatic balancing, mode BALANCE (adcs_balance_config_t in adcs.h).
 *
 * The executive points the table through three attitudes, each held once the slew has reached
 * it while the CoM estimator learns: level (the current yaw) for hold_s, then rolled by
 * +tilt_rad and by -tilt_rad for roll_hold_s each. Level, gravity's torque m g (r_y, -r_x, 0)
 * shows the horizontal offset; rolled by phi it is m g (r_y cos phi - r_z sin phi,
 * -r_x cos phi, r_x sin phi), which shows the vertical one too, and the second roll hands back
 * to the table the momentum the first stored in the wheels (an air-bearing table cannot dump it).
 *
 * After the level hold the executive moves the fine masses against the horizontal estimate if
 * it is beyond tol_m, and against the vertical one too, as far as it is known
 * (adcs_com_offset_known), when that puts the CoM above the rotation centre by more than the PD
 * holds rolled, its smallest K_p over m g (such a table is an inverted pendulum whose small
 * motions show the offset at level, and rolling it would fill the wheels; a smaller vertical
 * offset is found by the rolls). After the two rolls it moves them against the whole estimate
 * if any component is beyond tol_m; else the table is balanced: health BALANCED, mode POINT
 * holding level.
 *
 * A move sets the masses' targets (the output's masses_target_B_mm, which the masses follow:
 * masses_drive) and widens the CoM covariance by it (adcs_com_move_started); the CoM estimate
 * then moves with the masses as the executive models them, toward their targets at their
 * speed (adcs_t.masses_at_B_mm, adcs_com_masses_stepped), and the executive waits for them
 * (the CoM estimator skips meanwhile: the torque it would see is the masses' in motion); then
 * the level hold again.
 *
 * It fails, to SAFE with health BALANCE_FAILED: when the gravity torque at level of the
 * estimate as far as it is known exceeds max_torque_fraction of the wheels' limit (they would
 * not hold the table long), when the attitude error from a reached set point passes
 * max_error_rad (they do not hold it now; not while the masses move), when a move would take a
 * mass beyond its travel, or after max_moves moves.
 */
#include "adcs_exec.h"

#include <math.h>

/** The phases. */
#define BAL_LEVEL 0U  /**< holding level */
#define BAL_ROLL 1U   /**< holding the roll by +tilt */
#define BAL_BACK 2U   /**< holding the roll by -tilt */
#define BAL_MOVE 3U   /**< the masses moving */
#define BAL_START 4U  /**< entered: the first hold starts with an estimate */

/** An attitude at the yaw of the current estimate, roll and pitch given [rad]. */
static void aim(adcs_t *s, double roll_rad, double pitch_rad)
{
    adcs_euler321_t e = adcs_quat_to_euler321(s->q_est_BN);

    e.roll_rad = roll_rad;
    e.pitch_rad = pitch_rad;
    adcs_guidance_retarget(s, adcs_euler321_to_quat(e));
}

void adcs_balance_start(adcs_t *s)
{
    s->bal_phase = BAL_START;
    s->bal_timer_s = 0.0;
    s->bal_done = false;
    s->bal_failed = false;
}

/** The end of balancing, failed: SAFE follows (adcs_modes_check_safe). */
static void fail(adcs_t *s)
{
    s->bal_failed = true;
}

/** The vertical component of the estimate as far as it is known [m]: what the level hold, which sees it
 *  only through the table's small motions, has learnt of it. */
static double known_vertical_m(const adcs_t *s)
{
    return adcs_com_offset_known(&s->com).v[2];
}

/** How far above the rotation centre the CoM may be for the PD to hold the table rolled: its smallest K_p over
 *  m g [m] (beyond it the table is an inverted pendulum stiffer than the PD). */
static double top_heavy_limit_m(const adcs_t *s)
{
    const adcs_vec3_t *kp = &s->config.pd.kp_Nm_per_rad;

    return fmin(fmin(kp->v[0], kp->v[1]), kp->v[2]) / (s->config.com.mass_kg * s->config.com.g_mps2);
}

/** Whether the level hold moves the vertical offset too: the estimate, weighted by how well it is known,
 *  puts the CoM above the centre by more than the PD holds rolled. */
static bool too_top_heavy(const adcs_t *s)
{
    return known_vertical_m(s) < -top_heavy_limit_m(s);
}

/** Move the masses against the estimate (after the level hold, its vertical component only for a table too
 *  top-heavy to roll, as far as it is known). */
static void move_masses(adcs_t *s, bool all)
{
    const adcs_balance_config_t *c = &s->config.balance;
    adcs_vec3_t d = adcs_com_balance_mm(&s->com);
    adcs_vec3_t total;
    double longest = 0.0;

    if (!all) {
        /* (too_top_heavy: r_z is not zero) */
        d.v[2] = too_top_heavy(s) ? (d.v[2] * (known_vertical_m(s) / s->com.r_cm_B_m.v[2])) : 0.0;
    }
    total = adcs_vec3_add(s->masses_B_mm, d);
    for (size_t i = 0U; i < 3U; i++) {
        longest = fmax(longest, fabs(d.v[i]));
    }
    if (!adcs_gate_masses_within_travel(s, total) || (s->bal_moves >= c->max_moves) ||
        (adcs_com_move_started(&s->com, d) != ADCS_OK)) {
        fail(s);
    } else {
        s->masses_B_mm = total;
        s->bal_moves++;
        s->bal_phase = BAL_MOVE;
        s->bal_timer_s = -(longest / c->masses_speed_mmps) - c->settle_s; /* counts up to 0 */
    }
}

/** Whether any component of the estimate (the vertical one only when `all`) is beyond the tolerance. */
static bool off_balance(const adcs_t *s, bool all)
{
    const double tol = s->config.balance.tol_m;
    const adcs_vec3_t *r = &s->com.r_cm_B_m;

    return (fabs(r->v[0]) > tol) || (fabs(r->v[1]) > tol) || (all && (fabs(r->v[2]) > tol));
}

/** The gravity torque at level of the estimate, each component weighted by how well it is known, against
 *  what the wheels hold (the weighting keeps an early, noisy estimate from failing the balancing). */
static bool too_large(const adcs_t *s)
{
    adcs_vec3_t t = adcs_com_torque_known(&s->com, adcs_vec3(0.0, 0.0, 1.0));

    return adcs_vec3_norm(t) > (s->config.balance.max_torque_fraction * s->wheels.config.max_torque_Nm);
}

/** A hold's end: the decision it leads to. */
static void decide(adcs_t *s)
{
    const adcs_balance_config_t *c = &s->config.balance;

    s->bal_timer_s = 0.0;
    if (s->bal_phase == BAL_LEVEL) {
        if (off_balance(s, false) || too_top_heavy(s)) {
            move_masses(s, false);
        } else {
            s->bal_phase = BAL_ROLL;
            aim(s, c->tilt_rad, 0.0);
        }
    } else if (s->bal_phase == BAL_ROLL) {
        s->bal_phase = BAL_BACK;
        aim(s, -c->tilt_rad, 0.0);
    } else if (off_balance(s, true)) {
        move_masses(s, true);
    } else {
        /* balanced: hold level */
        s->bal_done = true;
        s->mode = ADCS_MODE_POINT;
        aim(s, 0.0, 0.0);
    }
}

/** The motorised masses' modelled motion over dt [s], toward their targets at their speed; the CoM estimate
 *  moves with them (so that what is fed forward is where they are, not where they go). */
static void step_masses(adcs_t *s, double dt)
{
    const double most_mm = s->config.balance.masses_speed_mmps * dt;
    adcs_vec3_t step = adcs_vec3(0.0, 0.0, 0.0);

    bool moving = false;

    for (size_t i = 0U; i < 3U; i++) {
        step.v[i] = fmax(-most_mm, fmin(most_mm, s->masses_B_mm.v[i] - s->masses_at_B_mm.v[i]));
        moving = moving || (step.v[i] != 0.0);
    }
    if (moving && (adcs_com_masses_stepped(&s->com, step) == ADCS_OK)) {
        s->masses_at_B_mm = adcs_vec3_add(s->masses_at_B_mm, step);
    }
}

void adcs_balance_step(adcs_t *s, double dt)
{
    step_masses(s, dt);
    if ((s->mode == ADCS_MODE_BALANCE) && !s->bal_failed && s->estimate_ok) {
        bool reached = (s->slew_w_radps == 0.0) && (adcs_quat_angle_between(s->q_cmd_RN, s->q_target_RN) == 0.0);
        if (s->bal_phase == BAL_START) {
            /* level at the estimate's yaw, at once: an unbalanced table cannot wait for a slew (the CoM
             * estimator learns nothing while the set point accelerates) */
            s->bal_phase = BAL_LEVEL;
            aim(s, 0.0, 0.0);
            s->q_cmd_RN = s->q_target_RN;
            s->slew_w_radps = 0.0;
        } else if ((s->bal_phase != BAL_MOVE) &&
                   (too_large(s) || (reached && (adcs_quat_angle_between(s->q_est_BN, s->q_cmd_RN) >
                                                 s->config.balance.max_error_rad)))) {
            fail(s); /* the wheels do not hold the table, or will not for long */
        } else if (s->bal_phase == BAL_MOVE) {
            s->slew_accelerated = true; /* the CoM estimator skips the interval */
            s->bal_timer_s += dt;
            if (s->bal_timer_s >= 0.0) {
                s->bal_phase = BAL_LEVEL;
                s->bal_timer_s = 0.0;
                aim(s, 0.0, 0.0);
            }
        } else if (reached) {
            const adcs_balance_config_t *c = &s->config.balance;
            s->bal_timer_s += dt;
            if (s->bal_timer_s >= ((s->bal_phase == BAL_LEVEL) ? c->hold_s : c->roll_hold_s)) {
                decide(s);
            }
        } else {
            /* slewing to the phase's attitude */
        }
    }
}
