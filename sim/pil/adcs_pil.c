/**
 * @file adcs_pil.c
 * @brief adcs-pil: the OBC image in the loop. Starts QEMU's Cortex-M7 board (mps2-an500) with the
 *        image of doc/examples/obc_main.c over the UART HAL of doc/examples/hal_mps2_uart.c, and
 *        flies the scenario's simulated table with it, step for step, over the emulated UART
 *        (doc/pil.md). Host only.
 *
 * The table side is the simulator's (sim_table_*): the same plant, sensors, faults, commands, CSV
 * and summary as adcs-sim. The OBC side is the image: each control step the table's adcs_input_t
 * goes to it as a SENSORS frame, and its WHEELS (and, when adcs_step() returned ADCS_OK, TELEMETRY)
 * frames come back before its READY. The output the table applies is the last telemetry with the
 * step's wheel torques, as the in-process OBC keeps its last output and commands zero torque after
 * a refused step.
 */
#define _POSIX_C_SOURCE 200809L /* fork, pipe, poll, kill, waitpid */

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "pil_frame.h"
#include "sim_run.h"
#include "sim_scenario.h"

#ifndef ADCS_PIL_IMAGE
#define ADCS_PIL_IMAGE "build/m7/pil.elf"
#endif

static void usage(FILE *f)
{
    (void)fprintf(f,
                  "usage: adcs-pil --scenario FILE|NAME [--out DIR] [--no-csv] [--seed N] [--duration S]\n"
                  "                [--set key=value ...] [--image ELF] [--qemu PROGRAM] [--timeout S] [--compare]\n"
                  "       adcs-pil --serial DEVICE [--baud N] --scenario ... (a board on a serial line)\n"
                  "\n"
                  "Processor in the loop: runs the OBC image (doc/examples/obc_main.c over the UART HAL of\n"
                  "doc/examples/hal_mps2_uart.c, built for the Cortex-M7) on QEMU's mps2-an500 board, with no\n"
                  "network (-nic none) and deterministic instruction counting (-icount shift=6), and flies the\n"
                  "scenario's simulated table with it over the board's UART0 (QEMU's stdio), in lockstep: each\n"
                  "control step's sensor frame out, the image's wheel and telemetry frames back. The protocol:\n"
                  "doc/examples/pil_frame.h. Writes DIR/NAME.csv (adcs-sim's columns) and DIR/NAME.summary\n"
                  "(adcs-sim's figures, then the image's: instructions per adcs_step on the M7, median and\n"
                  "worst, and the frames either side dropped), and prints the summary.\n"
                  "\n"
                  "  --scenario FILE|NAME  scenario file, or the name of a shipped one (as adcs-sim)\n"
                  "  --out DIR             where the CSV and summary go (default out; created if missing)\n"
                  "  --no-csv              no CSV\n"
                  "  --seed N, --duration S, --set key=value   as adcs-sim\n"
                  "  --image ELF           the OBC image (default " ADCS_PIL_IMAGE ")\n"
                  "  --qemu PROGRAM        the emulator (default qemu-system-arm)\n"
                  "  --timeout S           seconds to wait for the image at start-up and at each step,\n"
                  "                        0.001..1e6 (default 10)\n"
                  "  --compare             also fly the run in-process (adcs-sim's loop) and once more with the\n"
                  "                        initial wheel speed one unit in the last place higher, and report each\n"
                  "                        step's largest difference from the in-process run relative to its\n"
                  "                        figure's range (pil_vs_in_process_*, in_process_vs_one_ulp_*: the\n"
                  "                        loop's own sensitivity), over the true attitude, rates, wheel speeds\n"
                  "                        and the output's estimate, rate, torques, biases, CoM and sigma\n"
                  "  --serial DEVICE       no emulator: the image runs on a board (or an emulator started by\n"
                  "                        hand) whose UART is DEVICE, a serial line such as a USB adapter's\n"
                  "                        /dev/ttyUSB0 or a pseudo-terminal; set raw, 8N1, no flow control.\n"
                  "                        The board's instruction counts are its cycles if its core does\n"
                  "                        not retire the calibration loop at one instruction a cycle\n"
                  "  --baud N              the serial line's speed: 9600, 19200, 38400, 57600, 115200, 230400,\n"
                  "                        460800 or 921600 (default 115200; a pseudo-terminal ignores it)\n"
                  "  --help                this text\n"
                  "\n"
                  "Exit status: 0 the run completed; 1 it failed (the image did not start or stopped answering,\n"
                  "a frame was dropped, QEMU failed, an unwritable file); 2 bad command line or scenario.\n");
}

