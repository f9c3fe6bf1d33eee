/**
 * @file test_sim_node.c
 * @brief The LCM nodes (sim/lab/sim_node, sim/lab/sim_link) on memq://, in one process:
 *        a lockstep run of the table and OBC nodes writes the in-process run's
 *        CSV byte for byte; the OBC node's command gate refuses a missing key, a
 *        wrong or tampered tag, a replayed or old sequence number, a malformed,
 *        truncated or foreign message and a second command in one step, each
 *        with its reason in the acknowledgement and a counter in telemetry, and
 *        leaves the executive's state untouched; an out-of-range value is
 *        refused by the executive's gate with its reason; samples that are
 *        malformed, duplicated or missing are counted, and the free-running
 *        watchdog steps without a sample. Nothing here leaves the process.
 */
#define _POSIX_C_SOURCE 200809L

#include "test_util.h"

#include <lcm/lcm.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sim_node.h"
#include "sim_rng.h"
#include "sim_scenario.h"

static const uint8_t KEY[SIM_LINK_KEY_BYTES] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                                17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32};

/* what the test hears on the ack and telemetry channels */
typedef struct {
    int acks;
    adcs_cmd_ack_t last;
    char text[160];
    int telemetry;
    adcs_telemetry_t tel;
} heard_t;

static void on_ack(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    heard_t *h = user;
    adcs_cmd_ack_t m;
    (void)channel;
    assert_true(sim_lcm_decode_ack(rbuf->data, (int)rbuf->data_size, &m) >= 0);
    h->acks++;
    h->last = m;
    (void)snprintf(h->text, sizeof(h->text), "%s", m.text);
    h->last.text = h->text;
    adcs_cmd_ack_t_decode_cleanup(&m);
}

static void on_tel(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    heard_t *h = user;
    (void)channel;
    assert_true(adcs_telemetry_t_decode(rbuf->data, 0, (int)rbuf->data_size, &h->tel) >= 0);
    h->telemetry++;
}

static lcm_t *memq(void)
{
    lcm_t *l;
    assert_int_equal(setenv("LCM_DEFAULT_URL", "memq://", 1), 0);
    l = lcm_create(NULL);
    assert_non_null(l);
    return l;
}

static void drain(lcm_t *l)
{
    while (lcm_handle_timeout(l, 0) > 0) {
    }
}

static void load(sim_scenario_t *sc, const char *name)
{
    char path[512];
    char err[512];
    sim_scenario_default(sc);
    (void)snprintf(path, sizeof(path), "%s/%s.scn", ADCS_SIM_SCENARIOS, name);
    if (sim_scenario_load(sc, path, err, sizeof(err)) != 0) {
        fail_msg("%s", err);
    }
}

/* the whole of a stream's contents */
static char *slurp(FILE *f, long *n)
{
    char *b;
    *n = ftell(f);
    rewind(f);
    b = malloc((size_t)*n + 1U);
    assert_non_null(b);
    assert_int_equal(fread(b, 1U, (size_t)*n, f), (size_t)*n);
    return b;
}

