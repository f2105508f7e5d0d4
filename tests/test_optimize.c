/* tests/test_optimize.c - zk_optimize on the wall study's brick cycles:
 * the evaluation cap, answers inside the intervals, joint paths that reach
 * their poses, determinism bit for bit, the trace, the seeding beating the
 * baseline, the error answers (unreachable pose, empty interval,
 * infeasible, no time), and clearance (SPEC 10.3: a track region carved by
 * obstacles, a margin nothing meets, criterion 6 and its weight, a joint
 * move's swing, and without obstacles every number as before). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/json_io.h"
#include "testutil.h"
#include "jobs/job.h"

static zk_model_t M;
static zk_workspace_t WS;
static zk_request_t REQ[12];
static zk_job_t JOB; /* the shipped section-8 job */
static zk_response_t A, B;

static int trace_n, trace_last;
static int trace(void *ctx, int k, const double *t, double f)
{
    (void)ctx; (void)t;
    assert_true(isfinite(f));
    assert_int_equal(k, trace_last + 1);
    trace_last = k;
    trace_n++;
    return 0;
}
static const zk_optimize_hooks_t TRACE = {.progress = trace};

/* Cycles 1-8 (row 1, right pallet) and 41-44 (the left pallet: 4 groups). */
static int setup(void **st)
{
    (void)st;
    zk_model_nominal(&M);
    static const int pick[12] = {1, 2, 3, 4, 5, 6, 7, 8, 41, 42, 43, 44};
    double prev[ZK_NJ];
    int have = 0;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_section8(&JOB, msg, sizeof msg), 0);
    for (int c = 1, i = 0; c <= 44; c++) {
        zk_request_t r;
        assert_int_equal(zk_job_request(&JOB, &M, c, have ? prev : NULL, 0, &r, msg, sizeof msg), 0);
        if (i < 12 && pick[i] == c) REQ[i++] = r;
        /* chain on the baseline, cheap and deterministic */
        double t[ZK_MAX_GROUPS];
        assert_int_equal(zk_optimize_prepare(&M, &r, &WS, &A), ZK_OK);
        zk_job_baseline(&JOB, c, WS.box, t);
        zk_response_at(&WS, t, &A);
        memcpy(prev, A.path[A.n_path - 1], sizeof prev);
        have = 1;
    }
    return 0;
}

static int teardown(void **st)
{
    (void)st;
    zk_job_free(&JOB);
    return 0;
}

static void test_cycles(void **st)
{
    (void)st;
    double better = 0;
    for (int i = 0; i < 12; i++) {
        zk_request_t r = REQ[i];
        trace_n = trace_last = 0;
        zk_status s = zk_optimize_with(&M, &r, &WS, &TRACE, &A);
        if (s) fail_msg("request %d: %s", i, A.message);
        assert_true(A.status == ZK_RESULT_BUDGET || A.status == ZK_RESULT_CONVERGED);
        assert_int_equal(A.converged, A.status == ZK_RESULT_CONVERGED);
        assert_true(A.fevals <= 50 && A.fevals >= 1);
        assert_int_equal(trace_n, A.fevals);
        assert_int_equal(A.infeasible, 0);
        for (int g = 0; g < A.n_groups; g++)
            assert_true(A.solutions[g] >= A.intervals[g][0] && A.solutions[g] <= A.intervals[g][1]);
        /* the path: start first, every point reaches its target */
        assert_memory_equal(A.path[0] + 1, r.seed, sizeof r.seed);
        for (int k = 1; k < A.n_path; k++) {
            zk_tf_t f;
            zk_fk_tool(&M, A.path[k], &f);
            assert_true(zk_tf_pos_err(&f, &WS.plan.target[k]) < 1e-9);
            assert_true(zk_tf_rot_err(&f, &WS.plan.target[k]) < 1e-9);
            assert_true(A.path[k][0] == zk_path_track(&WS.plan, k, A.solutions));
        }
        /* the reported loss is the loss at the solution */
        double crit[ZK_NCRIT];
        assert_true(zk_loss_at(&WS, A.solutions, crit, NULL) == A.loss);
        /* same request, same answer, bit for bit (elapsed aside) */
        zk_request_t r2 = REQ[i];
        zk_optimize(&M, &r2, &WS, &B);
        B.elapsed_s = A.elapsed_s;
        assert_memory_equal(&A, &B, sizeof A);
        /* better than the baseline rule */
        double t[ZK_MAX_GROUPS];
        zk_job_baseline(&JOB, i < 8 ? i + 1 : 33 + i, WS.box, t);
        double base = zk_loss_at(&WS, t, crit, NULL);
        assert_true(A.loss <= base);
        better += (base - A.loss) / base;
    }
    assert_true(better / 12 > 0.05); /* on average clearly better */
}

