/**
 * @file sim_run.c
 * @brief One closed-loop run (see sim_run.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "sim_run.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)
/* refused steps in a row after which the simulated OBC calls adcs_resync_time() */
#define SIM_RESYNC_AFTER_REFUSED 10U

/** The CSV log's columns, in order: the header and doc/csv.md are made from this table, the rows by
 *  sim_csv_row() in the same order (test/cli/adcs_sim.sh csv-columns: every row has them all). */
const sim_csv_column_t SIM_CSV_COLUMNS[SIM_CSV_N_COLUMNS] = {
    {"time_s", "[s] time since the scenario's start (`start_utc`)"},
    {"roll_deg", "[deg] the true attitude of B in N: roll of the 3-2-1 Euler angles of A_BN"},
    {"pitch_deg", "[deg] its pitch"},
    {"yaw_deg", "[deg] its yaw"},
    {"roll_est_deg", "[deg] the flight software's estimate (adcs_output_t.euler): roll"},
    {"pitch_est_deg", "[deg] its pitch"},
    {"yaw_est_deg", "[deg] its yaw"},
    {"roll_cmd_deg", "[deg] the commanded target (adcs_output_t.q_target_RN as 3-2-1 angles): roll"},
    {"pitch_cmd_deg", "[deg] its pitch"},
    {"yaw_cmd_deg", "[deg] its yaw"},
    {"wx_radps", "[rad/s] the true body rate of B relative to N, x (body axes)"},
    {"wy_radps", "[rad/s] y"},
    {"wz_radps", "[rad/s] z"},
    {"wheel_rpm_x", "[RPM] the true speed of the wheel on body x"},
    {"wheel_rpm_y", "[RPM] the wheel on y"},
    {"wheel_rpm_z", "[RPM] the wheel on z"},
    {"wheel_torque_cmd_x_Nm", "[N m] the motor torque the flight software commands, wheel x"},
    {"wheel_torque_cmd_y_Nm", "[N m] wheel y"},
    {"wheel_torque_cmd_z_Nm", "[N m] wheel z"},
    {"mag_bias_est_x_nT", "[nT] the magnetometer-bias estimate, body x"},
    {"mag_bias_est_y_nT", "[nT] y"},
    {"mag_bias_est_z_nT", "[nT] z"},
    {"mag_bias_true_x_nT", "[nT] the magnetometer's true bias, body x"},
    {"mag_bias_true_y_nT", "[nT] y"},
    {"mag_bias_true_z_nT", "[nT] z"},
    {"att_err_est_deg", "[deg] the estimation error: the eigenangle between the estimate and the truth"},
    {"point_err_deg", "[deg] the pointing error: the eigenangle between the truth and the commanded target"},
    {"mode", "the mode after the step (adcs_mode_name: standby, rate_damp, point, safe, balance)"},
    {"tilt_deg", "[deg] the table's tilt from level (the bearing touches down at `tilt_limit_deg`)"},
    {"com_est_x_um", "[um] the CoM-offset estimate from the rotation centre, body x"},
    {"com_est_y_um", "[um] y"},
    {"com_est_z_um", "[um] z"},
    {"com_true_x_um", "[um] the true CoM offset (the balance masses' moves included), body x"},
    {"com_true_y_um", "[um] y"},
    {"com_true_z_um", "[um] z"},
};

/**
 * Append x with `dec` decimals (fixed point, rounded half away from zero) and a
 * separator. Fast path for |x| < 1e9 / 10^dec; otherwise (and for non-finite
 * values) printf's %.*e / nan / inf. printf on every number was most of a run's time.
 */
