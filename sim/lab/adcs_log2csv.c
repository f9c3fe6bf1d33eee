/**
 * @file adcs_log2csv.c
 * @brief adcs-log2csv: an LCM log of a run (adcs-table --log, or lcm-logger)
 *        as the simulator's CSV: a row per control step that has both its truth
 *        (P_TRUTH) and its telemetry (P_TELEMETRY), in adcs-sim's columns. For a
 *        lockstep run the CSV is the one adcs-table and adcs-sim write. Only
 *        messages that verify with the lab's key are read, and a row pairs a
 *        truth and a telemetry message of the same table run (sim_link.h).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <lcm/eventlog.h>
#include <stdio.h>
#include <string.h>

#include "sim_lcm.h"
#include "sim_node.h"
#include "sim_run.h"

static void usage(FILE *f)
{
    (void)fprintf(f, "usage: adcs-log2csv --key FILE [--prefix P] LOG [CSV]\n"
                     "\n"
                     "Reads the LCM log LOG and writes the simulator's CSV to CSV (default: standard output):\n"
                     "one row per control step with both its truth (P_TRUTH, from adcs-table) and its telemetry\n"
                     "(P_TELEMETRY, from adcs-obc) of the same table run, in the order logged. A message whose\n"
                     "tag does not verify with the key is skipped and counted (stderr).\n"
                     "\n"
                     "  --key FILE   the lab's key (64 hex digits, mode 0600)\n"
                     "  --prefix P   channel prefix (default ADCS)\n"
                     "  --help       this text\n"
                     "\n"
                     "Exit status: 0 written (the row count on stderr); 1 LOG unreadable, a malformed message on\n"
                     "those channels that verifies, or no rows; 2 bad command line or key file.\n");
}

int main(int argc, char **argv)
{
    const char *prefix = "ADCS";
    const char *key_path = NULL;
    uint8_t key[SIM_LINK_KEY_BYTES];
    char err[640];
    long refused = 0;
    const char *in_path = NULL;
    const char *out_path = NULL;
    sim_channels_t ch;
    adcs_table_truth_t truth;
    bool have_truth = false;
    lcm_eventlog_t *log;
    lcm_eventlog_event_t *ev;
    FILE *out = stdout;
    long rows = 0;
    long bad = 0;
    int i;

    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if ((strcmp(argv[i], "--prefix") == 0) && (i + 1 < argc)) {
            prefix = argv[++i];
        } else if ((strcmp(argv[i], "--key") == 0) && (i + 1 < argc)) {
            key_path = argv[++i];
        } else if ((argv[i][0] == '-') && (argv[i][1] != '\0')) {
            (void)fprintf(stderr, "adcs-log2csv: unknown option %s (--help)\n", argv[i]);
            return 2;
        } else if (in_path == NULL) {
            in_path = argv[i];
        } else if (out_path == NULL) {
            out_path = argv[i];
        } else {
            (void)fprintf(stderr, "adcs-log2csv: too many arguments (--help)\n");
            return 2;
        }
    }
    if ((in_path == NULL) || (key_path == NULL) || (sim_channels_init(&ch, prefix) != 0)) {
        (void)fprintf(stderr, "adcs-log2csv: --key FILE, a LOG and a valid prefix are needed (--help)\n");
        return 2;
    }
    if (sim_link_key_load(key_path, key, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-log2csv: %s\n", err);
        return 2;
    }
    log = lcm_eventlog_create(in_path, "r");
    if (log == NULL) {
        (void)fprintf(stderr, "adcs-log2csv: cannot read %s: %s\n", in_path, strerror(errno));
        return 1;
    }
    if ((out_path != NULL) && ((out = fopen(out_path, "w")) == NULL)) {
        (void)fprintf(stderr, "adcs-log2csv: cannot write %s: %s\n", out_path, strerror(errno));
        lcm_eventlog_destroy(log);
        return 1;
    }
    sim_csv_header(out);
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        bool ours = (strcmp(ev->channel, ch.truth) == 0) || (strcmp(ev->channel, ch.telemetry) == 0);
        if (ours && ((ev->datalen < 0) || !sim_link_opens(ev->data, (size_t)ev->datalen, key))) {
            refused++; /* not signed with the key: skipped */
        } else if (strcmp(ev->channel, ch.truth) == 0) {
            have_truth = (adcs_table_truth_t_decode(ev->data, 0, ev->datalen, &truth) == ev->datalen);
            bad += have_truth ? 0 : 1;
        } else if (strcmp(ev->channel, ch.telemetry) == 0) {
            adcs_telemetry_t tm;
            if (adcs_telemetry_t_decode(ev->data, 0, ev->datalen, &tm) != ev->datalen) {
                bad++;
            } else if (have_truth && (tm.seq == truth.seq) && (tm.table_session == truth.table_session)) {
                sim_truth_t tr;
                adcs_output_t o;
                sim_lcm_to_truth(&truth, &tr);
                sim_lcm_to_output(&tm, &o);
                sim_csv_row(out, &tr, &o);
                rows++;
                have_truth = false;
            } else {
                /* telemetry without its step's truth (the OBC's announcement, a lost message) */
            }
        } else {
            /* another channel */
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    if ((out != stdout) && (fclose(out) != 0)) {
        (void)fprintf(stderr, "adcs-log2csv: write failed: %s\n", out_path);
        return 1;
    }
    (void)fprintf(stderr, "adcs-log2csv: %ld rows%s", rows, (bad > 0) ? ", with malformed messages" : "");
    (void)fprintf(stderr, (refused > 0) ? "; %ld messages refused: they do not verify with the key\n" : "\n", refused);
    return ((rows > 0) && (bad == 0)) ? 0 : 1;
}
