/**
 * @file test_util.c
 * @brief CMocka helpers shared by the unit tests.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

void test_assert_close(double actual, double expected, double tol, const char *expr,
                       const char *file, int line)
{
    if (!(fabs(actual - expected) <= tol)) {
        print_error("%s = %.17g, expected %.17g within %.3g (off by %.3g)\n", expr, actual,
                    expected, tol, fabs(actual - expected));
        _fail(file, line);
    }
}

void test_assert_vec3_close(adcs_vec3_t actual, adcs_vec3_t expected, double tol, const char *expr,
                            const char *file, int line)
{
    int i;

    for (i = 0; i < 3; i++) {
        if (!(fabs(actual.v[i] - expected.v[i]) <= tol)) {
            print_error("%s[%d] = %.17g, expected %.17g within %.3g\n", expr, i, actual.v[i],
                        expected.v[i], tol);
            _fail(file, line);
        }
    }
}

void test_assert_mat3_close(adcs_mat3_t actual, adcs_mat3_t expected, double tol, const char *expr,
                            const char *file, int line)
{
    int i;
    int j;

    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            if (!(fabs(actual.m[i][j] - expected.m[i][j]) <= tol)) {
                print_error("%s[%d][%d] = %.17g, expected %.17g within %.3g\n", expr, i, j,
                            actual.m[i][j], expected.m[i][j], tol);
                _fail(file, line);
            }
        }
    }
}

void test_assert_quat_close(adcs_quat_t actual, adcs_quat_t expected, double tol, const char *expr,
                            const char *file, int line)
{
    int i;

    for (i = 0; i < 4; i++) {
        if (!(fabs(actual.q[i] - expected.q[i]) <= tol)) {
            print_error("%s.q[%d] = %.17g, expected %.17g within %.3g\n", expr, i, actual.q[i],
                        expected.q[i], tol);
            _fail(file, line);
        }
    }
}

void test_assert_status(adcs_status_t actual, adcs_status_t expected, const char *expr,
                        const char *file, int line)
{
    if (actual != expected) {
        print_error("%s returned status %d, expected %d\n", expr, (int)actual, (int)expected);
        _fail(file, line);
    }
}

void test_bound_apply(void *cfg, const test_bound_t *b)
{
    uint8_t *p = (uint8_t *)cfg + b->off;

    if (b->is_u32) {
        uint32_t u = (uint32_t)b->value;
        (void)memcpy(p, &u, sizeof(u));
    } else {
        (void)memcpy(p, &b->value, sizeof(b->value));
    }
}

double test_mat3_maxdiff(adcs_mat3_t a, adcs_mat3_t b)
{
    double d = 0.0;
    int i;
    int j;

    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            d = fmax(d, fabs(a.m[i][j] - b.m[i][j]));
        }
    }
    return d;
}
