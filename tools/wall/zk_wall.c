/* tools/wall/zk_wall.c - `zk wall`: the wall study of SPEC 8, for any job
 * (SPEC 11; the shipped section-8 job by default, --job FILE). Checks the
 * job (SPEC 11.3), builds its chained brick-cycle requests, runs each
 * through the optimizer (in-process, or through a running zkd with
 * --lcm-url URL) and, as its own chain, through the job's baseline rule and
 * the same loss; prints the summary per row and for the wall, optionally as
 * JSON, CSVs and request files. Exit 1 when an optimized cycle has no
 * feasible path (--allow-infeasible: 0). */
#define _GNU_SOURCE
#include "common/clock.h"
#include "common/cli.h"
#include "zk/commands.h"
#include "common/fmt.h"
#include "common/json_io.h"
#include "lcm/lcm_client.h"
#include "lcm/lcm_url.h"
#include "jobs/job.h"
#include "wall/pareto.h"
#include "wall/study_clearance.h"
#include "wall/study_exec.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct zk__cycle_t {
    zk_job_cycle_t info;
    int n_groups;
    double t_base[ZK_MAX_GROUPS], t_opt[ZK_MAX_GROUPS];
    double box[ZK_MAX_GROUPS][2];      /* the optimized request's intervals */
    double crit_base[ZK_NCRIT], crit_opt[ZK_NCRIT];
    double loss_base, loss_opt;
    double travel_base, travel_opt;    /* track distance along the path */
    int infeasible_base, infeasible_opt; /* infeasible_base -1: no baseline path at all */
    int fevals, status;
    double opt_s;
    int n_path_opt, n_path_base;
    double clr_base, clr_opt;          /* least clearance (NaN without obstacles) */
    int clr_link, clr_obstacle;        /* where the optimized path's is (-1: none) */
    double spread;                     /* --obstacles: the track spread of it (NaN: not measured) */
    int n_spread;
    double exec_base, exec_opt;        /* --accel: SPEC 13's executed time (NaN: none) */
} zk__cycle_t;

typedef struct zk__study_t {
    zk_job_t job;                   /* with the options' request settings applied */
    int obstacles;                  /* the cycles' obstacles go with the requests */
    int row_lo, row_hi;
    const char *lcm_url, *write_dir, *out_dir;
    zk__cycle_t *cyc;               /* job.n_cycles */
    int n;                          /* cycles run */
    int quiet;                      /* no per-cycle progress (--pareto has its own) */
    /* the region of the intervals, when the output states it (--workspace
     * given, or the derived region): NULL keeps the GP180's output as it was */
    const char *region;
    /* --obstacles' three runs: measure: a run without obstacles measured
     * against them afterwards; spread: the track spread of each optimized
     * request's least clearance */
    int measure, spread;
    int n_infeasible, n_runs;       /* optimized cycles without a feasible path, over the runs reported */
    zk_request_t req3;
    /* scratch */
    zk_request_t req, req2;
    zk_workspace_t ws;
    zk_response_t resp;
    double (**path_opt)[ZK_NJ], (**path_base)[ZK_NJ]; /* per cycle, n_path points */
    double accel;                   /* --accel K (SPEC 13; 0: not given) */
} zk__study_t;

static double zk__travel(const zk_response_t *r)
{
    double s = 0;
    for (int k = 1; k < r->n_path; k++) s += fabs(r->path[k][0] - r->path[k - 1][0]);
    return s;
}

/* The request of cycle k (1-based) chained on prev (NULL for cycle 1). */
static void zk__request(zk_cli_t *c, const zk__study_t *s, int k, const double *prev, zk_request_t *r)
{
    char msg[ZK_MSG_MAX];
    if (zk_job_request(&s->job, &c->model, k, prev, s->obstacles, r, msg, sizeof msg))
        zk_cli_die(c, "%s", msg);
}

/* Keeps a copy of a path (n points). */
static double (*zk__keep_path(zk_cli_t *c, const zk_response_t *r))[ZK_NJ]
{
    double(*p)[ZK_NJ] = malloc((size_t)(r->n_path > 0 ? r->n_path : 1) * sizeof *p);
    if (!p) zk_cli_die(c, "out of memory");
    memcpy(p, r->path, (size_t)r->n_path * sizeof *p);
    return p;
}

/* The last cycle of rows 1 .. row_hi (cycles are in row order). */
static int zk__last_cycle(const zk_job_t *j, int row_hi)
{
    int last = 0;
    while (last < j->n_cycles && j->cycles[last].row <= row_hi) last++;
    return last;
}

static void zk__progress(int done, int total, double t0)
{
    if (isatty(2)) {
        int w = 40, k = done * w / total;
        fprintf(stderr, "\r  [%.*s%*s] %d/%d cycles %.1f s", k, "########################################", w - k, "",
                done, total, zk_clock_now() - t0);
        if (done == total) fputc('\n', stderr);
    } else if (done % 10 == 0 || done == total) {
        fprintf(stderr, "zk wall: %d/%d cycles, %.1f s\n", done, total, zk_clock_now() - t0);
    }
}

/* The least clearance of r's path at t against the cycle's obstacles
 * (r was run without them: the same path, measured). */
static double zk__measure(zk_cli_t *c, zk__study_t *s, int k, const zk_request_t *r, const double *t, int *link,
                          int *obstacle)
{
    s->req3 = *r;
    s->req3.n_obstacles = zk_job_obstacles_at(&s->job, &c->model, k, s->req3.obstacles, ZK_MAX_OBSTACLES);
    if (s->req3.n_obstacles > ZK_MAX_OBSTACLES) zk_cli_die(c, "cycle %d: more than %d obstacles", k, ZK_MAX_OBSTACLES);
    if (zk_optimize_prepare(&c->model, &s->req3, &s->ws, &s->resp) != ZK_OK)
        zk_cli_die(c, "cycle %d (measured against the obstacles): %s", k, s->resp.message);
    zk_response_at(&s->ws, t, &s->resp);
    if (link) *link = s->resp.clearance_link;
    if (obstacle) *obstacle = s->resp.clearance_obstacle;
    return s->resp.clearance;
}

/* --obstacles' additions after both chains of cycle k (s->req and s->req2
 * still hold its requests). */
static void zk__clearance_extras(zk_cli_t *c, zk__study_t *s, int k, zk__cycle_t *cy)
{
    cy->spread = NAN;
    cy->n_spread = 0;
    if (s->measure) {
        cy->clr_opt = zk__measure(c, s, k, &s->req, cy->t_opt, &cy->clr_link, &cy->clr_obstacle);
        if (cy->infeasible_base >= 0) cy->clr_base = zk__measure(c, s, k, &s->req2, cy->t_base, NULL, NULL);
    }
    if (s->spread) {
        if (zk_optimize_prepare(&c->model, &s->req, &s->ws, &s->resp) != ZK_OK)
            zk_cli_die(c, "cycle %d: %s", k, s->resp.message);
        zk_clr_track_spread(&s->ws, &s->resp, &cy->spread, &cy->n_spread);
    }
}

/* --accel: the executed time of cycle k's path for request r (NaN without). */
static double zk__exec(zk_cli_t *c, const zk__study_t *s, int k, const zk_request_t *r, const double (*path)[ZK_NJ],
                       int n)
{
    char msg[ZK_MSG_MAX];
    double t = NAN;
    if (s->accel > 0 && zk_exec_cycle(&c->model, r, path, n, s->accel, &t, msg, sizeof msg))
        zk_cli_die(c, "--accel: cycle %d: %s", k, msg);
    return t;
}

/* --write-requests: the optimized chain's request of cycle k as
 * DIR/cycle_NN.json. */
static void zk__write_request(zk_cli_t *c, const zk__study_t *s, int k)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cycle_%02d.json", s->write_dir, k);
    char *json = zk_json_request(&s->req);
    if (!json) zk_cli_die(c, "%s: cannot encode the request", path);
    FILE *f = zk_open_or_die(c->name, path);
    fprintf(f, "%s\n", json);
    zk_close_or_die(c->name, f, path);
    free(json);
}

