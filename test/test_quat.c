/**
 * @file test_quat.c
 * @brief Unit tests of adcs_quat: hand-worked examples that pin the
 *        convention, seeded property tests, and every error status.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "adcs/adcs_quat.h"
#include "sim_rng.h"

#define DEG (ADCS_PI / 180.0)

static const double TOL = 1e-15;
/** Round-trip tolerance of the property tests. */
static const double RT_TOL = 1e-12;
/** Number of random attitudes in each property test. */
#define N_PROP 10000U

static adcs_euler321_t euler(double roll_rad, double pitch_rad, double yaw_rad)
{
    adcs_euler321_t e;

    e.roll_rad = roll_rad;
    e.pitch_rad = pitch_rad;
    e.yaw_rad = yaw_rad;
    return e;
}

/* ---- hand-worked examples: they pin the convention --------------------- */

static void test_yaw_90_maps_reference_x_to_minus_body_y(void **state)
{
    /* A_BN = R3(+90 deg) = [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]: a body turned
     * +90 deg about the vertical sees north (reference x) along its -y axis
     * and east (reference y) along its +x axis. */
    adcs_quat_t q = adcs_euler321_to_quat(euler(0.0, 0.0, 90.0 * DEG));
    adcs_mat3_t a = adcs_quat_to_dcm(q);
    (void)state;
    assert_quat_close(q, adcs_quat(0.0, 0.0, sqrt(0.5), sqrt(0.5)), TOL);
    assert_vec3_close(adcs_mat3_mul_vec(a, adcs_vec3(1.0, 0.0, 0.0)), adcs_vec3(0.0, -1.0, 0.0), TOL);
    assert_vec3_close(adcs_mat3_mul_vec(a, adcs_vec3(0.0, 1.0, 0.0)), adcs_vec3(1.0, 0.0, 0.0), TOL);
    assert_vec3_close(adcs_mat3_mul_vec(a, adcs_vec3(0.0, 0.0, 1.0)), adcs_vec3(0.0, 0.0, 1.0), TOL);
}

static void test_roll_90_maps_reference_y_to_minus_body_z(void **state)
{
    /* R1(+90 deg) = [[1, 0, 0], [0, 0, 1], [0, -1, 0]] */
    adcs_mat3_t a = adcs_euler321_to_dcm(euler(90.0 * DEG, 0.0, 0.0));
    adcs_quat_t q = adcs_euler321_to_quat(euler(90.0 * DEG, 0.0, 0.0));
    (void)state;
    assert_vec3_close(adcs_mat3_mul_vec(a, adcs_vec3(0.0, 1.0, 0.0)), adcs_vec3(0.0, 0.0, -1.0), TOL);
    assert_vec3_close(adcs_mat3_mul_vec(a, adcs_vec3(0.0, 0.0, 1.0)), adcs_vec3(0.0, 1.0, 0.0), TOL);
    assert_quat_close(q, adcs_quat(sqrt(0.5), 0.0, 0.0, sqrt(0.5)), TOL);
    assert_mat3_close(adcs_quat_to_dcm(q), a, TOL);
}

static void test_paper_maneuver_30_30_tilts_41_4_deg(void **state)
{
    /* A = R1(30) R2(30), worked by hand:
     * [[ sqrt3/2,  0,     -1/2    ],
     *  [ 1/4,      sqrt3/2, sqrt3/4],
     *  [ sqrt3/4, -1/2,    3/4    ]]
     * The table's z axis is 41.41 deg from vertical: acos(3/4). */
    const double r3 = sqrt(3.0);
    adcs_mat3_t expect;
    adcs_mat3_t a = adcs_euler321_to_dcm(euler(30.0 * DEG, 30.0 * DEG, 0.0));
    adcs_quat_t q = adcs_euler321_to_quat(euler(30.0 * DEG, 30.0 * DEG, 0.0));
    adcs_vec3_t down_B;
    (void)state;
    expect.m[0][0] = r3 / 2.0;
    expect.m[0][1] = 0.0;
    expect.m[0][2] = -0.5;
    expect.m[1][0] = 0.25;
    expect.m[1][1] = r3 / 2.0;
    expect.m[1][2] = r3 / 4.0;
    expect.m[2][0] = r3 / 4.0;
    expect.m[2][1] = -0.5;
    expect.m[2][2] = 0.75;
    assert_mat3_close(a, expect, TOL);
    assert_mat3_close(adcs_quat_to_dcm(q), expect, 1e-15);
    down_B = adcs_mat3_mul_vec(a, adcs_vec3(0.0, 0.0, 1.0));
    assert_close(acos(down_B.v[2]) / DEG, 41.40962210927086, 1e-12);
}

