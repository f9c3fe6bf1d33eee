/**
 * @file adcs_env.c
 * @brief adcs-env: a batch calculator of the environment models (the IGRF-14
 *        field and the Sun) over rows read from standard input. Host only.
 */
#define _POSIX_C_SOURCE 200809L /* strtok_r */

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs/adcs_igrf.h"
#include "adcs/adcs_sun.h"
#include "adcs/adcs_time.h"
#include "sim_scenario.h"

#define DEG (ADCS_PI / 180.0)
#define LINE_CAP 1024
#define MAX_FIELDS 8

static const char USAGE[] =
    "usage: adcs-env igrf [--geocentric]\n"
    "       adcs-env sun [--site LAT_DEG,LON_DEG,ALT_KM]\n"
    "       adcs-env --help\n"
    "\n"
    "Reads rows from standard input and writes CSV to standard output: one header\n"
    "row, then one row per accepted input row, numbers to 17 significant digits.\n"
    "Fields are separated by commas or white space; blank lines and lines whose\n"
    "first non-blank character is '#' are skipped.\n"
    "\n"
    "  igrf               rows: decimal_year lat_deg lon_deg alt_km\n"
    "                     (WGS-84 geodetic latitude, east longitude, height above\n"
    "                     the ellipsoid)\n"
    "                     out:  year,lat_deg,lon_deg,alt_km,x_nT,y_nT,z_nT\n"
    "                     (IGRF-14 to degree 13; X north, Y east, Z down, geodetic)\n"
    "  igrf --geocentric  rows: decimal_year r_km colat_deg lon_deg\n"
    "                     out:  year,r_km,colat_deg,lon_deg,br_nT,btheta_nT,bphi_nT\n"
    "  sun                rows: jd_utc, or a UTC time YYYY-MM-DDTHH:MM:SS[.s]\n"
    "                     out:  jd_utc,x,y,z,dist_au (a UTC row's Julian date computed)\n"
    "                     (geocentric unit vector to the Sun in GCRS/EME2000, distance)\n"
    "  sun --site LAT_DEG,LON_DEG,ALT_KM\n"
    "                     rows: jd_utc, or a UTC time YYYY-MM-DDTHH:MM:SS[.s]\n"
    "                     out:  jd_utc,n,e,d,az_deg,el_deg\n"
    "                     (unit vector from the site to the Sun in local NED;\n"
    "                     azimuth from north toward east; elevation without refraction)\n"
    "\n"
    "Domain: IGRF years 1900.0-2030.0, latitude -90..90 deg, height -10..10000 km,\n"
    "radius 6346.752..16378.137 km, colatitude 0..180 deg; Sun 1900-2100 (JD\n"
    "2415020.5-2488069.5). Time is UTC; UT1 and TT are taken as UTC.\n"
    "\n"
    "A row that does not parse or lies outside the domain is reported on standard\n"
    "error with its line number and the reason, and gives no output row. Input\n"
    "fields are echoed as written.\n"
    "Exit status: 0 when every row was accepted, 1 when any was rejected,\n"
    "2 for a bad command line.\n";

typedef enum { MODE_IGRF, MODE_IGRF_GEOCENTRIC, MODE_SUN, MODE_SUN_SITE } env_mode_t;

/**
 * Split a line into numeric fields; returns the count or -1 with a reason.
 * text[i] (when not NULL) keeps each field as written, for the echo.
 */
static int parse_fields(char *line, double *out, const char **text, int cap, char *why,
                        size_t why_len)
{
    int n = 0;
    char *save = NULL;
    char *tok = strtok_r(line, ", \t\r\n", &save);

    while (tok != NULL) {
        char *end = NULL;
        double v;
        if (n == cap) {
            (void)snprintf(why, why_len, "too many fields (more than %d)", cap);
            return -1;
        }
        errno = 0;
        v = strtod(tok, &end);
        if ((end == tok) || (*end != '\0')) {
            (void)snprintf(why, why_len, "field %d '%.40s' is not a number", n + 1, tok);
            return -1;
        }
        if ((errno == ERANGE) || !isfinite(v)) {
            (void)snprintf(why, why_len, "field %d '%.40s' is not a finite number", n + 1, tok);
            return -1;
        }
        out[n] = v;
        if (text != NULL) {
            text[n] = tok;
        }
        n++;
        tok = strtok_r(NULL, ", \t\r\n", &save);
    }
    return n;
}

