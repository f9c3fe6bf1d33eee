/**
 * @file sim_node.c
 * @brief The table and OBC nodes over LCM (see sim_node.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "sim_node.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define HELLO_PERIOD_S 0.2 /* [s] the OBC's announcement whenever it has not stepped for as long */
#define WATCHDOG_PERIODS 1.5 /* free-running: control periods without a sample before the OBC steps alone */

static volatile sig_atomic_t g_stop_signal = 0;

static void on_stop_signal(int sig)
{
    (void)sig;
    g_stop_signal = 1;
}

void sim_node_stop_on_signals(void)
{
    /* sigaction, not signal(): under -std=c99 glibc's signal() has System V semantics, the handler
     * reset after one delivery, and timeout(1) sends its signal twice (to the process and to its
     * group): a second one arriving after the first was handled killed the node (exit 130) */
    struct sigaction sa;
    (void)memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_stop_signal;
    (void)sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);
}

bool sim_node_stop_requested(void)
{
    return g_stop_signal != 0;
}

double sim_node_now_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (1e-9 * (double)ts.tv_nsec);
}

int sim_channels_init(sim_channels_t *ch, const char *prefix)
{
    size_t n = strlen(prefix);
    size_t i;

    if ((n == 0U) || (n > 40U)) {
        return -1;
    }
    for (i = 0U; i < n; i++) {
        char c = prefix[i];
        if (!(((c >= 'A') && (c <= 'Z')) || ((c >= 'a') && (c <= 'z')) || ((c >= '0') && (c <= '9')) || (c == '_'))) {
            return -1;
        }
    }
    (void)snprintf(ch->sensors, sizeof(ch->sensors), "%s_SENSORS", prefix);
    (void)snprintf(ch->actuators, sizeof(ch->actuators), "%s_ACTUATORS", prefix);
    (void)snprintf(ch->telemetry, sizeof(ch->telemetry), "%s_TELEMETRY", prefix);
    (void)snprintf(ch->command, sizeof(ch->command), "%s_COMMAND", prefix);
    (void)snprintf(ch->ack, sizeof(ch->ack), "%s_COMMAND_ACK", prefix);
    (void)snprintf(ch->truth, sizeof(ch->truth), "%s_TRUTH", prefix);
    return 0;
}

/* ---- signed messages ------------------------------------------------------------ */

/* the largest encoding the nodes publish (telemetry: about 800 bytes) */
#define NODE_MSG_MAX 2048

/* publish an encoding of n bytes (an lcm-gen encoder's result: < 0 when it failed), sealed under key */
static int publish_sealed(lcm_t *lcm, const char *channel, uint8_t *buf, int n, const uint8_t *key)
{
    if ((n <= 0) || (sim_link_seal(buf, (size_t)n, key) != 0)) {
        return -1;
    }
    return lcm_publish(lcm, channel, buf, (unsigned int)n);
}

/* ---- the OBC node ------------------------------------------------------------ */

#define IDLE_AFTER_LOCKSTEP_S 10.0 /* [s] lockstep: no sample of the run for this long: idle */
#define IDLE_AFTER_S 2.0           /* [s] free-running: at least this long, */
#define IDLE_AFTER_PERIODS 20.0    /* and at least these control periods */

static void obc_ack(sim_obc_node_t *n, int64_t seq, int32_t id, int64_t session, int result)
{
    adcs_cmd_ack_t a;
    char text[160];

    (void)snprintf(text, sizeof(text), "%s", sim_link_reason(result));
    a.seq = seq;
    a.id = id;
    a.accepted = (result == 0) ? 1 : 0;
    a.result = (int8_t)result;
    a.text = text;
    a.session = session;
    if (sim_link_sign_ack(&a, n->gate.key) == 0) {
        (void)adcs_cmd_ack_t_publish(n->lcm, n->ch.ack, &a);
    }
}