/* Fresh ids for every run (zkd answers a repeated id from its cache,
 * which would be wrong for a sweep's next weight): microseconds * 1024
 * plus the pid, then one id per cycle. */
static int64_t zk__first_id(void)
{
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    return ((int64_t)now.tv_sec * 1000000 + now.tv_nsec / 1000) * 1024 + (getpid() & 1023);
}

/* The paths of an earlier run released: the study starts empty. */
static void zk__reset_paths(zk__study_t *s)
{
    for (int k = 0; k < s->n; k++) {
        free(s->path_opt[k]);
        free(s->path_base[k]);
        s->path_opt[k] = s->path_base[k] = NULL;
    }
    s->n = 0;
}

/* The optimized chain's cycle k (from prev, the previous path's end, NULL
 * for cycle 1), in-process or through zkd (cl non-NULL, id its request
 * id); *prev becomes its path's end. */
static void zk__optimized_cycle(zk_cli_t *c, zk__study_t *s, int k, zk__cycle_t *cy, zk_lcm_client_t *cl,
                                int64_t id, double prev[ZK_NJ])
{
    zk__request(c, s, k, k == 1 ? NULL : prev, &s->req);
    if (s->write_dir) zk__write_request(c, s, k);
    double t1 = zk_clock_now();
    zk_status st;
    if (cl) {
        if (zk_lcm_client_call(cl, &s->req, id, 30.0, 2, &s->resp) != 0)
            zk_cli_die(c, "cycle %d: no answer from zkd at %s", k, s->lcm_url);
        st = s->resp.status < 0 ? (zk_status)s->resp.status : ZK_OK;
    } else {
        st = zk_optimize(&c->model, &s->req, &s->ws, &s->resp);
    }
    cy->opt_s = zk_clock_now() - t1;
    if (st && st != ZK_EINFEASIBLE) zk_cli_die(c, "cycle %d: %s", k, s->resp.message);
    cy->n_groups = s->resp.n_groups;
    memcpy(cy->t_opt, s->resp.solutions, sizeof cy->t_opt);
    memcpy(cy->box, s->resp.intervals, sizeof cy->box);
    memcpy(cy->crit_opt, s->resp.criteria, sizeof cy->crit_opt);
    cy->loss_opt = s->resp.loss;
    cy->infeasible_opt = s->resp.infeasible;
    cy->travel_opt = zk__travel(&s->resp);
    cy->fevals = s->resp.fevals;
    cy->status = s->resp.status;
    cy->n_path_opt = s->resp.n_path;
    cy->clr_opt = s->resp.has_clearance ? s->resp.clearance : NAN;
    cy->clr_link = s->resp.has_clearance ? s->resp.clearance_link : -1;
    cy->clr_obstacle = s->resp.has_clearance ? s->resp.clearance_obstacle : -1;
    s->path_opt[k - 1] = zk__keep_path(c, &s->resp);
    cy->exec_opt = zk__exec(c, s, k, &s->req, (const double(*)[ZK_NJ])s->path_opt[k - 1], cy->n_path_opt);
    memcpy(prev, s->path_opt[k - 1][cy->n_path_opt - 1], ZK_NJ * sizeof *prev);
}

/* The baseline chain's cycle k, the same loss; after a cycle without a
 * feasible baseline path (*broken) the next one starts from its request's
 * own start (the previous depart pose at that track value, its IK nearest
 * q = 0), never from the broken path's end. *prev becomes its path's end;
 * *broken whether it has none usable. */
static void zk__baseline_cycle(zk_cli_t *c, zk__study_t *s, int k, zk__cycle_t *cy, double prev[ZK_NJ],
                               int *broken)
{
    zk__request(c, s, k, k == 1 ? NULL : prev, &s->req2);
    if (*broken) s->req2.has_seed = 0;
    *broken = 0;
    if (zk_optimize_prepare(&c->model, &s->req2, &s->ws, &s->resp) != ZK_OK) {
        zk_job_baseline(&s->job, k, NULL, cy->t_base);
        cy->infeasible_base = -1;
        cy->loss_base = NAN;
        for (int j = 0; j < ZK_NCRIT; j++) cy->crit_base[j] = NAN;
        cy->n_path_base = 0;
        s->path_base[k - 1] = NULL;
        *broken = 1;
        cy->clr_base = NAN;
        cy->exec_base = NAN;
        return;
    }
    zk_job_baseline(&s->job, k, s->ws.box, cy->t_base);
    zk_response_at(&s->ws, cy->t_base, &s->resp);
    memcpy(cy->crit_base, s->resp.criteria, sizeof cy->crit_base);
    cy->loss_base = s->resp.loss;
    cy->infeasible_base = s->resp.infeasible;
    cy->travel_base = zk__travel(&s->resp);
    cy->n_path_base = s->resp.n_path;
    cy->clr_base = s->resp.has_clearance ? s->resp.clearance : NAN;
    s->path_base[k - 1] = zk__keep_path(c, &s->resp);
    cy->exec_base = zk__exec(c, s, k, &s->req2, (const double(*)[ZK_NJ])s->path_base[k - 1], cy->n_path_base);
    memcpy(prev, s->path_base[k - 1][cy->n_path_base - 1], ZK_NJ * sizeof *prev);
    *broken = cy->infeasible_base != 0;
}

/* Runs the study: both chains over cycles 1 .. last (the chain needs every
 * cycle before the row range; only the range is reported). */
static void zk__run(zk_cli_t *c, zk__study_t *s)
{
    double prev_opt[ZK_NJ], prev_base[ZK_NJ];
    int last = zk__last_cycle(&s->job, s->row_hi);
    int base_broken = 0; /* the previous baseline cycle left no usable end */
    zk_lcm_client_t cl;
    if (s->lcm_url && zk_lcm_client_open(&cl, s->lcm_url, NULL, NULL) != 0)
        zk_cli_die(c, "cannot open LCM at '%s'", s->lcm_url);
    double t0 = zk_clock_now();
    int64_t id0 = zk__first_id();
    zk__reset_paths(s);
    for (int k = 1; k <= last; k++) {
        zk__cycle_t *cy = &s->cyc[k - 1];
        cy->info = s->job.cycles[k - 1];
        zk__optimized_cycle(c, s, k, cy, s->lcm_url ? &cl : NULL, id0 + k, prev_opt);
        s->n = k;
        zk__baseline_cycle(c, s, k, cy, prev_base, &base_broken);
        zk__clearance_extras(c, s, k, cy);
        if (!s->quiet) zk__progress(k, last, t0);
    }
    if (s->lcm_url) zk_lcm_client_close(&cl);
}

typedef struct zk__sum_t {
    int n;
    double time_b, time_o, loss_b, loss_o, ct, cr, travel_b, travel_o, opt_s;
    double dmin, dsum;
    int dn, fevals, infeasible, infeasible_base;
    int nf;                   /* cycles with a feasible baseline path (those in the totals) */
    double lim, clr_b, clr_o; /* least limit distance, least clearances (NaN: none) */
    double exec_b, exec_o;    /* --accel: executed times (SPEC 13) */
} zk__sum_t;

/* A cycle without a feasible baseline path is counted and left out of
 * the time and loss totals (baseline and optimized alike, so the change
 * compares the same cycles). dist_from: the rows whose |t - x| is
 * reported (those after the baseline's first following row). */