/* the scenario in lockstep over memq, and in process: the same CSV and summary */
static void equivalence(const char *name)
{
    static sim_scenario_t sc;
    static sim_obc_node_t obc;
    sim_table_node_opts_t o = {"ADCS", true, 1.0, 5.0, KEY, NULL};
    static heard_t heard;
    sim_summary_t a;
    sim_summary_t b;
    sim_node_stats_t st;
    adcs_config_t cfg;
    char err[512];
    FILE *fa = tmpfile();
    FILE *fb = NULL;
    lcm_t *l = memq();
    long na;
    long nb;
    char *ba;
    char *bb;

    load(&sc, name);
    assert_non_null(fa);
    sim_csv_header(fa);
    sim_flight_config(&sc, &cfg);
    /* memq:// drops a message no one has subscribed to: a listener keeps the OBC's first announcement */
    assert_non_null(lcm_subscribe(l, "ADCS_TELEMETRY", on_tel, &heard));
    assert_int_equal(sim_obc_node_init(&obc, l, "ADCS", &cfg, KEY, true, 1.0, err, sizeof(err)), 0);
    if (sim_table_node_run(l, &sc, fa, &o, &a, &st, err, sizeof(err)) != 0) {
        fail_msg("%s: %s", name, err);
    }
    sim_obc_node_close(&obc);
    lcm_destroy(l);
    {
        /* the in-process run, as adcs-sim does it, into a directory of its own */
        char dir[] = "/tmp/test_sim_node_XXXXXX";
        char path[600];
        assert_non_null(mkdtemp(dir));
        assert_int_equal(sim_run(&sc, dir, &b, err, sizeof(err)), 0);
        (void)snprintf(path, sizeof(path), "%s/%s.csv", dir, sc.name);
        fb = fopen(path, "r");
        assert_non_null(fb);
        assert_int_equal(fseek(fb, 0L, SEEK_END), 0);
        assert_int_equal(remove(path), 0);
        assert_int_equal(rmdir(dir), 0);
    }
    ba = slurp(fa, &na);
    bb = slurp(fb, &nb);
    assert_true(na > 10000L);
    assert_int_equal(na, nb);
    assert_memory_equal(ba, bb, (size_t)na);
    assert_memory_equal(&a, &b, sizeof(a));
    assert_int_equal(st.steps, (uint64_t)lround(sc.duration_s * sc.control_rate_hz) + 1U);
    assert_int_equal(st.cmds_rejected, 0U);
    assert_int_equal(st.cmds_acked, st.cmds_sent);
    free(ba);
    free(bb);
    (void)fclose(fa);
    (void)fclose(fb);
}

static void test_lockstep_maneuver_is_the_in_process_run(void **state)
{
    (void)state;
    equivalence("maneuver");
}

static void test_lockstep_faults_is_the_in_process_run(void **state)
{
    (void)state;
    equivalence("faults"); /* outages, a clock jump (refused steps, the re-sync), commands */
}

/* an OBC node on memq with a listener; the executive stepped once so that it has a time base */
typedef struct {
    lcm_t *l;
    sim_obc_node_t n;
    heard_t h;
    int64_t seq;
    double t_s;
} rig_t;

static void publish_sample(rig_t *r)
{
    adcs_sensor_sample_t s;
    adcs_input_t in;
    (void)memset(&in, 0, sizeof(in));
    in.t_s = r->t_s;
    sim_lcm_from_input(&in, r->seq, &s);
    assert_int_equal(adcs_sensor_sample_t_publish(r->l, r->n.ch.sensors, &s), 0);
    r->seq++;
    r->t_s += 0.1;
}

static void rig_up(rig_t *r, const uint8_t *key, bool lockstep)
{
    static sim_scenario_t sc;
    adcs_config_t cfg;
    char err[256];
    (void)memset(r, 0, sizeof(*r));
    r->l = memq();
    r->t_s = 7.7e8;
    sim_scenario_default(&sc);
    sim_flight_config(&sc, &cfg);
    assert_int_equal(sim_obc_node_init(&r->n, r->l, "ADCS", &cfg, key, lockstep, 100.0, err, sizeof(err)), 0);
    assert_non_null(lcm_subscribe(r->l, r->n.ch.ack, on_ack, &r->h));
    assert_non_null(lcm_subscribe(r->l, r->n.ch.telemetry, on_tel, &r->h));
    publish_sample(r);
    drain(r->l);
    assert_int_equal(r->n.steps, 1U);
}

static void rig_down(rig_t *r)
{
    sim_obc_node_close(&r->n);
    lcm_destroy(r->l);
}

static adcs_ground_cmd_t target_cmd(int64_t seq, double pitch_rad, const uint8_t *key)
{
    adcs_command_t c;
    adcs_ground_cmd_t m;
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_TARGET_EULER;
    c.id = 40U;
    c.euler_target.pitch_rad = pitch_rad;
    sim_lcm_from_command(&c, seq, &m);
    if (key != NULL) {
        assert_int_equal(sim_link_sign(&m, key), 0);
    }
    return m;
}

