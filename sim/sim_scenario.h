/**
 * @file sim_scenario.h
 * @brief Scenario files of the table simulator: what to simulate, for how long,
 *        and what to command when.
 *
 * Format (sim/scenarios/NAME.scn, documented in sim/README.md): one
 * `key = value` per line; `#` starts a comment; blank lines are ignored. Every
 * key names its unit (`duration_s`, `com_offset_um`); a vector is three numbers
 * separated by blanks, a matrix nine (row by row). `event = T KIND ARGS` lines
 * (any number up to SIM_MAX_EVENTS, in time order) command the executive at T
 * seconds: `target ROLL_deg PITCH_deg YAW_deg`, `mode standby|rate_damp|point`,
 * `estimator svd_ekf|conv_ekf|mekf`, `slew_rate DEG_PER_S`, `balance`
 * (move the simulated balance masses by the executive's recommendation) and
 * `masses DX DY DZ` (move them by the given millimetres); both tell the
 * executive how far the masses moved (ADCS_CMD_MASSES_MOVED). `fault KIND ARGS`
 * injects a fault: `gyro_off|accel_off|mag_off|sun_off|tach_off SECONDS`,
 * `stamp_glitch|stamp_offset gyro|accel|mag|sun|tach SECONDS` (one sample's time stamp, or
 * that sensor's clock from then on, SECONDS off),
 * `gyro_stuck x|y|z SECONDS`, `mag_bias_jump DX DY DZ` [nT], `wheel_fail x|y|z`,
 * `clock_jump SECONDS`.
 * An unknown key, a malformed or out-of-range value is rejected with the
 * file, the line and the reason. sim_scenario_help() prints every key.
 */
#ifndef SIM_SCENARIO_H
#define SIM_SCENARIO_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "adcs/adcs.h"
#include "sim_plant.h"
#include "sim_sensors.h"

#define SIM_MAX_EVENTS 32U /**< events per scenario */
#define SIM_NAME_LEN 64U   /**< scenario name length */

/** Event kinds. */
typedef enum {
    SIM_EV_TARGET = 0,    /**< point at roll, pitch, yaw */
    SIM_EV_MODE = 1,      /**< set the mode */
    SIM_EV_ESTIMATOR = 2, /**< switch the estimator */
    SIM_EV_SLEW = 3,      /**< set the slew rate */
    SIM_EV_BALANCE = 4,   /**< apply the balance recommendation to the masses */
    SIM_EV_MASSES = 5,    /**< move the masses by masses_mm */
    SIM_EV_FAULT = 6      /**< inject `fault` */
} sim_event_kind_t;

/** Injectable faults (`event = T fault KIND ARGS`). */
typedef enum {
    SIM_FAULT_GYRO_OFF = 0,  /**< the gyro delivers nothing for duration_s (flag down, no new sample) */
    SIM_FAULT_ACCEL_OFF = 1, /**< the accelerometer, likewise */
    SIM_FAULT_MAG_OFF = 2,   /**< the magnetometer, likewise */
    SIM_FAULT_SUN_OFF = 3,   /**< the Sun sensor, likewise */
    SIM_FAULT_TACH_OFF = 4,  /**< the tachometers, likewise */
    SIM_FAULT_GYRO_STUCK = 5, /**< gyro axis `axis` repeats its last value for duration_s (flag up) */
    SIM_FAULT_MAG_BIAS_JUMP = 6, /**< the magnetometer's bias jumps by vec */
    SIM_FAULT_WHEEL_FAIL = 7,    /**< wheel `axis`'s driver dies: no motor torque from then on */
    SIM_FAULT_CLOCK_JUMP = 8,    /**< the OBC's clock jumps by duration_s from then on */
    SIM_FAULT_STAMP_GLITCH = 9,  /**< sensor `axis`'s next sample is stamped duration_s off (once) */
    SIM_FAULT_STAMP_OFFSET = 10  /**< sensor `axis`'s clock is off by duration_s from then on */
} sim_fault_t;

