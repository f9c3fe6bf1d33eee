/**
 * @file sim_sensors.c
 * @brief The simulated sensors (see sim_sensors.h).
 */
#include "sim_sensors.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (ADCS_PI / 180.0)
#define G0 9.80665                  /* [m/s^2] 1 g, for the datasheets' mg and ug */
#define EARTH_RATE_RADPS 7.292115e-5 /* [rad/s] Earth's rotation rate (IERS) */
#define N_GM 9U                     /* bias-instability processes per axis */
/* each of the N_GM processes' sigma per unit of bias instability B: nine Gauss-Markov processes
 * with correlation times 10^(k/2) s, k = 0..8, of equal variance, have an Allan deviation within
 * 3% of 1.092 sigma from 10 s to 3000 s; the floor of a flicker noise of instability B is
 * 0.664 B (IEEE Std 952), so sigma = 0.664 / 1.092 B */
#define GM_SIGMA_PER_B (0.664 / 1.092)

/* The presets: what each datasheet gives (sources in sim/README.md, "Sensor presets"). A preset sets
 * every field of its sensor that it names; the ideal rows are the defaults, sampled at the control
 * instants (bus false) with a per-sample noise instead of a density. */
typedef struct {
    const char *name;
    bool bus;
    double odr_hz, dlpf_hz, density, noise, lsb, range, turn_on, scale, cross, instab; /* the gyro, SI */
    double a_odr_hz, a_dlpf_hz, a_density, a_noise, a_lsb, a_range, a_turn_on, a_scale, a_cross; /* accelerometer */
} imu_preset_t;

static const imu_preset_t IMU_PRESETS[] = {
    /* ideal: 100 Hz, 1e-4 rad/s per sample, 1e-5 rad/s steps, +-8.7 rad/s; accelerometer 100 Hz, 0.01 m/s^2 */
    {"ideal", false, 100.0, 0.0, 0.0, 1e-4, 1.0e-5, 8.7, 0.0, 0.0, 0.0, 0.0,
     100.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0},
    /* MPU-6050: +-250 deg/s, 131 LSB/(deg/s), 0.005 deg/s/rtHz, DLPF_CFG 2 (98 / 94 Hz), 1 kHz; ZRO +-20 deg/s,
     * scale +-3 %, cross-axis +-2 %; bias instability not in the datasheet: 10 deg/h chosen (consumer MEMS);
     * accelerometer +-2 g, 16384 LSB/g, 400 ug/rtHz, zero-g +-80 mg (z; x, y +-50 mg), +-3 %, +-2 % */
    {"mpu6050", true, 1000.0, 98.0, 0.005 * DEG, 0.0, DEG / 131.0, 250.0 * DEG, 20.0 * DEG, 0.03, 0.02,
     10.0 * DEG / 3600.0, 1000.0, 94.0, 400e-6 * G0, 0.0, G0 / 16384.0, 2.0 * G0, 0.080 * G0, 0.03, 0.02},
    /* ICM-20948: +-250 deg/s, 131 LSB/(deg/s), 0.015 deg/s/rtHz, 1125 Hz, filter 120 Hz; ZRO +-5 deg/s, +-1.5 %,
     * +-2 %; bias instability chosen 10 deg/h; accelerometer +-2 g, 230 ug/rtHz, +-25 mg, +-1.5 %, +-2 % */
    {"icm20948", true, 1125.0, 120.0, 0.015 * DEG, 0.0, DEG / 131.0, 250.0 * DEG, 5.0 * DEG, 0.015, 0.02,
     10.0 * DEG / 3600.0, 1125.0, 111.0, 230e-6 * G0, 0.0, G0 / 16384.0, 2.0 * G0, 0.025 * G0, 0.015, 0.02},
    /* BMI088: +-250 deg/s, 131.2 LSB/(deg/s), 0.014 deg/s/rtHz, 1 kHz, 116 Hz; offset +-1 deg/s, bias stability
     * 2 deg/h, +-1 %, +-1 %; accelerometer +-3 g, 10920 LSB/g, 175 ug/rtHz, +-20 mg, +-1 %, +-1 % */
    {"bmi088", true, 1000.0, 116.0, 0.014 * DEG, 0.0, DEG / 131.2, 250.0 * DEG, 1.0 * DEG, 0.01, 0.01,
     2.0 * DEG / 3600.0, 1600.0, 145.0, 175e-6 * G0, 0.0, G0 / 10920.0, 3.0 * G0, 0.020 * G0, 0.01, 0.01},
    /* ADIS16470: +-2000 deg/s, 32-bit output (0.1 deg/s / 2^16 LSB), 0.008 deg/s/rtHz (ARW 0.34 deg/rt-h),
     * in-run bias stability 8 deg/h, 2 kHz, 550 Hz; bias repeatability +-0.2 deg/s, +-0.3 %, axis misalignment
     * +-0.05 deg; accelerometer +-40 g, VRW 0.037 m/s/rt-h (density sqrt(2) VRW), +-14 mg, +-0.3 %, +-0.05 deg */
    {"adis16470", true, 2000.0, 550.0, 0.008 * DEG, 0.0, 0.1 * DEG / 65536.0, 2000.0 * DEG, 0.2 * DEG, 0.003,
     0.05 * DEG, 8.0 * DEG / 3600.0, 2000.0, 550.0, 0.037 * 1.41421356 / 60.0, 0.0, 1.25e-3 * G0 / 65536.0,
     40.0 * G0, 0.014 * G0, 0.003, 0.05 * DEG},
};

