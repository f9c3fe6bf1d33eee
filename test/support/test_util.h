/**
 * @file test_util.h
 * @brief CMocka helpers shared by the unit tests.
 *
 * CMocka 1.1.5's assert_float_equal compares in float and passes a 1e-9
 * difference at a 1e-12 tolerance; these compare in double and print both
 * values to 17 significant digits on failure.
 */
#ifndef TEST_UTIL_H
#define TEST_UTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "adcs/adcs_quat.h"

/** Fail unless |actual - expected| <= tol (NaN always fails). */
#define assert_close(actual, expected, tol) \
    test_assert_close((actual), (expected), (tol), #actual, __FILE__, __LINE__)

/** Fail unless every component of two 3-vectors agrees within tol. */
#define assert_vec3_close(actual, expected, tol) \
    test_assert_vec3_close((actual), (expected), (tol), #actual, __FILE__, __LINE__)

/** Fail unless every element of two 3x3 matrices agrees within tol. */
#define assert_mat3_close(actual, expected, tol) \
    test_assert_mat3_close((actual), (expected), (tol), #actual, __FILE__, __LINE__)

/** Fail unless two quaternions agree within tol component-wise (q and -q differ). */
#define assert_quat_close(actual, expected, tol) \
    test_assert_quat_close((actual), (expected), (tol), #actual, __FILE__, __LINE__)

/** Fail unless a status equals the expected one, naming both. */
#define assert_status(actual, expected) \
    test_assert_status((actual), (expected), #actual, __FILE__, __LINE__)

void test_assert_close(double actual, double expected, double tol, const char *expr,
                       const char *file, int line);
void test_assert_vec3_close(adcs_vec3_t actual, adcs_vec3_t expected, double tol, const char *expr,
                            const char *file, int line);
void test_assert_mat3_close(adcs_mat3_t actual, adcs_mat3_t expected, double tol, const char *expr,
                            const char *file, int line);
void test_assert_quat_close(adcs_quat_t actual, adcs_quat_t expected, double tol, const char *expr,
                            const char *file, int line);
void test_assert_status(adcs_status_t actual, adcs_status_t expected, const char *expr,
                        const char *file, int line);

/** Largest element-wise |a - b|. */
double test_mat3_maxdiff(adcs_mat3_t a, adcs_mat3_t b);

/**
 * One bound of a configuration, for the tables that try each one: the field (its offset in the
 * configuration struct, a double or a uint32_t), the value written into it, and the status the
 * module's initialisation must answer with.
 */
typedef struct {
    const char *name;      /**< the field, for the failure message */
    size_t off;            /**< offsetof(config type, field) */
    bool is_u32;           /**< the field is a uint32_t (else a double) */
    double value;          /**< written into it */
    adcs_status_t want;    /**< what the initialisation answers */
} test_bound_t;

/** Write the case's value into cfg at the case's offset. */
void test_bound_apply(void *cfg, const test_bound_t *b);

#endif /* TEST_UTIL_H */
