/**
 * @file test_sim_node.c
 * @brief The LCM nodes (sim/lab/sim_node, sim/lab/sim_link) on memq://, in one process:
 *        a lockstep run of the table and OBC nodes writes the in-process run's
 *        CSV byte for byte, also under attack (forged and replayed messages on
 *        every channel) and for a second run with the same OBC; nothing recorded
 *        in one run or boot is accepted in another; the OBC idles without a table
 *        and admits a new run; the OBC node's command gate refuses another
 *        session, a wrong or tampered tag, a replayed or old sequence number, a malformed,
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

/* every message on the bus, in order */
typedef struct {
    char ch[SIM_NODE_CH_LEN];
    uint8_t *data;
    unsigned len;
} rec_msg_t;

typedef struct {
    rec_msg_t *m;
    size_t n;
    size_t cap;
} recorder_t;

static void on_record(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    recorder_t *r = user;
    if (r->n == r->cap) {
        r->cap = (r->cap == 0U) ? 4096U : (2U * r->cap);
        r->m = realloc(r->m, r->cap * sizeof(*r->m));
        assert_non_null(r->m);
    }
    (void)snprintf(r->m[r->n].ch, sizeof(r->m[r->n].ch), "%s", channel);
    r->m[r->n].data = malloc(rbuf->data_size);
    assert_non_null(r->m[r->n].data);
    (void)memcpy(r->m[r->n].data, rbuf->data, rbuf->data_size);
    r->m[r->n].len = rbuf->data_size;
    r->n++;
}

static void recorder_free(recorder_t *r)
{
    size_t i;
    for (i = 0U; i < r->n; i++) {
        free(r->m[i].data);
    }
    free(r->m);
    (void)memset(r, 0, sizeof(*r));
}

static const uint8_t OTHER_KEY[SIM_LINK_KEY_BYTES] = {9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9,
                                                      9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9};

/*
 * An adversary on the bus without the key: on each sample of the run under attack it forges, for
 * the next step (so that they arrive before the OBC's answer to it), telemetry (signed with
 * another key) whose balance_mm would make the table's next `balance` event a (1000, 0, 0) mm
 * move, an unsigned actuator command with 0.5 N m on every wheel, and a sample stamped 9.9 s
 * ahead; and it replays, one per
 * step, the messages recorded in an earlier run (samples, commands, telemetry, actuators,
 * truth, acknowledgements), all of them signed with the lab's key.
 */
typedef struct {
    lcm_t *l;
    sim_channels_t ch;
    int64_t session; /* the run under attack (its first sample's) */
    int64_t last_seq;
    const recorder_t *replay;
    size_t next;
    long forged;
    long replayed;
} attacker_t;

static void forge(attacker_t *a, const adcs_sensor_sample_t *s)
{
    static adcs_output_t zero;
    adcs_telemetry_t tm;
    adcs_actuator_cmd_t act;
    adcs_sensor_sample_t ahead = *s;
    uint8_t buf[2048];
    int n;
    size_t i;

    sim_lcm_telemetry(&zero, NULL, s->seq + 1, s->t_s, &tm);
    tm.mode = (int8_t)ADCS_MODE_POINT;
    tm.balance_mm[0] = 1000.0;
    tm.table_session = s->table_session;
    n = adcs_telemetry_t_encode(buf, 0, (int)sizeof(buf), &tm);
    assert_int_equal(sim_link_seal(buf, (size_t)n, OTHER_KEY), 0);
    assert_int_equal(lcm_publish(a->l, a->ch.telemetry, buf, (unsigned)n), 0);
    (void)memset(&act, 0, sizeof(act));
    act.seq = s->seq + 1;
    act.t_s = s->t_s;
    for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
        act.wheel_torque_Nm[i] = 0.5;
    }
    act.table_session = s->table_session;
    assert_int_equal(adcs_actuator_cmd_t_publish(a->l, a->ch.actuators, &act), 0); /* tag all zero */
    ahead.seq = s->seq + 1;
    ahead.t_s = s->t_s + 9.9;
    n = adcs_sensor_sample_t_encode(buf, 0, (int)sizeof(buf), &ahead);
    assert_int_equal(sim_link_seal(buf, (size_t)n, OTHER_KEY), 0);
    assert_int_equal(lcm_publish(a->l, a->ch.sensors, buf, (unsigned)n), 0);
    a->forged += 3;
}

