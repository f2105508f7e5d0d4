/* tools/common/stats.h - the one percentile rule of the tools (zk send
 * --stats, zkd's heartbeat, the benchmarks, medians): linear interpolation
 * between the closest ranks (numpy's default, Hyndman-Fan type 7). For n
 * sorted values x[0..n-1] and p in [0, 100], h = (n - 1) p / 100 and the
 * result is x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]): p = 0
 * is the minimum, p = 100 the maximum, p = 50 the usual median (the mean
 * of the middle two for even n); monotone in p. */
#ifndef ZK_TOOLS_STATS_H
#define ZK_TOOLS_STATS_H

#include <stddef.h>

/* Sorts v[0..n-1] ascending (NaNs last). */
void zk_stats_sort(double *v, size_t n);

/* The p-th percentile of the ascending v[0..n-1]; p is clamped to
 * [0, 100]; 0 for n = 0. */
double zk_percentile_sorted(const double *v, size_t n, double p);

/* Sorts v, then zk_percentile_sorted. */
double zk_percentile(double *v, size_t n, double p);

#endif
