/* tests/test_request.c - request validation (one case per rejected field,
 * the message names it) and the start configuration, on a small wall
 * request built here from the core alone, and the start given as joints on
 * a calibrated model (the strict JSON decoding of SPEC 6.2 is in
 * test_json_io.c). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"
#include "../src/strbuf.h"

/* the expected messages below spell these maxima */
_Static_assert(ZK_MAX_POSES == 256 && ZK_MAX_GROUPS == 16 && ZK_MAX_FEVAL == 100000,
               "update the expected messages of test_validation_fields");

static zk_model_t M;
static zk_request_t R0;

typedef void (*mut_fn)(zk_request_t *);
#define MUT(name, body) static void name(zk_request_t *r) { body; }
MUT(m_nposes, r->n_poses = 1)
MUT(m_nposes_big, r->n_poses = ZK_MAX_POSES + 1)
MUT(m_nan, r->poses[3].p[1] = NAN)
MUT(m_quat, r->poses[2].q[1] += 0.01)
MUT(m_quat0, memset(r->poses[4].q, 0, sizeof r->poses[4].q))
MUT(m_ngroups, r->n_groups = 0)
MUT(m_ngroups_big, r->n_groups = ZK_MAX_GROUPS + 1)
MUT(m_gsize, r->group_sizes[1] = 0)
MUT(m_gsum, r->group_sizes[1] += 1)
MUT(m_nlin, r->n_lin = r->n_groups - 1)
MUT(m_lin, r->lin_interpolation[0] = 2)
MUT(m_ncfg, { r->n_config = 3; r->config[0] = r->config[1] = r->config[2] = '-'; })
MUT(m_cfg, { r->n_config = r->n_poses; memset(r->config, '-', (size_t)r->n_poses); r->config[5] = 'X'; })
MUT(m_start, r->start_extaxis = 1.5)
MUT(m_start_nan, r->start_extaxis = NAN)
MUT(m_bounds_inv, { r->bounds[0] = 0.5; r->bounds[1] = -0.5; })
MUT(m_bounds_out, { r->bounds[0] = -2; r->bounds[1] = 0.5; })
MUT(m_bounds_nan, r->bounds[1] = INFINITY)
MUT(m_seed_nan, r->seed[2] = NAN)
MUT(m_seed_lim, r->seed[1] = 3.0)
MUT(m_seed_far, r->seed[0] = 0.01)
MUT(m_w_neg, r->weights[3] = -1)
MUT(m_w_zero, memset(r->weights, 0, sizeof r->weights))
MUT(m_v_zero, r->speeds[4] = 0)
MUT(m_v_nan, r->speeds[0] = NAN)
MUT(m_feval0, r->max_feval = 0)
MUT(m_feval_big, r->max_feval = ZK_MAX_FEVAL + 1)
MUT(m_interp, r->interpolation_points = ZK_MAX_INTERP + 1)
MUT(m_interp_neg, r->interpolation_points = -1)
MUT(m_time0, r->time_limit_s = 0)
MUT(m_time_nan, r->time_limit_s = NAN)
MUT(m_cond, r->cond_mode = (zk_cond_mode)5)
MUT(m_exact, r->exact_intervals = 3)
MUT(m_sfj, r->start_from_joints = 2)
MUT(m_sfj_noseed, { r->start_from_joints = 1; r->has_seed = 0; })

