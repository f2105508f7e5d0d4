/* tests/test_json_io.c - the strict JSON decoding and the encoding of
 * requests (SPEC 6.2, tools/common/json_io): a generated request round-trips,
 * absent fields take their defaults, every error names its field, arrays
 * beyond the maxima are refused while decoding, poses[0] null is the start
 * given as joints. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "common/json_io.h"
#include "testutil.h"
#include "jobs/job.h"

/* the expected message of the oversized request spells the maximum */
_Static_assert(ZK_MAX_POSES == 256, "update '257 poses exceed the maximum 256' in test_json");

static zk_model_t M;
static zk_request_t R0;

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
#define HEAD "{\"group_sizes\": [1], \"poses\": ["
#define POSE ",[0,0,0,1,0,0,0]"
    _Static_assert(sizeof HEAD + sizeof "]}" <= 64 && sizeof POSE <= 20,
                   "cap below holds the head, ZK_MAX_POSES + 1 poses and the tail");
    size_t cap = 64 + (ZK_MAX_POSES + 2) * 20;
    char *big = malloc(cap);
    assert_non_null(big);
    strcpy(big, HEAD);
    for (int i = 0; i < ZK_MAX_POSES + 1; i++) strcat(big, &POSE[i == 0]); /* no comma before the first */
    strcat(big, "]}");
    assert_int_equal(decode(big, &r, msg, sizeof msg), ZK_ESIZE);
    assert_non_null(strstr(msg, "poses: 257 poses exceed the maximum 256"));
    free(big);
}

/* poses[0] null: the start given as joints (start_from_joints); only the
 * start may be null, and the encoder writes it back as null. */
static void test_start_as_joints(void **st)
{
    (void)st;
    zk_request_t r;
    char msg[256];
    const char *j = "{\"poses\": [null, [1.6, 0.3, 1.2, 0, 1, 0, 0]], \"group_sizes\": [1],"
                    " \"start_extaxis\": 0.25, \"joint_state_seed\": [0, 0.1, 0, 0, 0.2, 0]}";
    assert_int_equal(decode(j, &r, msg, sizeof msg), ZK_OK);
    assert_int_equal(r.start_from_joints, 1);
    assert_int_equal(r.has_seed, 1);
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    /* poses[0] is the FK of (start_extaxis, seed) */
    double q7[ZK_NJ] = {0.25, 0, 0.1, 0, 0, 0.2, 0};
    zk_tf_t want, got;
    assert_int_equal(zk_fk_tool(&M, q7, &want), ZK_OK);
    zk_tf_from_pose(&r.poses[0], &got);
    assert_true(zk_tf_pos_err(&got, &want) < 1e-12 && zk_tf_rot_err(&got, &want) < 1e-12);
    /* written back with the start as null */
    char *text = zk_json_request(&r);
    assert_non_null(text);
    assert_non_null(strstr(text, "\"poses\": [\n  null,"));
    zk_request_t r2;
    assert_int_equal(decode(text, &r2, msg, sizeof msg), ZK_OK);
    free(text);
    assert_int_equal(r2.start_from_joints, 1);
    /* no seed: validation names it */
    const char *noseed = "{\"poses\": [null, [1.6, 0.3, 1.2, 0, 1, 0, 0]], \"group_sizes\": [1]}";
    assert_int_equal(decode(noseed, &r, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_ESEED);
    assert_non_null(strstr(msg, "joint_state_seed: missing"));
    /* only the start may be null */
    const char *later = "{\"poses\": [[2.14,0,2.556,0,0.7071,0,0.7071], null], \"group_sizes\": [1]}";
    assert_int_equal(decode(later, &r, msg, sizeof msg), ZK_EPARSE);
    assert_string_equal(msg, "poses[1]: null (only poses[0], the start, may be null)");
}

int main(void)
{
    zk_model_nominal(&M);
    zk_job_t job;
    char msg[ZK_MSG_MAX];
    if (zk_job_section8(&job, msg, sizeof msg) || zk_job_request(&job, &M, 1, NULL, 0, &R0, msg, sizeof msg))
        return 1;
    zk_job_free(&job); /* the wall's first cycle */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_json),
        cmocka_unit_test(test_start_as_joints),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
