/**
 * @file adcs_ground.c
 * @brief adcs-ground: the ground station's command line. Sends one
 *        authenticated command to the OBC node and reports its acknowledgement
 *        (by exit status and message), watches telemetry as a live view, or
 *        writes a new key file. It takes only telemetry and acknowledgements that
 *        verify with the lab's key, and binds its command to the table run that
 *        telemetry names (sim_link.h).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ground_serve.h"
#include "sim_lcm.h"
#include "sim_link.h"
#include "sim_node.h"

#define DEG (ADCS_PI / 180.0)

static void usage(FILE *f)
{
    (void)fprintf(f,
                  "usage: adcs-ground [--lcm-url URL] [--prefix P] [--key FILE] [--timeout S] [--seq N] [--id N]\n"
                  "                   [--every K] [--lines] COMMAND [ARGS]    (the options before the command)\n"
                  "\n"
                  "Commands to the OBC node (signed with --key, for the table run its telemetry names, with a seq\n"
                  "above the last it passed; the answer is its acknowledgement):\n"
                  "  mode standby|rate_damp|point|balance switch mode (SAFE is the executive's own)\n"
                  "  target ROLL PITCH YAW               point at Euler 3-2-1 angles [deg]\n"
                  "  quat Q1 Q2 Q3 Q4                    point at q_RN, scalar last (unit within 1e-6)\n"
                  "  slew RATE                           slew rate limit [deg/s]\n"
                  "  estimator svd|conv|mekf             switch estimator (it is re-initialised)\n"
                  "  masses DX DY DZ                     the balance masses were moved [mm]\n"
                  "Other commands:\n"
                  "  watch [COUNT]                       the live view: on a terminal, redrawn in place (time,\n"
                  "                                      mode, attitude, target and pointing error, rates, wheels\n"
                  "                                      against their limit, biases with sigma, health by name,\n"
                  "                                      link counters, a notice when telemetry or sensor data\n"
                  "                                      stop); else, or with --lines, a line per message (every\n"
                  "                                      10th with --every 10); COUNT messages (exit 3 if the\n"
                  "                                      telemetry stops for --timeout first) or until Ctrl-C\n"
                  "  serve                               the ground station in a browser: an HTTP server on --listen\n"
                  "                                      with live plots of the telemetry and a command form whose\n"
                  "                                      commands it signs with --key (doc: sim/lab/README.md);\n"
                  "                                      until Ctrl-C\n"
                  "  keygen FILE                         write a new random key (mode 0600; not over a file)\n"
                  "\n"
                  "  --lcm-url URL   the LCM provider (default: $LCM_DEFAULT_URL, else LCM's default multicast)\n"
                  "  --prefix P      channel prefix (default ADCS)\n"
                  "  --key FILE      the lab's key (64 hex digits, mode 0600): needed by every command but keygen\n"
                  "  --timeout S     seconds to wait for telemetry, and then for the acknowledgement, 0..1e6\n"
                  "                  (default 2)\n"
                  "  --seq N         the command's sequence number, 1..9e15 (default: microseconds since 1970, or\n"
                  "                  one above the last the OBC passed in this run if that is greater); the OBC\n"
                  "                  refuses one not above its last\n"
                  "  --id N          the command's id, echoed in telemetry (default: seq's low 31 bits)\n"
                  "  --every K       watch: every K-th message (default 1)\n"
                  "  --lines         watch: a line per message even on a terminal\n"
                  "  --listen A:P    serve: the IPv4 address and port (default 127.0.0.1:8080, loopback)\n"
                  "  --remote        serve: allow an address beyond loopback; every request then needs the\n"
                  "                  per-run token printed at start (one without it is refused, counted, logged)\n"
                  "  --help          this text\n"
                  "\n"
                  "Only telemetry and acknowledgements signed with the key are believed (one that does not\n"
                  "verify is counted, or shown as a hint: an OBC with another key, or a forgery).\n"
                  "Exit status: 0 accepted (watch: COUNT lines seen; keygen: written); 1 rejected (the reason\n"
                  "is printed); 2 bad command line or key file; 3 no telemetry or acknowledgement that\n"
                  "verifies in time, the OBC idle (no table run to command), or LCM failed.\n");
}

typedef struct {
    int64_t seq;
    int64_t session;    /**< the command's table run */
    const uint8_t *key; /**< the link's: only an acknowledgement it verifies is taken */
    bool got;
    bool unverified;    /**< one of this seq came that does not verify (its text in hint) */
    adcs_cmd_ack_t ack;
    char text[160];
    char hint[160];
} ack_wait_t;

