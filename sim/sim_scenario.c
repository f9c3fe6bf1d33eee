/**
 * @file sim_scenario.c
 * @brief Scenario files (see sim_scenario.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "sim_scenario.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEG (ADCS_PI / 180.0)
#define RPM ADCS_RADPS_PER_RPM

typedef enum {
    K_DOUBLE, K_VEC3, K_MAT3, K_EULER, K_BOOL, K_U64, K_U32, K_ESTIMATOR, K_REPORT, K_UTC, K_NAME, K_PRESET, K_SETTING
} kind_t;

typedef struct {
    const char *key;
    kind_t kind;
    size_t offset;
    double scale; /* value in the file times this = the stored SI value */
    double lo;    /* range of the value in the file's unit (doubles, vectors: each component) */
    double hi;
    const char *help;
} scn_key_t;

#define OFF(f) offsetof(sim_scenario_t, f)

static void key_value(const scn_key_t *k, const sim_scenario_t *sc, char *buf, size_t n);
static void key_range(const scn_key_t *k, char *buf, size_t n);
static void put_double(char *buf, size_t n, double x);
static double file_value(double v, double scale);
#define BIG 1e300

static const scn_key_t KEYS[] = {
    {"name", K_NAME, OFF(name), 1.0, 0.0, 0.0, "scenario name (a word), used for the log's file name"},
    {"duration_s", K_DOUBLE, OFF(duration_s), 1.0, 0.1, 86400.0, "simulated time [s]"},
    {"seed", K_U64, OFF(seed), 1.0, 0.0, 0.0, "noise seed (the same seed gives the same run on every platform)"},
    {"start_utc", K_UTC, OFF(start_utc), 1.0, 0.0, 0.0, "UTC at time 0, YYYY-MM-DDTHH:MM:SS (IGRF date, Sun)"},
    {"site_lat_deg", K_DOUBLE, OFF(adcs.site.lat_rad), DEG, -90.0, 90.0, "lab site geodetic latitude [deg]"},
    {"site_lon_deg", K_DOUBLE, OFF(adcs.site.lon_rad), DEG, -180.0, 360.0, "lab site longitude, east [deg]"},
    {"site_height_m", K_DOUBLE, OFF(adcs.site.alt_m), 1.0, -1000.0, 10000.0, "lab site height above WGS-84 [m]"},
    {"dynamics_rate_hz", K_DOUBLE, OFF(plant.dt_s), -1.0, 10.0, 10000.0, "RK4 rate of the plant [Hz]"},
    {"control_rate_hz", K_DOUBLE, OFF(control_rate_hz), 1.0, 0.5, 1000.0, "adcs_step and CSV row rate [Hz]"},
    {"estimator_rate_hz", K_DOUBLE, OFF(adcs.estimator_period_s), -1.0, 0.01, 100.0, "flight estimator rate [Hz]"},
    {"estimator", K_ESTIMATOR, OFF(adcs.estimator), 1.0, 0.0, 0.0, "svd_ekf | conv_ekf | mekf at start"},
    {"ekf_svd_paper_R", K_BOOL, OFF(adcs.ekf_svd.r_att_is_p_svd), 1.0, 0.0, 0.0,
     "on: the paper's R_att = P_SVD; off: M P_SVD M^T"},
    {"slew_rate_degps", K_DOUBLE, OFF(adcs.slew_rate_radps), DEG, 0.01, 10.0, "slew rate limit at start [deg/s]"},
    {"flight_wheel_coulomb_Nm", K_DOUBLE, OFF(adcs.wheels.friction_coulomb_Nm), 1.0, 0.0, 0.05,
     "the flight software's calibrated wheel Coulomb friction, compensated [N m] (0: none)"},
    {"flight_wheel_viscous_Nmsprad", K_DOUBLE, OFF(adcs.wheels.friction_viscous_Nms_per_rad), 1.0, 0.0, 1e-3,
     "the flight software's calibrated wheel viscous friction, compensated [N m s/rad]"},
    {"flight_sigma_grav_dir_rad", K_DOUBLE, OFF(adcs.sigma_grav_dir_rad), 1.0, 1e-6, 1.0,
     "the flight software's accelerometer direction noise per sample [rad]"},
    {"flight_sigma_mag_dir_rad", K_DOUBLE, OFF(adcs.sigma_mag_dir_rad), 1.0, 1e-6, 1.0,
     "the flight software's magnetometer direction noise per sample [rad]"},
    {"flight_sigma_sun_dir_rad", K_DOUBLE, OFF(adcs.sigma_sun_dir_rad), 1.0, 1e-6, 1.0,
     "the flight software's Sun-sensor direction noise per sample [rad]"},
    {"flight_wheel_friction_tau_s", K_DOUBLE, OFF(adcs.wheels.friction_time_constant_s), 1.0, 0.0, 1000.0,
     "the flight software's online wheel-friction observer's time constant [s] (0: none)"},
    {"slew_accel_degps2", K_DOUBLE, OFF(adcs.slew_accel_radps2), DEG, 0.0, 10.0,
     "the set point's acceleration limit, rate and acceleration fed forward [deg/s^2] (0: the paper's set point)"},
    {"balance_tilt_deg", K_DOUBLE, OFF(adcs.balance.tilt_rad), DEG, 0.1, 40.0,
     "the flight software's BALANCE: the roll of its two excitation attitudes [deg]"},
    {"balance_hold_s", K_DOUBLE, OFF(adcs.balance.hold_s), 1.0, 0.1, 3600.0,
     "the flight software's BALANCE: the level attitude held this long [s]"},
    {"balance_roll_hold_s", K_DOUBLE, OFF(adcs.balance.roll_hold_s), 1.0, 0.1, 3600.0,
     "the flight software's BALANCE: each rolled attitude held this long [s]"},
    {"balance_tol_um", K_DOUBLE, OFF(adcs.balance.tol_m), 1e-6, 1e-3, 1000.0,
     "the flight software's BALANCE: balanced when each component of its CoM estimate is within this [um]"},
    {"com_q_m2ps", K_DOUBLE, OFF(adcs.com.q_m2_per_s), 1.0, 0.0, 1e-6,
     "the flight software's CoM estimator: the random walk of the offset it allows [m^2/s]"},
    {"com_sigma_torque_Nm", K_DOUBLE, OFF(adcs.com.sigma_torque_Nm), 1.0, 1e-9, 1.0,
     "the flight software's CoM estimator: the noise of its torque measurement [N m]"},
    {"gyro_cal_s", K_DOUBLE, OFF(adcs.gyro_cal.duration_s), 1.0, 0.0, 3600.0,
     "the flight software averages the gyro this long in STANDBY, the table at rest, for its turn-on bias [s] (0: none)"},
    {"com_feedforward", K_BOOL, OFF(adcs.com_feedforward), 1.0, 0.0, 0.0,
     "feed the estimated CoM torque forward, weighted by how well it is known"},
    {"disturbance_observer", K_BOOL, OFF(adcs.disturbance_observer), 1.0, 0.0, 0.0,
     "the flight software cancels the disturbance torque it observes"},
    {"dob_time_constant_s", K_DOUBLE, OFF(adcs.dob.time_constant_s), 1.0, 0.1, 1000.0,
     "the disturbance observer's low-pass time constant [s]"},
    {"biaskf_sigma_nT", K_DOUBLE, OFF(adcs.biaskf.sigma_meas_nT), 1.0, 1e-3, 1e5, "bias KF measurement sigma [nT]"},
    {"biaskf_p0_nT2", K_DOUBLE, OFF(adcs.biaskf.p0_nT2), 1.0, 1e-6, 1e12, "bias KF initial variance P0 per axis [nT^2]"},
    {"biaskf_q_nT2ps2", K_DOUBLE, OFF(adcs.biaskf.q_ub_nT2_per_s2), 1.0, 0.0, 1e10,
     "bias KF random-walk intensity [nT^2/s^2]"},
    {"initial_attitude_deg", K_EULER, OFF(initial_rad), DEG, -180.0, 180.0, "initial roll pitch yaw (3-2-1) [deg]"},
    {"initial_rate_degps", K_VEC3, OFF(initial_rate_radps), DEG, -100.0, 100.0, "initial body rate [deg/s]"},
    {"initial_wheel_rpm", K_DOUBLE, OFF(initial_wheel_radps), RPM, -9240.0, 9240.0, "initial speed of each wheel [RPM]"},
    {"inertia_kgm2", K_MAT3, OFF(plant.J_B_kgm2), 1.0, -100.0, 100.0, "table inertia, 9 numbers row by row [kg m^2]"},
    {"mass_kg", K_DOUBLE, OFF(plant.mass_kg), 1.0, 0.1, 1000.0, "table mass [kg]"},
    {"balance_mass_kg", K_DOUBLE, OFF(plant.balance_mass_kg), 1.0, 1e-3, 10.0, "one fine balance mass [kg]"},
    {"gravity_torque", K_BOOL, OFF(plant.gravity_torque), 1.0, 0.0, 0.0, "model the CoM offset's gravity torque"},
    {"com_offset_um", K_VEC3, OFF(plant.r_cm0_B_m), 1e-6, -1e5, 1e5, "CoM offset from the rotation centre [um]"},
    {"disturbance_Nm", K_VEC3, OFF(plant.disturbance_B_Nm), 1.0, -1.0, 1.0, "constant disturbance torque [N m]"},
    {"tilt_limit_deg", K_DOUBLE, OFF(plant.tilt_limit_rad), DEG, 1.0, 180.0, "bearing touch-down tilt [deg]"},
    {"masses_speed_mmps", K_DOUBLE, OFF(plant.masses_speed_mmps), 1.0, 1e-3, 1000.0,
     "the motorised fine masses' speed [mm/s] (the flight software is told it)"},
    {"masses_travel_mm", K_DOUBLE, OFF(plant.masses_travel_mm), 1.0, 1.0, 1000.0,
     "the fine masses' travel, +- per axis [mm] (the flight software is told it)"},
    {"rest_s", K_DOUBLE, OFF(plant.rest_s), 1.0, 0.0, 86400.0,
     "the table rests on its supports, held still at its initial attitude, until this time, then floats [s] "
     "(the initial rate is then zero)"},
    {"wheel_inertia_kgm2", K_DOUBLE, OFF(plant.wheel.inertia_kgm2), 1.0, 1e-6, 1.0, "rotor inertia [kg m^2]"},
    {"motor_kt_NmpA", K_DOUBLE, OFF(plant.wheel.kt_NmpA), 1.0, 1e-4, 1.0, "motor torque constant [N m/A]"},
    {"motor_current_max_A", K_DOUBLE, OFF(plant.wheel.current_max_A), 1.0, 0.01, 1000.0, "driver current limit [A]"},
    {"motor_bus_V", K_DOUBLE, OFF(plant.wheel.bus_V), 1.0, 0.1, 1000.0, "supply voltage [V]"},
    {"motor_resistance_ohm", K_DOUBLE, OFF(plant.wheel.resistance_ohm), 1.0, 1e-4, 100.0, "winding resistance [ohm]"},
    {"motor_time_constant_s", K_DOUBLE, OFF(plant.wheel.time_constant_s), 1.0, 1e-4, 10.0, "torque response [s]"},
    {"wheel_viscous_Nmsprad", K_DOUBLE, OFF(plant.wheel.viscous_Nm_per_radps), 1.0, 0.0, 1.0,
     "viscous friction [N m s/rad]"},
    {"wheel_coulomb_Nm", K_DOUBLE, OFF(plant.wheel.coulomb_Nm), 1.0, 0.0, 1.0, "Coulomb friction [N m]"},
    {"setting", K_SETTING, 0U, 1.0, 0.0, 0.0,
     "ideal | realistic: the whole world at once (sim/README.md); later keys override it"},
    {"imu", K_PRESET, 0U, 1.0, 0.0, 0.0, "ideal | mpu6050 | icm20948 | bmi088 | adis16470: the gyro and accelerometer"},
    {"magnetometer", K_PRESET, 0U, 1.0, 0.0, 0.0, "ideal | hmc5883l | lis3mdl | rm3100"},
    {"sun_sensor", K_PRESET, 0U, 1.0, 0.0, 0.0, "ideal | fine | coarse"},
    {"earth_rate", K_BOOL, OFF(sensors.earth_rate), 1.0, 0.0, 0.0, "the gyro senses Earth's rotation at the site"},
    {"drag_Nms2", K_DOUBLE, OFF(plant.drag_Nms2), 1.0, 0.0, 1.0, "the table's aerodynamic drag -c |w| w [N m s^2]"},
    {"bearing_torque_Nm", K_DOUBLE, OFF(plant.bearing_torque_Nm), 1.0, -0.1, 0.1,
     "the air bearing's residual torque about the local vertical [N m]"},
    {"motor_deadband_rpm", K_DOUBLE, OFF(plant.wheel.deadband_radps), RPM, 0.0, 5000.0,
     "below this speed the driver cannot commutate [RPM] (0: none)"},
    {"motor_deadband_gain", K_DOUBLE, OFF(plant.wheel.deadband_gain), 1.0, 0.0, 1.0,
     "the fraction of its torque the driver makes open loop inside the dead band"},
    {"wheel_coulomb_smooth_radps", K_DOUBLE, OFF(plant.wheel.coulomb_smooth_radps), 1.0, 1e-4, 100.0,
     "the Coulomb friction's sign change is smoothed over this speed [rad/s]"},
    {"gyro_noise_density_radps_rthz", K_DOUBLE, OFF(sensors.gyro_noise_density_radps_rthz), 1.0, 0.0, 1.0,
     "gyro rate noise density = ARW [rad/s/sqrt(Hz)] (> 0: the per-sample noise follows from gyro_rate_hz)"},
    {"gyro_dlpf_hz", K_DOUBLE, OFF(sensors.gyro_dlpf_hz), 1.0, 0.0, 10000.0, "gyro low-pass filter [Hz] (0: none)"},
    {"gyro_bias_instability_radps", K_DOUBLE, OFF(sensors.gyro_bias_instability_radps), 1.0, 0.0, 0.1,
     "gyro bias instability (Allan floor 0.664 of it) [rad/s]"},
    {"gyro_turn_on_bias_radps", K_DOUBLE, OFF(sensors.gyro_turn_on_bias_radps), 1.0, 0.0, 1.0,
     "gyro turn-on bias range +- [rad/s] (mc_sensor_errors draws it)"},
    {"gyro_scale_error_pct", K_DOUBLE, OFF(sensors.gyro_scale_error), 0.01, 0.0, 20.0,
     "gyro scale-factor tolerance +- [%] (mc_sensor_errors)"},
    {"gyro_cross_axis_pct", K_DOUBLE, OFF(sensors.gyro_cross_axis), 0.01, 0.0, 20.0,
     "gyro cross-axis sensitivity +- [%] (mc_sensor_errors)"},
    {"accel_noise_density_mps2_rthz", K_DOUBLE, OFF(sensors.accel_noise_density_mps2_rthz), 1.0, 0.0, 1.0,
     "accelerometer noise density [m/s^2/sqrt(Hz)] (> 0: the per-sample noise follows from accel_rate_hz)"},
    {"accel_dlpf_hz", K_DOUBLE, OFF(sensors.accel_dlpf_hz), 1.0, 0.0, 10000.0, "accelerometer low-pass filter [Hz]"},
    {"accel_lsb_mps2", K_DOUBLE, OFF(sensors.accel_lsb_mps2), 1.0, 0.0, 1.0, "accelerometer resolution [m/s^2]"},
    {"accel_range_mps2", K_DOUBLE, OFF(sensors.accel_range_mps2), 1.0, 0.0, 1000.0,
     "accelerometer saturation [m/s^2] (0: none)"},
    {"accel_turn_on_bias_mps2", K_DOUBLE, OFF(sensors.accel_turn_on_bias_mps2), 1.0, 0.0, 10.0,
     "accelerometer zero-g offset range +- [m/s^2] (mc_sensor_errors)"},
    {"accel_scale_error_pct", K_DOUBLE, OFF(sensors.accel_scale_error), 0.01, 0.0, 20.0,
     "accelerometer scale-factor tolerance +- [%] (mc_sensor_errors)"},
    {"accel_cross_axis_pct", K_DOUBLE, OFF(sensors.accel_cross_axis), 0.01, 0.0, 20.0,
     "accelerometer cross-axis sensitivity +- [%] (mc_sensor_errors)"},
    {"mag_lsb_nT", K_DOUBLE, OFF(sensors.mag_lsb_nT), 1.0, 0.0, 1e4, "magnetometer resolution [nT]"},
    {"mag_range_nT", K_DOUBLE, OFF(sensors.mag_range_nT), 1.0, 0.0, 1e7, "magnetometer saturation [nT] (0: none)"},
    {"mag_turn_on_bias_nT", K_DOUBLE, OFF(sensors.mag_turn_on_bias_nT), 1.0, 0.0, 1e6,
     "magnetometer offset range +- [nT] (mc_sensor_errors)"},
    {"mag_scale_error_pct", K_DOUBLE, OFF(sensors.mag_scale_error), 0.01, 0.0, 20.0,
     "magnetometer scale-factor tolerance +- [%] (mc_sensor_errors)"},
    {"mag_cross_axis_pct", K_DOUBLE, OFF(sensors.mag_cross_axis), 0.01, 0.0, 20.0,
     "magnetometer cross-axis sensitivity +- [%] (mc_sensor_errors)"},
    {"wheel_mag_nT_per_A", K_MAT3, OFF(sensors.wheel_mag_nT_per_A), 1.0, -1e5, 1e5,
     "the motors' field at the magnetometer, column i per ampere of motor i [nT/A], row by row"},
    {"tach_quantum_rpm", K_DOUBLE, OFF(sensors.tach_quantum_rpm), 1.0, 0.0, 1000.0, "tachometer resolution [RPM]"},
    {"tach_rate_hz", K_DOUBLE, OFF(sensors.tach_rate_hz), 1.0, 0.0, 10000.0, "tachometer rate [Hz] (0: off)"},
    {"gyro_rate_hz", K_DOUBLE, OFF(sensors.gyro_rate_hz), 1.0, 0.0, 10000.0, "gyro rate [Hz] (0: off)"},
    {"gyro_noise_radps", K_DOUBLE, OFF(sensors.gyro_noise_radps), 1.0, 0.0, 1.0, "gyro white noise [rad/s]"},
    {"gyro_bias_radps", K_VEC3, OFF(sensors.gyro_bias_radps), 1.0, -1.0, 1.0, "gyro constant bias [rad/s]"},
    {"gyro_bias_rw_radps_rts", K_DOUBLE, OFF(sensors.gyro_bias_rw_radps_rts), 1.0, 0.0, 1.0,
     "gyro bias random walk [rad/s/sqrt(s)]"},
    {"gyro_lsb_radps", K_DOUBLE, OFF(sensors.gyro_lsb_radps), 1.0, 0.0, 1.0, "gyro quantisation step [rad/s]"},
    {"gyro_range_radps", K_DOUBLE, OFF(sensors.gyro_range_radps), 1.0, 0.01, 100.0, "gyro saturation [rad/s]"},
    {"accel_rate_hz", K_DOUBLE, OFF(sensors.accel_rate_hz), 1.0, 0.0, 10000.0, "accelerometer rate [Hz] (0: off)"},
    {"accel_noise_mps2", K_DOUBLE, OFF(sensors.accel_noise_mps2), 1.0, 0.0, 10.0, "accelerometer noise [m/s^2]"},
    {"accel_bias_mps2", K_VEC3, OFF(sensors.accel_bias_mps2), 1.0, -10.0, 10.0, "accelerometer bias [m/s^2]"},
    {"accel_lever_m", K_VEC3, OFF(sensors.accel_lever_B_m), 1.0, -10.0, 10.0,
     "accelerometer position from the rotation centre [m]"},
    {"mag_rate_hz", K_DOUBLE, OFF(sensors.mag_rate_hz), 1.0, 0.0, 10000.0, "magnetometer rate [Hz] (0: off)"},
    {"mag_noise_nT", K_DOUBLE, OFF(sensors.mag_noise_nT), 1.0, 0.0, 1e5, "magnetometer noise [nT]"},
    {"mag_bias_nT", K_VEC3, OFF(sensors.mag_bias_nT), 1.0, -1e5, 1e5, "injected magnetometer bias [nT]"},
    {"mag_soft_iron", K_MAT3, OFF(sensors.mag_soft_iron), 1.0, -10.0, 10.0, "soft-iron matrix, row by row"},
    {"sun_rate_hz", K_DOUBLE, OFF(sensors.sun_rate_hz), 1.0, 0.0, 10000.0, "Sun sensor rate [Hz] (0: off)"},
    {"sun_noise_rad", K_DOUBLE, OFF(sensors.sun_noise_rad), 1.0, 0.0, 1.0, "Sun direction noise [rad]"},
    {"sun_fov_deg", K_DOUBLE, OFF(sensors.sun_fov_rad), DEG, 1.0, 180.0, "Sun sensor half field of view [deg]"},
    {"settle_tol_deg", K_DOUBLE, OFF(settle_tol_rad), DEG, 1e-3, 90.0, "pointing tolerance of settle_time_s [deg]"},
    {"point_check_from_s", K_DOUBLE, OFF(point_check_from_s), 1.0, 0.0, 86400.0,
     "max_point_err_deg is taken from this time on [s]"},
    {"rms_from_s", K_DOUBLE, OFF(rms_from_s), 1.0, 0.0, 86400.0, "rms_att_err_est_deg from this time on [s]"},
    {"report", K_REPORT, OFF(report), 1.0, 0.0, 0.0, "none | bias_table (the paper's Table 1 layout)"},
    {"monte_carlo_runs", K_U32, OFF(mc_runs), 1.0, 0.0, 10000.0, "Monte Carlo runs (0: one plain run)"},
    {"mc_initial_deg", K_DOUBLE, OFF(mc_initial_rad), DEG, 0.0, 45.0, "MC: initial roll/pitch/yaw within +- [deg]"},
    {"mc_gyro_bias_radps", K_DOUBLE, OFF(mc_gyro_bias_radps), 1.0, 0.0, 0.1, "MC: gyro bias within +- [rad/s]"},
    {"mc_mag_bias_nT", K_DOUBLE, OFF(mc_mag_bias_nT), 1.0, 0.0, 1e4, "MC: magnetometer bias within +- [nT]"},
    {"mc_inertia_pct", K_DOUBLE, OFF(mc_inertia_frac), 0.01, 0.0, 50.0,
     "MC: each element of the true J within +- this [%] of nominal (the flight J stays nominal)"},
    {"mc_max_com_residual_um", K_DOUBLE, OFF(mc_max_com_residual_m), 1e-6, 0.0, 1e4,
     "MC: a run passes only with the CoM residual at the end within this [um] (0: not checked)"},
    {"mc_wheel_limit_rpm", K_DOUBLE, OFF(mc_wheel_limit_rpm), 1.0, 1.0, 9240.0,
     "MC: a run passes only with every wheel below this [RPM]"},
    {"mc_jobs", K_U32, OFF(mc_jobs), 1.0, 1.0, 64.0, "MC: processes to run on (1: this one)"},
    {"mc_first_run", K_U32, OFF(mc_first_run), 1.0, 0.0, 4e9,
     "MC: a shard's first run (its runs are this one on, seed + r each; adcs-sim --shard, --merge)"},
    {"mc_com_offset_um", K_VEC3, OFF(mc_com_offset_m), 1e-6, 0.0, 1e4,
     "MC: the true CoM offset within +- these of the nominal, per axis [um]"},
    {"mc_friction_pct", K_DOUBLE, OFF(mc_friction_frac), 0.01, 0.0, 100.0,
     "MC: each wheel's true friction within +- this [%] of nominal (the flight software is not told)"},
    {"mc_sensor_errors", K_BOOL, OFF(mc_sensor_errors), 1.0, 0.0, 0.0,
     "MC: draw turn-on biases, scale factors and cross-axis terms from the presets' ranges"},
};

