/**
 * @file test_sim_lcm.c
 * @brief The LCM messages (sim/lab/types, sim/lab/sim_lcm): every type round-trips
 *        through its encoding; every truncation of an encoding and 20,000
 *        seeded random buffers are refused or decoded without a fault (the
 *        acknowledgement through sim_lcm_decode_ack: LCM 1.3.1's own string
 *        decoder trusts the wire's length); the
 *        flight structs survive the conversion; a sample published on memq://
 *        arrives whole. LCM_DEFAULT_URL is set to memq:// so that nothing here
 *        can reach a network.
 */
#define _POSIX_C_SOURCE 200809L

#include "test_util.h"

#include <lcm/lcm.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_lcm.h"
#include "sim_rng.h"

static adcs_input_t sample_input(void)
{
    adcs_input_t in;
    (void)memset(&in, 0, sizeof(in));
    in.t_s = 772146000.25;
    in.gyro_B_radps = adcs_vec3(1e-3, -2e-3, 3e-3);
    in.accel_B_mps2 = adcs_vec3(0.1, -0.2, -9.8);
    in.mag_B_nT = adcs_vec3(24605.0, 2576.5, 41180.25);
    in.sun_B = adcs_vec3(-0.279, 0.259, -0.925);
    in.wheel_radps[0] = 52.36;
    in.wheel_radps[1] = -10.0;
    in.wheel_radps[2] = 900.5;
    in.gyro_t_s = in.t_s;
    in.accel_t_s = in.t_s - 0.01;
    in.mag_t_s = in.t_s - 0.1;
    in.sun_t_s = in.t_s;
    in.wheel_t_s = in.t_s;
    in.gyro_valid = true;
    in.accel_valid = false;
    in.mag_valid = true;
    in.sun_valid = true;
    in.wheel_valid = true;
    return in;
}

static void test_sensor_sample_round_trip(void **state)
{
    adcs_input_t in = sample_input();
    adcs_input_t back;
    adcs_sensor_sample_t msg;
    adcs_sensor_sample_t dec;
    uint8_t buf[1024];
    int n;
    int len;
    (void)state;
    sim_lcm_from_input(&in, 42, &msg);
    n = adcs_sensor_sample_t_encoded_size(&msg);
    assert_true((n > 0) && (n <= (int)sizeof(buf)));
    assert_int_equal(adcs_sensor_sample_t_encode(buf, 0, n, &msg), n);
    assert_int_equal(adcs_sensor_sample_t_decode(buf, 0, n, &dec), n);
    assert_int_equal(dec.seq, 42);
    sim_lcm_to_input(&dec, &back);
    assert_memory_equal(&in, &back, sizeof(in)); /* every field, bit for bit */
    adcs_sensor_sample_t_decode_cleanup(&dec);
    /* every truncation is refused */
    for (len = 0; len < n; len++) {
        assert_true(adcs_sensor_sample_t_decode(buf, 0, len, &dec) < 0);
    }
}