static void test_budgets(void **st)
{
    (void)st;
    static const int budgets[] = {1, 2, 3, 8, 9, 10, 11, 17, 50, 120};
    for (size_t b = 0; b < sizeof budgets / sizeof budgets[0]; b++)
        for (int i = 7; i < 10; i++) {
            zk_request_t r = REQ[i];
            r.max_feval = budgets[b];
            trace_n = trace_last = 0;
            assert_int_equal(zk_optimize_with(&M, &r, &WS, &TRACE, &A), ZK_OK);
            assert_true(A.fevals <= budgets[b]);
            assert_int_equal(trace_n, A.fevals);
            if (!A.converged) assert_true(budgets[b] - A.fevals <= r.n_groups);
        }
}

static void test_errors(void **st)
{
    (void)st;
    /* a pose no track position reaches: named, not its group */
    zk_request_t r = REQ[0];
    r.poses[2].p[1] = -4.5;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EUNREACHABLE);
    assert_int_equal(A.status, ZK_EUNREACHABLE);
    assert_int_equal(A.converged, 0);
    assert_non_null(strstr(A.message, "poses[2]: out of reach from every track position"));
    assert_int_equal(A.n_path, 0);
    /* poses each reachable, never together: the group's empty interval
     * (the pick's first pose moved past the track's +x end, its last
     * past the -x end) */
    r = REQ[0];
    r.poses[1].p[0] = 3.5;
    r.poses[3].p[0] = -2.3;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EEMPTY);
    assert_int_equal(A.status, ZK_EEMPTY);
    assert_non_null(strstr(A.message, "group_sizes[0]: the group can stand nowhere"));
    /* invalid input answers with the field */
    r = REQ[0];
    r.weights[2] = -1;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_ERANGE);
    assert_non_null(strstr(A.message, "criteria_coefficients[2]"));
    /* inside the interval but never admissible: the cable forbids the
     * orientation everywhere on the track */
    r = REQ[0];
    zk_pose_t bad = {{1.6, 0, 1.2}, {0, 0, 1, 0}};
    r.poses[r.n_poses - 1] = bad;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EINFEASIBLE);
    assert_true(A.infeasible > 0 && A.loss >= 1e9);
    assert_true(A.fevals >= 1 && A.n_path > 0);
    /* no time for a single evaluation */
    r = REQ[0];
    r.time_limit_s = 1e-12;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_ERANGE);
    assert_non_null(strstr(A.message, "time_limit_s"));
    assert_int_equal(A.fevals, 0);
}

/* An infeasible answer names its points (path index, pose or entry point,
 * group; at most 3, then "and N more"); when the approximate intervals
 * (SPEC 4) are wider than where IK is admissible it says to try the exact
 * ones: a tool-up pose at (0.5, -1.8, 1.5) is infeasible in the
 * approximate box and converges in the exact one. */
static void test_infeasible_named(void **st)
{
    (void)st;
    const double s = 0.7071067811865476;
    zk_request_t r;
    zk_request_defaults(&r, &M);
    r.n_poses = 2;
    r.poses[0] = (zk_pose_t){{2.14, 0, 2.556}, {0, s, 0, s}};
    r.poses[1] = (zk_pose_t){{0.5, -1.8, 1.5}, {1, 0, 0, 0}}; /* tool z up */
    r.n_groups = r.n_lin = 1;
    r.group_sizes[0] = 1;
    r.lin_interpolation[0] = 1;
    r.has_seed = 1;
    memset(r.seed, 0, sizeof r.seed);
    zk_request_t ex = r;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EINFEASIBLE);
    assert_int_equal(A.infeasible, 1);
    assert_string_equal(A.message, "1 path point without an admissible IK solution at the best t found: "
                                   "path[6] = poses[1] of group 0; the approximate intervals of SPEC 4 are "
                                   "wider than where IK is admissible (group 0: [-1.132, -1.03735]): "
                                   "try exact_intervals true");
    ex.exact_intervals = 1;
    assert_int_equal(zk_optimize(&M, &ex, &WS, &B), ZK_OK);
    assert_int_equal(B.status, ZK_RESULT_CONVERGED);
    assert_int_equal(B.infeasible, 0);
    zk_assert_near(B.solutions[0], -1.108, 1e-3, "the exact box's optimum");
    /* four points (an entry point among them): three named, one counted;
     * no hint where no track value is admissible (the cable) */
    r = REQ[0];
    for (int i = 9; i <= 11; i++) r.poses[i] = (zk_pose_t){{1.6, 0, 1.2}, {0, 0, 1, 0}};
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EINFEASIBLE);
    assert_int_equal(A.infeasible, 4);
    assert_string_equal(A.message, "4 path points without an admissible IK solution at the best t found: "
                                   "path[18] = entry point 5 of group 2, path[19] = poses[9] of group 2, "
                                   "path[20] = poses[10] of group 2, and 1 more");
    /* the named points are the infeasible ones of the answer's path */
    assert_int_equal(WS.plan.pose[18], -5);
    assert_int_equal(WS.plan.group[18], 2);
    assert_int_equal(WS.feasible[18] + WS.feasible[19] + WS.feasible[20] + WS.feasible[21], 0);
}

