/* zednik/nm.h - a generic, bounded, budgeted Nelder-Mead (SPEC 5.2).
 *
 * Minimizes f over a box: deterministic space-filling seeds (a full grid
 * where it fits the seed budget, else the R_d low-discrepancy sequence),
 * then Nelder-Mead with dimension-adaptive coefficients (Gao and Han 2012),
 * trial points projected onto the box, a cache so a repeated point costs
 * no evaluation, and one restart when the simplex converges early or
 * degenerates while budget remains. Hard cap on evaluations (seeds
 * included); the deadline is checked before each evaluation (stop when the
 * elapsed time plus the slowest evaluation so far would pass it). The best
 * point ever evaluated is returned. No allocation; the work struct is the
 * caller's. Same input, same output, bit for bit (unless the deadline, a
 * wall clock, ends the run). */
#ifndef ZEDNIK_NM_H
#define ZEDNIK_NM_H

#include "zednik/maxima.h"
#include "zednik/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ZK_NM_MAX_DIM ZK_MAX_GROUPS
#define ZK_NM_MAX_SEEDS 64

typedef double (*zk_nm_fn)(void *ctx, const double *x);

#define ZK_NM_CONVERGED 0 /* a simplex converged */
#define ZK_NM_BUDGET 1    /* max_feval used up (or less than a simplex left) */
#define ZK_NM_DEADLINE 2  /* time limit */
#define ZK_NM_STOPPED 3   /* the stop hook (or zk_nm_books_t.halted) ended the run */

/* The books of a run, kept here and nowhere else: the evaluations paid
 * for, the slowest one, the deadline and its clock, the caller's halt and
 * why the run was refused an evaluation. zk_nm_minimize keeps its own
 * from the config, or counts into a caller's (zk_nm_config_t.books: the
 * optimizer's, whose seeding evaluations come first), so one run has one
 * count, one clock and one deadline. */
typedef struct zk_nm_books_t {
    int fevals;                  /* evaluations paid for (a cached point costs none) */
    int max_feval;               /* the cap on fevals */
    double t0;                   /* the clock at the start */
    double limit_s;              /* deadline t0 + limit_s (<= 0: none) */
    double slowest;              /* the slowest evaluation so far, s */
    int halted;                  /* 1: the caller asked to stop (seen before the next evaluation) */
    int stop;                    /* 0, or why an evaluation was refused: ZK_NM_BUDGET / _DEADLINE / _STOPPED */
    double (*clock)(void *ctx);  /* seconds; NULL: CLOCK_MONOTONIC */
    void *clock_ctx;
} zk_nm_books_t;

/* Opens the books at the clock's now (NULL: a no-op). The rest of their
 * rule (the check before an evaluation, the count after it) is
 * zk_nm_minimize's and the optimizer's, src/nm_priv.h. */
void zk_nm_books_init(zk_nm_books_t *b, int max_feval, double limit_s, double (*clock)(void *ctx),
                      void *clock_ctx);

typedef struct zk_nm_config_t {
    int dim;                     /* 1 .. ZK_NM_MAX_DIM */
    double lo[ZK_NM_MAX_DIM];    /* the box; lo == hi fixes a coordinate */
    double hi[ZK_NM_MAX_DIM];
    int max_feval;               /* >= 1 */
    double time_limit_s;         /* <= 0: no deadline */
    int n_seeds;                 /* 0: the default; at most ZK_NM_MAX_SEEDS */
    const double *x0;            /* optional start: no seeds, one simplex of */
    double step;                 /* ... box-relative size step (0: 0.1) at x0 */
    int have_f0;                 /* 1: f0 is f(x0), already paid for: not */
    double f0;                   /* ... evaluated (nor counted) again */
    double xtol;                 /* converged: simplex within xtol (box-relative) */
    double ftol;                 /* ... and values within ftol * (1 + |f_best|) */
    /* Optional: called after every evaluation (evaluation count from 1). */
    void (*trace)(void *ctx, int feval, const double *x, double f);
    void *trace_ctx;
    /* Optional clock in seconds (tests); NULL: CLOCK_MONOTONIC. */
    double (*clock)(void *ctx);
    void *clock_ctx;
    /* Optional: asked before every evaluation; non-zero ends the run
     * (status ZK_NM_STOPPED, the best point so far returned). */
    int (*stop)(void *ctx);
    void *stop_ctx;
    /* Optional: the caller's books, counted into (see zk_nm_books_t);
     * then they, not max_feval, time_limit_s and clock, hold the budget,
     * the deadline and the clock. */
    zk_nm_books_t *books;
} zk_nm_config_t;

typedef struct zk_nm_result_t {
    double x[ZK_NM_MAX_DIM];
    double f;
    int fevals;                  /* of this call (the books hold the run's) */
    int status;                  /* ZK_NM_* */
    int restarts;
    int seeds;                   /* seed points evaluated */
} zk_nm_result_t;

/* Scratch of zk_nm_minimize; src/nm.c asserts at most 24 KiB (19728
 * bytes on x86-64). */
typedef struct zk_nm_work_t {
    double seed_u[ZK_NM_MAX_SEEDS][ZK_NM_MAX_DIM];
    double seed_f[ZK_NM_MAX_SEEDS];
    double u[ZK_NM_MAX_DIM + 1][ZK_NM_MAX_DIM]; /* simplex, box-normalized */
    double fu[ZK_NM_MAX_DIM + 1];
    double cache_u[ZK_NM_CACHE][ZK_NM_MAX_DIM];
    double cache_f[ZK_NM_CACHE];
    int cache_n, cache_next;
} zk_nm_work_t;

/* Fills cfg with the defaults (xtol 1e-4, ftol 1e-9, default seeds). */
void zk_nm_defaults(zk_nm_config_t *cfg, int dim, int max_feval);

/* The default number of seed points for a dimension and budget. */
int zk_nm_default_seeds(int dim, int max_feval);

/* ZK_EINVAL / ZK_ERANGE for a bad configuration (dim, box, budget). */
zk_status zk_nm_minimize(const zk_nm_config_t *cfg, zk_nm_fn f, void *ctx,
                         zk_nm_work_t *w, zk_nm_result_t *res);

#ifdef __cplusplus
}
#endif
#endif
