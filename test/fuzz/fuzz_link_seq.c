/**
 * @file fuzz_link_seq.c
 * @brief libFuzzer harness for the LCM link's liveness: the input is a sequence
 *        of messages, not one buffer. The first byte picks the node under test.
 *
 *        The OBC node (sim_node.h, on memq:// in this process): each following
 *        op, picked by a byte, is one of
 *          0  the valid table run's next sample (signed, in session, one period on)
 *          1  a sample with fields from the bytes (seq, time, a session from the
 *             valid run's, an old run's, the OBC's current or a random one),
 *             signed with the key, with another key, or not at all
 *          2  a ground command, the same way (session, seq, signature from the bytes)
 *          3  raw bytes on one of the six channels
 *          4  a new valid table run: a fresh session presenting the OBC's
 *          5  a message published before, again (a replay)
 *          6  the valid run's next command (signed, in session, seq above the last)
 *        Liveness: after every valid sample the node has stepped once more and
 *        answered it (an actuator command of that seq and session, verifying);
 *        after every valid command and the valid sample after it, an
 *        acknowledgement of it; its torques finite and within the limit.
 *
 *        The table node: a 3-s scenario with commands (mode, target, balance)
 *        run in lockstep against the OBC node, while on each sample an injector
 *        publishes messages built from the bytes on every channel (unsigned,
 *        signed with another key, or signed with the key for another session,
 *        or replays of earlier ones: what a sender without the key can do).
 *        Liveness and integrity: the run completes every step, and its summary
 *        is the in-process run's, bit for bit.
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

static const uint8_t KEY[SIM_LINK_KEY_BYTES] = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5, 8, 9, 7, 9, 3,
                                                2, 3, 8, 4, 6, 2, 6, 4, 3, 3, 8, 3, 2, 7, 9, 5};
static const uint8_t OTHER[SIM_LINK_KEY_BYTES] = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5, 8, 9, 7, 9, 3,
                                                  2, 3, 8, 4, 6, 2, 6, 4, 3, 3, 8, 3, 2, 7, 9, 4};

#define REPLAY_N 16U
#define MSG_MAX 2048U

typedef struct {
    char ch[SIM_NODE_CH_LEN];
    uint8_t data[MSG_MAX];
    unsigned len;
} saved_t;

/* what the harness hears and keeps: answers to check, messages to replay */
typedef struct {
    sim_channels_t ch;
    saved_t saved[REPLAY_N];
    size_t n_saved;
    int64_t want_seq;     /* the valid sample's seq an answer is awaited for */
    int64_t want_session; /* of the valid run */
    bool answered;
    int64_t want_ack_seq; /* the valid command's seq (0: none) */
    bool acked;
} ear_t;

static lcm_t *g_lcm;
static ear_t g_ear;

static void keep(ear_t *e, const char *channel, const void *data, unsigned len)
{
    saved_t *s = &e->saved[e->n_saved % REPLAY_N];
    if (len <= MSG_MAX) {
        (void)snprintf(s->ch, sizeof(s->ch), "%s", channel);
        (void)memcpy(s->data, data, len);
        s->len = len;
        e->n_saved++;
    }
}

static void on_any(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    ear_t *e = user;
    keep(e, channel, rbuf->data, rbuf->data_size);
    if (strcmp(channel, e->ch.actuators) == 0) {
        adcs_actuator_cmd_t m;
        if ((adcs_actuator_cmd_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m) == (int)rbuf->data_size) &&
            sim_link_opens(rbuf->data, rbuf->data_size, KEY) && (m.seq == e->want_seq) &&
            (m.table_session == e->want_session)) {
            e->answered = true;
        }
    } else if (strcmp(channel, e->ch.ack) == 0) {
        adcs_cmd_ack_t m;
        if (sim_lcm_decode_ack(rbuf->data, (int)rbuf->data_size, &m) < 0) {
            if (sim_link_opens(rbuf->data, rbuf->data_size, KEY)) {
                (void)fprintf(stderr, "fuzz_link_seq: the OBC sent an acknowledgement that does not decode\n");
                abort();
            }
            return; /* the harness's own raw bytes */
        }
        if ((e->want_ack_seq != 0) && (m.seq == e->want_ack_seq) && (m.session == e->want_session) &&
            sim_link_ack_verifies(&m, KEY)) {
            e->acked = true;
        }
        adcs_cmd_ack_t_decode_cleanup(&m);
    } else {
        /* kept for replays */
    }
}