/* The answer labels its path (SPEC 5.1): the wall's first cycle has a
 * joint move into group 0 (3 poses, no entry points) and straight entry
 * lines of 5 points into groups 1 (5 poses) and 2 (3 poses). */
static void test_path_labels(void **st)
{
    (void)st;
    zk_request_t r = REQ[0];
    assert_true(!r.lin_interpolation[0] && r.lin_interpolation[1] && r.lin_interpolation[2]);
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
    static const short grp[22] = {-1, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2};
    static const short pose[22] = {0, 1, 2, 3, -1, -2, -3, -4, -5, 4, 5, 6, 7, 8,
                                   -1, -2, -3, -4, -5, 9, 10, 11};
    assert_int_equal(A.n_path, 22);
    assert_memory_equal(A.path_group, grp, sizeof grp);
    assert_memory_equal(A.path_pose, pose, sizeof pose);
    /* every pose point's joints reach that request pose */
    for (int k = 0; k < A.n_path; k++) {
        if (A.path_pose[k] < 0 || k == 0) continue;
        zk_tf_t f, want;
        zk_fk_tool(&M, A.path[k], &f);
        zk_tf_from_pose(&r.poses[A.path_pose[k]], &want);
        assert_true(zk_tf_pos_err(&f, &want) < 1e-9);
    }
    /* no interpolation points: only the start and the poses */
    r = REQ[0];
    r.interpolation_points = 0;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
    assert_int_equal(A.n_path, r.n_poses);
    for (int k = 0; k < A.n_path; k++) assert_int_equal(A.path_pose[k], k);
    /* an error answer has no path and no labels */
    r = REQ[0];
    r.max_feval = 0;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_ERANGE);
    assert_int_equal(A.n_path, 0);
}

/* The workspace needs no zeroing: garbage in every byte (a fresh malloc
 * under MALLOC_PERTURB_) gives the same answer bit for bit. */
static void test_dirty_workspace(void **st)
{
    (void)st;
    static zk_workspace_t dirty;
    for (int i = 0; i < 3; i++) {
        zk_request_t r = REQ[i * 4], r2 = REQ[i * 4];
        memset(&WS, 0, sizeof WS);
        assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
        memset(&dirty, 0xA5, sizeof dirty);
        memset(&B, 0x5A, sizeof B);
        assert_int_equal(zk_optimize(&M, &r2, &dirty, &B), ZK_OK);
        B.elapsed_s = A.elapsed_s;
        assert_memory_equal(&A, &B, sizeof A);
    }
}

/* A progress hook that asks to stop at evaluation stop_at. */
static int stop_at, stop_calls;
static int stopper(void *ctx, int k, const double *t, double f)
{
    (void)ctx; (void)t; (void)f;
    stop_calls++;
    return k >= stop_at;
}

static void test_stop_hook(void **st)
{
    (void)st;
    static const int at[] = {1, 5, 8, 9, 12, 30};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        zk_request_t r = REQ[8]; /* 4 groups: diagonal, recombination, NM */
        stop_at = at[i];
        stop_calls = 0;
        zk_optimize_hooks_t h = {.progress = stopper, .stop_message = "stopped by SIGTERM"};
        assert_int_equal(zk_optimize_with(&M, &r, &WS, &h, &A), ZK_OK);
        assert_int_equal(A.fevals, at[i]);
        assert_int_equal(stop_calls, at[i]);
        assert_int_equal(A.status, ZK_RESULT_BUDGET);
        assert_string_equal(A.message, "stopped by SIGTERM");
        for (int g = 0; g < A.n_groups; g++)
            assert_true(A.solutions[g] >= A.intervals[g][0] && A.solutions[g] <= A.intervals[g][1]);
        double crit[ZK_NCRIT];
        assert_true(zk_loss_at(&WS, A.solutions, crit, NULL) == A.loss);
    }
    /* the default message */
    zk_request_t r = REQ[0];
    stop_at = 3;
    zk_optimize_hooks_t h = {.progress = stopper};
    assert_int_equal(zk_optimize_with(&M, &r, &WS, &h, &A), ZK_OK);
    assert_non_null(strstr(A.message, "stopped by the caller"));
}

/* A fake clock: every reading advances 1 ms, so a 20 ms limit ends the run
 * after a handful of evaluations without sleeping. */
static double fake_now;
static double fake_clock(void *ctx)
{
    (void)ctx;
    return fake_now += 1e-3;
}

/* REQ[8] with the fake clock from 100 s, a budget the clock ends first and
 * time limit limit_s; the answer in A. */
static void fake_clock_run(double limit_s)
{
    zk_request_t r = REQ[8];
    r.time_limit_s = limit_s;
    r.max_feval = 1000;
    fake_now = 100;
    zk_optimize_hooks_t h = {.clock = fake_clock};
    assert_int_equal(zk_optimize_with(&M, &r, &WS, &h, &A), ZK_OK);
}

