/* tests/test_nm.c - the generic bounded Nelder-Mead on its own: known
 * minima inside the box and on a bound, a box-constrained Rosenbrock, a
 * multimodal function, the evaluation cap (counting wrapper), the cache,
 * the deadline (a fake clock and a real slow function), determinism and
 * bad configurations. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "zednik/nm.h"

typedef struct counter_t {
    int calls;
    double c[ZK_NM_MAX_DIM];
    double now;       /* fake clock */
    double per_call;  /* fake seconds per call */
    double real_sleep;
    int dim;          /* coordinates quad reads (0: 3) */
} counter_t;

static double quad(void *ctx, const double *x)
{
    counter_t *k = ctx;
    k->calls++;
    k->now += k->per_call;
    if (k->real_sleep > 0) {
        struct timespec ts = {0, (long)(k->real_sleep * 1e9)};
        nanosleep(&ts, NULL);
    }
    double s = 0;
    for (int i = 0; i < (k->dim ? k->dim : 3); i++) s += (i + 1) * (x[i] - k->c[i]) * (x[i] - k->c[i]);
    return s;
}

static double fake_clock(void *ctx) { return ((counter_t *)ctx)->now; }

static zk_nm_work_t W;

static void test_quadratic_inside_and_on_bound(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 3, 400);
    for (int i = 0; i < 3; i++) { cfg.lo[i] = -2; cfg.hi[i] = 3; }
    counter_t k = {.c = {0.3, -1.2, 2.1}};
    zk_nm_result_t r;
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_OK);
    for (int i = 0; i < 3; i++) assert_true(fabs(r.x[i] - k.c[i]) < 1e-3);
    assert_int_equal(k.calls, r.fevals);
    assert_true(r.fevals <= 400);
    /* minimum outside: the answer sits on the bound */
    counter_t k2 = {.c = {5.0, -1.0, -7.0}};
    cfg.max_feval = 800; /* a corner: two faces to find */
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k2, &W, &r), ZK_OK);
    assert_true(fabs(r.x[0] - 3.0) < 1e-6);
    assert_true(fabs(r.x[1] + 1.0) < 1e-3);
    assert_true(fabs(r.x[2] + 2.0) < 1e-6);
    assert_int_equal(r.status, ZK_NM_CONVERGED);
    assert_true(r.fevals < 800);
}

static double rosen(void *ctx, const double *x)
{
    ((counter_t *)ctx)->calls++;
    double a = 1 - x[0], b = x[1] - x[0] * x[0];
    return a * a + 100 * b * b;
}

static void test_rosenbrock(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 2, 600);
    cfg.lo[0] = cfg.lo[1] = -2;
    cfg.hi[0] = 2;
    cfg.hi[1] = 1.5; /* the valley crosses the box; the minimum (1, 1) is inside */
    cfg.xtol = 1e-7;
    cfg.ftol = 1e-14;
    counter_t k = {0};
    zk_nm_result_t r;
    assert_int_equal(zk_nm_minimize(&cfg, rosen, &k, &W, &r), ZK_OK);
    if (!(fabs(r.x[0] - 1) < 1e-3 && fabs(r.x[1] - 1) < 2e-3))
        fail_msg("rosenbrock ended at (%g, %g) f %g after %d", r.x[0], r.x[1], r.f, r.fevals);
    assert_true(r.fevals <= 600);
}

/* Rastrigin, shifted: local minima near s + integers, the global one at s
 * = (0.1, -0.2); each of a 5 x 5 grid of seeds (cell centres -2 .. 2) sits
 * in its own basin, and the grid ranks the basins right. */
static double rastrigin(void *ctx, const double *x)
{
    ((counter_t *)ctx)->calls++;
    static const double sft[2] = {0.1, -0.2};
    double f = 0;
    for (int i = 0; i < 2; i++) {
        double d = x[i] - sft[i];
        f += d * d + 10.0 * (1 - cos(2 * M_PI * d));
    }
    return f;
}