static void test_validation_fields(void **st)
{
    (void)st;
    /* C(f) gives the mutator and its name, printed when the case fails */
#define C(f) f, #f
    struct { mut_fn f; const char *name; zk_status want; const char *field; } cases[] = {
        {C(m_nposes), ZK_ESIZE, "poses:"}, {C(m_nposes_big), ZK_ESIZE, "exceed the maximum 256"},
        {C(m_nan), ZK_ENONFINITE, "poses[3]"}, {C(m_quat), ZK_EQUAT, "poses[2]: quaternion norm"},
        {C(m_quat0), ZK_EQUAT, "poses[4]"}, {C(m_ngroups), ZK_ESIZE, "group_sizes"},
        {C(m_ngroups_big), ZK_ESIZE, "maximum 16"}, {C(m_gsize), ZK_ESIZE, "group_sizes[1]"},
        {C(m_gsum), ZK_ESIZE, "group_sizes: sum"}, {C(m_nlin), ZK_ESIZE, "lin_interpolation"},
        {C(m_lin), ZK_ERANGE, "lin_interpolation[0]"}, {C(m_ncfg), ZK_ESIZE, "configuration: 3 entries"},
        {C(m_cfg), ZK_ERANGE, "configuration[5]"}, {C(m_start), ZK_ERANGE, "start_extaxis"},
        {C(m_start_nan), ZK_ENONFINITE, "start_extaxis"}, {C(m_bounds_inv), ZK_ERANGE, "extaxis_bounds"},
        {C(m_bounds_out), ZK_ERANGE, "outside the track limits"},
        {C(m_bounds_nan), ZK_ENONFINITE, "extaxis_bounds"}, {C(m_seed_nan), ZK_ENONFINITE, "joint_state_seed[2]"},
        {C(m_seed_lim), ZK_ERANGE, "joint_state_seed[1]"}, {C(m_seed_far), ZK_ESEED, "joint_state_seed: reaches"},
        {C(m_w_neg), ZK_ERANGE, "criteria_coefficients[3]"}, {C(m_w_zero), ZK_ERANGE, "all zero"},
        {C(m_v_zero), ZK_ERANGE, "max_joint_speeds[4]"}, {C(m_v_nan), ZK_ENONFINITE, "max_joint_speeds[0]"},
        {C(m_feval0), ZK_ERANGE, "max_feval"}, {C(m_feval_big), ZK_ERANGE, "max_feval: 100001 exceeds"},
        {C(m_interp), ZK_ERANGE, "interpolation_points"}, {C(m_interp_neg), ZK_ERANGE, "interpolation_points"},
        {C(m_time0), ZK_ERANGE, "time_limit_s"}, {C(m_time_nan), ZK_ENONFINITE, "time_limit_s"},
        {C(m_cond), ZK_ERANGE, "cond_mode"}, {C(m_exact), ZK_ERANGE, "exact_intervals"},
        {C(m_sfj), ZK_ERANGE, "start_from_joints: 2 is not true (1) or false (0)"},
        {C(m_sfj_noseed), ZK_ESEED, "joint_state_seed: missing; the start given as joints"},
    };
    char msg[ZK_MSG_MAX];
    zk_request_t r = R0;
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        r = R0;
        cases[i].f(&r);
        zk_status s = zk_request_validate(&r, &M, msg, sizeof msg);
        if (s != cases[i].want || !strstr(msg, cases[i].field))
            fail_msg("case %s: status %d (want %d), message '%s' (want it to contain '%s')",
                     cases[i].name, s, cases[i].want, msg, cases[i].field);
    }
    /* a near-unit quaternion is normalized in place */
    r = R0;
    r.poses[2].q[1] *= 1.0005;
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    double n = 0;
    for (int i = 0; i < 4; i++) n += r.poses[2].q[i] * r.poses[2].q[i];
    zk_assert_near(n, 1, 1e-15, "squared norm of the normalized poses[2] quaternion");
    /* without a seed the start is the admissible solution nearest q = 0 */
    r = R0;
    r.has_seed = 0;
    double q7[ZK_NJ];
    assert_int_equal(zk_request_start(&r, &M, q7, msg, sizeof msg), ZK_OK);
    for (int i = 1; i < ZK_NJ; i++) zk_assert_near(q7[i], 0, 1e-9, "unseeded start: q%d", i);
    /* a start pose with no admissible solution says so */
    r.poses[0].p[0] = 9;
    assert_int_equal(zk_request_start(&r, &M, q7, msg, sizeof msg), ZK_EUNREACHABLE);
    assert_non_null(strstr(msg, "poses[0]"));
}

/* Every range message names the field, the value and the limit: a group
 * of 300 poses was reported as "must be >= 1 (got 300)". Weights and
 * speeds that would overflow the loss are refused; the limits themselves
 * are accepted. */
static void expect_msg(zk_request_t *r, zk_status want, const char *frag)
{
    char msg[ZK_MSG_MAX];
    zk_status s = zk_request_validate(r, &M, msg, sizeof msg);
    if (s != want || !strstr(msg, frag))
        fail_msg("status %d (want %d), message '%s' (want '%s')", s, want, msg, frag);
}