typedef struct {
    const char *name;
    bool bus;
    double odr_hz, noise_nT, lsb_nT, range_nT, turn_on_nT, scale, cross;
} mag_preset_t;

static const mag_preset_t MAG_PRESETS[] = {
    {"ideal", false, 10.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0}, /* 10 Hz, 100 nT */
    /* HMC5883L: gain 1370 LSB/G (+-0.88 G, 0.73 mG/LSB), noise floor 2 mG, 75 Hz, cross-axis 0.2 % FS */
    {"hmc5883l", true, 75.0, 200.0, 73.0, 88000.0, 0.0, 0.0, 0.002},
    /* LIS3MDL: +-4 G, 6842 LSB/G, RMS noise 3.2 mG (x, y; z 4.1), 80 Hz, zero-gauss level +-1 G */
    {"lis3mdl", true, 80.0, 320.0, 100000.0 / 6842.0, 400000.0, 100000.0, 0.0, 0.0},
    /* RM3100 at cycle count 200: 13 nT resolution, 15 nT noise, +-800 uT, 100 Hz (the three axes in turn) */
    {"rm3100", true, 100.0, 15.0, 13.0, 800000.0, 0.0, 0.0, 0.0},
};

typedef struct {
    const char *name;
    bool bus;
    double rate_hz, noise_rad, fov_rad;
} sun_preset_t;

static const sun_preset_t SUN_PRESETS[] = {
    {"ideal", false, 10.0, 0.002, 80.0 * ADCS_PI / 180.0}, /* 10 Hz, 0.002 rad per axis, +-80 deg */
    {"fine", true, 10.0, 0.1 * DEG, 60.0 * DEG},           /* a fine analog sensor: 0.1 deg (1 sigma), +-60 deg */
    {"coarse", true, 10.0, 1.0 * DEG, 80.0 * DEG},         /* a coarse one (photodiodes): 1 deg (1 sigma), +-80 deg */
};

#define N_OF(a) (sizeof(a) / sizeof((a)[0]))

static void apply_imu(sim_sensor_params_t *p, const imu_preset_t *m)
{
    p->imu_bus = m->bus;
    p->gyro_rate_hz = m->odr_hz;
    p->gyro_dlpf_hz = m->dlpf_hz;
    p->gyro_noise_density_radps_rthz = m->density;
    p->gyro_noise_radps = m->noise;
    p->gyro_lsb_radps = m->lsb;
    p->gyro_range_radps = m->range;
    p->gyro_turn_on_bias_radps = m->turn_on;
    p->gyro_scale_error = m->scale;
    p->gyro_cross_axis = m->cross;
    p->gyro_bias_instability_radps = m->instab;
    p->accel_rate_hz = m->a_odr_hz;
    p->accel_dlpf_hz = m->a_dlpf_hz;
    p->accel_noise_density_mps2_rthz = m->a_density;
    p->accel_noise_mps2 = m->a_noise;
    p->accel_lsb_mps2 = m->a_lsb;
    p->accel_range_mps2 = m->a_range;
    p->accel_turn_on_bias_mps2 = m->a_turn_on;
    p->accel_scale_error = m->a_scale;
    p->accel_cross_axis = m->a_cross;
    (void)snprintf(p->imu_name, sizeof(p->imu_name), "%s", m->name);
}