/* the waiting command, if any, dropped with its acknowledgement (its run is over) */
static void obc_drop_pending(sim_obc_node_t *n)
{
    if (n->pending) {
        n->pending = false;
        obc_ack(n, n->cmd_seq, (int32_t)n->cmd.id, n->cmd_session, (int)SIM_LINK_SESSION);
    }
}

static void obc_publish_telemetry(sim_obc_node_t *n, int64_t seq, double t_s)
{
    adcs_telemetry_t tm;
    uint8_t buf[NODE_MSG_MAX];
    size_t i;

    sim_lcm_telemetry(&n->obc.out, &n->link, seq, t_s, &tm);
    tm.cmd_last_seq = n->gate.last_seq;
    tm.table_session = n->run_table_session;
    tm.obc_session = n->obc_session;
    tm.wheel_limit_radps = n->obc.adcs.config.wheels.max_speed_radps;
    if (n->run_table_session == 0) { /* idle: no table, no wheel commanded */
        tm.mode = (int8_t)ADCS_MODE_SAFE;
        for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
            tm.wheel_torque_Nm[i] = 0.0;
        }
    }
    (void)publish_sealed(n->lcm, n->ch.telemetry, buf, adcs_telemetry_t_encode(buf, 0, (int)sizeof(buf), &tm),
                         n->gate.key);
}

/* one control step on in: the waiting command, adcs_step, telemetry, actuators, the ack */
static void obc_step(sim_obc_node_t *n, adcs_input_t *in, int64_t seq)
{
    adcs_actuator_cmd_t act;
    uint8_t buf[NODE_MSG_MAX];
    adcs_status_t st;
    size_t i;

    in->has_command = n->pending;
    if (n->pending) {
        in->command = n->cmd;
    }
    st = sim_obc_step(&n->obc, in);
    if (st != ADCS_OK) {
        sim_link_add(&n->link.steps_refused, 1);
    }
    n->last_in = *in;
    n->last_in.has_command = false;
    n->last_seq = seq;
    n->started = true;
    n->steps++;
    obc_publish_telemetry(n, seq, in->t_s);
    (void)memset(&act, 0, sizeof(act));
    act.seq = seq;
    act.t_s = in->t_s;
    for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
        act.wheel_torque_Nm[i] = n->obc.out.wheel_torque_Nm[i];
    }
    for (i = 0U; i < 3U; i++) {
        act.masses_target_mm[i] = n->obc.out.masses_target_B_mm.v[i];
    }
    act.masses_drive = n->obc.out.masses_drive ? 1 : 0;
    act.status = (int32_t)st;
    act.table_session = n->run_table_session;
    act.obc_session = n->obc_session;
    (void)publish_sealed(n->lcm, n->ch.actuators, buf, adcs_actuator_cmd_t_encode(buf, 0, (int)sizeof(buf), &act),
                         n->gate.key);
    if (n->pending) {
        n->pending = false;
        obc_ack(n, n->cmd_seq, (int32_t)n->cmd.id, n->cmd_session,
                (st == ADCS_OK) ? (int)n->obc.out.last_cmd_result : (int)SIM_LINK_STEP_REFUSED);
    }
    n->last_step_wall_s = sim_node_now_s();
    n->deadline_wall_s = n->last_step_wall_s + (WATCHDOG_PERIODS * n->period_wall_s);
}

/* a new table run: the executive restarts as at boot, the gate starts afresh, and the session it
 * was admitted under is spent (a new one is announced) */
static void obc_admit(sim_obc_node_t *n, int64_t table_session)
{
    adcs_config_field_t bad = ADCS_CFG_OK;

    obc_drop_pending(n);
    (void)sim_obc_init(&n->obc, &n->cfg, &bad); /* the configuration passed at the node's start */
    n->run_table_session = table_session;
    n->run_obc_session = n->obc_session;
    n->obc_session = sim_link_new_session();
    sim_link_begin(&n->gate, table_session);
    n->started = false;
    n->last_seq = -1;
    n->last_sample_wall_s = sim_node_now_s(); /* the idle clock starts (a command may admit the run) */
}

