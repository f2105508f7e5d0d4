/* tests/test_fk.c - forward kinematics: the q = 0 values of SPEC 1.1, each
 * joint alone at +-90 deg checked by hand, and random configurations
 * against an independent product-of-exponentials model built from the
 * joint axes SPEC 1.1 lists (S +z, L +y, U -y, R -x, B -y, T -x). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static zk_model_t M;


static void test_zero(void **st)
{
    (void)st;
    double q[ZK_NJ] = {0};
    zk_fk_t fk;
    assert_int_equal(zk_fk(&M, q, &fk), ZK_OK);
    const zk_tf_t *t = &fk.frame[6];
    zk_assert_near(t->p[0], 2.140, 1e-12, "q = 0: tool0 x");
    zk_assert_near(t->p[1], 0, 1e-12, "q = 0: tool0 y");
    zk_assert_near(t->p[2], 2.556, 1e-12, "q = 0: tool0 z");
    /* tool0 z = +x_W, x = +z_W */
    zk_assert_near(t->R[0][2], 1, 1e-12, "q = 0: tool0 z axis");
    zk_assert_near(t->R[2][0], 1, 1e-12, "q = 0: tool0 x axis");
    /* P */
    zk_assert_near(fk.frame[5].p[0], 1.915, 1e-12, "q = 0: P x");
    zk_assert_near(fk.frame[5].p[2], 2.556, 1e-12, "q = 0: P z");
    double p[3];
    assert_int_equal(zk_fk_wrist(&M, q, p), ZK_OK);
    zk_assert_near(p[0], 1.915, 1e-12, "q = 0: zk_fk_wrist x");
    zk_assert_near(p[1], 0, 1e-12, "q = 0: zk_fk_wrist y");
    zk_assert_near(p[2], 2.556, 1e-12, "q = 0: zk_fk_wrist z");
    /* axes S +z, L +y, U -y, R -x, B -y, T -x */
    static const double ax[6][3] = {{0, 0, 1}, {0, 1, 0}, {0, -1, 0},
                                    {-1, 0, 0}, {0, -1, 0}, {-1, 0, 0}};
    for (int i = 0; i < 6; i++)
        for (int k = 0; k < 3; k++)
            zk_assert_near(fk.frame[i].R[k][2], ax[i][k], 1e-12, "q = 0: axis of joint %d [%d]",
                           i + 1, k);
    /* the track runs along +x_W */
    zk_assert_near(fk.base.R[0][2], 1, 0, "track direction");
    /* the tool frame equals tool0 with the identity tool */
    assert_memory_equal(&fk.tool, &fk.frame[6], sizeof fk.tool);
}

/* Joint alone at +-90 deg: expected tool0 origin and tool0 z, x axes. */
static void test_single_joints(void **st)
{
    (void)st;
    struct { int j; double ang; double p[3], z[3], x[3]; } cases[] = {
        {1, +90, {0, 2.140, 2.556}, {0, 1, 0}, {0, 0, 1}},
        {1, -90, {0, -2.140, 2.556}, {0, -1, 0}, {0, 0, 1}},
        /* L +90: the upper arm lies forward, the forearm points down */
        {2, +90, {1.775, 0, -0.709}, {0, 0, -1}, {1, 0, 0}},
        /* L -90: the upper arm backward, the forearm up */
        {2, -90, {-1.125, 0, 2.921}, {0, 0, 1}, {-1, 0, 0}},
        /* U +90 (about -y): forearm up */
        {3, +90, {0.025, 0, 4.071}, {0, 0, 1}, {-1, 0, 0}},
        {3, -90, {0.625, 0, 0.441}, {0, 0, -1}, {1, 0, 0}},
        /* R about -x: position fixed, tool x turns from +z toward +y */
        {4, +90, {2.140, 0, 2.556}, {1, 0, 0}, {0, 1, 0}},
        {4, -90, {2.140, 0, 2.556}, {1, 0, 0}, {0, -1, 0}},
        /* B about -y through P: the flange swings up */
        {5, +90, {1.915, 0, 2.781}, {0, 0, 1}, {-1, 0, 0}},
        {5, -90, {1.915, 0, 2.331}, {0, 0, -1}, {1, 0, 0}},
        {6, +90, {2.140, 0, 2.556}, {1, 0, 0}, {0, 1, 0}},
        {6, -90, {2.140, 0, 2.556}, {1, 0, 0}, {0, -1, 0}},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double q[ZK_NJ] = {0};
        q[cases[c].j] = cases[c].ang * M_PI / 180;
        zk_tf_t t;
        assert_int_equal(zk_fk_tool(&M, q, &t), ZK_OK);
        for (int k = 0; k < 3; k++) {
            zk_assert_near(t.p[k], cases[c].p[k], 1e-12, "joint %d at %+g deg: p[%d]", cases[c].j,
                           cases[c].ang, k);
            zk_assert_near(t.R[k][2], cases[c].z[k], 1e-12, "joint %d at %+g deg: z[%d]",
                           cases[c].j, cases[c].ang, k);
            zk_assert_near(t.R[k][0], cases[c].x[k], 1e-12, "joint %d at %+g deg: x[%d]",
                           cases[c].j, cases[c].ang, k);
        }
    }
    /* the track moves everything along +x */
    double q[ZK_NJ] = {0.7, 0, 0, 0, 0, 0, 0};
    zk_tf_t t;
    zk_fk_tool(&M, q, &t);
    zk_assert_near(t.p[0], 2.840, 1e-12, "track at 0.7");
}

