/* tests/test_pareto.c - `zk wall --pareto`'s pieces (tools/wall/pareto.c): the
 * non-dominated filter on hand-made sets (ties, maximized objectives, NaN,
 * the default point kept when not dominated and dropped when dominated),
 * the filter's two defining properties on random sets, the grid syntax
 * and its points (the default always among them). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "wall/pareto.h"

static void test_two_objectives(void **st)
{
    (void)st;
    /* minimize both: (1,5) (2,2) (5,1) trade off; (3,3) and (2,4) are
     * dominated by (2,2) */
    const double obj[][2] = {{1, 5}, {2, 2}, {5, 1}, {3, 3}, {2, 4}};
    const int sense[2] = {+1, +1};
    unsigned char keep[5];
    assert_int_equal(zk_pareto_filter(&obj[0][0], 5, 2, sense, keep), 3);
    const unsigned char want[5] = {1, 1, 1, 0, 0};
    assert_memory_equal(keep, want, 5);
}

static void test_ties(void **st)
{
    (void)st;
    /* two equal points dominate neither: both kept; a third equal in one
     * objective and worse in the other is dropped */
    const double obj[][2] = {{1, 1}, {1, 1}, {1, 2}, {0.5, 3}};
    const int sense[2] = {+1, +1};
    unsigned char keep[4];
    assert_int_equal(zk_pareto_filter(&obj[0][0], 4, 2, sense, keep), 3);
    const unsigned char want[4] = {1, 1, 0, 1};
    assert_memory_equal(keep, want, 4);
}

static void test_maximized(void **st)
{
    (void)st;
    /* the study's five: time, cond_t, cond_r down; limits, clearance up */
    const double obj[][ZK_PARETO_OBJ] = {
        {380, 5.8, 9.3, 0.10, 0.05},  /* 0: the default */
        {370, 5.8, 9.3, 0.10, 0.04},  /* 1: faster but less clearance: both kept */
        {380, 5.8, 9.3, 0.09, 0.05},  /* 2: dominated by 0 (less limit distance) */
        {379, 5.8, 9.3, 0.10, 0.05},  /* 3: dominates 0 and 2 */
    };
    unsigned char keep[4];
    assert_int_equal(zk_pareto_filter(&obj[0][0], 3, ZK_PARETO_OBJ, zk_pareto_sense, keep), 2);
    assert_true(keep[0] && keep[1] && !keep[2]); /* the default kept: not dominated */
    assert_int_equal(zk_pareto_filter(&obj[0][0], 4, ZK_PARETO_OBJ, zk_pareto_sense, keep), 2);
    assert_true(!keep[0] && keep[1] && !keep[2] && keep[3]); /* the default dropped: 3 dominates it */
}

static void test_nan(void **st)
{
    (void)st;
    /* a NaN point (an infeasible run) is neither kept nor dominating */
    const double obj[][2] = {{NAN, 0}, {1, 1}, {2, 2}};
    const int sense[2] = {+1, +1};
    unsigned char keep[3];
    assert_int_equal(zk_pareto_filter(&obj[0][0], 3, 2, sense, keep), 1);
    assert_true(!keep[0] && keep[1] && !keep[2]);
    assert_int_equal(zk_pareto_filter(&obj[0][0], 1, 2, sense, keep), 0);
}

static int dominates(const double *a, const double *b, int m, const int *sense)
{
    int strict = 0;
    for (int j = 0; j < m; j++) {
        if (sense[j] * a[j] > sense[j] * b[j]) return 0;
        if (sense[j] * a[j] < sense[j] * b[j]) strict = 1;
    }
    return strict;
}