static void test_other_types_round_trip_and_refuse_truncation(void **state)
{
    adcs_output_t out;
    adcs_telemetry_t tm;
    adcs_telemetry_t tm2;
    adcs_cmd_ack_t ack;
    adcs_cmd_ack_t ack2;
    adcs_ground_cmd_t gc;
    adcs_ground_cmd_t gc2;
    adcs_command_t cmd;
    uint8_t buf[2048];
    int n;
    int len;
    (void)state;
    (void)memset(&out, 0, sizeof(out));
    out.mode = ADCS_MODE_POINT;
    out.q_BN = adcs_quat(0.1, 0.2, 0.3, sqrt(1.0 - 0.14));
    out.com_B_m = adcs_vec3(28e-6, 22e-6, 17e-6);
    out.counters.safe_entries = 3U;
    out.health = 0x3FU;
    out.estimated = true;
    out.att_cov_rad2 = (adcs_mat3_t){{{4e-6, 1e-6, 2e-7}, {1e-6, 2e-6, -3e-7}, {2e-7, -3e-7, 9.0}}};
    out.wheel_radps[2] = -81.5;
    sim_lcm_telemetry(&out, NULL, 7, 1.5, &tm);
    n = adcs_telemetry_t_encoded_size(&tm);
    assert_int_equal(adcs_telemetry_t_encode(buf, 0, (int)sizeof(buf), &tm), n);
    (void)memset(&tm2, 0, sizeof(tm2));
    assert_int_equal(adcs_telemetry_t_decode(buf, 0, n, &tm2), n);
    assert_memory_equal(&tm, &tm2, sizeof(tm));
    assert_int_equal(tm2.counters[7], 3);
    assert_close(tm2.com_B_m[1], 22e-6, 0.0);
    {
        adcs_output_t back;
        sim_lcm_to_output(&tm2, &back);
        assert_true(back.estimated);
        assert_memory_equal(&back.att_cov_rad2, &out.att_cov_rad2, sizeof(out.att_cov_rad2)); /* row-major, whole */
        assert_memory_equal(back.wheel_radps, out.wheel_radps, sizeof(out.wheel_radps));
    }
    for (len = 0; len < n; len++) {
        assert_true(adcs_telemetry_t_decode(buf, 0, len, &tm2) < 0);
    }

    (void)memset(&gc, 0, sizeof(gc));
    gc.seq = 9;
    gc.kind = (int8_t)ADCS_CMD_TARGET_EULER;
    gc.id = 77;
    gc.euler_target_rad[0] = 0.5;
    gc.mode = 42; /* out of range: becomes a value the gate rejects */
    n = adcs_ground_cmd_t_encoded_size(&gc);
    assert_int_equal(adcs_ground_cmd_t_encode(buf, 0, (int)sizeof(buf), &gc), n);
    (void)memset(&gc2, 0, sizeof(gc2));
    assert_int_equal(adcs_ground_cmd_t_decode(buf, 0, n, &gc2), n);
    assert_memory_equal(&gc, &gc2, sizeof(gc));
    for (len = 0; len < n; len++) {
        assert_true(adcs_ground_cmd_t_decode(buf, 0, len, &gc2) < 0);
    }
    sim_lcm_to_command(&gc2, &cmd);
    assert_int_equal(cmd.kind, ADCS_CMD_TARGET_EULER);
    assert_int_equal(cmd.id, 77U);
    assert_close(cmd.euler_target.roll_rad, 0.5, 0.0);
    assert_true((int)cmd.mode > 3);
    gc2.kind = -5;
    sim_lcm_to_command(&gc2, &cmd);
    assert_true((int)cmd.kind > 6);

    ack.seq = 9;
    ack.id = 77;
    ack.accepted = 0;
    ack.result = (int8_t)ADCS_CMD_REJ_TILT;
    ack.text = (char *)"the target tilts the table beyond its limit";
    n = adcs_cmd_ack_t_encoded_size(&ack);
    assert_int_equal(adcs_cmd_ack_t_encode(buf, 0, (int)sizeof(buf), &ack), n);
    assert_int_equal(adcs_cmd_ack_t_decode(buf, 0, n, &ack2), n);
    assert_string_equal(ack2.text, ack.text);
    assert_int_equal(ack2.result, ADCS_CMD_REJ_TILT);
    adcs_cmd_ack_t_decode_cleanup(&ack2);
    for (len = 0; len < n; len++) { /* the raw decoder would leak the string of each of these */
        if (sim_lcm_decode_ack(buf, len, &ack2) >= 0) {
            fail_msg("a truncated acknowledgement of %d of %d bytes decoded", len, n);
        }
    }
}

static void test_ack_guard_refuses_bad_string_lengths(void **state)
{
    /* LCM 1.3.1's decoder mallocs whatever length the wire says: a negative one crashed
     * this test before the guard (AddressSanitizer: allocation-size-too-big) */
    adcs_cmd_ack_t ack;
    adcs_cmd_ack_t dec;
    uint8_t buf[256];
    int n;
    (void)state;
    ack.seq = 1;
    ack.id = 2;
    ack.accepted = 1;
    ack.result = 0;
    ack.text = (char *)"accepted";
    n = adcs_cmd_ack_t_encode(buf, 0, (int)sizeof(buf), &ack);
    assert_true(n > 0);
    assert_int_equal(sim_lcm_decode_ack(buf, n, &dec), n);
    assert_string_equal(dec.text, "accepted");
    adcs_cmd_ack_t_decode_cleanup(&dec);
    buf[22] = 0xFFU; /* length -1 ... */
    assert_int_equal(sim_lcm_decode_ack(buf, n, &dec), -1);
    buf[22] = 0x00U;
    buf[25] = 0xF0U; /* ... 240, beyond the buffer */
    assert_int_equal(sim_lcm_decode_ack(buf, n, &dec), -1);
    buf[25] = 9U; /* the right length, but the terminating NUL overwritten */
    buf[22 + 4 + 8] = (uint8_t)'!';
    assert_int_equal(sim_lcm_decode_ack(buf, n, &dec), -1);
    assert_int_equal(sim_lcm_decode_ack(buf, 10, &dec), -1);
    assert_int_equal(sim_lcm_decode_ack(NULL, 10, &dec), -1);
}

