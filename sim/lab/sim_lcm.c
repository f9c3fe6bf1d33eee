/**
 * @file sim_lcm.c
 * @brief Conversions between the LCM messages and the flight library's structs (see sim_lcm.h).
 */
#include "sim_lcm.h"

#include <stdio.h>
#include <string.h>

static void put3(double *dst, adcs_vec3_t v)
{
    dst[0] = v.v[0];
    dst[1] = v.v[1];
    dst[2] = v.v[2];
}

static adcs_vec3_t get3(const double *src)
{
    return adcs_vec3(src[0], src[1], src[2]);
}

void sim_lcm_from_input(const adcs_input_t *in, int64_t seq, adcs_sensor_sample_t *msg)
{
    size_t i;

    (void)memset(msg, 0, sizeof(*msg));
    msg->seq = seq;
    msg->t_s = in->t_s;
    put3(msg->gyro_B_radps, in->gyro_B_radps);
    msg->gyro_t_s = in->gyro_t_s;
    msg->gyro_valid = in->gyro_valid ? 1 : 0;
    put3(msg->accel_B_mps2, in->accel_B_mps2);
    msg->accel_t_s = in->accel_t_s;
    msg->accel_valid = in->accel_valid ? 1 : 0;
    put3(msg->mag_B_nT, in->mag_B_nT);
    msg->mag_t_s = in->mag_t_s;
    msg->mag_valid = in->mag_valid ? 1 : 0;
    put3(msg->sun_B, in->sun_B);
    msg->sun_t_s = in->sun_t_s;
    msg->sun_valid = in->sun_valid ? 1 : 0;
    for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
        msg->wheel_radps[i] = in->wheel_radps[i];
    }
    msg->wheel_t_s = in->wheel_t_s;
    msg->wheel_valid = in->wheel_valid ? 1 : 0;
}

void sim_lcm_to_input(const adcs_sensor_sample_t *msg, adcs_input_t *in)
{
    size_t i;

    (void)memset(in, 0, sizeof(*in));
    in->t_s = msg->t_s;
    in->gyro_B_radps = get3(msg->gyro_B_radps);
    in->gyro_t_s = msg->gyro_t_s;
    in->gyro_valid = msg->gyro_valid != 0;
    in->accel_B_mps2 = get3(msg->accel_B_mps2);
    in->accel_t_s = msg->accel_t_s;
    in->accel_valid = msg->accel_valid != 0;
    in->mag_B_nT = get3(msg->mag_B_nT);
    in->mag_t_s = msg->mag_t_s;
    in->mag_valid = msg->mag_valid != 0;
    in->sun_B = get3(msg->sun_B);
    in->sun_t_s = msg->sun_t_s;
    in->sun_valid = msg->sun_valid != 0;
    for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
        in->wheel_radps[i] = msg->wheel_radps[i];
    }
    in->wheel_t_s = msg->wheel_t_s;
    in->wheel_valid = msg->wheel_valid != 0;
}

