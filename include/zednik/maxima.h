/* zednik/maxima.h - every compile-time maximum of the library in one place.
 *
 * All storage is caller-owned and sized by these constants, so a controller
 * can place it statically. Requests beyond them are refused with a message
 * naming the field and the maximum. */
#ifndef ZEDNIK_MAXIMA_H
#define ZEDNIK_MAXIMA_H

#include "zednik/criteria.h" /* ZK_NCRIT, ZK_NCRIT_BASE: the criteria and their table */

#define ZK_NJ 7              /* joints: track (0) + arm S L U R B T (1..6) */
#define ZK_NARM 6            /* arm joints 1..6 */
#define ZK_IK_MAX_BRANCHES 8 /* shoulder x elbow x wrist */
/* Every branch times the 2 pi variants of q4 and q6 (k in -1..1 each). */
#define ZK_IK_MAX_SOLUTIONS (ZK_IK_MAX_BRANCHES * 3 * 3)
#define ZK_MODEL_NAME_MAX 64 /* bytes, including the terminating NUL */

/* Requests (SPEC 5.1). */
#define ZK_MAX_POSES 256     /* poses per request, the start pose included */
#define ZK_MAX_GROUPS 16     /* groups = optimization variables */
#define ZK_MAX_INTERP 32     /* interpolation_points */
#define ZK_MAX_FEVAL 100000  /* max_feval (50 is the cell's budget) */
#define ZK_MAX_TIME_S 3600.0 /* time_limit_s */
/* Path points: the start, every group's entry line, every group pose. */
#define ZK_MAX_PATH (1 + ZK_MAX_GROUPS * ZK_MAX_INTERP + (ZK_MAX_POSES - 1))
/* Weights and speeds of a request: bounds that keep the weighted time
 * finite (at most 769 segments of 4 pi at 1e-6 rad/s, times 1e6, is about
 * 1e16); other criteria may still be +inf (a singular configuration). */
#define ZK_MAX_WEIGHT 1e6    /* criteria_coefficients within [0, 1e6] */
#define ZK_MIN_SPEED 1e-6    /* max_joint_speeds >= 1e-6 m/s or rad/s */
#define ZK_NM_CACHE 64       /* optimizer: remembered evaluations */
#define ZK_MSG_MAX 320       /* validation / parse message buffer, bytes */

/* Clearance (SPEC 10). */
#define ZK_NLINKS 4          /* the arm's capsules: base, lower_arm, elbow, forearm */
#define ZK_MAX_OBSTACLES 64  /* oriented boxes per request */
/* An obstacle's centre coordinates and half extents are within 1000 m:
 * a cell is metres across, and larger values only overflow distances. */
#define ZK_MAX_OBSTACLE_EXTENT 1000.0
#define ZK_MAX_CLEARANCE_MARGIN 1.0 /* clearance_margin within [0, 1] m */

#endif