/** Which documented limit a row breaks, or NULL when it is inside the domain. */
static const char *domain_reason(env_mode_t mode, const double *f)
{
    const char *r = NULL;

    if ((mode == MODE_IGRF) || (mode == MODE_IGRF_GEOCENTRIC)) {
        if ((f[0] < 1900.0) || (f[0] > 2030.0)) {
            r = "year outside the model's 1900.0-2030.0";
        } else if ((mode == MODE_IGRF) && (fabs(f[1]) > 90.0)) {
            r = "latitude outside -90..90 deg";
        } else if ((mode == MODE_IGRF) && ((f[3] < -10.0) || (f[3] > 10000.0))) {
            r = "height outside -10..10000 km";
        } else if ((mode == MODE_IGRF_GEOCENTRIC) && ((f[1] < 6346.752) || (f[1] > 16378.137))) {
            r = "radius outside 6346.752..16378.137 km";
        } else if ((mode == MODE_IGRF_GEOCENTRIC) && ((f[2] < 0.0) || (f[2] > 180.0))) {
            r = "colatitude outside 0..180 deg";
        } else {
            /* inside */
        }
    } else if ((f[0] < 2415020.5) || (f[0] > 2488069.5)) {
        r = "Julian date outside 2415020.5..2488069.5 (1900-2100)";
    } else {
        /* inside */
    }
    return r;
}

