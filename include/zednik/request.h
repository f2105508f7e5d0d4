/* zednik/request.h - the optimize request and response (SPEC 5.1, 6) with
 * their compile-time maxima (maxima.h), defaults and validation.
 *
 * Both structs are plain data sized at compile time, filled by the caller
 * or by a decoder (JSON in tools/, LCM in the daemon). src/request.c
 * asserts sizeof(zk_request_t) <= 24 KiB and sizeof(zk_response_t) <=
 * 48 KiB (20104 and 46912 bytes on x86-64; the obstacles take 5 KiB). */
#ifndef ZEDNIK_REQUEST_H
#define ZEDNIK_REQUEST_H

#include <stddef.h>
#include "zednik/clearance.h"
#include "zednik/jacobian.h"
#include "zednik/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct zk_request_t {
    int n_poses;                        /* poses[0] = start, poses[1..] grouped */
    zk_pose_t poses[ZK_MAX_POSES];
    int n_config;                       /* 0 (all "-") or n_poses */
    char config[ZK_MAX_POSES];          /* 'U', 'D' or '-' per pose */
    int n_groups;                       /* = count of group_sizes */
    int group_sizes[ZK_MAX_GROUPS];
    int n_lin;                          /* must equal n_groups */
    int lin_interpolation[ZK_MAX_GROUPS]; /* 0/1: straight entry line */
    double start_extaxis;               /* track value of the start pose */
    int has_seed;
    double seed[ZK_NARM];               /* joint_state_seed q1..q6 */
    int start_from_joints;              /* 1: the start is (start_extaxis, seed); validation
                                         * sets poses[0] to their FK (JSON poses[0] null) */
    double weights[ZK_NCRIT];           /* criteria_coefficients (1, 1, 1, 1, 1, 1) */
    double speeds[ZK_NJ];               /* max_joint_speeds, track first (model's) */
    int max_feval;                      /* 50 */
    int interpolation_points;           /* 5 */
    double time_limit_s;                /* 15 */
    int has_bounds;
    double bounds[2];                   /* extaxis_bounds (else the track limits) */
    zk_cond_mode cond_mode;             /* ZK_COND_ROWS */
    int exact_intervals;                /* 0: SPEC 4 approximation; 1: refine by IK */
    /* Clearance (SPEC 10): with n_obstacles > 0 every path point k >= 1
     * and every joint move is checked, criterion 6 joins the loss. */
    int n_obstacles;                    /* 0 .. ZK_MAX_OBSTACLES */
    zk_obstacle_t obstacles[ZK_MAX_OBSTACLES];
    double clearance_margin;            /* 0: touching is infeasible */
    /* Criterion 1's time (SPEC 13): ZK_TIME_VELOCITY (the default, SPEC 3)
     * or ZK_TIME_ACCEL, the executed time with a_i = the model's amax,
     * else accel_factor * speeds[i] (accel_factor 0: the model's only). */
    int time_model;
    double accel_factor;                /* 1/s, 0 or (0, ZK_ACCEL_K_MAX] */
} zk_request_t;

#define ZK_TIME_VELOCITY 0
#define ZK_TIME_ACCEL 1

/* Result kinds of an optimization: >= 0 usable, < 0 a zk_status error. */
#define ZK_RESULT_CONVERGED 0 /* simplex spread under tolerance */
#define ZK_RESULT_BUDGET 1    /* max_feval or time limit reached; best point returned */

/* "converged", "budget" or the error's zk_status_name(); never NULL. */
const char *zk_result_name(int status);

typedef struct zk_response_t {
    int status;                         /* ZK_RESULT_* or a negative zk_status */
    int converged;                      /* minimization_status */
    char message[ZK_MSG_MAX];           /* status_message: why, naming the field */
    int n_groups;
    double solutions[ZK_MAX_GROUPS];    /* t per group */
    double intervals[ZK_MAX_GROUPS][2]; /* the box the optimizer searched */
    double loss;
    double criteria[ZK_NCRIT];
    int infeasible;                     /* path points without admissible IK */
    int fevals;
    double elapsed_s;
    int n_path;
    double path[ZK_MAX_PATH][ZK_NJ];    /* q0..q6 per path point, start first */
    /* What each path point is (SPEC 5.1), so a planner need not rebuild the
     * layout: path_group -1 for the start, else the group; path_pose the
     * request's pose index (0 for the start), or -j for entry point j
     * (1..interpolation_points) of the group's straight entry line. */
    short path_group[ZK_MAX_PATH];
    short path_pose[ZK_MAX_PATH];
    /* Clearance (SPEC 10.3): has_clearance = 1 when the request had
     * obstacles (criteria then has six entries, else the five of SPEC 3
     * and criteria[5] is 0); clearance = c_min over the checked
     * configurations (NaN without obstacles); where it is: path point
     * clearance_point (k >= 1), joint-move configuration
     * clearance_joint_move (1..n, 0 on a path point), the link
     * (ZK_LINK_*) and the obstacle's index. */
    int has_clearance;
    double clearance;
    int clearance_point, clearance_joint_move, clearance_link, clearance_obstacle;
} zk_response_t;