/** One timed event. */
typedef struct {
    double t_s;                 /**< [s] simulation time */
    sim_event_kind_t kind;      /**< what */
    adcs_euler321_t target_rad; /**< SIM_EV_TARGET [rad] */
    adcs_mode_t mode;           /**< SIM_EV_MODE */
    adcs_estimator_t estimator; /**< SIM_EV_ESTIMATOR */
    double slew_radps;          /**< SIM_EV_SLEW [rad/s] */
    adcs_vec3_t masses_mm;      /**< SIM_EV_MASSES [mm] along the body axes */
    sim_fault_t fault;          /**< SIM_EV_FAULT: which */
    unsigned axis;              /**< SIM_EV_FAULT: body axis 0, 1, 2 (x, y, z) for gyro_stuck, wheel_fail; the
                                     sensor 0..4 (gyro, accel, mag, sun, tach) for stamp_glitch, stamp_offset */
    double duration_s;          /**< SIM_EV_FAULT [s]: how long (the jump for clock_jump) */
    adcs_vec3_t vec;            /**< SIM_EV_FAULT: the jump for mag_bias_jump [nT] */
} sim_event_t;

/**
 * @brief An event as the scenario files write it, without its time ("mode point", "target 30 30 0"
 *        in degrees, "fault mag_off 60"): for the summary, the plots and sim_scenario_print().
 * @param[out] buf the label, NUL-terminated, cut to n - 1 characters
 */
void sim_event_label(const sim_event_t *e, char *buf, size_t n);

/** The one of words[0..n) near word to suggest ("did you mean": a typo or two, by edit distance), or NULL. */
const char *sim_closest(const char *word, const char *const *words, size_t n);

/**
 * @brief A scenario named without a path (`maneuver`, `maneuver.scn`): the shipped one, from the
 *        source tree the program was built in, or an installed program's PREFIX/share/adcs/scenarios.
 * @param[out] path the file found
 * @return 0 found; -1 name is a path or a readable file itself, or nothing was found (use name as it is)
 */
int sim_find_scenario(const char *name, char *path, size_t n);

/**
 * @brief mkdir -p: path and every directory above it.
 * @return 0, or -1 with errno (ENOTDIR: a part of the path is a file)
 */
int sim_make_dirs(const char *path);

/** Reports a scenario can ask for. */
typedef enum {
    SIM_REPORT_NONE = 0,
    SIM_REPORT_BIAS_TABLE = 1 /**< the paper's Table 1 layout: bias errors at 10...60 s */
} sim_report_t;