/* a signed message that presents the session announced now (and a table run's own, > 0) admits that
 * run, as a sample or a command; whether it did */
static bool obc_admits(sim_obc_node_t *n, int64_t table_session, int64_t obc_session)
{
    bool admits = (table_session > 0) && (obc_session == n->obc_session);

    if (admits) {
        obc_admit(n, table_session);
    }
    return admits;
}

/* no table: serve no run until a new one is admitted */
static void obc_idle(sim_obc_node_t *n)
{
    obc_drop_pending(n);
    n->run_table_session = 0;
    n->run_obc_session = 0;
    sim_link_begin(&n->gate, 0);
    n->started = false;
    n->hello_wall_s = 0.0; /* announce at once */
}

static void on_sample(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_obc_node_t *n = user;
    adcs_sensor_sample_t msg;
    adcs_input_t in;

    (void)channel;
    if (adcs_sensor_sample_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg) != (int)rbuf->data_size) {
        sim_link_add(&n->link.samples_malformed, 1);
        return;
    }
    if (!sim_link_opens(rbuf->data, rbuf->data_size, n->gate.key)) {
        sim_link_add(&n->link.samples_bad_tag, 1);
        return;
    }
    if (((n->run_table_session == 0) || (msg.table_session != n->run_table_session) ||
         (msg.obc_session != n->run_obc_session)) &&
        !obc_admits(n, msg.table_session, msg.obc_session)) {
        sim_link_add(&n->link.samples_session, 1); /* recorded in another run or boot, or not admitted */
        return;
    }
    n->last_sample_wall_s = sim_node_now_s();
    if ((msg.seq < 0) || (n->started && (msg.seq <= n->last_seq))) {
        /* seq counts control steps from 0; at or below the last: its step was taken without it, or a duplicate */
        sim_link_add((msg.seq < 0) ? &n->link.samples_malformed : &n->link.samples_late, 1);
        return;
    }
    sim_lcm_to_input(&msg, &in);
    if (n->started && ((msg.seq - n->last_seq) > 1)) {
        /* a gap: its span in seq (control steps of dt_s) must agree with its span in time, and be
         * one the executive would step across (max_time_jump_s) */
        double span_s = (double)(msg.seq - n->last_seq) * n->dt_s;
        if (!(fabs((in.t_s - n->last_in.t_s) - span_s) <= (0.5 * n->dt_s)) ||
            !(span_s <= n->obc.adcs.config.limits.max_time_jump_s)) {
            sim_link_add(&n->link.samples_malformed, 1);
            return;
        }
        sim_link_add(&n->link.samples_lost, msg.seq - n->last_seq - 1); /* both >= 0: no overflow */
    }
    obc_step(n, &in, msg.seq);
}

static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sim_obc_node_t *n = user;
    adcs_ground_cmd_t msg;
    sim_link_result_t r;

    (void)channel;
    if (adcs_ground_cmd_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg) != (int)rbuf->data_size) {
        sim_link_count(&n->link, SIM_LINK_MALFORMED);
        obc_ack(n, -1, -1, 0, (int)SIM_LINK_MALFORMED);
        return;
    }
    r = sim_link_check(&n->gate, &msg);
    if ((r == SIM_LINK_SESSION) && obc_admits(n, msg.session, msg.obc_session)) {
        /* a new run's first command (the table sends a step's command before its sample) */
        r = sim_link_check(&n->gate, &msg);
    }
    if ((r == SIM_LINK_PASSED) && n->pending) {
        r = SIM_LINK_BUSY; /* its seq is spent: the sender sends it again with a new one */
    }
    sim_link_count(&n->link, r);
    if (r != SIM_LINK_PASSED) {
        obc_ack(n, msg.seq, msg.id, msg.session, (int)r);
        return;
    }
    sim_lcm_to_command(&msg, &n->cmd); /* the executive's gate judges the values in the next step */
    n->cmd_seq = msg.seq;
    n->cmd_session = msg.session;
    n->pending = true;
}

