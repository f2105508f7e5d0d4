/* tools/wall/pareto.c - the weight grid of `zk wall --pareto`, its points and
 * the non-dominated filter (see pareto.h). */
#include "wall/pareto.h"
#include "common/clock.h"
#include "zednik/request.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const int zk_pareto_sense[ZK_PARETO_OBJ] = {+1, +1, +1, -1, -1};

/* The criterion each objective comes from, whose name it carries (the
 * total time, the worst cond_t and cond_r, the least limit distance of
 * criteria 4 and 5 as "limits", the least clearance). */
static const int zk__obj_crit[ZK_PARETO_OBJ] = {
    [ZK_PARETO_OBJ_TIME] = ZK_CRIT_TIME, [ZK_PARETO_OBJ_COND_T] = ZK_CRIT_COND_T,
    [ZK_PARETO_OBJ_COND_R] = ZK_CRIT_COND_R, [ZK_PARETO_OBJ_LIMITS] = ZK_CRIT_LIMITS,
    [ZK_PARETO_OBJ_CLEARANCE] = ZK_CRIT_CLEARANCE};

static const char *zk__obj_name(int j) { return zk_crit_table[zk__obj_crit[j]].name; }

/* The grid dimension that weights each criterion (a new criterion is
 * given one here: the assert keeps it from silently weighting by time). */
_Static_assert(ZK_NCRIT == 6, "a new criterion: its --pareto grid dimension in zk__dim_of");
static const int zk__dim_of[ZK_NCRIT] = {[ZK_CRIT_TIME] = 0, [ZK_CRIT_COND_T] = 1, [ZK_CRIT_COND_R] = 1,
                                         [ZK_CRIT_LIMITS] = 2, [ZK_CRIT_TRACK] = 2, [ZK_CRIT_CLEARANCE] = 3};

static const char *const zk__dim_name[ZK_PARETO_DIMS] = {"time", "conditioning", "limit distance",
                                                          "clearance"};

/* Weight v of dimension d by the library's rule for a request's
 * coefficients (zk_request_check_settings_at), the others 1; r is the
 * one request the grid's values are checked in (only its weights are
 * set here). */
static int zk__weight_ok(zk_request_t *r, double v, int d, char *err, size_t errlen)
{
    double w[ZK_PARETO_DIMS] = {1, 1, 1, 1};
    w[d] = v;
    zk_pareto_coefficients(w, r->weights);
    char msg[ZK_MSG_MAX];
    zk_setting_fault_t f;
    if (zk_request_check_settings_at(r, NULL, &f, msg, sizeof msg) == ZK_OK) return 0;
    snprintf(err, errlen, "%s weights: %s", zk__dim_name[d], msg + f.rule);
    return -1;
}

/* One comma list [s, e) into g->v[d]. */
static int zk__list(const char *s, const char *e, zk_pareto_grid_t *g, int d, zk_request_t *r, char *err,
                    size_t errlen)
{
    g->n[d] = 0;
    while (s < e) {
        const char *c = memchr(s, ',', (size_t)(e - s));
        if (!c) c = e;
        char tok[32];
        if (c == s || c - s >= (long)sizeof tok) {
            snprintf(err, errlen, "%s weights: empty or overlong value", zk__dim_name[d]);
            return -1;
        }
        memcpy(tok, s, (size_t)(c - s));
        tok[c - s] = '\0';
        char *end;
        errno = 0;
        double v = strtod(tok, &end);
        if (*end || errno || !isfinite(v)) {
            snprintf(err, errlen, "%s weights: '%s' is not a number", zk__dim_name[d], tok);
            return -1;
        }
        if (zk__weight_ok(r, v, d, err, errlen)) return -1;
        if (g->n[d] == ZK_PARETO_MAX_VALUES) {
            snprintf(err, errlen, "%s weights: more than %d values", zk__dim_name[d], ZK_PARETO_MAX_VALUES);
            return -1;
        }
        g->v[d][g->n[d]++] = v;
        s = c < e ? c + 1 : e;
        if (c < e && s == e) {
            snprintf(err, errlen, "%s weights: a trailing comma", zk__dim_name[d]);
            return -1;
        }
    }
    if (!g->n[d]) {
        snprintf(err, errlen, "%s weights: no value", zk__dim_name[d]);
        return -1;
    }
    return 0;
}

