/* src/nm.c - bounded, budgeted Nelder-Mead with seeds, cache and one
 * restart (see nm.h). Works in box-normalized coordinates u in [0, 1]^d,
 * x = lo + u (hi - lo), so steps and tolerances are scale-free.
 *
 * Bounds. Trial points are projected onto the box. When the minimum lies
 * on a face, projection flattens the simplex onto it; then the coordinates
 * that every vertex has on the same bound are fixed there and the search
 * goes on in the remaining ones (a smaller simplex, rebuilt around the
 * best point). The restart frees every coordinate again, so a bound that
 * was only touched on the way is left.
 *
 * Books. zk_nm_books_t (its functions are here) owns the evaluations paid
 * for, the slowest one, the deadline and the one clock of a run; a call
 * keeps its own from the config or counts into the caller's
 * (zk_nm_config_t.books, the optimizer's). This file owns the simplex, the
 * cache and the call's best point (zk_nm_result_t). */
#include "zednik/nm.h"
#include "nm_priv.h"
#include "zk_math.h"

#include <string.h>
#include <time.h>

/* The size nm.h documents. */
_Static_assert(sizeof(zk_nm_work_t) <= 24 * 1024, "zk_nm_work_t beyond 24 KiB: update nm.h");

typedef struct zk__nm_t {
    const zk_nm_config_t *cfg;
    zk_nm_fn fn;
    void *ctx;
    zk_nm_work_t *w;
    zk_nm_result_t *res;
    int d;                     /* dimension of the box */
    int nf;                    /* free coordinates; the simplex has nf + 1 vertices */
    int free_[ZK_NM_MAX_DIM];  /* their indices */
    zk_nm_books_t *b;          /* the run's books: cfg->books, else own */
    zk_nm_books_t own;
    int fevals0;               /* b->fevals at the call: res->fevals is the difference */
    double best_u[ZK_NM_MAX_DIM];
} zk__nm_t;

void zk_nm_books_init(zk_nm_books_t *b, int max_feval, double limit_s, double (*clock)(void *ctx),
                      void *clock_ctx)
{
    if (!b) return;
    *b = (zk_nm_books_t){.max_feval = max_feval, .limit_s = limit_s, .clock = clock, .clock_ctx = clock_ctx};
    b->t0 = zk__books_now(b);
}

/* Evaluations of this call so far. */
static int zk__used(const zk__nm_t *s) { return s->b->fevals - s->fevals0; }

void zk_nm_defaults(zk_nm_config_t *cfg, int dim, int max_feval)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->dim = dim;
    for (int i = 0; i < ZK_NM_MAX_DIM; i++) cfg->hi[i] = 1.0;
    cfg->max_feval = max_feval;
    cfg->xtol = 1e-4;
    cfg->ftol = 1e-9;
}

int zk_nm_default_seeds(int dim, int max_feval)
{
    int s = 3 * dim + 2;
    if (s > max_feval / 2) s = max_feval / 2;
    if (s > ZK_NM_MAX_SEEDS) s = ZK_NM_MAX_SEEDS;
    return s < 1 ? 1 : s;
}

/* Evaluates at u (projected onto the box in place). Returns 0 with *fout,
 * or 1 when the budget, the deadline or the stop hook ends the run first. */