/* Rodrigues rotation about unit axis w by angle th through point c. */
static void screw(zk_tf_t *out, const double w[3], const double c[3], double th)
{
    double K[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
    double s = sin(th), v = 1 - cos(th);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double kk = 0;
            for (int k = 0; k < 3; k++) kk += K[i][k] * K[k][j];
            out->R[i][j] = (i == j) + s * K[i][j] + v * kk;
        }
    for (int i = 0; i < 3; i++) {
        double rc = 0;
        for (int k = 0; k < 3; k++) rc += out->R[i][k] * c[k];
        out->p[i] = c[i] - rc;
    }
}

static void test_product_of_exponentials(void **st)
{
    (void)st;
    static const double w[6][3] = {{0, 0, 1}, {0, 1, 0}, {0, -1, 0},
                                   {-1, 0, 0}, {0, -1, 0}, {-1, 0, 0}};
    static const double c[6][3] = {{0, 0, 0}, {0.325, 0, 1.106}, {0.325, 0, 2.256},
                                   {0, 0, 2.556}, {1.915, 0, 2.556}, {0, 0, 2.556}};
    zk_tf_t home = {{{0, 0, 1}, {0, -1, 0}, {1, 0, 0}}, {2.140, 0, 2.556}};
    zk_rng_t r;
    zk_rng_seed(&r, 7);
    for (int n = 0; n < 2000; n++) {
        double q[ZK_NJ];
        zk_rand_config(&r, &M, 0, q);
        zk_tf_t T, S;
        zk_tf_identity(&T);
        T.p[0] = q[0];
        for (int i = 0; i < 6; i++) {
            screw(&S, w[i], c[i], q[i + 1]);
            zk_tf_mul(&T, &S, &T);
        }
        zk_tf_mul(&T, &home, &T);
        zk_tf_t f;
        assert_int_equal(zk_fk_tool(&M, q, &f), ZK_OK);
        zk_assert_near(zk_tf_pos_err(&T, &f), 0, 1e-12, "sample %d: position", n);
        zk_assert_near(zk_tf_rot_err(&T, &f), 0, 1e-12, "sample %d: rotation", n);
        zk_fk_t all;
        zk_fk(&M, q, &all);
        /* the closed form (zk_fk_tool) and the row chain (zk_fk) agree */
        zk_assert_near(zk_tf_pos_err(&all.frame[6], &f), 0, 1e-14, "sample %d: zk_fk position", n);
        zk_assert_near(zk_tf_rot_err(&all.frame[6], &f), 0, 1e-14, "sample %d: zk_fk rotation", n);
    }
}

static void test_bad_input(void **st)
{
    (void)st;
    double q[ZK_NJ] = {0};
    zk_fk_t fk;
    zk_tf_t t;
    q[3] = NAN;
    assert_int_equal(zk_fk(&M, q, &fk), ZK_ENONFINITE);
    q[3] = INFINITY;
    assert_int_equal(zk_fk_tool(&M, q, &t), ZK_ENONFINITE);
    q[3] = 0;
    assert_int_equal(zk_fk(NULL, q, &fk), ZK_EINVAL);
    assert_int_equal(zk_fk(&M, NULL, &fk), ZK_EINVAL);
    zk_model_t bad;
    memset(&bad, 0, sizeof bad); /* never validated */
    assert_int_equal(zk_fk(&bad, q, &fk), ZK_EINVAL);
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero),
        cmocka_unit_test(test_single_joints),
        cmocka_unit_test(test_product_of_exponentials),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