#define N_KEYS (sizeof(KEYS) / sizeof(KEYS[0]))

void sim_scenario_default(sim_scenario_t *sc)
{
    const adcs_utc_t t0 = {2024, 6, 20, 9, 0, 0.0};

    (void)memset(sc, 0, sizeof(*sc));
    (void)strcpy(sc->name, "run");
    sc->duration_s = 90.0;
    sc->seed = 1U;
    sc->control_rate_hz = 10.0;
    sc->start_utc = t0;
    sc->initial_wheel_radps = 500.0 * RPM;
    sc->settle_tol_rad = 0.5 * DEG;
    sc->point_check_from_s = 60.0;
    sc->rms_from_s = 30.0;
    sc->mc_wheel_limit_rpm = 1000.0;
    sc->mc_jobs = 1U;
    sim_plant_params_default(&sc->plant);
    sim_sensor_params_default(&sc->sensors);
    adcs_config_defaults(&sc->adcs);
    sc->adcs.J_B_kgm2 = sc->plant.J_B_kgm2;
    sc->adcs.slew_rate_radps = 2.0 * DEG;
}

void sim_scenario_setting(sim_scenario_t *sc, bool realistic)
{
    sim_plant_params_t d;
    size_t i;

    sim_plant_params_default(&d);
    (void)sim_sensor_preset(&sc->sensors, "imu", realistic ? "mpu6050" : "ideal");
    (void)sim_sensor_preset(&sc->sensors, "magnetometer", realistic ? "hmc5883l" : "ideal");
    (void)sim_sensor_preset(&sc->sensors, "sun_sensor", realistic ? "fine" : "ideal");
    sc->sensors.earth_rate = realistic;
    sc->plant.drag_Nms2 = realistic ? SIM_REAL_DRAG_NMS2 : 0.0;
    sc->plant.bearing_torque_Nm = realistic ? SIM_REAL_BEARING_NM : 0.0;
    sc->plant.wheel.deadband_radps = realistic ? (SIM_REAL_DEADBAND_RPM * RPM) : 0.0;
    sc->plant.wheel.deadband_gain = realistic ? SIM_REAL_DEADBAND_GAIN : 1.0;
    sc->plant.wheel.coulomb_smooth_radps = realistic ? SIM_REAL_COULOMB_SMOOTH_RADPS : d.wheel.coulomb_smooth_radps;
    (void)memset(&sc->sensors.wheel_mag_nT_per_A, 0, sizeof(sc->sensors.wheel_mag_nT_per_A));
    if (realistic) {
        for (i = 0U; i < 3U; i++) {
            sc->sensors.wheel_mag_nT_per_A.m[i][i] = SIM_REAL_WHEEL_MAG_NT_PER_A;
        }
        sc->plant.wheel.coulomb_Nm = d.wheel.coulomb_Nm;
        sc->plant.wheel.viscous_Nm_per_radps = d.wheel.viscous_Nm_per_radps;
        sc->plant.gravity_torque = true;
        sc->plant.r_cm0_B_m = adcs_vec3_scale(adcs_vec3(1.0, 1.0, 1.0), SIM_REAL_COM_RESIDUAL_M / sqrt(3.0));
    }
}

