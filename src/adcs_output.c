/**
 * @file adcs_output.c
 * @brief The output stage: one step's adcs_output_t, written whole from the state.
 */
#include "adcs_exec.h"

#include <math.h>
#include <string.h>

/**
 * The running filter's attitude block, the variances of its second block (the rate's in the EKFs, the
 * gyro bias's in the MEKF) and of the magnetometer bias it uses (the bias KF's beside the EKFs, its own
 * in the MEKF), and the MEKF's gyro-bias block (the tracker's beside the EKFs).
 */
static void covariances(const adcs_t *s, bool euler_ekf, adcs_mat3_t *p_att, adcs_vec3_t *var_second,
                        adcs_vec3_t *var_mag_bias, adcs_mat3_t *p_gyro_bias)
{
    (void)adcs_mekf_covariance_block(&s->mekf, 3U, p_gyro_bias);
    if (euler_ekf) {
        const double *p = (s->estimator == ADCS_EST_SVD_EKF) ? s->ekf.svd.core.P : s->ekf.conv.core.P;
        for (size_t i = 0U; i < 3U; i++) {
            for (size_t j = 0U; j < 3U; j++) {
                p_att->m[i][j] = p[(i * ADCS_EKF_EULER_NX) + j]; /* the attitude block leads in every filter */
            }
            var_second->v[i] = p[(i + 3U) * (ADCS_EKF_EULER_NX + 1U)];
            var_mag_bias->v[i] = s->biaskf.P_nT2.m[i][i];
        }
    } else {
        adcs_mat3_t p_mag_bias;
        (void)adcs_mekf_covariance_block(&s->mekf, 0U, p_att);
        (void)adcs_mekf_covariance_block(&s->mekf, 6U, &p_mag_bias);
        for (size_t i = 0U; i < 3U; i++) {
            var_second->v[i] = p_gyro_bias->m[i][i];
            var_mag_bias->v[i] = p_mag_bias.m[i][i];
        }
    }
}

void adcs_output_fill(const adcs_t *s, const adcs_wheels_cmd_t *cmd, const bool *valid, bool estimated,
                      adcs_output_t *out)
{
    adcs_output_t *o = out; /* written in place, every field: nothing of an earlier step is left */
    const bool euler_ekf = (s->estimator == ADCS_EST_SVD_EKF) || (s->estimator == ADCS_EST_CONV_EKF);
    adcs_mat3_t p_att;
    adcs_vec3_t var_second;
    adcs_vec3_t var_mag_bias;
    adcs_mat3_t p_gyro_bias;

    covariances(s, euler_ekf, &p_att, &var_second, &var_mag_bias, &p_gyro_bias);
    (void)memset(o, 0, sizeof(*o));
    (void)memcpy(o->wheel_torque_Nm, cmd->torque_Nm, sizeof(o->wheel_torque_Nm));
    (void)memcpy(o->wheel_radps, s->wheel_radps, sizeof(o->wheel_radps));
    o->mode = s->mode;
    o->estimator = s->estimator;
    o->estimated = estimated;
    o->q_BN = s->q_est_BN;
    o->euler = adcs_quat_to_euler321(s->q_est_BN);
    o->omega_B_radps = s->omega_est_B;
    o->att_cov_rad2 = p_att;
    for (size_t i = 0U; i < 3U; i++) {
        o->att_sigma_rad.v[i] = sqrt(p_att.m[i][i]);
        o->rate_sigma_radps.v[i] = sqrt(var_second.v[i]);
        o->mag_bias_B_nT.v[i] = euler_ekf ? s->biaskf.bias_B_nT.v[i] : s->mekf.bias_mag_nT.v[i];
        o->mag_bias_sigma_nT.v[i] = sqrt(var_mag_bias.v[i]);
        o->com_sigma_m.v[i] = sqrt(s->com.P_m2.m[i][i]);
        o->gyro_bias_sigma_radps.v[i] = s->mekf.started ? sqrt(p_gyro_bias.m[i][i]) : 0.0;
    }
    o->gyro_bias_B_radps = adcs_vec3_add(s->gyro_cal_B_radps, adcs_estimate_gyro_bias(s));
    o->com_B_m = s->com.r_cm_B_m;
    o->balance_mm = adcs_com_balance_mm(&s->com);
    o->masses_target_B_mm = s->masses_B_mm;
    o->masses_drive = s->bal_moves > 0U;
    o->balance_moves = s->bal_moves;
    o->q_cmd_RN = s->q_cmd_RN;
    o->q_target_RN = s->q_target_RN;
    o->att_error = adcs_attitude_error(s->q_est_BN, s->q_cmd_RN);
    o->torque_B_Nm = cmd->torque_B_Nm;
    o->torque_shortfall_B_Nm = cmd->shortfall_B_Nm;
    o->health = (valid[S_GYRO] ? ADCS_HEALTH_GYRO_OK : 0U) | (valid[S_ACCEL] ? ADCS_HEALTH_ACCEL_OK : 0U) |
               (valid[S_MAG] ? ADCS_HEALTH_MAG_OK : 0U) | (valid[S_SUN] ? ADCS_HEALTH_SUN_OK : 0U) |
               (valid[S_WHEEL] ? ADCS_HEALTH_WHEELS_OK : 0U) | (s->estimate_ok ? ADCS_HEALTH_ESTIMATE_OK : 0U) |
               (s->svd_degenerate ? ADCS_HEALTH_SVD_DEGENERATE : 0U) |
               (cmd->limited ? ADCS_HEALTH_TORQUE_LIMITED : 0U) |
               (s->gyro_calibrated ? ADCS_HEALTH_GYRO_CALIBRATED : 0U) |
               ((s->wheels.failed != 0U) ? ADCS_HEALTH_WHEEL_FAILED : 0U) |
               (s->bal_done ? ADCS_HEALTH_BALANCED : 0U) | (s->bal_failed ? ADCS_HEALTH_BALANCE_FAILED : 0U) |
               (s->stamp_refused ? ADCS_HEALTH_STAMP_REFUSED : 0U);
    o->counters = s->counters;
    o->last_cmd_id = s->last_cmd_id;
    o->last_cmd_result = s->last_cmd_result;
}