static void test_multimodal(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 2, 120);
    cfg.lo[0] = cfg.lo[1] = -2.5;
    cfg.hi[0] = cfg.hi[1] = 2.5;
    cfg.n_seeds = 25;
    counter_t k = {0};
    zk_nm_result_t r;
    assert_int_equal(zk_nm_minimize(&cfg, rastrigin, &k, &W, &r), ZK_OK);
    assert_int_equal(r.seeds, 25);
    if (!(fabs(r.x[0] - 0.1) < 1e-3 && fabs(r.x[1] + 0.2) < 1e-3))
        fail_msg("ended at (%g, %g), f %g", r.x[0], r.x[1], r.f);
    /* started in a far basin without seeds, it stays in a local minimum */
    double x0[2] = {2.0, 2.0};
    cfg.x0 = x0;
    cfg.step = 0.05;
    zk_nm_minimize(&cfg, rastrigin, &k, &W, &r);
    assert_true(r.f > 1.0);
    assert_true(fabs(r.x[0] - 2.1) < 0.1 && fabs(r.x[1] - 1.8) < 0.1);
}

/* A start whose value is known is not paid for again. */
static double at_x0;
static int x0_calls;
static double quad_x0(void *ctx, const double *x)
{
    if (x[0] == at_x0) x0_calls++;
    return quad(ctx, x);
}

static void test_known_start(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 2, 30);
    cfg.lo[0] = cfg.lo[1] = -1;
    double x0[2] = {0.25, -0.5};
    at_x0 = x0[0];
    cfg.x0 = x0;
    cfg.have_f0 = 1;
    counter_t k = {.c = {0.3, -0.4}, .dim = 2};
    cfg.f0 = quad(&k, x0);
    k.calls = 0;
    x0_calls = 0;
    zk_nm_result_t r;
    assert_int_equal(zk_nm_minimize(&cfg, quad_x0, &k, &W, &r), ZK_OK);
    assert_int_equal(k.calls, r.fevals);
    assert_true(r.fevals <= 30);
    assert_true(r.f <= cfg.f0);
    /* x0 itself was never asked again (the simplex's first vertex moves
     * coordinate 0 away, the others keep it: those are not x0) */
    x0_calls = 0;
    cfg.max_feval = 1;
    k.calls = 0;
    zk_nm_minimize(&cfg, quad_x0, &k, &W, &r);
    assert_true(k.calls <= 1);
    assert_true(r.f <= cfg.f0);
    cfg.have_f0 = 1;
    cfg.x0 = NULL;
    assert_int_equal(zk_nm_minimize(&cfg, quad_x0, &k, &W, &r), ZK_ERANGE);
}

static void test_budget_cap(void **st)
{
    (void)st;
    for (int budget = 1; budget <= 70; budget++) {
        for (int dim = 1; dim <= 3; dim++) {
            zk_nm_config_t cfg;
            zk_nm_defaults(&cfg, dim, budget);
            for (int i = 0; i < dim; i++) { cfg.lo[i] = -1; cfg.hi[i] = 1; }
            counter_t k = {.c = {0.9, -0.9, 0.2}, .dim = dim};
            zk_nm_result_t r;
            assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_OK);
            assert_true(k.calls <= budget);
            assert_int_equal(k.calls, r.fevals);
            assert_true(isfinite(r.f));
            /* not converged: the budget is used up but for less than one
             * simplex rebuild */
            if (r.status != ZK_NM_CONVERGED) assert_true(budget - r.fevals <= dim);
        }
    }
}

static void test_cache_on_bounds(void **st)
{
    (void)st;
    /* the minimum in a corner: projection repeats points, the cache
     * answers them without an evaluation */
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 3, 300);
    for (int i = 0; i < 3; i++) { cfg.lo[i] = 0; cfg.hi[i] = 1; }
    counter_t k = {.c = {-5, -5, -5}};
    zk_nm_result_t r;
    zk_nm_minimize(&cfg, quad, &k, &W, &r);
    assert_int_equal(k.calls, r.fevals);
    for (int i = 0; i < 3; i++) assert_true(r.x[i] == 0.0); /* the faces are fixed */
    assert_int_equal(r.status, ZK_NM_CONVERGED);
    assert_true(r.fevals < 300);
}