int sim_obc_node_init(sim_obc_node_t *n, lcm_t *lcm, const char *prefix, const adcs_config_t *cfg,
                      const uint8_t *key, bool lockstep, double speed, char *err, size_t err_len)
{
    adcs_config_field_t bad = ADCS_CFG_OK;

    (void)memset(n, 0, sizeof(*n));
    n->lcm = lcm;
    n->lockstep = lockstep;
    n->dt_s = cfg->control_period_s;
    n->period_wall_s = (speed > 0.0) ? (cfg->control_period_s / speed) : cfg->control_period_s;
    n->idle_after_wall_s = lockstep ? IDLE_AFTER_LOCKSTEP_S : fmax(IDLE_AFTER_S, IDLE_AFTER_PERIODS * n->period_wall_s);
    n->last_seq = -1;
    n->cfg = *cfg;
    if (key == NULL) {
        (void)snprintf(err, err_len, "the link's key is required (every message is signed)");
        return -1;
    }
    if (sim_channels_init(&n->ch, prefix) != 0) {
        (void)snprintf(err, err_len, "bad channel prefix '%s' (letters, digits, _; at most 40)", prefix);
        return -1;
    }
    if (sim_obc_init(&n->obc, cfg, &bad) != 0) {
        (void)snprintf(err, err_len, "the flight configuration is refused at %s", adcs_config_field_name(bad));
        return -1;
    }
    sim_link_init(&n->gate, key);
    n->obc_session = sim_link_new_session();
    n->sub_sensors = lcm_subscribe(lcm, n->ch.sensors, on_sample, n);
    n->sub_command = lcm_subscribe(lcm, n->ch.command, on_command, n);
    if ((n->sub_sensors == NULL) || (n->sub_command == NULL)) {
        (void)snprintf(err, err_len, "LCM: cannot subscribe");
        return -1;
    }
    obc_publish_telemetry(n, -1, 0.0); /* the first announcement */
    n->hello_wall_s = sim_node_now_s() + HELLO_PERIOD_S;
    return 0;
}

/* [ms] from now to t, for LCM's wait: never negative (lcm_handle_timeout() fails on it), at most cap */
static int wait_until_ms(double now, double t, int cap)
{
    double left_ms = (t - now) * 1e3;
    return (left_ms < (double)cap) ? (int)ceil(fmax(left_ms, 0.0)) : cap;
}

int sim_obc_node_poll(sim_obc_node_t *n, int timeout_ms)
{
    double t = sim_node_now_s();
    double hello_due = fmax(n->hello_wall_s, n->last_step_wall_s + HELLO_PERIOD_S);
    int wait_ms = timeout_ms;

    if ((n->run_table_session != 0) && ((t - n->last_sample_wall_s) > n->idle_after_wall_s)) {
        obc_idle(n);
        hello_due = t;
    }
    if (t >= hello_due) {
        obc_publish_telemetry(n, -1, 0.0); /* here, and not stepping */
        n->hello_wall_s = t + HELLO_PERIOD_S;
        hello_due = n->hello_wall_s;
    }
    if (!n->lockstep && n->started) {
        if ((t >= n->deadline_wall_s) && (n->last_seq < INT64_MAX)) { /* no sample in time: step on the last one, stale */
            adcs_input_t in = n->last_in;
            in.t_s += n->dt_s;
            sim_link_add(&n->link.samples_lost, 1);
            obc_step(n, &in, n->last_seq + 1);
            return 0;
        }
        wait_ms = wait_until_ms(t, n->deadline_wall_s, wait_ms);
    }
    if (n->run_table_session != 0) {
        wait_ms = wait_until_ms(t, n->last_sample_wall_s + n->idle_after_wall_s, wait_ms);
    }
    wait_ms = wait_until_ms(t, hello_due, wait_ms);
    return (lcm_handle_timeout(n->lcm, wait_ms) < 0) ? -1 : 0;
}

