/**
 * @file sim_plant.c
 * @brief The simulated table (see sim_plant.h).
 */
#include "sim_plant.h"

#include <math.h>
#include <string.h>

#define NX 13U /* q (4), w (3), W (3), tau_m (3) */

void sim_plant_params_default(sim_plant_params_t *p)
{
    const adcs_mat3_t J = {{{0.6953, 0.0160, -0.0060}, {0.0160, 0.6075, -0.0135}, {-0.0060, -0.0135, 1.1724}}};

    (void)memset(p, 0, sizeof(*p));
    p->J_B_kgm2 = J;
    p->mass_kg = 22.61;
    p->balance_mass_kg = 0.1;
    p->gravity_torque = true;
    p->r_cm0_B_m = adcs_vec3(28e-6, 22e-6, 17e-6);
    p->tilt_limit_rad = 45.0 * ADCS_PI / 180.0;
    p->masses_speed_mmps = 2.0;
    p->masses_travel_mm = 1000.0;
    p->dt_s = 0.01;
    p->wheel.inertia_kgm2 = 7.5e-4;
    p->wheel.kt_NmpA = 30.0 / (ADCS_PI * 420.0); /* 1 / KV: 420 RPM/V, 22.74 mN m/A */
    p->wheel.current_max_A = 40.0;
    p->wheel.bus_V = 22.0;
    p->wheel.resistance_ohm = 0.033;
    p->wheel.viscous_Nm_per_radps = 2e-7;
    p->wheel.coulomb_Nm = 2e-4;
    p->wheel.time_constant_s = 0.02;
    p->wheel.coulomb_smooth_radps = 1.0;
    p->wheel.deadband_gain = 1.0;
    p->wheel.friction_scale[0] = 1.0;
    p->wheel.friction_scale[1] = 1.0;
    p->wheel.friction_scale[2] = 1.0;
}

void sim_plant_params_ideal(sim_plant_params_t *p, adcs_vec3_t r_cm_B_m)
{
    sim_plant_params_default(p);
    p->r_cm0_B_m = r_cm_B_m;
    p->gravity_torque = adcs_vec3_norm(r_cm_B_m) > 0.0;
    p->wheel.viscous_Nm_per_radps = 0.0;
    p->wheel.coulomb_Nm = 0.0;
    p->tilt_limit_rad = ADCS_PI;
}

int sim_plant_init(sim_plant_t *s, const sim_plant_params_t *p, adcs_quat_t q_BN, adcs_vec3_t omega_B_radps,
                   double wheel_radps)
{
    adcs_mat3_t J_body;
    double l[3][3];
    size_t i;

    if ((p->dt_s <= 0.0) || (p->wheel.time_constant_s <= 0.0) || (p->wheel.inertia_kgm2 <= 0.0) ||
        (p->wheel.resistance_ohm <= 0.0) || !(p->wheel.coulomb_smooth_radps > 0.0)) {
        return -1;
    }
    (void)memset(s, 0, sizeof(*s));
    s->p = *p;
    J_body = p->J_B_kgm2; /* without the rotors' spin inertia, which W's equations carry */
    for (i = 0U; i < SIM_WHEELS; i++) {
        J_body.m[i][i] -= p->wheel.inertia_kgm2;
    }
    if ((adcs_matn_cholesky(&J_body.m[0][0], 3U, &l[0][0]) != ADCS_OK) ||
        (adcs_mat3_inverse(J_body, &s->J_inv) != ADCS_OK)) { /* positive definite, and invertible */
        return -1;
    }
    if (adcs_quat_normalise(q_BN, &s->q_BN) != ADCS_OK) {
        return -1;
    }
    s->omega_BN_B_radps = (p->rest_s > 0.0) ? adcs_vec3(0.0, 0.0, 0.0) : omega_B_radps; /* resting: still */
    s->inv_inertia = 1.0 / p->wheel.inertia_kgm2;
    s->inv_time_constant = 1.0 / p->wheel.time_constant_s;
    s->inv_resistance = 1.0 / p->wheel.resistance_ohm;
    for (i = 0U; i < SIM_WHEELS; i++) {
        s->wheel_radps[i] = wheel_radps;
    }
    return 0;
}

