/* src/optimize.c - the request-to-response glue of SPEC 5 (see optimize.h):
 * validation, path plan, intervals, the seeding, Nelder-Mead, the answer.
 *
 * Seeding. The loss is a sum of per-group times plus maxima over groups
 * (criteria 2-5), and a group's points depend mostly on its own t. So the
 * first ZK_OPT_DIAG evaluations put every group at the same fraction
 * u_k = (k + 1/2) / K of its interval and record each group's parts; the
 * loss of any recombination (group g at its u_{c_g}) is then estimated
 * without evaluating it: sum of the chosen times, maxima of the chosen
 * rest. The best estimated combination is evaluated once; Nelder-Mead
 * starts from the best point so far with a simplex of half the seed
 * spacing. On the wall study this halves the 50-evaluation gap to a long
 * multi-start run against seeding Nelder-Mead with a space-filling set.
 *
 * Books. One zk_nm_books_t per run (nm.h) owns the evaluation count, the
 * slowest evaluation, the deadline, the clock and the caller's halt; the
 * seeding and zk_nm_minimize count into it, so nothing is stitched after
 * Nelder-Mead. This file owns the best point and the answer. */
#include "zednik/optimize.h"
#include "zednik/exec.h"
#include "nm_priv.h"
#include "request_priv.h"
#include "strbuf.h"
#include "zk_math.h"

#include <string.h>

/* The size optimize.h documents. */
_Static_assert(sizeof(zk_workspace_t) <= 224 * 1024, "zk_workspace_t beyond 224 KiB: update optimize.h");

static void zk__fail(zk_response_t *resp, zk_status st)
{
    resp->status = st;
    resp->converged = 0;
}

zk_status zk_optimize_prepare(const zk_model_t *m, zk_request_t *req, zk_workspace_t *ws,
                              zk_response_t *resp)
{
    /* arguments first: nothing is touched through a NULL */
    if (!resp) return ZK_EINVAL;
    if (!m || !req || !ws) {
        zk_response_error(resp, ZK_EINVAL, !m ? "model: NULL" : !req ? "request: NULL"
                                                                 : "workspace: NULL");
        return ZK_EINVAL;
    }
    /* an answer that never gets evaluated carries NaN, not zeros */
    zk_response_error(resp, ZK_OK, NULL);
    ws->model = m;
    ws->req = req;
    zk_status st = zk_request_validate(req, m, resp->message, sizeof resp->message);
    if (!st) st = zk_path_plan(m, req, &ws->plan, resp->message, sizeof resp->message);
    if (!st) st = zk_intervals(m, req, ws->box, resp->message, sizeof resp->message);
    if (st) {
        zk__fail(resp, st);
        return st;
    }
    resp->n_groups = req->n_groups;
    for (int g = 0; g < req->n_groups; g++) {
        resp->intervals[g][0] = ws->box[g].lo;
        resp->intervals[g][1] = ws->box[g].hi;
    }
    return ZK_OK;
}

double zk_loss_at(zk_workspace_t *ws, const double *t, double crit[ZK_NCRIT], int *infeasible)
{
    if (!ws || !t || !crit) return NAN;
    const zk_path_plan_t *p = &ws->plan;
    int G = p->n_groups;
    int bad = zk_path_solve_clear(ws->model, p, t, ws->q, ws->feasible, p->n_boxes ? ws->clr : NULL);
    zk_criteria_parts(ws->model, (const double(*)[ZK_NJ])ws->q, ws->feasible, p->group, p->n,
                      p->speeds, ws->req->cond_mode, ws->parts, G);
    if (p->time_model == ZK_TIME_ACCEL) { /* SPEC 13: criterion 1 as executed */
        double tg[ZK_MAX_GROUPS];
        if (zk_exec_parts((const double(*)[ZK_NJ])ws->q, ws->feasible, p->group, p->pose, p->n, p->speeds,
                          p->accel, tg, G) == ZK_OK)
            for (int g = 0; g < G; g++) ws->parts[g].c[ZK_CRIT_TIME] = tg[g];
        else
            for (int g = 0; g < G; g++) ws->parts[g].c[ZK_CRIT_TIME] = NAN;
    }
    if (p->n_boxes) zk_clearance_parts(p, ws->clr, ws->parts);
    zk_criteria_reduce(ws->parts, G, crit);
    if (infeasible) *infeasible = bad;
    return zk_loss_of(ws->req->weights, crit, bad);
}

