/* tools/jobs/job_check_base.c - SPEC 11.5: the baseline chain evaluated as
 * the study runs it (nothing optimized), so `zk job check` finds every
 * cycle the study would find without a feasible baseline path: each named
 * with its reason (a collision by link and obstacle, path points without
 * an admissible IK solution by pose, a request that cannot be prepared). */
#include "jobs/job.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Path points named in a cycle's line; the rest are counted. */
#define ZK__NAMED_MAX 3

/* Where path point k of a cycle's request is (lab: its poses' labels): a
 * pose by its name, or a point of a group's entry line toward the group's
 * first pose. */
static void zk__point_name(const zk_job_pose_label_t *lab, const zk_request_t *r, const zk_response_t *resp, int k,
                           char *buf, size_t cap)
{
    char name[160];
    int pi = resp->path_pose[k];
    if (pi >= 1) {
        zk_job_pose_name(&lab[pi], name, sizeof name);
        snprintf(buf, cap, "the %s", name);
        return;
    }
    int g = resp->path_group[k], first = 1;
    for (int e = 0; e < g; e++) first += r->group_sizes[e];
    zk_job_pose_name(&lab[first], name, sizeof name);
    snprintf(buf, cap, "entry point %d of %d toward the %s", -pi, r->interpolation_points, name);
}

/* Is path point k one without an admissible IK solution (not one that has
 * IK but fails the clearance)? As src/optimize.c counts them. */
static int zk__no_ik(const zk_workspace_t *ws, int k)
{
    return !ws->feasible[k] && !(ws->plan.n_boxes && ws->clr[k].at != INFINITY);
}

/* The path points without IK of the last evaluation. */
static int zk__n_no_ik(const zk_workspace_t *ws, const zk_response_t *resp)
{
    int n = 0;
    for (int k = 1; k < resp->n_path; k++) n += zk__no_ik(ws, k);
    return n;
}

/* "N path points without an admissible IK solution at the baseline track
 * values: the NAME (t = T), ..., and M more" (n of them). */
static void zk__ik_part(FILE *out, const zk_job_pose_label_t *lab, const zk_request_t *r, const zk_workspace_t *ws,
                        const zk_response_t *resp, const double *t, int n)
{
    fprintf(out, "%d path point%s without an admissible IK solution at the baseline track values", n,
            n == 1 ? "" : "s");
    int named = 0;
    char at[240];
    for (int k = 1; k < resp->n_path && named < ZK__NAMED_MAX; k++) {
        if (!zk__no_ik(ws, k)) continue;
        zk__point_name(lab, r, resp, k, at, sizeof at);
        fprintf(out, "%s%s (t = %.4f)", named++ ? ", " : ": ", at, t[resp->path_group[k]]);
    }
    if (n > named) fprintf(out, ", and %d more", n - named);
}

/* One line for a cycle without a feasible baseline path (after t was
 * evaluated): the collision, as it is, and the points without IK. Returns
 * 1 when it collides (clearance at or below the margin), else 0. */
static int zk__cycle_line(FILE *out, const zk_job_t *j, int k, const zk_request_t *r, const zk_workspace_t *ws,
                          const zk_response_t *resp, const double *t)
{
    const zk_job_cycle_t *c = &j->cycles[k - 1];
    int collides = resp->has_clearance && resp->clearance <= j->clearance_margin;
    int n_ik = zk__n_no_ik(ws, resp);
    if (!out) return collides;
    fprintf(out, "cycle %d (walls[%d] row %d pair %d): baseline ", k, c->wall, c->row, c->pair);
    zk_job_pose_label_t lab[ZK_MAX_POSES];
    zk_job_pose_labels(j, k, lab); /* what each pose is: the generator's own labels */
    if (collides) {
        zk_job_box_label_t boxes[ZK_MAX_OBSTACLES];
        char box[96] = "an obstacle", at[240];
        int ob = resp->clearance_obstacle;
        if (ob >= 0 && ob < zk_job_obstacle_labels(j, k, boxes, ZK_MAX_OBSTACLES))
            zk_job_box_name(&boxes[ob], box, sizeof box);
        zk__point_name(lab, r, resp, resp->clearance_point, at, sizeof at);
        fprintf(out, "clearance %.4f m (at or below the margin %g m): %s against %s, %s %s", resp->clearance,
                j->clearance_margin, zk_link_name(resp->clearance_link), box,
                resp->clearance_joint_move ? "in the joint move to" : "at", at);
    }
    if (n_ik) {
        fprintf(out, "%s", collides ? "; and " : "path: ");
        zk__ik_part(out, lab, r, ws, resp, t, n_ik);
    } else if (!collides) {
        fprintf(out, "path: %d infeasible configurations", resp->infeasible); /* neither: as the library counts */
    }
    fprintf(out, "\n");
    return collides;
}

/* A cycle whose request cannot be made or prepared: the message, and what
 * the pose it names is (poses[0]: the previous cycle's last pose, where
 * its baseline path ended). */
