/* tests/test_geometry.c - quaternion checks and conversions, transform
 * products and inverses. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static void test_normalize(void **st)
{
    (void)st;
    zk_pose_t p = {{1, 2, 3}, {0.7071, 0.7071, 0, 0}}, o;
    assert_int_equal(zk_pose_normalize(&p, &o), ZK_OK);
    zk_assert_near(o.q[0], sqrt(0.5), 1e-15, "normalized q[0]");
    p.q[0] = 1.0011; p.q[1] = 0; /* norm 1.0011: beyond 1e-3 */
    assert_int_equal(zk_pose_normalize(&p, &o), ZK_EQUAT);
    p.q[0] = 0.9991; /* within */
    assert_int_equal(zk_pose_normalize(&p, &o), ZK_OK);
    zk_assert_near(o.q[0], 1.0, 0, "norm 0.9991 normalized");
    p.p[0] = NAN;
    assert_int_equal(zk_pose_normalize(&p, &o), ZK_ENONFINITE);
    assert_int_equal(zk_pose_normalize(NULL, &o), ZK_EINVAL);
    /* in place */
    zk_pose_t q = {{0, 0, 0}, {0, 0, 0, 1.0005}};
    assert_int_equal(zk_pose_normalize(&q, &q), ZK_OK);
    zk_assert_near(q.q[3], 1.0, 0, "normalized in place");
}

static void test_conversions(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 1);
    for (int it = 0; it < 5000; it++) {
        zk_pose_t p = {{zk_rng_uniform(&r, -3, 3), zk_rng_uniform(&r, -3, 3), 0},
                       {zk_rng_uniform(&r, -1, 1), zk_rng_uniform(&r, -1, 1),
                        zk_rng_uniform(&r, -1, 1), zk_rng_uniform(&r, -1, 1)}};
        if (it % 4 == 1) p.q[0] = 0; /* 180 deg rotations exercise Shepperd's branches */
        double n = sqrt(p.q[0] * p.q[0] + p.q[1] * p.q[1] + p.q[2] * p.q[2] + p.q[3] * p.q[3]);
        for (int i = 0; i < 4; i++) p.q[i] /= n;
        zk_tf_t t, ti, e;
        zk_tf_from_pose(&p, &t);
        zk_pose_t b;
        zk_pose_from_tf(&t, &b);
        assert_true(b.q[0] >= 0);
        double s = (p.q[0] < 0 || (p.q[0] == 0 && b.q[1] * p.q[1] + b.q[2] * p.q[2] +
                                                     b.q[3] * p.q[3] < 0)) ? -1 : 1;
        for (int i = 0; i < 4; i++)
            zk_assert_near(b.q[i], s * p.q[i], 1e-14, "sample %d: quaternion round trip q[%d]", it, i);
        zk_tf_inv(&t, &ti);
        zk_tf_mul(&t, &ti, &e);
        zk_tf_t id;
        zk_tf_identity(&id);
        zk_assert_near(zk_tf_pos_err(&e, &id), 0, 1e-14, "sample %d: T T^-1 position", it);
        zk_assert_near(zk_tf_rot_err(&e, &id), 0, 1e-14, "sample %d: T T^-1 rotation", it);
        /* aliasing is allowed */
        zk_tf_t a = t;
        zk_tf_mul(&a, &a, &a);
        zk_tf_t sq;
        zk_tf_mul(&t, &t, &sq);
        assert_memory_equal(&a, &sq, sizeof a);
    }
    /* the nominal world_base quaternion is (0.5, -0.5, 0.5, -0.5) */
    zk_model_t m;
    zk_model_nominal(&m);
    zk_pose_t wb;
    zk_pose_from_tf(&m.world_base, &wb);
    static const double wbq[4] = {0.5, -0.5, 0.5, -0.5};
    for (int i = 0; i < 4; i++) zk_assert_near(wb.q[i], wbq[i], 1e-16, "world_base q[%d]", i);
}

/* One rotation, one quaternion: w > 0, or w = +0 and the first nonzero of
 * x, y, z positive (SPEC 6.3). Half turns have w = 0, where q and -q both
 * had w >= 0 and either (and -0) came out. */
