/* zednik/loss.h - the criteria of a joint path and the loss (SPEC 3):
 * time, worst cond_t, worst cond_r, joint-limit and track-limit closeness,
 * and with obstacles the clearance (SPEC 10.3: 0.1 m / least clearance),
 * weighted; an infeasible path scores 1e9 + its count of infeasible points
 * (and joint-move configurations). */
#ifndef ZEDNIK_LOSS_H
#define ZEDNIK_LOSS_H

#include "zednik/criteria.h"
#include "zednik/jacobian.h"
#include "zednik/path.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ZK_CRIT_* and the criteria's names: zednik/criteria.h */
#define ZK_INFEASIBLE_LOSS 1e9

/* One group's share of the criteria: the time of the segments ending at
 * its points (its entry line included), and the worst cond_t, cond_r,
 * 1/d (arm) and 1/d0 (track) over its points. The path's criteria are the
 * sum of the times and the maxima of the rest (zk_criteria_reduce). */
typedef struct zk_group_parts_t {
    double c[ZK_NCRIT];
    int infeasible;
} zk_group_parts_t;

/* Per-group parts over points k >= 1 of q[0..n-1] (q[k] = track, q1..q6;
 * group[k] in 0..n_groups-1); points with feasible[k] == 0 are skipped
 * (segments join the feasible ones) and counted. speeds: 7 values, track
 * first. Criterion 5 uses the model's track limits. */
void zk_criteria_parts(const zk_model_t *m, const double q[][ZK_NJ],
                       const unsigned char *feasible, const short *group, int n,
                       const double speeds[ZK_NJ], zk_cond_mode mode,
                       zk_group_parts_t *parts, int n_groups);

/* Adds the clearance checks of zk_path_solve_clear to the parts: each
 * point's infeasible joint-move configurations to its group's count, and
 * criterion 6 as the group's maximum of 0.1 m / c over its checked
 * configurations (+inf for c <= 0). Only for a plan with obstacles. */
void zk_clearance_parts(const zk_path_plan_t *plan, const zk_point_clearance_t *clr,
                        zk_group_parts_t *parts);

/* The criteria from the groups' parts (criterion 6 is 0 without
 * obstacles). */
void zk_criteria_reduce(const zk_group_parts_t *parts, int n_groups, double crit[ZK_NCRIT]);

/* Criteria of a whole path (every point in one group). */
void zk_criteria(const zk_model_t *m, const double q[][ZK_NJ],
                 const unsigned char *feasible, int n, const double speeds[ZK_NJ],
                 zk_cond_mode mode, double crit[ZK_NCRIT]);

/* sum w_j crit_j (terms with w_j = 0 left out), or 1e9 + infeasible.
 * Without obstacles criterion 6 is 0: its term adds +0 (the weight is at
 * most 1e6), so the sum is the five-term one of before, bit for bit. */
double zk_loss_of(const double w[ZK_NCRIT], const double crit[ZK_NCRIT], int infeasible);

#ifdef __cplusplus
}
#endif
#endif