static void zk__unprepared_line(FILE *out, const zk_job_t *j, int k, const zk_request_t *r, const char *msg,
                                const double *prev)
{
    if (!out) return;
    const zk_job_cycle_t *c = &j->cycles[k - 1];
    char name[160] = "";
    int pi = -1;
    zk_job_pose_label_t lab[ZK_MAX_POSES];
    int n = zk_job_pose_labels(j, k, lab); /* poses[0]: chained from cycle k - 1, as this chain runs */
    if (sscanf(msg, "poses[%d]", &pi) == 1 && pi >= 1 && pi < r->n_poses && pi < n) {
        char pn[140];
        zk_job_pose_name(&lab[pi], pn, sizeof pn);
        snprintf(name, sizeof name, " (poses[%d]: the %s)", pi, pn);
    } else if (pi == 0 && lab[0].wall >= 0) {
        const zk_job_pose_label_t *b = &lab[0]; /* the previous cycle's depart */
        snprintf(name, sizeof name, " (poses[0]: the start, cycle %d's walls[%d] row %d pair %d depart, at t = %.4f "
                 "where its baseline path ended)", k - 1, b->wall, b->row, b->pair, prev[0]);
    }
    fprintf(out, "cycle %d (walls[%d] row %d pair %d): baseline request cannot be prepared: %s%s\n", k, c->wall,
            c->row, c->pair, msg, name);
}

int zk_job_check_baseline(const zk_job_t *j, const zk_model_t *m, FILE *out, zk_job_base_sum_t *sum)
{
    zk_job_base_sum_t none;
    if (!sum) sum = &none;
    memset(sum, 0, sizeof *sum);
    sum->least = NAN;
    zk_request_t *r = malloc(sizeof *r);
    zk_workspace_t *ws = malloc(sizeof *ws);
    zk_response_t *resp = malloc(sizeof *resp);
    if (!r || !ws || !resp) {
        free(r), free(ws), free(resp);
        if (out) fprintf(out, "out of memory\n");
        return -1;
    }
    /* the study's baseline chain (tools/wall/zk_wall.c zk__run): from the
     * previous path's end; after a cycle without a feasible path from its
     * request's own start (no seed); a cycle that cannot be prepared
     * leaves the previous end */
    double prev[ZK_NJ] = {0}, t[ZK_MAX_GROUPS];
    int broken = 0;
    char msg[ZK_MSG_MAX];
    for (int k = 1; k <= j->n_cycles; k++) {
        if (zk_job_request(j, m, k, k == 1 ? NULL : prev, j->obstacles, r, msg, sizeof msg)) {
            if (out) fprintf(out, "%s\n", msg); /* "cycle N: ..." */
            sum->unprepared++;
            broken = 1;
            continue;
        }
        if (broken) r->has_seed = 0;
        broken = 0;
        if (zk_optimize_prepare(m, r, ws, resp) != ZK_OK) {
            zk__unprepared_line(out, j, k, r, resp->message, prev);
            sum->unprepared++;
            broken = 1;
            continue;
        }
        zk_job_baseline(j, k, ws->box, t);
        zk_response_at(ws, t, resp);
        memcpy(prev, resp->path[resp->n_path - 1], sizeof prev);
        broken = resp->infeasible != 0;
        if (resp->has_clearance && !(resp->clearance >= sum->least)) sum->least = resp->clearance; /* NaN: the first */
        if (!broken) continue;
        if (zk__cycle_line(out, j, k, r, ws, resp, t)) sum->collide++;
        else sum->no_ik++;
    }
    free(r), free(ws), free(resp);
    return sum->infeasible = sum->collide + sum->no_ik + sum->unprepared;
}

void zk_job_baseline_what(const zk_job_t *j, const zk_job_base_sum_t *s, char *buf, size_t cap)
{
    if (!s->infeasible) {
        if (isnan(s->least)) snprintf(buf, cap, "every baseline cycle has a feasible path (no obstacles)");
        else snprintf(buf, cap, "every baseline cycle has a feasible path (least clearance %.4f m)", s->least);
        return;
    }
    size_t at = 0;
    int w = snprintf(buf, cap, "%d of %d baseline cycles without a feasible path:", s->infeasible, j->n_cycles);
    const char *sep = " ";
    if (w > 0) at = (size_t)w;
    if (s->collide && at < cap) {
        w = snprintf(buf + at, cap - at, "%s%d collide%s (clearance at or below request.clearance_margin %g m, "
                     "SPEC 10.3)", sep, s->collide, s->collide == 1 ? "s" : "", j->clearance_margin);
        if (w > 0) at += (size_t)w;
        sep = ", ";
    }
    if (s->no_ik && at < cap) {
        w = snprintf(buf + at, cap - at, "%s%d with path points without an admissible IK solution", sep, s->no_ik);
        if (w > 0) at += (size_t)w;
        sep = ", ";
    }
    if (s->unprepared && at < cap)
        snprintf(buf + at, cap - at, "%s%d whose request cannot be prepared", sep, s->unprepared);
}