static void on_ack(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    ack_wait_t *w = user;
    adcs_cmd_ack_t m;

    (void)channel;
    if (sim_lcm_decode_ack(rbuf->data, (int)rbuf->data_size, &m) < 0) {
        return;
    }
    if ((m.seq == w->seq) && (m.session == w->session) && sim_link_ack_verifies(&m, w->key)) {
        w->got = true;
        w->ack = m;
        (void)snprintf(w->text, sizeof(w->text), "%s", m.text);
        w->ack.text = w->text;
    } else if (m.seq == w->seq) {
        w->unverified = true; /* a forgery, another key's OBC, or one without a key: not trusted */
        (void)snprintf(w->hint, sizeof(w->hint), "%s: %s", m.accepted ? "accepted" : "rejected", m.text);
    } else {
        /* another command's */
    }
    adcs_cmd_ack_t_decode_cleanup(&m);
}

typedef struct {
    const uint8_t *key; /**< only telemetry it verifies is taken */
    long count;
    long every;
    long seen;
    long printed;
    long unverified;    /**< telemetry messages that do not verify (refused) */
    bool got;           /**< a telemetry message that verifies has come (seq -1 included) */
    int64_t session;    /**< its table run (0: the OBC idles) */
    int64_t last_seq;   /**< the last command seq the OBC passed in that run */
    bool live;          /**< the live view (a terminal): redrawn in place by the loop, not a line per message */
    bool have;          /**< last holds a stepping message */
    adcs_telemetry_t last; /**< the last stepping message */
    double first_t_s;   /**< [s] its telemetry time, the first one's (the elapsed time's origin) */
    double rx_s;        /**< [s] when the last stepping message came (sim_node_now_s) */
    double idle_rx_s;   /**< [s] when the last announcement of an idle OBC came (0: none) */
} watch_t;

#define RPM_PER_RADPS (30.0 / ADCS_PI)

/** The pointing error: the estimate against the target [deg]. */
static double pointing_error_deg(const adcs_telemetry_t *m)
{
    adcs_quat_t q = adcs_quat(m->q_BN[0], m->q_BN[1], m->q_BN[2], m->q_BN[3]);
    adcs_quat_t t = adcs_quat(m->q_target_RN[0], m->q_target_RN[1], m->q_target_RN[2], m->q_target_RN[3]);

    return adcs_quat_angle_between(q, t) / DEG;
}

/** A line of the plain (not a terminal) view: one per telemetry message. */
static void print_line(watch_t *w, const adcs_telemetry_t *m)
{
    char utc[40];
    char names[400];

    if (w->printed == 0) {
        (void)printf("%8s %9s %-22s %-9s %-8s %8s %8s %8s %8s %8s %9s %9s %9s %6s %6s %6s %5s %5s %5s %s\n", "seq",
                     "elapsed_s", "utc", "mode", "est", "roll_deg", "pitch_deg", "yaw_deg", "err_deg", "sig_deg",
                     "wx_dps", "wy_dps", "wz_dps", "wx_rpm", "wy_rpm", "wz_rpm", "cmdok", "rej", "lost", "health");
    }
    sim_lcm_utc_text(m->t_s, utc, sizeof(utc));
    sim_lcm_health_names((uint32_t)m->health, ",", names, sizeof(names));
    (void)printf("%8lld %9.2f %-22s %-9s %-8s %8.3f %8.3f %8.3f %8.3f %8.4f %9.4f %9.4f %9.4f %6.0f %6.0f %6.0f %5d %5lld "
                 "%5d %s\n",
                 (long long)m->seq, m->t_s - w->first_t_s, utc, adcs_mode_name((adcs_mode_t)m->mode),
                 adcs_estimator_name((adcs_estimator_t)m->estimator), m->euler_rad[0] / DEG, m->euler_rad[1] / DEG,
                 m->euler_rad[2] / DEG, pointing_error_deg(m),
                 fmax(fmax(m->att_sigma_rad[0], m->att_sigma_rad[1]), m->att_sigma_rad[2]) / DEG,
                 m->omega_B_radps[0] / DEG, m->omega_B_radps[1] / DEG, m->omega_B_radps[2] / DEG,
                 m->wheel_radps[0] * RPM_PER_RADPS, m->wheel_radps[1] * RPM_PER_RADPS, m->wheel_radps[2] * RPM_PER_RADPS,
                 (int)m->counters[6], sim_lcm_refused_commands(m), (int)m->link_samples_lost, names);
    (void)fflush(stdout);
}

