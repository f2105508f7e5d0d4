/* zednik/optimize.h - the function the planner calls for every brick
 * cycle: request -> intervals -> Nelder-Mead over loss(t) -> response with
 * the track values, criteria and joint path (SPEC 5). */
#ifndef ZEDNIK_OPTIMIZE_H
#define ZEDNIK_OPTIMIZE_H

#include "zednik/intervals.h"
#include "zednik/loss.h"
#include "zednik/nm.h"
#include "zednik/path.h"
#include "zednik/request.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The seeding of SPEC 5.2 (decision "seeding"): ZK_OPT_DIAG points on
 * the box's diagonal (every group at the same fraction of its interval),
 * then the combination of per-group choices that minimizes the loss
 * rebuilt from the groups' parts, then Nelder-Mead from the best point. */
#define ZK_OPT_DIAG 8
#define ZK_OPT_ENUM_MAX 65536 /* surrogate combinations searched exhaustively */

/* Every scratch array of one optimization; sizeof(zk_workspace_t) is fixed
 * so a controller can place it statically: src/optimize.c asserts at most
 * 224 KiB (195112 bytes on x86-64; the obstacles and their checks take
 * 37 KiB). It needs no
 * initialisation: zk_optimize_prepare() sets every field that is read
 * later, so a fresh malloc() (or a reused workspace) is fine. */
typedef struct zk_workspace_t {
    zk_path_plan_t plan;
    double q[ZK_MAX_PATH][ZK_NJ];
    unsigned char feasible[ZK_MAX_PATH];
    zk_point_clearance_t clr[ZK_MAX_PATH];           /* with obstacles: the checks */
    zk_group_parts_t parts[ZK_MAX_GROUPS];           /* of the last evaluation */
    zk_group_parts_t seed_parts[ZK_OPT_DIAG][ZK_MAX_GROUPS];
    zk_interval_t box[ZK_MAX_GROUPS];
    zk_nm_work_t nm;
    const zk_model_t *model;             /* set by zk_optimize_prepare */
    const zk_request_t *req;
} zk_workspace_t;

/* Optional callbacks of one optimization (zk_optimize_with); every field
 * may be NULL. */
typedef struct zk_optimize_hooks_t {
    /* Called after every loss evaluation (feval counts from 1, seeds
     * included). A non-zero return ends the run before the next
     * evaluation: the best point so far is answered with status budget and
     * stop_message (default "stopped by the caller; best point returned").
     * A daemon uses it to stop on SIGTERM and to keep its heartbeat. */
    int (*progress)(void *ctx, int feval, const double *t, double loss);
    void *progress_ctx;
    const char *stop_message;
    /* The monotonic clock, in seconds, for time_limit_s and elapsed_s;
     * NULL: CLOCK_MONOTONIC. Tests drive deadlines with it. */
    double (*clock)(void *ctx);
    void *clock_ctx;
} zk_optimize_hooks_t;

/* Validates req (normalizing its quaternions), lays out the path and the
 * intervals. On failure resp holds the error status and message. */
zk_status zk_optimize_prepare(const zk_model_t *m, zk_request_t *req, zk_workspace_t *ws,
                              zk_response_t *resp);

/* The loss at t (one value per group) after zk_optimize_prepare; fills the
 * criteria. Counts as one evaluation in the optimizer. */
double zk_loss_at(zk_workspace_t *ws, const double *t, double crit[ZK_NCRIT],
                  int *infeasible);

/* Fills resp (criteria, joint path) for t, e.g. the optimum or a baseline. */
void zk_response_at(zk_workspace_t *ws, const double *t, zk_response_t *resp);

/* Prepare, minimize, answer. Returns resp->status when it is an error,
 * else ZK_OK; resp is always filled (when it is not NULL). */
zk_status zk_optimize(const zk_model_t *m, zk_request_t *req, zk_workspace_t *ws,
                      zk_response_t *resp);

/* zk_optimize with callbacks (hooks may be NULL: none). */
zk_status zk_optimize_with(const zk_model_t *m, zk_request_t *req, zk_workspace_t *ws,
                           const zk_optimize_hooks_t *hooks, zk_response_t *resp);

#ifdef __cplusplus
}
#endif
#endif