/** Everything a run needs. */
typedef struct {
    char name[SIM_NAME_LEN];        /**< scenario name */
    double duration_s;              /**< [s] simulated time */
    uint64_t seed;                  /**< noise seed */
    double control_rate_hz;         /**< [Hz] adcs_step rate (also the CSV rate) */
    adcs_utc_t start_utc;           /**< UTC at time 0 */
    adcs_euler321_t initial_rad;    /**< [rad] initial 3-2-1 attitude of B in N */
    adcs_vec3_t initial_rate_radps; /**< [rad/s] initial body rate */
    double initial_wheel_radps;     /**< [rad/s] initial speed of every wheel */
    double settle_tol_rad;          /**< [rad] pointing tolerance for settle_time_s */
    double point_check_from_s;      /**< [s] max_point_err_deg is taken from here on */
    double rms_from_s;              /**< [s] rms_att_err_est_deg is taken from here on */
    sim_report_t report;            /**< extra report */
    uint32_t mc_runs;               /**< Monte Carlo runs (0: a single run) */
    double mc_initial_rad;          /**< [rad] initial roll/pitch/yaw uniform within +- this */
    double mc_gyro_bias_radps;      /**< [rad/s] constant gyro bias uniform within +- this per axis */
    double mc_mag_bias_nT;          /**< [nT] magnetometer bias uniform within +- this per axis */
    double mc_inertia_frac;         /**< the table's true J: each element scaled by 1 + u, u within +- this
                                         (the flight software keeps the nominal J) */
    double mc_wheel_limit_rpm;      /**< [RPM] a run passes only with every wheel below this */
    double mc_max_com_residual_m;   /**< [m] and, when > 0, with the CoM residual at the end within this */
    uint32_t mc_jobs;               /**< processes for the Monte Carlo runs (1: in this process) */
    uint32_t mc_first_run;          /**< a campaign's shard: its runs are mc_first_run ... + mc_runs - 1 (seed + r
                                         each, as in one process) */
    adcs_vec3_t mc_com_offset_m;    /**< [m] the true CoM offset: each axis within +- this component of the nominal */
    double mc_friction_frac;        /**< each wheel's true friction within +- this fraction of nominal */
    bool mc_sensor_errors;          /**< draw each run's turn-on biases, scale and cross-axis errors from the
                                         presets' ranges */
    sim_plant_params_t plant;       /**< the table */
    sim_sensor_params_t sensors;    /**< the sensors */
    adcs_config_t adcs;             /**< the flight software's configuration */
    char overrides[512];            /**< the command line's overrides of the file, as given (for the summary; not
                                         part of the configuration: sim_scenario_print() bakes them in) */
    uint32_t n_events;              /**< events used */
    sim_event_t events[SIM_MAX_EVENTS]; /**< in time order */
} sim_scenario_t;

/* The realistic setting's disturbances: orders of magnitude, chosen (sim/README.md, "The table's disturbances"). */
#define SIM_REAL_DRAG_NMS2 1e-3             /**< [N m s^2] 1/2 rho C_d A r^3 for a 0.2 m^2 platform, 0.2 m lever */
#define SIM_REAL_BEARING_NM 1e-5            /**< [N m] a spherical air bearing's residual torque */
#define SIM_REAL_DEADBAND_RPM 100.0         /**< [RPM] a sensorless BLDC driver's lowest commutated speed */
#define SIM_REAL_DEADBAND_GAIN 0.5          /**< its open-loop torque fraction inside the band */
#define SIM_REAL_COULOMB_SMOOTH_RADPS 0.05  /**< [rad/s] the Coulomb friction's sign change (0.5 RPM) */
#define SIM_REAL_WHEEL_MAG_NT_PER_A 100.0   /**< [nT/A] a small BLDC motor's stray field at the magnetometer */
#define SIM_REAL_COM_RESIDUAL_M 1e-6        /**< [m] the CoM residual after manual balancing, |r| */

/**
 * @brief The whole world at once: realistic (the datasheet presets mpu6050, hmc5883l and a
 *        fine Sun sensor, Earth's rate, the wheels' friction, dead band and magnetic field,
 *        the drag, the bearing's torque and a 1 um CoM residual with its torque) or ideal
 *        (the ideal presets, none of the new disturbances; friction and the CoM offset as
 *        they were).
 */
void sim_scenario_setting(sim_scenario_t *sc, bool realistic);

/**
 * @brief The configuration in effect as a loadable scenario file: the sensor presets, then every key
 *        in the files' unit and spelling (doubles to 15 significant digits), then the events.
 */
void sim_scenario_print(FILE *f, const sim_scenario_t *sc);

/** Every key, its meaning, its default and its range, as a Markdown table (doc/scenarios.md). */
void sim_scenario_keys_markdown(FILE *f);

/** Defaults for every key (the paper's table at ITU, 2024-06-20 09:00 UTC, 90 s). */
void sim_scenario_default(sim_scenario_t *sc);

/**
 * @brief Apply one `key = value` setting.
 * @param[out] err a message on failure (at least 160 bytes)
 * @return 0, or -1 with the reason in err
 */