void sim_obc_node_close(sim_obc_node_t *n)
{
    if (n->sub_sensors != NULL) {
        (void)lcm_unsubscribe(n->lcm, n->sub_sensors);
    }
    if (n->sub_command != NULL) {
        (void)lcm_unsubscribe(n->lcm, n->sub_command);
    }
    n->sub_sensors = NULL;
    n->sub_command = NULL;
}

/* ---- the table node ------------------------------------------------------------- */

#define TABLE_UNACKED_MAX 64U /* commands awaiting their acknowledgement (an older one is forgotten) */

typedef struct {
    sim_table_t tab;
    sim_channels_t ch;
    lcm_t *lcm;
    lcm_t *log;
    int64_t want_seq;
    bool obc_seen;
    bool got_act;
    bool got_tel;
    bool answered; /* got_act && got_tel: the step's answer is complete */
    adcs_actuator_cmd_t act;
    adcs_telemetry_t tel;
    sim_node_stats_t *stats;
    const uint8_t *key;  /* the lab's key */
    bool lockstep;       /* the run is in lockstep */
    int64_t session;     /* this run's table_session */
    int64_t obc_session; /* the OBC's, heard before the first sample: every sample presents it */
    bool sampling;       /* the first sample is out: obc_session is fixed */
    int64_t cmd_seq;     /* the seq of the last command this run sent */
    int64_t unacked[TABLE_UNACKED_MAX]; /* the seqs of those sent and not yet acknowledged (0: free) */
} table_node_t;

bool sim_table_actuator_ok(const adcs_actuator_cmd_t *m)
{
    bool ok = ((m->masses_drive == 0) || (m->masses_drive == 1)) && isfinite(m->t_s);
    size_t i;

    for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
        ok = ok && isfinite(m->wheel_torque_Nm[i]);
    }
    for (i = 0U; i < 3U; i++) {
        ok = ok && isfinite(m->masses_target_mm[i]) && (fabs(m->masses_target_mm[i]) <= 1000.0);
    }
    return ok;
}

/* decoded exactly (n: the decoder's result), signed with the key, of this run: else counted; whether to take it */
static bool table_takes(table_node_t *t, const lcm_recv_buf_t *rbuf, int n, int64_t table_session)
{
    bool ok = false;

    if (!sim_link_whole_and_signed(n, rbuf->data, rbuf->data_size, t->key)) {
        t->stats->refused_unverified++;
    } else if (table_session != t->session) {
        t->stats->refused_session++;
    } else {
        ok = true;
    }
    return ok;
}

static void on_actuators(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    table_node_t *t = user;
    adcs_actuator_cmd_t m;
    int n = adcs_actuator_cmd_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m);

    (void)channel;
    if (!table_takes(t, rbuf, n, (n >= 0) ? m.table_session : 0)) {
        /* counted */
    } else if (!sim_table_actuator_ok(&m)) {
        t->stats->actuators_refused++;
    } else if (t->lockstep ? (m.seq == t->want_seq) : (m.seq > t->act.seq)) {
        /* lockstep: the answer to this step only; free-running: the newest (the OBC's watchdog steps
         * may run its seq ahead of the table's, never back) */
        t->act = m;
        t->got_act = true;
        t->answered = t->got_act && t->got_tel;
    } else {
        /* another step's */
    }
}

static void on_telemetry(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    table_node_t *t = user;
    adcs_telemetry_t m;
    int n = adcs_telemetry_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m);

    (void)channel;
    if (!t->sampling) {
        /* before the first sample: any signed announcement gives the OBC's session */
        if (sim_link_whole_and_signed(n, rbuf->data, rbuf->data_size, t->key) && (m.obc_session > 0)) {
            t->obc_session = m.obc_session;
            t->obc_seen = true;
        }
    } else if (table_takes(t, rbuf, n, (n >= 0) ? m.table_session : 0) && (m.seq >= t->tel.seq)) {
        t->tel = m;
        t->got_tel = t->got_tel || (m.seq == t->want_seq);
        t->answered = t->got_act && t->got_tel;
    } else {
        /* counted, or older */
    }
}

