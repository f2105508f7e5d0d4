/* src/path.c - the path plan and its IK solution (SPEC 5.1), with the
 * clearance checks of SPEC 10.3 when the request has obstacles. */
#include "zednik/path.h"
#include "zednik/exec.h"
#include "request_priv.h"
#include "zk_math.h"

#include <assert.h>
#include <string.h>

void zk_slerp(const double a[4], const double b[4], double f, double out[4])
{
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    double s = 1.0;
    if (d < 0) { d = -d; s = -1.0; } /* the shorter arc */
    double wa, wb;
    if (d > 0.9999995) { /* nearly equal: linear, then normalize */
        wa = 1.0 - f;
        wb = f;
    } else {
        double th = acos(d), st = sin(th);
        wa = sin((1.0 - f) * th) / st;
        wb = sin(f * th) / st;
    }
    double n = 0;
    for (int i = 0; i < 4; i++) {
        out[i] = wa * a[i] + s * wb * b[i];
        n += out[i] * out[i];
    }
    n = sqrt(n);
    for (int i = 0; i < 4; i++) out[i] /= n;
}

zk_status zk_path_plan(const zk_model_t *m, const zk_request_t *r, zk_path_plan_t *p,
                       char *msg, size_t msglen)
{
    if (!p) return ZK_EINVAL;
    zk_status st = zk_request_start(r, m, p->q_start, msg, msglen);
    if (st) return st;
    memcpy(p->speeds, r->speeds, sizeof p->speeds);
    p->time_model = r->time_model;
    if (r->time_model == ZK_TIME_ACCEL &&
        (st = zk_exec_accel(m, r->speeds, r->accel_factor, p->accel, msg, msglen)))
        return st;
    p->n_groups = r->n_groups;
    /* the obstacles, prepared once (validation has checked them) */
    p->n_boxes = 0;
    p->n_move = r->interpolation_points;
    p->margin = r->clearance_margin;
    if (r->n_obstacles < 0 || r->n_obstacles > ZK_MAX_OBSTACLES) return ZK_EINVAL;
    for (int b = 0; b < r->n_obstacles; b++) {
        st = zk_box_prepare(&r->obstacles[b], &p->boxes[b], msg, msglen);
        if (st) return st;
    }
    p->n_boxes = r->n_obstacles;
    p->move_entry[0] = 0;
    int k = 0, i = 0;
    zk_tf_from_pose(&r->poses[0], &p->target[0]);
    p->cfg[0] = zk__config_at(r, 0);
    p->group[0] = -1;
    p->pose[0] = 0;
    p->frac[0] = 1.0;
    k = 1;
    for (int g = 0; g < r->n_groups; g++) {
        /* validated: the group's poses follow i, its points fit the path */
        assert(i + r->group_sizes[g] < r->n_poses);
        assert(k + (r->lin_interpolation[g] ? r->interpolation_points : 0) + r->group_sizes[g] <=
               ZK_MAX_PATH);
        const zk_pose_t *from = &r->poses[i]; /* the last pose before the group */
        const zk_pose_t *to = &r->poses[i + 1];
        int n = r->lin_interpolation[g] ? r->interpolation_points : 0;
        for (int j = 1; j <= n; j++) {
            double f = (double)j / (double)(n + 1);
            zk_pose_t ip;
            for (int a = 0; a < 3; a++) ip.p[a] = from->p[a] + f * (to->p[a] - from->p[a]);
            zk_slerp(from->q, to->q, f, ip.q);
            zk_tf_from_pose(&ip, &p->target[k]);
            p->cfg[k] = ZK_CONFIG_ANY;
            p->group[k] = (short)g;
            p->pose[k] = (short)-j; /* entry point j of group g */
            p->frac[k] = f;
            p->move_entry[k] = 0;
            k++;
        }
        for (int j = 0; j < r->group_sizes[g]; j++) {
            p->move_entry[k] = j == 0 && !r->lin_interpolation[g];
            i++;
            zk_tf_from_pose(&r->poses[i], &p->target[k]);
            p->cfg[k] = zk__config_at(r, i);
            p->group[k] = (short)g;
            p->pose[k] = (short)i;
            p->frac[k] = 1.0;
            k++;
        }
    }
    assert(i == r->n_poses - 1); /* every pose but the start in a group */
    p->n = k;
    return ZK_OK;
}