int sim_scenario_set(sim_scenario_t *sc, const char *key, const char *value, char *err, size_t err_len);

/**
 * @brief Read a scenario file over the defaults.
 * @param[out] err "FILE:LINE: reason" on failure
 * @return 0, or -1
 */
int sim_scenario_load(sim_scenario_t *sc, const char *path, char *err, size_t err_len);

/** What sim_read_line() found. */
typedef enum {
    SIM_LINE_OK,    /**< a line */
    SIM_LINE_END,   /**< the end of the file, nothing read */
    SIM_LINE_LONG,  /**< a line that did not fit (the rest of it read and dropped) */
    SIM_LINE_NUL,   /**< a NUL byte in the line (which fgets() would have cut there silently) */
    SIM_LINE_ERROR  /**< a read error (a directory, an I/O error): errno says which */
} sim_line_t;

/**
 * @brief One line of a text file, its newline dropped.
 * @param[in]  f   the file
 * @param[out] buf the line, NUL-terminated (what fitted, whatever the outcome)
 * @param[in]  n   buf's size, >= 2: lines of up to n - 2 characters fit
 * @return the outcome
 */
sim_line_t sim_read_line(FILE *f, char *buf, size_t n);

/**
 * @brief Read a scenario from an open stream over what sc holds (sim_scenario_load's core).
 * @param[in]  path the name used in messages
 * @param[out] err  "PATH:LINE: reason" on failure
 * @return 0, or -1 (settings before the bad line stay applied)
 */
int sim_scenario_read(sim_scenario_t *sc, FILE *f, const char *path, char *err, size_t err_len);

/**
 * @brief The scenario overrides the programs share: `--set key=value`, `--seed N`
 *        (seed), `--duration S` (duration_s), `--runs N` (monte_carlo_runs), `--jobs J`
 *        (mc_jobs), `--first-run K` (mc_first_run). The caller applies them in command-line order after the file.
 * @param[in] opt   the option
 * @param[in] value its value
 * @return 1 applied, 0 not one of these options, -1 a bad value (the reason in err)
 */
int sim_scenario_option(sim_scenario_t *sc, const char *opt, const char *value, char *err, size_t err_len);

/** One option of a program's command line (a table of them ends with a NULL name). */
typedef struct {
    const char *name;   /**< "--key" */
    const char **value; /**< where an option with a value puts it; NULL when sim_scenario_args() reads it */
    bool *flag;         /**< for an option without a value: set true; NULL for an option with one */
} sim_cli_option_t;

/**
 * @brief A program's scenario from its command line: the defaults, then the file
 *        of `--scenario FILE` (if given), then the overrides of sim_scenario_option()
 *        in order, on a command line sim_cli_parse() has read.
 * @param[in]  opts  the program's options (those without a value are skipped), or NULL: all have one
 * @param[in]  prog  the program's name, for messages
 * @param[out] err   "PROG: reason" (a file's reason names FILE:LINE)
 * @return 0, or -1
 */
int sim_scenario_args(sim_scenario_t *sc, int argc, char **argv, const sim_cli_option_t *opts, const char *prog,
                      char *err, size_t err_len);

/**
 * @brief Read a program's command line against its options. `--help` or `-h` asks for the
 *        usage; an option with a value takes the next word as it.
 * @param[in]  opts       the program's options
 * @param[in]  prog       the program's name, for messages
 * @param[out] first_word the index of the first word that is not an option (argc when there is
 *                        none), where a command follows the options; NULL: every word must be one
 * @return 0 read; 1 the usage was asked for; 2 a bad line, said on stderr ("PROG: --x needs a value
 *         (--help)", "PROG: unknown option X (--help)")
 */
int sim_cli_parse(int argc, char **argv, const sim_cli_option_t *opts, const char *prog, int *first_word);

/** Print every key with its unit and meaning. */
void sim_scenario_help(FILE *f);

#endif /* SIM_SCENARIO_H */
