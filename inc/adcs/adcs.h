/**
 * @file adcs.h
 * @brief libadcs: the executive, adcs_step(), and the umbrella header.
 *
 * The OBC calls adcs_step() once per control period with the sensor samples
 * and an optional ground command, and applies the wheel torques it returns.
 * One step, in a fixed order (doc/architecture.md):
 *  1. time: t must advance by at most max_time_jump_s, else a status and no
 *     state change;
 *  2. input validation: a sensor whose flag is down, whose value is
 *     non-finite or outside its physical range, or whose timestamp did not
 *     advance is invalid for this step (counted); so is a tachometer sample
 *     that jumps beyond what the motors' torque can do since the last one
 *     (ADCS_TACH_JUMP_SAMPLES of them in a row are believed); the step goes on;
 *  3. the command gate: a ground command is accepted only when well-formed
 *     and within limits, else rejected with a reason (counted, no change);
 *  4. every step the gyro's rotation is integrated by the trapezoid of the
 *     last two samples; at the estimator's rate (estimator_period_s): the
 *     reference vectors (IGRF at the site, the Sun), the calibration attitude
 *     (the Wahba solution of the Sun and gravity, the accelerometer, which the
 *     magnetometer does not enter), the magnetometer bias KF (measured against
 *     the calibration attitude; without it, while the Sun is seen, against the
 *     filter's estimate, the paper's scheme, whose bias and attitude errors can
 *     trade; else held), the gyro-bias tracker beside the Euler-angle EKFs (the
 *     MEKF, propagated with the gyro and measured by the calibration attitude;
 *     the MEKF estimator has its own), the Wahba/SVD attitude (the magnetometer
 *     and the Sun; without the Sun, at night or in an outage, the magnetometer
 *     and gravity), the chosen attitude filter fed the bias-corrected gyro (the
 *     MEKF also takes gravity's direction), the CoM-offset
 *     estimator; between estimator steps the attitude is propagated with the
 *     bias-corrected gyro;
 *  5. the mode: STANDBY (no torque), RATE_DAMP (null the rates), POINT (track
 *     the command through a rate-limited slew), SAFE (damping only, entered
 *     on persistently invalid sensors, a non-finite estimate, a wheel near
 *     its speed limit, a failed wheel or a long tachometer outage; the
 *     estimator is re-initialised on entry, the gyro-bias estimate beside the
 *     Euler-angle EKFs kept; it ends by itself once no cause has held for
 *     limits.safe_recover_s);
 *  6. PD control (CoM torque fed forward) and wheel allocation within limits.
 * The output torques are always finite and within the wheels' limits. The
 * same input sequence gives bit-identical outputs.
 *
 * Frames: N is the table's local NED at the configured site; time is UTC
 * seconds since J2000.0 (adcs_time.h). Conventions: doc/conventions.md.
 */
#ifndef ADCS_H
#define ADCS_H

#include <stdbool.h>
#include <stdint.h>

#include "adcs/adcs_biaskf.h"
#include "adcs/adcs_com.h"
#include "adcs/adcs_dob.h"
#include "adcs/adcs_ekf_conv.h"
#include "adcs/adcs_ekf_euler.h"
#include "adcs/adcs_ekf_svd.h"
#include "adcs/adcs_frames.h"
#include "adcs/adcs_igrf.h"
#include "adcs/adcs_math.h"
#include "adcs/adcs_mekf.h"
#include "adcs/adcs_pd.h"
#include "adcs/adcs_quat.h"
#include "adcs/adcs_sun.h"
#include "adcs/adcs_time.h"
#include "adcs/adcs_wahba.h"
#include "adcs/adcs_wheels.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The library's version (the Makefile's VERSION, pkg-config's and the simulator's summaries read it here). */
#define ADCS_VERSION "0.1.0"

/** Operating modes. */
typedef enum {
    ADCS_MODE_STANDBY = 0,   /**< no torque: every motor command zero (no friction compensation either) */
    ADCS_MODE_RATE_DAMP = 1, /**< null the body rates */
    ADCS_MODE_POINT = 2,     /**< track the commanded attitude through a rate-limited slew */
    ADCS_MODE_SAFE = 3,      /**< damping only; entered by the executive on a fault */
    ADCS_MODE_BALANCE = 4    /**< automatic balancing with the motorised fine masses (adcs_balance_config_t),
                                  then POINT holding level */
} adcs_mode_t;