static int zk__eval(zk__nm_t *s, double *u, double *fout)
{
    const zk_nm_config_t *c = s->cfg;
    zk_nm_work_t *w = s->w;
    zk_nm_books_t *b = s->b;
    int d = s->d;
    for (int i = 0; i < d; i++) u[i] = u[i] < 0 ? 0 : (u[i] > 1 ? 1 : u[i]);
    for (int k = 0; k < w->cache_n; k++)
        if (memcmp(w->cache_u[k], u, (size_t)d * sizeof *u) == 0) {
            *fout = w->cache_f[k];
            return 0;
        }
    /* the hook is asked only while there is budget (as before the books) */
    if (c->stop && b->fevals < b->max_feval && c->stop(c->stop_ctx)) b->halted = 1;
    double t1;
    if (zk__books_open(b, &t1)) return 1;
    double x[ZK_NM_MAX_DIM];
    /* lo + u (hi - lo) can round past hi at u = 1: keep x in the box */
    for (int i = 0; i < d; i++) x[i] = fmin(c->lo[i] + u[i] * (c->hi[i] - c->lo[i]), c->hi[i]);
    double f = s->fn(s->ctx, x);
    zk__books_close(b, t1);
    if (isnan(f)) f = INFINITY;
    int first = zk__used(s) == 1 && !s->cfg->have_f0;
    memcpy(w->cache_u[w->cache_next], u, (size_t)d * sizeof *u);
    w->cache_f[w->cache_next] = f;
    w->cache_next = (w->cache_next + 1) % ZK_NM_CACHE;
    if (w->cache_n < ZK_NM_CACHE) w->cache_n++;
    /* the first point is the best so far even at +inf: the result is
     * always an evaluated point inside the box */
    if (first || f < s->res->f) {
        s->res->f = f;
        memcpy(s->res->x, x, (size_t)d * sizeof *x);
        memcpy(s->best_u, u, (size_t)d * sizeof *u);
    }
    if (c->trace) c->trace(c->trace_ctx, zk__used(s), x, f);
    *fout = f;
    return 0;
}

/* Seeds: a full grid of k >= 3 points per axis (cell centres) when k^d
 * fits in n, else the R_d sequence frac(1/2 + j alpha), alpha_i = phi^-i
 * with phi the root of phi^(d+1) = phi + 1. */
static int zk__seeds(zk__nm_t *s, int n)
{
    int d = s->d;
    zk_nm_work_t *w = s->w;
    int k = 1;
    for (;;) {
        long p = 1;
        for (int i = 0; i < d; i++) p *= (k + 1);
        if (p > n) break;
        k++;
    }
    if (k >= 3 || d == 1) {
        long total = 1;
        for (int i = 0; i < d; i++) total *= k;
        n = (int)total;
        for (int j = 0; j < n; j++) {
            long r = j;
            for (int i = 0; i < d; i++) {
                w->seed_u[j][i] = ((double)(r % k) + 0.5) / (double)k;
                r /= k;
            }
        }
    } else {
        double phi = 2.0;
        for (int it = 0; it < 60; it++) {
            double pw = pow(phi, d + 1);
            phi -= (pw - phi - 1.0) / ((d + 1) * pw / phi - 1.0);
        }
        double alpha[ZK_NM_MAX_DIM], a = 1.0;
        for (int i = 0; i < d; i++) { a /= phi; alpha[i] = a; }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < d; i++) {
                double v = 0.5 + (double)j * alpha[i];
                w->seed_u[j][i] = v - floor(v);
            }
    }
    int done = 0;
    for (int j = 0; j < n; j++) {
        if (zk__eval(s, w->seed_u[j], &w->seed_f[j])) break;
        done++;
    }
    return done;
}

/* Sorts the nf + 1 vertices by value (insertion sort: stable). */
static void zk__sort(zk__nm_t *s)
{
    zk_nm_work_t *w = s->w;
    size_t sz = (size_t)s->d * sizeof(double);
    for (int i = 1; i <= s->nf; i++) {
        double f = w->fu[i], u[ZK_NM_MAX_DIM];
        memcpy(u, w->u[i], sz);
        int j = i - 1;
        while (j >= 0 && w->fu[j] > f) {
            w->fu[j + 1] = w->fu[j];
            memcpy(w->u[j + 1], w->u[j], sz);
            j--;
        }
        w->fu[j + 1] = f;
        memcpy(w->u[j + 1], u, sz);
    }
}

/* A simplex of step h around u0 over the free coordinates (each vertex one
 * free coordinate moved toward the box's inside). 1 when stopped. */
static int zk__simplex(zk__nm_t *s, const double *u0, double f0, double h)
{
    zk_nm_work_t *w = s->w;
    size_t sz = (size_t)s->d * sizeof(double);
    memcpy(w->u[0], u0, sz);
    w->fu[0] = f0;
    for (int i = 0; i < s->nf; i++) {
        int j = s->free_[i];
        memcpy(w->u[i + 1], u0, sz);
        w->u[i + 1][j] += u0[j] > 0.5 ? -h : h;
        if (zk__eval(s, w->u[i + 1], &w->fu[i + 1])) return 1;
    }
    zk__sort(s);
    return 0;
}