static void on_ack(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    table_node_t *t = user;
    adcs_cmd_ack_t m;
    size_t i;
    int n = sim_lcm_decode_ack(rbuf->data, (int)rbuf->data_size, &m);

    (void)channel;
    if (n < 0) {
        t->stats->refused_unverified++; /* not one */
        return;
    }
    if (table_takes(t, rbuf, n, m.session)) {
        for (i = 0U; i < TABLE_UNACKED_MAX; i++) {
            if ((t->unacked[i] != 0) && (t->unacked[i] == m.seq)) {
                t->unacked[i] = 0; /* this run's command, answered once: the ground's are not counted */
                t->stats->cmds_acked++;
                if (!m.accepted) {
                    t->stats->cmds_rejected++;
                    (void)fprintf(stderr, "adcs-table: command %d (seq %lld) rejected: %s\n", (int)m.id,
                                  (long long)m.seq, sim_link_reason(m.result));
                }
            }
        }
    }
    adcs_cmd_ack_t_decode_cleanup(&m);
}

static void on_any(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    table_node_t *t = user;
    (void)lcm_publish(t->log, channel, rbuf->data, (unsigned int)rbuf->data_size);
}

int sim_node_parse_number(const char *s, double *x)
{
    char *end = NULL;
    double v = strtod(s, &end);
    int rc = -1;

    if ((end != s) && (*end == '\0') && isfinite(v)) {
        *x = v;
        rc = 0;
    }
    return rc;
}

/* the scenario's command of this step, signed, with a seq above every one the OBC has passed in the run */
static int table_publish_command(table_node_t *t, const adcs_command_t *cmd)
{
    adcs_ground_cmd_t c;
    int64_t seq = t->cmd_seq + 1;

    if (t->tel.cmd_last_seq >= seq) {
        seq = (t->tel.cmd_last_seq < INT64_MAX) ? (t->tel.cmd_last_seq + 1) : -1; /* a ground command took it */
    }
    if (seq < 0) {
        return -1;
    }
    t->cmd_seq = seq;
    sim_lcm_from_command(cmd, seq, &c);
    c.session = t->session;
    c.obc_session = t->obc_session;
    if ((sim_link_sign(&c, t->key) != 0) || (adcs_ground_cmd_t_publish(t->lcm, t->ch.command, &c) != 0)) {
        return -1;
    }
    t->unacked[t->stats->cmds_sent % TABLE_UNACKED_MAX] = seq;
    t->stats->cmds_sent++;
    return 0;
}

/* publish step k: the scenario's command (signed), the truth, the sample */
static int table_publish(table_node_t *t, adcs_input_t *in, int64_t k)
{
    adcs_sensor_sample_t s;
    adcs_table_truth_t tr;
    sim_truth_t truth;
    uint8_t buf[NODE_MSG_MAX];
    int rc = 0;

    if (in->has_command) {
        rc = table_publish_command(t, &in->command);
        in->has_command = false;
    }
    sim_truth_of(&t->tab.plant, &t->tab.sens, &truth);
    sim_lcm_from_truth(&truth, k, &tr);
    tr.table_session = t->session;
    tr.obc_session = t->obc_session;
    sim_lcm_from_input(in, k, &s);
    s.table_session = t->session;
    s.obc_session = t->obc_session;
    t->sampling = true;
    if ((rc != 0) ||
        (publish_sealed(t->lcm, t->ch.truth, buf, adcs_table_truth_t_encode(buf, 0, (int)sizeof(buf), &tr), t->key) !=
         0) ||
        (publish_sealed(t->lcm, t->ch.sensors, buf, adcs_sensor_sample_t_encode(buf, 0, (int)sizeof(buf), &s),
                        t->key) != 0)) {
        rc = -1;
    }
    return rc;
}

int sim_node_handle_until(lcm_t *lcm, const bool *done, double deadline)
{
    while ((done == NULL) || !*done) {
        double left_ms = (deadline - sim_node_now_s()) * 1e3;
        if (left_ms <= 0.0) {
            return 0;
        }
        if (lcm_handle_timeout(lcm, (int)ceil(left_ms)) < 0) {
            return sim_node_stop_requested() ? 0 : -1; /* a stop signal interrupts the wait: not a failure */
        }
    }
    return 1;
}

