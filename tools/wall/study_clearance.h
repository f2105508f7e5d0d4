/* tools/wall/study_clearance.h - `zk wall --obstacles`: the clearance report of
 * the study's three runs (SPEC 10.4): (a) without obstacles, (b) with
 * obstacles and criterion 6, (c) with obstacles and criterion 6 weighted
 * 0; the least clearance of both chains per row and for the wall, which
 * cycles' least clearance the track cannot change ("pose-set"), and where
 * the criterion buys clearance at what time. zk_wall.c runs the chains
 * and fills the per-cycle records. */
#ifndef ZK_TOOLS_WALL_STUDY_CLEARANCE_H
#define ZK_TOOLS_WALL_STUDY_CLEARANCE_H

#include <stdio.h>
#include "zednik/zednik.h"

#define ZK_CLR_RUNS 3
#define ZK_CLR_POSE_SET_TOL 1e-9 /* m: a spread below this is pose-set */
#define ZK_CLR_SPREAD_FRACTIONS 9 /* track vectors per diagonal of the box */

/* One cycle of one run. */
typedef struct zk_clr_cycle_t {
    int cycle, row;
    double time_b, time_o, loss_b, loss_o;
    double clr_b, clr_o;       /* least clearance of the chain's path, m (NaN: none) */
    int link_o, obstacle_o;    /* where the optimized path's least clearance is (-1: none) */
    int infeasible_b, infeasible_o;
    double spread;             /* max - min of the least clearance over track vectors (NaN: not measured) */
    int n_spread;              /* feasible track vectors behind spread */
} zk_clr_cycle_t;

typedef struct zk_clr_study_t {
    int n;                            /* cycles per run */
    int row_lo, row_hi;               /* reported rows */
    zk_clr_cycle_t *run[ZK_CLR_RUNS]; /* (a), (b), (c); n each */
} zk_clr_study_t;

/* The spread of a prepared request's least clearance (ws after
 * zk_optimize_prepare with obstacles): evaluated at 2 *
 * ZK_CLR_SPREAD_FRACTIONS track vectors over the box (the diagonal, and
 * the diagonal with every other group reversed), feasible ones only.
 * scratch is overwritten. Sets *spread (NaN with fewer than 2 feasible)
 * and *n_ok. */
void zk_clr_track_spread(zk_workspace_t *ws, zk_response_t *scratch, double *spread, int *n_ok);

/* The report (after the three runs' tables) on out. */
void zk_clr_report(FILE *out, const zk_clr_study_t *s);

/* The report as one JSON object's members (no braces): "clearance_rows",
 * "clearance_total", "pose_set_cycles", "criterion_buys". */
void zk_clr_json(FILE *f, const zk_clr_study_t *s);

/* clearance.csv: one line per cycle and run. */
void zk_clr_csv(FILE *f, const zk_clr_study_t *s);

#endif