static void test_mul_composes_like_matrices(void **state)
{
    /* two +90 deg yaws make a 180 deg yaw: [0 0 1 0] */
    adcs_quat_t q90 = adcs_quat(0.0, 0.0, sqrt(0.5), sqrt(0.5));
    adcs_quat_t qx = adcs_quat(sqrt(0.5), 0.0, 0.0, sqrt(0.5)); /* +90 roll */
    adcs_quat_t p = adcs_quat_mul(q90, q90);
    adcs_quat_t c = adcs_quat_mul(qx, q90);
    (void)state;
    assert_quat_close(p, adcs_quat(0.0, 0.0, 1.0, 0.0), TOL);
    /* R1(90) R3(90) = [[0,1,0],[0,0,1],[1,0,0]]: north seen along body z */
    assert_vec3_close(adcs_mat3_mul_vec(adcs_quat_to_dcm(c), adcs_vec3(1.0, 0.0, 0.0)),
                      adcs_vec3(0.0, 0.0, 1.0), TOL);
    /* and it is the 3-2-1 set (90, 0, 90) */
    assert_quat_close(c, adcs_euler321_to_quat(euler(90.0 * DEG, 0.0, 90.0 * DEG)), TOL);
    assert_quat_close(adcs_quat_mul(q90, adcs_quat_conj(q90)), adcs_quat_identity(), TOL);
    assert_close(adcs_quat_norm(adcs_quat(1.0, 2.0, 2.0, 4.0)), 5.0, TOL);
}

static void test_propagate_positive_z_rate_is_positive_yaw(void **state)
{
    /* 0.1 rad/s about body z for 10 s from the identity: yaw = +1 rad */
    adcs_quat_t q = adcs_quat_identity();
    adcs_euler321_t e;
    (void)state;
    assert_status(adcs_quat_propagate(q, adcs_vec3(0.0, 0.0, 0.1), 10.0, &q), ADCS_OK);
    assert_quat_close(q, adcs_quat(0.0, 0.0, sin(0.5), cos(0.5)), TOL);
    e = adcs_quat_to_euler321(q);
    assert_close(e.yaw_rad, 1.0, TOL);
    assert_close(e.roll_rad, 0.0, TOL);
    assert_close(e.pitch_rad, 0.0, TOL);
    /* a zero step is the identity map */
    assert_status(adcs_quat_propagate(q, adcs_vec3(0.3, 0.2, 0.1), 0.0, &q), ADCS_OK);
    assert_quat_close(q, adcs_quat(0.0, 0.0, sin(0.5), cos(0.5)), TOL);
}

static void test_propagate_matches_kinematic_model(void **state)
{
    /* The documented model dq/dt = 1/2 Omega(w) q, Omega = [[-[w x], w], [-w^T, 0]],
     * against a central difference of the exact propagation: the difference
     * error is h^2 |w|^3 / 24 ~ 1e-11, the rounding eps / h ~ 1e-11. */
    const double h = 1e-5;
    sim_rng_t rng;
    unsigned int i;
    unsigned int k;
    (void)state;
    sim_rng_seed(&rng, 8U);
    for (i = 0U; i < 1000U; i++) {
        adcs_quat_t q = sim_rng_quat(&rng);
        adcs_vec3_t w = sim_rng_vec3(&rng, 1.0);
        adcs_vec3_t e = adcs_vec3(q.q[0], q.q[1], q.q[2]);
        adcs_vec3_t de = adcs_vec3_scale(adcs_vec3_add(adcs_vec3_scale(adcs_vec3_cross(w, e), -1.0),
                                                       adcs_vec3_scale(w, q.q[3])),
                                         0.5);
        adcs_quat_t model = adcs_quat(de.v[0], de.v[1], de.v[2], -0.5 * adcs_vec3_dot(w, e));
        adcs_quat_t qp;
        adcs_quat_t qm;
        assert_status(adcs_quat_propagate(q, w, h, &qp), ADCS_OK);
        assert_status(adcs_quat_propagate(q, w, -h, &qm), ADCS_OK);
        for (k = 0U; k < 4U; k++) {
            assert_close((qp.q[k] - qm.q[k]) / (2.0 * h), model.q[k], 1e-9);
        }
    }
}