static void fail(char *err, size_t n, const char *key, const char *why)
{
    (void)snprintf(err, n, "%s: %s", key, why);
}

/** Parse n doubles separated by blanks; 0 on success. */
static int parse_doubles(const char *s, double *out, size_t n)
{
    size_t i;
    char *end = NULL;

    for (i = 0U; i < n; i++) {
        const char *c = s;
        while (isspace((unsigned char)*c) != 0) {
            c++;
        }
        /* decimal only: strtod would also take hex (0x10), inf and nan */
        for (const char *d = c; (*d != '\0') && (isspace((unsigned char)*d) == 0); d++) {
            if (strchr("0123456789+-.eE", *d) == NULL) {
                return -1;
            }
        }
        errno = 0;
        out[i] = strtod(s, &end);
        if ((end == s) || (errno != 0) || !isfinite(out[i])) {
            return -1;
        }
        s = end;
    }
    while (isspace((unsigned char)*s) != 0) {
        s++;
    }
    return (*s == '\0') ? 0 : -1;
}

/** Nothing but blanks from s on. */
static bool only_blanks(const char *s)
{
    while (isspace((unsigned char)*s) != 0) {
        s++;
    }
    return *s == '\0';
}

static int parse_word(const char *s, const char *const *words, size_t n, int *idx)
{
    size_t i;
    for (i = 0U; i < n; i++) {
        if (strcmp(s, words[i]) == 0) {
            *idx = (int)i;
            return 0;
        }
    }
    return -1;
}