/** The live view, redrawn in place (ANSI: cursor home, each line cleared to its end). */
static void draw_live(const watch_t *w, const char *channel, double now_s, double stale_s)
{
    const adcs_telemetry_t *m = &w->last;
    char utc[40];
    char names[400];
    char notice[256];
    double age = now_s - w->rx_s;
    double wmax = 0.0;
    const char *missing[5];
    size_t n_missing = 0U;
    static const uint32_t SENSOR_BITS[5] = {ADCS_HEALTH_GYRO_OK, ADCS_HEALTH_ACCEL_OK, ADCS_HEALTH_MAG_OK,
                                            ADCS_HEALTH_SUN_OK, ADCS_HEALTH_WHEELS_OK};
    static const char *const SENSOR_NAMES[5] = {"gyro", "accelerometer", "magnetometer", "Sun sensor",
                                                "tachometers"};

    (void)printf("\033[H");
    (void)printf("adcs-ground watch: %s (Ctrl-C to stop)\033[K\n", channel);
    if (!w->have) {
        (void)printf("waiting for telemetry of a table run%s\033[K\n\033[J",
                     (w->idle_rx_s > 0.0) ? ": the OBC idles (no table run)" : "");
        (void)fflush(stdout);
        return;
    }
    sim_lcm_utc_text(m->t_s, utc, sizeof(utc));
    (void)printf("time      %s UTC   elapsed %.1f s   seq %lld\033[K\n", utc, m->t_s - w->first_t_s, (long long)m->seq);
    (void)printf("mode      %-10s estimator %-9s last command id %d: %s\033[K\n", adcs_mode_name((adcs_mode_t)m->mode),
                 adcs_estimator_name((adcs_estimator_t)m->estimator), (int)m->last_cmd_id,
                 sim_link_reason((int)m->last_cmd_result));
    (void)printf("attitude  roll %9.3f  pitch %9.3f  yaw %9.3f deg   sigma %.3f %.3f %.3f deg\033[K\n",
                 m->euler_rad[0] / DEG, m->euler_rad[1] / DEG, m->euler_rad[2] / DEG, m->att_sigma_rad[0] / DEG,
                 m->att_sigma_rad[1] / DEG, m->att_sigma_rad[2] / DEG);
    {
        adcs_euler321_t e = adcs_quat_to_euler321(
            adcs_quat(m->q_target_RN[0], m->q_target_RN[1], m->q_target_RN[2], m->q_target_RN[3]));
        (void)printf("target    roll %9.3f  pitch %9.3f  yaw %9.3f deg   pointing error %.3f deg (estimate)\033[K\n",
                     e.roll_rad / DEG, e.pitch_rad / DEG, e.yaw_rad / DEG, pointing_error_deg(m));
    }
    (void)printf("rate      x %9.4f  y %9.4f  z %9.4f deg/s\033[K\n", m->omega_B_radps[0] / DEG,
                 m->omega_B_radps[1] / DEG, m->omega_B_radps[2] / DEG);
    for (size_t i = 0U; i < 3U; i++) {
        wmax = fmax(wmax, fabs(m->wheel_radps[i]));
    }
    (void)printf("wheels    x %7.0f  y %7.0f  z %7.0f RPM   limit %.0f RPM (the fastest at %.0f%%)\033[K\n",
                 m->wheel_radps[0] * RPM_PER_RADPS, m->wheel_radps[1] * RPM_PER_RADPS, m->wheel_radps[2] * RPM_PER_RADPS,
                 m->wheel_limit_radps * RPM_PER_RADPS,
                 (m->wheel_limit_radps > 0.0) ? (100.0 * wmax / m->wheel_limit_radps) : 0.0);
    (void)printf("gyro bias x %9.5f  y %9.5f  z %9.5f deg/s   sigma %.5f %.5f %.5f\033[K\n",
                 m->gyro_bias_B_radps[0] / DEG, m->gyro_bias_B_radps[1] / DEG, m->gyro_bias_B_radps[2] / DEG,
                 m->gyro_bias_sigma_radps[0] / DEG, m->gyro_bias_sigma_radps[1] / DEG, m->gyro_bias_sigma_radps[2] / DEG);
    (void)printf("mag bias  x %9.1f  y %9.1f  z %9.1f nT      sigma %.1f %.1f %.1f\033[K\n", m->mag_bias_B_nT[0],
                 m->mag_bias_B_nT[1], m->mag_bias_B_nT[2], m->mag_bias_sigma_nT[0], m->mag_bias_sigma_nT[1],
                 m->mag_bias_sigma_nT[2]);
    (void)printf("CoM       x %9.3f  y %9.3f  z %9.3f um      sigma %.3f %.3f %.3f   balance %.2f %.2f %.2f mm\033[K\n",
                 m->com_B_m[0] * 1e6, m->com_B_m[1] * 1e6, m->com_B_m[2] * 1e6, m->com_sigma_m[0] * 1e6,
                 m->com_sigma_m[1] * 1e6, m->com_sigma_m[2] * 1e6, m->balance_mm[0], m->balance_mm[1],
                 m->balance_mm[2]);
    sim_lcm_health_names((uint32_t)m->health, " ", names, sizeof(names));
    (void)printf("health    %s\033[K\n", names);
    (void)printf("link      commands passed %d, refused %lld; samples lost %d, late %d, bad tag %d; telemetry refused "
                 "%ld\033[K\n",
                 (int)m->link_cmd_passed, sim_lcm_refused_commands(m), (int)m->link_samples_lost,
                 (int)m->link_samples_late, (int)m->link_samples_bad_tag, w->unverified);
    for (size_t i = 0U; i < 5U; i++) {
        if (((uint32_t)m->health & SENSOR_BITS[i]) == 0U) {
            missing[n_missing++] = SENSOR_NAMES[i];
        }
    }
    if (age > stale_s) {
        (void)snprintf(notice, sizeof(notice), "NO TELEMETRY for %.1f s%s", age,
                       ((w->idle_rx_s > w->rx_s)) ? ": the OBC idles (the table run ended)" : " (is adcs-obc running?)");
    } else if (n_missing > 0U) {
        int used = snprintf(notice, sizeof(notice), "no sensor data this step from:");
        for (size_t i = 0U; (i < n_missing) && (used > 0) && ((size_t)used < sizeof(notice)); i++) {
            used += snprintf(notice + used, sizeof(notice) - (size_t)used, " %s", missing[i]);
        }
    } else {
        (void)snprintf(notice, sizeof(notice), "-");
    }
    (void)printf("notice    %s\033[K\n\033[J", notice);
    (void)fflush(stdout);
}

