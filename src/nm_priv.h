/* src/nm_priv.h - the books' rule (zk_nm_books_t of nm.h), inline for the
 * two files that keep them, nm.c and optimize.c: the clock, the check
 * before an evaluation and the count after it. Called twice per loss
 * evaluation, so no call and no NULL check (the callers own the books). */
#ifndef ZK_NM_PRIV_H
#define ZK_NM_PRIV_H

#include "zednik/nm.h"

#include <time.h>

/* The books' clock, s. */
static inline double zk__books_now(const zk_nm_books_t *b)
{
    if (b->clock) return b->clock(b->clock_ctx);
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Before an evaluation: 0 with *t1 (its start) when the budget, the halt
 * flag and the deadline (elapsed plus the slowest evaluation so far) allow
 * one more; else b->stop says which did not (returned). */
static inline int zk__books_open(zk_nm_books_t *b, double *t1)
{
    if (b->fevals >= b->max_feval) return b->stop = ZK_NM_BUDGET;
    if (b->halted) return b->stop = ZK_NM_STOPPED;
    *t1 = zk__books_now(b);
    if (b->limit_s > 0 && (*t1 - b->t0) + b->slowest > b->limit_s) return b->stop = ZK_NM_DEADLINE;
    return 0;
}

/* After it: counts it and its time. */
static inline void zk__books_close(zk_nm_books_t *b, double t1)
{
    double dt = zk__books_now(b) - t1;
    if (dt > b->slowest) b->slowest = dt;
    b->fevals++;
}

#endif