static void zk__add(zk__sum_t *a, const zk__cycle_t *cy, int dist_from)
{
    a->n++;
    /* the least clearance over every cycle, the infeasible ones too: as it
     * is (negative inside a box, SPEC 10.2); fmin skips a NaN (no path) */
    a->clr_b = a->n == 1 ? cy->clr_base : fmin(a->clr_b, cy->clr_base);
    a->clr_o = a->n == 1 ? cy->clr_opt : fmin(a->clr_o, cy->clr_opt);
    if (cy->infeasible_base) {
        a->infeasible_base++;
        a->infeasible += cy->infeasible_opt > 0;
        return;
    }
    a->time_b += cy->crit_base[ZK_CRIT_TIME];
    a->time_o += cy->crit_opt[ZK_CRIT_TIME];
    a->exec_b += cy->exec_base;
    a->exec_o += cy->exec_opt;
    a->loss_b += cy->loss_base;
    a->loss_o += cy->loss_opt;
    a->ct = fmax(a->ct, cy->crit_opt[ZK_CRIT_COND_T]);
    a->cr = fmax(a->cr, cy->crit_opt[ZK_CRIT_COND_R]);
    a->travel_b += cy->travel_base;
    a->travel_o += cy->travel_opt;
    a->opt_s += cy->opt_s;
    a->fevals += cy->fevals;
    a->infeasible += cy->infeasible_opt > 0;
    /* criteria 4 and 5 are 1 / the least normalized limit distance */
    double lim = 1 / fmax(cy->crit_opt[ZK_CRIT_LIMITS], cy->crit_opt[ZK_CRIT_TRACK]);
    a->lim = ++a->nf == 1 ? lim : fmin(a->lim, lim);
    if (cy->info.row >= dist_from) {
        double d = fabs(cy->t_opt[cy->info.g_lay] - cy->info.place[0]);
        a->dmin = a->dn ? fmin(a->dmin, d) : d;
        a->dsum += d;
        a->dn++;
    }
}

/* A change in per cent, "%+7.1f%%", or "-" where it is no number (an
 * infinite loss, or a row with nothing feasible: 0 / 0), never -nan%. */
static void zk__pct(char *buf, size_t cap, double v)
{
    if (isfinite(v)) snprintf(buf, cap, "%+7.1f%%", v);
    else snprintf(buf, cap, "%8s", "-");
}

/* A length in m, "%.4f" (negative as it is), or "-" where there is none. */
static void zk__len(char *buf, size_t cap, double v)
{
    if (isfinite(v)) snprintf(buf, cap, "%.4f m", v);
    else snprintf(buf, cap, "-");
}

static void zk__row_line(FILE *out, const char *name, const zk__sum_t *a, double accel)
{
    if (!out) return;
    char dist[32] = "     -       -";
    if (a->dn) snprintf(dist, sizeof dist, "%6.3f  %6.3f", a->dmin, a->dsum / a->dn);
    /* a change against an infinite loss (a baseline on a track limit,
     * criterion 5) is no number: "-" */
    char tch[16], lch[16];
    zk__pct(tch, sizeof tch, 100 * (a->time_o - a->time_b) / a->time_b);
    zk__pct(lch, sizeof lch, 100 * (a->loss_o - a->loss_b) / a->loss_b);
    fprintf(out, "%-6s %8.2f %8.2f %s %9.2f %9.2f %s %7.2f %7.2f %s %7.2f %7.2f %6d %7.1f", name,
           a->time_b, a->time_o, tch, a->loss_b, a->loss_o, lch, a->ct, a->cr, dist, a->travel_b,
           a->travel_o, a->fevals, 1e3 * a->opt_s);
    if (accel > 0) zk_exec_row(out, a->exec_b, a->exec_o);
    fputc('\n', out);
}

/* Sums per row and for the wall; prints the table on out (NULL: silent). */
static void zk__summary(const zk__study_t *s, zk__sum_t *tot, FILE *out)
{
    if (out) fprintf(out, "%-6s %8s %8s %8s %9s %9s %8s %7s %7s %6s  %6s %7s %7s %6s %7s", "row", "time_b", "time_o",
           "change", "loss_b", "loss_o", "change", zk_crit_table[ZK_CRIT_COND_T].name, zk_crit_table[ZK_CRIT_COND_R].name, "|t-x|", "mean", "trk_b",
           "trk_o", "fevals", "opt_ms");
    if (out && s->accel > 0) zk_exec_header(out);
    if (out) fputc('\n', out);
    memset(tot, 0, sizeof *tot);
    int dist_from = s->job.follow_from_row + 1;
    for (int row = s->row_lo; row <= s->row_hi; row++) {
        zk__sum_t a;
        memset(&a, 0, sizeof a);
        for (int k = 0; k < s->n; k++)
            if (s->cyc[k].info.row == row) {
                zk__add(&a, &s->cyc[k], dist_from);
                zk__add(tot, &s->cyc[k], dist_from);
            }
        if (!a.n) continue; /* every pair of the row at an opening */
        char name[16];
        snprintf(name, sizeof name, "%d", row);
        zk__row_line(out, name, &a, s->accel);
    }
    zk__row_line(out, "wall", tot, s->accel);
    if (out && tot->infeasible) fprintf(out, "(%d cycles without a feasible optimized path)\n", tot->infeasible);
    if (out && tot->infeasible_base)
        fprintf(out, "(%d cycles without a feasible baseline path: left out of the time and loss totals)\n",
                tot->infeasible_base);
    if (out && s->region) fprintf(out, "workspace: %s (SPEC %s)\n", s->region,
                                  strcmp(s->region, "thesis") ? "12.4, derived from the model" : "4, the circles");
}

/* A JSON number as %.17g, or null where the double is not finite (an
 * infinite criterion: a path on a track limit, SPEC 3). */
static void zk__jnum(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.17g", v);
    else fputs("null", f);
}

/* `, "key": v` */
static void zk__jkey(FILE *f, const char *key, double v)
{
    fprintf(f, ", \"%s\": ", key);
    zk__jnum(f, v);
}

/* `, "PRE<criterion j's name>POST": v` */
static void zk__jcrit(FILE *f, const char *pre, int j, const char *post, double v)
{
    fprintf(f, ", \"%s%s%s\": ", pre, zk_crit_table[j].name, post);
    zk__jnum(f, v);
}

static void zk__jlist(FILE *f, const double *v, int n)
{
    for (int g = 0; g < n; g++) {
        if (g) fputs(", ", f);
        zk__jnum(f, v[g]);
    }
}

/* The rows whose |t - x| the summary counts: after follow_from_row, within
 * the rows studied (section 8: 6 .. 10). 0 when there is none. */
static int zk__dist_rows(const zk__study_t *s, int *from, int *to)
{
    *from = s->job.follow_from_row + 1 > s->row_lo ? s->job.follow_from_row + 1 : s->row_lo;
    *to = s->row_hi;
    return *from <= *to;
}

/* `distance_rows_F_L_min` and `_mean`, named from the rows they cover
 * (section 8's distance_rows_6_10_*); distance_rows_none_* null when no
 * studied row comes after follow_from_row. */
static void zk__jdist(FILE *f, const zk__study_t *s, const zk__sum_t *tot)
{
    int from, to;
    char k[2][64];
    if (zk__dist_rows(s, &from, &to)) {
        snprintf(k[0], sizeof k[0], "distance_rows_%d_%d_min", from, to);
        snprintf(k[1], sizeof k[1], "distance_rows_%d_%d_mean", from, to);
        zk__jkey(f, k[0], tot->dmin);
        zk__jkey(f, k[1], tot->dn ? tot->dsum / tot->dn : 0);
    } else {
        zk__jkey(f, "distance_rows_none_min", NAN);
        zk__jkey(f, "distance_rows_none_mean", NAN);
    }
}

