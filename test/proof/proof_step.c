/**
 * @file proof_step.c
 * @brief The entry point of `make proof` (Frama-C's EVA, doc/proof.md): not a test program, never
 *        compiled into one.
 *
 * proof_main() initialises an adcs_t with the defaults and runs adcs_step() once on an input whose
 * every field ranges over all its values: each double over every finite double (and, with
 * PROOF_NONFINITE defined, over NaN and both infinities too), each flag over both values, each
 * enumeration and counter over every value of its storage. tools/proof.py runs it twice: finite inputs
 * with an alarm for every non-finite result, and non-finite inputs without that alarm (EVA takes the
 * mere reading of a NaN for an alarm when it is on).
 */
#include "adcs/adcs.h"

#include <float.h>
#include <limits.h>
#include <stdint.h>
#include <string.h>

#include "__fc_builtin.h"

static adcs_t state;
static adcs_input_t in;
static adcs_output_t out;

#ifdef PROOF_NONFINITE
/** A double from its IEEE 754 bits (no arithmetic makes the special values). */
static double from_bits(uint64_t bits)
{
    double x;
    (void)memcpy(&x, &bits, sizeof(x));
    return x;
}
#endif

/** Any double the configuration admits (see the file's comment). */
static double any_double(void)
{
    double x = Frama_C_double_interval(-DBL_MAX, DBL_MAX);
#ifdef PROOF_NONFINITE
    switch (Frama_C_interval(0, 3)) {
    case 0: x = from_bits(0x7FF8000000000000ULL); break; /* NaN */
    case 1: x = from_bits(0x7FF0000000000000ULL); break; /* +infinity */
    case 2: x = from_bits(0xFFF0000000000000ULL); break; /* -infinity */
    default: break;
    }
#endif
    return x;
}

static void any_vec3(adcs_vec3_t *v)
{
    for (int i = 0; i < 3; i++) {
        v->v[i] = any_double();
    }
}

static bool any_bool(void)
{
    return Frama_C_interval(0, 1) != 0;
}

static int any_int(void)
{
    return Frama_C_interval(INT_MIN, INT_MAX);
}

static void any_input(adcs_input_t *x)
{
    x->t_s = any_double();
    any_vec3(&x->gyro_B_radps);
    any_vec3(&x->accel_B_mps2);
    any_vec3(&x->mag_B_nT);
    any_vec3(&x->sun_B);
    for (int i = 0; i < (int)ADCS_WHEELS_MAX; i++) {
        x->wheel_radps[i] = any_double();
    }
    x->gyro_t_s = any_double();
    x->accel_t_s = any_double();
    x->mag_t_s = any_double();
    x->sun_t_s = any_double();
    x->wheel_t_s = any_double();
    x->gyro_valid = any_bool();
    x->accel_valid = any_bool();
    x->mag_valid = any_bool();
    x->sun_valid = any_bool();
    x->wheel_valid = any_bool();
    x->has_command = any_bool();
    x->command.kind = (adcs_cmd_kind_t)any_int();
    x->command.id = Frama_C_unsigned_int_interval(0U, UINT_MAX);
    x->command.mode = (adcs_mode_t)any_int();
    for (int i = 0; i < 4; i++) {
        x->command.q_target_RN.q[i] = any_double();
    }
    x->command.euler_target.roll_rad = any_double();
    x->command.euler_target.pitch_rad = any_double();
    x->command.euler_target.yaw_rad = any_double();
    x->command.slew_rate_radps = any_double();
    x->command.estimator = (adcs_estimator_t)any_int();
    any_vec3(&x->command.masses_moved_mm);
}

void proof_main(void)
{
    adcs_config_field_t bad = ADCS_CFG_OK;

    if (adcs_init(&state, NULL, &bad) == ADCS_OK) {
        any_input(&in);
        (void)adcs_step(&state, &in, &out);
    }
}
