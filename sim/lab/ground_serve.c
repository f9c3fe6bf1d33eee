/**
 * @file ground_serve.c
 * @brief adcs-ground serve (ground_serve.h): the LCM loop in the caller's thread keeps the last
 *        minute of samples as JSON and sends the commands the page asks for; libmicrohttpd's threads
 *        serve the page, Chart.js, the event stream and the command requests.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, strtok_r */

#include "ground_serve.h"

#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <microhttpd.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim_lcm.h"

#define DEG (ADCS_PI / 180.0)
#define RPM_PER_RADPS (30.0 / ADCS_PI)
#define RING 600U        /* samples kept for a page that connects: a minute at 10 Hz */
#define SAMPLE_LEN 2048U /* one sample's JSON, at most */
#define TRUTHS 64U       /* the table's truth, by step, until its step's telemetry comes */

/* the page, embedded at build time from sim/lab/ground_page.html (build/ground_page.c) */
extern const char GROUND_PAGE_HTML[];

#ifndef ADCS_CHART_JS
#define ADCS_CHART_JS "/usr/share/javascript/chart.js/chart.min.js"
#endif

typedef enum { CMD_NONE, CMD_PENDING, CMD_SENT, CMD_DONE } cmd_state_t;

typedef struct {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    char ring[RING][SAMPLE_LEN]; /* the last samples' JSON, sample n at n % RING */
    uint64_t n;                  /* samples so far */
    struct {
        int64_t seq;
        double q[4];
        bool have;
    } truth[TRUTHS];
    int64_t session;   /* the table run the telemetry names (0: the OBC idles) */
    int64_t last_seq;  /* the last command seq the OBC passed in it */
    bool have_tel;     /* telemetry that verifies has come */
    cmd_state_t cmd_state;
    adcs_command_t cmd;
    int64_t cmd_seq;
    int64_t cmd_session;
    double cmd_deadline_s;
    char cmd_result[16];
    char cmd_text[200];
    unsigned long clients;
    unsigned long commands;
    unsigned long refused_requests;
    unsigned long refused_messages;
    volatile bool stop;
    const ground_serve_opts_t *o;
    const sim_channels_t *ch;
    lcm_t *lcm;
    char *chart_js;
    size_t chart_js_len;
} srv_t;

/* ---- the LCM side (the caller's thread) --------------------------------------------------------- */

static void json_vec(char *buf, size_t n, size_t *at, const char *name, const double *v, size_t k, double scale)
{
    size_t i;
    int w = snprintf(buf + *at, n - *at, "\"%s\":[", name);
    *at += (w > 0) ? (size_t)w : 0U;
    for (i = 0U; (i < k) && (*at < n); i++) {
        w = snprintf(buf + *at, n - *at, "%s%.7g", (i > 0U) ? "," : "", v[i] * scale);
        *at += (w > 0) ? (size_t)w : 0U;
    }
    if (*at < n) {
        w = snprintf(buf + *at, n - *at, "],");
        *at += (w > 0) ? (size_t)w : 0U;
    }
}

static void euler_deg(const double q[4], double out[3])
{
    adcs_euler321_t e = adcs_quat_to_euler321(adcs_quat(q[0], q[1], q[2], q[3]));
    out[0] = e.roll_rad / DEG;
    out[1] = e.pitch_rad / DEG;
    out[2] = e.yaw_rad / DEG;
}