static void on_attack(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    attacker_t *a = user;
    adcs_sensor_sample_t s;
    (void)channel;
    if ((adcs_sensor_sample_t_decode(rbuf->data, 0, (int)rbuf->data_size, &s) != (int)rbuf->data_size) ||
        !sim_link_opens(rbuf->data, rbuf->data_size, KEY)) {
        return; /* its own forgery */
    }
    if (a->session == 0) {
        a->session = s.table_session;
    }
    if ((s.table_session != a->session) || (s.seq <= a->last_seq)) {
        return; /* a replay of its own, or a duplicate */
    }
    a->last_seq = s.seq;
    forge(a, &s);
    if ((a->replay != NULL) && (a->replay->n > 0U)) {
        const rec_msg_t *m = &a->replay->m[a->next % a->replay->n];
        assert_int_equal(lcm_publish(a->l, m->ch, m->data, m->len), 0);
        a->next++;
        a->replayed++;
    }
}

/* a lockstep run over memq: an OBC (this one, or a fresh one when NULL), a recording of the bus, an attacker */
typedef struct {
    lcm_t *l;              /* the bus (NULL: a fresh memq) */
    sim_obc_node_t *obc;   /* the OBC node (NULL: a fresh one for this run) */
    recorder_t *record;    /* records the run's messages, or NULL */
    attacker_t *attack;    /* attacks it, or NULL */
} eq_t;

/* the scenario in lockstep over memq, and in process: the same CSV and summary */
static void equivalence_with(const char *name, const eq_t *e, sim_node_stats_t *st)
{
    static sim_scenario_t sc;
    static sim_obc_node_t own;
    sim_table_node_opts_t o = {"ADCS", true, 1.0, 5.0, KEY, NULL};
    static heard_t heard;
    sim_summary_t a;
    sim_summary_t b;
    adcs_config_t cfg;
    char err[512];
    FILE *fa = tmpfile();
    FILE *fb = NULL;
    lcm_t *l = (e->l != NULL) ? e->l : memq();
    sim_obc_node_t *obc = (e->obc != NULL) ? e->obc : &own;
    lcm_subscription_t *subs[3] = {NULL, NULL, NULL};
    long na;
    long nb;
    char *ba;
    char *bb;
    int i;

    load(&sc, name);
    assert_non_null(fa);
    sim_csv_header(fa);
    sim_flight_config(&sc, &cfg);
    /* memq:// drops a message no one has subscribed to: a listener keeps the OBC's first announcement */
    subs[0] = lcm_subscribe(l, "ADCS_TELEMETRY", on_tel, &heard);
    assert_non_null(subs[0]);
    if (e->obc == NULL) {
        assert_int_equal(sim_obc_node_init(obc, l, "ADCS", &cfg, KEY, true, 1.0, err, sizeof(err)), 0);
    }
    if (e->record != NULL) {
        subs[1] = lcm_subscribe(l, "ADCS_.*", on_record, e->record);
    }
    if (e->attack != NULL) {
        e->attack->l = l;
        assert_int_equal(sim_channels_init(&e->attack->ch, "ADCS"), 0);
        subs[2] = lcm_subscribe(l, "ADCS_SENSORS", on_attack, e->attack);
    }
    if (sim_table_node_run(l, &sc, fa, &o, &a, st, err, sizeof(err)) != 0) {
        fail_msg("%s: %s", name, err);
    }
    for (i = 0; i < 3; i++) {
        if (subs[i] != NULL) {
            assert_int_equal(lcm_unsubscribe(l, subs[i]), 0);
        }
    }
    if (e->obc == NULL) {
        sim_obc_node_close(obc);
    }
    if (e->l == NULL) {
        lcm_destroy(l);
    }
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
    assert_int_equal(st->steps, (uint64_t)lround(sc.duration_s * sc.control_rate_hz) + 1U);
    assert_int_equal(st->cmds_rejected, 0U);
    assert_int_equal(st->cmds_acked, st->cmds_sent);
    free(ba);
    free(bb);
    (void)fclose(fa);
    (void)fclose(fb);
}