static void test_shepperd_near_180(void **state)
{
    /* 180 deg about (1, 1, 0)/sqrt2: the trace is -1, q4 = 0 */
    adcs_quat_t q180 = adcs_quat(sqrt(0.5), sqrt(0.5), 0.0, 0.0);
    adcs_quat_t out;
    adcs_vec3_t axis = adcs_vec3(1.0, 1.0, 0.0);
    double angle;
    double da;
    (void)state;
    assert_status(adcs_dcm_to_quat(adcs_quat_to_dcm(q180), &out), ADCS_OK);
    assert_true(fabs(adcs_quat_norm(adcs_quat_mul(out, adcs_quat_conj(q180))) - 1.0) < TOL);
    assert_close(adcs_quat_angle_between(out, q180), 0.0, 1e-15);
    /* just short of 180 deg about an oblique axis */
    for (da = 1e-12; da < 1e-2; da *= 10.0) {
        adcs_quat_t q;
        assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, -2.0, 3.0), ADCS_PI - da, &q), ADCS_OK);
        assert_status(adcs_dcm_to_quat(adcs_quat_to_dcm(q), &out), ADCS_OK);
        assert_close(adcs_quat_angle_between(out, q), 0.0, 1e-14);
        assert_status(adcs_quat_to_axis_angle(out, &axis, &angle), ADCS_OK);
        assert_close(angle, ADCS_PI - da, 1e-14);
    }
}

static void test_rotvec_and_axis_angle_examples(void **state)
{
    adcs_quat_t q;
    adcs_vec3_t axis;
    double angle;
    (void)state;
    q = adcs_quat_from_rotvec(adcs_vec3(0.0, 0.0, ADCS_PI / 2.0));
    assert_quat_close(q, adcs_quat(0.0, 0.0, sqrt(0.5), sqrt(0.5)), TOL);
    assert_vec3_close(adcs_quat_to_rotvec(q), adcs_vec3(0.0, 0.0, ADCS_PI / 2.0), TOL);
    /* -q is the same rotation */
    assert_vec3_close(adcs_quat_to_rotvec(adcs_quat(0.0, 0.0, -sqrt(0.5), -sqrt(0.5))),
                      adcs_vec3(0.0, 0.0, ADCS_PI / 2.0), TOL);
    /* tiny vectors: the series branch */
    q = adcs_quat_from_rotvec(adcs_vec3(2e-10, 0.0, -4e-10));
    assert_quat_close(q, adcs_quat(1e-10, 0.0, -2e-10, 1.0), 1e-24);
    assert_vec3_close(adcs_quat_to_rotvec(q), adcs_vec3(2e-10, 0.0, -4e-10), 1e-25);
    assert_vec3_close(adcs_quat_to_rotvec(adcs_quat_identity()), adcs_vec3(0.0, 0.0, 0.0), 0.0);
    /* and at the series' edge (|e| just below 1e-4 q4), where its second term is 3e-9 of the whole: within
     * 1e-15 relative of 2 atan2(|e|, q4) / |e| (a wrong sign of that term is 7e-9 off) */
    {
        double s = 0.99e-4;
        adcs_quat_t edge = adcs_quat(s, 0.0, 0.0, sqrt(1.0 - (s * s)));
        double want = 2.0 * atan2(s, edge.q[3]);
        assert_close(adcs_quat_to_rotvec(edge).v[0], want, 1e-15 * want);
    }
    /* axis-angle: 120 deg about (1,1,1) permutes the axes */
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 1.0, 1.0), 120.0 * DEG, &q), ADCS_OK);
    assert_quat_close(q, adcs_quat(0.5, 0.5, 0.5, 0.5), TOL);
    /* A maps reference x to body z: b = A r with A = [[0,1,0],[0,0,1],[1,0,0]] */
    assert_vec3_close(adcs_mat3_mul_vec(adcs_quat_to_dcm(q), adcs_vec3(1.0, 0.0, 0.0)),
                      adcs_vec3(0.0, 0.0, 1.0), TOL);
    assert_status(adcs_quat_to_axis_angle(q, &axis, &angle), ADCS_OK);
    assert_close(angle, 120.0 * DEG, TOL);
    assert_vec3_close(axis, adcs_vec3(1.0 / sqrt(3.0), 1.0 / sqrt(3.0), 1.0 / sqrt(3.0)), TOL);
    /* the identity: angle 0, axis x by definition */
    assert_status(adcs_quat_to_axis_angle(adcs_quat_identity(), &axis, &angle), ADCS_OK);
    assert_close(angle, 0.0, 0.0);
    assert_vec3_close(axis, adcs_vec3(1.0, 0.0, 0.0), 0.0);
}

