/* tests/test_loss.c - the five criteria of SPEC 3 against an independent
 * recomputation on small paths (cond from a Jacobi eigen-solver of the
 * Gram matrix of a finite-difference Jacobian), the per-group parts, the
 * weights and the infeasible penalty. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static zk_model_t M;

/* Eigenvalues of a symmetric 3x3 by cyclic Jacobi rotations. */
static void jacobi3(double A[3][3], double ev[3])
{
    for (int sweep = 0; sweep < 50; sweep++)
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                if (fabs(A[p][q]) < 1e-300) continue;
                double th = 0.5 * atan2(2 * A[p][q], A[q][q] - A[p][p]);
                double c = cos(th), s = sin(th);
                for (int k = 0; k < 3; k++) {
                    double a = A[k][p], b = A[k][q];
                    A[k][p] = c * a - s * b;
                    A[k][q] = s * a + c * b;
                }
                for (int k = 0; k < 3; k++) {
                    double a = A[p][k], b = A[q][k];
                    A[p][k] = c * a - s * b;
                    A[q][k] = s * a + c * b;
                }
            }
    for (int i = 0; i < 3; i++) ev[i] = A[i][i];
}

/* cond_t and cond_r from finite differences of FK (tool0 position and
 * orientation), singular values via the Gram matrix's eigenvalues. */
static void cond_fd(const double q[ZK_NJ], double *ct, double *cr)
{
    double J[6][6];
    zk_fd_jacobian(&M, q, 1e-7, J);
    for (int blk = 0; blk < 2; blk++) {
        double G[3][3], ev[3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = 0;
                for (int k = 0; k < 6; k++) s += J[3 * blk + i][k] * J[3 * blk + j][k];
                G[i][j] = s;
            }
        jacobi3(G, ev);
        double mx = fmax(ev[0], fmax(ev[1], ev[2])), mn = fmin(ev[0], fmin(ev[1], ev[2]));
        *(blk ? cr : ct) = sqrt(mx / mn);
    }
}

static void test_criteria_recomputed(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 17);
    for (int trial = 0; trial < 20; trial++) {
        double q[5][ZK_NJ];
        unsigned char ok[5] = {1, 1, 1, 1, 1};
        zk_rand_config(&r, &M, 0.05, q[0]);
        for (int k = 1; k < 5; k++)
            for (int i = 0; i < ZK_NJ; i++) {
                double v = q[k - 1][i] + zk_rng_uniform(&r, -0.3, 0.3);
                q[k][i] = fmin(fmax(v, M.joint[i].min + 0.01), M.joint[i].max - 0.01);
            }
        double v[ZK_NJ];
        for (int i = 0; i < ZK_NJ; i++) v[i] = M.joint[i].vmax * (0.5 + 0.1 * i);
        double crit[ZK_NCRIT];
        zk_criteria(&M, (const double(*)[ZK_NJ])q, ok, 5, v, ZK_COND_ROWS, crit);
        double time = 0, ct = 0, cr = 0, dmin = INFINITY, d0 = INFINITY;
        for (int k = 1; k < 5; k++) {
            double seg = 0;
            for (int i = 0; i < ZK_NJ; i++) seg = fmax(seg, fabs(q[k][i] - q[k - 1][i]) / v[i]);
            time += seg;
            double a = 0, b = 0;
            cond_fd(q[k], &a, &b);
            ct = fmax(ct, a);
            cr = fmax(cr, b);
            for (int i = 1; i < ZK_NJ; i++) {
                const zk_joint_t *j = &M.joint[i];
                dmin = fmin(dmin, fmin(fabs(q[k][i] - j->min), fabs(q[k][i] - j->max)) /
                                      (fabs(j->max) + fabs(j->min)));
            }
            const zk_joint_t *j = &M.joint[0];
            d0 = fmin(d0, fmin(fabs(q[k][0] - j->min), fabs(q[k][0] - j->max)) /
                              (fabs(j->max) + fabs(j->min)));
        }
        zk_assert_near(crit[ZK_CRIT_TIME], time, 1e-12, "trial %d: time", trial);
        zk_assert_near(crit[ZK_CRIT_COND_T], ct, 1e-5 * ct, "trial %d: cond_t", trial);
        zk_assert_near(crit[ZK_CRIT_COND_R], cr, 1e-5 * cr, "trial %d: cond_r", trial);
        zk_assert_near(crit[ZK_CRIT_LIMITS], 1 / dmin, 1e-9 / dmin, "trial %d: limits", trial);
        zk_assert_near(crit[ZK_CRIT_TRACK], 1 / d0, 1e-9 / d0, "trial %d: track", trial);
        double w[ZK_NCRIT] = {1, 2, 0.5, 0.25, 3};
        double want = time + 2 * ct + 0.5 * cr + 0.25 / dmin + 3 / d0;
        zk_assert_near(zk_loss_of(w, crit, 0), want, 1e-5 * want, "trial %d: weighted loss", trial);
        /* per-group parts: sum of times, maxima of the rest */
        short grp[5] = {-1, 0, 0, 1, 1};
        zk_group_parts_t parts[2];
        zk_criteria_parts(&M, (const double(*)[ZK_NJ])q, ok, grp, 5, v, ZK_COND_ROWS, parts, 2);
        double red[ZK_NCRIT];
        zk_criteria_reduce(parts, 2, red);
        for (int j = 0; j < ZK_NCRIT; j++)
            zk_assert_near(red[j], crit[j], 1e-12 * fabs(crit[j]),
                           "trial %d: criterion %d reduced from the group parts", trial, j);
        if (!(parts[0].c[0] > 0 && parts[1].c[0] > 0))
            fail_msg("trial %d: group times %g and %g, want both > 0", trial, parts[0].c[0],
                     parts[1].c[0]);
    }
}

