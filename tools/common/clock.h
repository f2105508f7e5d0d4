/* tools/common/clock.h - the tools' one monotonic clock (timing, timeouts,
 * heartbeats, benchmarks). Wall-clock time stays with its users (log
 * stamps, request ids, utime). */
#ifndef ZK_TOOLS_CLOCK_H
#define ZK_TOOLS_CLOCK_H

/* Seconds on CLOCK_MONOTONIC (an arbitrary origin; differences only). */
double zk_clock_now(void);

#endif