/** Attitude estimators. */
typedef enum {
    ADCS_EST_SVD_EKF = 0,  /**< the paper's SVD-aided EKF (magnetometer + Sun + gyro) */
    ADCS_EST_CONV_EKF = 1, /**< the paper's conventional EKF (accelerometer + gyro) */
    ADCS_EST_MEKF = 2      /**< the multiplicative EKF (magnetometer + Sun + gravity, gyro as input) */
} adcs_estimator_t;

/** Ground command kinds. */
typedef enum {
    ADCS_CMD_NONE = 0,         /**< no command */
    ADCS_CMD_SET_MODE = 1,     /**< switch to `mode` */
    ADCS_CMD_TARGET_QUAT = 2,  /**< point at `q_target_RN` */
    ADCS_CMD_TARGET_EULER = 3, /**< point at `euler_target` */
    ADCS_CMD_SLEW_RATE = 4,    /**< set the slew rate limit to `slew_rate_radps` */
    ADCS_CMD_ESTIMATOR = 5,    /**< switch to `estimator` (it is re-initialised) */
    ADCS_CMD_MASSES_MOVED = 6  /**< the balance masses were moved by `masses_moved_mm`: the CoM estimate follows */
} adcs_cmd_kind_t;

/** A ground command. */
typedef struct {
    adcs_cmd_kind_t kind;         /**< what it is */
    uint32_t id;                  /**< the sender's number, echoed in the output */
    adcs_mode_t mode;             /**< for ADCS_CMD_SET_MODE (SAFE cannot be commanded) */
    adcs_quat_t q_target_RN;      /**< for ADCS_CMD_TARGET_QUAT: unit within 1e-6, scalar last */
    adcs_euler321_t euler_target; /**< for ADCS_CMD_TARGET_EULER [rad] */
    double slew_rate_radps;       /**< for ADCS_CMD_SLEW_RATE [rad/s] */
    adcs_estimator_t estimator;   /**< for ADCS_CMD_ESTIMATOR */
    adcs_vec3_t masses_moved_mm;  /**< for ADCS_CMD_MASSES_MOVED [mm] along x, y, z, |each| <= 1000 */
} adcs_command_t;

/** What the gate made of a command. */
typedef enum {
    ADCS_CMD_ACCEPTED = 0,        /**< accepted and applied */
    ADCS_CMD_REJ_KIND = 1,        /**< unknown kind */
    ADCS_CMD_REJ_MODE = 2,        /**< unknown mode, or SAFE (only the executive enters it) */
    ADCS_CMD_REJ_NANINF = 3,      /**< a non-finite number */
    ADCS_CMD_REJ_QUAT_NORM = 4,   /**< the target quaternion is not unit within 1e-6 */
    ADCS_CMD_REJ_EULER_RANGE = 5, /**< Euler angles outside roll/yaw (-pi, pi], pitch [-pi/2, pi/2] */
    ADCS_CMD_REJ_TILT = 6,        /**< the target tilts the table beyond max_target_tilt_rad */
    ADCS_CMD_REJ_SLEW_RANGE = 7,  /**< slew rate outside (0, max_slew_rate_radps] */
    ADCS_CMD_REJ_ESTIMATOR = 8,   /**< unknown estimator */
    ADCS_CMD_REJ_MASSES_RANGE = 9 /**< a mass displacement beyond 1000 mm, or the masses' total beyond their
                                       travel (limits.masses_travel_mm) */
} adcs_cmd_result_t;

/** Physical ranges of the sensors and limits of the executive. */
typedef struct {
    double gyro_max_radps;      /**< [rad/s] |component| above this: invalid */
    double accel_max_mps2;      /**< [m/s^2] |component| above this: invalid */
    double mag_max_nT;          /**< [nT] |component| above this: invalid */
    double sun_norm_tol;        /**< a Sun vector whose norm is outside 1 +- this: invalid */
    double max_time_jump_s;     /**< [s] a step longer than this is refused */
    uint32_t safe_after_invalid_steps; /**< gyro invalid this many steps in a row: SAFE */
    uint32_t safe_after_invalid_estimates; /**< no attitude measurement this many estimator steps: SAFE */
    double safe_wheel_fraction; /**< a wheel above this fraction of its speed limit: SAFE */
    double max_slew_rate_radps; /**< [rad/s] the largest slew rate a command may set */
    double max_target_tilt_rad; /**< [rad] the largest tilt from vertical a target may ask */
    double max_sample_age_s;    /**< [s] a sample is used only when its time (its stamp less the sensor's
                                     learnt clock offset) is within this before the step's time, > 0 */
    double max_sample_lead_s;   /**< [s] and at most this after it, >= 0 */
    uint32_t stamp_resync_samples; /**< a sensor whose new stamps sit outside that window by the same offset
                                        (within max_sample_age_s) this many samples in a row has restarted
                                        its clock: the offset is learnt and its samples used again, >= 2 (a
                                        single glitch never is, and never moves the last accepted time) */
    double safe_after_no_tach_s; /**< [s] without a valid tachometer sample this long: SAFE (meanwhile the wheel
                                      speeds are carried forward from the commands, so that the wheel-speed rule
                                      still sees them), > 0 */
    double safe_recover_s;      /**< [s] SAFE ends by itself, to RATE_DAMP, once no SAFE cause has held for
                                     this long (counted in safe_recoveries); 0: only by command, >= 0 */
    double masses_travel_mm;    /**< [mm] the balance masses' travel: a MASSES_MOVED command that would take the
                                     sum of the moves since init beyond +- this on an axis is rejected, in (0, 1000] */
} adcs_limits_t;