/* The grid's lists into g, each value checked in r. */
static int zk__grid_lists(const char *s, zk_pareto_grid_t *g, zk_request_t *r, char *err, size_t errlen)
{
    const char *sl = strchr(s, '/');
    if (!sl) { /* one list for the three non-time dimensions */
        g->n[0] = 1;
        g->v[0][0] = 1;
        for (int d = 1; d < ZK_PARETO_DIMS; d++)
            if (zk__list(s, s + strlen(s), g, d, r, err, errlen)) return -1;
        return 0;
    }
    for (int d = 0; d < ZK_PARETO_DIMS; d++) {
        const char *e = d + 1 < ZK_PARETO_DIMS ? strchr(s, '/') : s + strlen(s);
        if (!e) {
            snprintf(err, errlen, "want four lists T/C/L/K (time/conditioning/limit distance/clearance)");
            return -1;
        }
        /* the last list ends the string: a fifth '/' fails as its number */
        if (zk__list(s, e, g, d, r, err, errlen)) return -1;
        s = e + 1;
    }
    return 0;
}

int zk_pareto_grid_parse(const char *s, zk_pareto_grid_t *g, char *err, size_t errlen)
{
    memset(g, 0, sizeof *g);
    zk_request_t *r = malloc(sizeof *r); /* one for every value */
    if (!r) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    zk_request_defaults(r, NULL);
    r->n_obstacles = 1; /* the sixth is checked too */
    int rc = zk__grid_lists(s, g, r, err, errlen);
    free(r);
    return rc;
}

int zk_pareto_grid_points(const zk_pareto_grid_t *g, int obstacles, double (*w)[ZK_PARETO_DIMS], int max,
                          char *err, size_t errlen)
{
    int nk = obstacles ? g->n[3] : 1;
    long total = (long)g->n[0] * g->n[1] * g->n[2] * nk;
    if (total + 1 > max) {
        snprintf(err, errlen, "%ld weight vectors, at most %d", total, max - 1);
        return -1;
    }
    int n = 0, have_default = 0;
    for (int a = 0; a < g->n[0]; a++)
        for (int b = 0; b < g->n[1]; b++)
            for (int c = 0; c < g->n[2]; c++)
                for (int k = 0; k < nk; k++) {
                    double p[ZK_PARETO_DIMS] = {g->v[0][a], g->v[1][b], g->v[2][c], obstacles ? g->v[3][k] : 1};
                    if (p[0] == 0 && p[1] == 0 && p[2] == 0 && (p[3] == 0 || !obstacles)) continue;
                    int dup = 0;
                    for (int i = 0; i < n && !dup; i++) dup = !memcmp(w[i], p, sizeof p);
                    if (dup) continue;
                    memcpy(w[n++], p, sizeof p);
                    have_default |= p[0] == 1 && p[1] == 1 && p[2] == 1 && p[3] == 1;
                }
    if (!have_default) {
        for (int d = 0; d < ZK_PARETO_DIMS; d++) w[n][d] = 1;
        n++;
    }
    if (n < 1) {
        snprintf(err, errlen, "no weight vector (every weight 0)");
        return -1;
    }
    return n;
}

void zk_pareto_coefficients(const double w[ZK_PARETO_DIMS], double coef[ZK_NCRIT])
{
    for (int j = 0; j < ZK_NCRIT; j++) coef[j] = w[zk__dim_of[j]];
}

