/* tools/common/stats.c - percentiles (stats.h). */
#include "common/stats.h"

#include <math.h>
#include <stdlib.h>

static int zk__cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    if (isnan(x) || isnan(y)) return isnan(x) - isnan(y);
    return (x > y) - (x < y);
}

void zk_stats_sort(double *v, size_t n)
{
    if (n > 1) qsort(v, n, sizeof *v, zk__cmp);
}

double zk_percentile_sorted(const double *v, size_t n, double p)
{
    if (n == 0) return 0;
    if (!(p > 0)) return v[0]; /* NaN too */
    if (p >= 100) return v[n - 1];
    double h = (double)(n - 1) * p / 100.0;
    size_t lo = (size_t)h;
    if (lo >= n - 1) return v[n - 1];
    double f = h - (double)lo;
    if (f == 0) return v[lo];
    /* clamped to [x, y]: x + f (y - x) can round past y, and the result
     * must stay monotone in p across ranks */
    double r = v[lo] + f * (v[lo + 1] - v[lo]);
    return r > v[lo + 1] ? v[lo + 1] : r < v[lo] ? v[lo] : r;
}

double zk_percentile(double *v, size_t n, double p)
{
    zk_stats_sort(v, n);
    return zk_percentile_sorted(v, n, p);
}
