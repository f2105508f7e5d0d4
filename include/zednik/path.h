/* zednik/path.h - the path of a request (SPEC 5.1): the start, each
 * group's entry line (interpolation_points poses at k/(n+1), position
 * linear, orientation slerp on the shorter arc, track linear) and its poses,
 * each point solved by the nearest-solution rule from the point before.
 *
 * The targets do not depend on the track values, so they are laid out once
 * per request (zk_path_plan); each loss evaluation only solves the plan
 * for a vector t (zk_path_solve: the IK and, with obstacles, the clearance).
 *
 * With obstacles (SPEC 10.3) the plan holds the prepared boxes, and the
 * solve checks every point k >= 1 with an IK solution and every joint move
 * (the entry of a group with lin_interpolation false) at
 * interpolation_points configurations: at or below clearance_margin is
 * infeasible like a point without IK. */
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
    int time_model;                  /* ZK_TIME_VELOCITY or ZK_TIME_ACCEL (SPEC 13) */
    double accel[ZK_NJ];             /* with ZK_TIME_ACCEL: the axes' accelerations */
    /* clearance (SPEC 10.3); n_boxes = 0: nothing is checked */
    int n_boxes;
    int n_move;                      /* joint-move configurations per move (interpolation_points) */
    double margin;                   /* clearance_margin */
    unsigned char move_entry[ZK_MAX_PATH]; /* 1: a joint move runs from point k - 1 to k */
    zk_box_t boxes[ZK_MAX_OBSTACLES];
} zk_path_plan_t;

/* The clearance checks at one path point k >= 1 (zk_path_solve_clear):
 * the point's own configuration and the joint move that enters it. A
 * configuration not checked has clearance +inf and link, obstacle -1. */
typedef struct zk_point_clearance_t {
    double at;                       /* the point's clearance (+inf: no IK, or no boxes) */
    double move;                     /* least over the joint move's configurations */
    short at_link, at_obstacle;
    short move_link, move_obstacle;
    short move_j;                    /* the least one's j (1..n); 0: no joint move */
    short move_bad;                  /* the joint move's configurations at or below the margin */
} zk_point_clearance_t;

/* Lays out the points, prepares the obstacles and finds the start joints
 * (zk_request_start). The request must be validated. */
zk_status zk_path_plan(const zk_model_t *m, const zk_request_t *r, zk_path_plan_t *plan,
                       char *msg, size_t msglen);

/* Track value of point k for group values t: t_g at group poses, linear
 * from the previous group's value (or start_extaxis) on the entry line. */
double zk_path_track(const zk_path_plan_t *plan, int k, const double *t);

/* Solves every point for t: zk_path_solve_clear without the report, so
 * with the plan's boxes the clearance is checked too. q[k] = (track,
 * q1..q6); feasible[k] = 1 when an admissible solution exists and (with
 * boxes) its clearance is above the margin. A point without IK keeps the
 * last joints with IK, and the next point continues from them. Returns
 * the number of infeasible points plus (with boxes) the infeasible
 * joint-move configurations. */
int zk_path_solve(const zk_model_t *m, const zk_path_plan_t *plan, const double *t,
                  double q[][ZK_NJ], unsigned char *feasible);

/* zk_path_solve with the clearance checks of SPEC 10.3 reported in clr[k]
 * (may be NULL; clr[0] is left alone). A point with IK whose clearance is
 * at or below the margin gets feasible[k] = 0 but keeps its joints, and the
 * next point starts from them. Returns the infeasible points plus the
 * infeasible joint-move configurations. Without boxes this is exactly
 * zk_path_solve (clr[k] then says "not checked"). */
int zk_path_solve_clear(const zk_model_t *m, const zk_path_plan_t *plan, const double *t,
                        double q[][ZK_NJ], unsigned char *feasible, zk_point_clearance_t *clr);

/* Spherical linear interpolation on the shorter arc, unit quaternions. */
void zk_slerp(const double a[4], const double b[4], double f, double out[4]);

#ifdef __cplusplus
}
#endif
#endif