/* one telemetry message as the page's JSON object */
static void sample_json(const srv_t *s, const adcs_telemetry_t *m, char *buf, size_t n)
{
    adcs_quat_t q = adcs_quat(m->q_BN[0], m->q_BN[1], m->q_BN[2], m->q_BN[3]);
    adcs_quat_t t = adcs_quat(m->q_target_RN[0], m->q_target_RN[1], m->q_target_RN[2], m->q_target_RN[3]);
    double e[3];
    char utc[40];
    char health[400];
    size_t at = 0U;
    size_t k = (size_t)((uint64_t)m->seq % TRUTHS);
    int w;

    sim_lcm_utc_text(m->t_s, utc, sizeof(utc));
    sim_lcm_health_names((uint32_t)m->health, "\",\"", health, sizeof(health));
    w = snprintf(buf, n, "{\"seq\":%lld,\"t_s\":%.3f,\"utc\":\"%s\",\"mode\":\"%s\",\"estimator\":\"%s\",",
                 (long long)m->seq, m->t_s, utc, adcs_mode_name((adcs_mode_t)m->mode),
                 adcs_estimator_name((adcs_estimator_t)m->estimator));
    at = (w > 0) ? (size_t)w : 0U;
    json_vec(buf, n, &at, "euler_deg", m->euler_rad, 3U, 1.0 / DEG);
    euler_deg(m->q_target_RN, e);
    json_vec(buf, n, &at, "target_deg", e, 3U, 1.0);
    euler_deg(m->q_cmd_RN, e);
    json_vec(buf, n, &at, "setpoint_deg", e, 3U, 1.0);
    json_vec(buf, n, &at, "omega_degps", m->omega_B_radps, 3U, 1.0 / DEG);
    json_vec(buf, n, &at, "wheel_rpm", m->wheel_radps, 3U, RPM_PER_RADPS);
    json_vec(buf, n, &at, "mag_bias_nT", m->mag_bias_B_nT, 3U, 1.0);
    json_vec(buf, n, &at, "mag_bias_sigma_nT", m->mag_bias_sigma_nT, 3U, 1.0);
    json_vec(buf, n, &at, "gyro_bias_degps", m->gyro_bias_B_radps, 3U, 1.0 / DEG);
    json_vec(buf, n, &at, "gyro_bias_sigma_degps", m->gyro_bias_sigma_radps, 3U, 1.0 / DEG);
    json_vec(buf, n, &at, "com_um", m->com_B_m, 3U, 1e6);
    json_vec(buf, n, &at, "com_sigma_um", m->com_sigma_m, 3U, 1e6);
    json_vec(buf, n, &at, "att_sigma_deg", m->att_sigma_rad, 3U, 1.0 / DEG);
    if (s->truth[k].have && (s->truth[k].seq == m->seq)) { /* the table's truth of this step */
        adcs_quat_t q_true = adcs_quat(s->truth[k].q[0], s->truth[k].q[1], s->truth[k].q[2], s->truth[k].q[3]);
        euler_deg(s->truth[k].q, e);
        json_vec(buf, n, &at, "truth_deg", e, 3U, 1.0);
        if (at < n) {
            w = snprintf(buf + at, n - at, "\"truth_point_err_deg\":%.6g,", adcs_quat_angle_between(q_true, t) / DEG);
            at += (w > 0) ? (size_t)w : 0U;
        }
    }
    if (at < n) {
        w = snprintf(buf + at, n - at,
                     "\"point_err_deg\":%.6g,\"wheel_limit_rpm\":%.6g,\"health\":[%s%s%s],\"link\":{"
                     "\"cmd_passed\":%d,\"cmd_other_session\":%d,\"cmd_bad_tag\":%d,\"cmd_replayed\":%d,"
                     "\"cmd_malformed\":%d,\"cmd_busy\":%d,\"samples_lost\":%d,\"samples_late\":%d,"
                     "\"samples_bad_tag\":%d,\"steps_refused\":%d},\"last_cmd_id\":%d,\"last_cmd_result\":%d}",
                     adcs_quat_angle_between(q, t) / DEG, m->wheel_limit_radps * RPM_PER_RADPS,
                     (health[0] != '\0') ? "\"" : "", health, (health[0] != '\0') ? "\"" : "", (int)m->link_cmd_passed,
                     (int)m->link_cmd_session, (int)m->link_cmd_bad_tag, (int)m->link_cmd_replayed,
                     (int)m->link_cmd_malformed, (int)m->link_cmd_busy, (int)m->link_samples_lost,
                     (int)m->link_samples_late, (int)m->link_samples_bad_tag, (int)m->link_steps_refused,
                     (int)m->last_cmd_id, (int)m->last_cmd_result);
        at += (w > 0) ? (size_t)w : 0U;
    }
    if (at >= n) { /* cannot happen with SAMPLE_LEN; never send a cut object */
        (void)snprintf(buf, n, "{\"seq\":%lld,\"error\":\"sample too long\"}", (long long)m->seq);
    }
}