void sim_lcm_telemetry(const adcs_output_t *out, const sim_link_counters_t *link, int64_t seq, double t_s,
                       adcs_telemetry_t *msg)
{
    const adcs_counters_t *c = &out->counters;
    size_t i;

    (void)memset(msg, 0, sizeof(*msg));
    msg->seq = seq;
    msg->t_s = t_s;
    msg->mode = (int8_t)out->mode;
    msg->estimator = (int8_t)out->estimator;
    for (i = 0U; i < 4U; i++) {
        msg->q_BN[i] = out->q_BN.q[i];
        msg->q_cmd_RN[i] = out->q_cmd_RN.q[i];
        msg->q_target_RN[i] = out->q_target_RN.q[i];
        msg->wheel_torque_Nm[i] = out->wheel_torque_Nm[i];
        msg->wheel_radps[i] = out->wheel_radps[i];
    }
    msg->euler_rad[0] = out->euler.roll_rad;
    msg->euler_rad[1] = out->euler.pitch_rad;
    msg->euler_rad[2] = out->euler.yaw_rad;
    put3(msg->omega_B_radps, out->omega_B_radps);
    msg->estimated = out->estimated ? 1 : 0;
    for (i = 0U; i < 9U; i++) {
        msg->att_cov_rad2[i] = out->att_cov_rad2.m[i / 3U][i % 3U];
    }
    put3(msg->att_sigma_rad, out->att_sigma_rad);
    put3(msg->rate_sigma_radps, out->rate_sigma_radps);
    put3(msg->mag_bias_B_nT, out->mag_bias_B_nT);
    put3(msg->gyro_bias_B_radps, out->gyro_bias_B_radps);
    put3(msg->gyro_bias_sigma_radps, out->gyro_bias_sigma_radps);
    put3(msg->mag_bias_sigma_nT, out->mag_bias_sigma_nT);
    put3(msg->com_B_m, out->com_B_m);
    put3(msg->com_sigma_m, out->com_sigma_m);
    put3(msg->balance_mm, out->balance_mm);
    msg->health = (int32_t)out->health;
    msg->counters[0] = (int32_t)c->gyro;
    msg->counters[1] = (int32_t)c->accel;
    msg->counters[2] = (int32_t)c->mag;
    msg->counters[3] = (int32_t)c->sun;
    msg->counters[4] = (int32_t)c->wheel;
    msg->counters[5] = (int32_t)c->commands;
    msg->counters[6] = (int32_t)c->accepted;
    msg->counters[7] = (int32_t)c->safe_entries;
    msg->counters[8] = (int32_t)c->estimator_resets;
    msg->counters[9] = (int32_t)c->safe_recoveries;
    msg->counters[10] = (int32_t)c->stamp_resyncs;
    msg->last_cmd_id = (int32_t)out->last_cmd_id;
    msg->last_cmd_result = (int8_t)out->last_cmd_result;
    if (link != NULL) {
        msg->link_cmd_passed = link->cmd_passed;
        msg->link_cmd_session = link->cmd_session;
        msg->link_cmd_bad_tag = link->cmd_bad_tag;
        msg->link_cmd_replayed = link->cmd_replayed;
        msg->link_cmd_malformed = link->cmd_malformed;
        msg->link_cmd_busy = link->cmd_busy;
        msg->link_samples_malformed = link->samples_malformed;
        msg->link_samples_lost = link->samples_lost;
        msg->link_samples_late = link->samples_late;
        msg->link_steps_refused = link->steps_refused;
        msg->link_samples_bad_tag = link->samples_bad_tag;
        msg->link_samples_session = link->samples_session;
    }
}

void sim_lcm_to_output(const adcs_telemetry_t *msg, adcs_output_t *out)
{
    adcs_counters_t *c = &out->counters;
    size_t i;

    (void)memset(out, 0, sizeof(*out));
    out->mode = (adcs_mode_t)msg->mode;
    out->estimator = (adcs_estimator_t)msg->estimator;
    out->q_BN = adcs_quat(msg->q_BN[0], msg->q_BN[1], msg->q_BN[2], msg->q_BN[3]);
    out->q_cmd_RN = adcs_quat(msg->q_cmd_RN[0], msg->q_cmd_RN[1], msg->q_cmd_RN[2], msg->q_cmd_RN[3]);
    out->q_target_RN = adcs_quat(msg->q_target_RN[0], msg->q_target_RN[1], msg->q_target_RN[2], msg->q_target_RN[3]);
    for (i = 0U; i < 4U; i++) {
        out->wheel_torque_Nm[i] = msg->wheel_torque_Nm[i];
        out->wheel_radps[i] = msg->wheel_radps[i];
    }
    out->euler.roll_rad = msg->euler_rad[0];
    out->euler.pitch_rad = msg->euler_rad[1];
    out->euler.yaw_rad = msg->euler_rad[2];
    out->omega_B_radps = get3(msg->omega_B_radps);
    out->estimated = msg->estimated != 0;
    for (i = 0U; i < 9U; i++) {
        out->att_cov_rad2.m[i / 3U][i % 3U] = msg->att_cov_rad2[i];
    }
    out->att_sigma_rad = get3(msg->att_sigma_rad);
    out->rate_sigma_radps = get3(msg->rate_sigma_radps);
    out->mag_bias_B_nT = get3(msg->mag_bias_B_nT);
    out->gyro_bias_B_radps = get3(msg->gyro_bias_B_radps);
    out->gyro_bias_sigma_radps = get3(msg->gyro_bias_sigma_radps);
    out->mag_bias_sigma_nT = get3(msg->mag_bias_sigma_nT);
    out->com_B_m = get3(msg->com_B_m);
    out->com_sigma_m = get3(msg->com_sigma_m);
    out->balance_mm = get3(msg->balance_mm);
    out->health = (uint32_t)msg->health;
    c->gyro = (uint32_t)msg->counters[0];
    c->accel = (uint32_t)msg->counters[1];
    c->mag = (uint32_t)msg->counters[2];
    c->sun = (uint32_t)msg->counters[3];
    c->wheel = (uint32_t)msg->counters[4];
    c->commands = (uint32_t)msg->counters[5];
    c->accepted = (uint32_t)msg->counters[6];
    c->safe_entries = (uint32_t)msg->counters[7];
    c->estimator_resets = (uint32_t)msg->counters[8];
    c->safe_recoveries = (uint32_t)msg->counters[9];
    c->stamp_resyncs = (uint32_t)msg->counters[10];
    out->last_cmd_id = (uint32_t)msg->last_cmd_id;
    out->last_cmd_result = (adcs_cmd_result_t)msg->last_cmd_result;
}