static void test_deadline(void **st)
{
    (void)st;
    /* fake clock: 0.03 s per evaluation, limit 0.1 s: the first call is
     * made (no slowest yet), then 0.03 + 0.03 <= 0.1, 0.06 + 0.03 <= 0.1,
     * 0.09 + 0.03 > 0.1 stops: exactly 3 evaluations */
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 2, 50);
    cfg.lo[0] = cfg.lo[1] = -1;
    cfg.time_limit_s = 0.1;
    counter_t k = {.per_call = 0.03, .dim = 2};
    cfg.clock = fake_clock;
    cfg.clock_ctx = &k;
    zk_nm_result_t r;
    zk_nm_minimize(&cfg, quad, &k, &W, &r);
    assert_int_equal(r.fevals, 3);
    assert_int_equal(r.status, ZK_NM_DEADLINE);
    assert_true(k.now <= 0.1 + 1e-12);
    /* a real slow function on CLOCK_MONOTONIC: 5 ms per call, 60 ms */
    counter_t s = {.real_sleep = 0.005, .dim = 2};
    zk_nm_config_t c2;
    zk_nm_defaults(&c2, 2, 1000);
    c2.lo[0] = c2.lo[1] = -1;
    c2.time_limit_s = 0.06;
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    zk_nm_minimize(&c2, quad, &s, &W, &r);
    clock_gettime(CLOCK_MONOTONIC, &b);
    double el = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
    assert_int_equal(r.status, ZK_NM_DEADLINE);
    assert_true(r.fevals >= 1 && r.fevals < 1000);
    /* the stop rule keeps the run inside the limit unless one call is
     * itself slower than predicted (scheduling noise under valgrind) */
    assert_true(el < 0.06 + 0.05);
}

static void test_determinism(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 2, 80);
    cfg.lo[0] = -2; cfg.hi[0] = 2; cfg.lo[1] = -2; cfg.hi[1] = 1.5;
    zk_nm_result_t r1, r2;
    counter_t k = {0};
    zk_nm_minimize(&cfg, rosen, &k, &W, &r1);
    memset(&W, 0xab, sizeof W); /* the scratch's old contents must not matter */
    zk_nm_minimize(&cfg, rosen, &k, &W, &r2);
    assert_memory_equal(&r1, &r2, sizeof r1);
}

static void test_bad_config(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_result_t r;
    counter_t k = {0};
    zk_nm_defaults(&cfg, 0, 10);
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_ERANGE);
    zk_nm_defaults(&cfg, ZK_NM_MAX_DIM + 1, 10);
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_ERANGE);
    zk_nm_defaults(&cfg, 2, 0);
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_ERANGE);
    zk_nm_defaults(&cfg, 2, 10);
    cfg.lo[1] = 2; /* > hi */
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_ERANGE);
    cfg.lo[1] = NAN;
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_ERANGE);
    zk_nm_defaults(&cfg, 2, 10);
    cfg.n_seeds = ZK_NM_MAX_SEEDS + 1;
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_ERANGE);
    assert_int_equal(zk_nm_minimize(NULL, quad, &k, &W, &r), ZK_EINVAL);
    assert_int_equal(k.calls, 0);
    /* a fixed coordinate (lo == hi) is fine */
    zk_nm_defaults(&cfg, 2, 100);
    cfg.lo[0] = cfg.hi[0] = 0.5;
    cfg.lo[1] = -1;
    counter_t q = {.c = {0, 0.25, 0}, .dim = 2};
    assert_int_equal(zk_nm_minimize(&cfg, quad, &q, &W, &r), ZK_OK);
    assert_true(r.x[0] == 0.5 && fabs(r.x[1] - 0.25) < 1e-3);
}

/* f is +inf (or NaN) everywhere: the result is still an evaluated point
 * inside the box (it was x = 0, outside [-1, -0.5], never evaluated). */
typedef struct inf_ctx_t { double value; int calls; double first[ZK_NM_MAX_DIM]; int dim; } inf_ctx_t;
static double always(void *ctx, const double *x)
{
    inf_ctx_t *c = ctx;
    if (c->calls++ == 0) memcpy(c->first, x, (size_t)c->dim * sizeof *x);
    return c->value;
}

static void test_nowhere_finite(void **st)
{
    (void)st;
    const double values[] = {INFINITY, NAN};
    for (int v = 0; v < 2; v++)
        for (int dim = 1; dim <= 3; dim++)
            for (int budget = 1; budget <= 20; budget += 3) {
                zk_nm_config_t cfg;
                zk_nm_defaults(&cfg, dim, budget);
                for (int i = 0; i < dim; i++) { cfg.lo[i] = -1; cfg.hi[i] = -0.5; }
                inf_ctx_t c = {.value = values[v], .dim = dim};
                zk_nm_result_t r;
                assert_int_equal(zk_nm_minimize(&cfg, always, &c, &W, &r), ZK_OK);
                assert_true(r.fevals >= 1 && r.fevals == c.calls);
                assert_true(isinf(r.f) && r.f > 0); /* NaN counts as +inf */
                for (int i = 0; i < dim; i++) {
                    assert_true(r.x[i] >= -1 && r.x[i] <= -0.5);
                    assert_true(r.x[i] == c.first[i]); /* the first point evaluated */
                }
            }
}