static char *put(char *p, double x, int dec, char sep)
{
    static const double POW10[9] = {1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
    double scaled = fabs(x) * POW10[dec];

    if (!(scaled < 9e17)) {
        p += snprintf(p, 32, "%.*e", dec, x);
    } else {
        unsigned long long v = (unsigned long long)(scaled + 0.5);
        char tmp[24];
        int n = 0;
        int i;
        if ((x < 0.0) && (v != 0ULL)) {
            *p++ = '-';
        }
        do {
            tmp[n++] = (char)('0' + (int)(v % 10ULL));
            v /= 10ULL;
        } while ((v != 0ULL) || (n <= dec));
        for (i = n - 1; i >= 0; i--) {
            *p++ = tmp[i];
            if ((i == dec) && (dec > 0)) {
                *p++ = '.';
            }
        }
    }
    *p++ = sep;
    return p;
}

void sim_truth_of(const sim_plant_t *plant, const sim_sensors_t *sens, sim_truth_t *truth)
{
    size_t i;

    truth->t_s = plant->t_s;
    truth->q_BN = plant->q_BN;
    truth->omega_BN_B_radps = plant->omega_BN_B_radps;
    for (i = 0U; i < SIM_WHEELS; i++) {
        truth->wheel_radps[i] = plant->wheel_radps[i];
    }
    truth->mag_bias_B_nT = sens->p.mag_bias_nT;
    truth->tilt_rad = sim_plant_tilt_rad(plant);
    truth->r_cm_B_m = sim_plant_r_cm_B_m(plant);
}

void sim_csv_header(FILE *f)
{
    for (size_t i = 0U; i < SIM_CSV_N_COLUMNS; i++) {
        (void)fprintf(f, "%s%c", SIM_CSV_COLUMNS[i].name, ((i + 1U) < SIM_CSV_N_COLUMNS) ? ',' : '\n');
    }
}

void sim_csv_markdown(FILE *f)
{
    (void)fprintf(f, "| column | what |\n|---|---|\n");
    for (size_t i = 0U; i < SIM_CSV_N_COLUMNS; i++) {
        (void)fprintf(f, "| `%s` | %s |\n", SIM_CSV_COLUMNS[i].name, SIM_CSV_COLUMNS[i].meaning);
    }
}

void sim_csv_row(FILE *f, const sim_truth_t *tr, const adcs_output_t *o)
{
    adcs_euler321_t e = adcs_quat_to_euler321(tr->q_BN);
    adcs_euler321_t c = adcs_quat_to_euler321(o->q_target_RN);
    double att_err = adcs_quat_angle_between(tr->q_BN, o->q_BN) / DEG;
    double point_err = adcs_quat_angle_between(tr->q_BN, o->q_target_RN) / DEG;
    char line[1024];
    char *p = line;
    size_t i;

    p = put(p, tr->t_s, 2, ',');
    p = put(p, e.roll_rad / DEG, 5, ',');
    p = put(p, e.pitch_rad / DEG, 5, ',');
    p = put(p, e.yaw_rad / DEG, 5, ',');
    p = put(p, o->euler.roll_rad / DEG, 5, ',');
    p = put(p, o->euler.pitch_rad / DEG, 5, ',');
    p = put(p, o->euler.yaw_rad / DEG, 5, ',');
    p = put(p, c.roll_rad / DEG, 5, ',');
    p = put(p, c.pitch_rad / DEG, 5, ',');
    p = put(p, c.yaw_rad / DEG, 5, ',');
    for (i = 0U; i < 3U; i++) {
        p = put(p, tr->omega_BN_B_radps.v[i], 8, ',');
    }
    for (i = 0U; i < 3U; i++) {
        p = put(p, tr->wheel_radps[i] / ADCS_RADPS_PER_RPM, 2, ',');
    }
    for (i = 0U; i < 3U; i++) {
        p = put(p, o->wheel_torque_Nm[i], 8, ',');
    }
    for (i = 0U; i < 3U; i++) {
        p = put(p, o->mag_bias_B_nT.v[i], 2, ',');
    }
    for (i = 0U; i < 3U; i++) {
        p = put(p, tr->mag_bias_B_nT.v[i], 2, ',');
    }
    p = put(p, att_err, 5, ',');
    p = put(p, point_err, 5, ',');
    (void)strcpy(p, adcs_mode_name(o->mode));
    p += strlen(p);
    *p++ = ',';
    p = put(p, tr->tilt_rad / DEG, 4, ',');
    for (i = 0U; i < 3U; i++) {
        p = put(p, o->com_B_m.v[i] * 1e6, 3, ',');
    }
    for (i = 0U; i < 3U; i++) {
        p = put(p, tr->r_cm_B_m.v[i] * 1e6, 3, (i < 2U) ? ',' : '\n');
    }
    (void)fwrite(line, 1U, (size_t)(p - line), f);
}

static adcs_command_t event_command(const sim_event_t *ev, uint32_t id)
{
    adcs_command_t c;

    (void)memset(&c, 0, sizeof(c));
    c.id = id;
    switch (ev->kind) {
    case SIM_EV_TARGET:
        c.kind = ADCS_CMD_TARGET_EULER;
        c.euler_target = ev->target_rad;
        break;
    case SIM_EV_MODE:
        c.kind = ADCS_CMD_SET_MODE;
        c.mode = ev->mode;
        break;
    case SIM_EV_ESTIMATOR:
        c.kind = ADCS_CMD_ESTIMATOR;
        c.estimator = ev->estimator;
        break;
    case SIM_EV_BALANCE:
    case SIM_EV_MASSES:
        c.kind = ADCS_CMD_MASSES_MOVED; /* the displacement is filled in by the caller */
        break;
    case SIM_EV_SLEW:
    default:
        c.kind = ADCS_CMD_SLEW_RATE;
        c.slew_rate_radps = ev->slew_radps;
        break;
    }
    return c;
}

void sim_flight_config(const sim_scenario_t *sc, adcs_config_t *cfg)
{
    *cfg = sc->adcs;
    cfg->control_period_s = 1.0 / sc->control_rate_hz;
    cfg->com.mass_kg = sc->plant.mass_kg;
    cfg->com.balance_mass_kg = sc->plant.balance_mass_kg;
    cfg->balance.masses_speed_mmps = sc->plant.masses_speed_mmps;
    cfg->limits.masses_travel_mm = sc->plant.masses_travel_mm;
    /* the flight software removes the Earth's rate that the simulated gyro senses */
    cfg->earth_rate_radps = sc->sensors.earth_rate ? ADCS_EARTH_RATE_RADPS : 0.0;
}

int sim_obc_init(sim_obc_t *obc, const adcs_config_t *cfg, adcs_config_field_t *bad)
{
    (void)memset(&obc->out, 0, sizeof(obc->out));
    obc->refused_run = 0U;
    return (adcs_init(&obc->adcs, cfg, bad) == ADCS_OK) ? 0 : -1;
}

adcs_status_t sim_obc_step(sim_obc_t *obc, const adcs_input_t *in)
{
    adcs_status_t st = adcs_step(&obc->adcs, in, &obc->out);
    size_t i;

    if (st != ADCS_OK) {
        /* a refused step leaves the executive unchanged: the OBC commands zero torque for
         * it (doc/examples/obc_main.c) and, after SIM_RESYNC_AFTER_REFUSED in a row, re-synchronises */
        for (i = 0U; i < ADCS_WHEELS_MAX; i++) {
            obc->out.wheel_torque_Nm[i] = 0.0;
        }
        obc->refused_run++;
        if (obc->refused_run >= SIM_RESYNC_AFTER_REFUSED) {
            (void)adcs_resync_time(&obc->adcs);
            obc->refused_run = 0U;
        }
    } else {
        obc->refused_run = 0U;
    }
    return st;
}

int sim_table_init(sim_table_t *tab, const sim_scenario_t *sc, FILE *csv, char *err, size_t err_len)
{
    double jd0 = 0.0;

    (void)memset(tab, 0, sizeof(*tab));
    tab->sc = sc;
    tab->csv = csv;
    tab->dt_s = 1.0 / sc->control_rate_hz;
    tab->steps = lround(sc->duration_s * sc->control_rate_hz);
    tab->substeps = lround(tab->dt_s / sc->plant.dt_s);
    if ((tab->substeps < 1L) || (fabs(((double)tab->substeps * sc->plant.dt_s) - tab->dt_s) > (1e-9 * tab->dt_s))) {
        (void)snprintf(err, err_len, "control_rate_hz %g does not divide dynamics_rate_hz %g: the plant steps a whole "
                       "number of times per control step", sc->control_rate_hz, 1.0 / sc->plant.dt_s);
        return -1;
    }
    tab->t_target_s = -1.0;
    tab->last_bad_s = -1.0;
    tab->next_table_s = 10.0;
    tab->sum.touchdown_time_s = -1.0;
    if (sim_plant_init(&tab->plant, &sc->plant, adcs_euler321_to_quat(sc->initial_rad), sc->initial_rate_radps,
                       sc->initial_wheel_radps) != 0) {
        (void)snprintf(err, err_len, "plant: singular inertia or bad step");
        return -1;
    }
    if ((adcs_time_jd_from_utc(&sc->start_utc, &jd0) != ADCS_OK) ||
        (sim_sensors_init(&tab->sens, &sc->sensors, sc->adcs.site, (jd0 - ADCS_JD_J2000) * 86400.0, sc->seed) != 0)) {
        (void)snprintf(err, err_len, "sensors: the date or the site is outside IGRF-14");
        return -1;
    }
    tab->sum.com_initial_um = adcs_vec3_norm(sim_plant_r_cm_B_m(&tab->plant)) * 1e6;
    sim_sensors_tick(&tab->sens, &tab->plant); /* the bus sensors' samples at time 0 */
    return 0;
}

int sim_table_sample(sim_table_t *tab, adcs_input_t *in)
{
    const sim_scenario_t *sc = tab->sc;
    double t = tab->plant.t_s;
    uint32_t ev = tab->ev;

    if (tab->done) {
        return 1;
    }
    while ((ev < sc->n_events) && (sc->events[ev].kind == SIM_EV_FAULT) && (sc->events[ev].t_s <= t + 1e-9)) {
        const sim_event_t *f = &sc->events[ev];
        if (f->fault <= SIM_FAULT_TACH_OFF) {
            sim_sensors_outage(&tab->sens, (unsigned)f->fault, t, f->duration_s);
        } else if (f->fault == SIM_FAULT_GYRO_STUCK) {
            sim_sensors_gyro_stuck(&tab->sens, f->axis, t, f->duration_s);
        } else if (f->fault == SIM_FAULT_MAG_BIAS_JUMP) {
            tab->sens.p.mag_bias_nT = adcs_vec3_add(tab->sens.p.mag_bias_nT, f->vec);
        } else if (f->fault == SIM_FAULT_WHEEL_FAIL) {
            tab->plant.wheel_failed[f->axis] = true;
        } else if (f->fault == SIM_FAULT_STAMP_GLITCH) {
            tab->stamp_glitch_s[f->axis] = f->duration_s;
        } else if (f->fault == SIM_FAULT_STAMP_OFFSET) {
            tab->stamp_offset_s[f->axis] = f->duration_s;
        } else {
            tab->clock_offset_s += f->duration_s;
        }
        ev++;
    }
    sim_sensors_sample(&tab->sens, &tab->plant, in);
    in->t_s += tab->clock_offset_s; /* the OBC's clock; the sensors stamp with it */
    in->gyro_t_s += tab->clock_offset_s;
    in->accel_t_s += tab->clock_offset_s;
    in->mag_t_s += tab->clock_offset_s;
    in->sun_t_s += tab->clock_offset_s;
    in->wheel_t_s += tab->clock_offset_s;
    {
        double *stamp[5] = {&in->gyro_t_s, &in->accel_t_s, &in->mag_t_s, &in->sun_t_s, &in->wheel_t_s};
        for (size_t k = 0U; k < 5U; k++) {
            *stamp[k] += tab->stamp_offset_s[k] + tab->stamp_glitch_s[k];
            tab->stamp_glitch_s[k] = 0.0; /* once */
        }
    }
    if ((ev < sc->n_events) && (sc->events[ev].t_s <= t + 1e-9)) {
        in->has_command = true;
        in->command = event_command(&sc->events[ev], ev + 1U);
        if ((sc->events[ev].kind == SIM_EV_BALANCE) || (sc->events[ev].kind == SIM_EV_MASSES)) {
            /* the operator moves the masses (by the recommendation, or as given) and says so */
            adcs_vec3_t d = (sc->events[ev].kind == SIM_EV_BALANCE) ? tab->out.balance_mm : sc->events[ev].masses_mm;
            in->command.masses_moved_mm = d;
            sim_plant_move_balance(&tab->plant, d);
            for (size_t k = 0U; k < 3U; k++) {
                tab->sum.masses_moved_mm[k] += d.v[k];
            }
        }
        if (sc->events[ev].kind == SIM_EV_TARGET) {
            tab->t_target_s = t;
            tab->last_bad_s = -1.0;
        }
        ev++;
    }
    tab->ev = ev;
    return 0;
}

bool sim_att_nees(adcs_quat_t q_true_BN, const adcs_output_t *out, double *nees)
{
    adcs_vec3_t e;
    double l[9];
    double x[3];
    bool ok = out->estimated && ((out->health & ADCS_HEALTH_ESTIMATE_OK) != 0U) &&
              (adcs_matn_cholesky(&out->att_cov_rad2.m[0][0], 3U, l) == ADCS_OK);

    if (ok) {
        if (out->estimator == ADCS_EST_MEKF) {
            e = adcs_quat_to_rotvec(adcs_quat_error(q_true_BN, out->q_BN));
        } else {
            adcs_euler321_t t = adcs_quat_to_euler321(q_true_BN);
            adcs_euler321_t h = adcs_quat_to_euler321(out->q_BN);
            e = adcs_vec3(adcs_wrap_pi(t.roll_rad - h.roll_rad), t.pitch_rad - h.pitch_rad,
                          adcs_wrap_pi(t.yaw_rad - h.yaw_rad));
        }
        /* P = L L^T (an unobserved axis's large variance makes P too ill-conditioned for a plain inverse) */
        ok = (adcs_matn_cholesky_solve(l, e.v, 3U, 1U, x) == ADCS_OK);
    }
    if (ok) {
        *nees = (e.v[0] * x[0]) + (e.v[1] * x[1]) + (e.v[2] * x[2]);
    }
    return ok;
}

int sim_table_apply(sim_table_t *tab, adcs_status_t st, const adcs_output_t *out, char *err, size_t err_len)
{
    const sim_scenario_t *sc = tab->sc;
    sim_summary_t *s = &tab->sum;
    sim_plant_t *plant = &tab->plant;
    double t = plant->t_s;
    double att_err;
    double point_err;
    size_t i;

    if (st != ADCS_OK) {
        if (tab->clock_offset_s == 0.0) {
            (void)snprintf(err, err_len, "adcs_step refused the step at t = %.3f s", t);
            return -1;
        }
        s->refused_steps++; /* only after an injected clock jump */
    }
    for (i = 0U; i < SIM_WHEELS; i++) {
        if (!isfinite(out->wheel_torque_Nm[i])) {
            (void)snprintf(err, err_len, "a non-finite wheel torque command at t = %.3f s: not applied", t);
            return -1;
        }
    }
    if (out->masses_drive && !adcs_vec3_isfinite(out->masses_target_B_mm)) {
        (void)snprintf(err, err_len, "a non-finite mass target at t = %.3f s: not applied", t);
        return -1;
    }
    tab->out = *out;
    att_err = adcs_quat_angle_between(plant->q_BN, out->q_BN) / DEG;
    point_err = adcs_quat_angle_between(plant->q_BN, out->q_target_RN) / DEG;
    if (tab->csv != NULL) {
        sim_truth_t tr;
        sim_truth_of(plant, &tab->sens, &tr);
        sim_csv_row(tab->csv, &tr, out);
    }
    for (i = 0U; i < SIM_WHEELS; i++) {
        s->max_wheel_rpm = fmax(s->max_wheel_rpm, fabs(plant->wheel_radps[i]) / ADCS_RADPS_PER_RPM);
    }
    if ((tab->t_target_s >= 0.0) && (point_err > (sc->settle_tol_rad / DEG))) {
        tab->last_bad_s = t;
    }
    tab->last_ok = (point_err <= (sc->settle_tol_rad / DEG));
    if (t >= (sc->point_check_from_s - 1e-9)) {
        s->max_point_err_deg = fmax(s->max_point_err_deg, point_err);
    }
    if (t >= (sc->rms_from_s - 1e-9)) {
        double nees;
        tab->sq += att_err * att_err;
        tab->nsq++;
        if (sim_att_nees(plant->q_BN, out, &nees)) {
            tab->nees += nees;
            tab->n_nees++;
        }
    }
    if ((s->bias_table_rows < 6) && (t >= (tab->next_table_s - 1e-9))) {
        s->bias_table_t_s[s->bias_table_rows] = t;
        for (i = 0U; i < 3U; i++) {
            s->bias_table_err_nT[s->bias_table_rows][i] = out->mag_bias_B_nT.v[i] - tab->sens.p.mag_bias_nT.v[i];
        }
        s->bias_table_rows++;
        tab->next_table_s += 10.0;
    }
    s->final_point_err_deg = point_err;
    s->final_att_err_est_deg = att_err;
    s->simulated_s = t;
    if (out->masses_drive) {
        sim_plant_drive_masses(plant, out->masses_target_B_mm); /* the HAL's motorised masses */
    }
    if (tab->k < tab->steps) {
        long j;
        for (j = 0L; (j < tab->substeps) && !plant->touched_down; j++) {
            sim_plant_advance(plant, out->wheel_torque_Nm, plant->p.dt_s);
            sim_sensors_tick(&tab->sens, plant);
        }
        if (plant->touched_down) {
            s->touched_down = 1;
            s->touchdown_time_s = plant->t_s;
            /* the run ends here, perhaps before the check window: its pointing error is the one it fell with */
            s->max_point_err_deg =
                fmax(s->max_point_err_deg, adcs_quat_angle_between(plant->q_BN, out->q_target_RN) / DEG);
            tab->done = true;
        }
    } else {
        tab->done = true;
    }
    tab->k++;
    return tab->done ? 1 : 0;
}

void sim_table_finish(sim_table_t *tab, sim_summary_t *sum)
{
    sim_summary_t *s = &tab->sum;
    const adcs_output_t *out = &tab->out;
    size_t k;

    s->settle_time_s = ((tab->t_target_s >= 0.0) && tab->last_ok)
                           ? ((tab->last_bad_s < 0.0) ? 0.0 : ((tab->last_bad_s + tab->dt_s) - tab->t_target_s))
                           : -1.0;
    s->rms_att_err_est_deg = (tab->nsq > 0L) ? sqrt(tab->sq / (double)tab->nsq) : 0.0;
    s->nees_att_mean = (tab->n_nees > 0L) ? (tab->nees / (double)tab->n_nees) : 0.0;
    s->nees_att_count = tab->n_nees;
    for (k = 0U; k < 3U; k++) {
        s->mag_bias_err_nT[k] = out->mag_bias_B_nT.v[k] - tab->sens.p.mag_bias_nT.v[k];
        s->com_est_um[k] = out->com_B_m.v[k] * 1e6;
    }
    s->com_residual_um = adcs_vec3_norm(sim_plant_r_cm_B_m(&tab->plant)) * 1e6;
    s->final_mode = (int)out->mode;
    s->safe_entries = out->counters.safe_entries;
    *sum = *s;
}

static int run_one(const sim_scenario_t *sc, FILE *csv, sim_summary_t *s, sim_observer_t observer, void *ctx, char *err,
                   size_t err_len)
{
    static sim_table_t tab;
    static sim_obc_t obc;
    adcs_config_t cfg;
    adcs_config_field_t bad = ADCS_CFG_OK;
    adcs_input_t in;
    int rc = 0;

    sim_flight_config(sc, &cfg);
    if (sim_table_init(&tab, sc, csv, err, err_len) != 0) {
        return -1;
    }
    if (sim_obc_init(&obc, &cfg, &bad) != 0) {
        (void)snprintf(err, err_len, "the flight configuration is refused at %s", adcs_config_field_name(bad));
        return -1;
    }
    while ((rc == 0) && (sim_table_sample(&tab, &in) == 0)) {
        adcs_status_t st = sim_obc_step(&obc, &in);
        if ((observer != NULL) && (observer(ctx, &tab.plant, &obc.adcs, &obc.out) != 0)) {
            (void)snprintf(err, err_len, "the observer stopped the run at t = %.3f s", tab.plant.t_s);
            return -1;
        }
        rc = sim_table_apply(&tab, st, &obc.out, err, err_len);
    }
    if (rc < 0) {
        return -1;
    }
    sim_table_finish(&tab, s);
    return 0;
}

static FILE *open_csv(const char *dir, const char *name, int run, char *err, size_t err_len)
{
    char path[1024];
    FILE *f = NULL;
    int len = (run < 0) ? snprintf(path, sizeof(path), "%s/%s.csv", dir, name)
                        : snprintf(path, sizeof(path), "%s/%s_%03d.csv", dir, name, run);

    if ((len < 0) || ((size_t)len >= sizeof(path))) {
        (void)snprintf(err, err_len, "%s/%s...: path longer than %u characters", dir, name,
                       (unsigned)(sizeof(path) - 1U)); /* a truncated name could be another file */
    } else if ((f = fopen(path, "w")) == NULL) {
        (void)snprintf(err, err_len, "%s: cannot write: %s", path, strerror(errno));
    } else {
        sim_csv_header(f);
    }
    return f;
}

/** A sensor unit's I + errors: each scale factor within +- scale, each cross-axis term within +- cross. */
static adcs_mat3_t unit_errors(sim_rng_t *rng, double scale, double cross)
{
    adcs_mat3_t m;
    size_t i;
    size_t j;

    for (i = 0U; i < 3U; i++) {
        for (j = 0U; j < 3U; j++) {
            m.m[i][j] = (i == j) ? (1.0 + sim_rng_range(rng, -scale, scale)) : sim_rng_range(rng, -cross, cross);
        }
    }
    return m;
}

/** Run r of a Monte Carlo: the scenario with its variations, all drawn from seed + r. */
static void mc_variant(const sim_scenario_t *sc, uint32_t r, sim_scenario_t *v)
{
    sim_rng_t rng;
    size_t i;
    size_t j;

    *v = *sc;
    v->mc_runs = 0U;
    v->seed = sc->seed + (uint64_t)r;
    sim_rng_seed(&rng, v->seed ^ 0x9E3779B97F4A7C15ULL); /* the variations' stream, apart from the noise's */
    v->initial_rad = (adcs_euler321_t){sim_rng_range(&rng, -sc->mc_initial_rad, sc->mc_initial_rad),
                                      sim_rng_range(&rng, -sc->mc_initial_rad, sc->mc_initial_rad),
                                      sim_rng_range(&rng, -sc->mc_initial_rad, sc->mc_initial_rad)};
    v->sensors.gyro_bias_radps = sim_rng_vec3(&rng, sc->mc_gyro_bias_radps);
    v->sensors.mag_bias_nT = sim_rng_vec3(&rng, sc->mc_mag_bias_nT);
    for (i = 0U; i < 3U; i++) { /* the true J, symmetric; the flight configuration keeps the nominal */
        for (j = i; j < 3U; j++) {
            double f = 1.0 + sim_rng_range(&rng, -sc->mc_inertia_frac, sc->mc_inertia_frac);
            v->plant.J_B_kgm2.m[i][j] = sc->plant.J_B_kgm2.m[i][j] * f;
            v->plant.J_B_kgm2.m[j][i] = v->plant.J_B_kgm2.m[i][j];
        }
    }
    /* drawn after the variations above, so that their values do not depend on the new ones */
    for (i = 0U; i < 3U; i++) {
        v->plant.r_cm0_B_m.v[i] =
            sc->plant.r_cm0_B_m.v[i] + sim_rng_range(&rng, -sc->mc_com_offset_m.v[i], sc->mc_com_offset_m.v[i]);
    }
    if (adcs_vec3_norm(sc->mc_com_offset_m) > 0.0) {
        v->plant.gravity_torque = true;
    }
    for (i = 0U; i < 3U; i++) {
        v->plant.wheel.friction_scale[i] =
            sc->plant.wheel.friction_scale[i] * (1.0 + sim_rng_range(&rng, -sc->mc_friction_frac, sc->mc_friction_frac));
    }
    if (sc->mc_sensor_errors) {
        const sim_sensor_params_t *p = &sc->sensors;
        v->sensors.gyro_bias_radps = adcs_vec3_add(p->gyro_bias_radps, sim_rng_vec3(&rng, p->gyro_turn_on_bias_radps));
        v->sensors.gyro_misalign = adcs_mat3_mul(unit_errors(&rng, p->gyro_scale_error, p->gyro_cross_axis),
                                                 p->gyro_misalign);
        v->sensors.accel_bias_mps2 =
            adcs_vec3_add(p->accel_bias_mps2, sim_rng_vec3(&rng, p->accel_turn_on_bias_mps2));
        v->sensors.accel_misalign = adcs_mat3_mul(unit_errors(&rng, p->accel_scale_error, p->accel_cross_axis),
                                                  p->accel_misalign);
        v->sensors.mag_bias_nT = adcs_vec3_add(v->sensors.mag_bias_nT, sim_rng_vec3(&rng, p->mag_turn_on_bias_nT));
        v->sensors.mag_soft_iron = adcs_mat3_mul(unit_errors(&rng, p->mag_scale_error, p->mag_cross_axis),
                                                 p->mag_soft_iron);
    }
}

static int run_variant(const sim_scenario_t *sc, uint32_t r, const char *csv_dir, sim_summary_t *one, char *err,
                       size_t err_len)
{
    static sim_scenario_t v;
    FILE *f = NULL;
    int rc;

    mc_variant(sc, r, &v);
    if ((csv_dir != NULL) && (sc->mc_runs <= 20U) && (sc->mc_first_run == 0U)) {
        f = open_csv(csv_dir, sc->name, (int)r, err, err_len);
        if (f == NULL) {
            return -1;
        }
    }
    rc = run_one(&v, f, one, NULL, NULL, err, err_len);
    if ((f != NULL) && (fclose(f) != 0)) {
        rc = -1;
    }
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x < y) ? -1 : ((x > y) ? 1 : 0);
}

