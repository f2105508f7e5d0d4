/* tools/bench/bench.c - the timing harness (see bench.h). */
#include "bench/bench.h"
#include "common/clock.h"
#include "common/stats.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>

volatile double zk_bench_sink;

void zk_bench_fail(const char *what)
{
    fflush(stdout);
    fprintf(stderr, "zk-bench: %s\n", what);
    exit(1);
}

double zk_bench_peak_rss_mb(void)
{
    struct rusage u;
    if (getrusage(RUSAGE_SELF, &u)) return -1;
    return (double)u.ru_maxrss / 1024.0; /* kB on Linux */
}

zk_bench_result_t zk_bench_run(double (*fn)(void *ctx, long i), void *ctx, long batch,
                               int reps)
{
    double *per = malloc(sizeof *per * (size_t)reps);
    if (!per) zk_bench_fail("out of memory");
    double sink = 0;
    for (long i = 0; i < batch; i++) sink += fn(ctx, i); /* warm-up */
    for (int r = 0; r < reps; r++) {
        double t0 = zk_clock_now();
        for (long i = 0; i < batch; i++) sink += fn(ctx, i);
        per[r] = (zk_clock_now() - t0) * 1e9 / (double)batch;
    }
    zk_bench_sink = sink;
    zk_stats_sort(per, (size_t)reps);
    zk_bench_result_t res = {zk_percentile_sorted(per, (size_t)reps, 50), per[0], per[reps - 1],
                             batch * reps};
    free(per);
    return res;
}

void zk_bench_print(const char *name, const zk_bench_result_t *r, double target_ns)
{
    char t[32] = "";
    if (target_ns > 0) snprintf(t, sizeof t, "<= %.0f ns %s", target_ns,
                                r->median_ns <= target_ns ? "ok" : "MISSED");
    printf("  %-44s %9.1f ns  (%.1f .. %.1f, %ld calls)  %s\n", name, r->median_ns,
           r->min_ns, r->max_ns, r->calls, t);
}
