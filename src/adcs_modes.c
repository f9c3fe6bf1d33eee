/**
 * @file adcs_modes.c
 * @brief The mode logic: when a persisting fault sends the executive to SAFE, and the body
 *        torque each mode asks for (STANDBY none, RATE_DAMP and SAFE rate damping, POINT the
 *        PD on the slew's set point with its feed-forward).
 */
#include "adcs_exec.h"

#include <math.h>

/** Enter SAFE when a fault persists; leave it, to RATE_DAMP, once none has held for safe_recover_s. */
void adcs_modes_check_safe(adcs_t *s, bool estimator_started, double dt)
{
    const adcs_limits_t *l = &s->config.limits;
    bool wheel_high = false;
    bool fault;

    for (size_t i = 0U; i < s->wheels.config.n; i++) {
        wheel_high = wheel_high || (fabs(s->wheel_radps[i]) > (l->safe_wheel_fraction * s->wheels.config.max_speed_radps));
    }
    fault = (s->gyro_invalid_run >= l->safe_after_invalid_steps) || (s->no_tach_s >= l->safe_after_no_tach_s) ||
            (s->att_invalid_run >= l->safe_after_invalid_estimates) || (estimator_started && !s->estimate_ok) ||
            wheel_high || (s->wheels.failed != 0U) || s->bal_failed;
    if (fault && (s->mode != ADCS_MODE_SAFE)) {
        s->mode = ADCS_MODE_SAFE;
        s->counters.safe_entries++;
        s->safe_clear_s = 0.0;
        adcs_estimate_reset(s);
    } else if ((s->mode == ADCS_MODE_SAFE) && (l->safe_recover_s > 0.0)) {
        s->safe_clear_s = fault ? 0.0 : (s->safe_clear_s + dt);
        if (s->safe_clear_s >= l->safe_recover_s) {
            s->mode = ADCS_MODE_RATE_DAMP; /* the cause has cleared: damp, and let the ground point again */
            s->counters.safe_recoveries++;
            s->safe_clear_s = 0.0;
        }
    } else {
        /* not in SAFE, or SAFE ends only by command */
    }
}

/** The gravity torque of the CoM estimate that is fed forward (zero when it is not). */
adcs_vec3_t adcs_modes_known_torque(const adcs_t *s)
{
    adcs_vec3_t t = adcs_vec3(0.0, 0.0, 0.0);

    if (s->config.com_feedforward && s->estimate_ok) {
        t = adcs_com_torque_known(&s->com, adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_est_BN), adcs_vec3(0.0, 0.0, 1.0)));
    }
    return t;
}

/** The body torque the mode asks for. */
adcs_vec3_t adcs_modes_torque(adcs_t *s, const bool *valid, double dt)
{
    adcs_vec3_t t = adcs_vec3(0.0, 0.0, 0.0);
    adcs_vec3_t h_w = adcs_wheels_momentum(&s->wheels, s->wheel_radps);
    adcs_vec3_t zero = adcs_vec3(0.0, 0.0, 0.0);
    bool point_mode = (s->mode == ADCS_MODE_POINT) || (s->mode == ADCS_MODE_BALANCE);
    bool pointing = point_mode && s->estimate_ok;
    bool damping = ((s->mode == ADCS_MODE_RATE_DAMP) || (s->mode == ADCS_MODE_SAFE) || (point_mode && !s->estimate_ok)) &&
                   valid[S_GYRO];

    if (pointing) {
        adcs_vec3_t ff = zero;
        adcs_vec3_t omega_RN_B = zero;
        adcs_vec3_t omega_RN_R;
        adcs_vec3_t alpha_RN_R;
        if (adcs_guidance_slew(s, dt, &omega_RN_R, &alpha_RN_R)) {
            /* the set point's rate and acceleration in body components; J alpha fed forward */
            adcs_mat3_t A_BR = adcs_quat_to_dcm(adcs_quat_error(s->q_est_BN, s->q_cmd_RN));
            omega_RN_B = adcs_mat3_mul_vec(A_BR, omega_RN_R);
            ff = adcs_mat3_mul_vec(s->config.J_B_kgm2, adcs_mat3_mul_vec(A_BR, alpha_RN_R));
        }
        ff = adcs_vec3_sub(ff, adcs_modes_known_torque(s));
        if (s->config.disturbance_observer) {
            ff = adcs_vec3_sub(ff, s->dob.d_B_Nm); /* cancel what the commanded torque did not explain */
        }
        (void)adcs_pd_torque(&s->config.pd, s->q_est_BN, s->q_cmd_RN, s->omega_est_B, omega_RN_B,
                             s->config.J_B_kgm2, h_w, ff, &t);
    } else if (damping) {
        adcs_pd_config_t d;
        d = s->config.pd;
        d.kp_Nm_per_rad = zero; /* rate feedback only */
        (void)adcs_pd_torque(&d, adcs_quat_identity(), adcs_quat_identity(), s->omega_est_B, zero,
                             s->config.J_B_kgm2, h_w, zero, &t);
    } else {
        /* STANDBY, or no rate to damp: no torque */
    }
    return adcs_vec3_isfinite(t) ? t : zero;
}