static void drain(void)
{
    while (lcm_handle_timeout(g_lcm, 0) > 0) {
    }
}

/* an encoding of n bytes signed as asked (0 the key, 1 another key, 2 none), published on channel */
static void publish_as(const char *channel, uint8_t *buf, int n, uint8_t how)
{
    if (n <= 0) {
        abort();
    }
    if (how < 2U) {
        (void)sim_link_seal(buf, (size_t)n, (how == 0U) ? KEY : OTHER);
    }
    (void)lcm_publish(g_lcm, channel, buf, (unsigned)n);
}

/* a session picked by a byte: the valid run's, an old run's, the OBC's current, or from the bytes */
static int64_t pick_session(fuzz_bytes_t *b, const sim_obc_node_t *n, int64_t valid, int64_t old)
{
    uint8_t k = (uint8_t)(fuzz_u8(b) % 4U);
    int64_t s = (int64_t)(((uint64_t)fuzz_u32(b) << 32) | fuzz_u32(b));
    return (k == 0U) ? valid : ((k == 1U) ? old : ((k == 2U) ? n->obc_session : s));
}

typedef struct {
    int64_t session;     /* the valid run */
    int64_t obc_session; /* it was admitted under (or presents, before) */
    int64_t old_session; /* the run before it */
    int64_t seq;         /* its next sample */
    double t_s;
    int64_t cmd_seq;     /* its last command */
} valid_run_t;

static void valid_sample(sim_obc_node_t *n, valid_run_t *v, fuzz_bytes_t *b)
{
    adcs_sensor_sample_t s;
    adcs_input_t in;
    uint8_t buf[MSG_MAX];
    uint64_t steps = n->steps;

    (void)memset(&in, 0, sizeof(in));
    in.t_s = v->t_s;
    in.gyro_B_radps = adcs_vec3(fuzz_double(b, 0.05), fuzz_double(b, 0.05), fuzz_double(b, 0.05));
    in.gyro_t_s = v->t_s;
    in.gyro_valid = true;
    sim_lcm_from_input(&in, v->seq, &s);
    s.table_session = v->session;
    s.obc_session = v->obc_session;
    g_ear.want_seq = v->seq;
    g_ear.want_session = v->session;
    g_ear.answered = false;
    publish_as(n->ch.sensors, buf, adcs_sensor_sample_t_encode(buf, 0, (int)sizeof(buf), &s), 0U);
    drain();
    if ((n->steps != (steps + 1U)) || !g_ear.answered) {
        (void)fprintf(stderr, "fuzz_link_seq: a valid sample (seq %lld) was not stepped and answered\n",
                      (long long)v->seq);
        abort();
    }
    if (n->run_table_session == v->session) {
        v->obc_session = n->run_obc_session;
    }
    if ((g_ear.want_ack_seq != 0) && !g_ear.acked) {
        (void)fprintf(stderr, "fuzz_link_seq: a valid command (seq %lld) was not acknowledged\n",
                      (long long)g_ear.want_ack_seq);
        abort();
    }
    g_ear.want_ack_seq = 0;
    v->seq++;
    v->t_s += 0.1;
}

static void check_torques(const sim_obc_node_t *n)
{
    size_t i;
    for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
        double t = n->obc.out.wheel_torque_Nm[i];
        if (!isfinite(t) || (fabs(t) > (n->obc.adcs.config.wheels.max_torque_Nm * (1.0 + 1e-12)))) {
            abort();
        }
    }
}