static const char *const FAULTS[11] = {"gyro_off",   "accel_off",    "mag_off",       "sun_off",
                                       "tach_off",   "gyro_stuck",   "mag_bias_jump", "wheel_fail",
                                       "clock_jump", "stamp_glitch", "stamp_offset"};
static const char *const EST_WORDS[3] = {"svd_ekf", "conv_ekf", "mekf"};
static const char *const MODE_WORDS[4] = {"standby", "rate_damp", "point", "balance"};
static const adcs_mode_t MODE_OF_WORD[4] = {ADCS_MODE_STANDBY, ADCS_MODE_RATE_DAMP, ADCS_MODE_POINT, ADCS_MODE_BALANCE};

static int parse_event(sim_scenario_t *sc, const char *v, char *err, size_t n)
{
    sim_event_t e;
    char kind[32];
    char arg[64];
    double t = 0.0;
    double x[3];
    int used = 0;
    int idx = 0;
    const char *rest;

    (void)memset(&e, 0, sizeof(e));
    if (sc->n_events >= SIM_MAX_EVENTS) {
        fail(err, n, "event", "too many events");
        return -1;
    }
    if ((sscanf(v, "%lf %31s%n", &t, kind, &used) != 2) || !isfinite(t) || (t < 0.0)) {
        fail(err, n, "event", "expected 'T KIND ARGS' with T >= 0 seconds");
        return -1;
    }
    if ((sc->n_events > 0U) && (t < sc->events[sc->n_events - 1U].t_s)) {
        fail(err, n, "event", "events must be in time order");
        return -1;
    }
    e.t_s = t;
    rest = v + used;
    while (isspace((unsigned char)*rest) != 0) {
        rest++;
    }
    if (strcmp(kind, "target") == 0) {
        if ((parse_doubles(rest, x, 3U) != 0) || (fabs(x[0]) > 180.0) || (fabs(x[1]) > 90.0) || (fabs(x[2]) > 180.0)) {
            fail(err, n, "event", "target needs ROLL PITCH YAW in degrees (|roll|, |yaw| <= 180, |pitch| <= 90)");
            return -1;
        }
        e.kind = SIM_EV_TARGET;
        e.target_rad = (adcs_euler321_t){x[0] * DEG, x[1] * DEG, x[2] * DEG};
    } else if (strcmp(kind, "mode") == 0) {
        int len = 0;
        if ((sscanf(rest, "%63s%n", arg, &len) != 1) || (parse_word(arg, MODE_WORDS, 4U, &idx) != 0) ||
            !only_blanks(rest + len)) {
            fail(err, n, "event", "mode needs one of standby, rate_damp, point or balance");
            return -1;
        }
        e.kind = SIM_EV_MODE;
        e.mode = MODE_OF_WORD[idx];
    } else if (strcmp(kind, "estimator") == 0) {
        int len = 0;
        if ((sscanf(rest, "%63s%n", arg, &len) != 1) || (parse_word(arg, EST_WORDS, 3U, &idx) != 0) ||
            !only_blanks(rest + len)) {
            fail(err, n, "event", "estimator needs one of svd_ekf, conv_ekf or mekf");
            return -1;
        }
        e.kind = SIM_EV_ESTIMATOR;
        e.estimator = (adcs_estimator_t)idx;
    } else if (strcmp(kind, "slew_rate") == 0) {
        if ((parse_doubles(rest, x, 1U) != 0) || (x[0] <= 0.0) || (x[0] > 10.0)) {
            fail(err, n, "event", "slew_rate needs DEG_PER_S in (0, 10]");
            return -1;
        }
        e.kind = SIM_EV_SLEW;
        e.slew_radps = x[0] * DEG;
    } else if (strcmp(kind, "masses") == 0) {
        if ((parse_doubles(rest, x, 3U) != 0) || (fabs(x[0]) > 1000.0) || (fabs(x[1]) > 1000.0) ||
            (fabs(x[2]) > 1000.0)) {
            fail(err, n, "event", "masses needs DX DY DZ in mm, each within +-1000");
            return -1;
        }
        e.kind = SIM_EV_MASSES;
        e.masses_mm = adcs_vec3(x[0], x[1], x[2]);
    } else if (strcmp(kind, "fault") == 0) {
        static const char *const SENSORS[5] = {"gyro", "accel", "mag", "sun", "tach"};
        static const char *const AXES[3] = {"x", "y", "z"};
        char axis[8];
        int ax = 0;
        int len = 0;
        if ((sscanf(rest, "%63s%n", arg, &len) != 1) || (parse_word(arg, FAULTS, 11U, &idx) != 0)) {
            fail(err, n, "event", "fault needs gyro_off, accel_off, mag_off, sun_off, tach_off, gyro_stuck, "
                                  "mag_bias_jump, wheel_fail, clock_jump, stamp_glitch or stamp_offset");
            return -1;
        }
        rest += len;
        e.kind = SIM_EV_FAULT;
        e.fault = (sim_fault_t)idx;
        if (idx <= (int)SIM_FAULT_TACH_OFF) {
            if ((parse_doubles(rest, x, 1U) != 0) || !(x[0] > 0.0) || (x[0] > 86400.0)) {
                fail(err, n, "event", "a sensor outage needs SECONDS in (0, 86400]");
                return -1;
            }
            e.duration_s = x[0];
        } else if ((idx == (int)SIM_FAULT_GYRO_STUCK) || (idx == (int)SIM_FAULT_WHEEL_FAIL)) {
            int used2 = 0;
            if ((sscanf(rest, "%7s%n", axis, &used2) != 1) || (parse_word(axis, AXES, 3U, &ax) != 0)) {
                fail(err, n, "event", "this fault needs an axis x, y or z");
                return -1;
            }
            e.axis = (unsigned)ax;
            rest += used2;
            if (idx == (int)SIM_FAULT_GYRO_STUCK) {
                if ((parse_doubles(rest, x, 1U) != 0) || !(x[0] > 0.0) || (x[0] > 86400.0)) {
                    fail(err, n, "event", "gyro_stuck needs AXIS SECONDS in (0, 86400]");
                    return -1;
                }
                e.duration_s = x[0];
            } else if (parse_doubles(rest, x, 0U) != 0) {
                fail(err, n, "event", "wheel_fail takes the axis only");
                return -1;
            }
        } else if ((idx == (int)SIM_FAULT_STAMP_GLITCH) || (idx == (int)SIM_FAULT_STAMP_OFFSET)) {
            char sensor[8];
            int used3 = 0;
            int which = 0;
            if ((sscanf(rest, "%7s%n", sensor, &used3) != 1) || (parse_word(sensor, SENSORS, 5U, &which) != 0) ||
                (parse_doubles(rest + used3, x, 1U) != 0) || (fabs(x[0]) > 1e300)) {
                fail(err, n, "event", "a time-stamp fault needs gyro, accel, mag, sun or tach, and SECONDS");
                return -1;
            }
            e.axis = (unsigned)which;
            e.duration_s = x[0];
        } else if (idx == (int)SIM_FAULT_MAG_BIAS_JUMP) {
            if ((parse_doubles(rest, x, 3U) != 0) || (fabs(x[0]) > 1e5) || (fabs(x[1]) > 1e5) || (fabs(x[2]) > 1e5)) {
                fail(err, n, "event", "mag_bias_jump needs DX DY DZ in nT, each within +-1e5");
                return -1;
            }
            e.vec = adcs_vec3(x[0], x[1], x[2]);
        } else {
            if ((parse_doubles(rest, x, 1U) != 0) || (fabs(x[0]) > 1e6)) {
                fail(err, n, "event", "clock_jump needs SECONDS within +-1e6");
                return -1;
            }
            e.duration_s = x[0];
        }
    } else if (strcmp(kind, "balance") == 0) {
        if (*rest != '\0') {
            fail(err, n, "event", "balance takes no arguments");
            return -1;
        }
        e.kind = SIM_EV_BALANCE;
    } else {
        fail(err, n, "event", "unknown kind (target, mode, estimator, slew_rate, balance, masses, fault)");
        return -1;
    }
    sc->events[sc->n_events] = e;
    sc->n_events++;
    return 0;
}