/* The members "cycles" and "total" of the study's JSON object. */
static void zk__json_body(FILE *f, const zk__study_t *s, const zk__sum_t *tot)
{
    if (s->region) fprintf(f, "\"workspace\": \"%s\", ", s->region);
    fprintf(f, "\"cycles\": [");
    int first = 1;
    for (int k = 0; k < s->n; k++) {
        const zk__cycle_t *cy = &s->cyc[k];
        if (cy->info.row < s->row_lo) continue;
        fprintf(f, "%s\n {\"cycle\": %d, \"row\": %d", first ? "" : ",", cy->info.cycle, cy->info.row);
        zk__jkey(f, "place_x", cy->info.place[0]);
        first = 0;
        fprintf(f, ", \"t_baseline\": [");
        zk__jlist(f, cy->t_base, cy->n_groups);
        fprintf(f, "], \"t_optimized\": [");
        zk__jlist(f, cy->t_opt, cy->n_groups);
        fprintf(f, "], \"intervals\": [");
        for (int g = 0; g < cy->n_groups; g++) {
            fprintf(f, "%s[", g ? ", " : "");
            zk__jlist(f, cy->box[g], 2);
            fputc(']', f);
        }
        fprintf(f, "]");
        /* only where it happens: section 8's JSON stays as it was */
        if (cy->infeasible_base) fprintf(f, ", \"infeasible_baseline\": %d", cy->infeasible_base);
        fprintf(f, ", \"infeasible\": %d", cy->infeasible_opt);
        zk__jkey(f, "loss_baseline", cy->loss_base);
        zk__jkey(f, "loss_optimized", cy->loss_opt);
        zk__jcrit(f, "", ZK_CRIT_TIME, "_baseline", cy->crit_base[ZK_CRIT_TIME]);
        zk__jcrit(f, "", ZK_CRIT_TIME, "_optimized", cy->crit_opt[ZK_CRIT_TIME]);
        if (s->accel > 0) zk_exec_json_cycle(f, cy->exec_base, cy->exec_opt);
        fprintf(f, ", \"fevals\": %d, \"status\": \"%s\"}", cy->fevals, zk_result_name(cy->status));
    }
    fprintf(f, "],\n \"total\": {\"%s_baseline\": ", zk_crit_table[ZK_CRIT_TIME].name);
    zk__jnum(f, tot->time_b);
    zk__jcrit(f, "", ZK_CRIT_TIME, "_optimized", tot->time_o);
    if (s->accel > 0) zk_exec_json_total(f, s->accel, tot->exec_b, tot->exec_o);
    zk__jkey(f, "loss_baseline", tot->loss_b);
    zk__jkey(f, "loss_optimized", tot->loss_o);
    zk__jcrit(f, "worst_", ZK_CRIT_COND_T, "", tot->ct);
    zk__jcrit(f, "worst_", ZK_CRIT_COND_R, "", tot->cr);
    zk__jdist(f, s, tot);
    zk__jkey(f, "track_travel_baseline", tot->travel_b);
    zk__jkey(f, "track_travel_optimized", tot->travel_o);
    fprintf(f, ", \"fevals\": %d", tot->fevals);
    zk__jkey(f, "optimizer_s", tot->opt_s);
    if (tot->infeasible_base) fprintf(f, ", \"infeasible_baseline_cycles\": %d", tot->infeasible_base);
    fputc('}', f);
}

static void zk__write_json(zk_cli_t *c, const zk__study_t *s, const zk__sum_t *tot, const char *path)
{
    FILE *f = zk_open_or_die(c->name, path);
    fputc('{', f);
    zk__json_body(f, s, tot);
    fprintf(f, "}\n");
    zk_close_or_die(c->name, f, f == stdout ? "stdout" : path);
}

/* ",time,cond_t,cond_r,limits,track": the CSV columns of the criteria
 * every request has (the table's first ZK_NCRIT_BASE). */
static void zk__crit_names(FILE *f)
{
    for (int j = 0; j < ZK_NCRIT_BASE; j++) fprintf(f, ",%s", zk_crit_table[j].name);
}

static void zk__write_csv(zk_cli_t *c, const zk__study_t *s)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cycles.csv", s->out_dir);
    FILE *f = zk_open_or_die(c->name, path);
    fprintf(f, "cycle,row,col,place_x,group,kind,t");
    zk__crit_names(f); /* the criteria without obstacles */
    fprintf(f, ",loss,fevals,opt_ms\n");
    for (int k = 0; k < s->n; k++) {
        const zk__cycle_t *cy = &s->cyc[k];
        static const char *gname[] = {"pick", "extra", "foam", "lay"};
        for (int g = 0; g < cy->n_groups; g++) {
            int kind = g == cy->info.g_pick ? 0 : g < cy->info.g_foam ? 1 : g == cy->info.g_foam ? 2 : 3;
            for (int b = 0; b < 2; b++) {
                const double *cr = b ? cy->crit_opt : cy->crit_base;
                fprintf(f, "%d,%d,%d,%.6f,%s,%s,%.6f", cy->info.cycle, cy->info.row, cy->info.pair,
                        cy->info.place[0], gname[kind], b ? "optimized" : "baseline", b ? cy->t_opt[g] : cy->t_base[g]);
                for (int j = 0; j < ZK_NCRIT_BASE; j++) fprintf(f, ",%.6f", cr[j]);
                fprintf(f, ",%.6f,%d,%.3f\n", b ? cy->loss_opt : cy->loss_base, b ? cy->fevals : 0,
                        b ? 1e3 * cy->opt_s : 0.0);
            }
        }
    }
    zk_close_or_die(c->name, f, path);
    snprintf(path, sizeof path, "%s/path.csv", s->out_dir);
    f = zk_open_or_die(c->name, path);
    fprintf(f, "cycle,kind,point,q0,q1,q2,q3,q4,q5,q6\n");
    for (int k = 0; k < s->n; k++)
        for (int b = 0; b < 2; b++) {
            int n = b ? s->cyc[k].n_path_opt : s->cyc[k].n_path_base;
            for (int p = 0; p < n; p++) {
                const double *q = b ? s->path_opt[k][p] : s->path_base[k][p]; /* n is 0 without a path */
                fprintf(f, "%d,%s,%d,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", k + 1,
                        b ? "optimized" : "baseline", p, q[0], q[1], q[2], q[3], q[4], q[5], q[6]);
            }
        }
    zk_close_or_die(c->name, f, path);
}

/* study.csv (key,value): what the plots (wall-plots.sh) take from the
 * job and the options rather than from the data: the rows studied, the
 * follow-from row, the budget, the --slice and --progress cycles (0: none). */
static void zk__write_study(zk_cli_t *c, const zk__study_t *s, int slice_c, int prog_c)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/study.csv", s->out_dir);
    FILE *f = zk_open_or_die(c->name, path);
    int from, to, any = zk__dist_rows(s, &from, &to);
    fprintf(f, "key,value\ncycles,%d\nrow_first,%d\nrow_last,%d\nfollow_from_row,%d\n",
            zk__last_cycle(&s->job, s->row_hi), s->row_lo, s->row_hi, s->job.follow_from_row);
    fprintf(f, "distance_row_first,%d\ndistance_row_last,%d\nmax_feval,%d\n", any ? from : 0, any ? to : 0,
            s->job.max_feval);
    fprintf(f, "slice_cycle,%d\nprogress_cycle,%d\n", slice_c, prog_c);
    zk_close_or_die(c->name, f, path);
}

/* The request of cycle k on the optimized chain (rebuilt from the run). */
static void zk__cycle_request(zk_cli_t *c, zk__study_t *s, int k)
{
    if (k > s->n) zk_cli_die(c, "cycle %d is beyond the cycles run (1 .. %d; see --rows)", k, s->n);
    zk__request(c, s, k, k == 1 ? NULL : s->path_opt[k - 2][s->cyc[k - 2].n_path_opt - 1], &s->req);
    if (zk_optimize_prepare(&c->model, &s->req, &s->ws, &s->resp) != ZK_OK)
        zk_cli_die(c, "cycle %d: %s", k, s->resp.message);
}

/* slice.csv: the loss over two groups' track values (the others at the
 * optimum), the picture of the source's figures 7.1-7.4. */