static void test_infeasible_and_weights(void **st)
{
    (void)st;
    double c[ZK_NCRIT] = {3, 5, 7, 11, 13}, w[ZK_NCRIT] = {1, 1, 1, 1, 1};
    zk_assert_near(zk_loss_of(w, c, 0), 39, 0, "unit weights");
    /* infeasible paths rank by their count, above every feasible one */
    zk_assert_near(zk_loss_of(w, c, 1), 1e9 + 1, 0, "one infeasible point");
    assert_true(zk_loss_of(w, c, 2) > zk_loss_of(w, c, 1));
    /* a zero weight leaves an infinite criterion out (no 0 * inf) */
    double ci[ZK_NCRIT] = {3, INFINITY, 7, 11, 13}, w0[ZK_NCRIT] = {1, 0, 1, 1, 1};
    zk_assert_near(zk_loss_of(w0, ci, 0), 34, 0, "zero weight on an infinite criterion");
    /* skipped infeasible points: segments join the feasible ones */
    double q[3][ZK_NJ] = {{0}, {0.3, 0.5, 0, 0, 0, 0.4, 0}, {0.1, 0.2, 0, 0, 0, 0.4, 0}};
    unsigned char ok[3] = {1, 0, 1};
    double v[ZK_NJ] = {1, 1, 1, 1, 1, 1, 1}, crit[ZK_NCRIT];
    zk_criteria(&M, (const double(*)[ZK_NJ])q, ok, 3, v, ZK_COND_ROWS, crit);
    zk_assert_near(crit[ZK_CRIT_TIME], 0.4, 1e-15, "time across a skipped point"); /* 0 -> 2 */
    short grp[3] = {-1, 0, 0};
    zk_group_parts_t p;
    zk_criteria_parts(&M, (const double(*)[ZK_NJ])q, ok, grp, 3, v, ZK_COND_ROWS, &p, 1);
    assert_int_equal(p.infeasible, 1);
}

/* Criterion 6 (SPEC 10.3): 0 without obstacles and then left out of the
 * sum (the loss is the five-term sum bit for bit); per group the maximum
 * of 0.1 m / c over its points and joint-move configurations; the joint
 * moves' infeasible configurations counted in their group. */