double zk_path_track(const zk_path_plan_t *p, int k, const double *t)
{
    int g = p->group[k];
    if (g < 0) return p->q_start[0];
    double prev = g == 0 ? p->q_start[0] : t[g - 1];
    if (p->frac[k] == 1.0) return t[g];
    return prev + p->frac[k] * (t[g] - prev);
}

/* The clearance of configuration q against the plan's boxes. */
static void zk__clear(const zk_model_t *m, const zk_path_plan_t *p, const double q[ZK_NJ],
                      zk_clearance_t *c)
{
    if (zk_clearance(m, q, p->boxes, p->n_boxes, NULL, NULL, c) != ZK_OK) {
        /* a non-finite configuration counts as touching */
        c->clearance = -INFINITY;
        c->link = c->obstacle = -1;
    }
}

/* The joint move from a to b (SPEC 10.3): configurations
 * a + (b - a) j / (n + 1), j = 1..n. */
static void zk__move(const zk_model_t *m, const zk_path_plan_t *p, const double a[ZK_NJ],
                     const double b[ZK_NJ], zk_point_clearance_t *out)
{
    int n = p->n_move;
    for (int j = 1; j <= n; j++) {
        double f = (double)j / (double)(n + 1), qj[ZK_NJ];
        for (int i = 0; i < ZK_NJ; i++) qj[i] = a[i] + (b[i] - a[i]) * f;
        zk_clearance_t c;
        zk__clear(m, p, qj, &c);
        if (c.clearance <= p->margin) out->move_bad++;
        if (c.clearance < out->move || out->move_j == 0) {
            out->move = c.clearance;
            out->move_link = (short)c.link;
            out->move_obstacle = (short)c.obstacle;
            out->move_j = (short)j;
        }
    }
}

static void zk__unchecked(zk_point_clearance_t *c)
{
    c->at = c->move = INFINITY;
    c->at_link = c->at_obstacle = c->move_link = c->move_obstacle = -1;
    c->move_j = c->move_bad = 0;
}

/* One solve for both entry points: the IK of every point from the one
 * before and, when the plan has boxes, the clearance checks. */
static int zk__solve(const zk_model_t *m, const zk_path_plan_t *p, const double *t,
                     double q[][ZK_NJ], unsigned char *feasible, zk_point_clearance_t *clr)
{
    int check = p->n_boxes > 0;
    memcpy(q[0], p->q_start, sizeof q[0]);
    feasible[0] = 1;
    const double *last = q[0] + 1; /* the last joints with IK */
    int bad = 0, prev_ik = 1;
    for (int k = 1; k < p->n; k++) {
        zk_point_clearance_t c;
        if (check || clr) zk__unchecked(&c);
        double x = zk_path_track(p, k, t);
        q[k][0] = x;
        zk_status st = zk_ik_nearest(m, &p->target[k], x, p->cfg[k], last, p->speeds + 1,
                                     q[k] + 1);
        if (st == ZK_OK) {
            feasible[k] = 1;
            last = q[k] + 1;
            if (check) {
                zk_clearance_t at;
                zk__clear(m, p, q[k], &at);
                c.at = at.clearance;
                c.at_link = (short)at.link;
                c.at_obstacle = (short)at.obstacle;
                /* too close is infeasible, but the joints are real: kept */
                feasible[k] = at.clearance > p->margin;
                bad += !feasible[k];
                if (p->move_entry[k] && prev_ik) {
                    zk__move(m, p, q[k - 1], q[k], &c);
                    bad += c.move_bad;
                }
            }
            prev_ik = 1;
        } else {
            feasible[k] = 0;
            memcpy(q[k] + 1, last, ZK_NARM * sizeof(double));
            bad++;
            prev_ik = 0;
        }
        if (clr) clr[k] = c;
    }
    return bad;
}

int zk_path_solve_clear(const zk_model_t *m, const zk_path_plan_t *p, const double *t,
                        double q[][ZK_NJ], unsigned char *feasible, zk_point_clearance_t *clr)
{
    return zk__solve(m, p, t, q, feasible, clr);
}

int zk_path_solve(const zk_model_t *m, const zk_path_plan_t *p, const double *t,
                  double q[][ZK_NJ], unsigned char *feasible)
{
    return zk__solve(m, p, t, q, feasible, NULL);
}