static void apply_mag(sim_sensor_params_t *p, const mag_preset_t *m)
{
    p->mag_bus = m->bus;
    p->mag_rate_hz = m->odr_hz;
    p->mag_noise_nT = m->noise_nT;
    p->mag_lsb_nT = m->lsb_nT;
    p->mag_range_nT = m->range_nT;
    p->mag_turn_on_bias_nT = m->turn_on_nT;
    p->mag_scale_error = m->scale;
    p->mag_cross_axis = m->cross;
    (void)snprintf(p->mag_name, sizeof(p->mag_name), "%s", m->name);
}

static void apply_sun(sim_sensor_params_t *p, const sun_preset_t *m)
{
    p->sun_bus = m->bus;
    p->sun_rate_hz = m->rate_hz;
    p->sun_noise_rad = m->noise_rad;
    p->sun_fov_rad = m->fov_rad;
    (void)snprintf(p->sun_name, sizeof(p->sun_name), "%s", m->name);
}

int sim_sensor_preset(sim_sensor_params_t *p, const char *kind, const char *name)
{
    size_t i;
    int rc = -1;

    if (strcmp(kind, "imu") == 0) {
        for (i = 0U; i < N_OF(IMU_PRESETS); i++) {
            if (strcmp(name, IMU_PRESETS[i].name) == 0) {
                apply_imu(p, &IMU_PRESETS[i]);
                rc = 0;
            }
        }
    } else if (strcmp(kind, "magnetometer") == 0) {
        for (i = 0U; i < N_OF(MAG_PRESETS); i++) {
            if (strcmp(name, MAG_PRESETS[i].name) == 0) {
                apply_mag(p, &MAG_PRESETS[i]);
                rc = 0;
            }
        }
    } else if (strcmp(kind, "sun_sensor") == 0) {
        for (i = 0U; i < N_OF(SUN_PRESETS); i++) {
            if (strcmp(name, SUN_PRESETS[i].name) == 0) {
                apply_sun(p, &SUN_PRESETS[i]);
                rc = 0;
            }
        }
    } else {
        rc = -1;
    }
    return rc;
}

void sim_sensor_params_default(sim_sensor_params_t *p)
{
    (void)memset(p, 0, sizeof(*p));
    apply_imu(p, &IMU_PRESETS[0]);
    apply_mag(p, &MAG_PRESETS[0]);
    apply_sun(p, &SUN_PRESETS[0]);
    p->gyro_bias_rw_radps_rts = 0.0;
    p->accel_lever_B_m = adcs_vec3(0.0, 0.0, 0.0);
    p->mag_soft_iron = adcs_mat3_identity();
    p->tach_rate_hz = 10.0;
    p->tach_quantum_rpm = 1.0;
    p->gyro_misalign = adcs_mat3_identity();
    p->accel_misalign = adcs_mat3_identity();
}

/** One pole of a first-order low-pass filter at f_c for samples at rate_hz (1: no filter). */
static double lowpass_gain(double f_c_hz, double rate_hz)
{
    return (f_c_hz > 0.0) ? (1.0 - exp(-2.0 * ADCS_PI * f_c_hz / rate_hz)) : 1.0;
}

/** The white noise per sample: from the density at the sample rate (Nyquist band), else the per-sample sigma. */
static double white_sigma(double density, double rate_hz, double per_sample)
{
    return (density > 0.0) ? (density * sqrt(0.5 * rate_hz)) : per_sample;
}

