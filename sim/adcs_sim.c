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
                  "                [--set key=value ...] [--no-csv] [--print-config] [--first-run K --shard FILE]\n"
                  "       adcs-sim --merge [--out DIR] SHARD...\n"
                  "       adcs-sim --keys-markdown | --csv-markdown\n"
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
                  "  --first-run K     with --shard: runs K ... K+N-1 of a campaign (N from --runs), each with\n"
                  "                    seed + r as in one process\n"
                  "  --shard FILE      write the runs' results to FILE (no log, no summary) for --merge\n"
                  "  --merge SHARD...  (first) the campaign's summary and NAME_runs.csv from its shards, as one\n"
                  "                    process would have written them (every run exactly once; the same\n"
                  "                    build of adcs-sim; doc/campaigns.md)\n"
                  "  --set key=value   any scenario key, applied after the file (repeatable; `key = value`\n"
                  "                    as one argument, as the files write it, is the same)\n"
                  "  --no-csv          do not write the CSV log (the summary is still written)\n"
                  "  --print-config    print the configuration in effect (the file and the overrides) as a\n"
                  "                    scenario file that loads to it, and exit without running\n"
                  "  --keys-markdown   print every scenario key with its default and range as a Markdown\n"
                  "                    table (doc/scenarios.md) and exit\n"
                  "  --csv-markdown    print the CSV log's columns with their units as a Markdown table\n"
                  "                    (doc/csv.md) and exit\n"
                  "  --help            this text and every scenario key\n"
                  "\n"
                  "Exit status: 0 run completed; 1 the run failed (refused configuration, unwritable\n"
                  "log); 2 bad command line or scenario (the message names file:line and the reason).\n"
                  "A table touch-down is an event of the run, reported in the summary, not a failure.\n\n");
    sim_scenario_help(f);
}

/** The summary to stdout and to DIR/NAME.summary; 0, or 1 (the reason printed). */
static int write_summary(const char *out_dir, const sim_scenario_t *sc, const sim_summary_t *sum)
{
    char path[1024];
    FILE *f;

    sim_summary_print(stdout, sc, sum);
    (void)snprintf(path, sizeof(path), "%s/%s.summary", out_dir, sc->name);
    f = fopen(path, "w");
    if (f == NULL) {
        (void)fprintf(stderr, "adcs-sim: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    sim_summary_print(f, sc, sum);
    if (fclose(f) != 0) {
        (void)fprintf(stderr, "adcs-sim: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    return 0;
}

/** adcs-sim --merge [--out DIR] SHARD...: the campaign's summary and runs table from its shards. */
static int merge(int argc, char **argv)
{
    static sim_scenario_t sc;
    sim_summary_t sum;
    sim_summary_t *all = NULL;
    const char *out_dir = "out";
    const char **paths = calloc((size_t)argc, sizeof(*paths));
    size_t n = 0U;
    char err[768];
    int rc = 0;

    if (paths == NULL) {
        return 1;
    }
    for (int i = 2; (rc == 0) && (i < argc); i++) {
        if ((strcmp(argv[i], "--out") == 0) && ((i + 1) < argc)) {
            out_dir = argv[++i];
        } else if (strncmp(argv[i], "--", 2U) == 0) {
            (void)fprintf(stderr, "adcs-sim: --merge takes [--out DIR] and the shard files, not %s\n", argv[i]);
            rc = 2;
        } else {
            paths[n++] = argv[i];
        }
    }
    if ((rc == 0) && (sim_mc_merge(paths, n, &sc, &all, err, sizeof(err)) != 0)) {
        (void)fprintf(stderr, "adcs-sim: --merge: %s\n", err);
        rc = 2;
    }
    if ((rc == 0) && (sim_make_dirs(out_dir) != 0)) {
        (void)fprintf(stderr, "adcs-sim: cannot create %s: %s\n", out_dir, strerror(errno));
        rc = 1;
    }
    if (rc == 0) {
        /* the shards' overrides are in their configuration; the summary says where it came from */
        (void)snprintf(sc.overrides, sizeof(sc.overrides), "(merged from %zu shards)", n);
    }
    if ((rc == 0) && (sim_mc_summarise(&sc, all, out_dir, &sum, err, sizeof(err)) != 0)) {
        (void)fprintf(stderr, "adcs-sim: --merge: %s\n", err);
        rc = 1;
    }
    if (rc == 0) {
        rc = write_summary(out_dir, &sc, &sum);
    }
    free(all);
    free(paths);
    return rc;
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
    bool print_config = false;
    bool keys_markdown = false;
    bool csv_markdown = false;
    const char *shard = NULL;
    const sim_cli_option_t opts[] = {{"--scenario", &scenario, NULL}, {"--out", &out_dir, NULL},
                                     {"--no-csv", NULL, &no_csv},       {"--set", NULL, NULL},
                                     {"--print-config", NULL, &print_config},
                                     {"--keys-markdown", NULL, &keys_markdown},
                                     {"--csv-markdown", NULL, &csv_markdown},
                                     {"--runs", NULL, NULL},            {"--jobs", NULL, NULL},
                                     {"--seed", NULL, NULL},            {"--duration", NULL, NULL},
                                     {"--first-run", NULL, NULL},       {"--shard", &shard, NULL},
                                     {NULL, NULL, NULL}};
    int rc;

    if ((argc >= 2) && (strcmp(argv[1], "--merge") == 0)) {
        return merge(argc, argv);
    }
    rc = sim_cli_parse(argc, argv, opts, "adcs-sim", NULL);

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
    if (csv_markdown) {
        sim_csv_markdown(stdout);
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
    if (shard != NULL) {
        if (sim_run_shard(&sc, shard, err, sizeof(err)) != 0) {
            (void)fprintf(stderr, "adcs-sim: %s: %s\n", sc.name, err);
            return 1;
        }
        (void)printf("adcs-sim: runs %u to %u of %s written to %s\n", sc.mc_first_run,
                     sc.mc_first_run + sc.mc_runs - 1U, sc.name, shard);
        return 0;
    }
    if (sc.mc_first_run != 0U) {
        (void)fprintf(stderr, "adcs-sim: --first-run makes a shard: it needs --shard FILE\n");
        return 2;
    }
    if (sim_make_dirs(out_dir) != 0) {
        (void)fprintf(stderr, "adcs-sim: cannot create %s: %s\n", out_dir, strerror(errno));
        return 1;
    }
    if (sim_run(&sc, no_csv ? NULL : out_dir, &sum, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-sim: %s: %s\n", sc.name, err);
        return 1;
    }
    return write_summary(out_dir, &sc, &sum);
}