static void test_range_messages(void **st)
{
    (void)st;
    zk_request_t r = R0;
    r.group_sizes[1] = 300;
    expect_msg(&r, ZK_ESIZE, "group_sizes[1]: 300 outside [1, 255]");
    r = R0;
    r.group_sizes[0] = 0;
    expect_msg(&r, ZK_ESIZE, "group_sizes[0]: 0 outside [1, 255]");
    r = R0;
    r.group_sizes[2] = -3;
    expect_msg(&r, ZK_ESIZE, "group_sizes[2]: -3 outside [1, 255]");
    r = R0;
    r.weights[0] = DBL_MAX;
    expect_msg(&r, ZK_ERANGE, "criteria_coefficients[0]: 1.7976931348623157e+308 outside [0, 1e+06]");
    r = R0;
    r.weights[4] = -0.5;
    expect_msg(&r, ZK_ERANGE, "criteria_coefficients[4]: -0.5 outside [0, 1e+06]");
    r = R0;
    r.weights[1] = INFINITY;
    expect_msg(&r, ZK_ENONFINITE, "criteria_coefficients[1]: non-finite number");
    for (int i = 0; i < ZK_NJ; i++) {
        r = R0;
        r.speeds[i] = DBL_TRUE_MIN; /* 5e-324 */
        char want[96];
        snprintf(want, sizeof want, "max_joint_speeds[%d]: 4.94065645841247e-324 is below the minimum 1e-06", i);
        expect_msg(&r, ZK_ERANGE, want);
    }
    r = R0;
    r.speeds[2] = -1;
    expect_msg(&r, ZK_ERANGE, "max_joint_speeds[2]: -1 is below the minimum 1e-06");
    r = R0;
    r.start_extaxis = NAN;
    expect_msg(&r, ZK_ENONFINITE, "start_extaxis: non-finite number");
    r = R0;
    r.time_limit_s = INFINITY;
    expect_msg(&r, ZK_ENONFINITE, "time_limit_s: non-finite number");
    r = R0;
    r.time_limit_s = 4000;
    expect_msg(&r, ZK_ERANGE, "time_limit_s: 4000 outside (0, 3600]");
    r = R0;
    r.cond_mode = (zk_cond_mode)7;
    expect_msg(&r, ZK_ERANGE, "cond_mode: 7 is not rows (0) or wrist (1)");
    r = R0;
    r.exact_intervals = 2;
    expect_msg(&r, ZK_ERANGE, "exact_intervals: 2 is not true (1) or false (0)");
    r = R0;
    r.lin_interpolation[1] = -1;
    expect_msg(&r, ZK_ERANGE, "lin_interpolation[1]: -1 is not true (1) or false (0)");
    r = R0;
    r.n_config = r.n_poses;
    memset(r.config, '-', (size_t)r.n_poses);
    r.config[2] = 'u';
    expect_msg(&r, ZK_ERANGE, "configuration[2]: character code 117 is not U, D or -");
    r = R0;
    r.max_feval = -5;
    expect_msg(&r, ZK_ERANGE, "max_feval: -5 must be >= 1");
    r = R0;
    r.interpolation_points = 33;
    expect_msg(&r, ZK_ERANGE, "interpolation_points: 33 outside [0, 32]");
    /* the limits are inside */
    char msg[ZK_MSG_MAX];
    r = R0;
    for (int j = 0; j < ZK_NCRIT; j++) r.weights[j] = ZK_MAX_WEIGHT;
    for (int i = 0; i < ZK_NJ; i++) r.speeds[i] = ZK_MIN_SPEED;
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
}

/* Obstacles and clearance_margin (SPEC 10.2-10.3): each field of a box
 * wrong in turn, named with the obstacle's index; over the maximum; the
 * margin's range; the sixth weight; quaternions normalized in place. */