adcs_vec3_t sim_plant_r_cm_B_m(const sim_plant_t *s)
{
    return adcs_vec3_add(s->p.r_cm0_B_m, adcs_vec3_scale(s->balance_B_m, s->p.balance_mass_kg / s->p.mass_kg));
}

void sim_plant_move_balance(sim_plant_t *s, adcs_vec3_t d_mm)
{
    s->balance_B_m = adcs_vec3_add(s->balance_B_m, adcs_vec3_scale(d_mm, 1e-3));
    s->balance_target_B_m = s->balance_B_m;
}

void sim_plant_drive_masses(sim_plant_t *s, adcs_vec3_t target_mm)
{
    double travel_m = 1e-3 * s->p.masses_travel_mm;
    size_t i;

    for (i = 0U; i < 3U; i++) {
        s->balance_target_B_m.v[i] = fmax(-travel_m, fmin(travel_m, 1e-3 * target_mm.v[i]));
    }
}

/** The motorised masses' motion over dt [s]: toward their target at their speed. */
static void masses_step(sim_plant_t *s, double dt)
{
    double step_m = 1e-3 * s->p.masses_speed_mmps * dt;
    size_t i;

    for (i = 0U; i < 3U; i++) {
        double d = s->balance_target_B_m.v[i] - s->balance_B_m.v[i];
        s->balance_B_m.v[i] += fmax(-step_m, fmin(step_m, d));
    }
}

static adcs_vec3_t h_wheels(const sim_plant_t *s, const double *W)
{
    return adcs_vec3_scale(adcs_vec3(W[0], W[1], W[2]), s->p.wheel.inertia_kgm2);
}

adcs_vec3_t sim_plant_h_w_B_Nms(const sim_plant_t *s)
{
    return h_wheels(s, s->wheel_radps);
}

adcs_vec3_t sim_plant_down_B(const sim_plant_t *s)
{
    return adcs_mat3_mul_vec(adcs_quat_to_dcm(s->q_BN), adcs_vec3(0.0, 0.0, 1.0));
}

adcs_vec3_t sim_plant_H_N_Nms(const sim_plant_t *s)
{
    adcs_vec3_t H_B = adcs_vec3_add(adcs_mat3_mul_vec(s->p.J_B_kgm2, s->omega_BN_B_radps), h_wheels(s, s->wheel_radps));
    return adcs_mat3_mul_vec(adcs_mat3_transpose(adcs_quat_to_dcm(s->q_BN)), H_B);
}

double sim_plant_tilt_rad(const sim_plant_t *s)
{
    double c = adcs_quat_to_dcm(s->q_BN).m[2][2];
    return acos(fmax(-1.0, fmin(1.0, c)));
}

static double clamp(double x, double lim)
{
    return (x > lim) ? lim : ((x < -lim) ? -lim : x);
}

/** The motor's torque limit in the direction of the command at rotor speed W. */
static double motor_limit(const sim_plant_t *s, double cmd, double W)
{
    const sim_wheel_params_t *w = &s->p.wheel;
    double lim = w->kt_NmpA * w->current_max_A;
    if ((cmd * W) > 0.0) { /* driving the wheel faster: the back-EMF limits the current */
        double i_emf = (w->bus_V - (w->kt_NmpA * fabs(W))) * s->inv_resistance;
        lim = fmin(lim, w->kt_NmpA * fmax(0.0, i_emf));
    }
    return lim;
}

/** y = M x for a 3x3 matrix. */
static void mv(const adcs_mat3_t *M, const double *x, double *y)
{
    size_t i;
    for (i = 0U; i < 3U; i++) {
        y[i] = (M->m[i][0] * x[0]) + (M->m[i][1] * x[1]) + (M->m[i][2] * x[2]);
    }
}

