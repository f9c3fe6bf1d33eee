/**
 * @file adcs_math.h
 * @brief Status codes, 3-vectors, 3x3 matrices and small fixed-size matrices.
 *
 * The lowest floor of libadcs: everything above it uses these types and the
 * status code. No allocation, no global state, every function reentrant.
 *
 * Conventions (see doc/conventions.md):
 * - All quantities are double precision. Units are those of the caller; this
 *   module is unit-agnostic.
 * - `adcs_mat3_t` is stored row-major: `m[row][col]`.
 * - The n x m matrices of the `adcs_matn_` family are plain row-major double
 *   arrays, element (i, j) at `a[i * cols + j]`, with 1 <= rows, cols <=
 *   ADCS_MATN_MAX. Their outputs may alias their inputs: every result is built
 *   in a local buffer and written only when the call succeeds.
 * - A function that can fail returns `adcs_status_t` and writes its outputs
 *   only on ADCS_OK; on any other status the outputs are left untouched.
 */
#ifndef ADCS_MATH_H
#define ADCS_MATH_H

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Status returned by every libadcs function that can fail. */
typedef enum {
    ADCS_OK = 0,             /**< Success; outputs written. */
    ADCS_ERR_NULL = 1,       /**< A required pointer argument was NULL. */
    ADCS_ERR_NANINF = 2,     /**< An input (or the result) was NaN or infinite. */
    ADCS_ERR_RANGE = 3,      /**< An input or a dimension was outside its valid range. */
    ADCS_ERR_SINGULAR = 4,   /**< A matrix was singular or not positive definite. */
    ADCS_ERR_DEGENERATE = 5, /**< The geometry does not determine the result (e.g. zero-length vector). */
    ADCS_ERR_NOT_INIT = 6    /**< The object was used before a successful init. */
} adcs_status_t;

/** A 3-vector; the frame and unit are stated by the name of each variable. */
typedef struct {
    double v[3]; /**< Components x, y, z. */
} adcs_vec3_t;

/** A 3x3 matrix, row-major: `m[row][col]`. */
typedef struct {
    double m[3][3]; /**< Elements, row-major. */
} adcs_mat3_t;

/** Largest row or column count accepted by the `adcs_matn_` functions. */
#define ADCS_MATN_MAX 9U

/** pi, to double precision. */
#define ADCS_PI 3.14159265358979323846

/* ---- scalars ---------------------------------------------------------- */

/**
 * @brief True when x is neither NaN nor infinite.
 * @param[in] x value
 * @return true when finite
 */
bool adcs_isfinite(double x);

/**
 * @brief True when every element of an array is finite.
 * @param[in] a     array (may be NULL only when n == 0)
 * @param[in] n     element count
 * @return true when all n elements are finite (true for n == 0)
 */
bool adcs_array_isfinite(const double *a, size_t n);

/**
 * @brief Wrap an angle to (-pi, pi].
 * @param[in] angle_rad angle [rad], finite
 * @return the equivalent angle in (-pi, pi] [rad]
 */
double adcs_wrap_pi(double angle_rad);

/* ---- 3-vectors -------------------------------------------------------- */

/**
 * @brief Build a 3-vector.
 * @param[in] x first component
 * @param[in] y second component
 * @param[in] z third component
 * @return (x, y, z)
 */
adcs_vec3_t adcs_vec3(double x, double y, double z);

/**
 * @brief a + b.
 * @param[in] a first operand
 * @param[in] b second operand
 * @return the sum
 */
adcs_vec3_t adcs_vec3_add(adcs_vec3_t a, adcs_vec3_t b);

/**
 * @brief a - b.
 * @param[in] a first operand
 * @param[in] b second operand
 * @return the difference
 */
adcs_vec3_t adcs_vec3_sub(adcs_vec3_t a, adcs_vec3_t b);

/**
 * @brief s a.
 * @param[in] a vector
 * @param[in] s scale factor
 * @return the scaled vector
 */
adcs_vec3_t adcs_vec3_scale(adcs_vec3_t a, double s);

/**
 * @brief Dot product a . b.
 * @param[in] a first operand
 * @param[in] b second operand
 * @return the dot product
 */
double adcs_vec3_dot(adcs_vec3_t a, adcs_vec3_t b);

/**
 * @brief Cross product a x b (right-handed).
 * @param[in] a first operand
 * @param[in] b second operand
 * @return the cross product
 */
adcs_vec3_t adcs_vec3_cross(adcs_vec3_t a, adcs_vec3_t b);

