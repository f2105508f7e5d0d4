/* tests/test_stats.c - the tools' percentile rule (tools/common/stats.h):
 * linear interpolation between closest ranks; known values, n = 1, ties,
 * unsorted input, monotone in p (the bug it replaces: zk send printed a
 * p99 below its p50). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "common/stats.h"
#include "testutil.h"

static void test_known_values(void **st)
{
    (void)st;
    double v[] = {1, 2, 3, 4};
    assert_true(zk_percentile_sorted(v, 4, 0) == 1);
    assert_true(zk_percentile_sorted(v, 4, 100) == 4);
    assert_true(zk_percentile_sorted(v, 4, 50) == 2.5);          /* mean of the middle two */
    assert_true(fabs(zk_percentile_sorted(v, 4, 25) - 1.75) < 1e-15);
    assert_true(fabs(zk_percentile_sorted(v, 4, 99) - 3.97) < 1e-12);
    double odd[] = {10, 20, 30, 40, 50};
    assert_true(zk_percentile_sorted(odd, 5, 50) == 30);
    assert_true(zk_percentile_sorted(odd, 5, 75) == 40);
    /* 1 .. 100: p-th percentile = 1 + 0.99 p */
    double h[100];
    for (int i = 0; i < 100; i++) h[i] = i + 1;
    assert_true(fabs(zk_percentile_sorted(h, 100, 99) - 99.01) < 1e-12);
    assert_true(fabs(zk_percentile_sorted(h, 100, 50) - 50.5) < 1e-12);
    /* out of range p clamps; n = 0 is 0 */
    assert_true(zk_percentile_sorted(v, 4, -5) == 1);
    assert_true(zk_percentile_sorted(v, 4, 250) == 4);
    assert_true(zk_percentile_sorted(v, 0, 50) == 0);
}

static void test_one_and_ties(void **st)
{
    (void)st;
    double one[] = {7.5};
    for (double p = 0; p <= 100; p += 12.5) assert_true(zk_percentile_sorted(one, 1, p) == 7.5);
    double ties[] = {2, 2, 2, 5, 5};
    assert_true(zk_percentile_sorted(ties, 5, 0) == 2);
    assert_true(zk_percentile_sorted(ties, 5, 50) == 2);
    assert_true(zk_percentile_sorted(ties, 5, 75) == 5);
    double same[] = {3, 3, 3};
    assert_true(zk_percentile_sorted(same, 3, 99) == 3);
}

static void test_unsorted_input(void **st)
{
    (void)st;
    double v[] = {9, 1, 5, 3, 7};
    assert_true(zk_percentile(v, 5, 50) == 5);
    for (int i = 1; i < 5; i++) assert_true(v[i - 1] <= v[i]); /* sorted in place */
    /* two values, the case zk send got wrong (p99 = the smaller one) */
    double two[] = {0.004, 0.001};
    double p50 = zk_percentile(two, 2, 50), p99 = zk_percentile_sorted(two, 2, 99);
    assert_true(p50 == 0.0025);
    assert_true(p99 >= p50 && p99 <= 0.004);
}

static void test_monotone(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 99);
    double v[257];
    for (size_t n = 1; n <= 257; n += 16) {
        /* values with rounding-prone gaps (0.1, 0.3, ...) */
        for (size_t i = 0; i < n; i++) v[i] = 0.1 * (double)(int)zk_rng_uniform(&r, 0, 50);
        zk_stats_sort(v, n);
        double last = -INFINITY;
        for (int k = 0; k <= 10000; k++) {
            double x = zk_percentile_sorted(v, n, k / 100.0);
            assert_true(x >= last);
            assert_true(x >= v[0] && x <= v[n - 1]);
            last = x;
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_values),
        cmocka_unit_test(test_one_and_ties),
        cmocka_unit_test(test_unsorted_input),
        cmocka_unit_test(test_monotone),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