/** The turn-on gyro calibration: a MEMS gyro's bias at turn-on (the MPU-6050's datasheet allows +-20 deg/s)
 *  is far beyond what the gyro-bias tracker can follow, so the executive measures it while the table rests. */
typedef struct {
    double duration_s;   /**< [s] in STANDBY, before the first calibration, the gyro (less the Earth's rate) is
                              averaged this long; if the table was at rest the mean is the turn-on bias, removed
                              from every later sample, and the estimators start again on the corrected gyro
                              (the tracker then follows what remains). 0: no calibration, >= 0 */
    double rest_tol_rad; /**< [rad] the table was at rest when the accelerometer's and the magnetometer's
                              samples at the end of the window lie within this angle of those at its start
                              (else the window starts again); a rotation slower than rest_tol_rad /
                              duration_s is not seen and stays in the bias, > 0 */
} adcs_gyro_cal_config_t;

/** Automatic balancing, mode BALANCE. The executive holds three attitudes in turn while the CoM
 *  estimator learns (level at the current yaw, then rolled by +tilt_rad and by -tilt_rad: the
 *  second hands back the momentum the first stored), moves the motorised fine masses against the
 *  estimate (after the level hold the horizontal components, after the rolls all three) and
 *  waits for them, until every component of the estimate is
 *  within tol_m: health BALANCED, then POINT holding level. It fails, to SAFE with health
 *  BALANCE_FAILED, when the estimated gravity torque exceeds what the wheels hold or the attitude
 *  error passes max_error_rad (they do not hold it), a move would
 *  pass the masses' travel (limits.masses_travel_mm), or after max_moves moves. */
typedef struct {
    double tilt_rad;            /**< [rad] the roll of the two excitation attitudes, in (0, max_target_tilt_rad] */
    double hold_s;              /**< [s] the level attitude held once the slew reaches it, > 0 */
    double roll_hold_s;         /**< [s] each rolled one held so (they see the vertical offset at sin(tilt) of
                                     the level's sensitivity to the horizontal one), > 0 */
    double tol_m;               /**< [m] balanced when every component of the CoM estimate is within this, > 0 */
    double masses_speed_mmps;   /**< [mm/s] the motorised masses' speed (the executive waits for a move), > 0 */
    double settle_s;            /**< [s] and this long after it, >= 0 */
    double max_torque_fraction; /**< the estimated horizontal offset's gravity torque beyond this fraction of
                                     the wheels' torque limit: too large, in (0, 1] */
    double max_error_rad;       /**< [rad] the attitude error from the set point beyond this: the wheels do not
                                     hold the table, too large, > 0 */
    uint32_t max_moves;         /**< at most this many moves, >= 1 */
} adcs_balance_config_t;