int sim_sensors_init(sim_sensors_t *s, const sim_sensor_params_t *p, adcs_geodetic_t site, double t0_j2000_s,
                     uint64_t seed)
{
    double year = 0.0;

    (void)memset(s, 0, sizeof(*s));
    s->p = *p;
    s->site = site;
    s->cos_fov = cos(p->sun_fov_rad);
    s->sun_t0_s = -10.0; /* nothing cached */
    s->t0_j2000_s = t0_j2000_s;
    sim_rng_seed(&s->rng, seed);
    if (p->imu_bus) {
        double sigma = GM_SIGMA_PER_B * p->gyro_bias_instability_radps;
        size_t i;
        size_t k;
        s->gyro_lp_gain = lowpass_gain(p->gyro_dlpf_hz, p->gyro_rate_hz);
        s->accel_lp_gain = lowpass_gain(p->accel_dlpf_hz, p->accel_rate_hz);
        s->gyro_sigma = white_sigma(p->gyro_noise_density_radps_rthz, p->gyro_rate_hz, p->gyro_noise_radps);
        s->accel_sigma = white_sigma(p->accel_noise_density_mps2_rthz, p->accel_rate_hz, p->accel_noise_mps2);
        for (k = 0U; (sigma > 0.0) && (k < N_GM); k++) { /* the bias-instability processes start stationary */
            for (i = 0U; i < 3U; i++) {
                s->gm_radps[i][k] = sigma * sim_rng_normal(&s->rng);
            }
        }
    }
    if (adcs_time_decimal_year(ADCS_JD_J2000 + (t0_j2000_s / 86400.0), &year) != ADCS_OK) {
        return -1;
    }
    if (adcs_igrf_geodetic_at(year, site, &s->mag_N_nT) != ADCS_OK) {
        return -1;
    }
    return 0;
}

static adcs_vec3_t noise3(sim_rng_t *rng, double sigma)
{
    return adcs_vec3(sigma * sim_rng_normal(rng), sigma * sim_rng_normal(rng), sigma * sim_rng_normal(rng));
}

static double quant(double x, double lsb)
{
    return (lsb > 0.0) ? (lsb * round(x / lsb)) : x;
}

/** Is sensor k due at t? Advances its schedule. */
static bool due(sim_sensors_t *s, size_t k, double rate_hz, double t)
{
    bool d = false;
    if ((rate_hz > 0.0) && (t >= (s->next_s[k] - 1e-9))) {
        d = true;
        s->next_s[k] = s->next_s[k] + (1.0 / rate_hz);
        if (s->next_s[k] <= t) { /* a slower caller: resynchronise */
            s->next_s[k] = t + (1.0 / rate_hz);
        }
    }
    return d;
}

/** One Sun-sensor sample at plant time t into the held samples. */
static void sun_sample(sim_sensors_t *s, const adcs_mat3_t *A_BN, double t, double t_j2000)
{
    const sim_sensor_params_t *p = &s->p;
    adcs_input_t *l = &s->last;
    adcs_vec3_t u;
    adcs_vec3_t u_N;
    double f;
    bool ok;
    if (!(t < (s->sun_t0_s + 1.0)) || !(t >= s->sun_t0_s)) {
        /* the Sun at the site at t and t + 1 s; in between it is interpolated (it moves
         * 0.004 deg/s: the chord's error is below 1e-9 rad) */
        s->sun_t0_s = t;
        s->sun_ok = (adcs_sun_site(ADCS_JD_J2000 + (t_j2000 / 86400.0), s->site, &s->sun[0]) == ADCS_OK) &&
                    (adcs_sun_site(ADCS_JD_J2000 + ((t_j2000 + 1.0) / 86400.0), s->site, &s->sun[1]) == ADCS_OK);
    }
    f = t - s->sun_t0_s;
    u_N = adcs_vec3_add(adcs_vec3_scale(s->sun[0].u_NED, 1.0 - f), adcs_vec3_scale(s->sun[1].u_NED, f));
    u_N = adcs_vec3_scale(u_N, 1.0 / adcs_vec3_norm(u_N));
    u = adcs_mat3_mul_vec(*A_BN, u_N);
    ok = s->sun_ok && (u_N.v[2] < 0.0) && (-u.v[2] >= s->cos_fov); /* above the horizon, within the fov */
    u = adcs_vec3_add(u, noise3(&s->rng, p->sun_noise_rad));
    l->sun_B = adcs_vec3_scale(u, 1.0 / adcs_vec3_norm(u));
    l->sun_t_s = t_j2000;
    l->sun_valid = ok;
}

