/* tests/test_jacobian.c - the geometric Jacobian against finite differences
 * of FK, and the closed-form condition numbers on matrices with known
 * singular values, singular configurations and bad input. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static zk_model_t M;

static void test_jacobian_finite_differences(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 31);
    const double h = 1e-6;
    for (int it = 0; it < 500; it++) {
        double q[ZK_NJ], J[6][6];
        zk_rand_config(&r, &M, 0, q);
        assert_int_equal(zk_jacobian(&M, q, J), ZK_OK);
        double F[6][6];
        zk_fd_jacobian(&M, q, h, F);
        for (int i = 0; i < 6; i++)
            for (int c = 0; c < 6; c++)
                zk_assert_near(J[i][c], F[i][c], 1e-7, "sample %d: J[%d][%d] against finite differences",
                               it, i, c);
    }
}

/* cond within a relative tolerance; the caller's line in the message */
#define rel(got, want, tol) \
    zk_assert_near(got, want, (tol) * fabs((double)(want)), "cond, relative tolerance %g", tol)

static void test_cond_known(void **st)
{
    (void)st;
    double a[6][3] = {{1, 0, 0}, {0, 2, 0}, {0, 0, 4}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    rel(zk_cond3((const double(*)[3])a, 3), 4, 1e-14);
    rel(zk_cond3((const double(*)[3])a, 6), 4, 1e-14);
    /* equal singular values (double roots everywhere) */
    double b[3][3] = {{3, 0, 0}, {0, 3, 0}, {0, 0, 3}};
    rel(zk_cond3((const double(*)[3])b, 3), 1, 1e-14);
    /* ill-conditioned, still exact: singular values 1, 1, 1e-6 */
    double c[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1e-6}};
    rel(zk_cond3((const double(*)[3])c, 3), 1e6, 1e-12);
    /* rank 2 -> infinite */
    double d[4][3] = {{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, -1, 0}};
    assert_true(isinf(zk_cond3((const double(*)[3])d, 4)));
    double z[3][3] = {{0}};
    assert_true(isinf(zk_cond3((const double(*)[3])z, 3)));
    /* a rotated copy has the same condition number; 3x6 with known
     * singular values from two orthogonal column sets: A = U diag(s) V^T */
    zk_rng_t r;
    zk_rng_seed(&r, 3);
    for (int it = 0; it < 200; it++) {
        zk_pose_t p = {{0, 0, 0}, {zk_rng_uniform(&r, -1, 1), zk_rng_uniform(&r, -1, 1),
                                   zk_rng_uniform(&r, -1, 1), zk_rng_uniform(&r, -1, 1)}};
        double n = sqrt(p.q[0] * p.q[0] + p.q[1] * p.q[1] + p.q[2] * p.q[2] + p.q[3] * p.q[3]);
        for (int i = 0; i < 4; i++) p.q[i] /= n;
        zk_tf_t U;
        zk_tf_from_pose(&p, &U);
        double s[3] = {zk_rng_uniform(&r, 0.5, 2), zk_rng_uniform(&r, 0.5, 2),
                       pow(10, -zk_rng_uniform(&r, 0, 5))};
        /* V^T rows: orthonormal 3 x 6 from a 6-d Householder-free choice:
         * columns e_k and e_{k+3} mixed with cos/sin */
        double th[3] = {zk_rng_uniform(&r, 0, 3), zk_rng_uniform(&r, 0, 3),
                        zk_rng_uniform(&r, 0, 3)};
        double cols[6][3];
        for (int j = 0; j < 6; j++)
            for (int i = 0; i < 3; i++) {
                double v = 0;
                for (int k = 0; k < 3; k++) {
                    double vt = j == k ? cos(th[k]) : (j == k + 3 ? sin(th[k]) : 0);
                    v += U.R[i][k] * s[k] * vt;
                }
                cols[j][i] = v;
            }
        double smax = fmax(s[0], fmax(s[1], s[2])), smin = fmin(s[0], fmin(s[1], s[2]));
        rel(zk_cond3((const double(*)[3])cols, 6), smax / smin, 1e-9);
    }
}

/* SPEC 3: a block is singular (+inf) when sigma_min <= n eps sigma_max,
 * n its column count; just above that it is a (large) number */
static void test_cond_singular_rule(void **st)
{
    (void)st;
    const double eps = 2.220446049250313e-16;
    double a[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 4 * eps}};
    rel(zk_cond3((const double(*)[3])a, 3), 1 / (4 * eps), 1e-12);
    a[2][2] = 2 * eps; /* below 3 eps: rounding */
    assert_true(isinf(zk_cond3((const double(*)[3])a, 3)));
    /* 3 x 6: the threshold is 6 eps */
    double b[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 7 * eps}, {0}, {0}, {0}};
    rel(zk_cond3((const double(*)[3])b, 6), 1 / (7 * eps), 1e-12);
    b[2][2] = 5 * eps;
    assert_true(isinf(zk_cond3((const double(*)[3])b, 6)));
    /* 3 x 4 (padded inside): its own threshold, 4 eps */
    double c[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 5 * eps}, {0}};
    assert_true(isfinite(zk_cond3((const double(*)[3])c, 4)));
    c[2][2] = 3 * eps;
    assert_true(isinf(zk_cond3((const double(*)[3])c, 4)));
}