static double zk__spread(const zk__nm_t *s)
{
    const zk_nm_work_t *w = s->w;
    double spread = 0;
    for (int i = 1; i <= s->nf; i++)
        for (int k = 0; k < s->nf; k++) {
            int j = s->free_[k];
            spread = fmax(spread, fabs(w->u[i][j] - w->u[0][j]));
        }
    return spread;
}

static int zk__converged(const zk__nm_t *s)
{
    const zk_nm_work_t *w = s->w;
    double df = w->fu[s->nf] - w->fu[0];
    return zk__spread(s) <= s->cfg->xtol && df <= s->cfg->ftol * (1.0 + fabs(w->fu[0]));
}

/* Degenerate: the edges from vertex 0 have lost a dimension (Gram-Schmidt
 * residuals over the free coordinates). */
static int zk__degenerate(const zk__nm_t *s)
{
    const zk_nm_work_t *w = s->w;
    int nf = s->nf;
    double e[ZK_NM_MAX_DIM][ZK_NM_MAX_DIM], emax = 0;
    for (int i = 0; i < nf; i++)
        for (int k = 0; k < nf; k++) {
            int j = s->free_[k];
            e[i][k] = w->u[i + 1][j] - w->u[0][j];
            emax = fmax(emax, fabs(e[i][k]));
        }
    if (emax == 0) return 1;
    for (int i = 0; i < nf; i++) {
        for (int k = 0; k < i; k++) {
            double dot = 0;
            for (int j = 0; j < nf; j++) dot += e[i][j] * e[k][j];
            for (int j = 0; j < nf; j++) e[i][j] -= dot * e[k][j];
        }
        double n = 0;
        for (int j = 0; j < nf; j++) n += e[i][j] * e[i][j];
        n = sqrt(n);
        if (n < 1e-10 * emax) return 1;
        for (int j = 0; j < nf; j++) e[i][j] /= n;
    }
    return 0;
}

/* Fixes the free coordinates on which every vertex sits on the same bound;
 * when all of them do, the last one stays free. */
static void zk__fix_faces(zk__nm_t *s)
{
    const zk_nm_work_t *w = s->w;
    int kept = 0;
    for (int k = 0; k < s->nf; k++) {
        int j = s->free_[k], on = 1;
        double b = w->u[0][j];
        if (b != 0.0 && b != 1.0) on = 0;
        for (int i = 1; on && i <= s->nf; i++)
            if (w->u[i][j] != b) on = 0;
        if (!on || (kept == 0 && k == s->nf - 1)) s->free_[kept++] = j;
    }
    s->nf = kept;
}

static void zk__free_all(zk__nm_t *s)
{
    s->nf = s->d;
    for (int i = 0; i < s->d; i++) s->free_[i] = i;
}

/* One Nelder-Mead run from the current simplex until it converges (1),
 * degenerates (2) or the budget stops it (0). Coordinates not free keep
 * vertex 0's value (all vertices share them). */