static void test_error_and_eigenangle_examples(void **state)
{
    /* estimate at yaw 10 deg, reference at yaw 4 deg: 6 deg about +z */
    adcs_quat_t q_b = adcs_euler321_to_quat(euler(0.0, 0.0, 10.0 * DEG));
    adcs_quat_t q_r = adcs_euler321_to_quat(euler(0.0, 0.0, 4.0 * DEG));
    adcs_quat_t dq = adcs_quat_error(q_b, q_r);
    adcs_quat_t q_far = adcs_euler321_to_quat(euler(0.0, 0.0, 179.0 * DEG));
    adcs_quat_t q_near = adcs_euler321_to_quat(euler(0.0, 0.0, -179.0 * DEG));
    (void)state;
    assert_quat_close(dq, adcs_quat(0.0, 0.0, sin(3.0 * DEG), cos(3.0 * DEG)), TOL);
    assert_vec3_close(adcs_quat_small_angle(dq), adcs_vec3(0.0, 0.0, 2.0 * sin(3.0 * DEG)), TOL);
    assert_close(adcs_quat_angle_between(q_b, q_r), 6.0 * DEG, 1e-15);
    assert_close(adcs_quat_angle_between(q_r, q_b), 6.0 * DEG, 1e-15);
    /* the short way round: 179 and -179 deg yaw are 2 deg apart */
    assert_close(adcs_quat_angle_between(q_far, q_near), 2.0 * DEG, 1e-14);
    assert_true(adcs_quat_error(q_far, q_near).q[3] >= 0.0);
    /* the sign of q does not matter */
    assert_close(adcs_quat_angle_between(q_b, adcs_quat(-q_r.q[0], -q_r.q[1], -q_r.q[2], -q_r.q[3])),
                 6.0 * DEG, 1e-15);
}

static void test_euler_at_pitch_singularity(void **state)
{
    /* At pitch +90 deg only roll - yaw is defined: (20, 90, 50) is (0, 90, 30). */
    adcs_mat3_t a = adcs_euler321_to_dcm(euler(20.0 * DEG, 90.0 * DEG, 50.0 * DEG));
    adcs_euler321_t e = adcs_dcm_to_euler321(a);
    adcs_mat3_t b;
    (void)state;
    assert_close(e.roll_rad, 0.0, 0.0);
    assert_close(e.pitch_rad, 90.0 * DEG, 1e-15);
    assert_close(e.yaw_rad, 30.0 * DEG, 1e-15);
    assert_mat3_close(adcs_euler321_to_dcm(e), a, 1e-15);
    /* At -90 deg only roll + yaw is: (20, -90, 50) is (0, -90, 70). */
    b = adcs_euler321_to_dcm(euler(20.0 * DEG, -90.0 * DEG, 50.0 * DEG));
    e = adcs_dcm_to_euler321(b);
    assert_close(e.roll_rad, 0.0, 0.0);
    assert_close(e.pitch_rad, -90.0 * DEG, 1e-15);
    assert_close(e.yaw_rad, 70.0 * DEG, 1e-15);
    assert_mat3_close(adcs_euler321_to_dcm(e), b, 1e-15);
    /* exactly the matrix R2(90): pitch is exactly pi/2 */
    e = adcs_dcm_to_euler321(adcs_quat_to_dcm(adcs_quat(0.0, sqrt(0.5), 0.0, sqrt(0.5))));
    assert_close(e.pitch_rad, ADCS_PI / 2.0, 1e-15);
    assert_close(e.yaw_rad, 0.0, 1e-15);
    /* yaw of exactly 180 deg comes out as +pi, never -pi */
    e = adcs_quat_to_euler321(adcs_quat(0.0, 0.0, 1.0, 0.0));
    assert_close(e.yaw_rad, ADCS_PI, 0.0);
}

