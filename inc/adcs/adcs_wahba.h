/**
 * @file adcs_wahba.h
 * @brief 3x3 singular value decomposition and the SVD solution of Wahba's
 *        problem, with the covariance of the attitude it returns.
 *
 * Wahba's problem: find the rotation A minimising the loss
 *   L(A) = 1/2 sum_i a_i |b_i - A r_i|^2,   a_i = 1 / sigma_i^2,
 * for unit vectors b_i (body frame B) and r_i (reference frame N). With
 * B = sum_i a_i b_i r_i^T = U S V^T and d = det(U) det(V) (Markley 1988):
 *   A_BN = U diag(1, 1, d) V^T,   L = sum_i a_i - (s1 + s2 + d s3),
 *   P = U diag(1/(s2 + s3'), 1/(s3' + s1), 1/(s1 + s2)) U^T,   s3' = d s3,
 * P being the covariance [rad^2] of the rotation-vector error of A_BN in
 * body components, for measurement noise of standard deviation sigma_i [rad]
 * perpendicular to each b_i (Shuster's QUEST measurement model). The
 * solution is unique only when s2 + s3' > 0; the gate below refuses to answer
 * before that (one vector, parallel vectors).
 */
#ifndef ADCS_WAHBA_H
#define ADCS_WAHBA_H

#include <stddef.h>

#include "adcs/adcs_math.h"
#include "adcs/adcs_quat.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most vector pairs one solve takes. */
#define ADCS_WAHBA_MAX_VECTORS 8U

/** Most Jacobi sweeps of the SVD (each sweep is three plane rotations). */
#define ADCS_SVD_MAX_SWEEPS 30U

/** Tunables of the Wahba solver. */
typedef struct {
    /** Degeneracy gate: no attitude when (s2 + s3') / s1 is below this.
     *  For two vectors of equal weight (s2 + s3') / s1 is about sin^2(angle) / 4:
     *  1e-3 refuses pairs closer than 3.6 deg (or farther than 176.4 deg). */
    double min_ratio;
} adcs_wahba_config_t;

/** Defaults: min_ratio 1e-3. */
extern const adcs_wahba_config_t adcs_wahba_config_default;

/**
 * @brief Validate a configuration without solving: what adcs_wahba_solve() requires of it, and a gate
 *        that some pair can pass. The best two vectors give, orthogonal and of equal weight, is a
 *        ratio of exactly 1, so a larger min_ratio refuses every solution.
 * @param[in] config the tunables
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_RANGE for a min_ratio that is not finite and positive (as
 *         adcs_wahba_solve() refuses it); ADCS_ERR_DEGENERATE for one above 1 (as adcs_wahba_solve()
 *         then refuses every pair)
 */
adcs_status_t adcs_wahba_check_config(const adcs_wahba_config_t *config);

/** A solution of Wahba's problem. */
typedef struct {
    adcs_quat_t q_BN;      /**< attitude, b = A(q_BN) r, q4 >= 0 */
    adcs_mat3_t A_BN;      /**< the same attitude as a matrix, proper orthogonal */
    adcs_mat3_t P_B_rad2;  /**< [rad^2] covariance of the rotation-vector error, body components */
    adcs_vec3_t s;         /**< singular values s1 >= s2 >= s3' (s3' = d s3 may be negative) [1/rad^2] */
    double loss;           /**< Wahba's loss at the solution [1/rad^2]; 0 when the vectors agree exactly */
    double ratio;          /**< (s2 + s3') / s1, the conditioning the gate tested */
} adcs_wahba_result_t;

/**
 * @brief Singular value decomposition M = U diag(s) V^T by one-sided Jacobi.
 *
 * s is sorted s1 >= s2 >= s3 >= 0; U and V are orthogonal (either may have
 * determinant -1). When the rank is 2, the third column of U is the cross
 * product of the first two. At most ADCS_SVD_MAX_SWEEPS sweeps.
 * @param[in]  m  matrix
 * @param[out] u  left singular vectors (columns)
 * @param[out] s  singular values, descending
 * @param[out] v  right singular vectors (columns)
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF for a non-finite m;
 *         ADCS_ERR_DEGENERATE when the rank is below 2 (U is not determined);
 *         ADCS_ERR_SINGULAR when the sweeps did not converge (not seen in practice)
 */
adcs_status_t adcs_svd3(adcs_mat3_t m, adcs_mat3_t *u, adcs_vec3_t *s, adcs_mat3_t *v);

/**
 * @brief Solve Wahba's problem for n weighted vector pairs.
 *
 * Each vector is normalised here; only directions matter.
 * @param[in]  config    gate threshold, or NULL for the defaults
 * @param[in]  b_B       n measured directions, body frame (any non-zero length)
 * @param[in]  r_N       n reference directions, reference frame (any non-zero length)
 * @param[in]  sigma_rad n measurement standard deviations [rad], > 0
 * @param[in]  n         number of pairs, 1..ADCS_WAHBA_MAX_VECTORS (1 is always degenerate)
 * @param[out] out       the solution; untouched unless ADCS_OK
 * @return ADCS_OK; ADCS_ERR_NULL; ADCS_ERR_NANINF for a non-finite input;
 *         ADCS_ERR_RANGE for n outside 1..ADCS_WAHBA_MAX_VECTORS, a zero-length vector,
 *         a sigma not > 0 or a bad config; ADCS_ERR_DEGENERATE when the gate refuses
 *         (one vector, parallel or anti-parallel vectors)
 */
adcs_status_t adcs_wahba_solve(const adcs_wahba_config_t *config, const adcs_vec3_t *b_B,
                               const adcs_vec3_t *r_N, const double *sigma_rad, size_t n,
                               adcs_wahba_result_t *out);

#ifdef __cplusplus
}
#endif

#endif /* ADCS_WAHBA_H */
