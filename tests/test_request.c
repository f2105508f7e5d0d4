/* tests/test_request.c - request validation (one case per rejected field,
 * the message names it) and the strict JSON decoding of SPEC 6.2. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/json_io.h"
#include "testutil.h"
#include "wall/wall_gen.h"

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

static zk_status decode(const char *json, zk_request_t *r, char *msg, size_t cap)
{
    return zk_json_read_request(json, strlen(json), &M, r, msg, cap);
}

static void test_json(void **st)
{
    (void)st;
    zk_request_t r;
    char msg[256];
    /* the generated request round-trips through JSON */
    char *text = zk_json_request(&R0);
    assert_non_null(text);
    assert_int_equal(decode(text, &r, msg, sizeof msg), ZK_OK);
    free(text);
    assert_int_equal(r.n_poses, R0.n_poses);
    assert_memory_equal(r.poses, R0.poses, sizeof(zk_pose_t) * (size_t)R0.n_poses);
    assert_memory_equal(r.group_sizes, R0.group_sizes, sizeof R0.group_sizes);
    assert_memory_equal(r.seed, R0.seed, sizeof R0.seed);
    assert_true(r.bounds[0] == -1 && r.bounds[1] == 1 && r.has_bounds);
    /* defaults when fields are absent */
    const char *min = "{\"poses\": [[2.14,0,2.556,0,0.7071,0,0.7071],[1.6,0.3,1.2,0,1,0,0]],"
                      " \"group_sizes\": [1]}";
    assert_int_equal(decode(min, &r, msg, sizeof msg), ZK_OK);
    assert_int_equal(r.max_feval, 50);
    assert_int_equal(r.interpolation_points, 5);
    zk_assert_near(r.time_limit_s, 15.0, 0, "default time_limit_s");
    assert_int_equal(r.n_lin, 1);
    assert_int_equal(r.lin_interpolation[0], 1);
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    /* errors name the field */
    struct { const char *json, *expect; } bad[] = {
        {"{\"poses\": [[1,2,3]], \"group_sizes\": [1]}", "poses[0]: 3 values, want 7"},
        {"{\"poses\": [[1,2,3,1,0,0,\"x\"]], \"group_sizes\": [1]}", "poses[0][6]: not a number"},
        {"{\"poses\": [], \"group_sizes\": [1], \"max_fevals\": 3}", "unknown field 'max_fevals'"},
        {"{\"poses\": [], \"group_sizes\": [1.5]}", "group_sizes[0]: not an integer"},
        {"{\"poses\": [], \"group_sizes\": [1], \"lin_interpolation\": [1]}", "lin_interpolation[0]: not true or false"},
        {"{\"poses\": [], \"group_sizes\": [1], \"configuration\": [\"UP\"]}", "configuration[0]"},
        {"{\"poses\": [], \"group_sizes\": [1], \"max_feval\": 50.5}", "max_feval: not an integer"},
        {"{\"poses\": [], \"group_sizes\": [1], \"joint_state_seed\": [0,0]}", "joint_state_seed: 2 values, want 6"},
        {"{\"poses\": [], \"group_sizes\": [1], \"cond_mode\": \"svd\"}", "cond_mode"},
        {"{\"group_sizes\": [1]}", "poses: missing"},
        {"{\"poses\": []}", "group_sizes: missing"},
        {"[1, 2]", "not a JSON object"},
        {"{\"poses\": [[1,2,3,4,5,6,7]], \"poses\": []}", "JSON line 1"},
        {"{\"poses\": [[1,2,3,4,5,6,7]]", "JSON line 1"},
        {"{\"poses\": [[NaN,2,3,4,5,6,7]], \"group_sizes\": [1]}", "JSON line 1"},
        {"{\"poses\": [], \"group_sizes\": [1], \"max_feval\": 99999999999}", "max_feval: 99999999999 is out of range"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        zk_status s = decode(bad[i].json, &r, msg, sizeof msg);
        if (s == ZK_OK || !strstr(msg, bad[i].expect))
            fail_msg("case %zu (%s): status %d message '%s' (want '%s')", i, bad[i].json, s, msg,
                     bad[i].expect);
    }
    /* arrays beyond the maxima are refused while decoding */
    size_t cap = 64 + (ZK_MAX_POSES + 2) * 20;
    char *big = malloc(cap);
    strcpy(big, "{\"group_sizes\": [1], \"poses\": [");
    for (int i = 0; i < ZK_MAX_POSES + 1; i++) strcat(big, i ? ",[0,0,0,1,0,0,0]" : "[0,0,0,1,0,0,0]");
    strcat(big, "]}");
    assert_int_equal(decode(big, &r, msg, sizeof msg), ZK_ESIZE);
    assert_non_null(strstr(msg, "poses: 257 poses exceed the maximum 256"));
    free(big);
}

int main(void)
{
    zk_model_nominal(&M);
    zk_wall_cycle_t info;
    zk_wall_request(&M, 1, NULL, &R0, &info); /* the wall's first cycle */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validation_fields),
        cmocka_unit_test(test_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