/** Earth's rotation in body components at the site: A_BN (Omega cos(lat), 0, -Omega sin(lat)) (N is NED). */
static adcs_vec3_t earth_rate_B(const sim_sensors_t *s, const adcs_mat3_t *A)
{
    return adcs_mat3_mul_vec(*A, adcs_vec3(EARTH_RATE_RADPS * cos(s->site.lat_rad), 0.0,
                                           -EARTH_RATE_RADPS * sin(s->site.lat_rad)));
}

/** Quantise to lsb and saturate at range, per component (0: neither). */
static adcs_vec3_t digitise(adcs_vec3_t x, double lsb, double range)
{
    size_t i;

    for (i = 0U; i < 3U; i++) {
        x.v[i] = quant(x.v[i], lsb);
        if (range > 0.0) {
            x.v[i] = fmax(-range, fmin(range, x.v[i]));
        }
    }
    return x;
}

/** The bias-instability processes, advanced by dt (none for dt = 0); their sum per axis [rad/s]. */
static adcs_vec3_t flicker_step(sim_sensors_t *s, double dt)
{
    adcs_vec3_t b = adcs_vec3(0.0, 0.0, 0.0);
    double sigma = GM_SIGMA_PER_B * s->p.gyro_bias_instability_radps;
    size_t i;
    size_t k;

    if ((sigma > 0.0) && (dt > 0.0)) {
        if (dt != s->gm_dt_s) { /* exact discretisation of each Gauss-Markov process over dt */
            for (k = 0U; k < N_GM; k++) {
                s->gm_phi[k] = exp(-dt / pow(10.0, 0.5 * (double)k));
                s->gm_w[k] = sigma * sqrt(1.0 - (s->gm_phi[k] * s->gm_phi[k]));
            }
            s->gm_dt_s = dt;
        }
        for (k = 0U; k < N_GM; k++) {
            for (i = 0U; i < 3U; i++) {
                s->gm_radps[i][k] = (s->gm_phi[k] * s->gm_radps[i][k]) + (s->gm_w[k] * sim_rng_normal(&s->rng));
            }
        }
    }
    for (k = 0U; k < N_GM; k++) {
        for (i = 0U; i < 3U; i++) {
            b.v[i] += s->gm_radps[i][k];
        }
    }
    return b;
}

