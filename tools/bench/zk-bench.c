/* tools/bench/zk-bench.c - `make bench`: prints the performance figures of the
 * library (medians; the targets of the issues beside them). The process
 * pins itself to one CPU: migrations between the two cores of the build
 * machine otherwise move medians by 30 %. */
#define _GNU_SOURCE
#include "bench/bench.h"

#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void zk__pin(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) != 0) return;
    int last = -1;
    for (int c = 0; c < CPU_SETSIZE; c++)
        if (CPU_ISSET(c, &set)) last = c;
    if (last < 0) return;
    CPU_ZERO(&set);
    CPU_SET(last, &set);
    if (sched_setaffinity(0, sizeof set, &set) == 0) printf("(pinned to CPU %d)\n", last);
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "calib") == 0) { /* only the calibration */
        zk__pin();
        zk_bench_calibration(15);
        return 0;
    }
    long calls = argc > 1 ? atol(argv[1]) : 1500000;
    if (calls < 15) calls = 15;
    zk__pin();
    zk_bench_kinematics(calls);
    zk_bench_optimizer(calls, 1);
    zk_bench_calibration(15);
    return 0;
}
