/* zednik/path.h - the path of a request (SPEC 5.1): the start, each
 * group's entry line (interpolation_points poses at k/(n+1), position
 * linear, orientation slerp on the shorter arc, track linear) and its poses,
 * each point solved by the nearest-solution rule from the point before.
 *
 * The targets do not depend on the track values, so they are laid out once
 * per request (zk_path_plan); each loss evaluation only solves IK along the
 * plan for a vector t (zk_path_solve). */
#ifndef ZEDNIK_PATH_H
#define ZEDNIK_PATH_H

#include "zednik/ik.h"
#include "zednik/request.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct zk_path_plan_t {
    int n;                           /* points, the start included */
    int n_groups;
    zk_tf_t target[ZK_MAX_PATH];     /* tool frame in W */
    zk_config cfg[ZK_MAX_PATH];
    short group[ZK_MAX_PATH];        /* -1 for the start */
    short pose[ZK_MAX_PATH];         /* request pose index; -j for entry point j (1..n) */
    double frac[ZK_MAX_PATH];        /* along the entry line; 1 at group poses */
    double q_start[ZK_NJ];           /* the start joints, start_extaxis first */
    double speeds[ZK_NJ];
} zk_path_plan_t;

/* Lays out the points and finds the start joints (zk_request_start). The
 * request must be validated. */
zk_status zk_path_plan(const zk_model_t *m, const zk_request_t *r, zk_path_plan_t *plan,
                       char *msg, size_t msglen);

/* Track value of point k for group values t: t_g at group poses, linear
 * from the previous group's value (or start_extaxis) on the entry line. */
double zk_path_track(const zk_path_plan_t *plan, int k, const double *t);

/* Solves every point for t. q[k] = (track, q1..q6); feasible[k] = 1 when
 * an admissible solution exists; an infeasible point keeps the last
 * feasible joints and the next point continues from them. Returns the
 * number of infeasible points. */
int zk_path_solve(const zk_model_t *m, const zk_path_plan_t *plan, const double *t,
                  double q[][ZK_NJ], unsigned char *feasible);

/* Spherical linear interpolation on the shorter arc, unit quaternions. */
void zk_slerp(const double a[4], const double b[4], double f, double out[4]);

#ifdef __cplusplus
}
#endif
#endif