void sim_stats3(double *v, size_t n, double pct, double out[3])
{
    size_t kp = (size_t)ceil(pct * (double)n);
    qsort(v, n, sizeof(double), cmp_double);
    out[0] = ((n % 2U) == 1U) ? v[n / 2U] : (0.5 * (v[(n / 2U) - 1U] + v[n / 2U]));
    out[1] = v[(kp > 0U) ? (kp - 1U) : 0U];
    out[2] = v[n - 1U];
}

static bool mc_passed(const sim_scenario_t *sc, const sim_summary_t *one)
{
    return (one->max_point_err_deg <= (sc->settle_tol_rad / DEG)) && (one->max_wheel_rpm < sc->mc_wheel_limit_rpm) &&
           (one->touched_down == 0) &&
           (!(sc->mc_max_com_residual_m > 0.0) || (one->com_residual_um <= (sc->mc_max_com_residual_m * 1e6)));
}

/** The Monte Carlo runs, on jobs processes (fork, one pipe each), into all[0..n). */
/** One child's pipe as the parent reads it: the record being gathered. */
typedef struct {
    unsigned char rec[sizeof(uint32_t) + sizeof(sim_summary_t)]; /**< (run, summary) */
    size_t have;                                                 /**< bytes of it so far */
} mc_pipe_t;