/* The least clearance of the last evaluation and where it is (SPEC
 * 10.3): the first of the least over the points k >= 1, a point before
 * the joint move entering it. +inf when nothing was checked (no point
 * had IK). */
static void zk__response_clearance(const zk_workspace_t *ws, zk_response_t *resp)
{
    const zk_path_plan_t *p = &ws->plan;
    resp->has_clearance = p->n_boxes > 0;
    resp->clearance = NAN;
    resp->clearance_point = resp->clearance_joint_move = -1;
    resp->clearance_link = resp->clearance_obstacle = -1;
    if (!p->n_boxes) return;
    double best = INFINITY;
    for (int k = 1; k < p->n; k++) {
        const zk_point_clearance_t *c = &ws->clr[k];
        if (c->at < best) {
            best = c->at;
            resp->clearance_point = k;
            resp->clearance_joint_move = 0;
            resp->clearance_link = c->at_link;
            resp->clearance_obstacle = c->at_obstacle;
        }
        if (c->move_j && c->move < best) {
            best = c->move;
            resp->clearance_point = k;
            resp->clearance_joint_move = c->move_j;
            resp->clearance_link = c->move_link;
            resp->clearance_obstacle = c->move_obstacle;
        }
    }
    resp->clearance = best;
}

void zk_response_at(zk_workspace_t *ws, const double *t, zk_response_t *resp)
{
    if (!ws || !t || !resp) return;
    resp->loss = zk_loss_at(ws, t, resp->criteria, &resp->infeasible);
    resp->n_groups = ws->req->n_groups;
    for (int g = 0; g < resp->n_groups; g++) resp->solutions[g] = t[g];
    resp->n_path = ws->plan.n;
    memcpy(resp->path, ws->q, (size_t)ws->plan.n * sizeof ws->q[0]);
    memcpy(resp->path_group, ws->plan.group, (size_t)ws->plan.n * sizeof ws->plan.group[0]);
    memcpy(resp->path_pose, ws->plan.pose, (size_t)ws->plan.n * sizeof ws->plan.pose[0]);
    zk__response_clearance(ws, resp);
}

/* One optimization. The books (evaluations, the slowest one, the
 * deadline, the clock, the caller's halt) are Nelder-Mead's type, opened
 * here and counted into by the seeding and by zk_nm_minimize alike; the
 * best point is this file's (Nelder-Mead starts from it). */
typedef struct zk__opt_t {
    zk_workspace_t *ws;
    const zk_optimize_hooks_t *hooks;
    int G;
    zk_nm_books_t books;
    double best_f;
    double best_t[ZK_MAX_GROUPS];
} zk__opt_t;

/* The progress hook after evaluation feval; a non-zero answer halts the
 * run before the next evaluation. */
static void zk__progress(zk__opt_t *o, const double *t, double f)
{
    const zk_optimize_hooks_t *h = o->hooks;
    if (h && h->progress && h->progress(h->progress_ctx, o->books.fevals, t, f)) o->books.halted = 1;
}

/* Evaluates t if budget, time and the progress hook allow (0), else 1. */
static int zk__eval(zk__opt_t *o, const double *t, double *f)
{
    double t1;
    if (zk__books_open(&o->books, &t1)) return 1;
    double crit[ZK_NCRIT];
    *f = zk_loss_at(o->ws, t, crit, NULL);
    zk__books_close(&o->books, t1);
    /* the first evaluation is the best so far even at +inf, so the answer
     * is always an evaluated point inside the box */
    if (o->books.fevals == 1 || *f < o->best_f) {
        o->best_f = *f;
        memcpy(o->best_t, t, (size_t)o->G * sizeof *t);
    }
    zk__progress(o, t, *f);
    return 0;
}

