/* tools/wall/pareto.h - `zk wall --pareto`: the weight grid over (time,
 * conditioning, limit distance, clearance), its syntax, the mapping of a
 * grid point to the six criteria coefficients, and the non-dominated
 * filter that picks the points a customer chooses among. The study itself
 * is run by zk_wall.c through a callback. */
#ifndef ZK_TOOLS_WALL_PARETO_H
#define ZK_TOOLS_WALL_PARETO_H

#include "zednik/criteria.h"

#include <stddef.h>
#include <stdio.h>

/* The four grid dimensions: time (criterion 1), conditioning (2 and 3),
 * limit distance (4 and 5), clearance (6). */
#define ZK_PARETO_DIMS 4
#define ZK_PARETO_MAX_VALUES 8   /* values per dimension */
#define ZK_PARETO_MAX_POINTS 256 /* weight vectors per run */

/* The five objectives of a run: total time, worst cond_t, worst cond_r
 * (minimized), least limit distance, least clearance (maximized). */
#define ZK_PARETO_OBJ 5
#define ZK_PARETO_OBJ_TIME 0
#define ZK_PARETO_OBJ_COND_T 1
#define ZK_PARETO_OBJ_COND_R 2
#define ZK_PARETO_OBJ_LIMITS 3
#define ZK_PARETO_OBJ_CLEARANCE 4
extern const int zk_pareto_sense[ZK_PARETO_OBJ]; /* +1 minimize, -1 maximize */

#define ZK_PARETO_DEFAULT_GRID "1/0,0.3,1,3/0,0.3,1,3/0,0.3,1,3"

typedef struct zk_pareto_grid_t {
    int n[ZK_PARETO_DIMS];
    double v[ZK_PARETO_DIMS][ZK_PARETO_MAX_VALUES];
} zk_pareto_grid_t;

/* Parses GRID: "T/C/L/K", four comma lists of weights (time, conditioning,
 * limit distance, clearance), each value finite in [0, 1e6]; or one list
 * "a,b,.." = "1/a,b,../a,b,../a,b,..". Returns 0, or -1 with a one-line
 * reason in err. */
int zk_pareto_grid_parse(const char *s, zk_pareto_grid_t *g, char *err, size_t errlen);

/* The grid's weight vectors in order (time slowest), the default (1, 1, 1,
 * 1) appended when absent and not every weight 0 dropped; without
 * obstacles the clearance dimension is the one value 1 (criterion 6 is 0
 * there). Returns the count, or -1 when it exceeds max (err says so). */
int zk_pareto_grid_points(const zk_pareto_grid_t *g, int obstacles, double (*w)[ZK_PARETO_DIMS],
                          int max, char *err, size_t errlen);

/* The ZK_NCRIT criteria coefficients of a grid point, each criterion
 * weighted by its dimension: (time, cond, cond, limits, limits,
 * clearance). */
void zk_pareto_coefficients(const double w[ZK_PARETO_DIMS], double coef[ZK_NCRIT]);

/* Which of n points (obj: n rows of m objectives, sense[j] +1 minimize or
 * -1 maximize) no other point dominates: keep[i] = 1 for those. A point
 * dominates another when it is at least as good in every objective and
 * better in one; equal points dominate neither, so all of them are kept.
 * A point with a NaN objective is neither kept nor dominating. Returns
 * the count kept. */
int zk_pareto_filter(const double *obj, int n, int m, const int *sense, unsigned char *keep);

/* The progress bar of a run on a terminal (stderr), plain lines otherwise. */
void zk_pareto_progress(FILE *err, int tty, int done, int total, double elapsed_s);

/* One study at the criteria coefficients coef: fills obj (the five
 * objectives; obj[4] NaN without obstacles) and returns the count of
 * cycles without a feasible path (such a run is left out of the set). */
typedef int (*zk_pareto_run_fn)(void *ctx, const double coef[ZK_NCRIT], double obj[ZK_PARETO_OBJ]);

/* Runs every point of the grid through run, then prints on out the
 * non-dominated set with the weights of each point (sorted by time, the
 * default weights' point marked, and named when dominated); csv (may be
 * NULL) gets every point with its flags. Progress on stderr. Returns 0,
 * or -1 with err set (a bad grid for the budget). */
int zk_pareto_study(const zk_pareto_grid_t *g, int obstacles, int cycles, int max_feval,
                    zk_pareto_run_fn run, void *ctx, FILE *out, FILE *csv, char *err,
                    size_t errlen);

#endif