static void test_quat_canonical(void **st)
{
    (void)st;
    const double h = sqrt(0.5);
    /* half turns about (-1, 0, 1)/sqrt2, -z, (0, -1, -1)/sqrt2: R = 2 a a^T - I */
    const double axes[3][3] = {{-h, 0, h}, {0, 0, -1}, {0, -h, -h}};
    const double want[3][4] = {{0, h, 0, -h}, {0, 0, 0, 1}, {0, 0, h, h}};
    for (int k = 0; k < 3; k++) {
        zk_tf_t t;
        zk_tf_identity(&t);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) t.R[i][j] = 2 * axes[k][i] * axes[k][j] - (i == j);
        zk_pose_t p;
        zk_pose_from_tf(&t, &p);
        assert_true(p.q[0] == 0 && !signbit(p.q[0]));
        for (int i = 1; i < 4; i++) zk_assert_near(p.q[i], want[k][i], 1e-15, "half turn %d: q[%d]", k, i);
    }
    /* joints whose tool pose is a half turn: it came out as (-0, -h, 0, h) */
    zk_model_t m;
    zk_model_nominal(&m);
    const double q[ZK_NJ] = {-0.5, 0, 0, M_PI, -1.5 * M_PI, 0, 1.5 * M_PI};
    zk_tf_t t;
    assert_int_equal(zk_fk_tool(&m, q, &t), ZK_OK);
    zk_pose_t p;
    zk_pose_from_tf(&t, &p);
    assert_true(p.q[0] == 0 && !signbit(p.q[0]));
    zk_assert_near(p.q[1], h, 1e-15, "fk half turn: x");
    zk_assert_near(p.q[3], -h, 1e-15, "fk half turn: z");
    /* quarter-step joints hit w = 0 often: the rule holds on every one */
    zk_rng_t r;
    zk_rng_seed(&r, 5);
    int zeros = 0;
    for (int it = 0; it < 20000; it++) {
        double g[ZK_NJ] = {zk_rng_uniform(&r, -1, 1)};
        for (int i = 1; i < ZK_NJ; i++) g[i] = floor(zk_rng_uniform(&r, -4, 5)) * M_PI / 2;
        assert_int_equal(zk_fk_tool(&m, g, &t), ZK_OK);
        zk_pose_from_tf(&t, &p);
        assert_true(p.q[0] >= 0 && !signbit(p.q[0]));
        if (p.q[0] == 0) {
            zeros++;
            int f = p.q[1] != 0 ? 1 : p.q[2] != 0 ? 2 : 3;
            if (!(p.q[f] > 0)) fail_msg("sample %d: w = 0 and q[%d] = %g", it, f, p.q[f]);
        }
    }
    assert_true(zeros > 100);
}

static void test_distance(void **st)
{
    (void)st;
    zk_tf_t a, b;
    zk_tf_identity(&a);
    zk_pose_t p = {{3, 4, 0}, {cos(0.05), 0, 0, sin(0.05)}};
    zk_tf_from_pose(&p, &b);
    double dp, dr;
    zk_tf_distance(&a, &b, &dp, &dr);
    zk_assert_near(dp, 5, 1e-15, "position distance");
    zk_assert_near(dr, 0.1, 1e-15, "rotation distance");
    zk_pose_t f = {{0, 0, 0}, {0, 1, 0, 0}};
    zk_tf_from_pose(&f, &b);
    zk_tf_distance(&a, &b, NULL, &dr);
    zk_assert_near(dr, M_PI, 1e-15, "rotation distance of a half turn");
}

/* A point through T equals the translation of T * Tr(p); aliasing works. */
static void test_apply(void **st)
{
    (void)st;
    zk_pose_t pose = {{0.3, -1.2, 2.0}, {0.5, 0.5, -0.5, 0.5}};
    zk_tf_t T, P, TP;
    zk_tf_from_pose(&pose, &T);
    zk_tf_identity(&P);
    double p[3] = {0.7, 0.1, -0.4}, out[3];
    for (int i = 0; i < 3; i++) P.p[i] = p[i];
    zk_tf_mul(&T, &P, &TP);
    zk_tf_apply(&T, p, out);
    for (int i = 0; i < 3; i++) zk_assert_near(out[i], TP.p[i], 1e-15, "point p[%d]", i);
    zk_tf_apply(&T, p, p); /* in place */
    for (int i = 0; i < 3; i++) assert_true(p[i] == out[i]);
    zk_rot_apply(T.R, P.p, out); /* a direction: no translation */
    for (int i = 0; i < 3; i++)
        zk_assert_near(out[i] + T.p[i], TP.p[i], 1e-15, "direction d[%d] plus T.p", i);
}