/** Every tunable; adcs_config_defaults() fills in the defaults. */
typedef struct {
    adcs_geodetic_t site;           /**< the table's site: N is local NED there; latitude within +-pi/2,
                                         longitude within +-2 pi, altitude ADCS_SITE_ALT_MIN_M..MAX_M */
    adcs_mat3_t J_B_kgm2;           /**< [kg m^2] the one inertia (written into the estimators' configs):
                                         symmetric (within 1e-12 of its trace) and positive definite */
    double control_period_s;        /**< [s] the nominal step, for the first step and the wheel limits */
    double estimator_period_s;      /**< [s] the estimator's period (the paper: 1 s) */
    adcs_estimator_t estimator;     /**< the estimator at start */
    double sigma_mag_dir_rad;       /**< [rad] magnetometer direction noise of one sample, for the Wahba weights
                                         (the estimator's mean of n samples: over sqrt n) */
    double sigma_sun_dir_rad;       /**< [rad] Sun-sensor direction noise of one sample, the same way */
    double sigma_grav_dir_rad;      /**< [rad] accelerometer (gravity) direction noise of one sample, the same way
                                         (the calibration attitude, the MEKF's gravity update) */
    double slew_rate_radps;         /**< [rad/s] the slew rate limit at start */
    double slew_accel_radps2;       /**< [rad/s^2] the set point's angular acceleration limit, >= 0: the set point
                                         follows a trapezoidal rate profile along the eigenaxis (up to the slew rate,
                                         braking to stop on the target) and its rate and acceleration are fed
                                         forward to the PD, so that the table tracks it. 0: the paper's set point,
                                         moved at the slew rate with no feed-forward (the PD lags it) */
    bool com_feedforward;           /**< feed the estimated CoM torque forward, each component weighted by how
                                         well it is known (adcs_com_torque_known) */
    bool disturbance_observer;      /**< cancel the disturbance torque the observer finds (adcs_dob.h) and give
                                         it to the estimator's model */
    double earth_rate_radps;        /**< [rad/s] the Earth's rotation rate, removed from the gyro at the site
                                         (N rotates with the Earth: the gyro senses omega_BN + A_BN omega_E_N,
                                         omega_E_N = rate (cos lat, 0, -sin lat)); 0: not removed, >= 0 */
    adcs_gyro_cal_config_t gyro_cal; /**< the turn-on gyro calibration at rest */
    adcs_balance_config_t balance;  /**< automatic balancing (mode BALANCE) */
    adcs_wahba_config_t wahba;      /**< the SVD's gate */
    adcs_biaskf_config_t biaskf;    /**< magnetometer bias KF */
    adcs_ekf_svd_config_t ekf_svd;  /**< SVD-aided EKF */
    adcs_ekf_conv_config_t ekf_conv; /**< conventional EKF */
    adcs_mekf_config_t mekf;        /**< MEKF */
    adcs_com_config_t com;          /**< CoM estimator */
    adcs_dob_config_t dob;          /**< disturbance observer */
    adcs_pd_config_t pd;            /**< PD gains */
    adcs_wheels_config_t wheels;    /**< wheel set */
    adcs_limits_t limits;           /**< ranges and limits */
} adcs_config_t;

/**
 * @brief The defaults: the paper's table at Istanbul Technical University (41.1055 N,
 *        29.0235 E, 100 m), 10 Hz control, 1 Hz estimation, the SVD-aided EKF, and
 *        every module's own defaults (adcs_<module>_config_default).
 * @param[out] config filled with the defaults (nothing happens for NULL)
 */
void adcs_config_defaults(adcs_config_t *config);

/** The configuration field adcs_init() found bad. */
typedef enum {
    ADCS_CFG_OK = 0,
    ADCS_CFG_SITE,
    ADCS_CFG_INERTIA,
    ADCS_CFG_CONTROL_PERIOD,
    ADCS_CFG_ESTIMATOR_PERIOD,
    ADCS_CFG_ESTIMATOR,
    ADCS_CFG_SIGMA_DIRECTIONS,
    ADCS_CFG_SLEW_RATE,
    ADCS_CFG_WAHBA,
    ADCS_CFG_BIASKF,
    ADCS_CFG_EKF_SVD,
    ADCS_CFG_EKF_CONV,
    ADCS_CFG_MEKF,
    ADCS_CFG_COM,
    ADCS_CFG_PD,
    ADCS_CFG_WHEELS,
    ADCS_CFG_LIMITS,
    ADCS_CFG_DOB,
    ADCS_CFG_EARTH_RATE,
    ADCS_CFG_GYRO_CAL,
    ADCS_CFG_BALANCE
} adcs_config_field_t;

/** One step's sensor samples and command. Timestamps in UTC seconds since J2000. */
typedef struct {
    double t_s;                        /**< [s] time of this step */
    adcs_vec3_t gyro_B_radps;          /**< [rad/s] gyro */
    adcs_vec3_t accel_B_mps2;          /**< [m/s^2] accelerometer (specific force) */
    adcs_vec3_t mag_B_nT;              /**< [nT] magnetometer */
    adcs_vec3_t sun_B;                 /**< Sun-sensor unit vector */
    double wheel_radps[ADCS_WHEELS_MAX]; /**< [rad/s] wheel speeds (tachometers) */
    double gyro_t_s;                   /**< [s] gyro sample time (a time that did not advance marks a stale sample) */
    double accel_t_s;                  /**< [s] accelerometer sample time */
    double mag_t_s;                    /**< [s] magnetometer sample time */
    double sun_t_s;                    /**< [s] Sun-sensor sample time */
    double wheel_t_s;                  /**< [s] tachometer sample time */
    bool gyro_valid;                   /**< the gyro's own validity flag */
    bool accel_valid;                  /**< the accelerometer's own validity flag */
    bool mag_valid;                    /**< the magnetometer's own validity flag */
    bool sun_valid;                    /**< the Sun sensor's own validity flag (false when it sees no Sun) */
    bool wheel_valid;                  /**< the tachometers' own validity flag */
    bool has_command;                  /**< a ground command arrived */
    adcs_command_t command;            /**< it */
} adcs_input_t;