static void obc_sequence(fuzz_bytes_t *b)
{
    static sim_scenario_t sc;
    static sim_obc_node_t n;
    adcs_config_t cfg;
    valid_run_t v;
    char err[256];
    uint8_t buf[MSG_MAX];
    const char *chans[6];
    int ops = 0;

    sim_scenario_default(&sc);
    sim_flight_config(&sc, &cfg);
    if (sim_obc_node_init(&n, g_lcm, "ADCS", &cfg, KEY, true, 1.0, err, sizeof(err)) != 0) {
        abort();
    }
    (void)memset(&v, 0, sizeof(v));
    v.session = 1001;
    v.old_session = 1000;
    v.obc_session = n.obc_session;
    v.t_s = 7.7e8;
    g_ear.want_ack_seq = 0;
    chans[0] = n.ch.sensors;
    chans[1] = n.ch.command;
    chans[2] = n.ch.telemetry;
    chans[3] = n.ch.actuators;
    chans[4] = n.ch.ack;
    chans[5] = n.ch.truth;
    valid_sample(&n, &v, b); /* admits the valid run */
    while ((b->n > 0U) && (ops++ < 200)) {
        uint8_t op = (uint8_t)(fuzz_u8(b) % 7U);
        if (op == 0U) {
            valid_sample(&n, &v, b);
        } else if (op == 1U) {
            adcs_sensor_sample_t s;
            adcs_input_t in;
            uint8_t how = (uint8_t)(fuzz_u8(b) % 3U);
            (void)memset(&in, 0, sizeof(in));
            in.t_s = v.t_s + fuzz_double(b, 30.0);
            in.gyro_B_radps = adcs_vec3(fuzz_double(b, 1.0), 0.0, 0.0);
            in.gyro_t_s = in.t_s;
            in.gyro_valid = true;
            sim_lcm_from_input(&in, v.seq + (int64_t)(int32_t)fuzz_u32(b), &s);
            s.table_session = pick_session(b, &n, v.session, v.old_session);
            s.obc_session = pick_session(b, &n, v.obc_session, n.obc_session);
            if ((how == 0U) && ((s.table_session != v.session) || (s.obc_session != v.obc_session))) {
                how = 1U; /* signed for another session by the key's holder would admit a run of its own */
            }
            publish_as(n.ch.sensors, buf, adcs_sensor_sample_t_encode(buf, 0, (int)sizeof(buf), &s), how);
            drain();
            if ((how == 0U) && (n.run_table_session == v.session)) {
                v.seq = n.last_seq + 1; /* a signed one of the run may be stepped: the run goes on from it */
                v.t_s = n.last_in.t_s + 0.1;
            }
        } else if ((op == 2U) || (op == 6U)) {
            adcs_command_t c;
            adcs_ground_cmd_t m;
            uint8_t how = (op == 6U) ? 0U : (uint8_t)(fuzz_u8(b) % 3U);
            (void)memset(&c, 0, sizeof(c));
            c.kind = (adcs_cmd_kind_t)(fuzz_u8(b) % 8U);
            c.mode = (adcs_mode_t)(fuzz_u8(b) % 6U);
            c.euler_target.pitch_rad = fuzz_double(b, 2.0);
            c.slew_rate_radps = fuzz_double(b, 0.1);
            if (op == 6U) {
                if (n.pending) {
                    continue; /* one per step: a second is refused as busy, by design */
                }
                v.cmd_seq = ((n.gate.last_seq > v.cmd_seq) ? n.gate.last_seq : v.cmd_seq) + 1;
                sim_lcm_from_command(&c, v.cmd_seq, &m);
                m.session = v.session;
                g_ear.want_ack_seq = v.cmd_seq;
                g_ear.acked = false;
            } else {
                sim_lcm_from_command(&c, (int64_t)(((uint64_t)fuzz_u32(b) << 32) | fuzz_u32(b)), &m);
                m.session = pick_session(b, &n, v.old_session, n.obc_session);
                if (how == 0U) {
                    how = 1U; /* hostile: no key */
                }
            }
            publish_as(n.ch.command, buf, adcs_ground_cmd_t_encode(buf, 0, (int)sizeof(buf), &m), how);
            drain();
        } else if (op == 3U) {
            const char *ch = chans[fuzz_u8(b) % 6U];
            size_t len = fuzz_u8(b);
            len = (len < b->n) ? len : b->n;
            (void)lcm_publish(g_lcm, ch, b->p, (unsigned)len);
            b->p += len;
            b->n -= len;
            drain();
        } else if (op == 4U) {
            v.old_session = v.session;
            v.session++;
            v.obc_session = n.obc_session; /* from its announcement */
            v.seq = 0;
            v.cmd_seq = 0;
            g_ear.want_ack_seq = 0;
            valid_sample(&n, &v, b);
        } else if (g_ear.n_saved > 0U) {
            const saved_t *s = &g_ear.saved[fuzz_u8(b) % ((g_ear.n_saved < REPLAY_N) ? g_ear.n_saved : REPLAY_N)];
            saved_t copy = *s; /* the callback may overwrite the slot */
            (void)lcm_publish(g_lcm, copy.ch, copy.data, copy.len);
            drain();
        } else {
            /* nothing to replay yet */
        }
        check_torques(&n);
    }
    valid_sample(&n, &v, b); /* and at the end it still answers */
    sim_obc_node_close(&n);
}