static int zk__run(zk__nm_t *s)
{
    zk_nm_work_t *w = s->w;
    int nf = s->nf;
    size_t sz = (size_t)s->d * sizeof(double);
    /* Gao and Han's adaptive coefficients for the current dimension */
    const double n = nf, ar = 1.0, be = 1.0 + 2.0 / n, ga = 0.75 - 0.5 / n, de = 1.0 - 1.0 / n;
    double c[ZK_NM_MAX_DIM], xr[ZK_NM_MAX_DIM], xe[ZK_NM_MAX_DIM], xc[ZK_NM_MAX_DIM];
    double fr, fe, fc;
    for (;;) {
        if (zk__converged(s)) return 1;
        if (zk__degenerate(s)) return 2;
        memcpy(c, w->u[0], sz);
        for (int k = 0; k < nf; k++) {
            int j = s->free_[k];
            double sum = 0;
            for (int i = 0; i < nf; i++) sum += w->u[i][j];
            c[j] = sum / n;
        }
        memcpy(xr, c, sz);
        memcpy(xe, c, sz);
        memcpy(xc, c, sz);
        for (int k = 0; k < nf; k++) {
            int j = s->free_[k];
            xr[j] = c[j] + ar * (c[j] - w->u[nf][j]);
        }
        if (zk__eval(s, xr, &fr)) return 0;
        if (fr < w->fu[0]) {
            for (int k = 0; k < nf; k++) {
                int j = s->free_[k];
                xe[j] = c[j] + be * (xr[j] - c[j]);
            }
            if (zk__eval(s, xe, &fe)) return 0;
            if (fe < fr) { memcpy(w->u[nf], xe, sz); w->fu[nf] = fe; }
            else { memcpy(w->u[nf], xr, sz); w->fu[nf] = fr; }
        } else if (fr < w->fu[nf - 1]) {
            memcpy(w->u[nf], xr, sz);
            w->fu[nf] = fr;
        } else {
            int outside = fr < w->fu[nf];
            for (int k = 0; k < nf; k++) {
                int j = s->free_[k];
                xc[j] = outside ? c[j] + ga * (xr[j] - c[j]) : c[j] + ga * (w->u[nf][j] - c[j]);
            }
            if (zk__eval(s, xc, &fc)) return 0;
            if (outside ? fc <= fr : fc < w->fu[nf]) {
                memcpy(w->u[nf], xc, sz);
                w->fu[nf] = fc;
            } else {
                for (int i = 1; i <= nf; i++) {
                    for (int k = 0; k < nf; k++) {
                        int j = s->free_[k];
                        w->u[i][j] = w->u[0][j] + de * (w->u[i][j] - w->u[0][j]);
                    }
                    if (zk__eval(s, w->u[i], &w->fu[i])) return 0;
                }
            }
        }
        zk__sort(s);
    }
}

/* A configuration zk_nm_minimize can run (1), else 0. */
static int zk__config_ok(const zk_nm_config_t *cfg)
{
    int d = cfg->dim;
    if (d < 1 || d > ZK_NM_MAX_DIM || cfg->max_feval < 1 || cfg->n_seeds < 0 ||
        cfg->n_seeds > ZK_NM_MAX_SEEDS || !(cfg->xtol >= 0) || !(cfg->ftol >= 0) ||
        isnan(cfg->time_limit_s) || isnan(cfg->step) || (cfg->have_f0 && (!cfg->x0 || isnan(cfg->f0))))
        return 0;
    for (int i = 0; i < d; i++)
        if (!isfinite(cfg->lo[i]) || !isfinite(cfg->hi[i]) || !(cfg->lo[i] <= cfg->hi[i]) ||
            (cfg->x0 && !isfinite(cfg->x0[i])))
            return 0;
    return 1;
}

/* x0 with its known value f0: the first seed, the cache and the best
 * point primed instead of an evaluation. */
static void zk__prime_f0(zk__nm_t *s)
{
    const zk_nm_config_t *cfg = s->cfg;
    zk_nm_work_t *w = s->w;
    int d = s->d;
    for (int i = 0; i < d; i++)
        w->seed_u[0][i] = w->seed_u[0][i] < 0 ? 0 : (w->seed_u[0][i] > 1 ? 1 : w->seed_u[0][i]);
    w->seed_f[0] = cfg->f0;
    memcpy(w->cache_u[0], w->seed_u[0], (size_t)d * sizeof(double));
    w->cache_f[0] = cfg->f0;
    w->cache_n = w->cache_next = 1;
    s->res->f = cfg->f0;
    memcpy(s->best_u, w->seed_u[0], (size_t)d * sizeof(double));
    for (int i = 0; i < d; i++)
        s->res->x[i] = fmin(cfg->lo[i] + s->best_u[i] * (cfg->hi[i] - cfg->lo[i]), cfg->hi[i]);
}

/* The starting points: x0 (evaluated, or primed with f0), else the seeds.
 * Returns how many there are in w->seed_u / seed_f. */