static void test_random_bytes_never_fault(void **state)
{
    /* under the sanitizers: a decoder reads nothing beyond the buffer and leaks nothing */
    sim_rng_t rng;
    uint8_t buf[600];
    int k;
    (void)state;
    sim_rng_seed(&rng, 7U);
    for (k = 0; k < 20000; k++) {
        int len = (int)(sim_rng_u64(&rng) % sizeof(buf));
        int i;
        adcs_sensor_sample_t s;
        adcs_telemetry_t t;
        adcs_ground_cmd_t g;
        adcs_cmd_ack_t a;
        adcs_actuator_cmd_t c;
        for (i = 0; i < len; i++) {
            buf[i] = (uint8_t)sim_rng_u64(&rng);
        }
        if ((k % 4) == 0) {
            /* a valid hash, so that the decoder goes on into the body */
            int64_t h = __adcs_cmd_ack_t_get_hash();
            (void)__int64_t_encode_array(buf, 0, 8, &h, 1);
            buf[8] = 0; /* seq ... then a string length from the random bytes */
        }
        if (adcs_sensor_sample_t_decode(buf, 0, len, &s) >= 0) {
            adcs_sensor_sample_t_decode_cleanup(&s);
        }
        if (adcs_telemetry_t_decode(buf, 0, len, &t) >= 0) {
            adcs_telemetry_t_decode_cleanup(&t);
        }
        if (adcs_ground_cmd_t_decode(buf, 0, len, &g) >= 0) {
            adcs_ground_cmd_t_decode_cleanup(&g);
        }
        if (sim_lcm_decode_ack(buf, len, &a) >= 0) { /* the raw decoder crashes here: see below */
            adcs_cmd_ack_t_decode_cleanup(&a);
        }
        if (adcs_actuator_cmd_t_decode(buf, 0, len, &c) >= 0) {
            adcs_actuator_cmd_t_decode_cleanup(&c);
        }
    }
}

typedef struct {
    int got;
    adcs_sensor_sample_t msg;
} rx_t;

static void on_sample(const lcm_recv_buf_t *rbuf, const char *channel, const adcs_sensor_sample_t *msg, void *user)
{
    rx_t *rx = user;
    (void)rbuf;
    (void)channel;
    rx->msg = *msg;
    rx->got++;
}

/* forged telemetry with every refusal counter at INT32_MAX: summed without signed overflow (UBSan
 * runs this test in the sanitizer build) */
static void test_refused_commands_sum_without_overflow(void **state)
{
    adcs_telemetry_t m;
    (void)state;
    (void)memset(&m, 0, sizeof(m));
    m.link_cmd_session = INT32_MAX;
    m.link_cmd_bad_tag = INT32_MAX;
    m.link_cmd_replayed = INT32_MAX;
    m.link_cmd_malformed = INT32_MAX;
    m.link_cmd_busy = INT32_MAX;
    m.counters[5] = INT32_MAX;
    assert_true(sim_lcm_refused_commands(&m) == (6LL * (long long)INT32_MAX));
    m.link_cmd_busy = 2;
    m.counters[5] = 3;
    m.link_cmd_session = 0;
    m.link_cmd_bad_tag = 0;
    m.link_cmd_replayed = 0;
    m.link_cmd_malformed = 0;
    assert_true(sim_lcm_refused_commands(&m) == 5LL);
}

static void test_memq_publish_subscribe(void **state)
{
    lcm_t *lcm;
    rx_t rx;
    adcs_input_t in = sample_input();
    adcs_sensor_sample_t msg;
    adcs_sensor_sample_t_subscription_t *sub;
    (void)state;
    assert_int_equal(setenv("LCM_DEFAULT_URL", "memq://", 1), 0);
    lcm = lcm_create(NULL);
    assert_non_null(lcm);
    (void)memset(&rx, 0, sizeof(rx));
    sub = adcs_sensor_sample_t_subscribe(lcm, SIM_LCM_CH_SENSORS, on_sample, &rx);
    assert_non_null(sub);
    sim_lcm_from_input(&in, 5, &msg);
    assert_int_equal(adcs_sensor_sample_t_publish(lcm, SIM_LCM_CH_SENSORS, &msg), 0);
    assert_true(lcm_handle_timeout(lcm, 1000) > 0);
    assert_int_equal(rx.got, 1);
    assert_int_equal(rx.msg.seq, 5);
    assert_close(rx.msg.mag_B_nT[2], 41180.25, 0.0);
    assert_int_equal(adcs_sensor_sample_t_unsubscribe(lcm, sub), 0);
    lcm_destroy(lcm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sensor_sample_round_trip),
        cmocka_unit_test(test_other_types_round_trip_and_refuse_truncation),
        cmocka_unit_test(test_ack_guard_refuses_bad_string_lengths),
        cmocka_unit_test(test_random_bytes_never_fault),
        cmocka_unit_test(test_refused_commands_sum_without_overflow),
        cmocka_unit_test(test_memq_publish_subscribe),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