static void on_telemetry(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    srv_t *s = user;
    adcs_telemetry_t m;
    char json[SAMPLE_LEN];

    (void)channel;
    if (!sim_link_whole_and_signed(adcs_telemetry_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m), rbuf->data,
                                   rbuf->data_size, s->o->key)) {
        (void)pthread_mutex_lock(&s->mu);
        s->refused_messages++;
        (void)pthread_mutex_unlock(&s->mu);
        return;
    }
    (void)pthread_mutex_lock(&s->mu);
    s->have_tel = true;
    s->session = m.table_session;
    s->last_seq = m.cmd_last_seq;
    if (m.seq >= 0) { /* a step's (seq -1: the idle OBC's announcement) */
        sample_json(s, &m, json, sizeof(json));
        (void)memcpy(s->ring[s->n % RING], json, sizeof(json));
        s->n++;
        (void)pthread_cond_broadcast(&s->cv);
    }
    (void)pthread_mutex_unlock(&s->mu);
}

static void on_truth(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    srv_t *s = user;
    adcs_table_truth_t m;

    (void)channel;
    if (sim_link_whole_and_signed(adcs_table_truth_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m), rbuf->data,
                                  rbuf->data_size, s->o->key) &&
        (m.seq >= 0)) {
        size_t k = (size_t)((uint64_t)m.seq % TRUTHS);
        (void)pthread_mutex_lock(&s->mu);
        s->truth[k].seq = m.seq;
        (void)memcpy(s->truth[k].q, m.q_BN, sizeof(s->truth[k].q));
        s->truth[k].have = true;
        (void)pthread_mutex_unlock(&s->mu);
    }
}

static void on_ack(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    srv_t *s = user;
    adcs_cmd_ack_t m;

    (void)channel;
    if (sim_lcm_decode_ack(rbuf->data, (int)rbuf->data_size, &m) < 0) {
        return;
    }
    (void)pthread_mutex_lock(&s->mu);
    if ((s->cmd_state == CMD_SENT) && (m.seq == s->cmd_seq) && (m.session == s->cmd_session) &&
        sim_link_ack_verifies(&m, s->o->key)) {
        (void)snprintf(s->cmd_result, sizeof(s->cmd_result), "%s", m.accepted ? "accepted" : "rejected");
        (void)snprintf(s->cmd_text, sizeof(s->cmd_text), "%s", m.text);
        s->cmd_state = CMD_DONE;
        (void)pthread_cond_broadcast(&s->cv);
    }
    (void)pthread_mutex_unlock(&s->mu);
    adcs_cmd_ack_t_decode_cleanup(&m);
}

/* the page's command, signed and sent as adcs-ground sends it (the caller holds the lock) */
static void send_pending(srv_t *s)
{
    adcs_ground_cmd_t msg;

    if (!s->have_tel || (s->session == 0)) {
        (void)snprintf(s->cmd_result, sizeof(s->cmd_result), "no-ack");
        (void)snprintf(s->cmd_text, sizeof(s->cmd_text), "%s",
                       s->have_tel ? "the OBC idles: no table run to command" : "no telemetry that verifies yet");
        s->cmd_state = CMD_DONE;
        return;
    }
    s->cmd_seq = sim_link_command_seq(s->last_seq);
    s->cmd_session = s->session;
    s->cmd.id = (uint32_t)(s->cmd_seq & 0x7FFFFFFF);
    sim_lcm_from_command(&s->cmd, s->cmd_seq, &msg);
    msg.session = s->cmd_session;
    if ((sim_link_sign(&msg, s->o->key) != 0) || (adcs_ground_cmd_t_publish(s->lcm, s->ch->command, &msg) != 0)) {
        (void)snprintf(s->cmd_result, sizeof(s->cmd_result), "no-ack");
        (void)snprintf(s->cmd_text, sizeof(s->cmd_text), "the command could not be sent");
        s->cmd_state = CMD_DONE;
        return;
    }
    s->commands++;
    s->cmd_deadline_s = sim_node_now_s() + s->o->ack_timeout_s;
    s->cmd_state = CMD_SENT;
}

/* ---- the HTTP side (libmicrohttpd's threads) ----------------------------------------------------- */