static int zk__start_points(zk__nm_t *s)
{
    const zk_nm_config_t *cfg = s->cfg;
    zk_nm_work_t *w = s->w;
    int d = s->d;
    if (!cfg->x0) return zk__seeds(s, cfg->n_seeds ? cfg->n_seeds : zk_nm_default_seeds(d, cfg->max_feval));
    for (int i = 0; i < d; i++) {
        double span = cfg->hi[i] - cfg->lo[i];
        w->seed_u[0][i] = span > 0 ? (cfg->x0[i] - cfg->lo[i]) / span : 0.0;
    }
    if (cfg->have_f0) {
        zk__prime_f0(s);
        return 1;
    }
    return zk__eval(s, w->seed_u[0], &w->seed_f[0]) ? 0 : 1;
}

/* Nelder-Mead from the best of the got start points: runs, face fixing
 * and the one restart until converged twice, stuck or stopped. 1 when a
 * simplex converged. */
static int zk__search(zk__nm_t *s, int got)
{
    const zk_nm_config_t *cfg = s->cfg;
    zk_nm_work_t *w = s->w;
    zk_nm_result_t *res = s->res;
    int d = s->d;
    /* start from the best seed (the first on ties) */
    int b = 0;
    for (int j = 1; j < got; j++)
        if (w->seed_f[j] < w->seed_f[b]) b = j;
    double h = cfg->x0 ? (cfg->step > 0 ? cfg->step : 0.1) : 0.5 * pow((double)got, -1.0 / d);
    double u0[ZK_NM_MAX_DIM];
    memcpy(u0, w->seed_u[b], (size_t)d * sizeof *u0);
    int converged = 0, restarted = 0, idle = 0, mark = zk__used(s);
    if (zk__simplex(s, u0, w->seed_f[b], h)) return 0;
    for (;;) {
        int r = zk__run(s);
        /* two rebuild-and-run rounds with no new evaluation: nothing
         * more to learn (everything asked was cached) */
        idle = zk__used(s) == mark ? idle + 1 : 0;
        mark = zk__used(s);
        if (idle >= 2) break;
        if (r == 0) break;
        int left = s->b->max_feval - s->b->fevals;
        double hs = h;
        if (r == 1) {
            converged = 1;
            if (restarted || left < d + 2) break;
            restarted = 1;
            res->restarts = 1;
            zk__free_all(s);
        } else {
            /* flattened: fix the faces it lies on, rebuild at its size */
            hs = fmin(h, fmax(2.0 * zk__spread(s), 10.0 * cfg->xtol));
            zk__fix_faces(s);
            if (left < s->nf + 1) break;
        }
        memcpy(u0, s->best_u, (size_t)d * sizeof *u0);
        if (zk__simplex(s, u0, res->f, hs)) break;
    }
    return converged;
}

zk_status zk_nm_minimize(const zk_nm_config_t *cfg, zk_nm_fn f, void *ctx,
                         zk_nm_work_t *w, zk_nm_result_t *res)
{
    if (!cfg || !f || !w || !res) return ZK_EINVAL;
    if (!zk__config_ok(cfg)) return ZK_ERANGE;
    memset(res, 0, sizeof *res);
    res->f = INFINITY;
    w->cache_n = w->cache_next = 0;
    zk__nm_t s;
    memset(&s, 0, sizeof s);
    s.cfg = cfg; s.fn = f; s.ctx = ctx; s.w = w; s.res = res; s.d = cfg->dim;
    zk__free_all(&s);
    if (cfg->books) {
        s.b = cfg->books;
    } else {
        s.b = &s.own;
        zk_nm_books_init(s.b, cfg->max_feval, cfg->time_limit_s, cfg->clock, cfg->clock_ctx);
    }
    s.b->stop = 0;
    s.fevals0 = s.b->fevals;
    int got = zk__start_points(&s);
    res->seeds = got;
    int converged = got > 0 && zk__search(&s, got);
    res->fevals = zk__used(&s);
    res->status = converged ? ZK_NM_CONVERGED : (s.b->stop ? s.b->stop : ZK_NM_BUDGET);
    return ZK_OK;
}
