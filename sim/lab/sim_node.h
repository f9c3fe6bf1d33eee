/**
 * @file sim_node.h
 * @brief The LCM nodes of the distributed table: the table node (plant,
 *        wheels, sensors: publishes sensor samples and truth, applies actuator
 *        commands) and the OBC node (adcs_step() on each sample: publishes
 *        actuator commands and telemetry, takes authenticated ground commands and
 *        acknowledges them). Host only. The programs adcs-table and adcs-obc are
 *        thin command lines over these; a test can run both nodes on one memq://
 *        instance in one thread.
 *
 * Every message is signed with the lab's key and bound to a session
 * (sim_link.h): a node takes nothing whose tag does not verify, nor anything of
 * another session, and counts what it refuses.
 *
 * Lockstep: the table publishes step k's sample and waits for the OBC's actuator
 * command and telemetry of step k before it advances the plant, so a distributed
 * run is the in-process run (sim_run), bit for bit: the same CSV. The OBC
 * announces itself with telemetry of seq -1 every 0.2 s whenever it has not
 * stepped for 0.2 s, and the table starts when it has heard it (its session).
 * A message lost in lockstep stops the run with an error naming the step (there
 * is no retransmission).
 *
 * A table run the OBC admits restarts the executive as at boot, so a long-running
 * OBC flies run after run, each as if freshly started. With no sample of its run
 * for 10 s (lockstep) or max(2 s, 20 control periods) (free-running) the OBC
 * idles: it serves no run, refuses every command, publishes no actuator
 * command, and announces itself (mode SAFE, no torque) 5 times a second until a
 * new run comes.
 *
 * Free-running: the table steps on its own clock at `speed` times real time and
 * holds the last actuator command received; the OBC steps on each sample and,
 * when none has come 1.5 control periods after the last, steps without one (the
 * previous sample again, its sensor times not advancing, so the executive marks
 * the sensors stale). Samples never received and samples older than the last
 * step are counted (telemetry's link_ fields).
 *
 * The scenario's commands are the run's script: the table node signs them with
 * the key and publishes them on the command channel just before the sample of
 * their step. LCM delivers one sender's messages in order (one socket for every
 * channel), so the OBC holds the command when that sample arrives and applies
 * it in that step, as the in-process run does.
 */
#ifndef SIM_NODE_H
#define SIM_NODE_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stdint.h>

#include "sim_lcm.h"
#include "sim_link.h"
#include "sim_run.h"

#define SIM_NODE_CH_LEN 64U /**< longest channel name, NUL included */

/** The channels of a run: PREFIX_SENSORS, PREFIX_ACTUATORS, ... (sim_lcm.h names them for ADCS). */
typedef struct {
    char sensors[SIM_NODE_CH_LEN];   /**< sensor samples */
    char actuators[SIM_NODE_CH_LEN]; /**< actuator commands */
    char telemetry[SIM_NODE_CH_LEN]; /**< telemetry */
    char command[SIM_NODE_CH_LEN];   /**< ground commands */
    char ack[SIM_NODE_CH_LEN];       /**< acknowledgements */
    char truth[SIM_NODE_CH_LEN];     /**< the simulated table's truth */
} sim_channels_t;

/** [s] The monotonic clock, for the nodes' waits and figures. */
double sim_node_now_s(void);

/** A program's loop stops on SIGINT or SIGTERM: from now on they set sim_node_stop_requested(). */
void sim_node_stop_on_signals(void);

/** @return whether SIGINT or SIGTERM came since sim_node_stop_on_signals() */
bool sim_node_stop_requested(void);

/**
 * @brief Handle messages until *done (done NULL: never) or the deadline.
 * @param[in] deadline [s] on sim_node_now_s()'s clock
 * @return 1 done, 0 the deadline came first (or SIGINT/SIGTERM interrupted the wait: sim_node_stop_on_signals),
 *         -1 LCM failed
 */
int sim_node_handle_until(lcm_t *lcm, const bool *done, double deadline);

/** A finite number that is the whole of s (the programs' option values). @return 0, or -1 (x untouched) */
int sim_node_parse_number(const char *s, double *x);

/** The channel names under a prefix (letters, digits and _ only, at most 40 characters). @return 0, or -1 */
int sim_channels_init(sim_channels_t *ch, const char *prefix);