static enum MHD_Result reply(struct MHD_Connection *c, unsigned int code, const char *type, const char *body,
                             size_t len, enum MHD_ResponseMemoryMode mode)
{
    struct MHD_Response *r = MHD_create_response_from_buffer(len, (void *)(uintptr_t)body, mode);
    enum MHD_Result ret;

    if (r == NULL) {
        return MHD_NO;
    }
    (void)MHD_add_response_header(r, "Content-Type", type);
    (void)MHD_add_response_header(r, "Cache-Control", "no-store");
    ret = MHD_queue_response(c, code, r);
    MHD_destroy_response(r);
    return ret;
}

static enum MHD_Result reply_text(struct MHD_Connection *c, unsigned int code, const char *type, const char *text)
{
    return reply(c, code, type, text, strlen(text), MHD_RESPMEM_MUST_COPY);
}

/* one event stream: where it is in the ring */
typedef struct {
    srv_t *s;
    uint64_t next;     /* the next sample to send */
    char buf[SAMPLE_LEN + 16U];
    size_t len;
    size_t at;
} stream_t;

static ssize_t stream_read(void *cls, uint64_t pos, char *out, size_t max)
{
    stream_t *st = cls;
    srv_t *s = st->s;

    (void)pos;
    if (st->at >= st->len) {
        struct timespec until;
        (void)pthread_mutex_lock(&s->mu);
        if (s->n > (st->next + RING)) {
            st->next = s->n - RING; /* a client too slow for the ring: it skips ahead */
        }
        (void)clock_gettime(CLOCK_REALTIME, &until);
        until.tv_sec += 1;
        while ((st->next >= s->n) && !s->stop) {
            if (pthread_cond_timedwait(&s->cv, &s->mu, &until) == ETIMEDOUT) {
                break;
            }
        }
        if (s->stop) {
            (void)pthread_mutex_unlock(&s->mu);
            return MHD_CONTENT_READER_END_OF_STREAM;
        }
        if (st->next < s->n) {
            int w = snprintf(st->buf, sizeof(st->buf), "data: %s\n\n", s->ring[st->next % RING]);
            st->len = (w > 0) ? (size_t)w : 0U;
            st->next++;
        } else {
            st->len = (size_t)snprintf(st->buf, sizeof(st->buf), ": idle\n\n"); /* a comment keeps it open */
        }
        st->at = 0U;
        (void)pthread_mutex_unlock(&s->mu);
    }
    {
        size_t k = st->len - st->at;
        k = (k < max) ? k : max;
        (void)memcpy(out, st->buf + st->at, k);
        st->at += k;
        return (ssize_t)k;
    }
}

static void stream_free(void *cls)
{
    stream_t *st = cls;
    (void)pthread_mutex_lock(&st->s->mu);
    st->s->clients--;
    (void)pthread_mutex_unlock(&st->s->mu);
    free(st);
}

static bool number_arg(struct MHD_Connection *c, const char *name, double *x)
{
    const char *v = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, name);
    return (v != NULL) && (sim_node_parse_number(v, x) == 0);
}