/**
 * Read the children's (run, summary) records into all[] as they come, from whichever pipe has
 * data (poll), until every pipe is closed: reading one pipe to its end before the next held every
 * other child up once its pipe was full. Closes the fds; returns how many runs came back.
 */
static uint32_t mc_collect(int *fds, uint32_t jobs, sim_summary_t *all, uint32_t n)
{
    mc_pipe_t in[64]; /* 35 KiB: a host program's stack */
    struct pollfd pf[64];
    uint32_t open_n = jobs;
    uint32_t got = 0U;

    for (uint32_t j = 0U; j < jobs; j++) {
        in[j].have = 0U;
        pf[j].fd = fds[j];
        pf[j].events = POLLIN;
    }
    while (open_n > 0U) {
        if (poll(pf, (nfds_t)jobs, -1) < 0) {
            if (errno == EINTR) {
                continue;
            }
            break;
        }
        for (uint32_t j = 0U; j < jobs; j++) {
            ssize_t k;
            if ((pf[j].fd < 0) || ((pf[j].revents & (POLLIN | POLLHUP | POLLERR)) == 0)) {
                continue;
            }
            k = read(pf[j].fd, &in[j].rec[in[j].have], sizeof(in[j].rec) - in[j].have);
            if ((k < 0) && (errno == EINTR)) {
                continue;
            }
            if (k <= 0) { /* the child is done (or its pipe broke): a partial record is lost */
                (void)close(pf[j].fd);
                pf[j].fd = -1;
                open_n--;
                continue;
            }
            in[j].have += (size_t)k;
            if (in[j].have == sizeof(in[j].rec)) {
                uint32_t rr;
                (void)memcpy(&rr, in[j].rec, sizeof(rr));
                if (rr < n) {
                    (void)memcpy(&all[rr], &in[j].rec[sizeof(rr)], sizeof(sim_summary_t));
                    got++;
                }
                in[j].have = 0U;
            }
        }
    }
    for (uint32_t j = 0U; j < jobs; j++) {
        if (pf[j].fd >= 0) {
            (void)close(pf[j].fd);
        }
    }
    return got;
}