static void test_clearance_criterion(void **st)
{
    (void)st;
    double c[ZK_NCRIT] = {3.1, 5.3, 7.7, 11.9, 13.3, 0}, w[ZK_NCRIT] = {1.5, 1.25, 0.75, 2, 3, 1};
    double five = 0;
    for (int j = 0; j < ZK_NCRIT_BASE; j++) five += w[j] * c[j];
    assert_true(zk_loss_of(w, c, 0) == five);
    c[ZK_CRIT_CLEARANCE] = 0.4;
    assert_true(zk_loss_of(w, c, 0) == five + 0.4);
    w[ZK_CRIT_CLEARANCE] = 2.5;
    assert_true(zk_loss_of(w, c, 0) == five + 2.5 * 0.4);
    w[ZK_CRIT_CLEARANCE] = 0;
    c[ZK_CRIT_CLEARANCE] = INFINITY;
    assert_true(zk_loss_of(w, c, 0) == five); /* weight 0: left out even at +inf */
    /* the parts: group 0 has points 1, 2 (with a joint move), group 1 point 3 */
    static zk_path_plan_t plan;
    plan.n = 4;
    plan.n_groups = 2;
    plan.group[0] = -1;
    plan.group[1] = plan.group[2] = 0;
    plan.group[3] = 1;
    zk_point_clearance_t clr[4];
    for (int k = 0; k < 4; k++)
        clr[k] = (zk_point_clearance_t){INFINITY, INFINITY, -1, -1, -1, -1, 0, 0};
    clr[1].at = 0.5;
    clr[2].at = 0.2;
    clr[2].move = 0.08;
    clr[2].move_j = 2;
    clr[3].at = 0.25;
    clr[3].move = -0.01; /* inside an obstacle: +inf, and counted */
    clr[3].move_j = 1;
    clr[3].move_bad = 2;
    zk_group_parts_t parts[2];
    memset(parts, 0, sizeof parts);
    parts[1].infeasible = 1;
    zk_clearance_parts(&plan, clr, parts);
    zk_assert_near(parts[0].c[ZK_CRIT_CLEARANCE], 0.1 / 0.08, 0, "group 0: its joint move is closest");
    assert_true(isinf(parts[1].c[ZK_CRIT_CLEARANCE]));
    assert_int_equal(parts[0].infeasible, 0);
    assert_int_equal(parts[1].infeasible, 3);
    double red[ZK_NCRIT];
    zk_criteria_reduce(parts, 1, red);
    zk_assert_near(red[ZK_CRIT_CLEARANCE], 0.1 / 0.08, 0, "reduced over group 0");
    /* without obstacles the parts' sixth entry stays 0 */
    double q[2][ZK_NJ] = {{0}, {0.1, 0.2, 0, 0, 0, 0.4, 0}};
    unsigned char ok[2] = {1, 1};
    double v[ZK_NJ] = {1, 1, 1, 1, 1, 1, 1};
    zk_criteria(&M, (const double(*)[ZK_NJ])q, ok, 2, v, ZK_COND_ROWS, red);
    assert_true(red[ZK_CRIT_CLEARANCE] == 0);
}

/* The criteria table (criteria.h): a row per criterion, each named (a
 * distinct C identifier, as CSV columns and JSON keys take it) with a unit
 * and a line saying what it measures; the obstacles-only ones are exactly
 * those after ZK_NCRIT_BASE (the weights rule and the JSON's counts rest
 * on it); the positions' names are the outputs' of before. */
static void test_criteria_table(void **st)
{
    (void)st;
    for (int j = 0; j < ZK_NCRIT; j++) {
        const zk_criterion_t *c = &zk_crit_table[j];
        assert_non_null(c->name);
        assert_non_null(c->unit);
        assert_non_null(c->what);
        assert_true(c->name[0] >= 'a' && c->name[0] <= 'z' && c->unit[0] && strlen(c->what) > 20);
        for (const char *p = c->name; *p; p++) assert_true((*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '_');
        for (int k = 0; k < j; k++) assert_string_not_equal(c->name, zk_crit_table[k].name);
        assert_int_equal(c->obstacles_only, j >= ZK_NCRIT_BASE);
        assert_true(c->inf >= ZK_CRIT_INF_LIMIT && c->inf <= ZK_CRIT_INF_NONE);
    }
    assert_string_equal(zk_crit_table[ZK_CRIT_TIME].name, "time");
    assert_string_equal(zk_crit_table[ZK_CRIT_COND_T].name, "cond_t");
    assert_string_equal(zk_crit_table[ZK_CRIT_COND_R].name, "cond_r");
    assert_string_equal(zk_crit_table[ZK_CRIT_LIMITS].name, "limits");
    assert_string_equal(zk_crit_table[ZK_CRIT_TRACK].name, "track");
    assert_string_equal(zk_crit_table[ZK_CRIT_CLEARANCE].name, "clearance");
    assert_int_equal(zk_crit_table[ZK_CRIT_COND_T].inf, ZK_CRIT_INF_SINGULAR);
    assert_int_equal(zk_crit_table[ZK_CRIT_TRACK].inf, ZK_CRIT_INF_LIMIT);
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_criteria_recomputed),
        cmocka_unit_test(test_infeasible_and_weights),
        cmocka_unit_test(test_clearance_criterion),
        cmocka_unit_test(test_criteria_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