/**
 * @brief Euclidean norm |a| = sqrt(a . a).
 * @param[in] a vector
 * @return |a|
 */
double adcs_vec3_norm(adcs_vec3_t a);

/**
 * @brief Unit vector along a.
 * @param[in]  a    vector, finite
 * @param[out] unit a / |a|
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF for a non-finite a;
 *         ADCS_ERR_DEGENERATE for |a| == 0
 */
adcs_status_t adcs_vec3_normalise(adcs_vec3_t a, adcs_vec3_t *unit);

/**
 * @brief True when every component is finite.
 * @param[in] a vector
 * @return true when finite
 */
bool adcs_vec3_isfinite(adcs_vec3_t a);

/* ---- 3x3 matrices ----------------------------------------------------- */

/**
 * @brief The 3x3 identity.
 * @return I
 */
adcs_mat3_t adcs_mat3_identity(void);

/**
 * @brief The cross-product matrix [a x], so that [a x] b = a x b.
 * @param[in] a vector
 * @return [[0, -a3, a2], [a3, 0, -a1], [-a2, a1, 0]]
 */
adcs_mat3_t adcs_mat3_skew(adcs_vec3_t a);

/**
 * @brief A B.
 * @param[in] a left factor
 * @param[in] b right factor
 * @return the product
 */
adcs_mat3_t adcs_mat3_mul(adcs_mat3_t a, adcs_mat3_t b);

/**
 * @brief A x.
 * @param[in] a matrix
 * @param[in] x vector
 * @return the product
 */
adcs_vec3_t adcs_mat3_mul_vec(adcs_mat3_t a, adcs_vec3_t x);

/**
 * @brief Transpose.
 * @param[in] a matrix
 * @return A^T
 */
adcs_mat3_t adcs_mat3_transpose(adcs_mat3_t a);

/**
 * @brief A + B.
 * @param[in] a first operand
 * @param[in] b second operand
 * @return the sum
 */
adcs_mat3_t adcs_mat3_add(adcs_mat3_t a, adcs_mat3_t b);

/**
 * @brief s A.
 * @param[in] a matrix
 * @param[in] s scale factor
 * @return the scaled matrix
 */
adcs_mat3_t adcs_mat3_scale(adcs_mat3_t a, double s);

/**
 * @brief Determinant.
 * @param[in] a matrix
 * @return det A
 */
double adcs_mat3_det(adcs_mat3_t a);

/**
 * @brief Inverse of a general 3x3 matrix (adjugate over determinant).
 * @param[in]  a   matrix, finite
 * @param[out] inv A^-1
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF for a non-finite input or
 *         result; ADCS_ERR_SINGULAR when |det A| <= 1e-14 * ||A||_max^3
 */
adcs_status_t adcs_mat3_inverse(adcs_mat3_t a, adcs_mat3_t *inv);

/**
 * @brief True when every element is finite.
 * @param[in] a matrix
 * @return true when finite
 */
bool adcs_mat3_isfinite(adcs_mat3_t a);

/* ---- n x m matrices, row-major arrays --------------------------------- */

/**
 * @brief C = A B, with A (n x m), B (m x p), C (n x p).
 * @param[in]  a A, row-major
 * @param[in]  b B, row-major
 * @param[in]  n rows of A
 * @param[in]  m columns of A, rows of B
 * @param[in]  p columns of B
 * @param[out] c C, row-major; may alias a or b
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_RANGE for a dimension outside
 *         1..ADCS_MATN_MAX; ADCS_ERR_NANINF for a non-finite input or result
 */
adcs_status_t adcs_matn_mul(const double *a, const double *b, size_t n, size_t m, size_t p,
                            double *c);

/**
 * @brief C = A B^T, with A (n x m), B (p x m), C (n x p).
 * @param[in]  a A, row-major
 * @param[in]  b B, row-major
 * @param[in]  n rows of A
 * @param[in]  m columns of A and of B
 * @param[in]  p rows of B
 * @param[out] c C, row-major; may alias a or b
 * @return as adcs_matn_mul()
 */
adcs_status_t adcs_matn_mul_bt(const double *a, const double *b, size_t n, size_t m, size_t p,
                               double *c);

/**
 * @brief AT = A^T, with A (n x m).
 * @param[in]  a  A, row-major
 * @param[in]  n  rows of A
 * @param[in]  m  columns of A
 * @param[out] at A^T (m x n), row-major; may alias a
 * @return as adcs_matn_mul()
 */
