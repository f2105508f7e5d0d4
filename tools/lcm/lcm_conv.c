/* tools/lcm/lcm_conv.c - LCM <-> library structs (see lcm_conv.h). */
#include "lcm/lcm_conv.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* the criteria and the response's path labels go on the wire as they are */
_Static_assert(sizeof(((zednik_optimize_response_t *)0)->criteria) == sizeof(((zk_response_t *)0)->criteria),
               "criteria: the wire and zk_response_t differ");
_Static_assert(sizeof(short) == sizeof(int16_t), "path labels: short is not 16 bits");

zk_status zk_lcm_to_request(const zednik_optimize_request_t *in, const zk_model_t *m,
                            zk_request_t *out, char *msg, size_t cap)
{
    zk_request_defaults(out, m);
    if (in->n_poses < 0 || in->n_poses > ZK_MAX_POSES || in->n_groups < 0 ||
        in->n_groups > ZK_MAX_GROUPS || in->n_config < 0 || in->n_config > ZK_MAX_POSES) {
        snprintf(msg, cap, "counts beyond the maxima (%d poses, %d groups)", ZK_MAX_POSES, ZK_MAX_GROUPS);
        return ZK_ESIZE;
    }
    if (in->n_obstacles < 0 || in->n_obstacles > ZK_MAX_OBSTACLES) {
        snprintf(msg, cap, "n_obstacles: %d obstacles exceed the maximum %d", in->n_obstacles, ZK_MAX_OBSTACLES);
        return ZK_ESIZE;
    }
    /* 0: the defaults; 5: the sixth (clearance) stays 1 */
    if (in->n_weights != 0 && (in->n_weights < ZK_NCRIT_BASE || in->n_weights > ZK_NCRIT)) {
        snprintf(msg, cap, "criteria_coefficients: n_weights %d, want 0 (the defaults), %d or %d",
                 in->n_weights, ZK_NCRIT_BASE, ZK_NCRIT);
        return ZK_ESIZE;
    }
    out->n_poses = in->n_poses;
    for (int i = 0; i < in->n_poses; i++) {
        memcpy(out->poses[i].p, in->poses[i].position, sizeof out->poses[i].p);
        memcpy(out->poses[i].q, in->poses[i].orientation, sizeof out->poses[i].q);
    }
    out->n_groups = out->n_lin = in->n_groups;
    for (int g = 0; g < in->n_groups; g++) {
        out->group_sizes[g] = in->group_sizes[g];
        out->lin_interpolation[g] = in->lin_interpolation[g] != 0;
    }
    out->n_config = in->n_config;
    for (int i = 0; i < in->n_config; i++) {
        const char *s = in->configuration[i];
        if (!s || strlen(s) != 1) {
            snprintf(msg, cap, "configuration[%d]: not \"U\", \"D\" or \"-\"", i);
            return ZK_EPARSE;
        }
        out->config[i] = s[0];
    }
    out->start_extaxis = in->start_extaxis;
    out->has_seed = in->has_seed != 0;
    if (out->has_seed) memcpy(out->seed, in->joint_state_seed, sizeof out->seed);
    for (int j = 0; j < in->n_weights; j++) out->weights[j] = in->criteria_coefficients[j];
    if (in->has_speeds) memcpy(out->speeds, in->max_joint_speeds, sizeof out->speeds);
    out->max_feval = in->max_feval;
    out->interpolation_points = in->interpolation_points;
    out->time_limit_s = in->time_limit_s;
    out->has_bounds = in->has_bounds != 0;
    if (out->has_bounds) memcpy(out->bounds, in->extaxis_bounds, sizeof out->bounds);
    out->cond_mode = (zk_cond_mode)in->cond_mode; /* 0 rows, 1 wrist; others fail validation */
    out->exact_intervals = in->exact_intervals != 0;
    /* poses[0] is ignored: validation replaces it by the seed's FK */
    out->start_from_joints = in->start_from_joints != 0;
    out->n_obstacles = in->n_obstacles;
    for (int i = 0; i < in->n_obstacles; i++) {
        zk_obstacle_t *o = &out->obstacles[i];
        const double *v = in->obstacles[i];
        memcpy(o->c, v, sizeof o->c);
        memcpy(o->h, v + 3, sizeof o->h);
        memcpy(o->q, v + 6, sizeof o->q);
    }
    out->clearance_margin = in->clearance_margin;
    out->time_model = in->time_model; /* 0 velocity, 1 accel; others fail validation */
    out->accel_factor = in->accel_factor;
    return ZK_OK;
}