/* Empties resp into an error answer: status st (a negative zk_status),
 * message msg (NULL: none), and loss and criteria NaN, since nothing was
 * evaluated (JSON writes them as null). No-op when resp is NULL. */
void zk_response_error(zk_response_t *resp, zk_status st, const char *msg);

/* Empties req and sets every default (weights 1, the model's speeds,
 * max_feval 50, 5 interpolation points, 15 s, rows mode). */
void zk_request_defaults(zk_request_t *req, const zk_model_t *m);

/* Checks every field against the model and the maxima; normalizes the
 * quaternions in place and, when start_from_joints, sets poses[0] to the
 * model's FK of (start_extaxis, seed) (tool frame; the seed is then
 * required). On failure msg names the field, the value and the rule
 * ("poses[3]: quaternion norm 1.2 is not within 0.001 of 1"). */
zk_status zk_request_validate(zk_request_t *req, const zk_model_t *m, char *msg,
                              size_t msglen);

/* Checks the settings a request carries besides its poses, start and
 * obstacles, by the rules zk_request_validate applies to them:
 * extaxis_bounds (with m NULL not against the track limits),
 * criteria_coefficients (the sixth counts only when n_obstacles > 0),
 * max_feval, interpolation_points, time_limit_s, cond_mode,
 * exact_intervals, clearance_margin, time_model and accel_factor ("accel"
 * with m: every joint needs the model's amax or accel_factor > 0). Tools check their options and job
 * settings with it once, before building any request from them. msg
 * names the field as validation does ("criteria_coefficients: all
 * zero"; with weights 1-5 zero, the sixth > 0 and no obstacles
 * "criteria_coefficients: all zero (the sixth counts only with
 * obstacles)"). */
zk_status zk_request_check_settings(const zk_request_t *req, const zk_model_t *m, char *msg,
                                    size_t msglen);

/* The setting a check failed on, so a tool can name its own option for it
 * without reading the message. */
typedef enum zk_setting_field {
    ZK_SETTING_NONE = 0,    /* passed, or req NULL / m not validated */
    ZK_SETTING_BOUNDS,      /* extaxis_bounds */
    ZK_SETTING_WEIGHTS,     /* criteria_coefficients */
    ZK_SETTING_MAX_FEVAL,   /* max_feval */
    ZK_SETTING_INTERP,      /* interpolation_points */
    ZK_SETTING_TIME_LIMIT,  /* time_limit_s */
    ZK_SETTING_COND_MODE,   /* cond_mode */
    ZK_SETTING_EXACT,       /* exact_intervals */
    ZK_SETTING_MARGIN,      /* clearance_margin */
    ZK_SETTING_TIME_MODEL,  /* time_model (SPEC 13) */
    ZK_SETTING_ACCEL_FACTOR,/* accel_factor */
    ZK_SETTING_NFIELDS
} zk_setting_field;

typedef struct zk_setting_fault_t {
    zk_setting_field field;
    int index;  /* the entry (criteria_coefficients[index]); -1: the field as a whole */
    size_t rule; /* msg + rule is the rule without "field[index]: " ("all zero");
                  * at most strlen(msg), also when msg was truncated */
} zk_setting_fault_t;

/* zk_request_check_settings, and where it failed into *fault (may be
 * NULL; {ZK_SETTING_NONE, -1, 0} on success). The message is the same. */
zk_status zk_request_check_settings_at(const zk_request_t *req, const zk_model_t *m,
                                       zk_setting_fault_t *fault, char *msg, size_t msglen);

/* The start joints (SPEC 5.1): the seed when the start is given as
 * joints (start_from_joints), else the seed when given (it must reproduce
 * poses[0] within 1 mm / 1 mrad), else the admissible solution nearest to
 * q = 0. q7 = (start_extaxis, q1..q6). */
zk_status zk_request_start(const zk_request_t *req, const zk_model_t *m,
                           double q7[ZK_NJ], char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif
#endif
