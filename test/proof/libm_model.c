/**
 * @file libm_model.c
 * @brief Models of the libm functions that Frama-C 25's libc declares without a specification
 *        (doc/proof.md): given no contract, EVA takes any double for their result. Used by `make proof`
 *        only, never compiled into the library or a test program.
 *
 * fmin and fmax are C99's (7.12.12): a NaN argument gives the other, and of two equal arguments either
 * may be returned (so -0 and +0 both, as the standard leaves it). hypot is modelled as
 * big sqrt(1 + (small / big)^2), without the overflow of x^2 + y^2: it overflows only where the true
 * value exceeds DBL_MAX by less than the model's rounding, a few ulps from libm's, which EVA's intervals
 * cover many times over.
 */
#include <math.h>

#include "__fc_builtin.h"

/** C99's choice for fmin and fmax: the other for a NaN argument, either of two equal ones, else x when x_wins. */
static double pick(double x, double y, int x_wins)
{
    double r;

    if (isnan(x)) {
        r = y;
    } else if (isnan(y)) {
        r = x;
    } else if (x == y) {
        r = (Frama_C_nondet(0, 1) != 0) ? x : y;
    } else {
        r = (x_wins != 0) ? x : y;
    }
    return r;
}

double fmax(double x, double y)
{
    return pick(x, y, x > y);
}

double fmin(double x, double y)
{
    return pick(x, y, x < y);
}

double hypot(double x, double y)
{
    double ax = fabs(x);
    double ay = fabs(y);
    double r;

    if (isinf(ax) || isinf(ay)) {
        r = HUGE_VAL; /* C99 F.9.4.3: even with a NaN */
    } else if (isnan(ax) || isnan(ay)) {
        r = ax + ay;
    } else {
        double big = (ax > ay) ? ax : ay;
        double small = (ax > ay) ? ay : ax;
        if (big == 0.0) {
            r = 0.0;
        } else {
            double q = small / big; /* in [0, 1] */
            r = big * sqrt(1.0 + (q * q));
        }
    }
    return r;
}