static void test_obstacles(void **st)
{
    (void)st;
    const zk_obstacle_t ok = {{1, 2, 0.5}, {0.5, 0.1, 0.5}, {1, 0, 0, 0}};
    zk_request_t r = R0;
    char msg[ZK_MSG_MAX];
    /* defaults: no obstacles, margin 0, the sixth weight 1 */
    assert_int_equal(r.n_obstacles, 0);
    assert_true(r.clearance_margin == 0);
    assert_true(r.weights[5] == 1);
    r.n_obstacles = 4;
    for (int i = 0; i < 4; i++) r.obstacles[i] = ok;
    r.obstacles[2].q[0] = 0.9996; /* within 1e-3: normalized */
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    assert_true(r.obstacles[2].q[0] == 1);
    struct { int field, idx; double v; zk_status want; const char *msg; } cases[] = {
        {0, 0, NAN, ZK_ENONFINITE, "obstacles[3]: centre[0]: non-finite number"},
        {0, 2, INFINITY, ZK_ENONFINITE, "obstacles[3]: centre[2]: non-finite number"},
        {1, 1, 0, ZK_ERANGE, "obstacles[3]: half_extents[1]: 0 must be > 0"},
        {1, 2, -0.25, ZK_ERANGE, "obstacles[3]: half_extents[2]: -0.25 must be > 0"},
        {1, 0, NAN, ZK_ENONFINITE, "obstacles[3]: half_extents[0]: non-finite number"},
        {2, 1, NAN, ZK_ENONFINITE, "obstacles[3]: orientation[1]: non-finite number"},
        {2, 0, 1.002, ZK_EQUAT, "obstacles[3]: orientation: quaternion norm 1.002 is not within 0.001 of 1"},
        {2, 0, 0, ZK_EQUAT, "obstacles[3]: orientation: quaternion norm 0 is not within 0.001 of 1"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        zk_request_t b = r;
        double *f = cases[i].field == 0 ? b.obstacles[3].c : cases[i].field == 1 ? b.obstacles[3].h
                                                                              : b.obstacles[3].q;
        f[cases[i].idx] = cases[i].v;
        zk_status s = zk_request_validate(&b, &M, msg, sizeof msg);
        if (s != cases[i].want || strcmp(msg, cases[i].msg) != 0)
            fail_msg("case %zu: status %d (want %d), message '%s' (want '%s')", i, s, cases[i].want, msg,
                     cases[i].msg);
    }
    zk_request_t b = r;
    b.n_obstacles = ZK_MAX_OBSTACLES + 1;
    expect_msg(&b, ZK_ESIZE, "obstacles: 65 obstacles exceed the maximum 64");
    b.n_obstacles = -1;
    expect_msg(&b, ZK_ESIZE, "obstacles: -1 obstacles");
    b = r;
    b.n_obstacles = ZK_MAX_OBSTACLES;
    for (int i = 0; i < ZK_MAX_OBSTACLES; i++) b.obstacles[i] = ok;
    assert_int_equal(zk_request_validate(&b, &M, msg, sizeof msg), ZK_OK);
    /* the margin */
    b = r;
    b.clearance_margin = NAN;
    expect_msg(&b, ZK_ENONFINITE, "clearance_margin: non-finite number");
    b.clearance_margin = -0.01;
    expect_msg(&b, ZK_ERANGE, "clearance_margin: -0.01 m outside [0, 1]");
    b.clearance_margin = 1.5;
    expect_msg(&b, ZK_ERANGE, "clearance_margin: 1.5 m outside [0, 1]");
    b.clearance_margin = 1;
    assert_int_equal(zk_request_validate(&b, &M, msg, sizeof msg), ZK_OK);
    /* the sixth weight: checked like the others; it alone is enough with
     * obstacles, and weighs nothing without */
    b = r;
    b.weights[5] = -1;
    expect_msg(&b, ZK_ERANGE, "criteria_coefficients[5]: -1 outside [0, 1e+06]");
    b.weights[5] = NAN;
    expect_msg(&b, ZK_ENONFINITE, "criteria_coefficients[5]: non-finite number");
    for (int j = 0; j < 5; j++) b.weights[j] = 0;
    b.weights[5] = 1;
    assert_int_equal(zk_request_validate(&b, &M, msg, sizeof msg), ZK_OK);
    b.n_obstacles = 0;
    expect_msg(&b, ZK_ERANGE, "criteria_coefficients: all zero (the sixth counts only with obstacles)");
}

/* printf's shortest round trip (tools/common/fmt.c's rule) */
static void shortest(char buf[32], double v)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, 32, "%.*g", prec, v == 0 ? 0.0 : v);
        if (strtod(buf, NULL) == v) return;
    }
}

/* A value just past its bound is printed so that it is visibly past it
 * (issue 19: "clearance_margin: 1 m outside [0, 1]" for 1.0000001,
 * "half_extents[0]: 1000 m exceeds 1000"): the shortest decimal that
 * reads back to the value. */
