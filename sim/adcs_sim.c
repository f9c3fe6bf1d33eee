/**
 * @file adcs_sim.c
 * @brief adcs-sim: the host simulator of the air-bearing table. Runs one
 *        scenario closed-loop through adcs_step(), writes its CSV log and
 *        summary under --out and prints the summary.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim_run.h"
#include "sim_scenario.h"

static void usage(FILE *f)
{
    (void)fprintf(f,
                  "usage: adcs-sim --scenario FILE|NAME [--out DIR] [--seed N] [--duration S] [--runs N] [--jobs J]\n"
                  "                [--set key=value ...] [--no-csv] [--print-config]\n"
                  "       adcs-sim --keys-markdown\n"
                  "\n"
                  "Simulates the air-bearing table (rigid body, three reaction wheels, CoM gravity torque,\n"
                  "IMU, magnetometer, Sun sensor) closed-loop through the flight library's adcs_step().\n"
                  "Writes DIR/NAME.csv (one row per control step) and DIR/NAME.summary (the `key: value`\n"
                  "lines it also prints); a Monte Carlo writes DIR/NAME_runs.csv (a row per run) and, for\n"
                  "at most 20 runs, each run's DIR/NAME_NNN.csv. DIR defaults to out/ and is created, with\n"
                  "the directories above it, if missing.\n"
                  "\n"
                  "  --scenario FILE   scenario file, read over the defaults; a NAME without a path (maneuver)\n"
                  "                    is a shipped scenario (sim/scenarios/NAME.scn, or PREFIX/share/adcs/\n"
                  "                    scenarios once installed) unless a file NAME is in the working directory\n"
                  "  --out DIR         where the log and summary go (default out)\n"
                  "  --seed N          noise seed (overrides the file's seed)\n"
                  "  --duration S      simulated seconds (overrides duration_s)\n"
                  "  --runs N          Monte Carlo runs (as --set monte_carlo_runs=N): run r has seed + r, and\n"
                  "                    --seed S --runs 1 replays the run whose seed was S\n"
                  "  --jobs J          processes for the Monte Carlo runs (as --set mc_jobs=J)\n"
                  "  --set key=value   any scenario key, applied after the file (repeatable; `key = value`\n"
                  "                    as one argument, as the files write it, is the same)\n"
                  "  --no-csv          do not write the CSV log (the summary is still written)\n"
                  "  --print-config    print the configuration in effect (the file and the overrides) as a\n"
                  "                    scenario file that loads to it, and exit without running\n"
                  "  --keys-markdown   print every scenario key with its default and range as a Markdown\n"
                  "                    table (doc/scenarios.md) and exit\n"
                  "  --help            this text and every scenario key\n"
                  "\n"
                  "Exit status: 0 run completed; 1 the run failed (refused configuration, unwritable\n"
                  "log); 2 bad command line or scenario (the message names file:line and the reason).\n"
                  "A table touch-down is an event of the run, reported in the summary, not a failure.\n\n");
    sim_scenario_help(f);
}

int main(int argc, char **argv)
{
    static sim_scenario_t sc;
    sim_summary_t sum;
    const char *scenario = NULL;
    const char *out_dir = "out";
    bool no_csv = false;
    char err[512];
    char path[1024];
    FILE *f;
    bool print_config = false;
    bool keys_markdown = false;
    const sim_cli_option_t opts[] = {{"--scenario", &scenario, NULL}, {"--out", &out_dir, NULL},
                                     {"--no-csv", NULL, &no_csv},       {"--set", NULL, NULL},
                                     {"--print-config", NULL, &print_config},
                                     {"--keys-markdown", NULL, &keys_markdown},
                                     {"--runs", NULL, NULL},            {"--jobs", NULL, NULL},
                                     {"--seed", NULL, NULL},            {"--duration", NULL, NULL},
                                     {NULL, NULL, NULL}};
    int rc = sim_cli_parse(argc, argv, opts, "adcs-sim", NULL);

    if (rc == 1) {
        usage(stdout);
        return 0;
    }
    if (rc != 0) {
        return rc;
    }
    if (keys_markdown) {
        sim_scenario_keys_markdown(stdout);
        return 0;
    }
    if (scenario == NULL) {
        (void)fprintf(stderr, "adcs-sim: --scenario FILE is required (--help)\n");
        return 2;
    }
    if (sim_scenario_args(&sc, argc, argv, opts, "adcs-sim", err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "%s\n", err);
        return 2;
    }
    if ((strlen(out_dir) + strlen(sc.name)) > (sizeof(path) - 16U)) {
        /* the longest name written, DIR/NAME_runs.csv or DIR/NAME.summary, must fit whole */
        (void)fprintf(stderr, "adcs-sim: --out: %s/%s... is longer than %u characters\n", out_dir, sc.name,
                      (unsigned)(sizeof(path) - 16U));
        return 2;
    }
    if (print_config) {
        sim_scenario_print(stdout, &sc);
        return (fflush(stdout) == 0) ? 0 : 1;
    }
    if (sim_make_dirs(out_dir) != 0) {
        (void)fprintf(stderr, "adcs-sim: cannot create %s: %s\n", out_dir, strerror(errno));
        return 1;
    }
    if (sim_run(&sc, no_csv ? NULL : out_dir, &sum, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-sim: %s: %s\n", sc.name, err);
        return 1;
    }
    sim_summary_print(stdout, &sc, &sum);
    (void)snprintf(path, sizeof(path), "%s/%s.summary", out_dir, sc.name);
    f = fopen(path, "w");
    if (f == NULL) {
        (void)fprintf(stderr, "adcs-sim: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    sim_summary_print(f, &sc, &sum);
    if (fclose(f) != 0) {
        (void)fprintf(stderr, "adcs-sim: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    return 0;
}