/** c = a x b */
static void cross(const double *a, const double *b, double *c)
{
    c[0] = (a[1] * b[2]) - (a[2] * b[1]);
    c[1] = (a[2] * b[0]) - (a[0] * b[2]);
    c[2] = (a[0] * b[1]) - (a[1] * b[0]);
}

/**
 * dx/dt of the state x = [q, w, W, tau_m] under the wheel commands (written out
 * on plain arrays: this runs four times per step, 360,000 times per simulated hour).
 */
static void deriv(const sim_plant_t *s, const double *x, const double *cmd, double *dx)
{
    const sim_wheel_params_t *wp = &s->p.wheel;
    const double *q = &x[0];
    const double *w = &x[4];
    double n[3] = {s->p.disturbance_B_Nm.v[0], s->p.disturbance_B_Nm.v[1], s->p.disturbance_B_Nm.v[2]};
    double d[3];
    double L[3];
    double wxL[3];
    double tau[SIM_WHEELS];
    size_t i;

    for (i = 0U; i < SIM_WHEELS; i++) {
        double W = x[7U + i];
        double tm = x[10U + i];
        double i_lim = wp->kt_NmpA * wp->current_max_A;
        double target = clamp(cmd[i], i_lim); /* the driver's current limit */
        double emf = s->wheel_failed[i] ? 0.0 : motor_limit(s, tm, W); /* a dead driver makes no torque */
        double u = W / wp->coulomb_smooth_radps;
        double f = wp->friction_scale[i] * ((wp->viscous_Nm_per_radps * W) + (wp->coulomb_Nm * (u / sqrt(1.0 + (u * u)))));
        double drive = clamp(tm, emf);
        if (fabs(W) < wp->deadband_radps) {
            drive *= wp->deadband_gain; /* no commutation: open loop */
        }
        tau[i] = drive - f;
        n[i] -= tau[i]; /* the rotor's torque reacts on the body (wheel i on body axis i) */
        dx[10U + i] = (target - tm) * s->inv_time_constant;
    }
    /* the local vertical (down) in B, A_BN (0, 0, 1), the third column of A_BN (scalar-last q):
     * (2 d[0], 2 d[1], d[2]) */
    d[0] = (q[0] * q[2]) - (q[1] * q[3]);
    d[1] = (q[1] * q[2]) + (q[0] * q[3]);
    d[2] = ((q[3] * q[3]) - (q[0] * q[0])) - ((q[1] * q[1]) - (q[2] * q[2]));
    if (s->p.gravity_torque) {
        /* g_B = A_BN (0, 0, m g) */
        double mg = SIM_G_MPS2 * s->p.mass_kg;
        double g_B[3] = {mg * 2.0 * d[0], mg * 2.0 * d[1], mg * d[2]};
        adcs_vec3_t r = sim_plant_r_cm_B_m(s);
        double t[3];
        cross(r.v, g_B, t);
        for (i = 0U; i < 3U; i++) {
            n[i] += t[i];
        }
    }
    if ((s->p.bearing_torque_Nm != 0.0) || (s->p.drag_Nms2 != 0.0)) {
        /* the bearing's torque about the local vertical, A_BN (0, 0, tau_b); the drag -c |w| w */
        const double down_B[3] = {2.0 * d[0], 2.0 * d[1], d[2]};
        double wn = sqrt((w[0] * w[0]) + (w[1] * w[1]) + (w[2] * w[2]));
        for (i = 0U; i < 3U; i++) {
            n[i] += (s->p.bearing_torque_Nm * down_B[i]) - (s->p.drag_Nms2 * wn * w[i]);
        }
    }
    mv(&s->p.J_B_kgm2, w, L);
    for (i = 0U; i < 3U; i++) {
        L[i] += s->p.wheel.inertia_kgm2 * x[7U + i];
    }
    cross(w, L, wxL);
    for (i = 0U; i < 3U; i++) {
        n[i] -= wxL[i];
    }
    mv(&s->J_inv, n, &dx[4]); /* (J - I_w 1)^-1: the body without the rotors' spin inertia */
    if (s->t_s < s->p.rest_s) {
        dx[4] = 0.0; /* on its supports: the ground holds the body */
        dx[5] = 0.0;
        dx[6] = 0.0;
    }
    for (i = 0U; i < SIM_WHEELS; i++) {
        /* I_w (dW/dt + dw_i/dt) = tau: W is relative, the rotor's inertial rate is W + w_i */
        dx[7U + i] = (tau[i] * s->inv_inertia) - dx[4U + i];
    }
    /* dq/dt = 1/2 [w; 0] (x) q, scalar last */
    dx[0] = 0.5 * (((w[0] * q[3]) + (w[2] * q[1])) - (w[1] * q[2]));
    dx[1] = 0.5 * (((w[1] * q[3]) + (w[0] * q[2])) - (w[2] * q[0]));
    dx[2] = 0.5 * (((w[2] * q[3]) + (w[1] * q[0])) - (w[0] * q[1]));
    dx[3] = -0.5 * (((w[0] * q[0]) + (w[1] * q[1])) + (w[2] * q[2]));
}

