/* tools/wall/zk_wall.c - `zk wall`: the wall study of SPEC 8. Builds the 80
 * chained brick-cycle requests, runs each through the optimizer (in-process,
 * or through a running zkd with --lcm-url URL) and, as its own chain, through the
 * cell's baseline rule and the same loss; prints the summary per row and for
 * the wall, optionally as JSON, CSVs and request files. */
#define _GNU_SOURCE
#include "common/clock.h"
#include "common/cli.h"
#include "zk/commands.h"
#include "common/fmt.h"
#include "common/json_io.h"
#include "lcm/lcm_client.h"
#include "wall/wall_gen.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct zk__cycle_t {
    zk_wall_cycle_t info;
    int n_groups;
    double t_base[ZK_MAX_GROUPS], t_opt[ZK_MAX_GROUPS];
    double box[ZK_MAX_GROUPS][2];      /* the optimized request's intervals */
    double crit_base[ZK_NCRIT], crit_opt[ZK_NCRIT];
    double loss_base, loss_opt;
    double travel_base, travel_opt;    /* track distance along the path */
    int infeasible_base, infeasible_opt;
    int fevals, status;
    double opt_s;
    int n_path_opt, n_path_base;
} zk__cycle_t;

typedef struct zk__study_t {
    double weights[ZK_NCRIT];
    int max_feval, interp;
    double bounds[2];
    int row_lo, row_hi;
    const char *lcm_url, *write_dir, *out_dir;
    zk__cycle_t cyc[ZK_WALL_CYCLES];
    int n;                          /* cycles run */
    /* scratch */
    zk_request_t req, req2;
    zk_workspace_t ws;
    zk_response_t resp;
    double path_opt[ZK_WALL_CYCLES][ZK_MAX_PATH][ZK_NJ], path_base[ZK_WALL_CYCLES][ZK_MAX_PATH][ZK_NJ];
} zk__study_t;

static double zk__travel(const zk_response_t *r)
{
    double s = 0;
    for (int k = 1; k < r->n_path; k++) s += fabs(r->path[k][0] - r->path[k - 1][0]);
    return s;
}