adcs_status_t adcs_matn_transpose(const double *a, size_t n, size_t m, double *at);

/**
 * @brief C = A + s B, element-wise, all n x m (s = -1 subtracts).
 * @param[in]  a A, row-major
 * @param[in]  b B, row-major
 * @param[in]  s scale of B, finite
 * @param[in]  n rows
 * @param[in]  m columns
 * @param[out] c C, row-major; may alias a or b
 * @return as adcs_matn_mul()
 */
adcs_status_t adcs_matn_add_scaled(const double *a, const double *b, double s, size_t n, size_t m,
                                   double *c);

/**
 * @brief Make a square matrix exactly symmetric in place: A <- (A + A^T) / 2.
 * @param[in,out] a A (n x n), row-major; unchanged on failure
 * @param[in]     n size
 * @return as adcs_matn_mul()
 */
adcs_status_t adcs_matn_symmetrise(double *a, size_t n);

/**
 * @brief Cholesky factor L of a symmetric positive-definite A = L L^T.
 *
 * Only the lower triangle of A is read. L is lower triangular, its upper
 * triangle set to zero.
 * @param[in]  a A (n x n), row-major
 * @param[in]  n size
 * @param[out] l L (n x n), row-major; may alias a
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_RANGE; ADCS_ERR_NANINF;
 *         ADCS_ERR_SINGULAR when a pivot is not positive (A not positive definite)
 */
adcs_status_t adcs_matn_cholesky(const double *a, size_t n, double *l);

/**
 * @brief Solve A X = B for X given the Cholesky factor L of A.
 * @param[in]  l L (n x n), row-major, from adcs_matn_cholesky()
 * @param[in]  b B (n x m), row-major
 * @param[in]  n size of A
 * @param[in]  m columns of B
 * @param[out] x X (n x m), row-major; may alias b
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_RANGE; ADCS_ERR_NANINF;
 *         ADCS_ERR_SINGULAR when a diagonal element of L is not positive
 */
adcs_status_t adcs_matn_cholesky_solve(const double *l, const double *b, size_t n, size_t m,
                                       double *x);

/**
 * @brief Inverse of a symmetric positive-definite matrix, by Cholesky.
 *
 * Only the lower triangle of A is read; the inverse is exactly symmetric.
 * @param[in]  a    A (n x n), row-major
 * @param[in]  n    size
 * @param[out] ainv A^-1 (n x n), row-major; may alias a
 * @return as adcs_matn_cholesky()
 */
adcs_status_t adcs_matn_spd_inverse(const double *a, size_t n, double *ainv);

/* ---- the two steps every Kalman update shares ------------------------- */

/*
 * Each element of their products is summed in order from 0.0 over the terms whose factor from H,
 * I - K H or R is not an exact zero: the terms left out are +0.0 or -0.0, which do not change such a
 * sum, so the results are those of the plain products, to the bit, at less cost where H, R or the gain
 * are sparse (an identity's rows, blocks of zeros).
 */

/**
 * @brief Kalman gain K = P H^T S^-1 with S = H P H^T + R, and the Cholesky factor of S.
 * @param[in]  p    P (n x n), symmetric
 * @param[in]  h    H (m x n)
 * @param[in]  r    R (m x m), symmetric
 * @param[in]  n    states, 1..ADCS_MATN_MAX
 * @param[in]  m    measurements, 1..ADCS_MATN_MAX
 * @param[out] k    K (n x m)
 * @param[out] l_s  the Cholesky factor of S (m x m), for gating; may be NULL
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_RANGE; ADCS_ERR_NANINF;
 *         ADCS_ERR_SINGULAR when S is not positive definite
 */
adcs_status_t adcs_matn_kalman_gain(const double *p, const double *h, const double *r, size_t n,
                                    size_t m, double *k, double *l_s);

/**
 * @brief Joseph-form covariance update (I - K H) P (I - K H)^T + K R K^T, symmetrised.
 * @param[in]  p     P (n x n)
 * @param[in]  k     K (n x m)
 * @param[in]  h     H (m x n)
 * @param[in]  r     R (m x m)
 * @param[in]  n     states, 1..ADCS_MATN_MAX
 * @param[in]  m     measurements, 1..ADCS_MATN_MAX
 * @param[out] p_out the updated P (n x n); may alias p
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_RANGE; ADCS_ERR_NANINF
 */
adcs_status_t adcs_matn_joseph(const double *p, const double *k, const double *h, const double *r,
                               size_t n, size_t m, double *p_out);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_MATH_H */