static int in_range(const scn_key_t *k, const double *x, size_t n)
{
    size_t i;
    for (i = 0U; i < n; i++) {
        if ((x[i] < k->lo) || (x[i] > k->hi)) {
            return -1;
        }
    }
    return 0;
}

int sim_scenario_set(sim_scenario_t *sc, const char *key, const char *value, char *err, size_t err_len)
{
    const scn_key_t *k = NULL;
    unsigned char *base = (unsigned char *)sc;
    double x[9];
    size_t i;
    int idx = 0;
    char why[160];

    if (strcmp(key, "event") == 0) {
        return parse_event(sc, value, err, err_len);
    }
    for (i = 0U; i < N_KEYS; i++) {
        if (strcmp(KEYS[i].key, key) == 0) {
            k = &KEYS[i];
        }
    }
    if (k == NULL) {
        const char *names[N_KEYS];
        const char *near;
        for (i = 0U; i < N_KEYS; i++) {
            names[i] = KEYS[i].key;
        }
        near = sim_closest(key, names, N_KEYS);
        if (near != NULL) {
            (void)snprintf(why, sizeof(why), "unknown key; did you mean %s? (adcs-sim --help lists them)", near);
            fail(err, err_len, key, why);
        } else {
            fail(err, err_len, key, "unknown key (adcs-sim --help lists them)");
        }
        return -1;
    }
    (void)snprintf(why, sizeof(why), "expected %s", k->help);
    switch (k->kind) {
    case K_DOUBLE:
        if ((parse_doubles(value, x, 1U) != 0) || (in_range(k, x, 1U) != 0)) {
            (void)snprintf(why, sizeof(why), "expected a number in [%g, %g]", k->lo, k->hi);
            break;
        }
        /* a negative scale marks a rate whose reciprocal is stored as a period */
        *(double *)(void *)(base + k->offset) = (k->scale < 0.0) ? (1.0 / x[0]) : (x[0] * k->scale);
        return 0;
    case K_VEC3:
    case K_EULER:
        if ((parse_doubles(value, x, 3U) != 0) || (in_range(k, x, 3U) != 0)) {
            (void)snprintf(why, sizeof(why), "expected three numbers in [%g, %g]", k->lo, k->hi);
            break;
        }
        if (k->kind == K_VEC3) {
            *(adcs_vec3_t *)(void *)(base + k->offset) = adcs_vec3(x[0] * k->scale, x[1] * k->scale, x[2] * k->scale);
        } else {
            *(adcs_euler321_t *)(void *)(base + k->offset) = (adcs_euler321_t){x[0] * k->scale, x[1] * k->scale,
                                                                               x[2] * k->scale};
        }
        return 0;
    case K_MAT3:
        if ((parse_doubles(value, x, 9U) != 0) || (in_range(k, x, 9U) != 0)) {
            (void)snprintf(why, sizeof(why), "expected nine numbers in [%g, %g], row by row", k->lo, k->hi);
            break;
        }
        for (i = 0U; i < 9U; i++) {
            ((adcs_mat3_t *)(void *)(base + k->offset))->m[i / 3U][i % 3U] = x[i];
        }
        if (k->offset == OFF(plant.J_B_kgm2)) {
            sc->adcs.J_B_kgm2 = sc->plant.J_B_kgm2; /* the flight software is told the table's inertia */
        }
        return 0;
    case K_BOOL:
        if ((strcmp(value, "on") == 0) || (strcmp(value, "off") == 0)) {
            *(bool *)(void *)(base + k->offset) = (strcmp(value, "on") == 0);
            return 0;
        }
        (void)snprintf(why, sizeof(why), "expected on or off");
        break;
    case K_U64:
    case K_U32: {
        char *end = NULL;
        unsigned long long u;
        errno = 0;
        u = strtoull(value, &end, 10);
        if ((isdigit((unsigned char)value[0]) == 0) || (end == value) || (*end != '\0') || (errno != 0) ||
            ((k->kind == K_U32) && (((double)u > k->hi) || ((double)u < k->lo)))) {
            if (k->kind == K_U32) {
                (void)snprintf(why, sizeof(why), "expected a whole number in [%g, %g]", k->lo, k->hi);
            } else {
                (void)snprintf(why, sizeof(why), "expected a whole number >= 0");
            }
            break;
        }
        if (k->kind == K_U64) {
            *(uint64_t *)(void *)(base + k->offset) = (uint64_t)u;
        } else {
            *(uint32_t *)(void *)(base + k->offset) = (uint32_t)u;
        }
        return 0;
    }
    case K_ESTIMATOR:
        if (parse_word(value, EST_WORDS, 3U, &idx) == 0) {
            *(adcs_estimator_t *)(void *)(base + k->offset) = (adcs_estimator_t)idx;
            return 0;
        }
        (void)snprintf(why, sizeof(why), "expected svd_ekf, conv_ekf or mekf");
        break;
    case K_REPORT: {
        static const char *const words[2] = {"none", "bias_table"};
        if (parse_word(value, words, 2U, &idx) == 0) {
            *(sim_report_t *)(void *)(base + k->offset) = (sim_report_t)idx;
            return 0;
        }
        (void)snprintf(why, sizeof(why), "expected none or bias_table");
        break;
    }
    case K_UTC: {
        adcs_utc_t u;
        double jd = 0.0;
        char tail = '\0';
        if ((sscanf(value, "%d-%d-%dT%d:%d:%lf%c", &u.year, &u.month, &u.day, &u.hour, &u.minute, &u.second, &tail) ==
             6) &&
            (adcs_time_jd_from_utc(&u, &jd) == ADCS_OK) && (u.year >= 1900) && (u.year < 2030)) {
            sc->start_utc = u;
            return 0;
        }
        (void)snprintf(why, sizeof(why), "expected a valid UTC YYYY-MM-DDTHH:MM:SS within 1900..2029 (IGRF-14)");
        break;
    }
    case K_PRESET:
        if (sim_sensor_preset(&sc->sensors, k->key, value) == 0) {
            return 0;
        }
        (void)snprintf(why, sizeof(why), "expected %s", k->help);
        break;
    case K_SETTING:
        if ((strcmp(value, "ideal") == 0) || (strcmp(value, "realistic") == 0)) {
            sim_scenario_setting(sc, strcmp(value, "realistic") == 0);
            return 0;
        }
        (void)snprintf(why, sizeof(why), "expected ideal or realistic");
        break;
    case K_NAME: {
        size_t len = strlen(value);
        int ok = (len > 0U) && (len < SIM_NAME_LEN);
        for (i = 0U; ok && (i < len); i++) {
            ok = (isalnum((unsigned char)value[i]) != 0) || (value[i] == '_') || (value[i] == '-');
        }
        if (ok) {
            (void)strcpy(sc->name, value);
            return 0;
        }
        (void)snprintf(why, sizeof(why), "expected a word of letters, digits, _ or - (at most %u)",
                       (unsigned)(SIM_NAME_LEN - 1U));
        break;
    }
    default:
        break;
    }
    fail(err, err_len, key, why);
    return -1;
}

