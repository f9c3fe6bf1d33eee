/**
 * @file adcs_obc.c
 * @brief adcs-obc: the flight node. Subscribes to sensor samples, runs
 *        adcs_step() on each, publishes actuator commands and telemetry, takes
 *        authenticated ground commands and acknowledges them (sim_node.h). Every
 *        message is signed with the lab's key and bound to a session (sim_link.h).
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_node.h"
#include "sim_scenario.h"

static void usage(FILE *f)
{
    (void)fprintf(f,
                  "usage: adcs-obc --key FILE [--scenario FILE] [--set key=value ...] [--lcm-url URL]\n"
                  "                [--prefix P] [--lockstep | --speed N]\n"
                  "\n"
                  "The OBC node: runs adcs_step() on each sensor sample from P_SENSORS and publishes the wheel\n"
                  "torques on P_ACTUATORS and telemetry on P_TELEMETRY; takes ground commands on P_COMMAND and\n"
                  "acknowledges each on P_COMMAND_ACK. Runs until SIGINT or SIGTERM, serving one table run after\n"
                  "another: each run it admits restarts the executive as at boot. With no sample of its run for\n"
                  "10 s (lockstep) or max(2 s, 20 control periods) it idles: no actuator command, every ground\n"
                  "command refused, telemetry (mode SAFE) 5 times a second until a new run comes.\n"
                  "\n"
                  "  --scenario FILE   the flight configuration: the file's flight keys, control rate and table\n"
                  "                    masses (adcs-sim --help lists the keys; default: the built-in defaults)\n"
                  "  --set key=value   a scenario key, after the file (repeatable)\n"
                  "  --key FILE        the lab's key (64 hex digits, mode 0600; adcs-ground keygen FILE writes one):\n"
                  "                    every message is signed with it, and one that does not verify is refused\n"
                  "  --lcm-url URL     the LCM provider (default: $LCM_DEFAULT_URL, else LCM's default multicast)\n"
                  "  --prefix P        channel prefix (default ADCS)\n"
                  "  --lockstep        step on every sample only (the table waits for each answer)\n"
                  "  --speed N         free-running at N times real time, 0.001..1e6 (default 1): with no sample 1.5 control\n"
                  "                    periods after the last, step without one (its sensors stale)\n"
                  "  --help            this text\n"
                  "\n"
                  "Exit status: 0 stopped by a signal; 1 LCM or the configuration failed; 2 bad command line.\n"
                  "At exit it prints its steps and link counters on stderr.\n");
}

int main(int argc, char **argv)
{
    static sim_scenario_t sc;
    static sim_obc_node_t node;
    uint8_t key[SIM_LINK_KEY_BYTES];
    const char *key_path = NULL;
    const char *url = NULL;
    const char *prefix = "ADCS";
    bool lockstep = false;
    double speed = 1.0;
    adcs_config_t cfg;
    char err[640];
    lcm_t *lcm;
    int rc = 0;
    const char *speed_s = NULL;
    const sim_cli_option_t opts[] = {{"--key", &key_path, NULL},  {"--lcm-url", &url, NULL},
                                     {"--prefix", &prefix, NULL}, {"--speed", &speed_s, NULL},
                                     {"--lockstep", NULL, &lockstep}, {"--scenario", NULL, NULL},
                                     {"--set", NULL, NULL},       {NULL, NULL, NULL}};
    int parsed = sim_cli_parse(argc, argv, opts, "adcs-obc", NULL);

    if (parsed == 1) {
        usage(stdout);
        return 0;
    }
    if (parsed != 0) {
        return parsed;
    }
    if ((speed_s != NULL) &&
        ((sim_node_parse_number(speed_s, &speed) != 0) || !(speed >= 1e-3) || !(speed <= 1e6))) {
        (void)fprintf(stderr, "adcs-obc: --speed %s: a number in [0.001, 1e6]\n", speed_s);
        return 2;
    }
    if (sim_scenario_args(&sc, argc, argv, opts, "adcs-obc", err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (key_path == NULL) {
        (void)fprintf(stderr, "adcs-obc: --key FILE is required: every message of the link is signed (--help)\n");
        return 2;
    }
    if (sim_link_key_load(key_path, key, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-obc: %s\n", err);
        return 2;
    }
    lcm = lcm_create(url);
    if (lcm == NULL) {
        (void)fprintf(stderr, "adcs-obc: LCM: cannot open %s\n", (url != NULL) ? url : "the default provider");
        return 1;
    }
    sim_flight_config(&sc, &cfg);
    if (sim_obc_node_init(&node, lcm, prefix, &cfg, key, lockstep, speed, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-obc: %s\n", err);
        lcm_destroy(lcm);
        return (strstr(err, "prefix") != NULL) ? 2 : 1;
    }
    (void)fprintf(stderr, "adcs-obc: %s on %s_*, %s\n", (url != NULL) ? url : "LCM default", prefix,
                  lockstep ? "lockstep" : "free-running");
    sim_node_stop_on_signals();
    while (!sim_node_stop_requested() && (rc == 0)) {
        if ((sim_obc_node_poll(&node, 100) != 0) && !sim_node_stop_requested()) { /* a signal interrupts the wait */
            (void)fprintf(stderr, "adcs-obc: LCM failed\n");
            rc = 1;
        }
    }
    {
        const sim_link_counters_t *c = &node.link;
        (void)fprintf(stderr,
                      "adcs-obc: %llu steps; commands passed %d, refused: session %d, tag %d, replayed %d, "
                      "malformed %d, busy %d; samples malformed %d, tag %d, session %d, lost %d, late %d; "
                      "steps refused %d\n",
                      (unsigned long long)node.steps, (int)c->cmd_passed, (int)c->cmd_session, (int)c->cmd_bad_tag,
                      (int)c->cmd_replayed, (int)c->cmd_malformed, (int)c->cmd_busy, (int)c->samples_malformed,
                      (int)c->samples_bad_tag, (int)c->samples_session, (int)c->samples_lost, (int)c->samples_late,
                      (int)c->steps_refused);
    }
    sim_obc_node_close(&node);
    lcm_destroy(lcm);
    return rc;
}