/* The loss rebuilt from seed k_g's parts for each group g. */
static double zk__surrogate(const zk_workspace_t *ws, const int *c, int G)
{
    const double *w = ws->req->weights;
    double time = 0, mx[ZK_NCRIT] = {0};
    for (int g = 0; g < G; g++) {
        const zk_group_parts_t *p = &ws->seed_parts[c[g]][g];
        if (p->infeasible) return INFINITY;
        time += p->c[ZK_CRIT_TIME];
        for (int j = 1; j < ZK_NCRIT; j++) mx[j] = fmax(mx[j], p->c[j]);
    }
    mx[ZK_CRIT_TIME] = time;
    return zk_loss_of(w, mx, 0);
}

/* The best combination: exhaustive when K^G is small, else coordinate
 * descent from the best diagonal seed. Ties keep the first found. */
static void zk__best_combination(const zk_workspace_t *ws, int K, int G, int start, int *best)
{
    long total = 1;
    for (int g = 0; g < G && total <= ZK_OPT_ENUM_MAX; g++) total *= K;
    double bf = INFINITY;
    int c[ZK_MAX_GROUPS];
    for (int g = 0; g < G; g++) best[g] = start;
    if (total <= ZK_OPT_ENUM_MAX) {
        for (long idx = 0; idx < total; idx++) {
            long x = idx;
            for (int g = 0; g < G; g++) { c[g] = (int)(x % K); x /= K; }
            double f = zk__surrogate(ws, c, G);
            if (f < bf) { bf = f; memcpy(best, c, (size_t)G * sizeof *c); }
        }
        return;
    }
    memcpy(c, best, (size_t)G * sizeof *c);
    bf = zk__surrogate(ws, c, G);
    for (int sweep = 0, changed = 1; changed && sweep < 50; sweep++) {
        changed = 0;
        for (int g = 0; g < G; g++) {
            int keep = c[g];
            for (int k = 0; k < K; k++) {
                c[g] = k;
                double f = zk__surrogate(ws, c, G);
                if (f < bf) { bf = f; keep = k; changed = 1; }
            }
            c[g] = keep;
        }
    }
    memcpy(best, c, (size_t)G * sizeof *c);
}

static double zk__nm_fn(void *ctx, const double *t)
{
    zk__opt_t *o = ctx;
    double crit[ZK_NCRIT];
    return zk_loss_at(o->ws, t, crit, NULL);
}

/* Nelder-Mead's trace: the books already count its evaluation. */
static void zk__nm_trace(void *ctx, int k, const double *t, double f)
{
    (void)k;
    zk__progress(ctx, t, f);
}

/* Points named in an infeasible answer's message; the rest are counted. */
#define ZK__NAME_MAX 3

/* 1 when point k of the last evaluation had IK but failed the clearance. */
static int zk__clearance_failed(const zk_workspace_t *ws, int k)
{
    return ws->plan.n_boxes && !ws->feasible[k] && ws->clr[k].at != INFINITY;
}

static void zk__name_config(zk__sb_t *sb, int k, int j, double c, int link, int obstacle)
{
    zk__sb_str(sb, "point ");
    zk__sb_int(sb, k);
    if (j) {
        zk__sb_str(sb, " joint move ");
        zk__sb_int(sb, j);
    }
    zk__sb_str(sb, ": clearance ");
    zk__sb_num(sb, c);
    zk__sb_str(sb, " m <= margin at ");
    zk__sb_str(sb, zk_link_name(link));
    zk__sb_str(sb, ", obstacle ");
    zk__sb_int(sb, obstacle);
}

/* The clearance failures of the last evaluation: "N configurations at or
 * below clearance_margin: point 7: clearance 0.004 m <= margin at
 * lower_arm, obstacle 3, point 9 joint move 2: ..." (a joint move named by
 * its least configuration), at most ZK__NAME_MAX, then "and N more". */