static char *trim(char *s)
{
    char *e;
    while (isspace((unsigned char)*s) != 0) {
        s++;
    }
    e = s + strlen(s);
    while ((e > s) && (isspace((unsigned char)e[-1]) != 0)) {
        e--;
    }
    *e = '\0';
    return s;
}

int sim_scenario_load(sim_scenario_t *sc, const char *path, char *err, size_t err_len)
{
    FILE *f = fopen(path, "r");
    int rc;

    if (f == NULL) {
        (void)snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    rc = sim_scenario_read(sc, f, path, err, err_len);
    (void)fclose(f);
    return rc;
}

sim_line_t sim_read_line(FILE *f, char *buf, size_t n)
{
    size_t len = 0U;
    int c;
    sim_line_t rc = SIM_LINE_OK;

    errno = 0;
    c = getc(f);
    if (c == EOF) {
        rc = ferror(f) ? SIM_LINE_ERROR : SIM_LINE_END;
    }
    while ((c != EOF) && (c != '\n')) {
        if (c == '\0') {
            rc = SIM_LINE_NUL;
        } else if (len < (n - 2U)) {
            buf[len] = (char)c;
            len++;
        } else {
            rc = (rc == SIM_LINE_OK) ? SIM_LINE_LONG : rc;
        }
        c = getc(f);
    }
    if ((c == EOF) && ferror(f)) {
        rc = SIM_LINE_ERROR;
    }
    buf[len] = '\0';
    return rc;
}

int sim_scenario_read(sim_scenario_t *sc, FILE *f, const char *path, char *err, size_t err_len)
{
    char line[512];
    char why[200];
    int lineno = 0;
    int rc = 0;

    sim_line_t got;

    while ((rc == 0) && ((got = sim_read_line(f, line, sizeof(line))) != SIM_LINE_END)) {
        char *hash = strchr(line, '#');
        char *eq;
        char *s;
        lineno++;
        if (got != SIM_LINE_OK) {
            (void)snprintf(err, err_len, "%s:%d: %s", path, lineno,
                           (got == SIM_LINE_LONG) ? "line longer than 510 characters"
                           : (got == SIM_LINE_NUL) ? "a NUL byte in the line"
                                               : strerror(errno));
            rc = -1;
            break;
        }
        if (hash != NULL) {
            *hash = '\0';
        }
        s = trim(line);
        if (*s == '\0') {
            continue;
        }
        eq = strchr(s, '=');
        if (eq == NULL) {
            (void)snprintf(err, err_len, "%s:%d: expected 'key = value'", path, lineno);
            rc = -1;
            break;
        }
        *eq = '\0';
        if (sim_scenario_set(sc, trim(s), trim(eq + 1), why, sizeof(why)) != 0) {
            (void)snprintf(err, err_len, "%s:%d: %s", path, lineno, why);
            rc = -1;
        }
    }
    return rc;
}

void sim_scenario_help(FILE *f)
{
    size_t i;
    sim_scenario_t d;

    sim_scenario_default(&d);
    (void)fprintf(f, "Scenario keys (`key = value`, one per line, `#` comments), with each default and range:\n");
    for (i = 0U; i < N_KEYS; i++) {
        char value[512];
        char range[96];
        key_value(&KEYS[i], &d, value, sizeof(value));
        key_range(&KEYS[i], range, sizeof(range));
        (void)fprintf(f, "  %-24s %s\n  %-24s [default %s%s%s]\n", KEYS[i].key, KEYS[i].help, "",
                      (value[0] != '\0') ? value : "none", (range[0] != '\0') ? "; range " : "", range);
    }
    (void)fprintf(f, "  %-24s %s\n", "event",
                  "T_s KIND ARGS, in time order: target ROLL PITCH YAW [deg] | mode standby|rate_damp|point|balance |\n"
                  "                           estimator svd_ekf|conv_ekf|mekf | slew_rate DEG_PER_S | balance (the\n"
                  "                           executive's recommendation) | masses DX DY DZ [mm]; balance and masses\n"
                  "                           move the simulated balance masses and tell the executive |\n"
                  "                           fault gyro_off|accel_off|mag_off|sun_off|tach_off SECONDS |\n"
                  "                           fault gyro_stuck x|y|z SECONDS | fault mag_bias_jump DX DY DZ [nT] |\n"
                  "                           fault stamp_glitch|stamp_offset gyro|accel|mag|sun|tach SECONDS |\n"
                  "                           fault wheel_fail x|y|z | fault clock_jump SECONDS");
}

int sim_scenario_option(sim_scenario_t *sc, const char *opt, const char *value, char *err, size_t err_len)
{
    static const char *const MAP[5][2] = {{"--seed", "seed"},
                                          {"--duration", "duration_s"},
                                          {"--runs", "monte_carlo_runs"},
                                          {"--jobs", "mc_jobs"},
                                          {"--first-run", "mc_first_run"}};
    char kv[512];
    char *eq;
    size_t i;
    int rc = 0;

    if (strcmp(opt, "--set") == 0) {
        (void)snprintf(kv, sizeof(kv), "%s", value);
        eq = strchr(kv, '=');
        if (eq == NULL) {
            (void)snprintf(err, err_len, "expected key=value");
            rc = -1;
        } else {
            *eq = '\0'; /* `key=value` or, as the files write it, `key = value` */
            rc = (sim_scenario_set(sc, trim(kv), trim(eq + 1), err, err_len) == 0) ? 1 : -1;
        }
    } else {
        for (i = 0U; i < 5U; i++) {
            if (strcmp(opt, MAP[i][0]) == 0) {
                rc = (sim_scenario_set(sc, MAP[i][1], value, err, err_len) == 0) ? 1 : -1;
            }
        }
    }
    return rc;
}

/** Whether a is one of the options without a value. */
static bool is_flag(const char *a, const sim_cli_option_t *opts)
{
    bool r = false;
    for (; (opts != NULL) && (opts->name != NULL); opts++) {
        r = r || ((opts->flag != NULL) && (strcmp(a, opts->name) == 0));
    }
    return r;
}

int sim_scenario_args(sim_scenario_t *sc, int argc, char **argv, const sim_cli_option_t *opts, const char *prog,
                      char *err, size_t err_len)
{
    char e[480];
    int i;
    int rc = 0;

    sim_scenario_default(sc);
    for (i = 1; (rc == 0) && (i + 1 < argc); i++) {
        if (is_flag(argv[i], opts)) {
            continue;
        }
        if (strcmp(argv[i], "--scenario") == 0) {
            char path[1024];
            const char *p = (sim_find_scenario(argv[i + 1], path, sizeof(path)) == 0) ? path : argv[i + 1];
            if (sim_scenario_load(sc, p, e, sizeof(e)) != 0) {
                (void)snprintf(err, err_len, "%s: %s", prog, e);
                rc = -1;
            }
        }
        i++;
    }
    for (i = 1; (rc == 0) && (i + 1 < argc); i++) { /* the overrides, in order, after the file */
        if (is_flag(argv[i], opts)) {
            continue;
        }
        int applied = sim_scenario_option(sc, argv[i], argv[i + 1], e, sizeof(e));
        if (applied < 0) {
            (void)snprintf(err, err_len, "%s: %s %s: %s", prog, argv[i], argv[i + 1], e);
            rc = -1;
        } else if (applied > 0) {
            size_t used = strlen(sc->overrides);
            (void)snprintf(sc->overrides + used, sizeof(sc->overrides) - used, "%s%s '%s'", (used > 0U) ? " " : "",
                           argv[i], argv[i + 1]);
        } else {
            /* a program's own option */
        }
        i++;
    }
    return rc;
}

int sim_cli_parse(int argc, char **argv, const sim_cli_option_t *opts, const char *prog, int *first_word)
{
    int rc = 0;
    int i;

    for (i = 1; (rc == 0) && (i < argc); i++) {
        const char *a = argv[i];
        const sim_cli_option_t *o = opts;
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            rc = 1;
            break;
        }
        if ((first_word != NULL) && (a[0] != '-')) {
            break; /* the command */
        }
        while ((o->name != NULL) && (strcmp(a, o->name) != 0)) {
            o++;
        }
        if (o->name == NULL) {
            const char *names[32];
            size_t n = 0U;
            const char *near;
            for (const sim_cli_option_t *c = opts; (c->name != NULL) && (n < 32U); c++) {
                names[n++] = c->name;
            }
            near = sim_closest(a, names, n);
            if (near != NULL) {
                (void)fprintf(stderr, "%s: unknown option %s; did you mean %s? (--help)\n", prog, a, near);
            } else {
                (void)fprintf(stderr, "%s: unknown option %s (--help)\n", prog, a);
            }
            rc = 2;
        } else if (o->flag != NULL) {
            *o->flag = true;
        } else if (i + 1 >= argc) {
            (void)fprintf(stderr, "%s: %s needs a value (--help)\n", prog, a);
            rc = 2;
        } else {
            i++;
            if (o->value != NULL) {
                *o->value = argv[i];
            }
        }
    }
    if (first_word != NULL) {
        *first_word = i;
    }
    return rc;
}