void sim_lcm_from_truth(const sim_truth_t *truth, int64_t seq, adcs_table_truth_t *msg)
{
    size_t i;

    (void)memset(msg, 0, sizeof(*msg));
    msg->seq = seq;
    msg->t_s = truth->t_s;
    for (i = 0U; i < 4U; i++) {
        msg->q_BN[i] = truth->q_BN.q[i];
    }
    put3(msg->omega_BN_B_radps, truth->omega_BN_B_radps);
    for (i = 0U; i < SIM_WHEELS; i++) {
        msg->wheel_radps[i] = truth->wheel_radps[i];
    }
    put3(msg->mag_bias_B_nT, truth->mag_bias_B_nT);
    msg->tilt_rad = truth->tilt_rad;
    put3(msg->r_cm_B_m, truth->r_cm_B_m);
}

void sim_lcm_to_truth(const adcs_table_truth_t *msg, sim_truth_t *truth)
{
    size_t i;

    (void)memset(truth, 0, sizeof(*truth));
    truth->t_s = msg->t_s;
    truth->q_BN = adcs_quat(msg->q_BN[0], msg->q_BN[1], msg->q_BN[2], msg->q_BN[3]);
    truth->omega_BN_B_radps = get3(msg->omega_BN_B_radps);
    for (i = 0U; i < SIM_WHEELS; i++) {
        truth->wheel_radps[i] = msg->wheel_radps[i];
    }
    truth->mag_bias_B_nT = get3(msg->mag_bias_B_nT);
    truth->tilt_rad = msg->tilt_rad;
    truth->r_cm_B_m = get3(msg->r_cm_B_m);
}

void sim_lcm_from_command(const adcs_command_t *cmd, int64_t seq, adcs_ground_cmd_t *msg)
{
    (void)memset(msg, 0, sizeof(*msg));
    msg->seq = seq;
    msg->kind = (int8_t)cmd->kind;
    msg->id = (int32_t)cmd->id;
    msg->mode = (int8_t)cmd->mode;
    msg->q_target_RN[0] = cmd->q_target_RN.q[0];
    msg->q_target_RN[1] = cmd->q_target_RN.q[1];
    msg->q_target_RN[2] = cmd->q_target_RN.q[2];
    msg->q_target_RN[3] = cmd->q_target_RN.q[3];
    msg->euler_target_rad[0] = cmd->euler_target.roll_rad;
    msg->euler_target_rad[1] = cmd->euler_target.pitch_rad;
    msg->euler_target_rad[2] = cmd->euler_target.yaw_rad;
    msg->slew_rate_radps = cmd->slew_rate_radps;
    msg->estimator = (int8_t)cmd->estimator;
    put3(msg->masses_moved_mm, cmd->masses_moved_mm);
}