static void test_clock_hook(void **st)
{
    (void)st;
    fake_clock_run(0.02);
    assert_int_equal(A.status, ZK_RESULT_BUDGET);
    assert_non_null(strstr(A.message, "time limit"));
    assert_true(A.fevals >= 1 && A.fevals < 20);
    assert_true(A.elapsed_s > 0 && A.elapsed_s <= 0.03);
    /* the same clock, the same answer (the deadline is deterministic now) */
    zk_response_t first = A;
    fake_clock_run(0.02);
    assert_memory_equal(&first, &A, sizeof A);
}

/* One deadline for the whole run (the books of zk_nm_books_t): with the
 * 1 ms-per-reading clock, t0 is one reading and each evaluation two (its
 * start, its end: 1 ms, the slowest), so evaluation n starts at 2n - 1 ms
 * after t0 and runs while 2n - 1 + 1 <= 20.5 ms: 10 of them, over the
 * diagonal (8), the recombination (9) and Nelder-Mead (10); the 11th
 * start is refused, and the answer's reading is 22 ms after t0. */
static void test_one_deadline(void **st)
{
    (void)st;
    fake_clock_run(0.0205);
    assert_int_equal(A.fevals, 10);
    assert_string_equal(A.message, "time limit reached; best point returned");
    zk_assert_near(A.elapsed_s, 0.022, 1e-9, "elapsed");
}

/* Weights or speeds that overflow the loss are refused before any
 * evaluation: every loss was +inf and the answer was t = 0, never
 * evaluated, outside the box, with status budget. */
static void test_overflow_refused(void **st)
{
    (void)st;
    for (int i = 0; i < 2 * ZK_NJ + ZK_NCRIT; i++) {
        zk_request_t r = REQ[0];
        if (i < ZK_NJ) r.speeds[i] = DBL_TRUE_MIN; /* 5e-324 */
        else if (i < 2 * ZK_NJ) r.speeds[i - ZK_NJ] = 1e-7;
        else r.weights[i - 2 * ZK_NJ] = DBL_MAX;
        zk_status s = zk_optimize(&M, &r, &WS, &A);
        if (s != ZK_ERANGE) fail_msg("case %d: status %d, message '%s'", i, s, A.message);
        assert_int_equal(A.status, ZK_ERANGE);
        assert_int_equal(A.fevals, 0);
        assert_non_null(strstr(A.message, i < 2 * ZK_NJ ? "max_joint_speeds[" : "criteria_coefficients["));
    }
    /* at the limits the loss is large but finite */
    zk_request_t r = REQ[0];
    for (int i = 0; i < ZK_NJ; i++) r.speeds[i] = ZK_MIN_SPEED;
    for (int j = 0; j < ZK_NCRIT; j++) r.weights[j] = ZK_MAX_WEIGHT;
    r.max_feval = 12;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
    assert_true(isfinite(A.loss) && A.loss > 1e6);
    for (int g = 0; g < A.n_groups; g++)
        assert_true(A.solutions[g] >= A.intervals[g][0] && A.solutions[g] <= A.intervals[g][1]);
}

/* Over many requests (budgets, bounds, weights, speeds, interpolation,
 * modes): every answer that has solutions has them inside the searched
 * box, and its loss and criteria are those of an evaluation there. */
static void test_answers_inside_box(void **st)
{
    (void)st;
    zk_rng_t g;
    zk_rng_seed(&g, 2026);
    int answered = 0;
    for (int it = 0; it < 150; it++) {
        zk_request_t r = REQ[it % 12];
        r.max_feval = 1 + (int)zk_rng_uniform(&g, 0, 40);
        if (it % 3 == 0) {
            double a = zk_rng_uniform(&g, -1, 1), b = zk_rng_uniform(&g, -1, 1);
            r.has_bounds = 1;
            r.bounds[0] = fmin(a, b);
            r.bounds[1] = fmax(a, b) + 1e-3;
        }
        for (int j = 0; j < ZK_NCRIT; j++)
            r.weights[j] = zk_rng_uniform(&g, 0, 1) < 0.3 ? 0 : zk_rng_uniform(&g, 0, 20);
        r.weights[it % ZK_NCRIT] = 1; /* never all zero */
        if (it % 4 == 1)
            for (int i = 0; i < ZK_NJ; i++) r.speeds[i] *= zk_rng_uniform(&g, 0.01, 10);
        r.interpolation_points = (int)zk_rng_uniform(&g, 0, 7);
        r.cond_mode = it % 5 == 2 ? ZK_COND_WRIST : ZK_COND_ROWS;
        zk_status s = zk_optimize(&M, &r, &WS, &A);
        if (A.fevals == 0) { /* an error before any evaluation */
            assert_true(s < 0);
            continue;
        }
        answered++;
        assert_true(A.fevals <= r.max_feval);
        assert_int_equal(A.n_groups, r.n_groups);
        for (int k = 0; k < A.n_groups; k++)
            if (!(A.solutions[k] >= A.intervals[k][0] && A.solutions[k] <= A.intervals[k][1]))
                fail_msg("request %d: t_%d = %g outside [%g, %g]", it, k, A.solutions[k],
                         A.intervals[k][0], A.intervals[k][1]);
        double crit[ZK_NCRIT];
        int bad;
        double f = zk_loss_at(&WS, A.solutions, crit, &bad);
        assert_memory_equal(&f, &A.loss, sizeof f);
        assert_memory_equal(crit, A.criteria, sizeof crit);
        assert_int_equal(bad, A.infeasible);
        assert_true(isfinite(A.loss));
    }
    assert_true(answered > 100);
}