static void zk__slice(zk_cli_t *c, zk__study_t *s, int k, int g1, int g2, double step)
{
    zk__cycle_request(c, s, k);
    int G = s->req.n_groups;
    if (g1 < 0 || g2 < 0 || g1 >= G || g2 >= G || g1 == g2)
        zk_cli_die(c, "--slice: cycle %d has groups 0 .. %d; want two different ones", k, G - 1);
    char path[1024];
    snprintf(path, sizeof path, "%s/slice.csv", s->out_dir);
    FILE *f = zk_open_or_die(c->name, path);
    fprintf(f, "t%d,t%d,loss\n", g1, g2);
    double t[ZK_MAX_GROUPS], crit[ZK_NCRIT];
    memcpy(t, s->cyc[k - 1].t_opt, sizeof t);
    const zk_interval_t *b = s->ws.box;
    for (double a = b[g1].lo; a <= b[g1].hi + 1e-12; a += step) {
        for (double d = b[g2].lo; d <= b[g2].hi + 1e-12; d += step) {
            t[g1] = a;
            t[g2] = d;
            double l = zk_loss_at(&s->ws, t, crit, NULL);
            fprintf(f, "%.6f,%.6f,%.6f\n", a, d, l >= ZK_INFEASIBLE_LOSS ? NAN : l);
        }
        fputc('\n', f); /* gnuplot's grid blocks */
    }
    zk_close_or_die(c->name, f, path);
    snprintf(path, sizeof path, "%s/slice_best.csv", s->out_dir);
    f = zk_open_or_die(c->name, path);
    fprintf(f, "t%d,t%d\n%.6f,%.6f\n", g1, g2, s->cyc[k - 1].t_opt[g1], s->cyc[k - 1].t_opt[g2]);
    zk_close_or_die(c->name, f, path);
}

typedef struct zk__trace_t {
    FILE *f;
    zk_workspace_t *ws;
    int G;
} zk__trace_t;

static int zk__trace(void *ctx, int k, const double *t, double f)
{
    zk__trace_t *tr = ctx;
    double crit[ZK_NCRIT];
    zk_criteria_reduce(tr->ws->parts, tr->G, crit); /* of this evaluation */
    fprintf(tr->f, "%d", k);
    for (int g = 0; g < tr->G; g++) fprintf(tr->f, ",%.6f", t[g]);
    fprintf(tr->f, ",%.6f", f >= ZK_INFEASIBLE_LOSS ? NAN : f);
    for (int j = 0; j < ZK_NCRIT_BASE; j++) fprintf(tr->f, ",%.6f", crit[j]);
    fputc('\n', tr->f);
    return 0;
}

/* progress.csv: track values, loss and criteria against the evaluation
 * count for one cycle (the source's figures 7.7-7.17). */
static void zk__progress_csv(zk_cli_t *c, zk__study_t *s, int k)
{
    zk__cycle_request(c, s, k);
    char path[1024];
    snprintf(path, sizeof path, "%s/progress.csv", s->out_dir);
    zk__trace_t tr = {zk_open_or_die(c->name, path), &s->ws, s->req.n_groups};
    fprintf(tr.f, "feval");
    for (int g = 0; g < tr.G; g++) fprintf(tr.f, ",t%d", g);
    fprintf(tr.f, ",loss");
    zk__crit_names(tr.f);
    fputc('\n', tr.f);
    zk_optimize_hooks_t hooks = {.progress = zk__trace, .progress_ctx = &tr};
    zk_optimize_with(&c->model, &s->req, &s->ws, &hooks, &s->resp);
    zk_close_or_die(c->name, tr.f, path);
}

/* Exactly n integers in [lo, hi] separated by sep ("3-7", "37,0,2"), each
 * strict (zk_opt_parse_ll). Returns 0 on success. */
static int zk__ints(const char *v, char sep, int n, long long lo, long long hi, int *out)
{
    for (int k = 0; k < n; k++) {
        const char *e = k + 1 < n ? strchr(v, sep) : v + strlen(v);
        char tok[24];
        long long x;
        if (!e || e - v >= (long)sizeof tok) return -1;
        memcpy(tok, v, (size_t)(e - v));
        tok[e - v] = '\0';
        if (zk_opt_parse_ll(tok, lo, hi, &x)) return -1;
        out[k] = (int)x;
        v = e + 1;
    }
    return 0;
}

/* Releases the study. */
static void zk__study_free(zk__study_t *s)
{
    for (int k = 0; k < s->n; k++) {
        free(s->path_opt[k]);
        free(s->path_base[k]);
    }
    free(s->path_opt);
    free(s->path_base);
    free(s->cyc);
    zk_job_free(&s->job);
    free(s);
}

/* --obstacles: the three runs of the clearance study (SPEC 10.4), their
 * tables in the order a, b, c, and the report of study_clearance.c. Run b
 * (the job's weights with the obstacles) goes last, so --out's CSVs,
 * --write-requests, --slice and --progress are of it. */
static void zk__clearance_study(zk_cli_t *c, zk__study_t *s, const char *json)
{
    static const char *const name[ZK_CLR_RUNS] = {"a", "b", "c"};
    static const char *const title[ZK_CLR_RUNS] = {
        "run a: without obstacles (today's numbers; its paths measured against the obstacles afterwards)",
        "run b: with obstacles, criterion 6 weighted",
        "run c: with obstacles, criterion 6 weighted 0 (clearance only as the hard constraint)"};
    static const int order[ZK_CLR_RUNS] = {0, 2, 1};
    zk_job_t *J = &s->job;
    for (int j = J->n_weights; j < ZK_NCRIT; j++) J->weights[j] = 1; /* the defaults of the missing ones */
    J->n_weights = ZK_NCRIT;
    double w6 = J->weights[ZK_CRIT_CLEARANCE];
    zk_clr_study_t cs = {.n = zk__last_cycle(J, s->row_hi), .row_lo = s->row_lo, .row_hi = s->row_hi};
    const char *write_dir = s->write_dir;
    char *table[ZK_CLR_RUNS] = {NULL, NULL, NULL};
    size_t tlen[ZK_CLR_RUNS];
    FILE *jf = json ? zk_open_or_die(c->name, json) : NULL;
    if (jf) fprintf(jf, "{\"runs\": {");
    for (int i = 0; i < ZK_CLR_RUNS; i++) {
        int r = order[i];
        cs.run[r] = calloc((size_t)(cs.n > 0 ? cs.n : 1), sizeof *cs.run[r]);
        FILE *t = open_memstream(&table[r], &tlen[r]);
        if (!cs.run[r] || !t) zk_cli_die(c, "out of memory");
        s->obstacles = r > 0;
        s->measure = r == 0;
        s->spread = r == 1;
        J->weights[ZK_CRIT_CLEARANCE] = r == 2 ? 0 : w6;
        s->write_dir = r == 1 ? write_dir : NULL;
        zk__run(c, s);
        fprintf(t, "%s== %s", r ? "\n" : "", title[r]);
        if (r == 1) fprintf(t, " %g", w6);
        fputc('\n', t);
        zk__sum_t tot;
        zk__summary(s, &tot, t);
        s->n_infeasible += tot.infeasible, s->n_runs++;
        fclose(t);
        if (jf) {
            fprintf(jf, "%s\"%s\": {", i ? ",\n" : "", name[r]);
            zk__json_body(jf, s, &tot);
            fputc('}', jf);
        }
        for (int k = 0; k < cs.n; k++) {
            const zk__cycle_t *cy = &s->cyc[k];
            cs.run[r][k] = (zk_clr_cycle_t){cy->info.cycle, cy->info.row, cy->crit_base[ZK_CRIT_TIME],
                                            cy->crit_opt[ZK_CRIT_TIME], cy->loss_base, cy->loss_opt, cy->clr_base,
                                            cy->clr_opt, cy->clr_link, cy->clr_obstacle, cy->infeasible_base,
                                            cy->infeasible_opt, cy->spread, cy->n_spread};
        }
    }
    s->measure = s->spread = 0;
    s->write_dir = write_dir;
    for (int r = 0; r < ZK_CLR_RUNS; r++) {
        fwrite(table[r], 1, tlen[r], stdout);
        free(table[r]);
    }
    zk_clr_report(stdout, &cs);
    if (jf) {
        fprintf(jf, "},\n ");
        zk_clr_json(jf, &cs);
        fprintf(jf, "}\n");
        zk_close_or_die(c->name, jf, jf == stdout ? "stdout" : json);
    }
    if (s->out_dir) {
        char path[1024];
        snprintf(path, sizeof path, "%s/clearance.csv", s->out_dir);
        FILE *f = zk_open_or_die(c->name, path);
        zk_clr_csv(f, &cs);
        zk_close_or_die(c->name, f, path);
        zk__write_csv(c, s);
    }
    for (int r = 0; r < ZK_CLR_RUNS; r++) free(cs.run[r]);
}