/* Every point asked for lies in the box: -0.1 + 1 * (0.3 - -0.1) rounds
 * to 0.30000000000000004, past hi, and was evaluated and returned. */
typedef struct edge_ctx_t { double lo, hi; int outside; } edge_ctx_t;
static double rising(void *ctx, const double *x)
{
    edge_ctx_t *c = ctx;
    if (!(x[0] >= c->lo && x[0] <= c->hi)) c->outside++;
    return -x[0]; /* minimum on the upper bound */
}

static void test_box_rounding(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 1, 40);
    cfg.lo[0] = -0.1;
    cfg.hi[0] = 0.3;
    edge_ctx_t c = {-0.1, 0.3, 0};
    zk_nm_result_t r;
    assert_int_equal(zk_nm_minimize(&cfg, rising, &c, &W, &r), ZK_OK);
    assert_int_equal(c.outside, 0);
    assert_true(r.x[0] == 0.3);
}

/* A caller's books (zk_nm_books_t): Nelder-Mead counts into them, so the
 * run has one count, one deadline from the caller's start and one halt
 * flag; res->fevals is this call's share. */
static void test_callers_books(void **st)
{
    (void)st;
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 2, 1); /* ignored: the books hold the budget */
    cfg.lo[0] = cfg.lo[1] = -1;
    counter_t k = {.c = {0.2, -0.3}, .dim = 2};
    zk_nm_books_t b;
    zk_nm_books_init(&b, 12, 0, fake_clock, &k);
    b.fevals = 4; /* the caller's own evaluations came first */
    cfg.books = &b;
    zk_nm_result_t r;
    assert_int_equal(zk_nm_minimize(&cfg, quad, &k, &W, &r), ZK_OK);
    assert_int_equal(b.fevals, 12);
    assert_int_equal(r.fevals, 8);
    assert_int_equal(k.calls, 8);
    assert_int_equal(r.status, ZK_NM_BUDGET);
    assert_int_equal(b.stop, ZK_NM_BUDGET);
    /* the deadline counts from the books' t0 with their slowest (binary
     * fractions, exact): 0.25 s per call, 0.5 s elapsed before the call,
     * limit 1.5 s, slowest 0.25 so far: starts at 0.5, 0.75, 1.0 and 1.25
     * (1.25 + 0.25 <= 1.5) run, 1.5 + 0.25 stops: 4 evaluations */
    counter_t kd = {.c = {0.2, -0.3}, .dim = 2, .now = 0.5, .per_call = 0.25};
    zk_nm_books_init(&b, 100, 1.5, fake_clock, &kd);
    b.t0 = 0;
    b.slowest = 0.25;
    assert_int_equal(zk_nm_minimize(&cfg, quad, &kd, &W, &r), ZK_OK);
    assert_int_equal(r.status, ZK_NM_DEADLINE);
    assert_int_equal(r.fevals, 4);
    assert_int_equal(b.fevals, 4);
    /* halted before the call: stopped, nothing evaluated */
    counter_t kh = {.c = {0.2, -0.3}, .dim = 2};
    zk_nm_books_init(&b, 100, 0, fake_clock, &kh);
    b.halted = 1;
    assert_int_equal(zk_nm_minimize(&cfg, quad, &kh, &W, &r), ZK_OK);
    assert_int_equal(r.status, ZK_NM_STOPPED);
    assert_int_equal(kh.calls, 0);
    assert_int_equal(r.seeds, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quadratic_inside_and_on_bound),
        cmocka_unit_test(test_rosenbrock),
        cmocka_unit_test(test_multimodal),
        cmocka_unit_test(test_known_start),
        cmocka_unit_test(test_budget_cap),
        cmocka_unit_test(test_cache_on_bounds),
        cmocka_unit_test(test_deadline),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_bad_config),
        cmocka_unit_test(test_nowhere_finite),
        cmocka_unit_test(test_box_rounding),
        cmocka_unit_test(test_callers_books),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