/* NULL arguments: ZK_EINVAL, resp untouched when it is the NULL one. */
static void test_null_arguments(void **st)
{
    (void)st;
    zk_request_t r = REQ[0];
    assert_int_equal(zk_optimize(&M, &r, &WS, NULL), ZK_EINVAL);
    assert_int_equal(zk_optimize_prepare(&M, &r, &WS, NULL), ZK_EINVAL);
    assert_int_equal(zk_optimize_with(&M, &r, &WS, NULL, NULL), ZK_EINVAL);
    assert_int_equal(zk_optimize(NULL, &r, &WS, &A), ZK_EINVAL);
    assert_int_equal(A.status, ZK_EINVAL);
    assert_non_null(strstr(A.message, "model: NULL"));
    assert_int_equal(zk_optimize(&M, NULL, &WS, &A), ZK_EINVAL);
    assert_non_null(strstr(A.message, "request: NULL"));
    assert_int_equal(zk_optimize(&M, &r, NULL, &A), ZK_EINVAL);
    assert_non_null(strstr(A.message, "workspace: NULL"));
    /* an unvalidated model */
    zk_model_t raw;
    memset(&raw, 0, sizeof raw);
    assert_int_equal(zk_optimize(&raw, &r, &WS, &A), ZK_EINVAL);
    char msg[ZK_MSG_MAX];
    zk_interval_t box[ZK_MAX_GROUPS];
    assert_int_equal(zk_intervals(&M, NULL, box, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_intervals(&M, &r, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_intervals(NULL, &r, box, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_path_plan(&M, &r, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_path_plan(&M, NULL, &WS.plan, msg, sizeof msg), ZK_EINVAL);
    double crit[ZK_NCRIT], t[ZK_MAX_GROUPS] = {0};
    assert_true(isnan(zk_loss_at(NULL, t, crit, NULL)));
    assert_true(isnan(zk_loss_at(&WS, NULL, crit, NULL)));
    zk_response_at(NULL, t, &A); /* no-ops */
    zk_response_at(&WS, t, NULL);
}

/* Every loss +inf in a valid request: the lay group of cycle 1 can only
 * stand at its interval's end, made the track's lower limit (criterion 5
 * is 1/0 there). The answer was t = 0, never evaluated, outside the box
 * and the track limits, status budget; now no_finite_loss naming the
 * criterion, with the evaluated point for diagnosis. */
static void test_no_finite_loss(void **st)
{
    (void)st;
    zk_request_t r = REQ[0];
    assert_int_equal(zk_optimize_prepare(&M, &r, &WS, &A), ZK_OK);
    zk_model_t m2 = M;
    m2.joint[0].min = WS.box[2].hi; /* 0.1454740894716009 */
    assert_int_equal(zk_model_validate(&m2, NULL, 0), ZK_OK);
    r = REQ[0];
    r.has_bounds = 0;
    r.has_seed = 0;
    r.start_extaxis = 0.5;
    r.interpolation_points = 0;
    zk_status s = zk_optimize(&m2, &r, &WS, &A);
    if (s != ZK_ENOFINITE) fail_msg("status %d: %s", s, A.message);
    assert_int_equal(A.status, ZK_ENOFINITE);
    assert_int_equal(A.converged, 0);
    assert_non_null(strstr(A.message, "no finite loss in 50 evaluations"));
    assert_non_null(strstr(A.message, "track = +inf (a joint on its limit)"));
    assert_int_equal(A.fevals, 50);
    assert_true(isinf(A.loss) && isinf(A.criteria[ZK_CRIT_TRACK]));
    assert_int_equal(A.infeasible, 0);
    assert_true(A.intervals[2][0] == A.intervals[2][1]);
    for (int g = 0; g < A.n_groups; g++) {
        assert_true(A.solutions[g] >= A.intervals[g][0] && A.solutions[g] <= A.intervals[g][1]);
        assert_true(A.solutions[g] >= m2.joint[0].min && A.solutions[g] <= m2.joint[0].max);
    }
    double crit[ZK_NCRIT];
    assert_true(isinf(zk_loss_at(&WS, A.solutions, crit, NULL)));
    assert_memory_equal(crit, A.criteria, sizeof crit);
    assert_true(A.n_path > 0);
    /* weight 0 on the track: the same request is an ordinary answer */
    r.weights[ZK_CRIT_TRACK] = 0;
    assert_int_equal(zk_optimize(&m2, &r, &WS, &A), ZK_OK);
    assert_true(isfinite(A.loss));
}

/* Answers without an evaluation carry NaN loss and criteria (null in
 * JSON), not zeros that read as a perfect path; an infeasible answer keeps
 * its numbers for diagnosis. */
static void test_error_answers_nan(void **st)
{
    (void)st;
    zk_request_t r = REQ[0];
    r.group_sizes[0] = 300; /* validation */
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_ESIZE);
    r = REQ[0];
    r.time_limit_s = 1e-12; /* no evaluation fits */
    assert_int_equal(zk_optimize(&M, &r, &WS, &B), ZK_ERANGE);
    const zk_response_t *errs[] = {&A, &B};
    for (int i = 0; i < 2; i++) {
        assert_true(isnan(errs[i]->loss));
        for (int j = 0; j < ZK_NCRIT; j++) assert_true(isnan(errs[i]->criteria[j]));
        assert_int_equal(errs[i]->fevals, 0);
        assert_int_equal(errs[i]->n_path, 0);
    }
    assert_int_equal(zk_optimize(NULL, &r, &WS, &A), ZK_EINVAL);
    assert_true(isnan(A.loss) && isnan(A.criteria[0]));
    r = REQ[0];
    zk_pose_t bad = {{1.6, 0, 1.2}, {0, 0, 1, 0}};
    r.poses[r.n_poses - 1] = bad;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EINFEASIBLE);
    assert_true(A.loss >= 1e9 && isfinite(A.criteria[0]));
    /* the helper the tools use for their own error answers */
    memset(&A, 0x5a, sizeof A);
    zk_response_error(&A, ZK_EPARSE, "JSON line 1: x");
    assert_int_equal(A.status, ZK_EPARSE);
    assert_string_equal(A.message, "JSON line 1: x");
    assert_true(isnan(A.loss) && isnan(A.criteria[4]));
    assert_int_equal(A.n_groups, 0);
    assert_int_equal(A.n_path, 0);
    zk_response_error(&A, ZK_EPARSE, NULL);
    assert_string_equal(A.message, "");
    zk_response_error(NULL, ZK_EPARSE, "x"); /* no-op */
}

/* ---- clearance (SPEC 10.3) ------------------------------------------- */

static zk_obstacle_t aabb(double x0, double x1, double y0, double y1, double z0, double z1)
{
    return (zk_obstacle_t){{(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2},
                           {(x1 - x0) / 2, (y1 - y0) / 2, (z1 - z0) / 2}, {1, 0, 0, 0}};
}

/* One pose in front (the FK of a bent arm), reached from q = 0 on a
 * straight line of 5 points, or by a joint move without interpolation.
 * Two floor boxes (top z = 0.3, |y| <= 0.5) beside the carriage at
 * x >= e_r and x <= e_l: the base capsule (start z 0.456, radius 0.30)
 * meets a box's top edge when it stands within sqrt(0.3^2 - 0.156^2) =
 * 0.2562 m of it. */
static void carve_request(zk_request_t *r, int lin, double e_l, double e_r)
{
    zk_test_start_at_zero(r, &M);
    double qp[ZK_NJ] = {0, 0, 0.3, -0.2, 0, 0.5, 0};
    zk_tf_t t;
    zk_fk_tool(&M, qp, &t);
    zk_pose_from_tf(&t, &r->poses[r->n_poses++]);
    r->n_groups = r->n_lin = 1;
    r->group_sizes[0] = 1;
    r->lin_interpolation[0] = lin;
    r->interpolation_points = lin ? 5 : 0;
    r->n_obstacles = 2;
    r->obstacles[0] = aabb(e_r, 3, -0.5, 0.5, 0, 0.3);
    r->obstacles[1] = aabb(-3, e_l, -0.5, 0.5, 0, 0.3);
}

static void test_clearance_carved_region(void **st)
{
    (void)st;
    const double reach = sqrt(0.3 * 0.3 - 0.156 * 0.156);
    /* without obstacles the optimum stands near the start (t ~ 0.06) */
    zk_request_t r;
    carve_request(&r, 0, -3, 3);
    r.n_obstacles = 0;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
    double t_free = A.solutions[0];
    assert_true(fabs(t_free) < 0.2);
    /* only (0.33, 0.47) is clear: the optimizer finds the region */
    const double lo = 0.33, hi = 0.47;
    carve_request(&r, 0, lo - reach, hi + reach);
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
    assert_int_equal(A.infeasible, 0);
    assert_true(A.solutions[0] > lo - 1e-3 && A.solutions[0] < hi + 1e-3);
    assert_true(A.has_clearance == 1 && A.clearance > 0);
    assert_int_equal(A.clearance_link, ZK_LINK_BASE);
    assert_int_equal(A.clearance_point, 1);
    assert_int_equal(A.clearance_joint_move, 0);
    /* as good as a fine scan of the interval (the best clear value) */
    double best = INFINITY;
    for (int i = 0; i <= 400; i++) {
        double t = A.intervals[0][0] + (A.intervals[0][1] - A.intervals[0][0]) * i / 400.0, crit[ZK_NCRIT];
        double f = zk_loss_at(&WS, &t, crit, NULL);
        if (f < best) best = f;
        /* every value outside the region is infeasible */
        if (t < lo - 1e-3 || t > hi + 1e-3) assert_true(f >= ZK_INFEASIBLE_LOSS);
    }
    assert_true(best < ZK_INFEASIBLE_LOSS);
    assert_true(A.loss <= best * 1.001);
    /* the clearance answered is the path's: recomputed at its point */
    zk_clearance_t c;
    assert_int_equal(zk_clearance(&M, A.path[A.clearance_point], WS.plan.boxes, 2, NULL, NULL, &c), ZK_OK);
    assert_true(c.clearance == A.clearance && c.link == A.clearance_link && c.obstacle == A.clearance_obstacle);
    zk_assert_near(A.criteria[ZK_CRIT_CLEARANCE], 0.1 / A.clearance, 0, "criterion 6");
}

/* A margin no track value meets: infeasible, the count of every checked
 * configuration, the message naming them. */
static void test_clearance_margin_unmet(void **st)
{
    (void)st;
    zk_request_t r;
    carve_request(&r, 1, -0.3562, 0.3562); /* clear within about +-0.1 */
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
    assert_true(A.clearance > 0 && A.clearance < 0.1);
    r.clearance_margin = 0.2;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EINFEASIBLE);
    assert_int_equal(A.status, ZK_EINFEASIBLE);
    assert_int_equal(A.infeasible, WS.plan.n - 1); /* all 6 points */
    assert_true(A.loss == ZK_INFEASIBLE_LOSS + A.infeasible);
    assert_true(A.clearance <= 0.2);
    assert_non_null(strstr(A.message, "6 configurations at or below clearance_margin 0.2 m: point 1: clearance "));
    assert_non_null(strstr(A.message, " m <= margin at base, obstacle "));
    assert_non_null(strstr(A.message, ", and 3 more at the best t found"));
    assert_null(strstr(A.message, "IK"));
}

/* Criterion 6 = 0.1 / c_min and its weight; the sixth weight 0 is the hard
 * constraint alone (the loss of the five); where the least clearance is. */
static void test_clearance_criterion(void **st)
{
    (void)st;
    zk_request_t r;
    carve_request(&r, 1, -0.3562, 0.3562);
    zk_response_t prep;
    assert_int_equal(zk_optimize_prepare(&M, &r, &WS, &prep), ZK_OK);
    double t = 0.03, crit[ZK_NCRIT];
    int bad;
    double f = zk_loss_at(&WS, &t, crit, &bad);
    assert_int_equal(bad, 0);
    zk_response_at(&WS, &t, &A);
    assert_true(A.has_clearance);
    /* the least over the points k >= 1, recomputed */
    double cmin = INFINITY;
    for (int k = 1; k < WS.plan.n; k++) {
        zk_clearance_t c;
        zk_clearance(&M, WS.q[k], WS.plan.boxes, WS.plan.n_boxes, NULL, NULL, &c);
        cmin = fmin(cmin, c.clearance);
    }
    assert_true(A.clearance == cmin);
    assert_true(crit[ZK_CRIT_CLEARANCE] == 0.1 / cmin);
    double five = 0;
    for (int j = 0; j < ZK_NCRIT_BASE; j++) five += r.weights[j] * crit[j];
    assert_true(f == five + crit[ZK_CRIT_CLEARANCE]);
    r.weights[ZK_CRIT_CLEARANCE] = 3;
    assert_int_equal(zk_optimize_prepare(&M, &r, &WS, &prep), ZK_OK);
    assert_true(zk_loss_at(&WS, &t, crit, NULL) == five + 3 * crit[ZK_CRIT_CLEARANCE]);
    r.weights[ZK_CRIT_CLEARANCE] = 0;
    assert_int_equal(zk_optimize_prepare(&M, &r, &WS, &prep), ZK_OK);
    assert_true(zk_loss_at(&WS, &t, crit, NULL) == five);
    /* the weight pushes the answer toward the clear middle (t = 0) */
    r.weights[ZK_CRIT_CLEARANCE] = 0;
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
    zk_request_t r2 = r;
    r2.weights[ZK_CRIT_CLEARANCE] = 50;
    assert_int_equal(zk_optimize(&M, &r2, &WS, &B), ZK_OK);
    assert_true(B.clearance >= A.clearance);
    assert_true(fabs(B.solutions[0]) <= fabs(A.solutions[0]) + 1e-9);
}

/* An obstacle only the joint move's swing hits (test_path.c's geometry
 * in the optimizer): infeasible everywhere, named as a joint move. */
static void test_clearance_joint_move(void **st)
{
    (void)st;
    zk_request_t r;
    zk_test_start_at_zero(&r, &M);
    double qp[ZK_NJ] = {0, 150 * M_PI / 180, 0, 0, 0, 0, 0};
    zk_tf_t t;
    zk_fk_tool(&M, qp, &t);
    zk_pose_from_tf(&t, &r.poses[r.n_poses++]);
    r.n_groups = r.n_lin = 1;
    r.group_sizes[0] = 1;
    r.lin_interpolation[0] = 0;
    r.has_bounds = 1;
    r.bounds[0] = -0.05;
    r.bounds[1] = 0.05;
    const double a = 75 * M_PI / 180;
    r.n_obstacles = 1;
    /* a tall box on the swing's line: the forearm at q1 = 75 deg */
    r.obstacles[0] = (zk_obstacle_t){{1.2 * cos(a), 1.2 * sin(a), 2.556}, {0.1, 0.1, 0.1}, {1, 0, 0, 0}};
    zk_request_t free_r = r;
    free_r.n_obstacles = 0;
    assert_int_equal(zk_optimize(&M, &free_r, &WS, &B), ZK_OK);
    assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_EINFEASIBLE);
    assert_int_equal(A.infeasible, 1);
    assert_int_equal(A.clearance_point, 1);
    assert_int_equal(A.clearance_joint_move, 3);
    assert_int_equal(A.clearance_link, ZK_LINK_FOREARM);
    assert_string_equal(A.message, "1 configuration at or below clearance_margin 0 m: point 1 joint move 3: "
                                   "clearance -0.12 m <= margin at forearm, obstacle 0 at the best t found");
}

/* Without obstacles every number is as before: criterion 6 is 0 and the
 * loss is the five-term sum bit for bit; an obstacle far away with the
 * sixth weight 0 changes no answer (solutions, criteria, path, fevals):
 * the wall's cycles and tests/data/brick_cycle.json. */
static void test_clearance_absent_is_bit_identical(void **st)
{
    (void)st;
    static zk_request_t reqs[13];
    memcpy(reqs, REQ, sizeof REQ);
    char msg[ZK_MSG_MAX];
    size_t len;
    char *text = zk_read_file("tests/data/brick_cycle.json", &len, msg, sizeof msg);
    assert_non_null(text);
    assert_int_equal(zk_json_read_request(text, len, &M, &reqs[12], msg, sizeof msg), ZK_OK);
    free(text);
    for (int i = 0; i < 13; i++) {
        zk_request_t r = reqs[i];
        assert_int_equal(zk_optimize(&M, &r, &WS, &A), ZK_OK);
        assert_int_equal(A.has_clearance, 0);
        assert_true(isnan(A.clearance));
        assert_true(A.criteria[ZK_CRIT_CLEARANCE] == 0);
        double five = 0;
        for (int j = 0; j < ZK_NCRIT_BASE; j++)
            if (r.weights[j] != 0) five += r.weights[j] * A.criteria[j];
        assert_true(A.loss == five);
        zk_request_t far = reqs[i];
        far.n_obstacles = 1;
        far.obstacles[0] = aabb(-0.5, 0.5, -0.5, 0.5, 60, 61);
        far.weights[ZK_CRIT_CLEARANCE] = 0;
        assert_int_equal(zk_optimize(&M, &far, &WS, &B), ZK_OK);
        assert_int_equal(B.has_clearance, 1);
        assert_true(B.clearance > 55);
        assert_true(B.loss == A.loss);
        assert_int_equal(B.fevals, A.fevals);
        assert_int_equal(B.status, A.status);
        assert_memory_equal(B.solutions, A.solutions, sizeof A.solutions);
        assert_memory_equal(B.criteria, A.criteria, ZK_NCRIT_BASE * sizeof A.criteria[0]);
        assert_memory_equal(B.path, A.path, (size_t)A.n_path * sizeof A.path[0]);
        zk_assert_near(B.criteria[ZK_CRIT_CLEARANCE], 0.1 / B.clearance, 0, "far criterion 6 (cycle %d)", i);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cycles),
        cmocka_unit_test(test_budgets),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_infeasible_named),
        cmocka_unit_test(test_path_labels),
        cmocka_unit_test(test_dirty_workspace),
        cmocka_unit_test(test_stop_hook),
        cmocka_unit_test(test_clock_hook),
        cmocka_unit_test(test_one_deadline),
        cmocka_unit_test(test_overflow_refused),
        cmocka_unit_test(test_answers_inside_box),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_no_finite_loss),
        cmocka_unit_test(test_error_answers_nan),
        cmocka_unit_test(test_clearance_carved_region),
        cmocka_unit_test(test_clearance_margin_unmet),
        cmocka_unit_test(test_clearance_criterion),
        cmocka_unit_test(test_clearance_joint_move),
        cmocka_unit_test(test_clearance_absent_is_bit_identical),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