void sim_event_label(const sim_event_t *e, char *buf, size_t n)
{
    static const char *const SENSOR_WORDS[5] = {"gyro", "accel", "mag", "sun", "tach"};
    static const char *const AXIS_WORDS[3] = {"x", "y", "z"};
    const char *axis = (e->axis < 3U) ? AXIS_WORDS[e->axis] : "?";
    char a[3][32];

    /* the numbers as the parser reads them back to the same doubles (put_double, file_value) */
    switch (e->kind) {
    case SIM_EV_TARGET:
        put_double(a[0], sizeof(a[0]), file_value(e->target_rad.roll_rad, DEG));
        put_double(a[1], sizeof(a[1]), file_value(e->target_rad.pitch_rad, DEG));
        put_double(a[2], sizeof(a[2]), file_value(e->target_rad.yaw_rad, DEG));
        (void)snprintf(buf, n, "target %s %s %s", a[0], a[1], a[2]);
        break;
    case SIM_EV_MODE: (void)snprintf(buf, n, "mode %s", adcs_mode_name(e->mode)); break;
    case SIM_EV_ESTIMATOR: (void)snprintf(buf, n, "estimator %s", adcs_estimator_name(e->estimator)); break;
    case SIM_EV_SLEW:
        put_double(a[0], sizeof(a[0]), file_value(e->slew_radps, DEG));
        (void)snprintf(buf, n, "slew_rate %s", a[0]);
        break;
    case SIM_EV_BALANCE: (void)snprintf(buf, n, "balance"); break;
    case SIM_EV_MASSES:
        put_double(a[0], sizeof(a[0]), e->masses_mm.v[0]);
        put_double(a[1], sizeof(a[1]), e->masses_mm.v[1]);
        put_double(a[2], sizeof(a[2]), e->masses_mm.v[2]);
        (void)snprintf(buf, n, "masses %s %s %s", a[0], a[1], a[2]);
        break;
    case SIM_EV_FAULT:
    default: {
        const char *f = ((unsigned)e->fault < 11U) ? FAULTS[e->fault] : "?";
        put_double(a[0], sizeof(a[0]), e->duration_s);
        if (e->fault == SIM_FAULT_GYRO_STUCK) {
            (void)snprintf(buf, n, "fault %s %s %s", f, axis, a[0]);
        } else if (e->fault == SIM_FAULT_WHEEL_FAIL) {
            (void)snprintf(buf, n, "fault %s %s", f, axis);
        } else if ((e->fault == SIM_FAULT_STAMP_GLITCH) || (e->fault == SIM_FAULT_STAMP_OFFSET)) {
            (void)snprintf(buf, n, "fault %s %s %s", f, (e->axis < 5U) ? SENSOR_WORDS[e->axis] : "?", a[0]);
        } else if (e->fault == SIM_FAULT_MAG_BIAS_JUMP) {
            put_double(a[0], sizeof(a[0]), e->vec.v[0]);
            put_double(a[1], sizeof(a[1]), e->vec.v[1]);
            put_double(a[2], sizeof(a[2]), e->vec.v[2]);
            (void)snprintf(buf, n, "fault %s %s %s %s", f, a[0], a[1], a[2]);
        } else {
            (void)snprintf(buf, n, "fault %s %s", f, a[0]); /* the outages, clock_jump */
        }
        break;
    }
    }
}