/* zk_obstacle_t is the wire's 10 doubles, in order */
_Static_assert(sizeof(zk_obstacle_t) == 10 * sizeof(double), "zk_obstacle_t is not 10 doubles");

void zk_lcm_from_request(const zk_request_t *r, int64_t id, const char *reply,
                         zednik_optimize_request_t *o, char (*cfg)[2], char **cfgp)
{
    memset(o, 0, sizeof *o);
    o->request_id = id;
    o->reply_channel = (char *)(reply ? reply : "");
    o->n_poses = r->n_poses;
    o->poses = (zednik_pose_t *)r->poses; /* same layout: 3 + 4 doubles */
    o->n_groups = r->n_groups;
    o->group_sizes = (int32_t *)r->group_sizes;
    static int8_t lin[ZK_MAX_GROUPS];
    for (int g = 0; g < r->n_groups; g++) lin[g] = (int8_t)r->lin_interpolation[g];
    o->lin_interpolation = lin;
    o->n_config = r->n_config;
    for (int i = 0; i < r->n_config; i++) {
        cfg[i][0] = r->config[i];
        cfg[i][1] = '\0';
        cfgp[i] = cfg[i];
    }
    o->configuration = cfgp;
    o->start_extaxis = r->start_extaxis;
    o->has_seed = (int8_t)r->has_seed;
    memcpy(o->joint_state_seed, r->seed, sizeof o->joint_state_seed);
    o->n_weights = ZK_NCRIT;
    memcpy(o->criteria_coefficients, r->weights, sizeof o->criteria_coefficients);
    o->has_speeds = 1;
    memcpy(o->max_joint_speeds, r->speeds, sizeof o->max_joint_speeds);
    o->max_feval = r->max_feval;
    o->interpolation_points = r->interpolation_points;
    o->time_limit_s = r->time_limit_s;
    o->has_bounds = (int8_t)r->has_bounds;
    memcpy(o->extaxis_bounds, r->bounds, sizeof o->extaxis_bounds);
    o->cond_mode = (int8_t)r->cond_mode;
    o->exact_intervals = (int8_t)r->exact_intervals;
    o->start_from_joints = (int8_t)r->start_from_joints;
    static double *obst[ZK_MAX_OBSTACLES];
    o->n_obstacles = r->n_obstacles;
    for (int i = 0; i < r->n_obstacles && i < ZK_MAX_OBSTACLES; i++)
        obst[i] = (double *)&r->obstacles[i]; /* c, h, q: 10 doubles (asserted above) */
    o->obstacles = obst;
    o->clearance_margin = r->clearance_margin;
    o->time_model = (int8_t)r->time_model;
    o->accel_factor = r->accel_factor;
}