/* the command from the request's arguments; NULL, or what is wrong */
static const char *command_of(struct MHD_Connection *c, adcs_command_t *cmd)
{
    static const char *const MODES[4] = {"standby", "rate_damp", "point", "balance"};
    static const adcs_mode_t MODE_OF[4] = {ADCS_MODE_STANDBY, ADCS_MODE_RATE_DAMP, ADCS_MODE_POINT, ADCS_MODE_BALANCE};
    static const char *const EST[3] = {"svd_ekf", "conv_ekf", "mekf"};
    const char *kind = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "kind");
    const char *word;
    double x[3];
    int i;

    (void)memset(cmd, 0, sizeof(*cmd));
    if (kind == NULL) {
        return "no kind";
    }
    if ((strcmp(kind, "mode") == 0) || (strcmp(kind, "balance") == 0)) {
        word = (kind[0] == 'b') ? "balance" : MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "mode");
        for (i = 0; (word != NULL) && (i < 4); i++) {
            if (strcmp(word, MODES[i]) == 0) {
                cmd->kind = ADCS_CMD_SET_MODE;
                cmd->mode = MODE_OF[i];
            }
        }
        return (cmd->kind == ADCS_CMD_NONE) ? "mode: one of standby, rate_damp, point, balance" : NULL;
    }
    if (strcmp(kind, "estimator") == 0) {
        word = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "estimator");
        for (i = 0; (word != NULL) && (i < 3); i++) {
            if (strcmp(word, EST[i]) == 0) {
                cmd->kind = ADCS_CMD_ESTIMATOR;
                cmd->estimator = (adcs_estimator_t)i;
            }
        }
        return (cmd->kind == ADCS_CMD_NONE) ? "estimator: one of svd_ekf, conv_ekf, mekf" : NULL;
    }
    if (strcmp(kind, "target") == 0) {
        if (!number_arg(c, "roll_deg", &x[0]) || !number_arg(c, "pitch_deg", &x[1]) || !number_arg(c, "yaw_deg", &x[2])) {
            return "target: roll_deg, pitch_deg and yaw_deg, numbers";
        }
        cmd->kind = ADCS_CMD_TARGET_EULER;
        cmd->euler_target = (adcs_euler321_t){x[0] * DEG, x[1] * DEG, x[2] * DEG};
        return NULL;
    }
    if (strcmp(kind, "slew") == 0) {
        if (!number_arg(c, "rate_degps", &x[0])) {
            return "slew: rate_degps, a number";
        }
        cmd->kind = ADCS_CMD_SLEW_RATE;
        cmd->slew_rate_radps = x[0] * DEG;
        return NULL;
    }
    return "kind: one of mode, target, slew, estimator, balance";
}

static enum MHD_Result do_command(srv_t *s, struct MHD_Connection *c)
{
    adcs_command_t cmd;
    const char *bad = command_of(c, &cmd);
    char body[400];
    struct timespec until;