void sim_sensors_tick(sim_sensors_t *s, const sim_plant_t *plant)
{
    const sim_sensor_params_t *p = &s->p;
    adcs_mat3_t A = adcs_quat_to_dcm(plant->q_BN);
    double t = plant->t_s;
    double dt = s->ticked ? (t - s->tick_prev_s) : 0.0;
    adcs_input_t *l = &s->last;
    size_t i;

    if (p->imu_bus && (p->gyro_rate_hz > 0.0)) {
        adcs_vec3_t e = p->earth_rate ? earth_rate_B(s, &A) : adcs_vec3(0.0, 0.0, 0.0);
        adcs_vec3_t bias_instab;
        if (dt > 0.0) {
            s->gyro_rw_radps = adcs_vec3_add(s->gyro_rw_radps, noise3(&s->rng, p->gyro_bias_rw_radps_rts * sqrt(dt)));
        }
        bias_instab = flicker_step(s, dt);
        while (s->bus_next_s[0] <= (t + 1e-9)) {
            double tau = s->bus_next_s[0];
            double f = (dt > 0.0) ? ((tau - s->tick_prev_s) / dt) : 1.0;
            adcs_vec3_t w = adcs_vec3_add(s->omega_prev,
                                          adcs_vec3_scale(adcs_vec3_sub(plant->omega_BN_B_radps, s->omega_prev), f));
            adcs_vec3_t x = adcs_vec3_add(adcs_mat3_mul_vec(p->gyro_misalign, adcs_vec3_add(w, e)),
                                          adcs_vec3_add(adcs_vec3_add(p->gyro_bias_radps, s->gyro_rw_radps),
                                                        adcs_vec3_add(bias_instab, noise3(&s->rng, s->gyro_sigma))));
            s->gyro_lp = adcs_vec3_add(s->gyro_lp, adcs_vec3_scale(adcs_vec3_sub(x, s->gyro_lp), s->gyro_lp_gain));
            s->gyro_sum = adcs_vec3_add(s->gyro_sum, digitise(s->gyro_lp, p->gyro_lsb_radps, p->gyro_range_radps));
            s->gyro_n++;
            s->gyro_last_s = tau;
            s->bus_next_s[0] = tau + (1.0 / p->gyro_rate_hz);
        }
    }
    if (p->imu_bus && (p->accel_rate_hz > 0.0)) {
        adcs_vec3_t w = plant->omega_BN_B_radps;
        adcs_vec3_t r = p->accel_lever_B_m;
        adcs_vec3_t lever = adcs_vec3_add(adcs_vec3_cross(plant->omega_dot_B_radps2, r),
                                          adcs_vec3_cross(w, adcs_vec3_cross(w, r)));
        adcs_vec3_t f_B = adcs_vec3_sub(lever, adcs_mat3_mul_vec(A, adcs_vec3(0.0, 0.0, SIM_G_MPS2)));
        while (s->bus_next_s[1] <= (t + 1e-9)) {
            adcs_vec3_t x = adcs_vec3_add(adcs_mat3_mul_vec(p->accel_misalign, f_B),
                                          adcs_vec3_add(p->accel_bias_mps2, noise3(&s->rng, s->accel_sigma)));
            s->accel_lp = s->ticked ? adcs_vec3_add(s->accel_lp, adcs_vec3_scale(adcs_vec3_sub(x, s->accel_lp), s->accel_lp_gain))
                                    : x; /* the filter starts settled on gravity */
            l->accel_B_mps2 = digitise(s->accel_lp, p->accel_lsb_mps2, p->accel_range_mps2);
            l->accel_t_s = s->t0_j2000_s + s->bus_next_s[1];
            l->accel_valid = true;
            s->bus_next_s[1] += 1.0 / p->accel_rate_hz;
        }
    }
    if (p->mag_bus && (p->mag_rate_hz > 0.0)) {
        while (s->bus_next_s[2] <= (t + 1e-9)) {
            adcs_vec3_t b = adcs_mat3_mul_vec(p->mag_soft_iron, adcs_mat3_mul_vec(A, s->mag_N_nT));
            adcs_vec3_t amps = adcs_vec3(0.0, 0.0, 0.0);
            for (i = 0U; i < SIM_WHEELS; i++) {
                amps.v[i] = plant->motor_Nm[i] / plant->p.wheel.kt_NmpA; /* the motors' currents */
            }
            b = adcs_vec3_add(b, adcs_mat3_mul_vec(p->wheel_mag_nT_per_A, amps));
            b = adcs_vec3_add(b, adcs_vec3_add(p->mag_bias_nT, noise3(&s->rng, p->mag_noise_nT)));
            l->mag_B_nT = digitise(b, p->mag_lsb_nT, p->mag_range_nT);
            l->mag_t_s = s->t0_j2000_s + s->bus_next_s[2];
            l->mag_valid = true;
            s->bus_next_s[2] += 1.0 / p->mag_rate_hz;
        }
    }
    if (p->sun_bus && (p->sun_rate_hz > 0.0)) {
        while (s->bus_next_s[3] <= (t + 1e-9)) {
            sun_sample(s, &A, s->bus_next_s[3], s->t0_j2000_s + s->bus_next_s[3]);
            s->bus_next_s[3] += 1.0 / p->sun_rate_hz;
        }
    }
    s->omega_prev = plant->omega_BN_B_radps;
    s->tick_prev_s = t;
    s->ticked = true;
}