/** The OBC node. Caller-owned; set up by sim_obc_node_init(). */
typedef struct {
    lcm_t *lcm;                  /**< its LCM instance (not owned) */
    sim_channels_t ch;           /**< its channels */
    sim_obc_t obc;               /**< the executive */
    sim_link_t gate;             /**< the command gate (it holds the key) */
    adcs_config_t cfg;           /**< the flight configuration: a table run admitted restarts the executive on it */
    int64_t obc_session;         /**< the session announced now: a new table run presents it to be admitted */
    int64_t run_table_session;   /**< the table run served (0: none, the OBC idles) */
    int64_t run_obc_session;     /**< the obc_session that run was admitted under (its samples carry it) */
    double idle_after_wall_s;    /**< [s] no sample of the run for this long: the OBC idles */
    double last_sample_wall_s;   /**< [s] when the last sample of the run came (monotonic clock) */
    double last_step_wall_s;     /**< [s] when the last step was taken */
    sim_link_counters_t link;    /**< the link counters */
    bool lockstep;               /**< step on every sample, never on the watchdog */
    double period_wall_s;        /**< [s] free-running: the control period over the speed-up */
    double dt_s;                 /**< [s] the control period */
    bool pending;                /**< a command waits for the next step */
    adcs_command_t cmd;          /**< it */
    int64_t cmd_seq;             /**< its seq */
    int64_t cmd_session;         /**< its session */
    bool started;                /**< a sample of the run has been stepped */
    int64_t last_seq;            /**< the last step's seq */
    adcs_input_t last_in;        /**< the last step's input */
    double deadline_wall_s;      /**< [s] free-running: the watchdog's next deadline (monotonic clock) */
    double hello_wall_s;         /**< [s] the earliest time of the next announcement */
    uint64_t steps;              /**< steps taken */
    lcm_subscription_t *sub_sensors; /**< subscription */
    lcm_subscription_t *sub_command; /**< subscription */
} sim_obc_node_t;

/**
 * @brief Set up the OBC node and subscribe.
 * @param[in] key      the lab's key (required: every message is signed and verified with it)
 * @param[in] speed    free-running: the speed-up over real time (ignored in lockstep)
 * @return 0, or -1 with the reason in err
 */
int sim_obc_node_init(sim_obc_node_t *n, lcm_t *lcm, const char *prefix, const adcs_config_t *cfg,
                      const uint8_t *key, bool lockstep, double speed, char *err, size_t err_len);

/** Handle messages for up to timeout_ms; the announcement and the free-running watchdog. @return 0, or -1 (LCM failed) */
int sim_obc_node_poll(sim_obc_node_t *n, int timeout_ms);

/** Unsubscribe. */
void sim_obc_node_close(sim_obc_node_t *n);

/** The table node's figures beyond the run's summary. */
typedef struct {
    uint64_t steps;            /**< control steps */
    double wall_s;             /**< [s] the run's wall time */
    double rtt_us[3];          /**< [us] lockstep: sample published to actuator command received, median, 90th percentile, max */
    uint32_t cmds_sent;        /**< scenario commands published */
    uint32_t cmds_acked;       /**< acknowledged */
    uint32_t cmds_rejected;    /**< acknowledged as rejected */
    uint32_t actuators_missed; /**< free-running: steps with no fresh actuator command */
    uint32_t actuators_refused; /**< actuator commands refused (sim_table_actuator_ok) */
    uint32_t refused_unverified; /**< actuator commands, telemetry and acknowledgements whose tag does not verify */
    uint32_t refused_session;    /**< those that verify but belong to another table run */
    bool stopped;                /**< the run was ended by SIGINT or SIGTERM before the scenario's end
                                      (sim_node_stop_on_signals): its figures cover the steps flown */
} sim_node_stats_t;

/**
 * @brief Whether the table takes an actuator command's values: every one finite (a NaN torque was
 *        latched and corrupted the plant), the masses' targets within +-1000 mm, masses_drive 0 or
 *        1. Which one it holds: in lockstep the answer to its step only, free-running the last to
 *        arrive (not the highest seq: one forged of seq INT64_MAX held every later one off).
 * @param[in] m the decoded message
 * @return true to take it
 */
bool sim_table_actuator_ok(const adcs_actuator_cmd_t *m);

/** The table node's options. */
typedef struct {
    const char *prefix;  /**< channel prefix ("ADCS") */
    bool lockstep;       /**< lockstep, else free-running */
    double speed;        /**< free-running: times real time (> 0) */
    double timeout_s;    /**< lockstep: how long to wait for the OBC at each step (and at the start) */
    const uint8_t *key;  /**< the lab's key (required): signs the samples, truth and commands, verifies the rest */
    lcm_t *log;          /**< every message seen is also written here (a file:// instance), or NULL */
} sim_table_node_opts_t;

/**
 * @brief Run a scenario as the table node, to its end.
 * @param[in]  csv   the log (sim_csv_header already written), or NULL
 * @param[out] sum   the run's figures (as sim_run's)
 * @param[out] stats the node's figures
 * @return 0, or -1 with the reason in err (no key, no OBC, a lost message in lockstep, LCM failed)
 */
int sim_table_node_run(lcm_t *lcm, const sim_scenario_t *sc, FILE *csv, const sim_table_node_opts_t *o,
                       sim_summary_t *sum, sim_node_stats_t *stats, char *err, size_t err_len);

/** Print the node's figures as `key: value` lines. */
void sim_node_stats_print(FILE *f, const sim_node_stats_t *s, bool lockstep);

#endif /* SIM_NODE_H */