    if (bad != NULL) {
        (void)snprintf(body, sizeof(body), "{\"result\":\"refused\",\"text\":\"%s\"}", bad);
        return reply_text(c, MHD_HTTP_BAD_REQUEST, "application/json", body);
    }
    (void)pthread_mutex_lock(&s->mu);
    while ((s->cmd_state == CMD_PENDING) || (s->cmd_state == CMD_SENT)) { /* one command at a time */
        (void)pthread_cond_wait(&s->cv, &s->mu);
    }
    s->cmd = cmd;
    s->cmd_state = CMD_PENDING;
    (void)clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += (time_t)ceil(s->o->ack_timeout_s) + 2;
    while ((s->cmd_state != CMD_DONE) && !s->stop) {
        if (pthread_cond_timedwait(&s->cv, &s->mu, &until) == ETIMEDOUT) {
            break;
        }
    }
    if (s->cmd_state != CMD_DONE) {
        (void)snprintf(s->cmd_result, sizeof(s->cmd_result), "no-ack");
        (void)snprintf(s->cmd_text, sizeof(s->cmd_text), "the server stopped");
    }
    (void)snprintf(body, sizeof(body), "{\"result\":\"%s\",\"seq\":%lld,\"text\":\"%s\"}", s->cmd_result,
                   (long long)s->cmd_seq, s->cmd_text);
    s->cmd_state = CMD_NONE;
    (void)pthread_cond_broadcast(&s->cv);
    (void)pthread_mutex_unlock(&s->mu);
    return reply_text(c, MHD_HTTP_OK, "application/json", body);
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *c, const char *url, const char *method,
                                  const char *version, const char *upload, size_t *upload_len, void **con_cls)
{
    static int first;
    srv_t *s = cls;
    const char *token = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "token");
    bool post = (strcmp(method, "POST") == 0);

    (void)version;
    (void)upload;
    if (*con_cls == NULL) { /* the headers: the body (none is used) comes in later calls */
        *con_cls = &first;
        return MHD_YES;
    }
    if (*upload_len > 0U) {
        *upload_len = 0U;
        return MHD_YES;
    }
    if ((s->o->token != NULL) && ((token == NULL) || (strcmp(token, s->o->token) != 0))) {
        const union MHD_ConnectionInfo *ci = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
        char addr[INET6_ADDRSTRLEN] = "?";
        if ((ci != NULL) && (ci->client_addr != NULL) && (ci->client_addr->sa_family == AF_INET)) {
            (void)inet_ntop(AF_INET, &((const struct sockaddr_in *)(const void *)ci->client_addr)->sin_addr, addr,
                            sizeof(addr));
        }
        (void)pthread_mutex_lock(&s->mu);
        s->refused_requests++;
        (void)pthread_mutex_unlock(&s->mu);
        (void)fprintf(stderr, "adcs-ground serve: refused %s %s from %s: no valid token\n", method, url, addr);
        return reply_text(c, MHD_HTTP_FORBIDDEN, "text/plain", "forbidden: the URL needs the token printed at start\n");
    }
    if (post && (strcmp(url, "/command") == 0)) {
        return do_command(s, c);
    }
    if (strcmp(method, "GET") != 0) {
        return reply_text(c, MHD_HTTP_METHOD_NOT_ALLOWED, "text/plain", "GET, or POST /command\n");
    }
    if (strcmp(url, "/") == 0) {
        return reply(c, MHD_HTTP_OK, "text/html; charset=utf-8", GROUND_PAGE_HTML, strlen(GROUND_PAGE_HTML),
                     MHD_RESPMEM_PERSISTENT);
    }
    if (strcmp(url, "/chart.js") == 0) {
        return (s->chart_js != NULL) ? reply(c, MHD_HTTP_OK, "application/javascript", s->chart_js, s->chart_js_len,
                                             MHD_RESPMEM_PERSISTENT)
                                     : reply_text(c, MHD_HTTP_NOT_FOUND, "text/plain",
                                                  "Chart.js is not installed (" ADCS_CHART_JS ": libjs-chart.js)\n");
    }
    if (strcmp(url, "/status") == 0) {
        char body[400];
        (void)pthread_mutex_lock(&s->mu);
        (void)snprintf(body, sizeof(body),
                       "{\"samples\":%llu,\"clients\":%lu,\"commands\":%lu,\"refused_requests\":%lu,"
                       "\"refused_messages\":%lu,\"table_session\":%lld}",
                       (unsigned long long)s->n, s->clients, s->commands, s->refused_requests, s->refused_messages,
                       (long long)s->session);
        (void)pthread_mutex_unlock(&s->mu);
        return reply_text(c, MHD_HTTP_OK, "application/json", body);
    }
    if (strcmp(url, "/events") == 0) {
        stream_t *st = calloc(1U, sizeof(*st));
        struct MHD_Response *r;
        enum MHD_Result ret;
        if (st == NULL) {
            return MHD_NO;
        }
        st->s = s;
        (void)pthread_mutex_lock(&s->mu);
        st->next = (s->n > RING) ? (s->n - RING) : 0U; /* the last minute first */
        s->clients++;
        (void)pthread_mutex_unlock(&s->mu);
        r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 4096U, stream_read, st, stream_free);
        if (r == NULL) {
            stream_free(st);
            return MHD_NO;
        }
        (void)MHD_add_response_header(r, "Content-Type", "text/event-stream");
        (void)MHD_add_response_header(r, "Cache-Control", "no-store");
        ret = MHD_queue_response(c, MHD_HTTP_OK, r);
        MHD_destroy_response(r);
        return ret;
    }
    return reply_text(c, MHD_HTTP_NOT_FOUND, "text/plain", "not found: /, /events, /status, POST /command\n");
}

static void load_chart_js(srv_t *s)
{
    FILE *f = fopen(ADCS_CHART_JS, "rb");
    long len;

    if (f == NULL) {
        (void)fprintf(stderr, "adcs-ground serve: %s: %s (install libjs-chart.js): the page will have no plots\n",
                      ADCS_CHART_JS, strerror(errno));
        return;
    }
    if ((fseek(f, 0L, SEEK_END) == 0) && ((len = ftell(f)) > 0) && (fseek(f, 0L, SEEK_SET) == 0)) {
        s->chart_js = malloc((size_t)len);
        if ((s->chart_js != NULL) && (fread(s->chart_js, 1U, (size_t)len, f) == (size_t)len)) {
            s->chart_js_len = (size_t)len;
        } else {
            free(s->chart_js);
            s->chart_js = NULL;
        }
    }
    (void)fclose(f);
}