int main(int argc, char **argv)
{
    env_mode_t mode;
    adcs_geodetic_t site = {0.0, 0.0, 0.0};
    adcs_igrf_coeffs_t model;
    double model_year = (double)NAN;
    char line[LINE_CAP];
    long lineno = 0;
    int rejected = 0;

    model.ready = false;
    if ((argc == 2) && (strcmp(argv[1], "--help") == 0)) {
        (void)fputs(USAGE, stdout);
        return 0;
    }
    if ((argc == 2) && (strcmp(argv[1], "igrf") == 0)) {
        mode = MODE_IGRF;
    } else if ((argc == 3) && (strcmp(argv[1], "igrf") == 0) &&
               (strcmp(argv[2], "--geocentric") == 0)) {
        mode = MODE_IGRF_GEOCENTRIC;
    } else if ((argc == 2) && (strcmp(argv[1], "sun") == 0)) {
        mode = MODE_SUN;
    } else if ((argc == 4) && (strcmp(argv[1], "sun") == 0) && (strcmp(argv[2], "--site") == 0)) {
        double v[3];
        char why[128];
        char buf[256];
        adcs_vec3_t r;
        (void)snprintf(buf, sizeof(buf), "%s", argv[3]);
        if (parse_fields(buf, v, NULL, 3, why, sizeof(why)) != 3) {
            (void)fprintf(stderr, "adcs-env: --site takes LAT_DEG,LON_DEG,ALT_KM\n");
            return 2;
        }
        site.lat_rad = v[0] * DEG;
        site.lon_rad = v[1] * DEG;
        site.alt_m = v[2] * 1000.0;
        if (adcs_frames_geodetic_to_ecef(site, &r) != ADCS_OK) {
            (void)fprintf(stderr, "adcs-env: --site: latitude must be within -90..90 deg\n");
            return 2;
        }
        mode = MODE_SUN_SITE;
    } else {
        static const char *const COMMANDS[2] = {"igrf", "sun"};
        const char *near = (argc >= 2) ? sim_closest(argv[1], COMMANDS, 2U) : NULL;
        if (argc < 2) {
            (void)fprintf(stderr, "adcs-env: a command is needed: igrf or sun\n");
        } else if ((strcmp(argv[1], "igrf") == 0) || (strcmp(argv[1], "sun") == 0)) {
            (void)fprintf(stderr, "adcs-env: %s: unexpected arguments\n", argv[1]);
        } else if (near != NULL) {
            (void)fprintf(stderr, "adcs-env: unknown command %s; did you mean %s?\n", argv[1], near);
        } else {
            (void)fprintf(stderr, "adcs-env: unknown command %s (igrf or sun)\n", argv[1]);
        }
        (void)fputs("(adcs-env --help for the usage)\n", stderr);
        return 2;
    }

    switch (mode) {
    case MODE_IGRF:
        (void)puts("year,lat_deg,lon_deg,alt_km,x_nT,y_nT,z_nT");
        break;
    case MODE_IGRF_GEOCENTRIC:
        (void)puts("year,r_km,colat_deg,lon_deg,br_nT,btheta_nT,bphi_nT");
        break;
    case MODE_SUN:
        (void)puts("jd_utc,x,y,z,dist_au");
        break;
    default:
        (void)puts("jd_utc,n,e,d,az_deg,el_deg");
        break;
    }

    for (;;) {
        double f[MAX_FIELDS];
        const char *text[MAX_FIELDS];
        const char *outside;
        char why[160];
        const char *p = line;
        int want = ((mode == MODE_IGRF) || (mode == MODE_IGRF_GEOCENTRIC)) ? 4 : 1;
        int n;
        adcs_status_t st = ADCS_OK;
        sim_line_t got = sim_read_line(stdin, line, sizeof(line));

        if (got == SIM_LINE_END) {
            break;
        }
        lineno++;
        if (got == SIM_LINE_ERROR) {
            (void)fprintf(stderr, "adcs-env: reading the input: %s\n", strerror(errno));
            rejected = 1;
            break;
        }
        if (got != SIM_LINE_OK) {
            (void)fprintf(stderr, "adcs-env: line %ld: %s\n", lineno,
                          (got == SIM_LINE_NUL) ? "a NUL byte in the line" : "longer than 1022 characters");
            rejected = 1;
            continue;
        }
        while ((*p == ' ') || (*p == '\t') || (*p == '\r')) {
            p++;
        }
        if ((*p == '\0') || (*p == '#')) {
            continue;
        }
        {
            /* a Sun row may be a UTC time: its Julian date, and that is what the row echoes */
            adcs_utc_t u;
            char tail = '\0';
            if ((mode != MODE_IGRF) && (mode != MODE_IGRF_GEOCENTRIC) &&
                (sscanf(p, "%d-%d-%dT%d:%d:%lf %c", &u.year, &u.month, &u.day, &u.hour, &u.minute, &u.second,
                        &tail) == 6)) {
                double jd = 0.0;
                if (adcs_time_jd_from_utc(&u, &jd) != ADCS_OK) {
                    (void)fprintf(stderr, "adcs-env: line %ld: not a valid UTC time\n", lineno);
                    rejected = 1;
                    continue;
                }
                (void)snprintf(line, sizeof(line), "%.17g", jd);
            }
        }
        n = parse_fields(line, f, text, MAX_FIELDS, why, sizeof(why));
        if ((n >= 0) && (n != want)) {
            (void)snprintf(why, sizeof(why), "expected %d field%s, found %d", want,
                           (want == 1) ? "" : "s", n);
            n = -1;
        }
        if (n < 0) {
            (void)fprintf(stderr, "adcs-env: line %ld: %s\n", lineno, why);
            rejected = 1;
            continue;
        }
        outside = domain_reason(mode, f);
        if (outside != NULL) {
            (void)fprintf(stderr, "adcs-env: line %ld: %s\n", lineno, outside);
            rejected = 1;
            continue;
        }
        if ((mode == MODE_IGRF) || (mode == MODE_IGRF_GEOCENTRIC)) {
            adcs_vec3_t b;
            if (!(f[0] == model_year)) {
                st = adcs_igrf_set_time(&model, f[0]);
                model_year = (st == ADCS_OK) ? f[0] : (double)NAN;
            }
            if ((st == ADCS_OK) && (mode == MODE_IGRF)) {
                adcs_geodetic_t g;
                g.lat_rad = f[1] * DEG;
                g.lon_rad = f[2] * DEG;
                g.alt_m = f[3] * 1000.0;
                if (fabs(f[1]) > 90.0) {
                    st = ADCS_ERR_RANGE; /* and not a rounding of 90 * DEG */
                } else {
                    if (fabs(f[1]) == 90.0) {
                        g.lat_rad = (f[1] > 0.0) ? (0.5 * ADCS_PI) : (-0.5 * ADCS_PI);
                    }
                    st = adcs_igrf_geodetic(&model, g, &b);
                }
            } else if (st == ADCS_OK) {
                double colat = ((f[2] == 180.0) ? ADCS_PI : (f[2] * DEG));
                st = adcs_igrf_geocentric(&model, f[1] * 1000.0, colat, f[3] * DEG, &b);
            } else {
                /* the year was rejected */
            }
            if (st == ADCS_OK) {
                (void)printf("%s,%s,%s,%s,%.17g,%.17g,%.17g\n", text[0], text[1], text[2], text[3],
                             b.v[0], b.v[1], b.v[2]);
            }
        } else if (mode == MODE_SUN) {
            adcs_vec3_t u;
            double d;
            st = adcs_sun_gcrs(f[0], &u, &d);
            if (st == ADCS_OK) {
                (void)printf("%s,%.17g,%.17g,%.17g,%.17g\n", text[0], u.v[0], u.v[1], u.v[2], d);
            }
        } else {
            adcs_sun_site_t s;
            st = adcs_sun_site(f[0], site, &s);
            if (st == ADCS_OK) {
                (void)printf("%s,%.17g,%.17g,%.17g,%.17g,%.17g\n", text[0], s.u_NED.v[0],
                             s.u_NED.v[1], s.u_NED.v[2], s.az_rad / DEG, s.el_rad / DEG);
            }
        }
        if (st != ADCS_OK) {
            (void)fprintf(stderr, "adcs-env: line %ld: rejected by the model (status %d)\n", lineno,
                          (int)st);
            rejected = 1;
        }
    }
    return rejected;
}