/* Which option set each request field the library checks (NULL: the
 * job's key), by zk_setting_field. */
typedef struct zk__setting_src_t {
    const char *opt[ZK_SETTING_NFIELDS];
    const char *job; /* the job's name for its own keys */
    int one_weight;  /* opt[ZK_SETTING_WEIGHTS] sets the first weight only */
} zk__setting_src_t;

/* The runs' request settings checked once by the library's rule
 * (zk_request_check_settings_at), before any cycle: weights as the runs
 * send them (with_obstacles: the sixth counts). A failure is one line
 * naming the option that set the field ("--weights: all zero",
 * "--weights: w1: 10000000 outside [0, 1e+06]"), else the job's key. */
static void zk__check_settings(zk_cli_t *c, const zk_job_t *J, int with_obstacles, const zk__setting_src_t *src,
                               const char *what)
{
    char msg[ZK_MSG_MAX];
    zk_setting_fault_t f;
    if (!zk_job_check_settings(J, &c->model, with_obstacles, &f, msg, sizeof msg)) return;
    const char *opt = f.field != ZK_SETTING_NONE ? src->opt[f.field] : NULL;
    if (!opt) zk_cli_die(c, "%s: request.%s%s", src->job, msg, what);
    if (f.field == ZK_SETTING_WEIGHTS && f.index >= 0 && !src->one_weight) /* entry k: the option's wK+1 */
        zk_cli_die(c, "%s: w%d: %s%s", opt, f.index + 1, msg + f.rule, what);
    zk_cli_die(c, "%s: %s%s", opt, msg + f.rule, what);
}

/* --pareto: one study per weight vector of the grid (tools/wall/pareto.c). */
typedef struct zk__pareto_ctx_t {
    zk_cli_t *c;
    zk__study_t *s;
} zk__pareto_ctx_t;

static int zk__pareto_run(void *ctx, const double coef[ZK_NCRIT], double obj[ZK_PARETO_OBJ])
{
    zk__pareto_ctx_t *p = ctx;
    for (int j = 0; j < ZK_NCRIT; j++) p->s->job.weights[j] = coef[j];
    p->s->job.n_weights = ZK_NCRIT;
    zk__run(p->c, p->s);
    zk__sum_t tot;
    zk__summary(p->s, &tot, NULL);
    p->s->n_infeasible += tot.infeasible, p->s->n_runs++;
    obj[ZK_PARETO_OBJ_TIME] = tot.time_o;
    obj[ZK_PARETO_OBJ_COND_T] = tot.ct;
    obj[ZK_PARETO_OBJ_COND_R] = tot.cr;
    obj[ZK_PARETO_OBJ_LIMITS] = tot.lim;
    obj[ZK_PARETO_OBJ_CLEARANCE] = tot.clr_o;
    return tot.infeasible;
}

static void zk__pareto(zk_cli_t *c, zk__study_t *s, const zk_pareto_grid_t *g, int obstacles)
{
    char err[200];
    FILE *csv = NULL;
    char path[1024];
    if (s->out_dir) {
        snprintf(path, sizeof path, "%s/pareto.csv", s->out_dir);
        csv = zk_open_or_die(c->name, path);
    }
    s->quiet = 1;
    zk__pareto_ctx_t p = {c, s};
    if (zk_pareto_study(g, obstacles, zk__last_cycle(&s->job, s->row_hi), s->job.max_feval, zk__pareto_run, &p,
                        stdout, csv, err, sizeof err))
        zk_cli_die(c, "--pareto: %s", err);
    if (csv) zk_close_or_die(c->name, csv, path);
}

/* zk wall's options (the ones the study itself takes are in zk__study_t). */
typedef struct zk__wall_opt_t {
    double weights[ZK_JOB_MAX_WEIGHTS], bounds[2], sweep[16], step;
    int nweights, max_feval, interp, seen_feval, seen_interp, nbounds, nsweep, prog_c, pareto, obstacles;
    int allow_base, allow_infeasible; /* --allow-infeasible-baseline (old: --allow-collisions) */
    const char *job, *rows, *json, *slice, *grid, *workspace;
    char slice_buf[64];
} zk__wall_opt_t;

/* --workspace thesis|derived over the model's choice (SPEC 12.4). */
static void zk__apply_workspace(zk_cli_t *c, zk__study_t *s, const char *w)
{
    if (w) {
        zk_region r = strcmp(w, "thesis") == 0 ? ZK_WORKSPACE_THESIS
                      : strcmp(w, "derived") == 0 ? ZK_WORKSPACE_DERIVED : ZK_WORKSPACE_AUTO;
        if (r == ZK_WORKSPACE_AUTO) zk_cli_die(c, "--workspace: '%s' must be thesis or derived", w);
        if (s->lcm_url)
            zk_cli_die(c, "--workspace does not go with --lcm-url (zkd uses its model file's workspace key)");
        c->model.workspace = r;
        char msg[ZK_MSG_MAX];
        if (zk_model_validate(&c->model, msg, sizeof msg)) zk_cli_die(c, "--workspace: %s", msg);
    }
    int derived = c->model.prep.workspace == ZK_WORKSPACE_DERIVED;
    s->region = w || derived ? (derived ? "derived" : "thesis") : NULL;
}

/* The options over the job's request settings. */
static void zk__apply_options(zk__study_t *s, const zk__wall_opt_t *o)
{
    zk_job_t *J = &s->job;
    if (o->nweights) {
        memcpy(J->weights, o->weights, sizeof o->weights);
        J->n_weights = o->nweights;
    }
    if (o->seen_feval) J->max_feval = o->max_feval;
    if (o->seen_interp) J->interpolation_points = o->interp;
    if (o->nbounds) {
        J->bounds[0] = o->bounds[0];
        J->bounds[1] = o->bounds[1];
    }
    s->obstacles = o->obstacles || J->obstacles;
    J->obstacles = s->obstacles; /* the check below counts the obstacles the runs send */
}

/* The options as options: once, before the job check and any cycle, as
 * each run sends them (--pareto: the grid into *pgrid, its vectors
 * replacing the weights; --sweep-time-weight: its values the first). */
static void zk__check_options(zk_cli_t *c, zk__study_t *s, const zk__wall_opt_t *o, zk_pareto_grid_t *pgrid)
{
    char umsg[600];
    if (s->lcm_url && zk_lcm_url_option(s->lcm_url, NULL, NULL, umsg, sizeof umsg) != 0) zk_cli_die(c, "%s", umsg);
    zk_job_t *J = &s->job;
    zk__setting_src_t src = {.opt = {[ZK_SETTING_WEIGHTS] = o->nweights ? "--weights" : NULL,
                                     [ZK_SETTING_MAX_FEVAL] = o->seen_feval ? "--max-feval" : NULL,
                                     [ZK_SETTING_INTERP] = o->seen_interp ? "--interp" : NULL,
                                     [ZK_SETTING_BOUNDS] = o->nbounds ? "--bounds" : NULL},
                             .job = o->job ? o->job : "the section-8 job"};
    if (o->pareto) {
        char err[200];
        const char *grid = o->grid ? o->grid : ZK_PARETO_DEFAULT_GRID;
        if (zk_pareto_grid_parse(grid, pgrid, err, sizeof err)) zk_cli_die(c, "--pareto: '%s': %s", grid, err);
        zk_job_t one = *J;
        for (int k = 0; k < ZK_JOB_MAX_WEIGHTS; k++) one.weights[k] = 1;
        zk__check_settings(c, &one, s->obstacles, &src, "");
        memcpy(J->weights, one.weights, sizeof J->weights); /* for the job check: each run sets its own */
    } else if (o->nsweep) {
        /* the others first, then each value with them */
        zk_job_t one = *J;
        one.weights[0] = 1;
        zk__check_settings(c, &one, s->obstacles, &src, "");
        src.opt[ZK_SETTING_WEIGHTS] = "--sweep-time-weight";
        src.one_weight = 1;
        for (int i = 0; i < o->nsweep; i++) {
            one.weights[0] = o->sweep[i];
            zk__check_settings(c, &one, s->obstacles, &src, "");
        }
        J->weights[0] = o->sweep[0]; /* for the job check: each run sets its own */
    } else if (o->obstacles) {
        /* run a without obstacles, b with, c with the sixth weight 0 */
        zk__check_settings(c, J, 0, &src, " (run a, without obstacles)");
        zk__check_settings(c, J, 1, &src, "");
    } else {
        zk__check_settings(c, J, s->obstacles, &src, "");
    }
}