static void test_value_past_bound(void **st)
{
    (void)st;
    zk_request_t r = R0;
    r.clearance_margin = 1.0000001;
    expect_msg(&r, ZK_ERANGE, "clearance_margin: 1.0000001 m outside [0, 1]");
    r.clearance_margin = nextafter(1.0, 2.0);
    expect_msg(&r, ZK_ERANGE, "clearance_margin: 1.0000000000000002 m outside [0, 1]");
    r = R0;
    r.weights[2] = nextafter(ZK_MAX_WEIGHT, INFINITY);
    expect_msg(&r, ZK_ERANGE, "criteria_coefficients[2]: 1000000.0000000001 outside [0, 1e+06]");
    r = R0;
    r.time_limit_s = 3600.0000001;
    expect_msg(&r, ZK_ERANGE, "time_limit_s: 3600.0000001 outside (0, 3600]");
    r = R0;
    r.speeds[3] = 9.99999999e-7;
    expect_msg(&r, ZK_ERANGE, "max_joint_speeds[3]: 9.99999999e-07 is below the minimum 1e-06");
    r = R0;
    r.start_extaxis = M.joint[0].max + 1e-12;
    char want[ZK_MSG_MAX];
    char num[32];
    shortest(num, r.start_extaxis);
    snprintf(want, sizeof want, "start_extaxis: %s outside the track limits", num);
    expect_msg(&r, ZK_ERANGE, want);
    r = R0;
    r.has_bounds = 1;
    r.bounds[0] = M.joint[0].min - 1e-9;
    r.bounds[1] = 1;
    shortest(num, r.bounds[0]);
    snprintf(want, sizeof want, "extaxis_bounds: [%s, 1] outside the track limits", num);
    expect_msg(&r, ZK_ERANGE, want);
    /* an obstacle's half extent just beyond 1000 m */
    r = R0;
    r.n_obstacles = 1;
    r.obstacles[0] = (zk_obstacle_t){{5, 5, 0}, {1000.0000000000001, 1, 1}, {1, 0, 0, 0}};
    expect_msg(&r, ZK_ERANGE, "obstacles[0]: half_extents[0]: 1000.0000000000001 m exceeds 1000");
    r.obstacles[0] = (zk_obstacle_t){{1000.5, 5, 0}, {1, 1, 1}, {1, 0, 0, 0}};
    expect_msg(&r, ZK_ERANGE, "obstacles[0]: centre[0]: 1000.5 m outside [-1000, 1000]");
}

/* zk__sb_exact is printf's shortest of %.15g, %.16g, %.17g that reads
 * back (the core has no stdio): at the edges of the double range and on
 * random bit patterns. */
static void test_exact_numbers(void **st)
{
    (void)st;
    static const double fixed[] = {1.0000001, 1000.0000000000001, 1e308, DBL_MAX, DBL_MIN, 5e-324, 1e-310,
                                   0.1, 1e7, 1e15, 1e16, 1e17, 1e23, 9.999999999999999e22, 2.0 / 3, 1e-5,
                                   0.0001, -1.5, 123456789012345678.0, 0.30000000000000004, -0.0};
    uint64_t x = 88172645463325252u;
    for (int i = 0; i < 30000; i++) {
        double v;
        if (i < (int)(sizeof fixed / sizeof fixed[0])) {
            v = fixed[i];
        } else {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            memcpy(&v, &x, sizeof v);
            if (!isfinite(v)) continue;
            if (i % 3 == 0) v = (double)(x % 100000) / 1000.0; /* short decimals */
        }
        char got[64], want[32];
        zk__sb_t sb;
        zk__sb_init(&sb, got, sizeof got);
        zk__sb_exact(&sb, v);
        shortest(want, v);
        if (strcmp(got, want)) fail_msg("%a: '%s', want '%s'", v, got, want);
    }
}

/* The settings check on its own (what the tools call for their options
 * and job keys): the rules of validation, with or without a model. */
static void test_check_settings(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX];
    zk_request_t r;
    zk_request_defaults(&r, NULL); /* no speeds: not a setting */
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_OK);
    for (int j = 0; j < 5; j++) r.weights[j] = 0;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "criteria_coefficients: all zero (the sixth counts only with obstacles)");
    r.n_obstacles = 1; /* the sixth counts with obstacles */
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_OK);
    r.weights[0] = 1e7;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "criteria_coefficients[0]: 10000000 outside [0, 1e+06]");
    zk_request_defaults(&r, NULL);
    r.has_bounds = 1;
    r.bounds[0] = -5, r.bounds[1] = 5;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_request_check_settings(&r, &M, msg, sizeof msg), ZK_ERANGE);
    assert_non_null(strstr(msg, "extaxis_bounds: [-5, 5] outside the track limits"));
    r.bounds[0] = 1, r.bounds[1] = -1;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "extaxis_bounds: [1, -1] is inverted");
    zk_request_defaults(&r, NULL);
    r.max_feval = 0;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "max_feval: 0 must be >= 1");
    r.max_feval = 50;
    r.clearance_margin = 2;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "clearance_margin: 2 m outside [0, 1]");
}