/* publish a command; the gate's verdict arrives at once (a refusal) or after the next step */
static void send_cmd(rig_t *r, const adcs_ground_cmd_t *m)
{
    assert_int_equal(adcs_ground_cmd_t_publish(r->l, r->n.ch.command, m), 0);
    drain(r->l);
}

/* a command refused by the link: its reason, its counter, and the executive untouched */
static void expect_link_refusal(rig_t *r, const void *raw, int len, sim_link_result_t why, const int32_t *counter)
{
    static adcs_t before;
    int acks = r->h.acks;
    int32_t c0 = *counter;
    before = r->n.obc.adcs;
    assert_int_equal(lcm_publish(r->l, r->n.ch.command, raw, (unsigned)len), 0);
    drain(r->l);
    assert_int_equal(r->h.acks, acks + 1);
    assert_false(r->h.last.accepted);
    assert_int_equal(r->h.last.result, (int)why);
    assert_string_equal(r->h.last.text, sim_link_reason((int)why));
    assert_int_equal(*counter, c0 + 1);
    assert_false(r->n.pending);
    assert_memory_equal(&before, &r->n.obc.adcs, sizeof(before));
    publish_sample(r); /* telemetry carries the counter */
    drain(r->l);
    assert_int_equal(r->h.last.result, (int)why); /* the step brought no acknowledgement */
}

static int encode(const adcs_ground_cmd_t *m, uint8_t *buf)
{
    int n = adcs_ground_cmd_t_encoded_size(m);
    assert_int_equal(adcs_ground_cmd_t_encode(buf, 0, n, m), n);
    return n;
}

static void test_gate_refusals(void **state)
{
    static rig_t r;
    uint8_t buf[1024];
    uint8_t other[SIM_LINK_KEY_BYTES];
    adcs_ground_cmd_t m;
    adcs_telemetry_t tm;
    int n;
    int i;
    (void)state;

    rig_up(&r, KEY, true);
    /* a wrong key */
    (void)memcpy(other, KEY, sizeof(other));
    other[0] ^= 0x80U;
    m = target_cmd(100, 0.1, other);
    n = encode(&m, buf);
    expect_link_refusal(&r, buf, n, SIM_LINK_BAD_TAG, &r.n.link.cmd_bad_tag);
    /* a field changed after signing */
    m = target_cmd(101, 0.1, KEY);
    m.euler_target_rad[1] = 0.3;
    n = encode(&m, buf);
    expect_link_refusal(&r, buf, n, SIM_LINK_BAD_TAG, &r.n.link.cmd_bad_tag);
    /* no tag at all */
    m = target_cmd(102, 0.1, NULL);
    n = encode(&m, buf);
    expect_link_refusal(&r, buf, n, SIM_LINK_BAD_TAG, &r.n.link.cmd_bad_tag);
    /* a good one passes and is applied in the next step: accepted */
    m = target_cmd(200, 0.1, KEY);
    send_cmd(&r, &m);
    assert_true(r.n.pending);
    publish_sample(&r);
    drain(r.l);
    assert_true(r.h.last.accepted);
    assert_int_equal(r.h.last.seq, 200);
    assert_int_equal(r.n.obc.out.last_cmd_id, 40U);
    /* the acknowledgement is signed with the link's key: it verifies with it, not with another, and
     * one changed after signing (a refusal made "accepted") does not */
    {
        uint8_t wrong[SIM_LINK_KEY_BYTES];
        adcs_cmd_ack_t forged = r.h.last;
        (void)memcpy(wrong, KEY, sizeof(wrong));
        wrong[0] ^= 1U;
        assert_true(sim_link_ack_verifies(&r.h.last, KEY));
        assert_false(sim_link_ack_verifies(&r.h.last, wrong));
        forged.result = 3;
        assert_false(sim_link_ack_verifies(&forged, KEY));
        assert_int_equal(sim_link_sign_ack(&forged, KEY), 0);
        assert_true(sim_link_ack_verifies(&forged, KEY));
        (void)memset(forged.tag, 0, sizeof(forged.tag)); /* an OBC without a key sends it so */
        assert_false(sim_link_ack_verifies(&forged, KEY));
    }
    /* the same again (a replay), and an older one */
    n = encode(&m, buf);
    expect_link_refusal(&r, buf, n, SIM_LINK_REPLAYED, &r.n.link.cmd_replayed);
    m = target_cmd(150, 0.1, KEY);
    n = encode(&m, buf);
    expect_link_refusal(&r, buf, n, SIM_LINK_REPLAYED, &r.n.link.cmd_replayed);
    /* truncated at every length, and a message of another type on the channel */
    m = target_cmd(300, 0.1, KEY);
    n = encode(&m, buf);
    for (i = 0; i < n; i += 7) {
        expect_link_refusal(&r, buf, i, SIM_LINK_MALFORMED, &r.n.link.cmd_malformed);
        assert_int_equal(r.h.last.seq, -1);
    }
    sim_lcm_telemetry(&r.n.obc.out, NULL, 1, 0.0, &tm);
    n = adcs_telemetry_t_encode(buf, 0, (int)sizeof(buf), &tm);
    assert_true(n > 0);
    expect_link_refusal(&r, buf, n, SIM_LINK_MALFORMED, &r.n.link.cmd_malformed);
    /* two in one step: the second waits for no one */
    m = target_cmd(400, 0.1, KEY);
    send_cmd(&r, &m);
    m = target_cmd(401, 0.2, KEY);
    n = encode(&m, buf);
    {
        int acks = r.h.acks;
        assert_int_equal(lcm_publish(r.l, r.n.ch.command, buf, (unsigned)n), 0);
        drain(r.l);
        assert_int_equal(r.h.acks, acks + 1);
        assert_int_equal(r.h.last.result, (int)SIM_LINK_BUSY);
        assert_int_equal(r.n.link.cmd_busy, 1);
        assert_int_equal(r.n.cmd_seq, 400); /* the first still waits */
    }
    publish_sample(&r);
    drain(r.l);
    assert_true(r.h.last.accepted);
    assert_int_equal(r.h.last.seq, 400);
    /* the counters reach the ground */
    assert_int_equal(r.h.tel.link_cmd_bad_tag, 3);
    assert_int_equal(r.h.tel.link_cmd_replayed, 2);
    assert_int_equal(r.h.tel.link_cmd_busy, 1);
    assert_int_equal(r.h.tel.link_cmd_passed, 2);
    assert_true(r.h.tel.link_cmd_malformed >= 10);
    rig_down(&r);
}