void sim_sensors_sample(sim_sensors_t *s, const sim_plant_t *plant, adcs_input_t *in)
{
    const sim_sensor_params_t *p = &s->p;
    adcs_mat3_t A = adcs_quat_to_dcm(plant->q_BN);
    double t = plant->t_s;
    double t_j2000 = s->t0_j2000_s + t;
    adcs_input_t *l = &s->last;
    size_t i;

    if (p->imu_bus) {
        if (s->gyro_n > 0U) { /* the driver: the mean of the samples since its last read */
            l->gyro_B_radps = adcs_vec3_scale(s->gyro_sum, 1.0 / (double)s->gyro_n);
            l->gyro_t_s = s->t0_j2000_s + s->gyro_last_s;
            l->gyro_valid = true;
            s->gyro_sum = adcs_vec3(0.0, 0.0, 0.0);
            s->gyro_n = 0U;
        }
    } else if (due(s, 0U, p->gyro_rate_hz, t)) {
        double dt = 1.0 / p->gyro_rate_hz;
        adcs_vec3_t g;
        adcs_vec3_t w = plant->omega_BN_B_radps;
        if (p->earth_rate) {
            w = adcs_vec3_add(w, earth_rate_B(s, &A));
        }
        s->gyro_rw_radps = adcs_vec3_add(s->gyro_rw_radps, noise3(&s->rng, p->gyro_bias_rw_radps_rts * sqrt(dt)));
        g = adcs_vec3_add(adcs_vec3_add(w, p->gyro_bias_radps),
                          adcs_vec3_add(s->gyro_rw_radps, noise3(&s->rng, p->gyro_noise_radps)));
        for (i = 0U; i < 3U; i++) {
            g.v[i] = fmax(-p->gyro_range_radps, fmin(p->gyro_range_radps, quant(g.v[i], p->gyro_lsb_radps)));
        }
        l->gyro_B_radps = g;
        l->gyro_t_s = t_j2000;
        l->gyro_valid = true;
    }
    if (!p->imu_bus && due(s, 1U, p->accel_rate_hz, t)) {
        adcs_vec3_t w = plant->omega_BN_B_radps;
        adcs_vec3_t r = p->accel_lever_B_m;
        adcs_vec3_t a = adcs_vec3_add(adcs_vec3_cross(plant->omega_dot_B_radps2, r),
                                      adcs_vec3_cross(w, adcs_vec3_cross(w, r)));
        adcs_vec3_t g_B = adcs_mat3_mul_vec(A, adcs_vec3(0.0, 0.0, SIM_G_MPS2));
        l->accel_B_mps2 = adcs_vec3_add(adcs_vec3_sub(a, g_B),
                                        adcs_vec3_add(p->accel_bias_mps2, noise3(&s->rng, p->accel_noise_mps2)));
        l->accel_t_s = t_j2000;
        l->accel_valid = true;
    }
    if (!p->mag_bus && due(s, 2U, p->mag_rate_hz, t)) {
        adcs_vec3_t b = adcs_mat3_mul_vec(p->mag_soft_iron, adcs_mat3_mul_vec(A, s->mag_N_nT));
        l->mag_B_nT = adcs_vec3_add(b, adcs_vec3_add(p->mag_bias_nT, noise3(&s->rng, p->mag_noise_nT)));
        l->mag_t_s = t_j2000;
        l->mag_valid = true;
    }
    if (!p->sun_bus && due(s, 3U, p->sun_rate_hz, t)) {
        sun_sample(s, &A, t, t_j2000);
    }
    if (due(s, 4U, p->tach_rate_hz, t)) {
        for (i = 0U; i < SIM_WHEELS; i++) {
            l->wheel_radps[i] =
                quant(plant->wheel_radps[i] / ADCS_RADPS_PER_RPM, p->tach_quantum_rpm) * ADCS_RADPS_PER_RPM;
        }
        l->wheel_t_s = t_j2000;
        l->wheel_valid = true;
    }
    if (t < s->stuck_until_s) {
        l->gyro_B_radps.v[s->stuck_axis] = s->stuck_radps;
    }
    *in = *l;
    /* an outage: the flag down and the old sample held */
    in->gyro_valid = in->gyro_valid && !(t < s->off_until_s[0]);
    in->accel_valid = in->accel_valid && !(t < s->off_until_s[1]);
    in->mag_valid = in->mag_valid && !(t < s->off_until_s[2]);
    in->sun_valid = in->sun_valid && !(t < s->off_until_s[3]);
    in->wheel_valid = in->wheel_valid && !(t < s->off_until_s[4]);
    in->t_s = t_j2000;
    in->has_command = false;
}

void sim_sensors_outage(sim_sensors_t *s, unsigned k, double t_s, double duration_s)
{
    if (k < 5U) {
        s->off_until_s[k] = t_s + duration_s;
    }
}

void sim_sensors_gyro_stuck(sim_sensors_t *s, unsigned axis, double t_s, double duration_s)
{
    if (axis < 3U) {
        s->stuck_axis = axis;
        s->stuck_radps = s->last.gyro_B_radps.v[axis];
        s->stuck_until_s = t_s + duration_s;
    }
}
