/**
 * @file adcs_table.c
 * @brief adcs-table: the simulated air-bearing table as an LCM node: the
 *        plant, wheels and sensors of a scenario; publishes sensor samples and
 *        truth, applies the OBC's actuator commands, plays the scenario's commands
 *        as signed ground commands, writes the simulator's CSV and summary
 *        (sim_node.h).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim_node.h"
#include "sim_scenario.h"

static void usage(FILE *f)
{
    (void)fprintf(f,
                  "usage: adcs-table --scenario FILE --key FILE [--out DIR] [--no-csv] [--seed N] [--duration S]\n"
                  "                  [--set key=value ...] [--lcm-url URL] [--prefix P]\n"
                  "                  [--lockstep | --speed N] [--timeout S] [--log FILE]\n"
                  "\n"
                  "The table node: simulates the scenario's table (as adcs-sim does), publishes each control\n"
                  "step's sensor sample on P_SENSORS and the truth on P_TRUTH, applies the wheel torques from\n"
                  "P_ACTUATORS and sends the scenario's commands on P_COMMAND. Needs adcs-obc running. Every\n"
                  "message is signed with the lab's key; the run draws a session of its own and takes only\n"
                  "the OBC's answers to it (what it refused is counted in link_refused_*).\n"
                  "Writes DIR/NAME.csv (adcs-sim's columns) and DIR/NAME.summary, and prints the summary.\n"
                  "\n"
                  "  --scenario FILE   scenario file (sim/scenarios/*.scn)\n"
                  "  --out DIR         where the CSV and summary go (default out; created if missing)\n"
                  "  --no-csv          no CSV\n"
                  "  --seed N, --duration S, --set key=value   as adcs-sim\n"
                  "  --key FILE        the lab's key (64 hex digits, mode 0600; adcs-ground keygen FILE writes one)\n"
                  "  --lcm-url URL     the LCM provider (default: $LCM_DEFAULT_URL, else LCM's default multicast)\n"
                  "  --prefix P        channel prefix (default ADCS)\n"
                  "  --lockstep        wait for the OBC's answer to every step: the run is adcs-sim's, bit for bit\n"
                  "  --speed N         free-running at N times real time, 0.001..1e6 (default 1), holding the last command\n"
                  "  --timeout S       lockstep: seconds to wait for the OBC at the start and each step, 0.001..1e6\n"
                  "                    (default 5)\n"
                  "  --log FILE        record every message on the run's channels to FILE, an LCM log\n"
                  "                    (lcm-logplayer reads it; adcs-log2csv turns it into the CSV)\n"
                  "  --help            this text\n"
                  "\n"
                  "SIGINT (Ctrl-C) or SIGTERM ends the run at the next step: the CSV and the summary cover the\n"
                  "steps flown, and the summary says node_stopped.\n"
                  "\n"
                  "Exit status: 0 the run completed, or was stopped by a signal; 1 it failed (no OBC, a lost message in lockstep, LCM, an\n"
                  "unwritable file); 2 bad command line or scenario.\n");
}

int main(int argc, char **argv)
{
    static sim_scenario_t sc;
    uint8_t key[SIM_LINK_KEY_BYTES];
    sim_table_node_opts_t o = {"ADCS", false, 1.0, 5.0, NULL, NULL};
    sim_summary_t sum;
    sim_node_stats_t stats;
    const char *key_path = NULL;
    const char *url = NULL;
    const char *log_path = NULL;
    const char *out_dir = "out";
    const char *scenario = NULL;
    bool no_csv = false;
    char err[640];
    char path[1200];
    FILE *csv = NULL;
    FILE *f;
    lcm_t *lcm;
    int rc = 0;
    int i;
    const char *speed_s = NULL;
    const char *timeout_s = NULL;
    const sim_cli_option_t opts[] = {{"--key", &key_path, NULL},     {"--lcm-url", &url, NULL},
                                     {"--prefix", &o.prefix, NULL},  {"--log", &log_path, NULL},
                                     {"--out", &out_dir, NULL},      {"--scenario", &scenario, NULL},
                                     {"--speed", &speed_s, NULL},    {"--timeout", &timeout_s, NULL},
                                     {"--lockstep", NULL, &o.lockstep}, {"--no-csv", NULL, &no_csv},
                                     {"--set", NULL, NULL},          {"--seed", NULL, NULL},
                                     {"--duration", NULL, NULL},     {NULL, NULL, NULL}};
    const char *const names[2] = {"--speed", "--timeout"};
    double *const values[2] = {&o.speed, &o.timeout_s};
    int parsed = sim_cli_parse(argc, argv, opts, "adcs-table", NULL);

    if (parsed == 1) {
        usage(stdout);
        return 0;
    }
    if (parsed != 0) {
        return parsed;
    }
    for (i = 0; i < 2; i++) {
        const char *v = (i == 0) ? speed_s : timeout_s;
        /* --speed from 1e-3 (its period and the waits it sets, in ms, must fit an int), --timeout from
         * a millisecond */
        if ((v != NULL) && ((sim_node_parse_number(v, values[i]) != 0) || !(*values[i] >= 1e-3) ||
                            !(*values[i] <= 1e6))) {
            (void)fprintf(stderr, "adcs-table: %s %s: a number in [0.001, 1e6]\n", names[i], v);
            return 2;
        }
    }
    if ((log_path != NULL) && ((strpbrk(log_path, "?#") != NULL) || (strlen(log_path) > 1000U))) {
        /* the path goes into an LCM URL, file://PATH?mode=w: a '?' would start its options
         * (x?mode=a truncated the file x) */
        (void)fprintf(stderr, "adcs-table: --log %s: a path without '?' or '#', of at most 1000 characters\n",
                      log_path);
        return 2;
    }
    if (scenario == NULL) {
        (void)fprintf(stderr, "adcs-table: --scenario FILE is required (--help)\n");
        return 2;
    }
    if (sim_scenario_args(&sc, argc, argv, opts, "adcs-table", err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (sc.mc_runs > 0U) {
        (void)fprintf(stderr, "adcs-table: a Monte Carlo scenario runs in adcs-sim only (monte_carlo_runs = 0 here)\n");
        return 2;
    }
    if (key_path == NULL) {
        (void)fprintf(stderr, "adcs-table: --key FILE is required: every message of the link is signed (--help)\n");
        return 2;
    }
    if (sim_link_key_load(key_path, key, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-table: %s\n", err);
        return 2;
    }
    o.key = key;
    if (sim_make_dirs(out_dir) != 0) {
        (void)fprintf(stderr, "adcs-table: cannot create %s: %s\n", out_dir, strerror(errno));
        return 1;
    }
    if (!no_csv) {
        (void)snprintf(path, sizeof(path), "%s/%s.csv", out_dir, sc.name);
        csv = fopen(path, "w");
        if (csv == NULL) {
            (void)fprintf(stderr, "adcs-table: cannot write %s: %s\n", path, strerror(errno));
            return 1;
        }
        sim_csv_header(csv);
    }
    if (log_path != NULL) {
        (void)snprintf(path, sizeof(path), "file://%s?mode=w", log_path);
        o.log = lcm_create(path);
        if (o.log == NULL) {
            (void)fprintf(stderr, "adcs-table: cannot write the log %s (LCM's file provider)\n", log_path);
            return 1;
        }
    }
    lcm = lcm_create(url);
    if (lcm == NULL) {
        (void)fprintf(stderr, "adcs-table: LCM: cannot open %s\n", (url != NULL) ? url : "the default provider");
        return 1;
    }
    sim_node_stop_on_signals();
    if (sim_table_node_run(lcm, &sc, csv, &o, &sum, &stats, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-table: %s: %s\n", sc.name, err);
        rc = 1;
    }
    lcm_destroy(lcm);
    if (o.log != NULL) {
        lcm_destroy(o.log);
    }
    if ((csv != NULL) && (fclose(csv) != 0)) {
        (void)fprintf(stderr, "adcs-table: write failed: %s/%s.csv: %s\n", out_dir, sc.name, strerror(errno));
        rc = 1;
    }
    if (rc == 0) {
        sim_summary_print(stdout, &sc, &sum);
        sim_node_stats_print(stdout, &stats, o.lockstep);
        (void)snprintf(path, sizeof(path), "%s/%s.summary", out_dir, sc.name);
        f = fopen(path, "w");
        if (f == NULL) {
            (void)fprintf(stderr, "adcs-table: cannot write %s: %s\n", path, strerror(errno));
            return 1;
        }
        sim_summary_print(f, &sc, &sum);
        if (stats.stopped) {
            (void)fprintf(f, "node_stopped: by a signal before the scenario's end\n");
        }
        if (fclose(f) != 0) {
            (void)fprintf(stderr, "adcs-table: write failed: %s: %s\n", path, strerror(errno));
            rc = 1;
        }
    }
    return rc;
}