/* a dominates b: no worse anywhere, better somewhere. */
static int zk__dominates(const double *a, const double *b, int m, const int *sense)
{
    int better = 0;
    for (int j = 0; j < m; j++) {
        double x = sense[j] * a[j], y = sense[j] * b[j];
        if (x > y) return 0;
        better |= x < y;
    }
    return better;
}

static int zk__has_nan(const double *a, int m)
{
    for (int j = 0; j < m; j++)
        if (isnan(a[j])) return 1;
    return 0;
}

int zk_pareto_filter(const double *obj, int n, int m, const int *sense, unsigned char *keep)
{
    int kept = 0;
    for (int i = 0; i < n; i++) {
        const double *a = obj + (size_t)i * m;
        keep[i] = !zk__has_nan(a, m);
        for (int j = 0; j < n && keep[i]; j++) {
            const double *b = obj + (size_t)j * m;
            if (j != i && !zk__has_nan(b, m) && zk__dominates(b, a, m, sense)) keep[i] = 0;
        }
        kept += keep[i];
    }
    return kept;
}

void zk_pareto_progress(FILE *err, int tty, int done, int total, double elapsed_s)
{
    if (tty) {
        int w = 40, k = done * w / total;
        fprintf(err, "\r  [%.*s%*s] %d/%d weight vectors %.1f s", k, "########################################",
                w - k, "", done, total, elapsed_s);
        if (done == total) fputc('\n', err);
    } else {
        fprintf(err, "zk wall --pareto: %d/%d weight vectors, %.1f s\n", done, total, elapsed_s);
    }
}

typedef struct zk__pt_t {
    double w[ZK_PARETO_DIMS];
    double obj[ZK_PARETO_OBJ];
    int infeasible;
} zk__pt_t;

static int zk__is_default(const double *w)
{
    return w[0] == 1 && w[1] == 1 && w[2] == 1 && w[3] == 1;
}

static void zk__pt_line(FILE *out, const zk__pt_t *p, int obstacles, const char *mark)
{
    fprintf(out, "%7g %7g %7g %7g  %9.2f %7.3f %7.3f %7.4f ", p->w[0], p->w[1], p->w[2], p->w[3],
            p->obj[0], p->obj[1], p->obj[2], p->obj[3]);
    if (obstacles) fprintf(out, "%9.4f", p->obj[4]);
    else fprintf(out, "%9s", "-");
    fprintf(out, "%s%s\n", *mark ? "  " : "", mark);
}