static void test_out_of_range_value_refused_by_the_executive(void **state)
{
    static rig_t r;
    adcs_ground_cmd_t m;
    adcs_quat_t target;
    adcs_mode_t mode;
    (void)state;

    rig_up(&r, KEY, true);
    target = r.n.obc.out.q_target_RN;
    mode = r.n.obc.out.mode;
    m = target_cmd(10, 2.0, KEY); /* pitch beyond 90 deg */
    send_cmd(&r, &m);
    publish_sample(&r);
    drain(r.l);
    assert_false(r.h.last.accepted);
    assert_int_equal(r.h.last.result, (int)ADCS_CMD_REJ_EULER_RANGE);
    assert_string_equal(r.h.last.text, sim_link_reason(ADCS_CMD_REJ_EULER_RANGE));
    assert_memory_equal(&target, &r.n.obc.out.q_target_RN, sizeof(target));
    assert_int_equal(mode, r.n.obc.out.mode);
    m = target_cmd(11, 0.0, KEY);
    m.euler_target_rad[0] = NAN;
    assert_int_equal(sim_link_sign(&m, KEY), 0);
    send_cmd(&r, &m);
    publish_sample(&r);
    drain(r.l);
    assert_int_equal(r.h.last.result, (int)ADCS_CMD_REJ_NANINF);
    m = target_cmd(12, 0.0, KEY);
    m.kind = 77; /* no such kind */
    assert_int_equal(sim_link_sign(&m, KEY), 0);
    send_cmd(&r, &m);
    publish_sample(&r);
    drain(r.l);
    assert_int_equal(r.h.last.result, (int)ADCS_CMD_REJ_KIND);
    assert_memory_equal(&target, &r.n.obc.out.q_target_RN, sizeof(target));
    assert_int_equal(r.h.tel.counters[5], 3); /* the executive's rejected commands */
    assert_int_equal(r.h.tel.counters[6], 0); /* and accepted ones: none since the rig's start */
    rig_down(&r);
}