/** The edit (Levenshtein) distance of two words of at most 63 characters (SIZE_MAX beyond). */
static size_t edit_distance(const char *a, const char *b)
{
    /* Levenshtein over at most 63 characters of each (longer words are never "near") */
    size_t row[64];
    size_t la = strlen(a);
    size_t lb = strlen(b);
    size_t i;
    size_t j;

    if ((la > 63U) || (lb > 63U)) {
        return SIZE_MAX;
    }
    for (j = 0U; j <= lb; j++) {
        row[j] = j;
    }
    for (i = 1U; i <= la; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (j = 1U; j <= lb; j++) {
            size_t up = row[j];
            size_t best = diag + ((a[i - 1U] == b[j - 1U]) ? 0U : 1U);
            best = (up + 1U < best) ? (up + 1U) : best;
            best = (row[j - 1U] + 1U < best) ? (row[j - 1U] + 1U) : best;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/** Whether candidate, at edit distance `distance` from word, is near enough to suggest. */
static bool is_near(const char *word, const char *candidate, size_t distance)
{
    size_t lw = strlen(word);
    size_t lc = strlen(candidate);
    size_t longer = (lw > lc) ? lw : lc;

    /* a typo or two: within a third of the longer word, and never the whole of a short one */
    return (distance > 0U) && (distance <= 3U) && ((3U * distance) <= longer);
}

const char *sim_closest(const char *word, const char *const *words, size_t n)
{
    const char *near = NULL;
    size_t best = SIZE_MAX;

    for (size_t i = 0U; i < n; i++) {
        size_t d = edit_distance(word, words[i]);
        if (d < best) {
            best = d;
            near = words[i];
        }
    }
    return ((near != NULL) && is_near(word, near, best)) ? near : NULL;
}

/** A double as the files write it: the fewest significant digits (15 to 17) that read back to x exactly. */
static void put_double(char *buf, size_t n, double x)
{
    for (int digits = 15; digits <= 17; digits++) {
        (void)snprintf(buf, n, "%.*g", digits, x);
        if (strtod(buf, NULL) == x) {
            break;
        }
    }
}

/** The value in the file's unit that the parser stores as exactly v (x * scale, or 1 / x for scale < 0):
 *  v / scale, or the double next to it that gives v back (within four steps); v / scale when none does. */
static double file_value(double v, double scale)
{
    double x0 = (scale < 0.0) ? (1.0 / v) : (v / scale);
    double x = x0;
    double up = x0;
    double down = x0;

    for (int i = 0; i < 4; i++) {
        if (((scale < 0.0) ? (1.0 / x) : (x * scale)) == v) {
            return x;
        }
        up = nextafter(up, HUGE_VAL);
        down = nextafter(down, -HUGE_VAL);
        x = (((scale < 0.0) ? (1.0 / up) : (up * scale)) == v) ? up : down;
    }
    return (((scale < 0.0) ? (1.0 / x) : (x * scale)) == v) ? x : x0;
}

/** Key k's value in sc, in the file's unit and spelling. */
static void key_value(const scn_key_t *k, const sim_scenario_t *sc, char *buf, size_t n)
{
    const unsigned char *base = (const unsigned char *)sc;
    const void *field = base + k->offset;
    char part[9][32];
    size_t i;

    buf[0] = '\0';
    switch (k->kind) {
    case K_DOUBLE: {
        double v = *(const double *)field;
        put_double(buf, n, file_value(v, k->scale));
        break;
    }
    case K_VEC3:
    case K_EULER: {
        double v[3];
        if (k->kind == K_VEC3) {
            const adcs_vec3_t *x = field;
            v[0] = x->v[0];
            v[1] = x->v[1];
            v[2] = x->v[2];
        } else {
            const adcs_euler321_t *e = field;
            v[0] = e->roll_rad;
            v[1] = e->pitch_rad;
            v[2] = e->yaw_rad;
        }
        for (i = 0U; i < 3U; i++) {
            put_double(part[i], sizeof(part[i]), file_value(v[i], k->scale));
        }
        (void)snprintf(buf, n, "%s %s %s", part[0], part[1], part[2]);
        break;
    }
    case K_MAT3: {
        const adcs_mat3_t *m = field;
        for (i = 0U; i < 9U; i++) {
            put_double(part[i], sizeof(part[i]), m->m[i / 3U][i % 3U]);
        }
        (void)snprintf(buf, n, "%s %s %s  %s %s %s  %s %s %s", part[0], part[1], part[2], part[3], part[4], part[5],
                       part[6], part[7], part[8]);
        break;
    }
    case K_BOOL: (void)snprintf(buf, n, "%s", *(const bool *)field ? "on" : "off"); break;
    case K_U64: (void)snprintf(buf, n, "%llu", (unsigned long long)*(const uint64_t *)field); break;
    case K_U32: (void)snprintf(buf, n, "%u", (unsigned)*(const uint32_t *)field); break;
    case K_ESTIMATOR: (void)snprintf(buf, n, "%s", adcs_estimator_name(*(const adcs_estimator_t *)field)); break;
    case K_REPORT:
        (void)snprintf(buf, n, "%s", (*(const sim_report_t *)field == SIM_REPORT_BIAS_TABLE) ? "bias_table" : "none");
        break;
    case K_UTC:
        (void)snprintf(buf, n, "%04d-%02d-%02dT%02d:%02d:%02.0f", sc->start_utc.year, sc->start_utc.month,
                       sc->start_utc.day, sc->start_utc.hour, sc->start_utc.minute, sc->start_utc.second);
        break;
    case K_NAME: (void)snprintf(buf, n, "%s", sc->name); break;
    case K_PRESET:
        (void)snprintf(buf, n, "%s",
                       (strcmp(k->key, "imu") == 0)            ? sc->sensors.imu_name
                       : (strcmp(k->key, "magnetometer") == 0) ? sc->sensors.mag_name
                                                               : sc->sensors.sun_name);
        break;
    case K_SETTING:
    default:
        break; /* a setting is the keys it sets */
    }
}

/** Key k's range in the file's unit ("" when it has none to state). */
static void key_range(const scn_key_t *k, char *buf, size_t n)
{
    buf[0] = '\0';
    if ((k->kind == K_DOUBLE) || (k->kind == K_VEC3) || (k->kind == K_EULER) || (k->kind == K_MAT3) ||
        (k->kind == K_U32)) {
        (void)snprintf(buf, n, "%g .. %g%s", k->lo, k->hi,
                       ((k->kind == K_VEC3) || (k->kind == K_EULER) || (k->kind == K_MAT3)) ? " each" : "");
    }
}

void sim_scenario_print(FILE *f, const sim_scenario_t *sc)
{
    char value[512];
    size_t i;

    (void)fprintf(f, "# the configuration in effect (adcs-sim --print-config): a scenario file that loads to it\n");
    /* the sensor presets first: the keys after them set what a preset sets, as it is now */
    for (i = 0U; i < N_KEYS; i++) {
        if (KEYS[i].kind == K_PRESET) {
            key_value(&KEYS[i], sc, value, sizeof(value));
            (void)fprintf(f, "%s = %s\n", KEYS[i].key, value);
        }
    }
    for (i = 0U; i < N_KEYS; i++) {
        if ((KEYS[i].kind != K_PRESET) && (KEYS[i].kind != K_SETTING)) {
            key_value(&KEYS[i], sc, value, sizeof(value));
            (void)fprintf(f, "%s = %s\n", KEYS[i].key, value);
        }
    }
    for (i = 0U; i < sc->n_events; i++) {
        char label[128];
        sim_event_label(&sc->events[i], label, sizeof(label));
        put_double(value, sizeof(value), sc->events[i].t_s);
        (void)fprintf(f, "event = %s %s\n", value, label);
    }
}

void sim_scenario_keys_markdown(FILE *f)
{
    sim_scenario_t d;
    char value[512];
    char range[96];
    size_t i;

    sim_scenario_default(&d);
    (void)fprintf(f, "| key | what | default | range |\n|---|---|---|---|\n");
    for (i = 0U; i < N_KEYS; i++) {
        key_value(&KEYS[i], &d, value, sizeof(value));
        key_range(&KEYS[i], range, sizeof(range));
        (void)fprintf(f, "| `%s` | ", KEYS[i].key);
        for (const char *c = KEYS[i].help; *c != '\0'; c++) {
            (void)fputs((*c == '|') ? "\\|" : (char[2]){*c, '\0'}, f); /* a | inside a cell */
        }
        (void)fprintf(f, " | %s%s%s | %s |\n", (value[0] != '\0') ? "`" : "", (value[0] != '\0') ? value : "—",
                      (value[0] != '\0') ? "`" : "", (range[0] != '\0') ? range : "");
    }
}

/** Whether path names a regular file that can be read. */
static bool readable_file(const char *path)
{
    struct stat st;

    return (stat(path, &st) == 0) && S_ISREG(st.st_mode) && (access(path, R_OK) == 0);
}

int sim_find_scenario(const char *name, char *path, size_t n)
{
    char exe[768];
    const char *dirs[3] = {NULL, NULL, "sim/scenarios"};
    ssize_t len;
    int rc = -1;

    if (readable_file(name) || (strchr(name, '/') != NULL)) {
        return -1; /* a path: as given */
    }
#ifdef ADCS_SIM_SCENARIOS
    dirs[1] = ADCS_SIM_SCENARIOS; /* the source tree's, for the programs of a build tree */
#endif
    /* first an installed program's own: PREFIX/bin/PROG -> PREFIX/share/adcs/scenarios */
    len = readlink("/proc/self/exe", exe, sizeof(exe) - 1U);
    if ((len > 0) && ((size_t)len < (sizeof(exe) - 32U))) {
        char *slash;
        exe[len] = '\0';
        slash = strrchr(exe, '/');
        if (slash != NULL) {
            (void)strcpy(slash, "/../share/adcs/scenarios");
            dirs[0] = exe;
        }
    }
    for (size_t i = 0U; (rc != 0) && (i < 3U); i++) {
        if (dirs[i] == NULL) {
            continue;
        }
        for (int with_ext = 0; (rc != 0) && (with_ext < 2); with_ext++) {
            int w = snprintf(path, n, "%s/%s%s", dirs[i], name, (with_ext != 0) ? ".scn" : "");
            if ((w > 0) && ((size_t)w < n) && readable_file(path)) {
                rc = 0;
            }
        }
    }
    return rc;
}

int sim_make_dirs(const char *path)
{
    char p[1024];
    size_t len = strlen(path);
    int rc = 0;

    if ((len == 0U) || (len >= sizeof(p))) {
        errno = ENAMETOOLONG;
        return -1;
    }
    (void)strcpy(p, path);
    for (size_t i = 1U; (rc == 0) && (i <= len); i++) {
        if ((p[i] == '/') || (p[i] == '\0')) {
            char c = p[i];
            p[i] = '\0';
            if ((mkdir(p, 0777) != 0) && (errno != EEXIST)) {
                rc = -1;
            } else {
                struct stat st;
                if ((stat(p, &st) != 0) || !S_ISDIR(st.st_mode)) {
                    errno = ENOTDIR;
                    rc = -1;
                }
            }
            p[i] = c;
        }
    }
    return rc;
}