/** Tachometer samples in a row that jump beyond what the wheels can do, after which they are believed. */
#define ADCS_TACH_JUMP_SAMPLES 3U

/** Health flags of the output (bits). */
#define ADCS_HEALTH_GYRO_OK 0x01U        /**< gyro valid this step */
#define ADCS_HEALTH_ACCEL_OK 0x02U       /**< accelerometer valid this step */
#define ADCS_HEALTH_MAG_OK 0x04U         /**< magnetometer valid this step */
#define ADCS_HEALTH_SUN_OK 0x08U         /**< Sun sensor sample valid this step (used while the Sun is up) */
#define ADCS_HEALTH_WHEELS_OK 0x10U      /**< tachometers valid this step */
#define ADCS_HEALTH_ESTIMATE_OK 0x20U    /**< the estimator is started and finite */
#define ADCS_HEALTH_SVD_DEGENERATE 0x40U /**< the gate refused a Wahba pair at the last estimator step */
#define ADCS_HEALTH_TORQUE_LIMITED 0x80U /**< the wheel command was scaled down this step */
#define ADCS_HEALTH_GYRO_CALIBRATED 0x100U /**< the turn-on gyro calibration has run (adcs_gyro_cal_config_t) */
#define ADCS_HEALTH_WHEEL_FAILED 0x200U  /**< a wheel is failed (adcs_wheels_t.failed; latched, a SAFE cause) */
#define ADCS_HEALTH_BALANCED 0x400U      /**< BALANCE ended balanced (until the next BALANCE) */
#define ADCS_HEALTH_BALANCE_FAILED 0x800U /**< BALANCE failed: the offset too large, the masses' travel passed, or
                                               too many moves (a SAFE cause until the next mode command) */
#define ADCS_HEALTH_STAMP_REFUSED 0x1000U /**< a sample said valid was refused for its time stamp this step (not a number, outside [t_s - max_sample_age_s, t_s + max_sample_lead_s], or not after its last: a per-sensor stamp left at 0?) */

/** Counters of rejected inputs. */
typedef struct {
    uint32_t gyro;     /**< invalid gyro samples */
    uint32_t accel;    /**< invalid accelerometer samples */
    uint32_t mag;      /**< invalid magnetometer samples */
    uint32_t sun;      /**< invalid Sun samples */
    uint32_t wheel;    /**< invalid tachometer samples */
    uint32_t commands; /**< rejected commands */
    uint32_t accepted; /**< accepted commands */
    uint32_t safe_entries;   /**< times SAFE was entered */
    uint32_t safe_recoveries; /**< times SAFE ended by itself (limits.safe_recover_s) */
    uint32_t stamp_resyncs;  /**< sensor clocks re-based (limits.stamp_resync_samples) */
    uint32_t estimator_resets; /**< estimator re-initialisations */
} adcs_counters_t;