static int mc_run_all(const sim_scenario_t *sc, const char *csv_dir, sim_summary_t *all, char *err, size_t err_len)
{
    uint32_t n = sc->mc_runs;
    uint32_t jobs = (sc->mc_jobs < 1U) ? 1U : ((sc->mc_jobs > n) ? n : sc->mc_jobs);
    int fds[64];
    pid_t pids[64];
    uint32_t j;
    uint32_t r;
    int rc = 0;

    if (jobs == 1U) {
        for (r = 0U; (rc == 0) && (r < n); r++) {
            rc = run_variant(sc, sc->mc_first_run + r, csv_dir, &all[r], err, err_len);
        }
        return rc;
    }
    for (j = 0U; j < jobs; j++) {
        int p[2];
        if (pipe(p) != 0) {
            (void)snprintf(err, err_len, "pipe: %s", strerror(errno));
            return -1;
        }
        pids[j] = fork();
        if (pids[j] < 0) {
            (void)snprintf(err, err_len, "fork: %s", strerror(errno));
            return -1;
        }
        if (pids[j] == 0) { /* the child: runs j, j + jobs, ...; each result as (run, summary) */
            int status = 0;
            (void)close(p[0]);
            for (r = j; r < n; r += jobs) {
                sim_summary_t one;
                char e[256];
                if (run_variant(sc, sc->mc_first_run + r, csv_dir, &one, e, sizeof(e)) != 0) {
                    (void)fprintf(stderr, "adcs-sim: run %u: %s\n", sc->mc_first_run + r, e);
                    status = 1;
                    break;
                }
                if ((write(p[1], &r, sizeof(r)) != (ssize_t)sizeof(r)) ||
                    (write(p[1], &one, sizeof(one)) != (ssize_t)sizeof(one))) {
                    status = 1;
                    break;
                }
            }
            (void)close(p[1]);
            _exit(status);
        }
        (void)close(p[1]);
        fds[j] = p[0];
    }
    {
        uint32_t got = mc_collect(fds, jobs, all, n);
        for (j = 0U; j < jobs; j++) {
            int st = 0;
            if ((waitpid(pids[j], &st, 0) < 0) || !WIFEXITED(st) || (WEXITSTATUS(st) != 0)) {
                rc = -1;
            }
        }
        if ((rc == 0) && (got != n)) {
            rc = -1;
        }
        if (rc != 0) {
            (void)snprintf(err, err_len, "a Monte Carlo process failed (%u of %u runs returned)", got, n);
        }
    }
    return rc;
}