static void rk4(sim_plant_t *s, const double *cmd)
{
    double x[NX];
    double k[4][NX];
    double y[NX];
    double h = s->p.dt_s;
    const double c[3] = {0.5, 0.5, 1.0};
    adcs_quat_t q;
    size_t i;
    size_t j;

    for (i = 0U; i < 4U; i++) {
        x[i] = s->q_BN.q[i];
    }
    for (i = 0U; i < 3U; i++) {
        x[4U + i] = s->omega_BN_B_radps.v[i];
        x[7U + i] = s->wheel_radps[i];
        x[10U + i] = s->motor_Nm[i];
    }
    deriv(s, x, cmd, k[0]);
    for (j = 1U; j < 4U; j++) {
        for (i = 0U; i < NX; i++) {
            y[i] = x[i] + (c[j - 1U] * h * k[j - 1U][i]);
        }
        deriv(s, y, cmd, k[j]);
    }
    for (i = 0U; i < NX; i++) {
        x[i] += (h / 6.0) * (k[0][i] + (2.0 * k[1][i]) + (2.0 * k[2][i]) + k[3][i]);
    }
    (void)adcs_quat_normalise(adcs_quat(x[0], x[1], x[2], x[3]), &q);
    s->q_BN = q;
    for (i = 0U; i < 3U; i++) {
        s->omega_BN_B_radps.v[i] = x[4U + i];
        s->wheel_radps[i] = x[7U + i];
        s->motor_Nm[i] = x[10U + i];
    }
    /* the step's mean angular acceleration (RK4's weighted slope), for the accelerometer */
    s->omega_dot_B_radps2 = adcs_vec3((k[0][4] + (2.0 * (k[1][4] + k[2][4])) + k[3][4]) / 6.0,
                                      (k[0][5] + (2.0 * (k[1][5] + k[2][5])) + k[3][5]) / 6.0,
                                      (k[0][6] + (2.0 * (k[1][6] + k[2][6])) + k[3][6]) / 6.0);
    s->t_s += h;
}

void sim_plant_advance(sim_plant_t *s, const double *cmd_Nm, double duration_s)
{
    long n = lround(duration_s / s->p.dt_s);
    double cos_limit = cos(s->p.tilt_limit_rad);
    long k;

    if (n < 1L) {
        n = 1L;
    }
    for (k = 0L; (k < n) && !s->touched_down; k++) {
        masses_step(s, s->p.dt_s);
        rk4(s, cmd_Nm);
        if (adcs_quat_to_dcm(s->q_BN).m[2][2] <= cos_limit) { /* tilt >= the limit */
            s->touched_down = true;
        }
    }
}