/** One step's output. */
typedef struct {
    double wheel_torque_Nm[ADCS_WHEELS_MAX]; /**< [N m] wheel torque commands */
    double wheel_radps[ADCS_WHEELS_MAX];     /**< [rad/s] the wheel speeds this step used: the tachometers', or
                                                  across a tachometer gap carried forward from the commands */
    adcs_mode_t mode;                        /**< the mode after this step */
    adcs_estimator_t estimator;              /**< the estimator in use */
    adcs_quat_t q_BN;                        /**< attitude estimate */
    adcs_euler321_t euler;                   /**< [rad] the same as 3-2-1 angles */
    adcs_vec3_t omega_B_radps;               /**< [rad/s] body rate estimate */
    bool estimated;                          /**< this step ran the estimator (its period had elapsed): q_BN and
                                                  att_cov_rad2 are then the filter's posterior at this step's t_s;
                                                  between estimator steps q_BN is carried with the gyro and
                                                  att_cov_rad2 stays the last estimator step's */
    adcs_mat3_t att_cov_rad2;                /**< [rad^2] the attitude error's covariance in the estimator's own
                                                  error coordinates: for the Euler-angle EKFs the 3-2-1 angles'
                                                  errors (roll, pitch, yaw: true minus estimate); for the MEKF the
                                                  body rotation vector dtheta of q_true = dq(dtheta) (x) q_BN */
    adcs_vec3_t att_sigma_rad;               /**< [rad] attitude sigma per axis: the square roots of
                                                  att_cov_rad2's diagonal, in the same coordinates; 0 (and
                                                  att_cov_rad2 zero) while the estimator has not started: read
                                                  it with ADCS_HEALTH_ESTIMATE_OK */
    adcs_vec3_t rate_sigma_radps;            /**< [rad/s] rate sigma per axis (the EKFs); gyro-bias sigma (the MEKF) */
    adcs_vec3_t mag_bias_B_nT;               /**< [nT] magnetometer bias estimate */
    adcs_vec3_t mag_bias_sigma_nT;           /**< [nT] its sigma */
    adcs_vec3_t gyro_bias_B_radps;           /**< [rad/s] gyro bias estimate, subtracted from the gyro: the turn-on
                                                  calibration's bias plus the MEKF's (as the estimator or as the
                                                  tracker beside the Euler-angle EKFs; zero before it starts) */
    adcs_vec3_t gyro_bias_sigma_radps;       /**< [rad/s] the MEKF's bias sigma (zero before it starts) */
    adcs_vec3_t com_B_m;                     /**< [m] CoM offset estimate */
    adcs_vec3_t com_sigma_m;                 /**< [m] its sigma */
    adcs_vec3_t balance_mm;                  /**< [mm] balancing correction per body axis */
    adcs_vec3_t masses_target_B_mm;          /**< [mm] the fine masses' positions per body axis: the moves accepted
                                                  or commanded since init (adcs_t.masses_B_mm) */
    bool masses_drive;                       /**< the executive drives the masses: once BALANCE has moved them, the
                                                  HAL moves them to masses_target_B_mm */
    uint32_t balance_moves;                  /**< the mass moves BALANCE has commanded since init */
    adcs_quat_t q_cmd_RN;                    /**< the slew's current set point */
    adcs_quat_t q_target_RN;                 /**< the commanded target */
    adcs_att_error_t att_error;              /**< estimate against the set point */
    adcs_vec3_t torque_B_Nm;                 /**< [N m] the body torque the wheels make */
    adcs_vec3_t torque_shortfall_B_Nm;       /**< [N m] wanted minus made */
    uint32_t health;                         /**< ADCS_HEALTH_ bits */
    adcs_counters_t counters;                /**< since init */
    uint32_t last_cmd_id;                    /**< id of the last command seen */
    adcs_cmd_result_t last_cmd_result;       /**< and what the gate made of it */
} adcs_output_t;

/** [m] The lowest site altitude adcs_init() accepts (below the Dead Sea's shore, -430 m). */
#define ADCS_SITE_ALT_MIN_M (-1000.0)

/** [m] The highest (a lab on a mountain; the IGRF model holds far beyond). */
#define ADCS_SITE_ALT_MAX_M 10000.0

/**
 * Consecutive estimator steps whose magnetometer sample the MEKF's gate refuses after which
 * the filter is taken as lost and its attitude restarts from the Wahba solution (its biases
 * kept): a heading off by more than the gate admits is otherwise never corrected.
 */
#define ADCS_MEKF_LOST_STEPS 5U