/* --rows into s->row_lo .. row_hi, --slice into sl, and the cycles
 * --slice and --progress name within those run. */
static void zk__check_cycles(zk_cli_t *c, zk__study_t *s, const zk__wall_opt_t *o, int sl[3])
{
    const zk_job_t *J = &s->job;
    s->row_lo = 1;
    s->row_hi = J->rows;
    if (o->rows) {
        int ab[2];
        if (zk__ints(o->rows, '-', 2, 1, J->rows, ab) || ab[0] > ab[1])
            zk_cli_die(c, "--rows: '%s': want A-B within 1-%d", o->rows, J->rows);
        s->row_lo = ab[0];
        s->row_hi = ab[1];
    }
    if (o->slice) {
        if (zk__ints(o->slice, ',', 3, 0, 1000, sl) || sl[0] < 1 || sl[0] > J->n_cycles)
            zk_cli_die(c, "--slice: '%s': want CYCLE G1 G2 (cycle 1 .. %d, groups from 0)", o->slice, J->n_cycles);
        if (!s->out_dir) zk_cli_die(c, "--slice needs --out DIR");
    }
    if (o->prog_c > J->n_cycles)
        zk_cli_die(c, "--progress: cycle %d: the job has cycles 1 .. %d", o->prog_c, J->n_cycles);
    if (o->prog_c && !s->out_dir) zk_cli_die(c, "--progress needs --out DIR");
    int last = zk__last_cycle(J, s->row_hi);
    if (sl[0] > last || o->prog_c > last)
        zk_cli_die(c, "cycle %d is beyond the cycles run (1 .. %d; see --rows)", sl[0] > last ? sl[0] : o->prog_c,
                   last);
}

/* The job check (SPEC 11.3: reach; 11.4: the layout, the obstacles fit a
 * request; 11.5: every baseline cycle has a feasible path; its lines on
 * stderr), as zk job check refuses: exit 2 naming what failed. */
static void zk__job_check(zk_cli_t *c, zk__study_t *s, const char *name, int allow_base)
{
    const zk_job_t *J = &s->job;
    zk_job_check_sum_t sum;
    char what[400];
    if (zk_job_check_sum(J, &c->model, stderr, &sum)) {
        zk_job_check_what(&sum, what, sizeof what);
        zk__study_free(s); /* the refusals are the usual exit: nothing left for valgrind to find */
        zk_cli_die(c, "%s: %s (listed above; see zk job check)", name, what);
    }
    zk_job_base_sum_t bs;
    int n = zk_job_check_baseline(J, &c->model, allow_base ? NULL : stderr, &bs), cycles = J->n_cycles;
    if (n < 0 || (n && !allow_base)) zk__study_free(s);
    if (n < 0) zk_cli_die(c, "out of memory");
    if (n && !allow_base)
        zk_cli_die(c, "%s: %d of %d baseline cycles without a feasible path (listed above; see zk job check; "
                      "--allow-infeasible-baseline runs it)", name, n, cycles);
    if (n) fprintf(stderr, "zk wall: %s: %d of %d baseline cycles without a feasible path "
                   "(--allow-infeasible-baseline)\n", name, n, J->n_cycles);
}

/* As zk optimize: an optimized cycle without a feasible path in a run
 * reported is exit 1, said once (allow: 0). */
static int zk__exit_status(const zk__study_t *s, int allow)
{
    int n = s->n_infeasible;
    if (!n || allow) return 0;
    char over[40] = "";
    if (s->n_runs > 1) snprintf(over, sizeof over, ", in sum over the %d runs", s->n_runs);
    fprintf(stderr, "zk wall: %d optimized cycle%s without a feasible path%s (see the table; --allow-infeasible "
                    "accepts them)\n", n, n == 1 ? "" : "s", over);
    return 1;
}

/* --sweep-time-weight: one study per time weight, a table of the totals. */
static void zk__sweep(zk_cli_t *c, zk__study_t *s, const zk__wall_opt_t *o)
{
    zk__sum_t tot;
    printf("%-8s %9s %9s %8s %8s %8s %10s\n", "w_time", "time_b", "time_o", "change", zk_crit_table[ZK_CRIT_COND_T].name, zk_crit_table[ZK_CRIT_COND_R].name,
           "loss_o");
    for (int i = 0; i < o->nsweep; i++) {
        s->job.weights[0] = o->sweep[i];
        zk__run(c, s);
        zk__summary(s, &tot, NULL);
        s->n_infeasible += tot.infeasible, s->n_runs++;
        char ch[16];
        zk__pct(ch, sizeof ch, 100 * (tot.time_o - tot.time_b) / tot.time_b);
        printf("%-8g %9.2f %9.2f %s %8.2f %8.2f %10.2f\n", o->sweep[i], tot.time_b, tot.time_o, ch, tot.ct, tot.cr,
               tot.loss_o);
    }
}

/* The per-cycle results of the job's cycles, and the output directories. */
static void zk__study_alloc(zk_cli_t *c, zk__study_t *s)
{
    size_t n = (size_t)s->job.n_cycles;
    s->cyc = calloc(n, sizeof *s->cyc);
    s->path_opt = calloc(n, sizeof *s->path_opt);
    s->path_base = calloc(n, sizeof *s->path_base);
    if (!s->cyc || !s->path_opt || !s->path_base) zk_cli_die(c, "out of memory");
    if (s->write_dir && mkdir(s->write_dir, 0777) && errno != EEXIST)
        zk_cli_die(c, "%s: %s", s->write_dir, strerror(errno));
    if (s->out_dir && mkdir(s->out_dir, 0777) && errno != EEXIST)
        zk_cli_die(c, "%s: %s", s->out_dir, strerror(errno));
}

#define ZK__STR2(x) #x
#define ZK__STR(x) ZK__STR2(x) /* "5" from ZK_NCRIT_BASE */

/* zk wall's command line into s and o: the options, --slice's spaced
 * form and --pareto's positional grid. */