/* issue 19: "all zero" says why when only the sixth weight is set and
 * there are no obstacles; not when the sixth is zero too. */
static void test_all_zero_sixth(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX];
    zk_request_t r;
    zk_request_defaults(&r, NULL);
    for (int j = 0; j < 5; j++) r.weights[j] = 0;
    r.weights[5] = 2;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "criteria_coefficients: all zero (the sixth counts only with obstacles)");
    r.weights[5] = 0;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "criteria_coefficients: all zero");
    r.n_obstacles = 1; /* the sixth counts, but is zero */
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "criteria_coefficients: all zero");
    r.weights[5] = 2;
    assert_int_equal(zk_request_check_settings(&r, NULL, msg, sizeof msg), ZK_OK);
}

/* issue 19: where a settings check failed, as data (tools name their
 * options from it, never from the message's text). */
static void test_setting_fault(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX];
    zk_setting_fault_t f = {ZK_SETTING_MARGIN, 7, 9};
    zk_request_t r;
    zk_request_defaults(&r, NULL);
    assert_int_equal(zk_request_check_settings_at(&r, NULL, &f, msg, sizeof msg), ZK_OK);
    assert_int_equal(f.field, ZK_SETTING_NONE);
    assert_int_equal(f.index, -1);
    assert_int_equal(f.rule, 0);
    r.weights[3] = 1e7;
    assert_int_equal(zk_request_check_settings_at(&r, NULL, &f, msg, sizeof msg), ZK_ERANGE);
    assert_int_equal(f.field, ZK_SETTING_WEIGHTS);
    assert_int_equal(f.index, 3);
    assert_string_equal(msg + f.rule, "10000000 outside [0, 1e+06]");
    for (int j = 0; j < ZK_NCRIT; j++) r.weights[j] = 0;
    assert_int_equal(zk_request_check_settings_at(&r, NULL, &f, msg, sizeof msg), ZK_ERANGE);
    assert_int_equal(f.field, ZK_SETTING_WEIGHTS);
    assert_int_equal(f.index, -1);
    assert_string_equal(msg + f.rule, "all zero");
    zk_request_defaults(&r, NULL);
    r.has_bounds = 1, r.bounds[0] = -5, r.bounds[1] = 5;
    assert_int_equal(zk_request_check_settings_at(&r, &M, &f, msg, sizeof msg), ZK_ERANGE);
    assert_int_equal(f.field, ZK_SETTING_BOUNDS);
    assert_int_equal(f.index, -1);
    assert_int_equal(strncmp(msg + f.rule, "[-5, 5] outside the track limits", 32), 0);
    /* one field per rule, in the order they are checked */
    const struct {
        zk_setting_field field;
        const char *rule;
    } want[] = {{ZK_SETTING_MAX_FEVAL, "0 must be >= 1"},
                {ZK_SETTING_INTERP, "33 outside [0, 32]"},
                {ZK_SETTING_TIME_LIMIT, "non-finite number"},
                {ZK_SETTING_COND_MODE, "7 is not rows (0) or wrist (1)"},
                {ZK_SETTING_EXACT, "2 is not true (1) or false (0)"},
                {ZK_SETTING_MARGIN, "2 m outside [0, 1]"}};
    for (int k = 0; k < 6; k++) {
        zk_request_defaults(&r, NULL);
        r.max_feval = k == 0 ? 0 : 50;
        r.interpolation_points = k == 1 ? 33 : 5;
        r.time_limit_s = k == 2 ? NAN : 15;
        r.cond_mode = k == 3 ? (zk_cond_mode)7 : ZK_COND_ROWS;
        r.exact_intervals = k == 4 ? 2 : 0;
        r.clearance_margin = k == 5 ? 2 : 0;
        assert_int_not_equal(zk_request_check_settings_at(&r, NULL, &f, msg, sizeof msg), ZK_OK);
        assert_int_equal(f.field, want[k].field);
        assert_int_equal(f.index, -1);
        assert_string_equal(msg + f.rule, want[k].rule);
    }
    /* a message cut short: the rule's offset stays within it */
    char small[20];
    assert_int_equal(zk_request_check_settings_at(&r, NULL, &f, small, sizeof small), ZK_ERANGE);
    assert_int_equal(f.field, ZK_SETTING_MARGIN);
    assert_true(f.rule <= strlen(small));
    /* NULL request: no field */
    f.field = ZK_SETTING_MARGIN;
    assert_int_equal(zk_request_check_settings_at(NULL, NULL, &f, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(f.field, ZK_SETTING_NONE);
}

/* NULL arguments are ZK_EINVAL with a message, never a crash. */
static void test_null_arguments(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX];
    zk_request_t r = R0;
    double q7[ZK_NJ];
    assert_int_equal(zk_request_validate(NULL, &M, msg, sizeof msg), ZK_EINVAL);
    assert_non_null(strstr(msg, "NULL"));
    assert_int_equal(zk_request_validate(&r, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_validate(&r, &M, NULL, 0), ZK_OK);
    assert_int_equal(zk_request_start(NULL, &M, q7, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_start(&r, NULL, q7, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_start(&r, &M, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_non_null(strstr(msg, "NULL"));
    zk_request_defaults(NULL, &M); /* no-op */
    zk_request_defaults(&r, NULL);  /* no model: speeds stay 0, refused */
    assert_true(r.speeds[0] == 0 && r.weights[0] == 1);
}

/* The start as joints (SPEC 5.1): on a calibrated model (the nominal one
 * with joint 2's dtheta = 0.003) the nominal start pose misses the seed's
 * FK by millimetres and is refused with what to do; the same start given
 * as joints (poses[0] ignored) is the model's FK of the seed, and the
 * path starts at the seed. */
static void test_start_from_joints(void **st)
{
    (void)st;
    static zk_model_t cm;
    static zk_workspace_t ws;
    static zk_response_t resp;
    char msg[ZK_MSG_MAX];
    cm = M;
    cm.joint[2].dtheta = 0.003;
    assert_int_equal(zk_model_validate(&cm, msg, sizeof msg), ZK_OK);
    zk_request_t r = R0;
    assert_true(r.has_seed && !r.start_from_joints);
    assert_int_equal(zk_optimize(&cm, &r, &ws, &resp), ZK_ESEED);
    assert_non_null(strstr(resp.message, "joint_state_seed: reaches poses[0] only to 0.00"));
    assert_non_null(strstr(resp.message, " rad (needs 0.001 / 0.001); give the start as joints "
                                         "(poses[0] null, joint_state_seed, start_extaxis) or "
                                         "recompute poses[0] with `zk fk --model`"));
    /* the same start as joints: poses[0] is ignored (garbage here) */
    r = R0;
    r.start_from_joints = 1;
    memset(&r.poses[0], 0, sizeof r.poses[0]);
    r.poses[0].p[1] = NAN;
    assert_int_equal(zk_optimize(&cm, &r, &ws, &resp), ZK_OK);
    assert_true(resp.status == ZK_RESULT_CONVERGED || resp.status == ZK_RESULT_BUDGET);
    assert_int_equal(resp.infeasible, 0);
    assert_true(resp.path[0][0] == r.start_extaxis);
    assert_memory_equal(resp.path[0] + 1, R0.seed, sizeof R0.seed);
    /* validation made poses[0] the calibrated FK of the seed (tool frame) */
    double q7[ZK_NJ] = {R0.start_extaxis};
    memcpy(q7 + 1, R0.seed, sizeof R0.seed);
    zk_tf_t want, got;
    assert_int_equal(zk_fk_tool(&cm, q7, &want), ZK_OK);
    zk_tf_from_pose(&r.poses[0], &got);
    assert_true(zk_tf_pos_err(&got, &want) < 1e-12 && zk_tf_rot_err(&got, &want) < 1e-12);
    /* 1 cm off the nominal pose: the nominal start misses it */
    zk_tf_t nominal;
    zk_tf_from_pose(&R0.poses[0], &nominal);
    assert_true(zk_tf_pos_err(&nominal, &want) > 1e-3);
    /* on the nominal model the two starts give the same answer bit for bit */
    static zk_response_t a, b;
    zk_request_t ra = R0, rb = R0;
    rb.start_from_joints = 1;
    assert_int_equal(zk_optimize(&M, &ra, &ws, &a), ZK_OK);
    assert_int_equal(zk_optimize(&M, &rb, &ws, &b), ZK_OK);
    assert_int_equal(a.fevals, b.fevals);
    assert_true(a.loss == b.loss);
    assert_memory_equal(a.solutions, b.solutions, sizeof a.solutions);
    /* no seed: named */
    r = R0;
    r.start_from_joints = 1;
    r.has_seed = 0;
    assert_int_equal(zk_optimize(&cm, &r, &ws, &resp), ZK_ESEED);
    assert_string_equal(resp.message, "joint_state_seed: missing; the start given as joints "
                                      "(poses[0] null, start_from_joints) needs it");
    assert_true(isnan(resp.loss));
    /* a start pose out of reach without a seed says what to do */
    r = R0;
    r.has_seed = 0;
    r.poses[0].p[0] = 9;
    assert_int_equal(zk_request_start(&r, &M, q7, msg, sizeof msg), ZK_EUNREACHABLE);
    assert_non_null(strstr(msg, "(give joint_state_seed); give the start as joints (poses[0] null, "
                                "joint_state_seed, start_extaxis)"));
}

/* The core's assert()s (live in the test builds, compiled out of the
 * users' by NDEBUG) hold what validation guarantees: a plan of a request
 * never validated, whose one group claims five poses after the start where
 * there are two, stops at the assertion (SIGABRT in a child) instead of
 * reading poses that are not there. */
static void test_assert_unvalidated_plan(void **st)
{
    (void)st;
#ifdef NDEBUG
    skip();
#else
    static zk_path_plan_t plan;
    zk_request_t r = R0;
    r.n_poses = 3;
    r.n_groups = r.n_lin = 1;
    r.group_sizes[0] = 5;
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        struct rlimit none = {0, 0};
        setrlimit(RLIMIT_CORE, &none);
        if (!freopen("/dev/null", "w", stderr)) _exit(2); /* the assertion's line */
        char msg[ZK_MSG_MAX];
        zk_path_plan(&M, &r, &plan, msg, sizeof msg);
        _exit(0);
    }
    int ws = 0;
    assert_int_equal(waitpid(pid, &ws, 0), pid);
    assert_true(WIFSIGNALED(ws) && WTERMSIG(ws) == SIGABRT);
#endif
}

/* The request every test mutates: the start at q = 0 (seeded), six
 * bricks laid from above in three groups of 2, 1 and 3 poses, the last two
 * entered on a straight line (test_path's layout), extaxis_bounds [-1, 1]
 * (as a job sets them), every other setting the default. */
static void zk__wall_request(zk_request_t *r)
{
    static const double s = 0.70710678118654752;
    static const double pose[6][7] = {
        {1.2, -1.0, 1.9, 0, s, -s, 0}, {1.1, -1.2, 1.5, 0, s, -s, 0}, {2.0, -0.4, 1.35, 0, 1, 0, 0},
        {1.2, 1.6, 0.9, 0, s, s, 0},   {1.0, 1.9, 0.5, 0, s, s, 0},   {1.0, 1.6, 0.5, 0, s, s, 0}};
    static const int sizes[3] = {2, 1, 3}, lin[3] = {0, 1, 1};
    zk_test_start_at_zero(r, &M);
    for (int i = 0; i < 6; i++) {
        zk_pose_t *p = &r->poses[r->n_poses++];
        memcpy(p->p, pose[i], sizeof p->p);
        memcpy(p->q, pose[i] + 3, sizeof p->q);
    }
    r->n_groups = r->n_lin = 3;
    memcpy(r->group_sizes, sizes, sizeof sizes);
    memcpy(r->lin_interpolation, lin, sizeof lin);
    r->has_bounds = 1;
    r->bounds[0] = -1;
    r->bounds[1] = 1;
}

int main(void)
{
    zk_model_nominal(&M);
    zk__wall_request(&R0);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validation_fields),
        cmocka_unit_test(test_range_messages),
        cmocka_unit_test(test_obstacles),
        cmocka_unit_test(test_value_past_bound),
        cmocka_unit_test(test_exact_numbers),
        cmocka_unit_test(test_check_settings),
        cmocka_unit_test(test_all_zero_sixth),
        cmocka_unit_test(test_setting_fault),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_start_from_joints),
        cmocka_unit_test(test_assert_unvalidated_plan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