/** The emulator and the two ends of its UART. */
typedef struct {
    pid_t pid;       /**< QEMU */
    int to_image;    /**< its stdin: UART0's receive side */
    int from_image;  /**< its stdout: UART0's transmit side */
    pil_rx_t rx;     /**< frames from the image */
    FILE *qemu_err;  /**< QEMU's standard error, shown when the run fails */
    double timeout_s; /**< [s] the longest wait for a frame */
} pil_link_t;

static double now_s(void)
{
    struct timespec t;

    (void)clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (1e-9 * (double)t.tv_nsec);
}

static int start_qemu(pil_link_t *l, const char *qemu, const char *image)
{
    int in[2];
    int out[2];

    l->qemu_err = tmpfile();
    if ((l->qemu_err == NULL) || (pipe(in) != 0) || (pipe(out) != 0)) {
        return -1;
    }
    l->pid = fork();
    if (l->pid < 0) {
        return -1;
    }
    if (l->pid == 0) {
        (void)dup2(in[0], STDIN_FILENO);
        (void)dup2(out[1], STDOUT_FILENO);
        (void)dup2(fileno(l->qemu_err), STDERR_FILENO);
        (void)close(in[0]);
        (void)close(in[1]);
        (void)close(out[0]);
        (void)close(out[1]);
        (void)execlp(qemu, qemu, "-M", "mps2-an500", "-display", "none", "-monitor", "none", "-nic", "none",
                     "-serial", "stdio", "-icount", "shift=6", "-semihosting-config", "enable=on,target=native",
                     "-kernel", image, (char *)NULL);
        (void)fprintf(stderr, "adcs-pil: cannot run %s: %s\n", qemu, strerror(errno));
        _exit(127);
    }
    (void)close(in[0]);
    (void)close(out[1]);
    l->to_image = in[1];
    l->from_image = out[0];
    pil_rx_init(&l->rx);
    return 0;
}

/** The termios speed of a --baud word: 0, or -1 when it is not one of the speeds --help lists. */
static int baud_speed(const char *baud_s, speed_t *speed)
{
    static const struct {
        const char *name;
        speed_t speed;
    } bauds[] = {{"9600", B9600},     {"19200", B19200},   {"38400", B38400},   {"57600", B57600},
                 {"115200", B115200}, {"230400", B230400}, {"460800", B460800}, {"921600", B921600}};
    size_t i;

    for (i = 0U; i < (sizeof(bauds) / sizeof(bauds[0])); i++) {
        if (strcmp(baud_s, bauds[i].name) == 0) {
            *speed = bauds[i].speed;
            return 0;
        }
    }
    return -1;
}