int sim_run_observed(const sim_scenario_t *sc, const char *csv_dir, sim_summary_t *sum, sim_observer_t observer,
                     void *ctx, char *err, size_t err_len)
{
    FILE *f = NULL;
    int rc;

    if (csv_dir != NULL) {
        f = open_csv(csv_dir, sc->name, -1, err, err_len);
        if (f == NULL) {
            return -1;
        }
    }
    rc = run_one(sc, f, sum, observer, ctx, err, err_len);
    if ((f != NULL) && (fclose(f) != 0)) {
        (void)snprintf(err, err_len, "%s: write failed", sc->name);
        rc = -1;
    }
    return rc;
}

int sim_run(const sim_scenario_t *sc, const char *csv_dir, sim_summary_t *sum, char *err, size_t err_len)
{
    sim_summary_t *all;
    uint32_t n = sc->mc_runs;
    int rc = 0;

    if (n == 0U) {
        return sim_run_observed(sc, csv_dir, sum, NULL, NULL, err, err_len);
    }
    all = calloc(n, sizeof(*all));
    if (all == NULL) {
        (void)snprintf(err, err_len, "out of memory for %u runs", n);
        return -1;
    }
    rc = mc_run_all(sc, csv_dir, all, err, err_len);
    if (rc == 0) {
        rc = sim_mc_summarise(sc, all, csv_dir, sum, err, err_len);
    }
    free(all);
    return rc;
}

int sim_mc_summarise(const sim_scenario_t *sc, const sim_summary_t *all, const char *csv_dir, sim_summary_t *sum,
                     char *err, size_t err_len)
{
    FILE *f = NULL;
    uint32_t r;
    uint32_t n = sc->mc_runs;
    int rc = 0;
    double *v = calloc(n, sizeof(double));

    if (v == NULL) {
        (void)snprintf(err, err_len, "out of memory for %u runs", n);
        return -1;
    }
    {
        double nees = 0.0;
        long n_nees = 0L;
        *sum = all[0];
        sum->mc_pass = 0U;
        sum->mc_failed = 0U;
        for (r = 0U; r < n; r++) {
            const sim_summary_t *one = &all[r];
            sum->settle_time_s = ((one->settle_time_s < 0.0) || (sum->settle_time_s < 0.0))
                                     ? -1.0
                                     : fmax(sum->settle_time_s, one->settle_time_s);
            sum->max_wheel_rpm = fmax(sum->max_wheel_rpm, one->max_wheel_rpm);
            sum->rms_att_err_est_deg = fmax(sum->rms_att_err_est_deg, one->rms_att_err_est_deg);
            sum->max_point_err_deg = fmax(sum->max_point_err_deg, one->max_point_err_deg);
            sum->final_point_err_deg = fmax(sum->final_point_err_deg, one->final_point_err_deg);
            sum->final_att_err_est_deg = fmax(sum->final_att_err_est_deg, one->final_att_err_est_deg);
            if (r > 0U) {
                sum->touched_down += one->touched_down; /* the runs that touched down */
            }
            if (r > 0U) {
                sum->safe_entries += one->safe_entries;
            }
            nees += one->nees_att_mean * (double)one->nees_att_count; /* pooled over every instant */
            n_nees += one->nees_att_count;
            if (mc_passed(sc, one)) {
                sum->mc_pass++;
            } else {
                if (sum->mc_failed < 8U) {
                    sum->mc_failed_seed[sum->mc_failed] = sc->seed + (uint64_t)r;
                }
                sum->mc_failed++;
            }
        }
        sum->nees_att_mean = (n_nees > 0L) ? (nees / (double)n_nees) : 0.0;
        sum->nees_att_count = n_nees;
        sum->mc_runs = n;
        for (r = 0U; r < n; r++) {
            v[r] = (all[r].settle_time_s < 0.0) ? HUGE_VAL : all[r].settle_time_s;
        }
        sim_stats3(v, n, 0.95, sum->mc_settle_s);
        for (r = 0U; r < 3U; r++) {
            sum->mc_settle_s[r] = isfinite(sum->mc_settle_s[r]) ? sum->mc_settle_s[r] : -1.0;
        }
        for (r = 0U; r < n; r++) {
            v[r] = all[r].max_point_err_deg;
        }
        sim_stats3(v, n, 0.95, sum->mc_point_deg);
        for (r = 0U; r < n; r++) {
            v[r] = all[r].max_wheel_rpm;
        }
        sim_stats3(v, n, 0.95, sum->mc_wheel_rpm);
        for (r = 0U; r < n; r++) {
            v[r] = all[r].com_residual_um;
        }
        sim_stats3(v, n, 0.95, sum->mc_com_residual_um);
        if (csv_dir != NULL) {
            char path[1024];
            int len = snprintf(path, sizeof(path), "%s/%s_runs.csv", csv_dir, sc->name);
            f = ((len < 0) || ((size_t)len >= sizeof(path))) ? NULL : fopen(path, "w");
            if (f == NULL) {
                (void)snprintf(err, err_len, "%s: cannot write: %s", path,
                               ((len < 0) || ((size_t)len >= sizeof(path))) ? "path too long" : strerror(errno));
                rc = -1;
            } else {
                (void)fprintf(f, "run,seed,settle_time_s,max_point_err_deg,max_wheel_rpm,rms_att_err_est_deg,"
                                 "nees_att_mean,touched_down,com_residual_um,pass\n");
                for (r = 0U; r < n; r++) {
                    (void)fprintf(f, "%u,%llu,%.2f,%.5f,%.1f,%.5f,%.3f,%d,%.3f,%d\n", r,
                                  (unsigned long long)(sc->seed + (uint64_t)r), all[r].settle_time_s,
                                  all[r].max_point_err_deg, all[r].max_wheel_rpm, all[r].rms_att_err_est_deg,
                                  all[r].nees_att_mean, all[r].touched_down, all[r].com_residual_um,
                                  mc_passed(sc, &all[r]) ? 1 : 0);
                }
                if (fclose(f) != 0) {
                    rc = -1;
                }
            }
        }
    }
    free(v);
    return rc;
}