/** The whole executive state; caller-owned, fixed size. */
typedef struct {
    adcs_config_t config;          /**< as validated */
    double t_last_s;               /**< [s] time of the last step */
    double t_last_est_s;           /**< [s] time of the last estimator step */
    double t_sensor_s[5];          /**< [s] last accepted sample time: gyro, accel, mag, sun, wheel (step time base) */
    double stamp_offset_s[5];      /**< [s] each sensor's learnt clock offset (stamp minus step time base) */
    double stamp_cand_s[5];        /**< [s] the offset its out-of-window stamps show in a row */
    double stamp_last_s[5];        /**< [s] its last out-of-window stamp (a repeated stamp is not a new sample) */
    uint32_t stamp_run[5];         /**< how many such stamps in a row */
    uint32_t cal_n;                /**< the turn-on calibration window's gyro samples (0: no window open) */
    double safe_clear_s;           /**< [s] in SAFE: how long no SAFE cause has held */
    double no_tach_s;              /**< [s] since the last valid tachometer sample (wheel_radps carried forward) */
    adcs_vec3_t masses_B_mm;       /**< [mm] the balance masses' accepted moves since init, summed per body axis:
                                        where they are driven */
    adcs_vec3_t masses_at_B_mm;    /**< [mm] where they are, as modelled: toward masses_B_mm at the balance
                                        config's speed (a move by hand, at once); the CoM estimate moves with it */
    double bal_timer_s;            /**< [s] BALANCE: time held in the phase (< 0: the masses still moving) */
    uint32_t bal_phase;            /**< BALANCE's phase (adcs_balance.c) */
    uint32_t bal_moves;            /**< the mass moves BALANCE has commanded since init */
    adcs_vec3_t gyro_cal_B_radps;  /**< [rad/s] the turn-on bias the calibration found, removed from every gyro
                                        sample (zero before it runs) */
    adcs_vec3_t cal_sum_B_radps;   /**< [rad/s] the calibration window's sum of gyro samples less the Earth's rate */
    adcs_vec3_t cal_accel0_B_mps2; /**< [m/s^2] the accelerometer's sample at the window's start (the rest test) */
    adcs_vec3_t cal_mag0_B_nT;     /**< [nT] the magnetometer's sample there */
    double cal_window_s;           /**< [s] the window's length so far */
    double slew_rate_radps;        /**< [rad/s] current slew rate limit */
    adcs_quat_t q_target_RN;       /**< commanded target */
    adcs_quat_t q_cmd_RN;          /**< slew set point */
    double slew_w_radps;           /**< [rad/s] the set point's rate along its eigenaxis (the profile's state) */
    adcs_quat_t dq_gyro;           /**< the body's rotation since the last estimator step from the raw gyro
                                        (trapezoidal, bias not removed): A(dq_gyro) = A_BN(now) A_BN(then)^T */
    adcs_vec3_t gyro_prev_B_radps; /**< [rad/s] the previous step's gyro sample, for the trapezoid */
    adcs_quat_t q_est_BN;          /**< attitude estimate at the control rate */
    adcs_vec3_t omega_est_B;       /**< [rad/s] rate estimate at the control rate */
    adcs_vec3_t torque_sum_B;      /**< [N m s] the wheels' body torque integrated since the last estimator step */
    adcs_vec3_t vec_sum_B[2];      /**< the accelerometer's [m/s^2] and the magnetometer's less its bias [nT] valid
                                        samples since the last estimator step, summed in the current body frame
                                        (each step's gyro rotation carries the sum along) */
    uint32_t vec_n[2];             /**< how many samples each sum holds (the estimator step's means, whose
                                        direction sigmas are the configured per-sample sigma over sqrt n) */
    double wheel_radps[ADCS_WHEELS_MAX]; /**< [rad/s] the wheel speeds: the last valid tachometer sample, carried
                                              forward by the commanded net torques while there is none */
    double igrf_year;              /**< [year] the date of mag_N_nT (< 0: none yet) */
    adcs_vec3_t mag_N_nT;          /**< [nT] the IGRF field at the site, NED, refreshed daily */
    adcs_biaskf_t biaskf;          /**< magnetometer bias KF */
    union {
        adcs_ekf_svd_t svd;        /**< SVD-aided EKF (estimator ADCS_EST_SVD_EKF) */
        adcs_ekf_conv_t conv;      /**< conventional EKF (estimator ADCS_EST_CONV_EKF) */
    } ekf;                         /**< the Euler-angle EKF in use, the one of `estimator` (a switch of estimator
                                        initialises it): one at a time shares the storage (doc/misra.md, D-03) */
    adcs_mekf_t mekf;              /**< MEKF: the estimator, or beside the Euler-angle EKFs the gyro-bias tracker */
    adcs_com_t com;                /**< CoM estimator */
    adcs_dob_t dob;                /**< disturbance observer */
    adcs_wheels_t wheels;          /**< wheel set */
    adcs_mode_t mode;              /**< current mode */
    adcs_estimator_t estimator;    /**< current estimator */
    uint32_t gyro_invalid_run;     /**< consecutive steps without the gyro */
    uint32_t att_invalid_run;      /**< consecutive estimator steps without an attitude measurement */
    adcs_counters_t counters;      /**< counters */
    uint32_t last_cmd_id;          /**< id of the last command */
    adcs_cmd_result_t last_cmd_result; /**< its result */
    bool ready;                    /**< set by adcs_init() */
    bool have_time;                /**< a step has run */
    bool slew_accelerated;         /**< the set point's rate changed since the last estimator step (the CoM
                                        estimator skips that interval: adcs_com_skip) */
    bool gyro_prev_ok;             /**< the previous step had a valid gyro sample */
    bool dq_gyro_ok;               /**< every step since the last estimator step had one */
    bool estimate_ok;              /**< an estimate exists and is finite */
    bool svd_degenerate;           /**< the last estimator step's gate refused a Wahba pair (the Sun's,
                                        even when gravity's then gave the solution) */
    bool stamp_refused;            /**< this step refused a sample said valid for its time stamp */
    bool gyro_calibrated;          /**< the turn-on gyro calibration has run */
    bool bal_done;                 /**< the last BALANCE ended balanced */
    bool bal_failed;               /**< the last BALANCE failed (a SAFE cause until the next mode command) */
    uint8_t mag_refused_run;       /**< consecutive estimator steps whose magnetometer sample the MEKF's gate
                                        refused (saturating; ADCS_MEKF_LOST_STEPS of them restart its attitude) */
    uint8_t tach_jump_run;         /**< consecutive tachometer samples refused as a jump no wheel can make
                                        (ADCS_TACH_JUMP_SAMPLES of them are believed: the speeds were not what the
                                        executive carried) */
} adcs_t;