/* ---- properties over seeded random attitudes --------------------------- */

static void test_property_quat_dcm_round_trip(void **state)
{
    sim_rng_t rng;
    unsigned int i;
    (void)state;
    sim_rng_seed(&rng, 1U);
    for (i = 0U; i < N_PROP; i++) {
        adcs_quat_t q = sim_rng_quat(&rng);
        adcs_quat_t p;
        adcs_quat_t q_pos = (q.q[3] < 0.0) ? adcs_quat(-q.q[0], -q.q[1], -q.q[2], -q.q[3]) : q;
        adcs_mat3_t a = adcs_quat_to_dcm(q);
        assert_status(adcs_dcm_to_quat(a, &p), ADCS_OK);
        if (fabs(q_pos.q[3]) > 1e-9) {
            assert_quat_close(p, q_pos, RT_TOL);
        }
        assert_close(adcs_quat_angle_between(p, q), 0.0, RT_TOL);
        /* A is a proper rotation */
        assert_close(adcs_mat3_det(a), 1.0, RT_TOL);
        assert_close(test_mat3_maxdiff(adcs_mat3_mul(a, adcs_mat3_transpose(a)), adcs_mat3_identity()),
                     0.0, RT_TOL);
    }
}

static void test_property_composition_is_matrix_product(void **state)
{
    sim_rng_t rng;
    unsigned int i;
    (void)state;
    sim_rng_seed(&rng, 2U);
    for (i = 0U; i < N_PROP; i++) {
        adcs_quat_t qa = sim_rng_quat(&rng);
        adcs_quat_t qb = sim_rng_quat(&rng);
        adcs_mat3_t lhs = adcs_quat_to_dcm(adcs_quat_mul(qa, qb));
        adcs_mat3_t rhs = adcs_mat3_mul(adcs_quat_to_dcm(qa), adcs_quat_to_dcm(qb));
        assert_close(test_mat3_maxdiff(lhs, rhs), 0.0, RT_TOL);
        /* the conjugate is the transpose */
        assert_close(test_mat3_maxdiff(adcs_quat_to_dcm(adcs_quat_conj(qa)),
                                       adcs_mat3_transpose(adcs_quat_to_dcm(qa))),
                     0.0, RT_TOL);
    }
}

static void test_property_euler_round_trip(void **state)
{
    sim_rng_t rng;
    unsigned int i;
    (void)state;
    sim_rng_seed(&rng, 3U);
    for (i = 0U; i < N_PROP; i++) {
        /* away from the singularity the angles themselves come back */
        adcs_euler321_t e;
        adcs_quat_t q;
        adcs_euler321_t back;
        e.roll_rad = sim_rng_range(&rng, -ADCS_PI, ADCS_PI);
        e.pitch_rad = sim_rng_range(&rng, -1.5, 1.5);
        e.yaw_rad = sim_rng_range(&rng, -ADCS_PI, ADCS_PI);
        q = adcs_euler321_to_quat(e);
        back = adcs_quat_to_euler321(q);
        assert_close(adcs_wrap_pi(back.roll_rad - e.roll_rad), 0.0, RT_TOL);
        assert_close(back.pitch_rad - e.pitch_rad, 0.0, RT_TOL);
        assert_close(adcs_wrap_pi(back.yaw_rad - e.yaw_rad), 0.0, RT_TOL);
        /* the quaternion and the matrix of the same angles agree */
        assert_close(test_mat3_maxdiff(adcs_quat_to_dcm(q), adcs_euler321_to_dcm(e)), 0.0, RT_TOL);
    }
}