static void on_telemetry(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    watch_t *w = user;
    adcs_telemetry_t m;

    (void)channel;
    if (!sim_link_whole_and_signed(adcs_telemetry_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m), rbuf->data,
                                   rbuf->data_size, w->key)) {
        w->unverified++;
        return;
    }
    w->got = true;
    w->session = m.table_session;
    w->last_seq = m.cmd_last_seq;
    if (m.seq < 0) {
        w->idle_rx_s = sim_node_now_s(); /* an announcement: the OBC idles */
        return;
    }
    if (w->every == 0) {
        return; /* a command's wait for the session */
    }
    if (!w->have) {
        w->first_t_s = m.t_s;
    }
    w->have = true;
    w->last = m;
    w->rx_s = sim_node_now_s();
    if ((w->seen++ % w->every) != 0) {
        return;
    }
    if (!w->live) {
        print_line(w, &m);
    }
    w->printed++;
}

/* the command from the words after COMMAND; 0, or -1 (message printed) */
static int build_command(int argc, char **argv, adcs_command_t *c)
{
    static const char *const MODES[4] = {"standby", "rate_damp", "point", "balance"};
    static const adcs_mode_t MODE_OF[4] = {ADCS_MODE_STANDBY, ADCS_MODE_RATE_DAMP, ADCS_MODE_POINT, ADCS_MODE_BALANCE};
    static const char *const EST[3] = {"svd", "conv", "mekf"};
    const char *w = argv[0];
    double x[4] = {0.0, 0.0, 0.0, 0.0};
    int need = 0;
    int i;

    (void)memset(c, 0, sizeof(*c));
    if ((strcmp(w, "mode") == 0) || (strcmp(w, "estimator") == 0)) {
        bool mode = (w[0] == 'm');
        if (argc != 2) {
            (void)fprintf(stderr, "adcs-ground: %s takes one word (--help)\n", w);
            return -1;
        }
        for (i = 0; i < (mode ? 4 : 3); i++) {
            if (strcmp(argv[1], mode ? MODES[i] : EST[i]) == 0) {
                c->kind = mode ? ADCS_CMD_SET_MODE : ADCS_CMD_ESTIMATOR;
                c->mode = MODE_OF[i];
                c->estimator = (adcs_estimator_t)i;
            }
        }
        if (c->kind == ADCS_CMD_NONE) {
            (void)fprintf(stderr, "adcs-ground: %s %s: not one of %s\n", w, argv[1],
                          mode ? "standby, rate_damp, point, balance" : "svd, conv, mekf");
            return -1;
        }
        return 0;
    }
    if (strcmp(w, "target") == 0) {
        c->kind = ADCS_CMD_TARGET_EULER;
        need = 3;
    } else if (strcmp(w, "quat") == 0) {
        c->kind = ADCS_CMD_TARGET_QUAT;
        need = 4;
    } else if (strcmp(w, "slew") == 0) {
        c->kind = ADCS_CMD_SLEW_RATE;
        need = 1;
    } else if (strcmp(w, "masses") == 0) {
        c->kind = ADCS_CMD_MASSES_MOVED;
        need = 3;
    } else {
        (void)fprintf(stderr, "adcs-ground: unknown command %s (--help)\n", w);
        return -1;
    }
    if (argc != (need + 1)) {
        (void)fprintf(stderr, "adcs-ground: %s takes %d numbers (--help)\n", w, need);
        return -1;
    }
    for (i = 0; i < need; i++) {
        if (sim_node_parse_number(argv[i + 1], &x[i]) != 0) {
            (void)fprintf(stderr, "adcs-ground: %s: '%s' is not a number\n", w, argv[i + 1]);
            return -1;
        }
    }
    c->euler_target = (adcs_euler321_t){x[0] * DEG, x[1] * DEG, x[2] * DEG};
    c->q_target_RN = adcs_quat(x[0], x[1], x[2], x[3]);
    c->slew_rate_radps = x[0] * DEG;
    c->masses_moved_mm = adcs_vec3(x[0], x[1], x[2]);
    return 0;
}