void sim_summary_print(FILE *f, const sim_scenario_t *sc, const sim_summary_t *s)
{
    int i;

    (void)fprintf(f, "scenario: %s\n", sc->name);
    (void)fprintf(f, "sensors: imu %s, magnetometer %s, sun_sensor %s, earth_rate %s\n", sc->sensors.imu_name,
                  sc->sensors.mag_name, sc->sensors.sun_name, sc->sensors.earth_rate ? "on" : "off");
    (void)fprintf(f, "version: %s\n", adcs_version());
    (void)fprintf(f, "seed: %llu\n", (unsigned long long)sc->seed);
    (void)fprintf(f, "overrides: %s\n", (sc->overrides[0] != '\0') ? sc->overrides : "none");
    (void)fprintf(f, "simulated_s: %.2f\n", s->simulated_s);
    (void)fprintf(f, "settle_time_s: %.2f\n", s->settle_time_s);
    (void)fprintf(f, "max_wheel_rpm: %.1f\n", s->max_wheel_rpm);
    (void)fprintf(f, "rms_att_err_est_deg: %.4f\n", s->rms_att_err_est_deg);
    (void)fprintf(f, "max_point_err_deg: %.4f\n", s->max_point_err_deg);
    (void)fprintf(f, "final_point_err_deg: %.4f\n", s->final_point_err_deg);
    (void)fprintf(f, "final_att_err_est_deg: %.4f\n", s->final_att_err_est_deg);
    (void)fprintf(f, "mag_bias_err_nT: %.2f %.2f %.2f\n", s->mag_bias_err_nT[0], s->mag_bias_err_nT[1],
                  s->mag_bias_err_nT[2]);
    (void)fprintf(f, "com_initial_um: %.3f\n", s->com_initial_um);
    (void)fprintf(f, "com_residual_um: %.3f\n", s->com_residual_um);
    (void)fprintf(f, "com_est_um: %.3f %.3f %.3f\n", s->com_est_um[0], s->com_est_um[1], s->com_est_um[2]);
    for (uint32_t k = 0U; k < sc->n_events; k++) {
        if ((sc->events[k].kind == SIM_EV_BALANCE) || (sc->events[k].kind == SIM_EV_MASSES)) {
            (void)fprintf(f, "masses_moved_mm: %.3f %.3f %.3f\n", s->masses_moved_mm[0], s->masses_moved_mm[1],
                          s->masses_moved_mm[2]);
            break;
        }
    }
    (void)fprintf(f, "touched_down: %d\n", s->touched_down);
    (void)fprintf(f, "touchdown_time_s: %.2f\n", s->touchdown_time_s);
    (void)fprintf(f, "final_mode: %s\n", adcs_mode_name((adcs_mode_t)s->final_mode));
    (void)fprintf(f, "safe_entries: %u\n", s->safe_entries);
    (void)fprintf(f, "refused_steps: %u\n", s->refused_steps);
    (void)fprintf(f, "nees_att_mean: %.3f\n", s->nees_att_mean);
    (void)fprintf(f, "nees_att_count: %ld\n", s->nees_att_count);
    /* what the plots mark: the wheels' limit (the campaign's pass limit, else their top speed), the events */
    (void)fprintf(f, "wheel_limit_rpm: %.1f\n",
                  (sc->mc_wheel_limit_rpm > 0.0) ? sc->mc_wheel_limit_rpm
                                                 : (sc->adcs.wheels.max_speed_radps / ADCS_RADPS_PER_RPM));
    for (uint32_t k = 0U; k < sc->n_events; k++) {
        char label[96];
        sim_event_label(&sc->events[k], label, sizeof(label));
        (void)fprintf(f, "event: %.2f %s\n", sc->events[k].t_s, label);
    }
    if (s->mc_runs > 0U) {
        unsigned k;
        (void)fprintf(f, "mc_runs: %u\nmc_pass: %u\nsuccess_rate: %.4f\n", s->mc_runs, s->mc_pass,
                      (double)s->mc_pass / (double)s->mc_runs);
        (void)fprintf(f, "settle_time_s_p50_p95_max: %.2f %.2f %.2f\n", s->mc_settle_s[0], s->mc_settle_s[1],
                      s->mc_settle_s[2]);
        (void)fprintf(f, "max_point_err_deg_p50_p95_max: %.4f %.4f %.4f\n", s->mc_point_deg[0], s->mc_point_deg[1],
                      s->mc_point_deg[2]);
        (void)fprintf(f, "max_wheel_rpm_p50_p95_max: %.1f %.1f %.1f\n", s->mc_wheel_rpm[0], s->mc_wheel_rpm[1],
                      s->mc_wheel_rpm[2]);
        (void)fprintf(f, "com_residual_um_p50_p95_max: %.3f %.3f %.3f\n", s->mc_com_residual_um[0],
                      s->mc_com_residual_um[1], s->mc_com_residual_um[2]);
        for (k = 0U; (k < s->mc_failed) && (k < 8U); k++) {
            (void)fprintf(f, "failed_run_seed: %llu\n", (unsigned long long)s->mc_failed_seed[k]);
        }
    }
    if ((sc->report == SIM_REPORT_BIAS_TABLE) && (s->bias_table_rows > 0)) {
        const adcs_vec3_t *b = &sc->sensors.mag_bias_nT;
        (void)fprintf(f, "\nbias estimation error (estimate - true), the layout of the paper's Table 1:\n");
        (void)fprintf(f, "%8s | %10s %10s %10s | %9s %9s %9s\n", "time [s]", "abs x [nT]", "abs y [nT]",
                      "abs z [nT]", "rel x [%]", "rel y [%]", "rel z [%]");
        for (i = 0; i < s->bias_table_rows; i++) {
            const double *e = s->bias_table_err_nT[i];
            (void)fprintf(f, "%8.0f | %10.2f %10.2f %10.2f | %9.3f %9.3f %9.3f\n", s->bias_table_t_s[i], e[0],
                          e[1], e[2], 100.0 * fabs(e[0]) / fmax(fabs(b->v[0]), 1e-9),
                          100.0 * fabs(e[1]) / fmax(fabs(b->v[1]), 1e-9), 100.0 * fabs(e[2]) / fmax(fabs(b->v[2]), 1e-9));
        }
    }
}

/* ---- a campaign in shards ------------------------------------------------------------ */

#define SHARD_MAGIC "adcs-sim shard 1"

/** The probe that tells one build's layout of the records from another's: the record's size and a double's bytes. */
static void shard_layout(char *buf, size_t n)
{
    const double probe = 1.0 / 3.0;
    uint64_t bits;

    (void)memcpy(&bits, &probe, sizeof(bits));
    (void)snprintf(buf, n, "layout %u %016llx", (unsigned)sizeof(sim_summary_t), (unsigned long long)bits);
}

/** Whether two shards' scenario texts are of one campaign: equal but for the lines a shard may differ in
 *  (its runs, its first run, its processes). */
static bool same_campaign(const char *a, const char *b)
{
    static const char *const OWN[3] = {"monte_carlo_runs = ", "mc_first_run = ", "mc_jobs = "};
    const char *text[2] = {a, b};
    size_t len[2] = {0U, 0U};
    bool same = true;

    while (same && ((*text[0] != '\0') || (*text[1] != '\0'))) {
        for (size_t t = 0U; t < 2U; t++) { /* the next line of each that is not a shard's own */
            bool own = true;
            while (own && (*text[t] != '\0')) {
                const char *end = strchr(text[t], '\n');
                len[t] = (end != NULL) ? (size_t)(end - text[t] + 1) : strlen(text[t]);
                own = false;
                for (size_t k = 0U; k < 3U; k++) {
                    own = own || (strncmp(text[t], OWN[k], strlen(OWN[k])) == 0);
                }
                if (own) {
                    text[t] += len[t];
                    len[t] = 0U;
                }
            }
        }
        same = (len[0] == len[1]) && (memcmp(text[0], text[1], len[0]) == 0);
        text[0] += len[0];
        text[1] += len[1];
        len[0] = 0U;
        len[1] = 0U;
    }
    return same;
}