static int open_serial(pil_link_t *l, const char *device, speed_t speed)
{
    struct termios t;
    int fd;

    fd = open(device, O_RDWR | O_NOCTTY);
    if (fd < 0) {
        return -1;
    }
    if (tcgetattr(fd, &t) != 0) {
        (void)close(fd);
        return -1;
    }
    /* raw: no line editing, no translation of CR or NL, no flow control, 8 bits, no parity */
    t.c_iflag &= ~(tcflag_t)(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON | IXOFF);
    t.c_oflag &= ~(tcflag_t)OPOST;
    t.c_lflag &= ~(tcflag_t)(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
    t.c_cflag &= ~(tcflag_t)(CSIZE | PARENB | CSTOPB);
    t.c_cflag |= (tcflag_t)(CS8 | CLOCAL | CREAD);
    t.c_cc[VMIN] = 1;
    t.c_cc[VTIME] = 0;
    if ((cfsetispeed(&t, speed) != 0) || (cfsetospeed(&t, speed) != 0) || (tcsetattr(fd, TCSANOW, &t) != 0)) {
        (void)close(fd);
        return -1;
    }
    (void)tcflush(fd, TCIOFLUSH);
    l->pid = -1;
    l->qemu_err = NULL;
    l->to_image = fd;
    l->from_image = fd;
    pil_rx_init(&l->rx);
    return 0;
}

static int send_frame(pil_link_t *l, pil_type_t type, const void *payload, size_t n)
{
    static uint8_t buf[PIL_HEADER_BYTES + PIL_PAYLOAD_MAX + PIL_CRC_BYTES];
    size_t len = pil_frame_write(buf, type, payload, n);
    size_t done = 0U;

    while (done < len) {
        ssize_t w = write(l->to_image, &buf[done], len - done);
        if (w <= 0) {
            return -1;
        }
        done += (size_t)w;
    }
    return 0;
}

/** The next checked frame from the image: 1, 0 on timeout, -1 when the image's side closed. */
static int next_frame(pil_link_t *l)
{
    static uint8_t buf[4096];
    static size_t have = 0U;
    static size_t at = 0U;
    double deadline = now_s() + l->timeout_s;

    for (;;) {
        while (at < have) {
            uint8_t b = buf[at];
            at++;
            if (pil_rx_byte(&l->rx, b) != 0) {
                return 1;
            }
        }
        {
            struct pollfd p = {l->from_image, POLLIN, 0};
            double left_ms = (deadline - now_s()) * 1e3;
            ssize_t r;
            if (left_ms <= 0.0) {
                return 0;
            }
            if (poll(&p, 1, (int)ceil(left_ms)) <= 0) {
                continue; /* the deadline is checked above */
            }
            r = read(l->from_image, buf, sizeof(buf));
            if (r <= 0) {
                return -1;
            }
            have = (size_t)r;
            at = 0U;
        }
    }
}

static int stop_qemu(pil_link_t *l, bool kill_it)
{
    int st = 0;
    double deadline = now_s() + 5.0;
    pid_t w;

    if (l->pid < 0) { /* a serial line: nothing to wait for */
        (void)close(l->to_image);
        return 0;
    }
    if (kill_it) {
        (void)kill(l->pid, SIGTERM);
    }
    (void)close(l->to_image);
    while (((w = waitpid(l->pid, &st, WNOHANG)) == 0) && (now_s() < deadline)) {
        struct timespec ms = {0, 10000000L};
        (void)nanosleep(&ms, NULL);
    }
    if (w == 0) {
        (void)kill(l->pid, SIGKILL);
        (void)waitpid(l->pid, &st, 0);
        st = -1;
    }
    (void)close(l->from_image);
    return (WIFEXITED(st) && (WEXITSTATUS(st) == 0)) ? 0 : -1;
}

/* the figures of a step compared with the in-process run at full precision: the truth after the step
 * (attitude, rates, wheel speeds) and the flight software's output (estimate, rate, torques, biases,
 * CoM, sigma) */
#define PIL_TRACE_N 29U
static const char *const TRACE_NAMES[PIL_TRACE_N] = {
    "q_BN true 1", "q_BN true 2", "q_BN true 3", "q_BN true 4", "omega_BN_B true x", "omega_BN_B true y",
    "omega_BN_B true z", "wheel speed true x", "wheel speed true y", "wheel speed true z", "q_BN est 1",
    "q_BN est 2", "q_BN est 3", "q_BN est 4", "omega_B_radps x", "omega_B_radps y", "omega_B_radps z",
    "wheel_torque_Nm x", "wheel_torque_Nm y", "wheel_torque_Nm z", "mag_bias_B_nT x", "mag_bias_B_nT y",
    "mag_bias_B_nT z", "com_B_m x", "com_B_m y", "com_B_m z", "att_sigma_rad x", "att_sigma_rad y",
    "att_sigma_rad z"};

/* a step's trace row: the plant at the step's sample (before the step's torques act) and the output */
static void trace_row(double *row, const sim_plant_t *plant, const adcs_output_t *o)
{
    size_t i;

    for (i = 0U; i < 4U; i++) {
        row[i] = plant->q_BN.q[i];
        row[10U + i] = o->q_BN.q[i];
    }
    for (i = 0U; i < 3U; i++) {
        row[4U + i] = plant->omega_BN_B_radps.v[i];
        row[7U + i] = plant->wheel_radps[i];
        row[14U + i] = o->omega_B_radps.v[i];
        row[17U + i] = o->wheel_torque_Nm[i];
        row[20U + i] = o->mag_bias_B_nT.v[i];
        row[23U + i] = o->com_B_m.v[i];
        row[26U + i] = o->att_sigma_rad.v[i];
    }
}

typedef struct {
    double *trace; /* PIL_TRACE_N per step */
    long n;        /* steps so far */
    long max;      /* rows the trace holds */
} trace_t;

/* sim_run_observed's observer: each step's row */
static int trace_step(void *ctx, const sim_plant_t *plant, const adcs_t *adcs, const adcs_output_t *out)
{
    trace_t *t = ctx;

    (void)adcs;
    if (t->n >= t->max) {
        return -1;
    }
    trace_row(&t->trace[(size_t)t->n * PIL_TRACE_N], plant, out);
    t->n++;
    return 0;
}

/** The same run flown in-process (adcs-sim's loop, sim_run_observed), its trace kept: 0, or -1. ulp_up: the
 *  initial wheel speed one unit in the last place higher (the loop's own sensitivity, for comparison). */
static int fly_in_process(const sim_scenario_t *sc_in, bool ulp_up, trace_t *t, char *err, size_t err_len)
{
    static sim_scenario_t sc;
    sim_summary_t sum;

    sc = *sc_in;
    if (ulp_up) {
        sc.initial_wheel_radps = nextafter(sc.initial_wheel_radps, HUGE_VAL);
    }
    t->n = 0;
    return sim_run_observed(&sc, NULL, &sum, trace_step, t, err, err_len);
}

/* Two traces, step by step: each figure's difference relative to the largest magnitude the reference's
 * figure reaches. Prints NAME_max_rel (the largest, its figure and step) and NAME_first_step_beyond_1e-9
 * (-1: none), and NAME_step0_rel, the first step's largest. */
static void compare(FILE *f, const char *name, const double *a, const double *ref, long n)
{
    double scale[PIL_TRACE_N];
    double worst = 0.0;
    double first_step_worst = 0.0;
    long worst_k = 0;
    long first_k = -1;
    size_t worst_j = 0U;
    size_t j;
    long k;

    for (j = 0U; j < PIL_TRACE_N; j++) {
        scale[j] = 0.0;
        for (k = 0; k < n; k++) {
            scale[j] = fmax(scale[j], fabs(ref[((size_t)k * PIL_TRACE_N) + j]));
        }
        if (!(scale[j] > 0.0)) {
            scale[j] = 1.0;
        }
    }
    for (k = 0; k < n; k++) {
        double step_worst = 0.0;
        for (j = 0U; j < PIL_TRACE_N; j++) {
            size_t at = ((size_t)k * PIL_TRACE_N) + j;
            double d = fabs(a[at] - ref[at]) / scale[j];
            if (!(d <= worst)) { /* a NaN on one side is the worst */
                worst = d;
                worst_k = k;
                worst_j = j;
            }
            step_worst = (d > step_worst) ? d : step_worst;
        }
        if ((first_k < 0) && !(step_worst <= 1e-9)) {
            first_k = k;
        }
        if (k == 0) {
            first_step_worst = step_worst;
        }
    }
    (void)fprintf(f, "%s_step0_rel: %.3g\n", name, first_step_worst);
    (void)fprintf(f, "%s_max_rel: %.3g (%s, step %ld)\n", name, worst, TRACE_NAMES[worst_j], worst_k);
    (void)fprintf(f, "%s_first_step_beyond_1e-9: %ld\n", name, first_k);
}

/* what QEMU said, but its note that the board's Ethernet has no network (-nic none is wanted) */
static void show_qemu_err(pil_link_t *l)
{
    char line[512];

    if (l->qemu_err == NULL) {
        return;
    }
    rewind(l->qemu_err);
    while (fgets(line, sizeof(line), l->qemu_err) != NULL) {
        if (strstr(line, "has no peer") == NULL) {
            (void)fprintf(stderr, "%s", line);
        }
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x < y) ? -1 : ((x > y) ? 1 : 0);
}

/** The run over the link: 0, or -1 with the reason in err. */
static int fly(pil_link_t *l, const sim_scenario_t *sc, FILE *csv, sim_summary_t *sum, double *instr, double *trace,
               long *n_steps, uint32_t *image_dropped, char *err, size_t err_len)
{
    static sim_table_t tab;
    static uint8_t wire[PIL_PAYLOAD_MAX];
    adcs_config_t cfg;
    adcs_output_t out;
    adcs_input_t in;
    int got;
    int rc = 0;
    long k = 0;

    sim_flight_config(sc, &cfg);
    if (sim_table_init(&tab, sc, csv, err, err_len) != 0) {
        return -1;
    }
    /* who is there? (a board that booted before the line was open said HELLO to no one) */
    if (send_frame(l, PIL_HELLO, NULL, 0U) != 0) {
        (void)snprintf(err, err_len, "cannot write to the image: %s", strerror(errno));
        return -1;
    }
    got = next_frame(l);
    if ((got != 1) || (pil_rx_type(&l->rx) != PIL_HELLO) || (pil_rx_len(&l->rx) != PIL_HELLO_BYTES)) {
        (void)snprintf(err, err_len, "the image did not say HELLO within %.1f s%s", l->timeout_s,
                       (got < 0) ? " (QEMU ended: is the image a Cortex-M7 PIL image?)" : "");
        return -1;
    }
    {
        const uint8_t *p = pil_rx_payload(&l->rx);
        if ((pil_get_u32(&p[0]) != PIL_PROTOCOL_VERSION) ||
            (pil_get_u32(&p[4]) != pil_wire_size(&PIL_FIELDS_CONFIG)) ||
            (pil_get_u32(&p[8]) != pil_wire_size(&PIL_FIELDS_INPUT)) ||
            (pil_get_u32(&p[12]) != pil_wire_size(&PIL_FIELDS_OUTPUT)) || (pil_get_u32(&p[16]) != pil_fields_fingerprint())) {
            (void)snprintf(err, err_len,
                           "the image speaks protocol %u, payloads %u/%u/%u B (config/input/output), fields %08x; "
                           "this host %u, %u/%u/%u B, %08x: rebuild the image from these headers",
                           (unsigned)pil_get_u32(&p[0]), (unsigned)pil_get_u32(&p[4]), (unsigned)pil_get_u32(&p[8]),
                           (unsigned)pil_get_u32(&p[12]), (unsigned)pil_get_u32(&p[16]), PIL_PROTOCOL_VERSION,
                           (unsigned)pil_wire_size(&PIL_FIELDS_CONFIG), (unsigned)pil_wire_size(&PIL_FIELDS_INPUT),
                           (unsigned)pil_wire_size(&PIL_FIELDS_OUTPUT), (unsigned)pil_fields_fingerprint());
            return -1;
        }
    }
    got = (send_frame(l, PIL_CONFIG, wire, pil_encode(wire, &cfg, &PIL_FIELDS_CONFIG)) == 0) ? next_frame(l) : -1;
    while ((got == 1) && (pil_rx_type(&l->rx) == PIL_HELLO)) {
        got = next_frame(l); /* the answer to our question, when the boot's HELLO came first */
    }
    if ((got != 1) || (pil_rx_type(&l->rx) != PIL_READY)) {
        (void)snprintf(err, err_len, "the image did not take the configuration (did adcs_init refuse it?)");
        return -1;
    }
    (void)memset(&out, 0, sizeof(out));
    while ((rc == 0) && (sim_table_sample(&tab, &in) == 0)) {
        bool have_wheels = false;
        bool have_tel = false;
        if (send_frame(l, PIL_SENSORS, wire, pil_encode(wire, &in, &PIL_FIELDS_INPUT)) != 0) {
            (void)snprintf(err, err_len, "step %ld: cannot write to the image: %s", k, strerror(errno));
            return -1;
        }
        for (;;) {
            got = next_frame(l);
            if (got != 1) {
                (void)snprintf(err, err_len, "step %ld (t = %.2f s): the image %s", k, tab.plant.t_s,
                               (got == 0) ? "did not answer within the timeout" : "stopped (QEMU ended)");
                return -1;
            }
            if (pil_rx_type(&l->rx) == PIL_READY) {
                break;
            }
            if ((pil_rx_type(&l->rx) == PIL_WHEELS) && (pil_rx_len(&l->rx) == PIL_WHEELS_BYTES)) {
                const uint8_t *p = pil_rx_payload(&l->rx);
                uint32_t ticks = pil_get_u32(&p[ADCS_WHEELS_MAX * 8U]);
                uint32_t cal = pil_get_u32(&p[(ADCS_WHEELS_MAX * 8U) + 4U]);
                (void)memcpy(out.wheel_torque_Nm, p, ADCS_WHEELS_MAX * sizeof(double));
                instr[k] = (cal > 0U) ? ((double)ticks * (double)PIL_CAL_INSTRUCTIONS / (double)cal) : 0.0;
                *image_dropped = pil_get_u32(&p[(ADCS_WHEELS_MAX * 8U) + 8U]);
                have_wheels = true;
            } else if ((pil_rx_type(&l->rx) == PIL_TELEMETRY) && (pil_rx_len(&l->rx) == pil_wire_size(&PIL_FIELDS_OUTPUT))) {
                double torque[ADCS_WHEELS_MAX];
                (void)memcpy(torque, out.wheel_torque_Nm, sizeof(torque));
                pil_decode(&out, pil_rx_payload(&l->rx), &PIL_FIELDS_OUTPUT);
                (void)memcpy(out.wheel_torque_Nm, torque, sizeof(torque)); /* WHEELS came first */
                have_tel = true;
            } else {
                (void)snprintf(err, err_len, "step %ld: an unexpected frame (type %d, %u B)", k,
                               (int)pil_rx_type(&l->rx), (unsigned)pil_rx_len(&l->rx));
                return -1;
            }
        }
        if (!have_wheels) {
            (void)snprintf(err, err_len, "step %ld: the image answered without a wheel frame", k);
            return -1;
        }
        if ((l->rx.dropped > 0U) || (*image_dropped > 0U)) {
            (void)snprintf(err, err_len, "step %ld: frames dropped (host %u, image %u): the link is not clean", k,
                           (unsigned)l->rx.dropped, (unsigned)*image_dropped);
            return -1;
        }
        trace_row(&trace[(size_t)k * PIL_TRACE_N], &tab.plant, &out);
        k++;
        rc = sim_table_apply(&tab, have_tel ? ADCS_OK : ADCS_ERR_RANGE, &out, err, err_len);
    }
    *n_steps = k;
    if (rc < 0) {
        return -1;
    }
    sim_table_finish(&tab, sum);
    return 0;
}

static void print_pil(FILE *f, const double *instr, long n, uint32_t image_dropped, uint32_t host_dropped,
                      const double *trace, const double *ref, const double *ulp, long n_ref)
{
    double *s = (n > 0) ? malloc((size_t)n * sizeof(double)) : NULL;

    if (s != NULL) {
        (void)memcpy(s, instr, (size_t)n * sizeof(double));
        qsort(s, (size_t)n, sizeof(double), cmp_double);
        (void)fprintf(f, "pil_steps: %ld\n", n);
        (void)fprintf(f, "pil_m7_instructions_per_step_median_max: %.0f %.0f\n", s[(size_t)n / 2U], s[(size_t)n - 1U]);
        free(s);
    }
    (void)fprintf(f, "pil_frames_dropped_image_host: %u %u\n", (unsigned)image_dropped, (unsigned)host_dropped);
    (void)fprintf(f, "pil_payload_bytes_config_input_output: %u %u %u\n", (unsigned)pil_wire_size(&PIL_FIELDS_CONFIG),
                  (unsigned)pil_wire_size(&PIL_FIELDS_INPUT), (unsigned)pil_wire_size(&PIL_FIELDS_OUTPUT));
    if (ref != NULL) {
        if (n_ref != n) {
            (void)fprintf(f, "pil_vs_in_process: %ld steps against %ld\n", n, n_ref);
        } else {
            compare(f, "pil_vs_in_process", trace, ref, n);
            compare(f, "in_process_vs_one_ulp", ulp, ref, n);
        }
    }
}

int main(int argc, char **argv)
{
    static sim_scenario_t sc;
    static pil_link_t link;
    sim_summary_t sum;
    const char *out_dir = "out";
    const char *scenario = NULL;
    const char *image = ADCS_PIL_IMAGE;
    const char *qemu = "qemu-system-arm";
    const char *timeout_s = NULL;
    const char *serial = NULL;
    const char *baud = "115200";
    speed_t speed = B115200;
    bool no_csv = false;
    bool compare_run = false;
    char err[640];
    char path[1200];
    FILE *csv = NULL;
    FILE *f;
    double *instr;
    double *trace;
    trace_t ref = {NULL, 0, 0};
    trace_t ulp = {NULL, 0, 0};
    long n_steps = 0;
    size_t max_steps;
    uint32_t image_dropped = 0U;
    int rc = 0;
    const sim_cli_option_t opts[] = {{"--out", &out_dir, NULL},      {"--scenario", &scenario, NULL},
                                     {"--image", &image, NULL},      {"--qemu", &qemu, NULL},
                                     {"--timeout", &timeout_s, NULL}, {"--no-csv", NULL, &no_csv},
                                     {"--compare", NULL, &compare_run}, {"--serial", &serial, NULL},
                                     {"--baud", &baud, NULL},
                                     {"--set", NULL, NULL},          {"--seed", NULL, NULL},
                                     {"--duration", NULL, NULL},     {NULL, NULL, NULL}};
    int parsed = sim_cli_parse(argc, argv, opts, "adcs-pil", NULL);

    if (parsed == 1) {
        usage(stdout);
        return 0;
    }
    if (parsed != 0) {
        return parsed;
    }
    link.timeout_s = 10.0;
    if (timeout_s != NULL) {
        char *end = NULL;
        link.timeout_s = strtod(timeout_s, &end);
        if ((end == timeout_s) || (*end != '\0') || !(link.timeout_s >= 1e-3) || !(link.timeout_s <= 1e6)) {
            (void)fprintf(stderr, "adcs-pil: --timeout %s: a number in [0.001, 1e6]\n", timeout_s);
            return 2;
        }
    }
    if (baud_speed(baud, &speed) != 0) {
        (void)fprintf(stderr, "adcs-pil: --baud %s: not one of the speeds --help lists\n", baud);
        return 2;
    }
    if (scenario == NULL) {
        (void)fprintf(stderr, "adcs-pil: --scenario FILE is required (--help)\n");
        return 2;
    }
    if (sim_scenario_args(&sc, argc, argv, opts, "adcs-pil", err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (sc.mc_runs > 0U) {
        (void)fprintf(stderr, "adcs-pil: a Monte Carlo scenario runs in adcs-sim only (monte_carlo_runs = 0 here)\n");
        return 2;
    }
    if ((serial == NULL) && (access(image, R_OK) != 0)) {
        (void)fprintf(stderr, "adcs-pil: the image %s: %s (make cross builds it)\n", image, strerror(errno));
        return 1;
    }
    if (sim_make_dirs(out_dir) != 0) {
        (void)fprintf(stderr, "adcs-pil: cannot create %s: %s\n", out_dir, strerror(errno));
        return 1;
    }
    if (!no_csv) {
        (void)snprintf(path, sizeof(path), "%s/%s.csv", out_dir, sc.name);
        csv = fopen(path, "w");
        if (csv == NULL) {
            (void)fprintf(stderr, "adcs-pil: cannot write %s: %s\n", path, strerror(errno));
            return 1;
        }
        sim_csv_header(csv);
    }
    max_steps = (size_t)lround(sc.duration_s * sc.control_rate_hz) + 2U;
    instr = calloc(max_steps, sizeof(double));
    trace = calloc(max_steps * PIL_TRACE_N, sizeof(double));
    if (compare_run) {
        ref.trace = calloc(max_steps * PIL_TRACE_N, sizeof(double));
        ulp.trace = calloc(max_steps * PIL_TRACE_N, sizeof(double));
        ref.max = (long)max_steps;
        ulp.max = (long)max_steps;
    }
    if ((instr == NULL) || (trace == NULL) || (compare_run && ((ref.trace == NULL) || (ulp.trace == NULL)))) {
        (void)fprintf(stderr, "adcs-pil: out of memory\n");
        return 1;
    }
    (void)signal(SIGPIPE, SIG_IGN); /* a QEMU that ended is a failed write, reported */
    if (serial != NULL) {
        if (open_serial(&link, serial, speed) != 0) {
            (void)fprintf(stderr, "adcs-pil: %s: %s\n", serial, strerror(errno));
            return 1;
        }
    } else if (start_qemu(&link, qemu, image) != 0) {
        (void)fprintf(stderr, "adcs-pil: cannot start %s: %s\n", qemu, strerror(errno));
        return 1;
    }
    if (fly(&link, &sc, csv, &sum, instr, trace, &n_steps, &image_dropped, err, sizeof(err)) != 0) {
        (void)fprintf(stderr, "adcs-pil: %s: %s\n", sc.name, err);
        (void)stop_qemu(&link, true);
        show_qemu_err(&link);
        rc = 1;
    } else {
        (void)send_frame(&link, PIL_STOP, NULL, 0U);
        if (stop_qemu(&link, false) != 0) {
            (void)fprintf(stderr, "adcs-pil: QEMU did not end cleanly after the run\n");
            show_qemu_err(&link);
            rc = 1;
        }
    }
    if ((csv != NULL) && (fclose(csv) != 0)) {
        (void)fprintf(stderr, "adcs-pil: write failed: %s/%s.csv: %s\n", out_dir, sc.name, strerror(errno));
        rc = 1;
    }
    if ((rc == 0) && compare_run &&
        ((fly_in_process(&sc, false, &ref, err, sizeof(err)) != 0) ||
         (fly_in_process(&sc, true, &ulp, err, sizeof(err)) != 0) || (ulp.n != ref.n))) {
        (void)fprintf(stderr, "adcs-pil: %s: the in-process run failed: %s\n", sc.name, err);
        rc = 1;
    }
    if (rc == 0) {
        /* the image's figures computed once (the comparisons are whole passes over the traces), printed twice */
        char *pil_text = NULL;
        size_t pil_len = 0U;
        FILE *m = open_memstream(&pil_text, &pil_len);
        if (m == NULL) {
            (void)fprintf(stderr, "adcs-pil: out of memory\n");
            rc = 1;
        } else {
            print_pil(m, instr, n_steps, image_dropped, link.rx.dropped, trace, ref.trace, ulp.trace, ref.n);
            (void)fclose(m);
            sim_summary_print(stdout, &sc, &sum);
            (void)fputs(pil_text, stdout);
            (void)snprintf(path, sizeof(path), "%s/%s.summary", out_dir, sc.name);
            f = fopen(path, "w");
            if (f == NULL) {
                (void)fprintf(stderr, "adcs-pil: cannot write %s: %s\n", path, strerror(errno));
                rc = 1;
            } else {
                sim_summary_print(f, &sc, &sum);
                (void)fputs(pil_text, f);
                if (fclose(f) != 0) {
                    (void)fprintf(stderr, "adcs-pil: write failed: %s: %s\n", path, strerror(errno));
                    rc = 1;
                }
            }
            free(pil_text);
        }
    }
    free(instr);
    free(trace);
    free(ref.trace);
    free(ulp.trace);
    return rc;
}