/* the key from path (NULL: none given); 0, or -1 (the reason printed) */
static int load_key(const char *path, uint8_t key[SIM_LINK_KEY_BYTES])
{
    char err[640];

    if (path == NULL) {
        (void)fprintf(stderr, "adcs-ground: --key FILE is needed: commands are signed, telemetry verified\n");
        return -1;
    }
    if (sim_link_key_load(path, key, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-ground: %s\n", err);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    uint8_t key[SIM_LINK_KEY_BYTES];
    const char *key_path = NULL;
    const char *url = NULL;
    const char *prefix = "ADCS";
    double timeout_s = 2.0;
    double seq_d = -1.0;
    double id_d = -1.0;
    double every = 1.0;
    bool lines = false;
    bool remote = false;
    const char *listen = "127.0.0.1:8080";
    bool live;
    sim_channels_t ch;
    char err[640];
    lcm_t *lcm;
    int i;

    {
        /* --timeout, --seq, --id, --every: numbers, each with its range */
        const char *num_s[4] = {NULL, NULL, NULL, NULL};
        double *const num[4] = {&timeout_s, &seq_d, &id_d, &every};
        const char *const names[4] = {"--timeout", "--seq", "--id", "--every"};
        const sim_cli_option_t opts[] = {{"--key", &key_path, NULL},    {"--lcm-url", &url, NULL},
                                         {"--prefix", &prefix, NULL},   {"--timeout", &num_s[0], NULL},
                                         {"--seq", &num_s[1], NULL},    {"--id", &num_s[2], NULL},
                                         {"--every", &num_s[3], NULL},  {"--lines", NULL, &lines},
                                         {"--listen", &listen, NULL},   {"--remote", NULL, &remote},
                                         {NULL, NULL, NULL}};
        int parsed = sim_cli_parse(argc, argv, opts, "adcs-ground", &i);
        size_t k;
        if (parsed == 1) {
            usage(stdout);
            return 0;
        }
        if (parsed != 0) {
            return parsed;
        }
        for (k = 0U; k < 4U; k++) {
            double x = 0.0;
            if (num_s[k] == NULL) {
                continue;
            }
            /* whole numbers but the timeout; --seq and --every at least 1; --id an int32 */
            /* --timeout to 1e6 s: its milliseconds must fit the int that LCM waits with */
            if ((sim_node_parse_number(num_s[k], &x) != 0) || !(x >= 0.0) || !(x <= ((k == 0U) ? 1e6 : 9e15)) ||
                ((k != 0U) && (x != floor(x))) || (((k == 1U) || (k == 3U)) && (x < 1.0)) ||
                ((k == 2U) && (x > 2147483647.0))) {
                (void)fprintf(stderr, "adcs-ground: %s %s: out of range\n", names[k], num_s[k]);
                return 2;
            }
            *num[k] = x;
        }
    }
    if (i >= argc) {
        (void)fprintf(stderr, "adcs-ground: a command is needed (--help)\n");
        return 2;
    }
    live = !lines;
    for (int k = i + 1; k < argc; k++) {
        if (strncmp(argv[k], "--", 2U) == 0) {
            (void)fprintf(stderr, "adcs-ground: %s after the command %s: options come before it (adcs-ground %s ... %s)\n",
                          argv[k], argv[i], argv[k], argv[i]);
            return 2;
        }
    }
    {
        static const char *const COMMANDS[9] = {"mode",   "target", "quat",  "slew",  "estimator",
                                                "masses", "watch",  "serve", "keygen"};
        bool known = false;
        for (size_t k = 0U; k < 9U; k++) {
            known = known || (strcmp(argv[i], COMMANDS[k]) == 0);
        }
        if (!known) {
            const char *near = sim_closest(argv[i], COMMANDS, 9U);
            if (near != NULL) {
                (void)fprintf(stderr, "adcs-ground: unknown command %s; did you mean %s? (--help)\n", argv[i], near);
            } else {
                (void)fprintf(stderr, "adcs-ground: unknown command %s (--help)\n", argv[i]);
            }
            return 2;
        }
    }
    if (strcmp(argv[i], "keygen") == 0) {
        if ((argc - i) != 2) {
            (void)fprintf(stderr, "adcs-ground: keygen FILE\n");
            return 2;
        }
        if (sim_link_key_generate(argv[i + 1], err, sizeof(err)) != 0) {
            (void)fprintf(stderr, "adcs-ground: %s\n", err);
            return 2;
        }
        (void)printf("adcs-ground: wrote a new key to %s\n", argv[i + 1]);
        return 0;
    }
    if (sim_channels_init(&ch, prefix) != 0) {
        (void)fprintf(stderr, "adcs-ground: bad channel prefix '%s'\n", prefix);
        return 2;
    }
    if (strcmp(argv[i], "serve") == 0) {
        ground_serve_opts_t o = {listen, NULL, key, timeout_s, 0.0};
        char token[33];
        int rc;
        if ((argc - i) != 1) {
            (void)fprintf(stderr, "adcs-ground: serve takes no words (the options before it: --listen, --remote)\n");
            return 2;
        }
        if (load_key(key_path, key) != 0) {
            return 2;
        }
        if (strncmp(listen, "127.", 4U) != 0) { /* beyond loopback: only when asked, and with a token */
            if (!remote) {
                (void)fprintf(stderr, "adcs-ground: --listen %s is not a loopback address: anyone who reaches it could "
                                      "command the table; add --remote to mean it (a token is then required)\n",
                              listen);
                return 2;
            }
            if (sim_link_random_hex(token, sizeof(token)) != 0) {
                (void)fprintf(stderr, "adcs-ground: no random token\n");
                return 3;
            }
            o.token = token;
        }
        lcm = lcm_create(url);
        if (lcm == NULL) {
            (void)fprintf(stderr, "adcs-ground: LCM: cannot open %s\n", (url != NULL) ? url : "the default");
            return 3;
        }
        rc = ground_serve(lcm, &ch, &o);
        lcm_destroy(lcm);
        return (rc == 0) ? 0 : 3;
    }
    if (strcmp(argv[i], "watch") == 0) {
        watch_t w;
        double end;
        if ((argc - i) > 2) {
            (void)fprintf(stderr, "adcs-ground: watch [COUNT]\n");
            return 2;
        }
        (void)memset(&w, 0, sizeof(w));
        if ((argc - i) == 2) {
            double n = 0.0;
            if ((sim_node_parse_number(argv[i + 1], &n) != 0) || !(n >= 1.0) || (n != floor(n)) || (n > 1e9)) {
                (void)fprintf(stderr, "adcs-ground: watch %s: COUNT is a whole number >= 1\n", argv[i + 1]);
                return 2;
            }
            w.count = (long)n;
        }
        if (load_key(key_path, key) != 0) {
            return 2;
        }
        w.key = key;
        w.every = (long)every;
        lcm = lcm_create(url);
        if ((lcm == NULL) || (lcm_subscribe(lcm, ch.telemetry, on_telemetry, &w) == NULL)) {
            (void)fprintf(stderr, "adcs-ground: LCM: cannot open %s\n", (url != NULL) ? url : "the default");
            return 3;
        }
        sim_node_stop_on_signals();
        w.live = live && (isatty(STDOUT_FILENO) == 1);
        if (w.live) {
            (void)printf("\033[2J"); /* the view is drawn from the top of a clear screen */
        }
        end = sim_node_now_s() + timeout_s;
        while (!sim_node_stop_requested() && ((w.count == 0) || (w.printed < w.count))) {
            long seen = w.seen;
            if (lcm_handle_timeout(lcm, 200) < 0) {
                break;
            }
            if (w.live) {
                draw_live(&w, ch.telemetry, sim_node_now_s(), 1.0);
            }
            if (w.seen != seen) {
                end = sim_node_now_s() + timeout_s;
            } else if ((sim_node_now_s() > end) && ((w.seen == 0) || (w.count > 0))) {
                break; /* none at all, or COUNT asked for and the telemetry stopped */
            } else {
                /* waiting: a live view without COUNT waits for the table to come back */
            }
        }
        lcm_destroy(lcm);
        if (w.unverified > 0) {
            (void)fprintf(stderr, "adcs-ground: %ld telemetry messages refused: they do not verify with this key\n",
                          w.unverified);
        }
        if (w.seen == 0) {
            (void)fprintf(stderr, "adcs-ground: no telemetry of a table run on %s within %.1f s%s\n", ch.telemetry,
                          timeout_s, w.got ? " (the OBC idles)" : "");
            return 3;
        }
        if ((w.count > 0) && (w.printed < w.count) && !sim_node_stop_requested()) {
            (void)fprintf(stderr, "adcs-ground: the telemetry stopped after %ld lines (no message for %.1f s)\n",
                          w.printed, timeout_s);
        }
        return ((w.count == 0) || (w.printed >= w.count)) ? 0 : 3;
    }
    {
        adcs_command_t c;
        adcs_ground_cmd_t msg;
        ack_wait_t w;
        watch_t tel;
        int rc = 3;

        if ((build_command(argc - i, &argv[i], &c) != 0) || (load_key(key_path, key) != 0)) {
            return 2;
        }
        (void)memset(&w, 0, sizeof(w));
        (void)memset(&tel, 0, sizeof(tel));
        tel.key = key;
        w.key = key;
        lcm = lcm_create(url);
        if ((lcm == NULL) || (lcm_subscribe(lcm, ch.telemetry, on_telemetry, &tel) == NULL) ||
            (lcm_subscribe(lcm, ch.ack, on_ack, &w) == NULL)) {
            (void)fprintf(stderr, "adcs-ground: LCM: cannot open %s\n", (url != NULL) ? url : "the default");
            return 3;
        }
        /* the table run to command, and the last seq passed in it: from telemetry that verifies */
        (void)sim_node_handle_until(lcm, &tel.got, sim_node_now_s() + timeout_s);
        if (!tel.got || (tel.session == 0)) {
            if (!tel.got) {
                (void)fprintf(stderr, "adcs-ground: no telemetry that verifies with this key on %s within %.1f s%s\n",
                              ch.telemetry, timeout_s,
                              (tel.unverified > 0) ? " (some that does not: an OBC with another key, or a forgery)"
                                                   : " (is adcs-obc running?)");
            } else {
                (void)fprintf(stderr, "adcs-ground: the OBC idles: no table run to command (start adcs-table)\n");
            }
            lcm_destroy(lcm);
            return 3;
        }
        w.seq = sim_link_command_seq(tel.last_seq);
        w.seq = (seq_d >= 1.0) ? (int64_t)seq_d : w.seq;
        w.session = tel.session;
        c.id = (id_d >= 0.0) ? (uint32_t)id_d : (uint32_t)(w.seq & 0x7FFFFFFF);
        sim_lcm_from_command(&c, w.seq, &msg);
        msg.session = w.session;
        if ((sim_link_sign(&msg, key) != 0) || (adcs_ground_cmd_t_publish(lcm, ch.command, &msg) != 0)) {
            (void)fprintf(stderr, "adcs-ground: the command could not be sent\n");
            lcm_destroy(lcm);
            return 3;
        }
        (void)sim_node_handle_until(lcm, &w.got, sim_node_now_s() + timeout_s);
        lcm_destroy(lcm);
        if (!w.got && w.unverified) {
            (void)fprintf(stderr,
                          "adcs-ground: no acknowledgement of seq %lld within %.1f s, none that verifies with this key: "
                          "one came that does not (it says \"%s\"): a forgery\n",
                          (long long)w.seq, timeout_s, w.hint);
        } else if (!w.got) {
            (void)fprintf(stderr,
                          "adcs-ground: no acknowledgement of seq %lld within %.1f s (is the table still sending "
                          "samples?)\n",
                          (long long)w.seq, timeout_s);
        } else if (w.ack.accepted) {
            (void)printf("accepted: seq %lld id %d\n", (long long)w.seq, (int)w.ack.id);
            rc = 0;
        } else {
            (void)printf("rejected: seq %lld id %d: %s (%d)\n", (long long)w.seq, (int)w.ack.id, w.text,
                         (int)w.ack.result);
            rc = 1;
        }
        return rc;
    }
}