static void test_property_any_attitude_through_euler(void **state)
{
    /* every attitude, the near-singular ones included, survives q -> Euler -> q */
    sim_rng_t rng;
    unsigned int i;
    (void)state;
    sim_rng_seed(&rng, 4U);
    for (i = 0U; i < N_PROP; i++) {
        adcs_quat_t q = sim_rng_quat(&rng);
        adcs_euler321_t e;
        if ((i % 10U) == 0U) {
            /* force pitch within 1e-7 rad of +-90 deg */
            adcs_euler321_t near;
            near.roll_rad = sim_rng_range(&rng, -3.0, 3.0);
            near.pitch_rad = ((i % 20U) == 0U ? 1.0 : -1.0) *
                             ((ADCS_PI / 2.0) - sim_rng_range(&rng, 0.0, 1e-7));
            near.yaw_rad = sim_rng_range(&rng, -3.0, 3.0);
            q = adcs_euler321_to_quat(near);
        }
        e = adcs_quat_to_euler321(q);
        assert_true((e.roll_rad > -ADCS_PI) && (e.roll_rad <= ADCS_PI));
        assert_true((e.pitch_rad >= -ADCS_PI / 2.0) && (e.pitch_rad <= ADCS_PI / 2.0));
        assert_true((e.yaw_rad > -ADCS_PI) && (e.yaw_rad <= ADCS_PI));
        assert_close(adcs_quat_angle_between(adcs_euler321_to_quat(e), q), 0.0, RT_TOL);
    }
}

static void test_property_rotvec_axis_angle_round_trip(void **state)
{
    sim_rng_t rng;
    unsigned int i;
    (void)state;
    sim_rng_seed(&rng, 5U);
    for (i = 0U; i < N_PROP; i++) {
        adcs_quat_t q = sim_rng_quat(&rng);
        adcs_vec3_t phi = adcs_quat_to_rotvec(q);
        adcs_vec3_t axis;
        double angle;
        assert_true(adcs_vec3_norm(phi) <= ADCS_PI + RT_TOL);
        assert_close(adcs_quat_angle_between(adcs_quat_from_rotvec(phi), q), 0.0, RT_TOL);
        assert_status(adcs_quat_to_axis_angle(q, &axis, &angle), ADCS_OK);
        assert_close(angle, adcs_vec3_norm(phi), RT_TOL);
        assert_status(adcs_quat_from_axis_angle(axis, angle, &q), ADCS_OK);
        assert_close(adcs_quat_angle_between(adcs_quat_from_rotvec(phi), q), 0.0, RT_TOL);
    }
}

static void test_property_small_steps_equal_one_large(void **state)
{
    sim_rng_t rng;
    unsigned int i;
    unsigned int k;
    (void)state;
    sim_rng_seed(&rng, 6U);
    for (i = 0U; i < 1000U; i++) {
        adcs_quat_t q0 = sim_rng_quat(&rng);
        adcs_vec3_t w = sim_rng_vec3(&rng, 0.6); /* up to ~1 rad/s */
        adcs_quat_t big;
        adcs_quat_t small = q0;
        assert_status(adcs_quat_propagate(q0, w, 10.0, &big), ADCS_OK);
        for (k = 0U; k < 1000U; k++) {
            assert_status(adcs_quat_propagate(small, w, 0.01, &small), ADCS_OK);
        }
        assert_close(adcs_quat_angle_between(small, big), 0.0, RT_TOL);
        /* and backwards in time undoes it */
        assert_status(adcs_quat_propagate(big, w, -10.0, &big), ADCS_OK);
        assert_close(adcs_quat_angle_between(big, q0), 0.0, RT_TOL);
    }
}

static void test_property_norm_kept_over_a_million_steps(void **state)
{
    sim_rng_t rng;
    adcs_quat_t q;
    adcs_vec3_t w;
    unsigned long k;
    (void)state;
    sim_rng_seed(&rng, 7U);
    q = sim_rng_quat(&rng);
    w = sim_rng_vec3(&rng, 0.5);
    for (k = 0UL; k < 1000000UL; k++) {
        assert_status(adcs_quat_propagate(q, w, 0.01, &q), ADCS_OK);
    }
    assert_close(adcs_quat_norm(q), 1.0, RT_TOL);
}

/* ---- error statuses -------------------------------------------------- */