static void test_random_sets(void **st)
{
    (void)st;
    /* on random sets with many ties (values on a coarse lattice): no kept
     * point is dominated by any point, every dropped one by a kept one */
    zk_rng_t r;
    zk_rng_seed(&r, 12);
    enum { N = 60, M = ZK_PARETO_OBJ };
    double obj[N][M];
    unsigned char keep[N];
    for (int rep = 0; rep < 200; rep++) {
        int n = 1 + rep % N;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < M; j++) obj[i][j] = floor(zk_rng_uniform(&r, 0, 4));
        int kept = zk_pareto_filter(&obj[0][0], n, M, zk_pareto_sense, keep), count = 0;
        for (int i = 0; i < n; i++) {
            count += keep[i];
            int dom = 0, by_kept = 0;
            for (int k = 0; k < n; k++)
                if (dominates(obj[k], obj[i], M, zk_pareto_sense)) {
                    dom = 1;
                    by_kept |= keep[k];
                }
            assert_int_equal(keep[i], !dom);
            if (dom) assert_true(by_kept);
        }
        assert_int_equal(kept, count);
        assert_true(kept >= 1);
    }
}

static void test_grid_syntax(void **st)
{
    (void)st;
    zk_pareto_grid_t g;
    char err[160];
    assert_int_equal(zk_pareto_grid_parse(ZK_PARETO_DEFAULT_GRID, &g, err, sizeof err), 0);
    assert_int_equal(g.n[0], 1);
    for (int d = 1; d < ZK_PARETO_DIMS; d++) {
        assert_int_equal(g.n[d], 4);
        zk_assert_near(g.v[d][1], 0.3, 0, "dimension %d", d);
    }
    /* one list: time 1, the list for the other three */
    assert_int_equal(zk_pareto_grid_parse("0,2", &g, err, sizeof err), 0);
    assert_true(g.n[0] == 1 && g.v[0][0] == 1 && g.n[3] == 2 && g.v[3][1] == 2);
    const char *bad[] = {"", "1/2/3", "1/2/3/4/5", "1/x/1/1", "1/-1/1/1", "1/1,/1/1", "1//1/1",
                         "1/1e7/1/1", "1/nan/1/1", "1/1,2,3,4,5,6,7,8,9/1/1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        if (zk_pareto_grid_parse(bad[i], &g, err, sizeof err) != -1) fail_msg("'%s' accepted", bad[i]);
        assert_true(strlen(err) > 0);
    }
}

static void test_grid_points(void **st)
{
    (void)st;
    zk_pareto_grid_t g;
    char err[160];
    double w[ZK_PARETO_MAX_POINTS][ZK_PARETO_DIMS];
    assert_int_equal(zk_pareto_grid_parse(ZK_PARETO_DEFAULT_GRID, &g, err, sizeof err), 0);
    /* with obstacles 4^3, the default among them; without, clearance is 1 only */
    assert_int_equal(zk_pareto_grid_points(&g, 1, w, ZK_PARETO_MAX_POINTS, err, sizeof err), 64);
    int n = zk_pareto_grid_points(&g, 0, w, ZK_PARETO_MAX_POINTS, err, sizeof err), ndef = 0;
    assert_int_equal(n, 16);
    for (int i = 0; i < n; i++) {
        assert_true(w[i][3] == 1);
        ndef += w[i][0] == 1 && w[i][1] == 1 && w[i][2] == 1;
    }
    assert_int_equal(ndef, 1);
    /* a grid without the default gets it appended; all-zero vectors dropped */
    assert_int_equal(zk_pareto_grid_parse("1,0/0,3/0/0", &g, err, sizeof err), 0);
    n = zk_pareto_grid_points(&g, 1, w, ZK_PARETO_MAX_POINTS, err, sizeof err);
    assert_int_equal(n, 4); /* (1,0,0,0) (1,3,0,0) (0,3,0,0) + default */
    for (int d = 0; d < ZK_PARETO_DIMS; d++) assert_true(w[n - 1][d] == 1);
    /* too many for the budget */
    assert_int_equal(zk_pareto_grid_points(&g, 1, w, 3, err, sizeof err), -1);
    assert_non_null(strstr(err, "at most"));
    double coef[6];
    zk_pareto_coefficients((double[]){2, 3, 4, 5}, coef);
    const double want[6] = {2, 3, 3, 4, 4, 5};
    assert_memory_equal(coef, want, sizeof want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_objectives), cmocka_unit_test(test_ties),
        cmocka_unit_test(test_maximized),      cmocka_unit_test(test_nan),
        cmocka_unit_test(test_random_sets),    cmocka_unit_test(test_grid_syntax),
        cmocka_unit_test(test_grid_points),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