void zk_lcm_from_response(const zk_response_t *r, int64_t id, zednik_optimize_response_t *o,
                          double **rows)
{
    static double lo[ZK_MAX_GROUPS], hi[ZK_MAX_GROUPS];
    memset(o, 0, sizeof *o);
    o->request_id = id;
    o->minimization_status = (int8_t)r->converged;
    o->status = (int8_t)r->status;
    o->status_name = (char *)zk_result_name(r->status);
    o->status_message = (char *)r->message;
    o->n_groups = r->n_groups;
    o->solutions = (double *)r->solutions;
    for (int g = 0; g < r->n_groups; g++) {
        lo[g] = r->intervals[g][0];
        hi[g] = r->intervals[g][1];
    }
    o->interval_lo = lo;
    o->interval_hi = hi;
    o->loss = r->loss;
    memcpy(o->criteria, r->criteria, sizeof o->criteria);
    o->infeasible = r->infeasible;
    o->fevals = r->fevals;
    o->elapsed_s = r->elapsed_s;
    o->n_path = r->n_path;
    for (int k = 0; k < r->n_path; k++) rows[k] = (double *)r->path[k];
    o->joint_path = rows;
    o->path_group = (int16_t *)r->path_group; /* short is 16 bits (lcm_conv.c asserts) */
    o->path_pose = (int16_t *)r->path_pose;
    o->has_clearance = (int8_t)(r->has_clearance != 0);
    o->clearance = r->has_clearance ? r->clearance : NAN;
    o->clearance_point = r->has_clearance ? r->clearance_point : 0;
    o->clearance_joint_move = r->has_clearance ? r->clearance_joint_move : 0;
    o->clearance_link = (char *)(r->has_clearance && r->clearance_link >= 0 ? zk_link_name(r->clearance_link) : "");
    o->clearance_obstacle = r->has_clearance ? r->clearance_obstacle : -1;
}

zk_status zk_lcm_to_response(const zednik_optimize_response_t *in, zk_response_t *out)
{
    memset(out, 0, sizeof *out);
    if (in->n_groups < 0 || in->n_groups > ZK_MAX_GROUPS || in->n_path < 0 || in->n_path > ZK_MAX_PATH)
        return ZK_ESIZE;
    out->status = in->status;
    out->converged = in->minimization_status != 0;
    snprintf(out->message, sizeof out->message, "%s", in->status_message ? in->status_message : "");
    out->n_groups = in->n_groups;
    for (int g = 0; g < in->n_groups; g++) {
        out->solutions[g] = in->solutions[g];
        out->intervals[g][0] = in->interval_lo[g];
        out->intervals[g][1] = in->interval_hi[g];
    }
    out->loss = in->loss;
    memcpy(out->criteria, in->criteria, sizeof in->criteria);
    out->infeasible = in->infeasible;
    out->fevals = in->fevals;
    out->elapsed_s = in->elapsed_s;
    out->n_path = in->n_path;
    for (int k = 0; k < in->n_path; k++) {
        memcpy(out->path[k], in->joint_path[k], sizeof out->path[k]);
        out->path_group[k] = in->path_group[k];
        out->path_pose[k] = in->path_pose[k];
    }
    out->has_clearance = in->has_clearance != 0;
    out->clearance = in->clearance;
    out->clearance_point = in->clearance_point;
    out->clearance_joint_move = in->clearance_joint_move;
    out->clearance_obstacle = in->clearance_obstacle;
    out->clearance_link = -1;
    for (int i = 0; i < ZK_NLINKS; i++)
        if (in->clearance_link && strcmp(in->clearance_link, zk_link_name(i)) == 0) out->clearance_link = i;
    /* "" is no link (nothing checked); any other name must be a link's */
    if (in->clearance_link && in->clearance_link[0] && out->clearance_link < 0) return ZK_EPARSE;
    return ZK_OK;
}

/* The wire's criteria arrays and counts are the criteria table's
 * (zednik/criteria.h); the Python client reads them from the schema. */
_Static_assert(ZEDNIK_OPTIMIZE_REQUEST_T_NCRIT == ZK_NCRIT && ZEDNIK_OPTIMIZE_REQUEST_T_NCRIT_BASE == ZK_NCRIT_BASE,
               "lcmtypes' NCRIT, NCRIT_BASE are criteria.h's");
_Static_assert(sizeof(((zednik_optimize_request_t *)0)->criteria_coefficients) == ZK_NCRIT * sizeof(double) &&
                   sizeof(((zednik_optimize_response_t *)0)->criteria) == ZK_NCRIT * sizeof(double),
               "lcmtypes' criteria arrays have ZK_NCRIT entries");