static void test_error_statuses(void **state)
{
    adcs_quat_t sentinel = adcs_quat(9.0, 9.0, 9.0, 9.0);
    adcs_quat_t out = sentinel;
    adcs_vec3_t axis = adcs_vec3(9.0, 9.0, 9.0);
    double angle = 9.0;
    adcs_mat3_t reflection = adcs_mat3_identity();
    adcs_mat3_t skewed = adcs_mat3_identity();
    adcs_mat3_t nan_m = adcs_mat3_identity();
    (void)state;
    reflection.m[2][2] = -1.0;
    skewed.m[0][1] = 1e-3;
    nan_m.m[1][1] = NAN;
    assert_status(adcs_quat_normalise(adcs_quat(0.0, 0.0, 0.0, 0.0), &out), ADCS_ERR_DEGENERATE);
    assert_status(adcs_quat_normalise(adcs_quat(0.0, NAN, 0.0, 1.0), &out), ADCS_ERR_NANINF);
    assert_status(adcs_quat_normalise(adcs_quat(1e300, 1e300, 0.0, 1.0), &out), ADCS_ERR_NANINF);
    assert_status(adcs_quat_normalise(adcs_quat_identity(), NULL), ADCS_ERR_NULL);
    assert_status(adcs_dcm_to_quat(reflection, &out), ADCS_ERR_RANGE);
    assert_status(adcs_dcm_to_quat(skewed, &out), ADCS_ERR_RANGE);
    assert_status(adcs_dcm_to_quat(adcs_mat3_scale(adcs_mat3_identity(), 2.0), &out), ADCS_ERR_RANGE);
    assert_status(adcs_dcm_to_quat(nan_m, &out), ADCS_ERR_NANINF);
    assert_status(adcs_dcm_to_quat(adcs_mat3_identity(), NULL), ADCS_ERR_NULL);
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(0.0, 0.0, 0.0), 1.0, &out), ADCS_ERR_DEGENERATE);
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 0.0, 0.0), INFINITY, &out), ADCS_ERR_NANINF);
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, NAN, 0.0), 1.0, &out), ADCS_ERR_NANINF);
    assert_status(adcs_quat_from_axis_angle(adcs_vec3(1.0, 0.0, 0.0), 1.0, NULL), ADCS_ERR_NULL);
    assert_status(adcs_quat_propagate(adcs_quat_identity(), adcs_vec3(NAN, 0.0, 0.0), 1.0, &out),
                  ADCS_ERR_NANINF);
    assert_status(adcs_quat_propagate(adcs_quat_identity(), adcs_vec3(0.0, 0.0, 0.0), INFINITY, &out),
                  ADCS_ERR_NANINF);
    assert_status(adcs_quat_propagate(adcs_quat(0.0, 0.0, NAN, 1.0), adcs_vec3(0.0, 0.0, 0.0), 1.0, &out),
                  ADCS_ERR_NANINF);
    /* a finite rate and step whose product overflows */
    assert_status(adcs_quat_propagate(adcs_quat_identity(), adcs_vec3(1e300, 0.0, 0.0), 1e300, &out),
                  ADCS_ERR_NANINF);
    assert_status(adcs_quat_propagate(adcs_quat(0.0, 0.0, 0.0, 0.0), adcs_vec3(0.1, 0.0, 0.0), 1.0, &out),
                  ADCS_ERR_DEGENERATE);
    assert_status(adcs_quat_propagate(adcs_quat_identity(), adcs_vec3(0.1, 0.0, 0.0), 1.0, NULL),
                  ADCS_ERR_NULL);
    assert_memory_equal(&out, &sentinel, sizeof(out));
    assert_status(adcs_quat_to_axis_angle(adcs_quat(0.0, 0.0, 0.0, 0.0), &axis, &angle),
                  ADCS_ERR_DEGENERATE);
    assert_status(adcs_quat_to_axis_angle(adcs_quat(0.0, 0.0, INFINITY, 0.0), &axis, &angle),
                  ADCS_ERR_NANINF);
    assert_status(adcs_quat_to_axis_angle(adcs_quat_identity(), NULL, &angle), ADCS_ERR_NULL);
    assert_status(adcs_quat_to_axis_angle(adcs_quat_identity(), &axis, NULL), ADCS_ERR_NULL);
    assert_vec3_close(axis, adcs_vec3(9.0, 9.0, 9.0), 0.0);
    assert_close(angle, 9.0, 0.0);
}