static void zk__name_clearance(zk__sb_t *sb, const zk_workspace_t *ws, int count)
{
    const zk_path_plan_t *p = &ws->plan;
    zk__sb_int(sb, count);
    zk__sb_str(sb, count == 1 ? " configuration" : " configurations");
    zk__sb_str(sb, " at or below clearance_margin ");
    zk__sb_num(sb, p->margin);
    zk__sb_str(sb, " m");
    int named = 0, more = 0;
    for (int k = 1; k < p->n; k++) {
        const zk_point_clearance_t *c = &ws->clr[k];
        if (zk__clearance_failed(ws, k)) {
            if (named < ZK__NAME_MAX) {
                zk__sb_str(sb, named ? ", " : ": ");
                zk__name_config(sb, k, 0, c->at, c->at_link, c->at_obstacle);
                named++;
            } else {
                more++;
            }
        }
        if (c->move_bad) {
            if (named < ZK__NAME_MAX) {
                zk__sb_str(sb, named ? ", " : ": ");
                zk__name_config(sb, k, c->move_j, c->move, c->move_link, c->move_obstacle);
                named++;
                more += c->move_bad - 1;
            } else {
                more += c->move_bad;
            }
        }
    }
    if (more) {
        zk__sb_str(sb, ", and ");
        zk__sb_int(sb, more);
        zk__sb_str(sb, " more");
    }
}

/* The infeasible points of the last evaluation (the best t): "path[k] =
 * poses[i] of group g" or "path[k] = entry point j of group g", at most
 * ZK__NAME_MAX, then "and N more". With the approximate intervals, a group
 * with such a point whose exact interval (SPEC 4) is narrower than the
 * searched one gets the hint to search the exact one. */
static void zk__name_infeasible(zk__sb_t *sb, const zk_workspace_t *ws)
{
    const zk_path_plan_t *p = &ws->plan;
    int named = 0, more = 0, hint_g = -1;
    double hlo = 0, hhi = 0;
    unsigned char tried[ZK_MAX_GROUPS] = {0};
    for (int k = 1; k < p->n; k++) {
        if (ws->feasible[k] || zk__clearance_failed(ws, k)) continue;
        int g = p->group[k];
        if (named < ZK__NAME_MAX) {
            zk__sb_str(sb, named ? ", path[" : ": path[");
            zk__sb_int(sb, k);
            zk__sb_str(sb, "] = ");
            if (p->pose[k] >= 0) {
                zk__sb_str(sb, "poses[");
                zk__sb_int(sb, p->pose[k]);
                zk__sb_str(sb, "] of group ");
            } else {
                zk__sb_str(sb, "entry point ");
                zk__sb_int(sb, -p->pose[k]);
                zk__sb_str(sb, " of group ");
            }
            zk__sb_int(sb, g);
            named++;
        } else {
            more++;
        }
        /* the exact intervals cost IK along the track: only for the
         * groups that have an infeasible point, once each */
        if (!ws->req->exact_intervals && hint_g < 0 && !tried[g]) {
            tried[g] = 1;
            double lo, hi;
            const double tol = 1e-9; /* the exact ends are bisected to 1e-9 m */
            if (zk__group_exact(ws->model, ws->req, g, &lo, &hi) &&
                (lo > ws->box[g].lo + tol || hi < ws->box[g].hi - tol)) {
                hint_g = g;
                hlo = lo;
                hhi = hi;
            }
        }
    }
    if (more) {
        zk__sb_str(sb, ", and ");
        zk__sb_int(sb, more);
        zk__sb_str(sb, " more");
    }
    if (hint_g >= 0) {
        zk__sb_str(sb, "; the approximate intervals of SPEC 4 are wider than where IK is admissible (group ");
        zk__sb_int(sb, hint_g);
        zk__sb_str(sb, ": [");
        zk__sb_num(sb, hlo);
        zk__sb_str(sb, ", ");
        zk__sb_num(sb, hhi);
        zk__sb_str(sb, "]): try exact_intervals true");
    }
}

/* Why no loss was finite: "no finite loss in N evaluations; at the best t:
 * cond_t, cond_r = +inf (a singular configuration)", the criteria named
 * from the table. Validation keeps weights and speeds finite, so an
 * infinite weighted criterion is why. */