int zk_pareto_study(const zk_pareto_grid_t *g, int obstacles, int cycles, int max_feval,
                    zk_pareto_run_fn run, void *ctx, FILE *out, FILE *csv, char *err, size_t errlen)
{
    double w[ZK_PARETO_MAX_POINTS][ZK_PARETO_DIMS]; /* 8 KiB */
    int n = zk_pareto_grid_points(g, obstacles, w, ZK_PARETO_MAX_POINTS, err, errlen);
    if (n < 0) return -1;
    zk__pt_t *pt = calloc((size_t)n, sizeof *pt);
    double *obj = calloc((size_t)n * ZK_PARETO_OBJ, sizeof *obj);
    unsigned char *keep = calloc((size_t)n, 1);
    int *order = calloc((size_t)n, sizeof *order);
    if (!pt || !obj || !keep || !order) {
        free(pt), free(obj), free(keep), free(order);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int m = obstacles ? ZK_PARETO_OBJ : ZK_PARETO_OBJ - 1;
    fprintf(out, "%d weight vectors x %d cycles x at most %d evaluations = at most %ld evaluations%s\n", n,
            cycles, max_feval, (long)n * cycles * max_feval,
            obstacles ? "" : " (no obstacles: the clearance weight is moot, held at 1)");
    int tty = isatty(fileno(stderr));
    double t0 = zk_clock_now();
    for (int i = 0; i < n; i++) {
        double coef[ZK_NCRIT];
        memcpy(pt[i].w, w[i], sizeof pt[i].w);
        zk_pareto_coefficients(w[i], coef);
        pt[i].infeasible = run(ctx, coef, pt[i].obj);
        for (int j = 0; j < ZK_PARETO_OBJ; j++)
            obj[(size_t)i * ZK_PARETO_OBJ + j] = pt[i].infeasible ? NAN : pt[i].obj[j];
        zk_pareto_progress(stderr, tty, i + 1, n, zk_clock_now() - t0);
    }
    /* the filter over the first m objectives of rows ZK_PARETO_OBJ apart */
    double *o = calloc((size_t)n * (size_t)m, sizeof *o);
    if (!o) {
        free(pt), free(obj), free(keep), free(order);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < n; i++) memcpy(o + (size_t)i * m, obj + (size_t)i * ZK_PARETO_OBJ, sizeof *o * (size_t)m);
    int kept = zk_pareto_filter(o, n, m, zk_pareto_sense, keep);
    free(o);
    /* kept points by total time (insertion sort: n <= 256) */
    int nk = 0;
    for (int i = 0; i < n; i++) {
        if (!keep[i]) continue;
        int j = nk++;
        while (j > 0 && pt[order[j - 1]].obj[0] > pt[i].obj[0]) { order[j] = order[j - 1]; j--; }
        order[j] = i;
    }
    char time_o[sizeof zk_crit_table[0].name + 2];
    size_t tn = strnlen(zk__obj_name(ZK_PARETO_OBJ_TIME), sizeof zk_crit_table[0].name - 1);
    memcpy(time_o, zk__obj_name(ZK_PARETO_OBJ_TIME), tn);
    memcpy(time_o + tn, "_o", 3); /* "time_o" */
    fprintf(out, "%7s %7s %7s %7s  %9s %7s %7s %7s %9s\n", "w_time", "w_cond", "w_limit", "w_clear", time_o,
            zk__obj_name(1), zk__obj_name(2), zk__obj_name(3), zk__obj_name(4));
    int def = -1;
    for (int i = 0; i < n; i++)
        if (zk__is_default(pt[i].w)) def = i;
    for (int k = 0; k < nk; k++) zk__pt_line(out, &pt[order[k]], obstacles, order[k] == def ? "* default" : "");
    fprintf(out, "(%d of %d weight vectors non-dominated: %s, %s, %s minimized, %s%s%s maximized)\n", kept, n,
            zk__obj_name(0), zk__obj_name(1), zk__obj_name(2), zk__obj_name(3), obstacles ? " and " : "",
            obstacles ? zk__obj_name(4) : "");
    int n_inf = 0;
    for (int i = 0; i < n; i++) n_inf += pt[i].infeasible > 0;
    if (n_inf) fprintf(out, "(%d weight vectors left out: a cycle without a feasible path)\n", n_inf);
    if (def >= 0 && !keep[def]) {
        fprintf(out, "the default weights' point is dominated:\n");
        zk__pt_line(out, &pt[def], obstacles, pt[def].infeasible ? "default (infeasible)" : "default (dominated)");
    }
    if (csv) {
        fprintf(csv, "w_time,w_cond,w_limits,w_clearance");
        for (int j = 0; j < ZK_PARETO_OBJ; j++) fprintf(csv, ",%s", zk__obj_name(j));
        fprintf(csv, ",nondominated,default,infeasible\n");
        for (int i = 0; i < n; i++)
            fprintf(csv, "%g,%g,%g,%g,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%d,%d\n", pt[i].w[0], pt[i].w[1], pt[i].w[2],
                    pt[i].w[3], pt[i].obj[0], pt[i].obj[1], pt[i].obj[2], pt[i].obj[3], pt[i].obj[4], keep[i],
                    i == def, pt[i].infeasible);
    }
    free(pt), free(obj), free(keep), free(order);
    return 0;
}