static void zk__wall_parse(zk_cli_t *c, int argc, char **argv, zk__study_t *s, zk__wall_opt_t *o)
{
    *o = (zk__wall_opt_t){.step = 0.05};
    for (int j = 0; j < ZK_JOB_MAX_WEIGHTS; j++) o->weights[j] = 1; /* --weights' missing ones */
    const zk_opt_t opts[] = {
        ZK_O_STR("--job", &o->job, "FILE", "the job file (SPEC 11); default the shipped section-8 job"),
        ZK_O_FLAG("--obstacles", &o->obstacles, "the cell's obstacles (SPEC 10.4, 11.2): three runs (a: none, b: with "
                  "criterion 6, c: it weighted 0) and the clearance report; with --pareto: the grid with them"),
        ZK_O_STR("--lcm-url", &s->lcm_url, "URL", "run the optimizer in a zkd at URL (default: in-process)",
                 .alias = "--lcm"),
        ZK_O_LIST("--weights", o->weights, "w1,..,w" ZK__STR(ZK_NCRIT_BASE) "[,w" ZK__STR(ZK_NCRIT) "]",
                  "the criteria coefficients (SPEC 5, 10.3); default the job's",
                  0, 0, ZK_NCRIT_BASE, ZK_JOB_MAX_WEIGHTS, .count = &o->nweights),
        ZK_O_INT("--max-feval", &o->max_feval, "N", "the optimizer's budget per cycle; default the job's (50)", 1,
                 ZK_MAX_FEVAL, .seen = &o->seen_feval),
        ZK_O_INT("--interp", &o->interp, "N", "interpolation points per segment; default the job's (5)", 0,
                 ZK_MAX_INTERP, .seen = &o->seen_interp),
        ZK_O_LIST("--bounds", o->bounds, "lo,hi", "the track bounds; default the job's (-1,1)", 0, 0, 2, 2,
                  .count = &o->nbounds),
        ZK_O_STR("--rows", &o->rows, "A-B", "report rows A .. B of the job's (the chain runs from 1); default all"),
        ZK_O_STR("--json", &o->json, "FILE", "the per-cycle results and the totals as JSON (- for stdout)"),
        ZK_O_STR("--out", &s->out_dir, "DIR", "cycles.csv and path.csv (and the --slice, --progress files) in DIR"),
        ZK_O_STR("--write-requests", &s->write_dir, "DIR", "each cycle's request as DIR/cycle_NN.json"),
        ZK_O_LIST("--sweep-time-weight", o->sweep, "w,w,..", "one study per time weight (up to 16): a table of the totals",
                  0, ZK_MAX_WEIGHT, 1, 16, .count = &o->nsweep),
        ZK_O_STR("--slice", &o->slice, "CYCLE,G1,G2", "DIR/slice.csv: the loss over two groups' track values (or CYCLE G1 G2)"),
        ZK_O_DBL("--step", &o->step, "S", "the --slice grid step; default 0.05", 0.001, 1),
        ZK_O_INT("--progress", &o->prog_c, "CYCLE", "DIR/progress.csv: the optimizer's trace for one cycle", 1, 1000000),
        ZK_O_FLAG("--pareto", &o->pareto, "one study per weight vector of a grid (--grid, or GRID after --pareto): "
                  "the non-dominated set; DIR/pareto.csv"),
        ZK_O_STR("--workspace", &o->workspace, "thesis|derived", "the wrist centre's region of the intervals "
                 "(SPEC 4's circles or 12.4's derived one); default the model's choice"),
        ZK_O_DBL("--accel", &s->accel, "K", "SPEC 13's executed time beside criterion 1, a_i = K v_i (1/s) on every "
                 "axis without the model's amax: per row, for the wall, in --json", ZK_ACCEL_K_MIN, ZK_ACCEL_K_MAX),
        ZK_O_FLAG("--allow-infeasible-baseline", &o->allow_base, "run a job with baseline cycles without a feasible "
                  "path (SPEC 11.5: refused by default, as zk job check does)", .alias = "--allow-collisions"),
        ZK_O_FLAG("--allow-infeasible", &o->allow_infeasible, "exit 0 although an optimized cycle has no feasible "
                  "path (default: exit 1, as zk optimize)"),
        ZK_O_STR("--grid", &o->grid, "T/C/L/K", "the --pareto grid: weight lists for time/conditioning/limit "
                 "distance/clearance; default " ZK_PARETO_DEFAULT_GRID),
        ZK_O_END};
    zk_cli_parse(c, argc, argv, NULL,
                 "The wall study of SPEC 8 for a job (SPEC 11; --job FILE, default the shipped\n"
                 "section-8 job): the job checked (SPEC 11.3, as zk job check; an unreachable\n"
                 "job is refused), its chained brick cycles optimized against the job's\n"
                 "baseline rule, per row and in total (a table on stdout). Options override\n"
                 "the job's request settings. The model: --model, else the job's `model`\n"
                 "(SPEC 12.3), else the nominal one. --lcm is the old name of --lcm-url.\n", opts);
    /* --slice CYCLE G1 G2 (spaces, as the study was first asked for) or CYCLE,G1,G2 */
    if (o->slice && !strchr(o->slice, ',') && c->npos == 2) {
        snprintf(o->slice_buf, sizeof o->slice_buf, "%s,%s,%s", o->slice, c->pos[0], c->pos[1]);
        o->slice = o->slice_buf;
        c->npos = 0;
    }
    /* --pareto GRID: the grid as the one positional */
    if (o->pareto && !o->grid && c->npos == 1) {
        o->grid = c->pos[0];
        c->npos = 0;
    }
    if (c->npos) zk_cli_die(c, "takes no positional arguments (see zk wall --help)");
    if (o->grid && !o->pareto) zk_cli_die(c, "--grid needs --pareto");
}

/* The job (--job or the shipped one), its model, the options over its
 * settings, their checks and the job check (SPEC 11.3, 11.4) before
 * anything is optimized; --pareto's grid into *pgrid, --slice's cycle and
 * groups into sl. */
static void zk__wall_load(zk_cli_t *c, zk__study_t *s, const zk__wall_opt_t *o, zk_pareto_grid_t *pgrid, int sl[3])
{
    char msg[ZK_MSG_MAX];
    if (o->job ? zk_job_load(o->job, &s->job, msg, sizeof msg) : zk_job_section8(&s->job, msg, sizeof msg))
        zk_cli_die(c, "%s%s", o->job ? "" : "the section-8 job: ", msg); /* a file's names it */
    zk_job_t *J = &s->job;
    /* SPEC 12.3: the job's model unless --model says otherwise */
    if (!c->model_path && J->model_path[0]) c->model_path = J->model_path;
    zk_cli_model(c);
    zk__apply_workspace(c, s, o->workspace);
    zk__apply_options(s, o);
    zk__check_options(c, s, o, pgrid);
    zk__check_cycles(c, s, o, sl);
    /* SPEC 11.3, 11.4 before anything is optimized */
    zk__job_check(c, s, o->job ? o->job : "the section-8 job", o->allow_base);
}

/* The study the options ask for: --pareto, --sweep-time-weight,
 * --obstacles' three runs or one run with its table, JSON and CSVs, then
 * --slice and --progress. */
static void zk__wall_study(zk_cli_t *c, zk__study_t *s, const zk__wall_opt_t *o, const zk_pareto_grid_t *pgrid,
                           const int sl[3])
{
    if (o->pareto) {
        if (o->nsweep || o->slice || o->prog_c || o->json || s->write_dir || s->accel > 0)
            zk_cli_die(c, "--pareto runs alone (not with --sweep-time-weight, --slice, --progress, --json, --write-requests, "
                           "--accel)");
        zk__pareto(c, s, pgrid, s->obstacles);
    } else if (o->nsweep && (o->obstacles || s->accel > 0)) {
        zk_cli_die(c, "%s does not go with --sweep-time-weight", o->obstacles ? "--obstacles" : "--accel");
    } else if (o->nsweep) {
        zk__sweep(c, s, o);
    } else {
        if (o->obstacles) {
            zk__clearance_study(c, s, o->json);
        } else {
            zk__sum_t tot;
            zk__run(c, s);
            zk__summary(s, &tot, stdout);
            s->n_infeasible += tot.infeasible, s->n_runs++;
            /* a job that asks for its obstacles says so under its table */
            if (s->obstacles) {
                char cb[32], co[32];
                zk__len(cb, sizeof cb, tot.clr_b);
                zk__len(co, sizeof co, tot.clr_o);
                printf("obstacles: each cycle's (SPEC 11.2); least clearance %s baseline, %s optimized\n", cb, co);
            }
            if (o->json) zk__write_json(c, s, &tot, o->json);
            if (s->out_dir) zk__write_csv(c, s);
        }
        if (sl[0]) zk__slice(c, s, sl[0], sl[1], sl[2], o->step);
        if (o->prog_c) zk__progress_csv(c, s, o->prog_c);
    }
}

int zk_cmd_wall(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "wall"};
    zk__study_t *s = calloc(1, sizeof *s);
    if (!s) zk_cli_die(&c, "out of memory");
    zk__wall_opt_t o;
    zk__wall_parse(&c, argc, argv, s, &o);
    zk_pareto_grid_t pgrid;
    int sl[3] = {0, 0, 0};
    zk__wall_load(&c, s, &o, &pgrid, sl);
    zk__study_alloc(&c, s);
    zk__wall_study(&c, s, &o, &pgrid, sl);
    if (s->out_dir && !o.nsweep) zk__write_study(&c, s, sl[0], o.prog_c);
    int rc = zk__exit_status(s, o.allow_infeasible);
    zk__study_free(s);
    zk_cli_done(&c);
    return rc;
}