static void zk__apply(const zk__study_t *s, zk_request_t *r)
{
    memcpy(r->weights, s->weights, sizeof r->weights);
    r->max_feval = s->max_feval;
    r->interpolation_points = s->interp;
    r->bounds[0] = s->bounds[0];
    r->bounds[1] = s->bounds[1];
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

/* Runs the study: both chains over cycles 1 .. last (the chain needs every
 * cycle before the row range; only the range is reported). */
static void zk__run(zk_cli_t *c, zk__study_t *s)
{
    double prev_opt[ZK_NJ], prev_base[ZK_NJ];
    int last = s->row_hi * ZK_WALL_PAIRS_PER_ROW;
    zk_lcm_client_t cl;
    if (s->lcm_url && zk_lcm_client_open(&cl, s->lcm_url, NULL, NULL) != 0)
        zk_cli_die(c, "cannot open LCM at '%s'", s->lcm_url);
    double t0 = zk_clock_now();
    /* fresh ids for every run (zkd answers a repeated id from its cache,
     * which would be wrong for a sweep's next weight): microseconds * 1024
     * plus the pid, then one id per cycle */
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    int64_t id0 = ((int64_t)now.tv_sec * 1000000 + now.tv_nsec / 1000) * 1024 + (getpid() & 1023);
    s->n = 0;
    for (int k = 1; k <= last; k++) {
        zk__cycle_t *cy = &s->cyc[k - 1];
        /* optimized chain */
        zk_wall_request(&c->model, k, k == 1 ? NULL : prev_opt, &s->req, &cy->info);
        zk__apply(s, &s->req);
        if (s->write_dir) {
            char path[1024];
            snprintf(path, sizeof path, "%s/cycle_%02d.json", s->write_dir, k);
            char *json = zk_json_request(&s->req);
            if (!json) zk_cli_die(c, "%s: cannot encode the request", path);
            FILE *f = zk_open_or_die(c->name, path);
            fprintf(f, "%s\n", json);
            zk_close_or_die(c->name, f, path);
            free(json);
        }
        double t1 = zk_clock_now();
        zk_status st;
        if (s->lcm_url) {
            if (zk_lcm_client_call(&cl, &s->req, id0 + k, 30.0, 2, &s->resp) != 0)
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
        memcpy(s->path_opt[k - 1], s->resp.path, (size_t)cy->n_path_opt * sizeof s->resp.path[0]);
        memcpy(prev_opt, s->path_opt[k - 1][cy->n_path_opt - 1], sizeof prev_opt);
        /* baseline chain, the same loss */
        zk_wall_cycle_t bi;
        zk_wall_request(&c->model, k, k == 1 ? NULL : prev_base, &s->req2, &bi);
        zk__apply(s, &s->req2);
        zk_wall_baseline(&bi, cy->t_base);
        if (zk_optimize_prepare(&c->model, &s->req2, &s->ws, &s->resp) != ZK_OK)
            zk_cli_die(c, "cycle %d (baseline): %s", k, s->resp.message);
        for (int g = 0; g < s->req2.n_groups; g++)
            cy->t_base[g] = fmin(fmax(cy->t_base[g], s->bounds[0]), s->bounds[1]);
        zk_response_at(&s->ws, cy->t_base, &s->resp);
        memcpy(cy->crit_base, s->resp.criteria, sizeof cy->crit_base);
        cy->loss_base = s->resp.loss;
        cy->infeasible_base = s->resp.infeasible;
        cy->travel_base = zk__travel(&s->resp);
        cy->n_path_base = s->resp.n_path;
        memcpy(s->path_base[k - 1], s->resp.path, (size_t)cy->n_path_base * sizeof s->resp.path[0]);
        memcpy(prev_base, s->path_base[k - 1][cy->n_path_base - 1], sizeof prev_base);
        s->n = k;
        zk__progress(k, last, t0);
    }
    if (s->lcm_url) zk_lcm_client_close(&cl);
}

typedef struct zk__sum_t {
    int n;
    double time_b, time_o, loss_b, loss_o, ct, cr, travel_b, travel_o, opt_s;
    double dmin, dsum;
    int dn, fevals, infeasible;
} zk__sum_t;

static void zk__add(zk__sum_t *a, const zk__cycle_t *cy)
{
    a->n++;
    a->time_b += cy->crit_base[ZK_CRIT_TIME];
    a->time_o += cy->crit_opt[ZK_CRIT_TIME];
    a->loss_b += cy->loss_base;
    a->loss_o += cy->loss_opt;
    a->ct = fmax(a->ct, cy->crit_opt[ZK_CRIT_COND_T]);
    a->cr = fmax(a->cr, cy->crit_opt[ZK_CRIT_COND_R]);
    a->travel_b += cy->travel_base;
    a->travel_o += cy->travel_opt;
    a->opt_s += cy->opt_s;
    a->fevals += cy->fevals;
    a->infeasible += cy->infeasible_opt > 0;
    if (cy->info.row >= 6) {
        double d = fabs(cy->t_opt[cy->info.g_lay] - cy->info.place[0]);
        a->dmin = a->dn ? fmin(a->dmin, d) : d;
        a->dsum += d;
        a->dn++;
    }
}

static void zk__row_line(FILE *out, const char *name, const zk__sum_t *a)
{
    if (!out) return;
    char dist[32] = "     -       -";
    if (a->dn) snprintf(dist, sizeof dist, "%6.3f  %6.3f", a->dmin, a->dsum / a->dn);
    fprintf(out, "%-6s %8.2f %8.2f %+7.1f%% %9.2f %9.2f %+7.1f%% %7.2f %7.2f %s %7.2f %7.2f %6d %7.1f\n", name,
           a->time_b, a->time_o, 100 * (a->time_o - a->time_b) / a->time_b, a->loss_b, a->loss_o,
           100 * (a->loss_o - a->loss_b) / a->loss_b, a->ct, a->cr, dist, a->travel_b, a->travel_o,
           a->fevals, 1e3 * a->opt_s);
}

/* Sums per row and for the wall; prints the table on out (NULL: silent). */
static void zk__summary(const zk__study_t *s, zk__sum_t *tot, FILE *out)
{
    if (out) fprintf(out, "%-6s %8s %8s %8s %9s %9s %8s %7s %7s %6s  %6s %7s %7s %6s %7s\n", "row", "time_b", "time_o",
           "change", "loss_b", "loss_o", "change", "cond_t", "cond_r", "|t-x|", "mean", "trk_b",
           "trk_o", "fevals", "opt_ms");
    memset(tot, 0, sizeof *tot);
    for (int row = s->row_lo; row <= s->row_hi; row++) {
        zk__sum_t a;
        memset(&a, 0, sizeof a);
        for (int k = (row - 1) * ZK_WALL_PAIRS_PER_ROW; k < row * ZK_WALL_PAIRS_PER_ROW; k++) {
            zk__add(&a, &s->cyc[k]);
            zk__add(tot, &s->cyc[k]);
        }
        char name[8];
        snprintf(name, sizeof name, "%d", row);
        zk__row_line(out, name, &a);
    }
    zk__row_line(out, "wall", tot);
    if (out && tot->infeasible) fprintf(out, "(%d cycles without a feasible optimized path)\n", tot->infeasible);
}

static void zk__write_json(zk_cli_t *c, const zk__study_t *s, const zk__sum_t *tot, const char *path)
{
    FILE *f = zk_open_or_die(c->name, path);
    fprintf(f, "{\"cycles\": [");
    for (int k = (s->row_lo - 1) * ZK_WALL_PAIRS_PER_ROW; k < s->row_hi * ZK_WALL_PAIRS_PER_ROW; k++) {
        const zk__cycle_t *cy = &s->cyc[k];
        fprintf(f, "%s\n {\"cycle\": %d, \"row\": %d, \"place_x\": %.17g, \"t_baseline\": [", k ? "," : "",
                cy->info.cycle, cy->info.row, cy->info.place[0]);
        for (int g = 0; g < cy->n_groups; g++) fprintf(f, "%s%.17g", g ? ", " : "", cy->t_base[g]);
        fprintf(f, "], \"t_optimized\": [");
        for (int g = 0; g < cy->n_groups; g++) fprintf(f, "%s%.17g", g ? ", " : "", cy->t_opt[g]);
        fprintf(f, "], \"intervals\": [");
        for (int g = 0; g < cy->n_groups; g++)
            fprintf(f, "%s[%.17g, %.17g]", g ? ", " : "", cy->box[g][0], cy->box[g][1]);
        fprintf(f, "], \"infeasible\": %d, \"loss_baseline\": %.17g, \"loss_optimized\": %.17g, \"time_baseline\": %.17g, "
                   "\"time_optimized\": %.17g, \"fevals\": %d, \"status\": \"%s\"}",
                cy->infeasible_opt, cy->loss_base, cy->loss_opt, cy->crit_base[0], cy->crit_opt[0], cy->fevals,
                zk_result_name(cy->status));
    }
    fprintf(f, "],\n \"total\": {\"time_baseline\": %.17g, \"time_optimized\": %.17g, "
               "\"loss_baseline\": %.17g, \"loss_optimized\": %.17g, \"worst_cond_t\": %.17g, "
               "\"worst_cond_r\": %.17g, \"distance_rows_6_10_min\": %.17g, "
               "\"distance_rows_6_10_mean\": %.17g, \"track_travel_baseline\": %.17g, "
               "\"track_travel_optimized\": %.17g, \"fevals\": %d, \"optimizer_s\": %.17g}}\n",
            tot->time_b, tot->time_o, tot->loss_b, tot->loss_o, tot->ct, tot->cr, tot->dmin,
            tot->dn ? tot->dsum / tot->dn : 0, tot->travel_b, tot->travel_o, tot->fevals, tot->opt_s);
    zk_close_or_die(c->name, f, f == stdout ? "stdout" : path);
}

static void zk__write_csv(zk_cli_t *c, const zk__study_t *s)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cycles.csv", s->out_dir);
    FILE *f = zk_open_or_die(c->name, path);
    fprintf(f, "cycle,row,col,place_x,group,kind,t,time,cond_t,cond_r,limits,track,loss,fevals,opt_ms\n");
    for (int k = 0; k < s->n; k++) {
        const zk__cycle_t *cy = &s->cyc[k];
        static const char *gname[] = {"pick", "extra", "foam", "lay"};
        for (int g = 0; g < cy->n_groups; g++) {
            int kind = g == cy->info.g_pick ? 0 : g == cy->info.g_extra ? 1 : g == cy->info.g_foam ? 2 : 3;
            for (int b = 0; b < 2; b++) {
                const double *cr = b ? cy->crit_opt : cy->crit_base;
                fprintf(f, "%d,%d,%d,%.6f,%s,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%.3f\n",
                        cy->info.cycle, cy->info.row, cy->info.col, cy->info.place[0], gname[kind],
                        b ? "optimized" : "baseline", b ? cy->t_opt[g] : cy->t_base[g], cr[0], cr[1],
                        cr[2], cr[3], cr[4], b ? cy->loss_opt : cy->loss_base, b ? cy->fevals : 0,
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
                const double *q = b ? s->path_opt[k][p] : s->path_base[k][p];
                fprintf(f, "%d,%s,%d,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", k + 1,
                        b ? "optimized" : "baseline", p, q[0], q[1], q[2], q[3], q[4], q[5], q[6]);
            }
        }
    zk_close_or_die(c->name, f, path);
}

/* The request of cycle k on the optimized chain (rebuilt from the run). */
static void zk__cycle_request(zk_cli_t *c, zk__study_t *s, int k)
{
    zk_wall_cycle_t info;
    zk_wall_request(&c->model, k, k == 1 ? NULL : s->path_opt[k - 2][s->cyc[k - 2].n_path_opt - 1],
                    &s->req, &info);
    zk__apply(s, &s->req);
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
    fprintf(tr.f, ",loss,time,cond_t,cond_r,limits,track\n");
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

int zk_cmd_wall(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "wall"};
    zk__study_t *s = calloc(1, sizeof *s);
    if (!s) zk_cli_die(&c, "out of memory");
    for (int j = 0; j < ZK_NCRIT; j++) s->weights[j] = 1;
    s->max_feval = 50;
    s->interp = 5;
    s->bounds[0] = -1;
    s->bounds[1] = 1;
    s->row_lo = 1;
    s->row_hi = ZK_WALL_ROWS;
    const char *rows = NULL, *json = NULL, *slice = NULL;
    double sweep[16], step = 0.05;
    int nsweep = 0, prog_c = 0;
    const zk_opt_t opts[] = {
        ZK_O_STR("--lcm-url", &s->lcm_url, "URL", "run the optimizer in a zkd at URL (default: in-process)",
                 .alias = "--lcm"),
        ZK_O_LIST("--weights", s->weights, "w1,..,w5", "the criteria coefficients (SPEC 5); default 1,1,1,1,1",
                  0, 0, ZK_NCRIT_BASE, ZK_NCRIT_BASE),
        ZK_O_INT("--max-feval", &s->max_feval, "N", "the optimizer's budget per cycle; default 50", 1, ZK_MAX_FEVAL),
        ZK_O_INT("--interp", &s->interp, "N", "interpolation points per segment; default 5", 0, ZK_MAX_INTERP),
        ZK_O_LIST("--bounds", s->bounds, "lo,hi", "the track bounds; default -1,1", 0, 0, 2, 2),
        ZK_O_STR("--rows", &rows, "A-B", "report rows A .. B of 1-10 (the chain runs from 1); default 1-10"),
        ZK_O_STR("--json", &json, "FILE", "the per-cycle results and the totals as JSON (- for stdout)"),
        ZK_O_STR("--out", &s->out_dir, "DIR", "cycles.csv and path.csv (and the --slice, --progress files) in DIR"),
        ZK_O_STR("--write-requests", &s->write_dir, "DIR", "each cycle's request as DIR/cycle_NN.json"),
        ZK_O_LIST("--sweep-time-weight", sweep, "w,w,..", "one study per time weight (up to 16): a table of the totals",
                  0, 1e12, 1, 16, .count = &nsweep),
        ZK_O_STR("--slice", &slice, "CYCLE,G1,G2", "DIR/slice.csv: the loss over two groups' track values (or CYCLE G1 G2)"),
        ZK_O_DBL("--step", &step, "S", "the --slice grid step; default 0.05", 0.001, 1),
        ZK_O_INT("--progress", &prog_c, "CYCLE", "DIR/progress.csv: the optimizer's trace for one cycle", 1, ZK_WALL_CYCLES),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, NULL,
                 "The wall study of SPEC 8: the 80 chained brick cycles, optimized against\n"
                 "the baseline rule, per row and in total (a table on stdout). --lcm is\n"
                 "the old name of --lcm-url.\n", opts);
    /* --slice CYCLE G1 G2 (spaces, as the study was first asked for) or CYCLE,G1,G2 */
    char slice_buf[64];
    if (slice && !strchr(slice, ',') && c.npos == 2) {
        snprintf(slice_buf, sizeof slice_buf, "%s,%s,%s", slice, c.pos[0], c.pos[1]);
        slice = slice_buf;
        c.npos = 0;
    }
    if (c.npos) zk_cli_die(&c, "takes no positional arguments (see zk wall --help)");
    zk_cli_model(&c);
    if (rows) {
        int ab[2];
        if (zk__ints(rows, '-', 2, 1, ZK_WALL_ROWS, ab) || ab[0] > ab[1])
            zk_cli_die(&c, "--rows: '%s': want A-B within 1-10", rows);
        s->row_lo = ab[0];
        s->row_hi = ab[1];
    }
    if (s->write_dir && mkdir(s->write_dir, 0777) && errno != EEXIST)
        zk_cli_die(&c, "%s: %s", s->write_dir, strerror(errno));
    if (s->out_dir && mkdir(s->out_dir, 0777) && errno != EEXIST)
        zk_cli_die(&c, "%s: %s", s->out_dir, strerror(errno));
    zk__sum_t tot;
    if (nsweep) {
        printf("%-8s %9s %9s %8s %8s %8s %10s\n", "w_time", "time_b", "time_o", "change", "cond_t", "cond_r", "loss_o");
        for (int i = 0; i < nsweep; i++) {
            s->weights[0] = sweep[i];
            zk__run(&c, s);
            zk__summary(s, &tot, NULL);
            printf("%-8g %9.2f %9.2f %+7.1f%% %8.2f %8.2f %10.2f\n", sweep[i], tot.time_b, tot.time_o,
                   100 * (tot.time_o - tot.time_b) / tot.time_b, tot.ct, tot.cr, tot.loss_o);
        }
        free(s);
        zk_cli_done(&c);
        return 0;
    }
    int sl[3] = {0, 0, 0};
    if (slice) {
        if (zk__ints(slice, ',', 3, 0, 1000, sl) || sl[0] < 1 || sl[0] > ZK_WALL_CYCLES)
            zk_cli_die(&c, "--slice: '%s': want CYCLE G1 G2 (cycle 1 .. 80, groups from 0)", slice);
        if (!s->out_dir) zk_cli_die(&c, "--slice needs --out DIR");
    }
    if (prog_c && !s->out_dir) zk_cli_die(&c, "--progress needs --out DIR");
    zk__run(&c, s);
    zk__summary(s, &tot, stdout);
    if (json) zk__write_json(&c, s, &tot, json);
    if (s->out_dir) zk__write_csv(&c, s);
    if (sl[0]) zk__slice(&c, s, sl[0], sl[1], sl[2], step);
    if (prog_c) zk__progress_csv(&c, s, prog_c);
    free(s);
    zk_cli_done(&c);
    return 0;
}