/* ---- the table node ---------------------------------------------------------- */

typedef struct {
    fuzz_bytes_t *b;
    sim_channels_t ch;
    int64_t session; /* the run under attack */
} injector_t;

static void on_sample(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    injector_t *j = user;
    adcs_sensor_sample_t s;
    uint8_t buf[MSG_MAX];
    int k;

    (void)channel;
    if ((adcs_sensor_sample_t_decode(rbuf->data, 0, (int)rbuf->data_size, &s) != (int)rbuf->data_size) ||
        !sim_link_opens(rbuf->data, rbuf->data_size, KEY) || ((j->session != 0) && (s.table_session != j->session))) {
        return; /* the injector's own */
    }
    j->session = s.table_session;
    for (k = 0; (k < 3) && (j->b->n > 0U); k++) {
        uint8_t op = (uint8_t)(fuzz_u8(j->b) % 5U);
        uint8_t how = (uint8_t)(1U + (fuzz_u8(j->b) % 2U)); /* another key, or none */
        bool other_session = (fuzz_u8(j->b) & 1U) != 0U;
        int64_t session = other_session ? (s.table_session ^ 0x5a5a) : s.table_session;
        if (other_session && (how == 1U)) {
            how = 0U; /* signed with the key, but another session's: a recording's */
        }
        if (op == 0U) {
            adcs_telemetry_t tm;
            static adcs_output_t zero;
            size_t i;
            sim_lcm_telemetry(&zero, NULL, s.seq + (int64_t)(fuzz_u8(j->b) % 3U), s.t_s, &tm);
            tm.mode = (int8_t)fuzz_u8(j->b);
            for (i = 0U; i < 3U; i++) {
                tm.balance_mm[i] = fuzz_double(j->b, 1000.0);
            }
            tm.cmd_last_seq = (int64_t)(((uint64_t)fuzz_u32(j->b) << 32) | fuzz_u32(j->b));
            tm.table_session = session;
            tm.obc_session = s.obc_session;
            publish_as(j->ch.telemetry, buf, adcs_telemetry_t_encode(buf, 0, (int)sizeof(buf), &tm), how);
        } else if (op == 1U) {
            adcs_actuator_cmd_t a;
            size_t i;
            (void)memset(&a, 0, sizeof(a));
            a.seq = s.seq + (int64_t)(fuzz_u8(j->b) % 3U);
            a.t_s = s.t_s;
            for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
                a.wheel_torque_Nm[i] = fuzz_double(j->b, 1.0);
            }
            a.masses_drive = (int8_t)fuzz_u8(j->b);
            a.table_session = session;
            publish_as(j->ch.actuators, buf, adcs_actuator_cmd_t_encode(buf, 0, (int)sizeof(buf), &a), how);
        } else if (op == 2U) {
            adcs_sensor_sample_t f = s;
            f.seq = s.seq + (int64_t)(fuzz_u8(j->b) % 3U);
            f.t_s = s.t_s + fuzz_double(j->b, 10.0);
            f.table_session = session;
            publish_as(j->ch.sensors, buf, adcs_sensor_sample_t_encode(buf, 0, (int)sizeof(buf), &f), how);
        } else if (op == 3U) {
            adcs_command_t c;
            adcs_ground_cmd_t m;
            (void)memset(&c, 0, sizeof(c));
            c.kind = ADCS_CMD_TARGET_EULER;
            c.euler_target.roll_rad = fuzz_double(j->b, 0.5);
            sim_lcm_from_command(&c, (int64_t)fuzz_u32(j->b), &m);
            m.session = session;
            publish_as(j->ch.command, buf, adcs_ground_cmd_t_encode(buf, 0, (int)sizeof(buf), &m), how);
        } else if (g_ear.n_saved > 0U) {
            saved_t copy = g_ear.saved[fuzz_u8(j->b) % ((g_ear.n_saved < REPLAY_N) ? g_ear.n_saved : REPLAY_N)];
            (void)lcm_publish(g_lcm, copy.ch, copy.data, copy.len); /* an earlier input's run: another session */
        } else {
            /* nothing kept yet */
        }
    }
}