int sim_run_shard(const sim_scenario_t *sc, const char *path, char *err, size_t err_len)
{
    sim_summary_t *all;
    char layout[64];
    char *text = NULL;
    size_t text_len = 0U;
    FILE *m;
    FILE *f;
    int rc;

    if (sc->mc_runs == 0U) {
        (void)snprintf(err, err_len, "a shard is a Monte Carlo campaign's runs: monte_carlo_runs (--runs) is 0");
        return -1;
    }
    all = calloc(sc->mc_runs, sizeof(*all));
    if (all == NULL) {
        (void)snprintf(err, err_len, "out of memory for %u runs", sc->mc_runs);
        return -1;
    }
    rc = mc_run_all(sc, NULL, all, err, err_len);
    m = (rc == 0) ? open_memstream(&text, &text_len) : NULL;
    if ((rc == 0) && (m != NULL)) {
        sim_scenario_print(m, sc);
        rc = (fclose(m) == 0) ? 0 : -1;
    } else if (rc == 0) {
        rc = -1;
    } else {
        /* the runs failed: err says why */
    }
    if (rc == 0) {
        f = fopen(path, "wb");
        if (f == NULL) {
            (void)snprintf(err, err_len, "%s: cannot write: %s", path, strerror(errno));
            rc = -1;
        } else {
            shard_layout(layout, sizeof(layout));
            (void)fprintf(f, "%s\n%s\nfirst_run %u runs %u config %zu\n", SHARD_MAGIC, layout, sc->mc_first_run,
                          sc->mc_runs, text_len);
            (void)fwrite(text, 1U, text_len, f);
            for (uint32_t r = 0U; r < sc->mc_runs; r++) {
                uint32_t run = sc->mc_first_run + r;
                (void)fwrite(&run, sizeof(run), 1U, f);
                (void)fwrite(&all[r], sizeof(all[r]), 1U, f);
            }
            if ((ferror(f) != 0) || (fclose(f) != 0)) {
                (void)snprintf(err, err_len, "%s: write failed: %s", path, strerror(errno));
                rc = -1;
            }
        }
    }
    free(text);
    free(all);
    return rc;
}

/** One shard read whole: its first run, its runs, its scenario text (malloc'd) and records (malloc'd). */
typedef struct {
    uint32_t first;
    uint32_t n;
    char *config;
    sim_summary_t *runs;
    const char *path;
} shard_t;

static int read_shard(const char *path, shard_t *s, char *err, size_t err_len)
{
    char magic[64];
    char layout[64];
    char want[64];
    size_t config_len = 0U;
    FILE *f = fopen(path, "rb");
    int rc = 0;

    (void)memset(s, 0, sizeof(*s));
    s->path = path;
    if (f == NULL) {
        (void)snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    shard_layout(want, sizeof(want));
    if ((fgets(magic, sizeof(magic), f) == NULL) || (strcmp(magic, SHARD_MAGIC "\n") != 0)) {
        (void)snprintf(err, err_len, "%s: not a shard of adcs-sim (adcs-sim --shard writes them)", path);
        rc = -1;
    } else if ((fgets(layout, sizeof(layout), f) == NULL) || (strncmp(layout, want, strlen(want)) != 0)) {
        (void)snprintf(err, err_len, "%s: written by another build of adcs-sim (%.40s; this one: %s): merge with the "
                                     "build that ran it", path, layout, want);
        rc = -1;
    } else if ((fscanf(f, "first_run %u runs %u config %zu", &s->first, &s->n, &config_len) != 3) ||
               (fgetc(f) != '\n') || (s->n == 0U) || (config_len > 1000000U)) {
        (void)snprintf(err, err_len, "%s: a malformed shard header", path);
        rc = -1;
    } else {
        s->config = calloc(config_len + 1U, 1U);
        s->runs = calloc(s->n, sizeof(*s->runs));
        if ((s->config == NULL) || (s->runs == NULL) || (fread(s->config, 1U, config_len, f) != config_len)) {
            (void)snprintf(err, err_len, "%s: truncated", path);
            rc = -1;
        }
        for (uint32_t r = 0U; (rc == 0) && (r < s->n); r++) {
            uint32_t run = 0U;
            if ((fread(&run, sizeof(run), 1U, f) != 1U) || (fread(&s->runs[r], sizeof(s->runs[r]), 1U, f) != 1U)) {
                (void)snprintf(err, err_len, "%s: truncated at run %u of %u", path, r, s->n);
                rc = -1;
            } else if (run != (s->first + r)) {
                (void)snprintf(err, err_len, "%s: run %u where run %u belongs", path, run, s->first + r);
                rc = -1;
            } else {
                /* the record */
            }
        }
        if ((rc == 0) && (fgetc(f) != EOF)) {
            (void)snprintf(err, err_len, "%s: data after its last run", path);
            rc = -1;
        }
    }
    (void)fclose(f);
    return rc;
}

static int cmp_shard(const void *a, const void *b)
{
    const shard_t *x = a;
    const shard_t *y = b;
    return (x->first < y->first) ? -1 : ((x->first > y->first) ? 1 : 0);
}

int sim_mc_merge(const char *const *paths, size_t n_paths, sim_scenario_t *sc, sim_summary_t **all_out, char *err,
                 size_t err_len)
{
    shard_t *s = calloc((n_paths > 0U) ? n_paths : 1U, sizeof(*s));
    uint64_t total = 0U;
    int rc = (s != NULL) ? 0 : -1;

    *all_out = NULL;
    if (rc != 0) {
        (void)snprintf(err, err_len, "out of memory");
    } else if (n_paths == 0U) {
        (void)snprintf(err, err_len, "no shards to merge");
        rc = -1;
    } else {
        /* every shard whole */
    }
    for (size_t i = 0U; (rc == 0) && (i < n_paths); i++) {
        rc = read_shard(paths[i], &s[i], err, err_len);
    }
    if (rc == 0) {
        qsort(s, n_paths, sizeof(*s), cmp_shard);
        for (size_t i = 0U; (rc == 0) && (i < n_paths); i++) {
            if (!same_campaign(s[0].config, s[i].config)) {
                (void)snprintf(err, err_len, "%s and %s: shards of different campaigns (their scenarios differ)",
                               s[0].path, s[i].path);
                rc = -1;
            } else if (s[i].first != total) {
                (void)snprintf(err, err_len, "%s: starts at run %u where run %llu is next (%s)", s[i].path,
                               s[i].first, (unsigned long long)total,
                               (s[i].first < total) ? "two shards hold the same runs" : "runs are missing");
                rc = -1;
            } else {
                total += s[i].n;
            }
        }
        if ((rc == 0) && (total > 4000000000ULL)) {
            (void)snprintf(err, err_len, "more than 4e9 runs");
            rc = -1;
        }
    }
    if (rc == 0) {
        FILE *m = fmemopen(s[0].config, strlen(s[0].config), "r");
        sim_scenario_default(sc);
        if ((m == NULL) || (sim_scenario_read(sc, m, s[0].path, err, err_len) != 0)) {
            rc = -1;
        }
        if (m != NULL) {
            (void)fclose(m);
        }
    }
    if (rc == 0) {
        sim_summary_t *all = calloc((size_t)total, sizeof(*all));
        size_t at = 0U;
        if (all == NULL) {
            (void)snprintf(err, err_len, "out of memory for %llu runs", (unsigned long long)total);
            rc = -1;
        } else {
            for (size_t i = 0U; i < n_paths; i++) {
                (void)memcpy(&all[at], s[i].runs, s[i].n * sizeof(*all));
                at += s[i].n;
            }
            sc->mc_runs = (uint32_t)total;
            sc->mc_first_run = 0U;
            *all_out = all;
        }
    }
    for (size_t i = 0U; (s != NULL) && (i < n_paths); i++) {
        free(s[i].config);
        free(s[i].runs);
    }
    free(s);
    return rc;
}