int ground_serve(lcm_t *lcm, const sim_channels_t *ch, const ground_serve_opts_t *o)
{
    static srv_t s; /* the ring is 1.2 MB: not on the stack */
    struct sockaddr_in addr;
    struct MHD_Daemon *d;
    char host[64];
    const char *colon = strrchr(o->listen, ':');
    long port = (colon != NULL) ? strtol(colon + 1, NULL, 10) : -1;
    double end_s = (o->run_s > 0.0) ? (sim_node_now_s() + o->run_s) : 0.0;
    int rc = 0;

    (void)memset(&addr, 0, sizeof(addr));
    if ((colon == NULL) || ((size_t)(colon - o->listen) >= sizeof(host)) || (port < 1) || (port > 65535)) {
        (void)fprintf(stderr, "adcs-ground serve: --listen %s: ADDR:PORT, an IPv4 address and a port 1..65535\n",
                      o->listen);
        return 1;
    }
    (void)memcpy(host, o->listen, (size_t)(colon - o->listen));
    host[colon - o->listen] = '\0';
    addr.sin_family = AF_INET;
    addr.sin_port = htons((uint16_t)port);
    if (inet_pton(AF_INET, host, &addr.sin_addr) != 1) {
        (void)fprintf(stderr, "adcs-ground serve: --listen %s: %s is not an IPv4 address\n", o->listen, host);
        return 1;
    }
    (void)memset(&s, 0, sizeof(s));
    (void)pthread_mutex_init(&s.mu, NULL);
    (void)pthread_cond_init(&s.cv, NULL);
    s.o = o;
    s.ch = ch;
    s.lcm = lcm;
    load_chart_js(&s);
    if ((lcm_subscribe(lcm, ch->telemetry, on_telemetry, &s) == NULL) ||
        (lcm_subscribe(lcm, ch->truth, on_truth, &s) == NULL) || (lcm_subscribe(lcm, ch->ack, on_ack, &s) == NULL)) {
        (void)fprintf(stderr, "adcs-ground serve: LCM: cannot subscribe\n");
        free(s.chart_js);
        return 1;
    }
    d = MHD_start_daemon(MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD,
                         (uint16_t)port, NULL, NULL, on_request, &s, MHD_OPTION_SOCK_ADDR, &addr,
                         MHD_OPTION_CONNECTION_TIMEOUT, 0U, MHD_OPTION_END);
    if (d == NULL) {
        (void)fprintf(stderr, "adcs-ground serve: cannot listen on %s: %s\n", o->listen, strerror(errno));
        free(s.chart_js);
        return 1;
    }
    (void)printf("adcs-ground serve: open http://%s/%s%s\n", o->listen, (o->token != NULL) ? "?token=" : "",
                 (o->token != NULL) ? o->token : "");
    (void)fflush(stdout);
    sim_node_stop_on_signals();
    while (!sim_node_stop_requested() && ((end_s == 0.0) || (sim_node_now_s() < end_s))) {
        if ((lcm_handle_timeout(lcm, 50) < 0) && !sim_node_stop_requested()) {
            (void)fprintf(stderr, "adcs-ground serve: LCM failed\n");
            rc = 1;
            break;
        }
        (void)pthread_mutex_lock(&s.mu);
        if (s.cmd_state == CMD_PENDING) {
            send_pending(&s);
            (void)pthread_cond_broadcast(&s.cv);
        } else if ((s.cmd_state == CMD_SENT) && (sim_node_now_s() > s.cmd_deadline_s)) {
            (void)snprintf(s.cmd_result, sizeof(s.cmd_result), "no-ack");
            (void)snprintf(s.cmd_text, sizeof(s.cmd_text), "no acknowledgement that verifies within %.1f s",
                           o->ack_timeout_s);
            s.cmd_state = CMD_DONE;
            (void)pthread_cond_broadcast(&s.cv);
        } else {
            /* nothing to send */
        }
        (void)pthread_mutex_unlock(&s.mu);
    }
    (void)pthread_mutex_lock(&s.mu);
    s.stop = true;
    (void)pthread_cond_broadcast(&s.cv);
    (void)pthread_mutex_unlock(&s.mu);
    MHD_stop_daemon(d);
    (void)printf("adcs-ground serve: stopped: %llu samples, %lu commands, %lu requests refused\n",
                 (unsigned long long)s.n, s.commands, s.refused_requests);
    free(s.chart_js);
    return rc;
}