static void zk__name_infinite(zk__sb_t *sb, const zk_request_t *req, const zk_response_t *resp)
{
    zk__sb_str(sb, "no finite loss in ");
    zk__sb_int(sb, resp->fevals);
    zk__sb_str(sb, " evaluations; at the best t:");
    int named = 0, why[ZK_CRIT_INF_NONE + 1] = {0};
    for (int j = 0; j < ZK_NCRIT; j++)
        if (req->weights[j] != 0 && !isfinite(resp->criteria[j])) {
            zk__sb_str(sb, named ? ", " : " ");
            zk__sb_str(sb, zk_crit_table[j].name);
            named++;
            why[zk_crit_table[j].inf] = 1;
        }
    int singular = why[ZK_CRIT_INF_SINGULAR], limit = why[ZK_CRIT_INF_LIMIT];
    if (!named) zk__sb_str(sb, " the weighted criteria overflow");
    else zk__sb_str(sb, singular && limit ? " = +inf (a singular configuration, a joint on its limit)"
                        : singular     ? " = +inf (a singular configuration)"
                                       : " = +inf (a joint on its limit)");
}

zk_status zk_optimize(const zk_model_t *m, zk_request_t *req, zk_workspace_t *ws,
                      zk_response_t *resp)
{
    return zk_optimize_with(m, req, ws, NULL, resp);
}

/* The point at fraction u_g of each group's interval. */
static void zk__at_fractions(const zk_workspace_t *ws, int G, const double *u, double *t)
{
    for (int g = 0; g < G; g++) t[g] = ws->box[g].lo + u[g] * (ws->box[g].hi - ws->box[g].lo);
}

/* 1. The diagonal: K points, every group at the same fraction, each
 * group's parts kept. Returns how many were evaluated, *best_k the best. */
static int zk__diagonal(zk__opt_t *o, int K, int *best_k)
{
    zk_workspace_t *ws = o->ws;
    int G = o->G, done = 0;
    double best_diag = INFINITY;
    *best_k = 0;
    for (int k = 0; k < K; k++) {
        double u[ZK_MAX_GROUPS], t[ZK_MAX_GROUPS], f;
        for (int g = 0; g < G; g++) u[g] = ((double)k + 0.5) / (double)K;
        zk__at_fractions(ws, G, u, t);
        if (zk__eval(o, t, &f)) break;
        memcpy(ws->seed_parts[k], ws->parts, (size_t)G * sizeof ws->parts[0]);
        if (f < best_diag) { best_diag = f; *best_k = k; }
        done++;
    }
    return done;
}

/* 2. The best recombination of the groups' parts, evaluated when it is
 * off the diagonal. */
static void zk__recombine(zk__opt_t *o, int K, int best_k)
{
    int G = o->G, c[ZK_MAX_GROUPS], diag = 1;
    zk__best_combination(o->ws, K, G, best_k, c);
    double u[ZK_MAX_GROUPS], t[ZK_MAX_GROUPS], f;
    for (int g = 0; g < G; g++) {
        u[g] = ((double)c[g] + 0.5) / (double)K;
        if (c[g] != c[0]) diag = 0;
    }
    zk__at_fractions(o->ws, G, u, t);
    if (!diag) zk__eval(o, t, &f);
}

/* 3. Nelder-Mead from the best point (already paid for), a simplex of
 * half the seed spacing, counting into the run's books. 1 when it
 * converged. */
static int zk__polish(zk__opt_t *o, int K)
{
    zk_workspace_t *ws = o->ws;
    int G = o->G;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, G, o->books.max_feval - o->books.fevals);
    for (int g = 0; g < G; g++) {
        cfg.lo[g] = ws->box[g].lo;
        cfg.hi[g] = ws->box[g].hi;
    }
    cfg.books = &o->books;
    cfg.step = 0.5 / (double)K;
    cfg.trace = zk__nm_trace;
    cfg.trace_ctx = o;
    double x0[ZK_MAX_GROUPS];
    memcpy(x0, o->best_t, sizeof x0);
    cfg.x0 = x0;
    cfg.have_f0 = 1; /* already evaluated: no second payment */
    cfg.f0 = o->best_f;
    zk_nm_result_t nr;
    if (zk_nm_minimize(&cfg, zk__nm_fn, o, &ws->nm, &nr) != ZK_OK) return 0;
    if (nr.f < o->best_f) {
        o->best_f = nr.f;
        memcpy(o->best_t, nr.x, (size_t)G * sizeof nr.x[0]);
    }
    return nr.status == ZK_NM_CONVERGED;
}

/* An infeasible best point: the points without IK, then the clearance
 * failures. */