static void table_run(fuzz_bytes_t *b)
{
    static sim_scenario_t sc;
    static sim_obc_node_t n;
    static const char *const SET[][2] = {{"duration_s", "3"},           {"event", "0 mode point"},
                                         {"event", "0.5 target 10 5 0"}, {"event", "1.5 balance"},
                                         {"event", "2 slew_rate 2"},          {"event", "2.5 estimator mekf"}};
    sim_table_node_opts_t o = {"ADCS", true, 1.0, 5.0, KEY, NULL};
    sim_summary_t a;
    sim_summary_t want;
    sim_node_stats_t st;
    adcs_config_t cfg;
    injector_t j;
    lcm_subscription_t *sub;
    char err[512];
    size_t i;

    sim_scenario_default(&sc);
    for (i = 0U; i < (sizeof(SET) / sizeof(SET[0])); i++) {
        if (sim_scenario_set(&sc, SET[i][0], SET[i][1], err, sizeof(err)) != 0) {
            (void)fprintf(stderr, "fuzz_link_seq: %s\n", err);
            abort();
        }
    }
    sim_flight_config(&sc, &cfg);
    if (sim_obc_node_init(&n, g_lcm, "ADCS", &cfg, KEY, true, 1.0, err, sizeof(err)) != 0) {
        abort();
    }
    (void)memset(&j, 0, sizeof(j));
    j.b = b;
    (void)sim_channels_init(&j.ch, "ADCS");
    sub = lcm_subscribe(g_lcm, j.ch.sensors, on_sample, &j);
    if ((sub == NULL) || (sim_table_node_run(g_lcm, &sc, NULL, &o, &a, &st, err, sizeof(err)) != 0)) {
        (void)fprintf(stderr, "fuzz_link_seq: the table run failed: %s\n", err);
        abort();
    }
    (void)lcm_unsubscribe(g_lcm, sub);
    sim_obc_node_close(&n);
    drain();
    if ((sim_run(&sc, NULL, &want, err, sizeof(err)) != 0) || (memcmp(&a, &want, sizeof(a)) != 0) ||
        (st.steps != 31U) || (st.cmds_rejected != 0U) || (st.cmds_acked != st.cmds_sent)) {
        (void)fprintf(stderr, "fuzz_link_seq: the run under attack is not the in-process run (%llu steps)\n",
                      (unsigned long long)st.steps);
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes_t b = {data, size};

    if (g_lcm == NULL) {
        (void)setenv("LCM_DEFAULT_URL", "memq://", 1);
        g_lcm = lcm_create("memq://");
        if ((g_lcm == NULL) || (sim_channels_init(&g_ear.ch, "ADCS") != 0) ||
            (lcm_subscribe(g_lcm, "ADCS_.*", on_any, &g_ear) == NULL)) {
            abort();
        }
    }
    if (size < 1U) {
        return 0;
    }
    if ((fuzz_u8(&b) & 1U) == 0U) {
        obc_sequence(&b);
    } else {
        table_run(&b);
    }
    drain();
    return 0;
}
