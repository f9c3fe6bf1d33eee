/**
 * @file adcs_kalman.h
 * @brief The filters' Kalman kernels. Private to the library (not installed).
 *
 * adcs_matn_kalman_gain() and adcs_matn_joseph() check every input for finiteness before they compute.
 * A filter's own call needs no such check: its covariance is finite (every update and prediction
 * commits only a finite one) and a non-finite H or R makes H P H^T + R, the gain or the result
 * non-finite, which these kernels check. They are the public functions' arithmetic, bit for bit,
 * with the checks of the result only: ADCS_ERR_NANINF or ADCS_ERR_SINGULAR as the public function
 * would return them, and nothing written on failure. The pointers must not be NULL and the
 * dimensions within 1..ADCS_MATN_MAX (the callers' own constants).
 */
#ifndef ADCS_KALMAN_H
#define ADCS_KALMAN_H

#include <stddef.h>

#include "adcs/adcs_math.h"

/** adcs_matn_kalman_gain() without the checks of its inputs (l_s may be NULL). */
adcs_status_t adcs_kalman_gain(const double *p, const double *h, const double *r, size_t n, size_t m, double *k,
                               double *l_s);

/** adcs_matn_joseph() without the checks of its inputs (p_out may alias p). */
adcs_status_t adcs_kalman_joseph(const double *p, const double *k, const double *h, const double *r, size_t n,
                                 size_t m, double *p_out);

/**
 * (P + P^T) / 2 in place, adcs_matn_symmetrise()'s numbers; ADCS_ERR_NANINF when the result is not
 * finite (p is then symmetrised all the same: the callers' scratch).
 */
adcs_status_t adcs_kalman_symmetrise(double *p, size_t n);

/**
 * The Cholesky factor of a finite n x n a into l (its upper triangle zero), adcs_matn_cholesky()'s
 * numbers and status (ADCS_ERR_SINGULAR when a is not positive definite) without its n x n copy on the
 * stack: l is written on failure too (the caller's scratch) and may be a itself. The validation of
 * the configurations uses it to ask whether a matrix is positive definite.
 */
adcs_status_t adcs_kalman_cholesky(const double *a, size_t n, double *l);

#endif /* ADCS_KALMAN_H */