/* the angles are in (-pi, pi]: a half turn about x whose DCM carries a negative zero (atan2 gives
 * -pi for it) is roll +pi, as the command gate's range expects */
static void test_euler_angles_half_open(void **state)
{
    adcs_mat3_t m = adcs_mat3_identity();
    adcs_euler321_t e;
    (void)state;

    m.m[1][1] = -1.0;
    m.m[2][2] = -1.0;
    m.m[1][2] = -0.0;
    m.m[2][1] = 0.0;
    e = adcs_dcm_to_euler321(m);
    assert_true(e.roll_rad == ADCS_PI);
    assert_true(e.pitch_rad == 0.0);
    assert_true(e.yaw_rad == 0.0);
}

/* the error quaternion's DCM is A(q_BN) A(q_RN)^T, as documented, for attitudes that do not commute;
 * its small-angle vector is the same for dq and -dq (the same rotation) */
static void test_error_and_small_angle_conventions(void **state)
{
    sim_rng_t rng;
    int k;

    (void)state;
    sim_rng_seed(&rng, 41U);
    for (k = 0; k < 200; k++) {
        adcs_quat_t q_BN = sim_rng_quat(&rng);
        adcs_quat_t q_RN = sim_rng_quat(&rng);
        adcs_quat_t dq = adcs_quat_error(q_BN, q_RN);
        adcs_mat3_t want = adcs_mat3_mul(adcs_quat_to_dcm(q_BN), adcs_mat3_transpose(adcs_quat_to_dcm(q_RN)));
        adcs_mat3_t got = adcs_quat_to_dcm(dq);
        adcs_vec3_t small_dq;
        adcs_quat_t neg;
        size_t i;
        size_t j;
        assert_true(dq.q[3] >= 0.0);
        for (i = 0U; i < 3U; i++) {
            for (j = 0U; j < 3U; j++) {
                assert_close(got.m[i][j], want.m[i][j], 1e-12);
            }
        }
        /* a small rotation, and its negative quaternion */
        dq = adcs_quat_from_rotvec(sim_rng_vec3(&rng, 0.01));
        neg = adcs_quat(-dq.q[0], -dq.q[1], -dq.q[2], -dq.q[3]);
        small_dq = adcs_quat_small_angle(dq);
        for (i = 0U; i < 3U; i++) {
            assert_close(adcs_quat_small_angle(neg).v[i], small_dq.v[i], 1e-15);
            assert_close(small_dq.v[i], 2.0 * dq.q[i], 1e-15);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_euler_angles_half_open),
        cmocka_unit_test(test_yaw_90_maps_reference_x_to_minus_body_y),
        cmocka_unit_test(test_roll_90_maps_reference_y_to_minus_body_z),
        cmocka_unit_test(test_paper_maneuver_30_30_tilts_41_4_deg),
        cmocka_unit_test(test_mul_composes_like_matrices),
        cmocka_unit_test(test_propagate_positive_z_rate_is_positive_yaw),
        cmocka_unit_test(test_propagate_matches_kinematic_model),
        cmocka_unit_test(test_shepperd_near_180),
        cmocka_unit_test(test_rotvec_and_axis_angle_examples),
        cmocka_unit_test(test_error_and_eigenangle_examples),
        cmocka_unit_test(test_euler_at_pitch_singularity),
        cmocka_unit_test(test_property_quat_dcm_round_trip),
        cmocka_unit_test(test_property_composition_is_matrix_product),
        cmocka_unit_test(test_property_euler_round_trip),
        cmocka_unit_test(test_property_any_attitude_through_euler),
        cmocka_unit_test(test_property_rotvec_axis_angle_round_trip),
        cmocka_unit_test(test_property_small_steps_equal_one_large),
        cmocka_unit_test(test_property_norm_kept_over_a_million_steps),
        cmocka_unit_test(test_error_statuses),
        cmocka_unit_test(test_error_and_small_angle_conventions),
    };

    return cmocka_run_group_tests_name("quat", tests, NULL, NULL);
}