static void test_no_key_refuses_everything(void **state)
{
    static rig_t r;
    uint8_t buf[1024];
    adcs_ground_cmd_t m;
    int n;
    (void)state;

    rig_up(&r, NULL, true);
    m = target_cmd(1, 0.1, KEY);
    n = encode(&m, buf);
    expect_link_refusal(&r, buf, n, SIM_LINK_NO_KEY, &r.n.link.cmd_no_key);
    assert_int_equal(r.h.tel.link_cmd_no_key, 1);
    rig_down(&r);
}

static void test_bad_samples_and_random_bytes(void **state)
{
    static rig_t r;
    static const char *chans[2];
    uint8_t buf[400];
    sim_rng_t rng;
    uint64_t steps;
    int i;
    (void)state;

    rig_up(&r, KEY, true);
    /* malformed: truncated */
    {
        adcs_sensor_sample_t s;
        adcs_input_t in;
        int n;
        (void)memset(&in, 0, sizeof(in));
        sim_lcm_from_input(&in, r.seq, &s);
        n = adcs_sensor_sample_t_encode(buf, 0, (int)sizeof(buf), &s);
        steps = r.n.steps;
        assert_int_equal(lcm_publish(r.l, r.n.ch.sensors, buf, (unsigned)(n - 1)), 0);
        drain(r.l);
        assert_int_equal(r.n.steps, steps);
        assert_int_equal(r.n.link.samples_malformed, 1);
    }
    /* a duplicate (seq already stepped) is late; a gap is lost */
    r.seq--;
    publish_sample(&r);
    drain(r.l);
    assert_int_equal(r.n.link.samples_late, 1);
    r.seq += 3;
    r.t_s = r.n.last_in.t_s + (4.0 * 0.1); /* a true gap: its time spans the lost steps too */
    publish_sample(&r);
    drain(r.l);
    assert_int_equal(r.n.link.samples_lost, 3); /* 1, 2 and 3 never came */
    /* seeded random bytes on every channel the OBC reads: nothing crashes, nothing steps */
    chans[0] = r.n.ch.sensors;
    chans[1] = r.n.ch.command;
    sim_rng_seed(&rng, 77U);
    steps = r.n.steps;
    for (i = 0; i < 4000; i++) {
        size_t n = (size_t)(sim_rng_u64(&rng) % sizeof(buf));
        size_t k;
        for (k = 0U; k < n; k++) {
            buf[k] = (uint8_t)sim_rng_u64(&rng);
        }
        assert_int_equal(lcm_publish(r.l, chans[i & 1], buf, (unsigned)n), 0);
        drain(r.l);
    }
    assert_int_equal(r.n.steps, steps);
    assert_int_equal(r.n.link.samples_malformed, 1 + 2000);
    assert_int_equal(r.n.link.cmd_malformed, 2000);
    rig_down(&r);
}

static void test_free_running_watchdog_steps_without_a_sample(void **state)
{
    static rig_t r;
    struct timespec pause = {0, 20000000L}; /* 20 ms: beyond 1.5 control periods at 100x (1.5 ms) */
    uint64_t steps;
    (void)state;

    rig_up(&r, KEY, false);
    steps = r.n.steps;
    (void)nanosleep(&pause, NULL);
    assert_int_equal(sim_obc_node_poll(&r.n, 0), 0); /* the deadline has passed: a step without a sample */
    assert_int_equal(r.n.steps, steps + 1U);
    assert_int_equal(r.n.link.samples_lost, 1);
    assert_int_equal(r.n.last_seq, 1);
    publish_sample(&r); /* seq 1 arrives after its step: late, dropped */
    drain(r.l);
    assert_int_equal(r.n.link.samples_late, 1);
    assert_int_equal(r.n.steps, steps + 1U);
    publish_sample(&r); /* seq 2 is stepped */
    drain(r.l);
    assert_int_equal(r.n.steps, steps + 2U);
    rig_down(&r);
}