/**
 * @brief Validate a configuration and initialise the executive.
 *
 * The configuration is validated where it is, before anything is written; it may be self's own
 * (self->config: initialised again from it). The two EKFs take the executive's J_B_kgm2 whatever
 * their own configurations hold (self->config keeps it in them).
 * @param[out] self      executive state; untouched on failure
 * @param[in]  config    configuration, or NULL for the defaults (adcs_config_defaults(), valid)
 * @param[out] bad_field the first bad field (ADCS_CFG_OK on success); may be NULL
 * @return ADCS_OK; ADCS_ERR_NULL; the status of the first check that failed
 *         (ADCS_ERR_NANINF, ADCS_ERR_RANGE, ADCS_ERR_SINGULAR), its field in bad_field
 */
adcs_status_t adcs_init(adcs_t *self, const adcs_config_t *config, adcs_config_field_t *bad_field);

/**
 * @brief One control step.
 * @param[in,out] self executive state
 * @param[in]     in   this step's samples and command
 * @param[out]    out  wheel torques, estimate, health, counters; written on ADCS_OK
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT; ADCS_ERR_NANINF for a non-finite time;
 *         ADCS_ERR_RANGE for time going backwards, standing still or jumping beyond
 *         max_time_jump_s (no state change in these cases)
 */
adcs_status_t adcs_step(adcs_t *self, const adcs_input_t *in, adcs_output_t *out);

/**
 * @brief The OBC's clock was set: forget the time base. adcs_step() refuses a time
 *        that jumps beyond max_time_jump_s or goes back, measured against the
 *        last accepted step, so after such a clock change every step would be
 *        refused; the OBC calls this (for example after a few refused steps in a
 *        row, as doc/examples/obc_main.c does) and the next adcs_step() starts the
 *        time base afresh from its t_s. The attitude filters are re-initialised
 *        (their propagation over an unknown gap is void) and re-start from the
 *        next measurements; the magnetometer-bias and CoM estimates, the gyro-bias
 *        estimate beside the Euler-angle EKFs, the mode, the target and the counters
 *        are kept (estimator_resets counts it).
 * @param[in,out] self executive state
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NOT_INIT
 */
adcs_status_t adcs_resync_time(adcs_t *self);

/**
 * @brief The name of a configuration field, for messages.
 * @param[in] field the field
 * @return a constant string
 */
const char *adcs_config_field_name(adcs_config_field_t field);

/**
 * @brief The name of a mode, as the scenario files and the ground station spell it.
 * @param[in] mode the mode
 * @return "standby", "rate_damp", "point", "safe" or "balance"; "?" for a value that is no mode
 */
const char *adcs_mode_name(adcs_mode_t mode);

/**
 * @brief The name of an estimator, as the scenario files spell it.
 * @param[in] estimator the estimator
 * @return "svd_ekf", "conv_ekf" or "mekf"; "?" for a value that is no estimator
 */
const char *adcs_estimator_name(adcs_estimator_t estimator);

/**
 * @brief The name of one health bit (ADCS_HEALTH_*), lower case without the prefix.
 * @param[in] bit exactly one of the ADCS_HEALTH_* bits
 * @return for example "gyro_ok" for ADCS_HEALTH_GYRO_OK; "?" for anything else (no bit, several
 *         bits, a bit not defined)
 */
const char *adcs_health_bit_name(uint32_t bit);

/**
 * @brief The name of a status, lower case without the prefix.
 * @param[in] status the status
 * @return "ok", "null", "naninf", "range", "singular", "degenerate" or "not_init"; "?" for a value
 *         that is no status
 */
const char *adcs_status_name(adcs_status_t status);

/**
 * @brief The library's version.
 * @return ADCS_VERSION, "MAJOR.MINOR.PATCH"
 */
const char *adcs_version(void);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_H */