int sim_table_node_run(lcm_t *lcm, const sim_scenario_t *sc, FILE *csv, const sim_table_node_opts_t *o,
                       sim_summary_t *sum, sim_node_stats_t *stats, char *err, size_t err_len)
{
    table_node_t *t = calloc(1U, sizeof(*t));
    lcm_subscription_t *subs[4] = {NULL, NULL, NULL, NULL};
    double *rtt = NULL;
    double t_start;
    double next_wall;
    double period_wall;
    adcs_input_t in;
    int64_t k = 0;
    int rc = 0;
    size_t i;

    (void)memset(stats, 0, sizeof(*stats));
    if (t == NULL) {
        (void)snprintf(err, err_len, "out of memory");
        return -1;
    }
    t->lcm = lcm;
    t->log = o->log;
    t->act.seq = -1;
    t->tel.seq = -2;
    t->stats = stats;
    t->key = o->key;
    t->lockstep = o->lockstep;
    t->session = sim_link_new_session();
    if (o->key == NULL) {
        (void)snprintf(err, err_len, "the link's key is required (every message is signed)");
        rc = -1;
    } else if (sim_channels_init(&t->ch, o->prefix) != 0) {
        (void)snprintf(err, err_len, "bad channel prefix '%s' (letters, digits, _; at most 40)", o->prefix);
        rc = -1;
    } else {
        /* the key and the prefix are good */
    }
    if ((rc == 0) && (sim_table_init(&t->tab, sc, csv, err, err_len) != 0)) {
        rc = -1;
    }
    if (rc == 0) {
        /* the log records this run's channels, not every one on the bus (the prefix is letters,
         * digits and '_' alone: sim_channels_init) */
        char log_re[SIM_NODE_CH_LEN + 64U];
        (void)snprintf(log_re, sizeof(log_re), "%s_(SENSORS|ACTUATORS|TELEMETRY|COMMAND|COMMAND_ACK|TRUTH)",
                       o->prefix);
        rtt = calloc((size_t)t->tab.steps + 1U, sizeof(double));
        subs[0] = lcm_subscribe(lcm, t->ch.actuators, on_actuators, t);
        subs[1] = lcm_subscribe(lcm, t->ch.telemetry, on_telemetry, t);
        subs[2] = lcm_subscribe(lcm, t->ch.ack, on_ack, t);
        subs[3] = (o->log != NULL) ? lcm_subscribe(lcm, log_re, on_any, t) : NULL;
        if ((rtt == NULL) || (subs[0] == NULL) || (subs[1] == NULL) || (subs[2] == NULL) ||
            ((o->log != NULL) && (subs[3] == NULL))) {
            (void)snprintf(err, err_len, "LCM: cannot subscribe");
            rc = -1;
        }
    }
    /* wait for the OBC's announcement */
    t->want_seq = -1;
    if ((rc == 0) && (sim_node_handle_until(lcm, &t->obc_seen, sim_node_now_s() + o->timeout_s) != 1)) {
        (void)snprintf(err, err_len, "no OBC on %s within %.1f s (none whose telemetry verifies with this key)",
                       t->ch.telemetry, o->timeout_s);
        rc = -1;
    }
    t_start = sim_node_now_s();
    period_wall = t->tab.dt_s / ((o->speed > 0.0) ? o->speed : 1.0);
    next_wall = t_start;
    while ((rc == 0) && (sim_table_sample(&t->tab, &in) == 0)) {
        adcs_output_t out;
        adcs_status_t st = ADCS_OK;
        double t0;
        if (sim_node_stop_requested()) { /* Ctrl-C: the run ends here, its log and summary kept */
            stats->stopped = true;
            break;
        }
        t->want_seq = k;
        t->got_act = false;
        t->got_tel = false;
        t->answered = false;
        t0 = sim_node_now_s();
        if (table_publish(t, &in, k) != 0) {
            (void)snprintf(err, err_len, "LCM: publish failed at step %lld", (long long)k);
            rc = -1;
            break;
        }
        if (o->lockstep) {
            int h = sim_node_handle_until(lcm, &t->answered, t0 + o->timeout_s);
            if (sim_node_stop_requested()) {
                stats->stopped = true;
                break;
            }
            if (h != 1) {
                (void)snprintf(err, err_len, "%s at step %lld (t = %.2f s): %s%s", (h < 0) ? "LCM failed" : "no answer",
                               (long long)k, t->tab.plant.t_s,
                               t->got_act ? "no telemetry" : "no actuator command within the timeout",
                               (k == 0) ? " (another table run admitted by the OBC first?)" : "");
                rc = -1;
                break;
            }
            rtt[k] = (sim_node_now_s() - t0) * 1e6;
            st = (adcs_status_t)t->act.status;
        } else { /* free-running: whatever has come by the next tick */
            next_wall += period_wall;
            if (sim_node_handle_until(lcm, NULL, next_wall) < 0) {
                (void)snprintf(err, err_len, "LCM failed at step %lld", (long long)k);
                rc = -1;
                break;
            }
            if (sim_node_stop_requested()) {
                stats->stopped = true;
                break;
            }
            if (!t->got_act) {
                stats->actuators_missed++;
            }
            st = (t->got_act && (t->act.status != 0)) ? (adcs_status_t)t->act.status : ADCS_OK;
        }
        sim_lcm_to_output(&t->tel, &out);
        for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
            out.wheel_torque_Nm[i] = t->act.wheel_torque_Nm[i];
        }
        for (i = 0U; i < 3U; i++) {
            out.masses_target_B_mm.v[i] = t->act.masses_target_mm[i];
        }
        out.masses_drive = (t->act.masses_drive != 0);
        k++;
        if (sim_table_apply(&t->tab, st, &out, err, err_len) < 0) {
            rc = -1;
        }
    }
    stats->steps = (uint64_t)k;
    stats->wall_s = sim_node_now_s() - t_start;
    if ((rc == 0) && o->lockstep && (k > 0)) {
        sim_stats3(rtt, (size_t)k, 0.9, stats->rtt_us);
    }
    if (rc == 0) {
        /* the acknowledgement of a last-step command may still be on its way */
        (void)sim_node_handle_until(lcm, NULL, sim_node_now_s() + (o->lockstep ? 0.05 : 0.2));
        sim_table_finish(&t->tab, sum);
    }
    for (i = 0U; i < 4U; i++) {
        if (subs[i] != NULL) {
            (void)lcm_unsubscribe(lcm, subs[i]);
        }
    }
    free(rtt);
    free(t);
    return rc;
}

void sim_node_stats_print(FILE *f, const sim_node_stats_t *s, bool lockstep)
{
    (void)fprintf(f, "node_steps: %llu\n", (unsigned long long)s->steps);
    if (s->stopped) {
        (void)fprintf(f, "node_stopped: by a signal before the scenario's end\n");
    }
    (void)fprintf(f, "node_wall_s: %.3f\n", s->wall_s);
    if (lockstep) {
        (void)fprintf(f, "lockstep_rtt_us_p50_p90_max: %.1f %.1f %.1f\n", s->rtt_us[0], s->rtt_us[1], s->rtt_us[2]);
    } else {
        (void)fprintf(f, "actuators_missed: %u\n", s->actuators_missed);
    }
    (void)fprintf(f, "actuators_refused: %u\n", s->actuators_refused);
    (void)fprintf(f, "link_refused_unverified: %u\nlink_refused_other_session: %u\n", s->refused_unverified,
                  s->refused_session);
    (void)fprintf(f, "commands_sent: %u\ncommands_acked: %u\ncommands_rejected: %u\n", s->cmds_sent, s->cmds_acked,
                  s->cmds_rejected);
}