static void equivalence(const char *name)
{
    const eq_t e = {NULL, NULL, NULL, NULL};
    sim_node_stats_t st;
    equivalence_with(name, &e, &st);
    assert_int_equal(st.refused_unverified, 0U);
    assert_int_equal(st.refused_session, 0U);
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
    int64_t session;     /* the rig's table run */
    int64_t obc_session; /* the OBC session it was admitted under */
} rig_t;

/* the rig's table run: its commands are for it */
static int64_t g_rig_session;

/* a sample's encoding, signed with key (NULL: unsigned), into buf; its length */
static int sample_encoding(const adcs_sensor_sample_t *s, const uint8_t *key, uint8_t *buf, size_t size)
{
    int n = adcs_sensor_sample_t_encode(buf, 0, (int)size, s);
    assert_true(n > 0);
    if (key != NULL) {
        assert_int_equal(sim_link_seal(buf, (size_t)n, key), 0);
    }
    return n;
}

/* the rig's sample at (seq, t_s) of its run, signed with key */
static void publish_sample_as(rig_t *r, int64_t seq, double t_s, const uint8_t *key)
{
    adcs_sensor_sample_t s;
    adcs_input_t in;
    uint8_t buf[1024];
    int n;
    (void)memset(&in, 0, sizeof(in));
    in.t_s = t_s;
    sim_lcm_from_input(&in, seq, &s);
    s.table_session = r->session;
    s.obc_session = r->obc_session;
    n = sample_encoding(&s, key, buf, sizeof(buf));
    assert_int_equal(lcm_publish(r->l, r->n.ch.sensors, buf, (unsigned)n), 0);
}

static void publish_sample(rig_t *r)
{
    publish_sample_as(r, r->seq, r->t_s, KEY);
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
    r->session = sim_link_new_session();
    g_rig_session = r->session;
    r->obc_session = r->n.obc_session; /* what its announcement says */
    publish_sample(r);
    drain(r->l);
    assert_int_equal(r->n.steps, 1U);
    assert_true(r->n.run_table_session == r->session); /* admitted */
    assert_true(r->n.obc_session != r->obc_session);   /* and that session spent */
}

static void rig_down(rig_t *r)
{
    sim_obc_node_close(&r->n);
    lcm_destroy(r->l);
}

static adcs_ground_cmd_t target_cmd_for(int64_t session, int64_t seq, double pitch_rad, const uint8_t *key)
{
    adcs_command_t c;
    adcs_ground_cmd_t m;
    (void)memset(&c, 0, sizeof(c));
    c.kind = ADCS_CMD_TARGET_EULER;
    c.id = 40U;
    c.euler_target.pitch_rad = pitch_rad;
    sim_lcm_from_command(&c, seq, &m);
    m.session = session;
    if (key != NULL) {
        assert_int_equal(sim_link_sign(&m, key), 0);
    }
    return m;
}