void sim_lcm_to_command(const adcs_ground_cmd_t *msg, adcs_command_t *cmd)
{
    (void)memset(cmd, 0, sizeof(*cmd));
    /* an enumeration out of its range becomes one the gate names as unknown */
    cmd->kind = ((msg->kind >= 0) && (msg->kind <= 6)) ? (adcs_cmd_kind_t)msg->kind : (adcs_cmd_kind_t)99;
    cmd->id = (uint32_t)msg->id;
    cmd->mode = ((msg->mode >= 0) && (msg->mode <= (int8_t)ADCS_MODE_BALANCE)) ? (adcs_mode_t)msg->mode : (adcs_mode_t)99;
    cmd->q_target_RN = adcs_quat(msg->q_target_RN[0], msg->q_target_RN[1], msg->q_target_RN[2], msg->q_target_RN[3]);
    cmd->euler_target.roll_rad = msg->euler_target_rad[0];
    cmd->euler_target.pitch_rad = msg->euler_target_rad[1];
    cmd->euler_target.yaw_rad = msg->euler_target_rad[2];
    cmd->slew_rate_radps = msg->slew_rate_radps;
    cmd->estimator = ((msg->estimator >= 0) && (msg->estimator <= 2)) ? (adcs_estimator_t)msg->estimator
                                                                      : (adcs_estimator_t)99;
    cmd->masses_moved_mm = get3(msg->masses_moved_mm);
}

int sim_lcm_decode_ack(const void *buf, int len, adcs_cmd_ack_t *msg)
{
    /* the layout before the string: hash (8), seq (8), id (4), accepted (1), result (1); after it
     * the session (8) and the tag (32): the whole message must be there, or the decoder would fail
     * after it had allocated the string, and leak it */
    const int str_at = 8 + 8 + 4 + 1 + 1;
    const int tag_len = 8 + (int)sizeof(msg->tag);
    const uint8_t *b = buf;
    int32_t slen;

    if ((buf == NULL) || (msg == NULL) || (len < (str_at + 4 + tag_len))) {
        return -1;
    }
    slen = (int32_t)(((uint32_t)b[str_at] << 24) | ((uint32_t)b[str_at + 1] << 16) | ((uint32_t)b[str_at + 2] << 8) |
                     (uint32_t)b[str_at + 3]);
    if ((slen < 1) || (slen > (len - (str_at + 4 + tag_len))) || (b[str_at + 4 + slen - 1] != 0U)) {
        return -1;
    }
    return adcs_cmd_ack_t_decode(buf, 0, len, msg);
}

long long sim_lcm_refused_commands(const adcs_telemetry_t *msg)
{
    return (long long)msg->link_cmd_session + (long long)msg->link_cmd_bad_tag + (long long)msg->link_cmd_replayed +
           (long long)msg->link_cmd_malformed + (long long)msg->link_cmd_busy + (long long)msg->counters[5];
}

/** The names of the health bits set in h, joined by sep, into buf. */
void sim_lcm_health_names(uint32_t h, const char *sep, char *buf, size_t n)
{
    size_t used = 0U;

    buf[0] = '\0';
    for (uint32_t bit = 1U; (bit != 0U) && (bit <= ADCS_HEALTH_STAMP_REFUSED); bit <<= 1U) {
        if ((h & bit) != 0U) {
            int w = snprintf(buf + used, n - used, "%s%s", (used > 0U) ? sep : "", adcs_health_bit_name(bit));
            used = ((w > 0) && ((size_t)w < (n - used))) ? (used + (size_t)w) : used;
        }
    }
}

/** UTC of telemetry time t_s (J2000 seconds) as YYYY-MM-DD HH:MM:SS.ss. */
void sim_lcm_utc_text(double t_s, char *buf, size_t n)
{
    adcs_utc_t u;

    if (adcs_time_utc_from_jd(ADCS_JD_J2000 + (t_s / 86400.0), &u) == ADCS_OK) {
        (void)snprintf(buf, n, "%04d-%02d-%02d %02d:%02d:%05.2f", u.year, u.month, u.day, u.hour, u.minute, u.second);
    } else {
        (void)snprintf(buf, n, "t = %.2f s", t_s);
    }
}