/*
 * One forged sample far ahead (seq INT64_MAX, or a gap whose time does not span it, or one the
 * executive would refuse) is dropped as malformed: the node keeps stepping the true stream, and
 * the free-running node's poll never hands LCM a negative timeout (it exited "LCM failed").
 */
static void test_forged_seq_far_ahead_does_not_stop_the_obc(void **state)
{
    static rig_t r;
    adcs_sensor_sample_t s;
    adcs_input_t in;
    int32_t bad0;
    uint64_t steps;
    (void)state;

    rig_up(&r, KEY, false);
    (void)memset(&in, 0, sizeof(in));
    bad0 = r.n.link.samples_malformed;
    steps = r.n.steps;
    in.t_s = r.t_s; /* now, but a seq that says 2^63 steps from now */
    sim_lcm_from_input(&in, INT64_MAX, &s);
    assert_int_equal(adcs_sensor_sample_t_publish(r.l, r.n.ch.sensors, &s), 0);
    in.t_s = r.t_s + (1000.0 * 0.1); /* seq and time agree, but beyond max_time_jump_s */
    sim_lcm_from_input(&in, r.seq + 1000, &s);
    assert_int_equal(adcs_sensor_sample_t_publish(r.l, r.n.ch.sensors, &s), 0);
    drain(r.l);
    assert_int_equal(r.n.link.samples_malformed, bad0 + 2);
    assert_int_equal(r.n.steps, steps);
    assert_int_equal(r.n.last_seq, 0);
    publish_sample(&r); /* the true stream goes on */
    drain(r.l);
    assert_int_equal(r.n.steps, steps + 1U);
    assert_int_equal(r.n.last_seq, 1);
    r.n.deadline_wall_s = 0.0; /* a deadline long past */
    r.n.last_seq = INT64_MAX;  /* and no seq left to step the watchdog's stale sample on */
    assert_int_equal(sim_obc_node_poll(&r.n, 50), 0);
    rig_down(&r);
}

/*
 * The table takes an actuator command's values only when finite and in range: a NaN torque in one
 * forged message was latched and corrupted the plant. (Which one it holds, by seq or by arrival, is
 * on_actuators': the free-running run of test/cli/hil_run.sh.)
 */
static void test_table_refuses_a_nan_or_out_of_range_actuator_command(void **state)
{
    adcs_actuator_cmd_t m;
    adcs_actuator_cmd_t bad;
    (void)state;
    (void)memset(&m, 0, sizeof(m));
    m.seq = 40;
    m.t_s = 7.7e8;
    m.wheel_torque_Nm[0] = 0.01;
    m.masses_target_mm[2] = -3.0;
    m.masses_drive = 1;
    assert_true(sim_table_actuator_ok(&m));
    bad = m;
    bad.wheel_torque_Nm[2] = NAN;
    assert_false(sim_table_actuator_ok(&bad));
    bad = m;
    bad.masses_target_mm[0] = INFINITY;
    assert_false(sim_table_actuator_ok(&bad));
    bad = m;
    bad.masses_target_mm[1] = 1000.5;
    assert_false(sim_table_actuator_ok(&bad));
    bad = m;
    bad.masses_drive = 7;
    assert_false(sim_table_actuator_ok(&bad));
    bad = m;
    bad.t_s = NAN;
    assert_false(sim_table_actuator_ok(&bad));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lockstep_maneuver_is_the_in_process_run),
        cmocka_unit_test(test_lockstep_faults_is_the_in_process_run),
        cmocka_unit_test(test_gate_refusals),
        cmocka_unit_test(test_out_of_range_value_refused_by_the_executive),
        cmocka_unit_test(test_no_key_refuses_everything),
        cmocka_unit_test(test_bad_samples_and_random_bytes),
        cmocka_unit_test(test_free_running_watchdog_steps_without_a_sample),
        cmocka_unit_test(test_forged_seq_far_ahead_does_not_stop_the_obc),
        cmocka_unit_test(test_table_refuses_a_nan_or_out_of_range_actuator_command),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
