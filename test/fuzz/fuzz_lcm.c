/**
 * @file fuzz_lcm.c
 * @brief libFuzzer harness for the LCM link: the first byte picks what the rest
 *        becomes, then the OBC node (sim_node.h, on memq:// in this process)
 *        handles it:
 *          0  raw bytes on the sensor channel, unsigned and then signed with the
 *             key (the decoder, the tag, the session and seq checks, a step)
 *          1  raw bytes on the command channel (the decoder and the link's gate)
 *          2  a ground command built field by field from hostile numbers, signed
 *             with the key, for the run the OBC serves, with a fresh seq, so that
 *             it passes the gate and its values reach the executive's gate in the
 *             next step (a signed sample of that run; the first admits it)
 *          3  raw bytes through the telemetry, truth and actuator decoders, and
 *             the acknowledgement's guarded decoder (sim_lcm_decode_ack)
 *        Invariants: no sanitizer report; every acknowledgement decodes; the
 *        executive's torques finite and within the wheels' limit; every ground
 *        command accounted for (passed or refused with a counter).
 */
#define _POSIX_C_SOURCE 200809L

#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_util.h"
#include "sim_node.h"
#include "sim_scenario.h"

static const uint8_t KEY[SIM_LINK_KEY_BYTES] = {7, 1, 4, 2, 8, 5, 7, 1, 4, 2, 8, 5, 7, 1, 4, 2,
                                                8, 5, 7, 1, 4, 2, 8, 5, 7, 1, 4, 2, 8, 5, 7, 1};
static lcm_t *g_lcm;
static sim_obc_node_t g_node;
static int64_t g_seq;
static const int64_t TABLE_SESSION = 4242; /* the harness's table run */
static long g_acks;

static void on_ack(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    adcs_cmd_ack_t m;
    (void)channel;
    (void)user;
    if (sim_lcm_decode_ack(rbuf->data, (int)rbuf->data_size, &m) < 0) {
        (void)fprintf(stderr, "fuzz_lcm: the OBC sent an acknowledgement that does not decode\n");
        abort();
    }
    adcs_cmd_ack_t_decode_cleanup(&m);
    g_acks++;
}

static void setup(void)
{
    static sim_scenario_t sc;
    adcs_config_t cfg;
    char err[256];

    (void)setenv("LCM_DEFAULT_URL", "memq://", 1);
    g_lcm = lcm_create("memq://");
    sim_scenario_default(&sc);
    sim_flight_config(&sc, &cfg);
    if ((g_lcm == NULL) ||
        (sim_obc_node_init(&g_node, g_lcm, "ADCS", &cfg, KEY, true, 1.0, err, sizeof(err)) != 0) ||
        (lcm_subscribe(g_lcm, g_node.ch.ack, on_ack, NULL) == NULL)) {
        abort();
    }
}

static void drain(void)
{
    while (lcm_handle_timeout(g_lcm, 0) > 0) {
    }
}

static void check_node(void)
{
    const sim_link_counters_t *c = &g_node.link;
    size_t i;

    for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
        double t = g_node.obc.out.wheel_torque_Nm[i];
        if (!isfinite(t) || (fabs(t) > (g_node.obc.adcs.config.wheels.max_torque_Nm * (1.0 + 1e-12)))) {
            (void)fprintf(stderr, "fuzz_lcm: torque %zu = %g\n", i, t);
            abort();
        }
    }
    if ((c->cmd_passed < 0) || (c->cmd_bad_tag < 0) || (c->cmd_malformed < 0) || (c->samples_malformed < 0) ||
        (c->samples_bad_tag < 0) || (c->samples_session < 0) || (c->cmd_session < 0)) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* a sample of the harness's run, signed: the one that admits it while the OBC serves none */
static void publish_sample(adcs_input_t *in, int64_t seq)
{
    adcs_sensor_sample_t s;
    uint8_t buf[1024];
    int n;

    sim_lcm_from_input(in, seq, &s);
    s.table_session = TABLE_SESSION;
    s.obc_session = (g_node.run_table_session == TABLE_SESSION) ? g_node.run_obc_session : g_node.obc_session;
    n = adcs_sensor_sample_t_encode(buf, 0, (int)sizeof(buf), &s);
    if ((n <= 0) || (sim_link_seal(buf, (size_t)n, KEY) != 0)) {
        abort();
    }
    (void)lcm_publish(g_lcm, g_node.ch.sensors, buf, (unsigned)n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes_t b = {data, size};
    uint8_t what;

    if (g_lcm == NULL) {
        setup();
    }
    if (size < 1U) {
        return 0;
    }
    what = (uint8_t)(fuzz_u8(&b) % 4U);
    if (what == 0U) {
        uint8_t buf[4096];
        size_t n = (b.n < sizeof(buf)) ? b.n : sizeof(buf);
        (void)lcm_publish(g_lcm, g_node.ch.sensors, b.p, (unsigned)b.n);
        (void)memcpy(buf, b.p, n);
        if (sim_link_seal(buf, n, KEY) == 0) {
            (void)lcm_publish(g_lcm, g_node.ch.sensors, buf, (unsigned)n);
        }
    } else if (what == 1U) {
        (void)lcm_publish(g_lcm, g_node.ch.command, b.p, (unsigned)b.n);
    } else if (what == 2U) {
        adcs_ground_cmd_t m;
        adcs_input_t in;
        size_t i;
        (void)memset(&m, 0, sizeof(m));
        m.seq = ++g_seq; /* only a signed command moves the gate's last seq */
        m.kind = (int8_t)fuzz_u8(&b);
        m.id = (int32_t)fuzz_u32(&b);
        m.mode = (int8_t)fuzz_u8(&b);
        for (i = 0U; i < 4U; i++) {
            m.q_target_RN[i] = fuzz_double(&b, 1.0);
        }
        for (i = 0U; i < 3U; i++) {
            m.euler_target_rad[i] = fuzz_double(&b, 4.0);
            m.masses_moved_mm[i] = fuzz_double(&b, 2000.0);
        }
        m.slew_rate_radps = fuzz_double(&b, 0.5);
        m.estimator = (int8_t)fuzz_u8(&b);
        m.session = TABLE_SESSION;
        m.obc_session = g_node.obc_session; /* admits the run when the OBC serves none */
        if (sim_link_sign(&m, KEY) != 0) {
            abort();
        }
        (void)adcs_ground_cmd_t_publish(g_lcm, g_node.ch.command, &m);
        drain();
        /* the step that applies it: a plausible sample, one control period on */
        (void)memset(&in, 0, sizeof(in));
        in.t_s = 7.7e8 + (0.1 * (double)g_seq);
        in.gyro_B_radps = adcs_vec3(fuzz_double(&b, 0.1), fuzz_double(&b, 0.1), fuzz_double(&b, 0.1));
        in.gyro_t_s = in.t_s;
        in.gyro_valid = true;
        publish_sample(&in, g_node.last_seq + 1);
    } else {
        adcs_telemetry_t tm;
        adcs_table_truth_t tr;
        adcs_actuator_cmd_t ac;
        adcs_cmd_ack_t ak;
        int n = (int)b.n;
        (void)adcs_telemetry_t_decode(b.p, 0, n, &tm);
        (void)adcs_table_truth_t_decode(b.p, 0, n, &tr);
        (void)adcs_actuator_cmd_t_decode(b.p, 0, n, &ac);
        if (sim_lcm_decode_ack(b.p, n, &ak) >= 0) {
            adcs_cmd_ack_t_decode_cleanup(&ak);
        }
    }
    drain();
    check_node();
    return 0;
}