static void zk__name_infeasible_answer(zk__sb_t *sb, const zk_workspace_t *ws, const zk_response_t *resp)
{
    /* without obstacles every infeasible point lacks IK */
    int n_ik = 0;
    for (int k = 1; k < ws->plan.n; k++) n_ik += !ws->feasible[k] && !zk__clearance_failed(ws, k);
    if (n_ik > 0) {
        zk__sb_int(sb, n_ik);
        zk__sb_str(sb, n_ik == 1 ? " path point" : " path points");
        zk__sb_str(sb, " without an admissible IK solution at the best t found");
        zk__name_infeasible(sb, ws);
    }
    if (resp->infeasible > n_ik) {
        zk__sb_str(sb, n_ik ? "; " : "");
        zk__name_clearance(sb, ws, resp->infeasible - n_ik);
        if (!n_ik) zk__sb_str(sb, " at the best t found");
    }
}

/* The answer at the best point: its path, status and message. */
static void zk__answer(zk__opt_t *o, const zk_request_t *req, int nm_converged, zk__sb_t *sb, zk_response_t *resp)
{
    const zk_nm_books_t *b = &o->books;
    /* the path at the best t (re-solved; not counted) */
    zk_response_at(o->ws, o->best_t, resp);
    resp->fevals = b->fevals;
    if (resp->infeasible > 0) {
        zk__fail(resp, ZK_EINFEASIBLE);
        zk__name_infeasible_answer(sb, o->ws, resp);
    } else if (!isfinite(resp->loss)) {
        zk__fail(resp, ZK_ENOFINITE);
        zk__name_infinite(sb, req, resp);
    } else if (b->halted) {
        resp->status = ZK_RESULT_BUDGET;
        zk__sb_str(sb, o->hooks->stop_message ? o->hooks->stop_message
                                              : "stopped by the caller; best point returned");
    } else if (nm_converged) {
        resp->status = ZK_RESULT_CONVERGED;
        resp->converged = 1;
        zk__sb_str(sb, "converged");
    } else {
        resp->status = ZK_RESULT_BUDGET;
        zk__sb_str(sb, b->stop == ZK_NM_DEADLINE ? "time limit reached; best point returned"
                                                 : "max_feval used up; best point returned");
    }
}

zk_status zk_optimize_with(const zk_model_t *m, zk_request_t *req, zk_workspace_t *ws,
                           const zk_optimize_hooks_t *hooks, zk_response_t *resp)
{
    if (!resp) return ZK_EINVAL;
    zk__opt_t o = {.ws = ws, .hooks = hooks, .best_f = INFINITY};
    /* the books open before validation: elapsed_s and the deadline count it */
    zk_nm_books_init(&o.books, 0, 0, hooks ? hooks->clock : NULL, hooks ? hooks->clock_ctx : NULL);
    zk_status st = zk_optimize_prepare(m, req, ws, resp);
    if (st) {
        resp->elapsed_s = zk__books_now(&o.books) - o.books.t0;
        return st;
    }
    o.G = req->n_groups;
    o.books.max_feval = req->max_feval; /* validated: >= 1, time_limit_s > 0 */
    o.books.limit_s = req->time_limit_s;
    int K = req->max_feval < ZK_OPT_DIAG ? req->max_feval : ZK_OPT_DIAG, best_k;
    int done = zk__diagonal(&o, K, &best_k);
    if (done == K && o.G > 1) zk__recombine(&o, K, best_k);
    int nm_converged = 0;
    if (!o.books.stop && o.books.fevals > 0 && o.books.max_feval - o.books.fevals >= 2)
        nm_converged = zk__polish(&o, K);
    zk__sb_t sb;
    zk__sb_init(&sb, resp->message, sizeof resp->message);
    if (o.books.fevals == 0) {
        zk__fail(resp, ZK_ERANGE);
        zk__sb_str(&sb, "time_limit_s: no evaluation fitted in the time limit");
    } else {
        zk__answer(&o, req, nm_converged, &sb, resp);
    }
    resp->elapsed_s = zk__books_now(&o.books) - o.books.t0;
    return resp->status < 0 ? (zk_status)resp->status : ZK_OK;
}
