#!/bin/sh
# cases: 4 (the gate fails the stage on fewer: tools/gate.sh)
# The README's "Using the library" snippet, as a reader would copy it: extracted from README.md,
# compiled with the project's strict flags against inc/, linked with the library and a stub HAL
# (a table at rest, every sample stamped with the step's time), and run for 20 periods: it prints
# the mode each period. Usage: test/cli/readme.sh BUILD_DIR
set -u
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  readme $1"; }
bad() { echo "FAIL  readme $1: $2"; }

awk '/^## Using the library/ { inside = 1; next } inside && /^```c$/ { code = 1; next }
     code && /^```$/ { exit } code { print }' README.md > "$tmp/snippet.c"
if [ -s "$tmp/snippet.c" ]; then ok extracted; else bad extracted "no C block under '## Using the library'"; exit 0; fi

cat > "$tmp/hal.c" <<'C'
#include <stdlib.h>
#include "adcs/adcs.h"
static double t_s = 7.9e8;
static int periods;
double clock_utc_j2000_s(void) { return t_s; }
void read_gyro(adcs_vec3_t *w, double *t, bool *v) { *w = adcs_vec3(0.0, 0.0, 0.0); *t = t_s; *v = true; }
void read_accel(adcs_vec3_t *f, double *t, bool *v) { *f = adcs_vec3(0.0, 0.0, -9.80665); *t = t_s; *v = true; }
void read_mag(adcs_vec3_t *b, double *t, bool *v) { *b = adcs_vec3(26000.0, 2000.0, 37000.0); *t = t_s; *v = true; }
void read_sun(adcs_vec3_t *u, double *t, bool *v) { *u = adcs_vec3(0.0, 0.0, -1.0); *t = t_s; *v = false; }
void read_tachometers(double w[3], double *t, bool *v) { w[0] = w[1] = w[2] = 0.0; *t = t_s; *v = true; }
void write_wheel_torques(const double torque_Nm[3]) { (void)torque_Nm; }
void wait_for_next_period(void) { t_s += 0.1; if (++periods == 20) { exit(0); } }
C
flags="-std=c99 -pedantic -Wall -Wextra -Werror -Wconversion -Wshadow -Wstrict-prototypes -Iinc"
if cc $flags -c "$tmp/snippet.c" -o "$tmp/snippet.o" 2> "$tmp/cc.log"; then ok compiles; else
    bad compiles "$(cat "$tmp/cc.log")"; exit 0; fi
if cc -std=c99 -Iinc -c "$tmp/hal.c" -o "$tmp/hal.o" 2> "$tmp/cc.log" &&
    cc "$tmp/snippet.o" "$tmp/hal.o" "$build/lib/libadcs.a" -lm -o "$tmp/snippet" 2> "$tmp/cc.log"; then
    ok links; else bad links "$(cat "$tmp/cc.log")"; exit 0; fi
"$tmp/snippet" > "$tmp/out" 2>&1
n=$(grep -c '^standby roll ' "$tmp/out")
if [ "$n" -eq 20 ] && ! grep -q 'refused' "$tmp/out"; then ok runs; else bad runs "$(head -n 5 "$tmp/out")"; fi