/* Distance of tool0 from the S axis (joint 1's z line). */
static double zk__off_s_axis(const double q[ZK_NJ])
{
    zk_fk_t fk;
    assert_int_equal(zk_fk(&M, q, &fk), ZK_OK);
    double r[3], z[3], d = 0, h = 0;
    for (int i = 0; i < 3; i++) {
        r[i] = fk.frame[6].p[i] - fk.frame[0].p[i];
        z[i] = fk.frame[0].R[i][2];
        d += r[i] * z[i];
    }
    for (int i = 0; i < 3; i++) h += (r[i] - d * z[i]) * (r[i] - d * z[i]);
    return sqrt(h);
}

/* Rows mode at two arm singularities of the nominal GP180 (q4 = q5 = 0:
 * the whole arm in its vertical plane). */
static void test_cond_rows_singular(void **st)
{
    (void)st;
    double ct, cr;
    /* shoulder: tool0 on the S axis (q2 found by bisection): no joint moves
     * tool0 across the arm's plane -> the linear block has rank 2. It
     * computed 9.8e15 before the rule. */
    double sh[ZK_NJ] = {0, 0, -0.23692964521631843, 1.2, 0, 0, 0};
    assert_true(zk__off_s_axis(sh) < 1e-14);
    assert_int_equal(zk_cond(&M, sh, ZK_COND_ROWS, &ct, &cr), ZK_OK);
    assert_true(isinf(ct) && isfinite(cr));
    /* 1 mm off the axis it is a number again */
    sh[2] += 1e-3;
    assert_true(zk__off_s_axis(sh) > 1e-4);
    assert_int_equal(zk_cond(&M, sh, ZK_COND_ROWS, &ct, &cr), ZK_OK);
    assert_true(isfinite(ct) && ct > 1e2);
    /* forearm vertical (q3 = 90 deg): S, R and T axes vertical, L, U and B
     * parallel -> the angular block has rank 2 (1.7e16 before the rule) */
    double up[ZK_NJ] = {0, 0, 0, M_PI / 2, 0, 0, 0};
    assert_int_equal(zk_cond(&M, up, ZK_COND_ROWS, &ct, &cr), ZK_OK);
    assert_true(isinf(cr) && isfinite(ct));
}

static void test_cond_modes(void **st)
{
    (void)st;
    double q[ZK_NJ] = {0, 0.3, 0.2, -0.4, 0.5, 0.9, 0.1}, ct, cr, wt, wr;
    assert_int_equal(zk_cond(&M, q, ZK_COND_ROWS, &ct, &cr), ZK_OK);
    assert_int_equal(zk_cond(&M, q, ZK_COND_WRIST, &wt, &wr), ZK_OK);
    assert_true(isfinite(ct) && ct >= 1 && isfinite(cr) && cr >= 1);
    assert_true(isfinite(wt) && wt >= 1 && isfinite(wr) && wr >= 1);
    /* the wrist mode's angular block is exactly the three wrist axes:
     * at q5 = 0, R and T align -> +inf (it computed 2.2e16 here and 8.7e48
     * at q = 0: rounding, not a condition number) */
    q[5] = 0;
    assert_int_equal(zk_cond(&M, q, ZK_COND_WRIST, &wt, &wr), ZK_OK);
    assert_true(isinf(wr) && wr > 0);
    assert_true(isfinite(wt));
    double q0[ZK_NJ] = {0};
    assert_int_equal(zk_cond(&M, q0, ZK_COND_WRIST, &wt, &wr), ZK_OK);
    assert_true(isinf(wr) && isfinite(wt));
    /* rows mode stays finite there: S, L and U add angular directions */
    assert_int_equal(zk_cond(&M, q, ZK_COND_ROWS, &ct, &cr), ZK_OK);
    assert_true(isfinite(cr) && cr < 1e3);
    /* stretched elbow: the wrist-centre block loses rank */
    double s[ZK_NJ] = {0, 0.2, 0.1, M.prep.gamma, 0.3, 0.6, 0.2};
    assert_int_equal(zk_cond(&M, s, ZK_COND_WRIST, &wt, &wr), ZK_OK);
    assert_true(isinf(wt) && isfinite(wr));
    /* bad input */
    assert_int_equal(zk_cond(&M, q, (zk_cond_mode)9, &ct, &cr), ZK_EINVAL);
    q[2] = NAN;
    assert_int_equal(zk_cond(&M, q, ZK_COND_ROWS, &ct, &cr), ZK_ENONFINITE);
    double J[6][6];
    assert_int_equal(zk_jacobian(&M, q, J), ZK_ENONFINITE);
    assert_int_equal(zk_cond_from_fk(NULL, ZK_COND_ROWS, &ct, &cr), ZK_EINVAL);
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jacobian_finite_differences),
        cmocka_unit_test(test_cond_known),
        cmocka_unit_test(test_cond_singular_rule),
        cmocka_unit_test(test_cond_rows_singular),
        cmocka_unit_test(test_cond_modes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