static adcs_ground_cmd_t target_cmd(int64_t seq, double pitch_rad, const uint8_t *key)
{
    return target_cmd_for(g_rig_session, seq, pitch_rad, key);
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

/*
 * One OBC flies two table runs (no restart): the second run, under attack (forged telemetry,
 * actuator commands and samples on every step, and the first run's recorded messages replayed,
 * all signed with the lab's key), is still the in-process run byte for byte. A ground command of
 * seq 9e15 left waiting at the end of the first run does not lock the second run's commands out
 * (the gate starts afresh in each run), and nothing of the first run is accepted in the second.
 * Before the sessions, a second run's samples were all "late" and its commands "replayed", and a
 * forged telemetry message made the table's balance a 1000 mm move.
 */
static void test_second_run_under_attack_with_the_same_obc_is_the_in_process_run(void **state)
{
    static sim_scenario_t sc;
    static sim_obc_node_t obc;
    static recorder_t rec;
    static attacker_t atk;
    static heard_t h;
    sim_node_stats_t st1;
    sim_node_stats_t st2;
    sim_link_counters_t c1;
    adcs_config_t cfg;
    adcs_ground_cmd_t late;
    eq_t e;
    char err[256];
    lcm_t *l = memq();
    (void)state;

    load(&sc, "balance");
    sim_flight_config(&sc, &cfg);
    assert_non_null(lcm_subscribe(l, "ADCS_TELEMETRY", on_tel, &h)); /* keeps the announcements */
    assert_int_equal(sim_obc_node_init(&obc, l, "ADCS", &cfg, KEY, true, 1.0, err, sizeof(err)), 0);
    e = (eq_t){l, &obc, &rec, NULL};
    equivalence_with("balance", &e, &st1);
    assert_true(rec.n > 5000U);
    assert_true(st1.cmds_sent >= 5U);
    c1 = obc.link;
    /* a ground command for the first run with a seq far ahead, left waiting when it ends */
    late = target_cmd_for(obc.run_table_session, (int64_t)9e15, 0.1, KEY);
    assert_int_equal(adcs_ground_cmd_t_publish(l, obc.ch.command, &late), 0);
    drain(l);
    assert_true(obc.pending);
    {
        /* the OBC's last telemetry again, as its announcement would be (one thread: no one polls it
         * while the table waits): it names the session a new run presents */
        size_t i = rec.n;
        while ((i > 0U) && (strcmp(rec.m[i - 1U].ch, "ADCS_TELEMETRY") != 0)) {
            i--;
        }
        assert_true(i > 0U);
        assert_int_equal(lcm_publish(l, rec.m[i - 1U].ch, rec.m[i - 1U].data, rec.m[i - 1U].len), 0);
    }
    atk = (attacker_t){0};
    atk.replay = &rec;
    e = (eq_t){l, &obc, NULL, &atk};
    equivalence_with("balance", &e, &st2);
    assert_int_equal(st2.cmds_sent, st1.cmds_sent); /* each passed, none rejected (equivalence_with) */
    assert_true(atk.forged >= (long)(3U * st2.steps) - 3L);
    assert_true(atk.replayed >= (long)st2.steps - 1L);
    /* refused, each by what it lacks: the forgeries by their tag, the replays by their session */
    assert_true(st2.refused_unverified >= (2U * st2.steps) - 2U);
    assert_true(st2.refused_session > 0U);
    assert_true((obc.link.samples_bad_tag - c1.samples_bad_tag) >= ((int32_t)st2.steps - 1));
    assert_true((obc.link.samples_session - c1.samples_session) > 0);
    assert_true((obc.link.cmd_session - c1.cmd_session) > 0);
    assert_int_equal(obc.link.cmd_replayed, c1.cmd_replayed);
    sim_obc_node_close(&obc);
    lcm_destroy(l);
    recorder_free(&rec);
}

/*
 * A run recorded and played back to an OBC restarted since (a new boot, a new session): every
 * sample and command of it is refused, nothing is stepped. (After an OBC restart the whole
 * recorded history was accepted again.)
 */
static void test_recorded_run_does_not_replay_after_a_restart(void **state)
{
    static sim_scenario_t sc;
    static sim_obc_node_t obc;
    static recorder_t rec;
    static heard_t h;
    sim_node_stats_t st;
    adcs_config_t cfg;
    eq_t e;
    char err[256];
    size_t i;
    long samples = 0;
    long cmds = 0;
    lcm_t *l = memq();
    (void)state;

    e = (eq_t){NULL, NULL, &rec, NULL};
    equivalence_with("maneuver", &e, &st);
    load(&sc, "maneuver");
    sim_flight_config(&sc, &cfg);
    assert_non_null(lcm_subscribe(l, "ADCS_TELEMETRY", on_tel, &h));
    assert_int_equal(sim_obc_node_init(&obc, l, "ADCS", &cfg, KEY, true, 1.0, err, sizeof(err)), 0);
    for (i = 0U; i < rec.n; i++) {
        samples += (strcmp(rec.m[i].ch, "ADCS_SENSORS") == 0) ? 1 : 0;
        cmds += (strcmp(rec.m[i].ch, "ADCS_COMMAND") == 0) ? 1 : 0;
        assert_int_equal(lcm_publish(l, rec.m[i].ch, rec.m[i].data, rec.m[i].len), 0);
        drain(l);
    }
    assert_true((samples > 900L) && (cmds >= 2L));
    assert_int_equal(obc.steps, 0U);
    assert_int_equal(obc.link.samples_session, samples);
    assert_int_equal(obc.link.cmd_session, cmds);
    assert_int_equal(obc.link.cmd_passed, 0);
    assert_true(obc.run_table_session == 0); /* still idle: nothing admitted */
    sim_obc_node_close(&obc);
    lcm_destroy(l);
    recorder_free(&rec);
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
    /* signed, but for another table run (a recorded one, or one the OBC does not serve) */
    m = target_cmd_for(r.session + 1, 201, 0.1, KEY);
    n = encode(&m, buf);
    expect_link_refusal(&r, buf, n, SIM_LINK_SESSION, &r.n.link.cmd_session);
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
        (void)memset(forged.tag, 0, sizeof(forged.tag)); /* unsigned */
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
    assert_int_equal(r.h.tel.link_cmd_session, 1);
    assert_int_equal(r.h.tel.cmd_last_seq, 401); /* the busy one spent its seq: a sender goes above it */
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

/* the key is required: every message is signed (an OBC without one refused commands but stepped on
 * any sample at all) */
static void test_nodes_need_the_key(void **state)
{
    static sim_scenario_t sc;
    static sim_obc_node_t n;
    sim_table_node_opts_t o = {"ADCS", true, 1.0, 0.1, NULL, NULL};
    sim_summary_t sum;
    sim_node_stats_t st;
    adcs_config_t cfg;
    char err[256];
    lcm_t *l = memq();
    (void)state;

    sim_scenario_default(&sc);
    sim_flight_config(&sc, &cfg);
    assert_int_equal(sim_obc_node_init(&n, l, "ADCS", &cfg, NULL, true, 1.0, err, sizeof(err)), -1);
    assert_non_null(strstr(err, "key is required"));
    assert_int_equal(sim_table_node_run(l, &sc, NULL, &o, &sum, &st, err, sizeof(err)), -1);
    assert_non_null(strstr(err, "key is required"));
    lcm_destroy(l);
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
    /* unsigned, or signed with another key: refused by its tag, nothing stepped (one sample of seq + 1
     * stamped 9.9 s ahead was stepped on, and made the table's next true sample late: adcs-table exited 1) */
    {
        uint8_t other[SIM_LINK_KEY_BYTES];
        (void)memcpy(other, KEY, sizeof(other));
        other[31] ^= 4U;
        steps = r.n.steps;
        publish_sample_as(&r, r.seq, r.t_s + 9.9, NULL);
        publish_sample_as(&r, r.seq, r.t_s + 9.9, other);
        drain(r.l);
        assert_int_equal(r.n.steps, steps);
        assert_int_equal(r.n.link.samples_bad_tag, 2);
        publish_sample(&r); /* the true one of that seq is stepped */
        drain(r.l);
        assert_int_equal(r.n.steps, steps + 1U);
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

/* poll the node for wall seconds */
static void poll_for(rig_t *r, double seconds)
{
    double end = sim_node_now_s() + seconds;
    while (sim_node_now_s() < end) {
        assert_int_equal(sim_obc_node_poll(&r->n, 5), 0);
    }
}

/*
 * With its table gone the free-running OBC idles: no more steps or actuator commands, telemetry
 * (mode SAFE, no torque, no run) about 5 times a second, every command refused; the old run's
 * samples stay refused, and a new run that presents the announced session is admitted without a
 * restart. (It stepped on without a table for ever, about 850 messages a second at --speed 1000.)
 */
static void test_obc_idles_without_a_table_and_admits_a_new_run(void **state)
{
    static rig_t r;
    adcs_ground_cmd_t m;
    uint64_t steps;
    int tel;
    (void)state;

    rig_up(&r, KEY, false); /* free-running at 100x: the watchdog steps every 1.5 ms */
    r.n.idle_after_wall_s = 0.05;
    poll_for(&r, 0.2);
    assert_true(r.n.run_table_session == 0);
    assert_true(r.n.steps > 5U); /* the watchdog stepped until then */
    steps = r.n.steps;
    tel = r.h.telemetry;
    poll_for(&r, 0.5);
    assert_int_equal(r.n.steps, steps);
    assert_true((r.h.telemetry - tel) >= 1);
    assert_true((r.h.telemetry - tel) <= 4);
    assert_int_equal(r.h.tel.seq, -1);
    assert_int_equal(r.h.tel.mode, (int)ADCS_MODE_SAFE);
    assert_true(r.h.tel.table_session == 0);
    assert_true(r.h.tel.wheel_torque_Nm[0] == 0.0);
    m = target_cmd(5, 0.1, KEY); /* for the run that is gone */
    send_cmd(&r, &m);
    assert_int_equal(r.h.last.result, (int)SIM_LINK_SESSION);
    publish_sample(&r); /* the old run's next sample */
    drain(r.l);
    assert_int_equal(r.n.link.samples_session, 1);
    assert_int_equal(r.n.steps, steps);
    r.session = sim_link_new_session(); /* a new run, from what the announcement says */
    r.obc_session = r.h.tel.obc_session;
    r.seq = 0;
    publish_sample(&r);
    drain(r.l);
    assert_int_equal(r.n.steps, steps + 1U);
    assert_true(r.n.run_table_session == r.session);
    rig_down(&r);
}

/*
 * One sample far ahead (seq INT64_MAX, or a gap whose time does not span it, or one the executive
 * would refuse), even signed, is dropped as malformed: the node keeps stepping the true stream, and
 * the free-running node's poll never hands LCM a negative timeout (it exited "LCM failed").
 */
static void test_sample_far_ahead_does_not_stop_the_obc(void **state)
{
    static rig_t r;
    int32_t bad0;
    uint64_t steps;
    (void)state;

    rig_up(&r, KEY, false);
    bad0 = r.n.link.samples_malformed;
    steps = r.n.steps;
    /* signed (the table's own bug, not a forgery: that is refused by its tag) */
    publish_sample_as(&r, INT64_MAX, r.t_s, KEY); /* now, but a seq that says 2^63 steps from now */
    publish_sample_as(&r, r.seq + 1000, r.t_s + (1000.0 * 0.1), KEY); /* seq and time agree, beyond max_time_jump_s */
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
        cmocka_unit_test(test_second_run_under_attack_with_the_same_obc_is_the_in_process_run),
        cmocka_unit_test(test_recorded_run_does_not_replay_after_a_restart),
        cmocka_unit_test(test_gate_refusals),
        cmocka_unit_test(test_out_of_range_value_refused_by_the_executive),
        cmocka_unit_test(test_nodes_need_the_key),
        cmocka_unit_test(test_bad_samples_and_random_bytes),
        cmocka_unit_test(test_free_running_watchdog_steps_without_a_sample),
        cmocka_unit_test(test_sample_far_ahead_does_not_stop_the_obc),
        cmocka_unit_test(test_obc_idles_without_a_table_and_admits_a_new_run),
        cmocka_unit_test(test_table_refuses_a_nan_or_out_of_range_actuator_command),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