/* The vector helpers against their definitions; in-place outputs. */
static void test_vec3(void **st)
{
    (void)st;
    double a[3] = {1, 2, 3}, b[3] = {-2, 0.5, 4}, c[3];
    assert_true(zk_vec3_dot(a, b) == 11);
    zk_vec3_sub(a, b, c);
    assert_true(c[0] == 3 && c[1] == 1.5 && c[2] == -1);
    assert_true(zk_vec3_dist(a, b) == sqrt(9 + 2.25 + 1));
    assert_true(zk_vec3_norm(a) == sqrt(14.0));
    zk_vec3_cross(a, b, c);
    assert_true(c[0] == 6.5 && c[1] == -10 && c[2] == 4.5);
    assert_true(zk_vec3_dot(c, a) == 0 && zk_vec3_dot(c, b) == 0);
    zk_vec3_cross(a, b, a); /* in place */
    assert_memory_equal(a, c, sizeof c);
}

/* Rotation products and R^T v against the transforms; exp and log invert
 * each other (also near pi, where log takes the axis from the diagonal). */
static void test_rotations(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 5);
    for (int trial = 0; trial < 200; trial++) {
        double w[3], v[3], u[3], back[3], A[3][3], B[3][3], AB[3][3], AtB[3][3], col[3];
        double ang = trial < 20 ? M_PI - 1e-9 * trial : zk_rng_uniform(&r, 0, M_PI - 1e-3);
        for (int i = 0; i < 3; i++) v[i] = zk_rng_uniform(&r, -1, 1);
        double n = zk_vec3_norm(v);
        for (int i = 0; i < 3; i++) w[i] = v[i] / n * ang;
        zk_rot_exp(w, A);
        zk_rot_log(A, back);
        /* within 2e-8 of pi, w and -w are the same rotation to 4e-8 */
        double e = 0, e_neg = 0;
        for (int i = 0; i < 3; i++) {
            e = fmax(e, fabs(back[i] - w[i]));
            e_neg = fmax(e_neg, fabs(back[i] + w[i]));
        }
        if (!(e < 1e-7 || (trial < 20 && e_neg < 1e-7)))
            fail_msg("trial %d: angle %.17g, log error %g (%g the other way)", trial, ang, e, e_neg);
        double w2[3] = {zk_rng_uniform(&r, -2, 2), zk_rng_uniform(&r, -2, 2), 0.3};
        zk_rot_exp(w2, B);
        zk_tf_t TA = {.p = {0, 0, 0}}, TB = TA, TAB;
        memcpy(TA.R, A, sizeof A);
        memcpy(TB.R, B, sizeof B);
        zk_tf_mul(&TA, &TB, &TAB);
        zk_rot_mul(A, B, AB);
        assert_memory_equal(AB, TAB.R, sizeof AB);
        zk_tf_inv(&TA, &TA);
        zk_tf_mul(&TA, &TB, &TAB);
        zk_rot_tmul(A, B, AtB);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) assert_true(fabs(AtB[i][j] - TAB.R[i][j]) < 1e-15);
        zk_rot_tapply(A, v, u);
        zk_rot_apply(TA.R, v, back);
        assert_memory_equal(u, back, sizeof u);
        zk_rot_apply(A, u, u); /* back again, in place */
        for (int i = 0; i < 3; i++) assert_true(fabs(u[i] - v[i]) < 1e-15);
        zk_rot_col(A, 1, col);
        assert_true(col[0] == A[0][1] && col[1] == A[1][1] && col[2] == A[2][1]);
        zk_rot_mul(A, B, A); /* in place */
        assert_memory_equal(A, AB, sizeof AB);
    }
    double zero[3] = {0, 0, 0}, I[3][3], w[3];
    zk_rot_exp(zero, I);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) assert_true(I[i][j] == (i == j));
    zk_rot_log(I, w);
    assert_true(w[0] == 0 && w[1] == 0 && w[2] == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_normalize),
        cmocka_unit_test(test_conversions),
        cmocka_unit_test(test_quat_canonical),
        cmocka_unit_test(test_distance),
        cmocka_unit_test(test_apply),
        cmocka_unit_test(test_vec3),
        cmocka_unit_test(test_rotations),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
