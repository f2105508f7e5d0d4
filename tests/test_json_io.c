/* tests/test_json_io.c - the strict JSON decoding and the encoding of
 * requests (SPEC 6.2, tools/common/json_io): a generated request round-trips,
 * absent fields take their defaults, every error names its field, arrays
 * beyond the maxima are refused while decoding, poses[0] null is the start
 * given as joints; the obstacles, clearance_margin and 5 or 6 weights of
 * SPEC 10 decode, round-trip and are refused naming the field; the
 * response's clearance fields (null without obstacles, last). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/json_io.h"
#include "common/json_util.h"
#include "testutil.h"
#include "jobs/job.h"

/* the expected message of the oversized request spells the maximum */
_Static_assert(ZK_MAX_POSES == 256, "update '257 poses exceed the maximum 256' in test_json");
_Static_assert(ZK_MAX_OBSTACLES == 64, "update '65 obstacles exceed the maximum 64' in test_obstacles");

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
        {"{\"poses\": [[1,2,3]], \"group_sizes\": [1]}", "poses[0]: want an array of 7 numbers, got 3"},
        {"{\"poses\": [[1,2,3,1,0,0,\"x\"]], \"group_sizes\": [1]}", "poses[0][6]: want a number"},
        {"{\"poses\": [], \"group_sizes\": [1], \"max_fevals\": 3}", "request: unknown key 'max_fevals'"},
        {"{\"poses\": [], \"group_sizes\": [1.5]}", "group_sizes[0]: want an integer"},
        {"{\"poses\": [], \"group_sizes\": [1], \"lin_interpolation\": [1]}", "lin_interpolation[0]: want true or false"},
        {"{\"poses\": [], \"group_sizes\": [1], \"configuration\": [\"UP\"]}", "configuration[0]"},
        {"{\"poses\": [], \"group_sizes\": [1], \"max_feval\": 50.5}", "max_feval: want an integer"},
        {"{\"poses\": [], \"group_sizes\": [1], \"joint_state_seed\": [0,0]}", "joint_state_seed: want an array of 6 numbers, got 2"},
        {"{\"poses\": [], \"group_sizes\": [1], \"cond_mode\": \"svd\"}", "cond_mode"},
        {"{\"group_sizes\": [1]}", "poses: missing (want an array of at most 256 poses)"},
        {"{\"poses\": []}", "group_sizes: missing (want an array of at most 16 groups)"},
        {"[1, 2]", "JSON line 1 column 1: want an object"},
        {"{\"poses\": [[1,2,3,4,5,6,7]], \"poses\": []}", "JSON line 1"},
        {"{\"poses\": [[1,2,3,4,5,6,7]]", "JSON line 1"},
        {"{\"poses\": [[NaN,2,3,4,5,6,7]], \"group_sizes\": [1]}", "JSON line 1"},
        {"{\"poses\": [], \"group_sizes\": [1], \"max_feval\": 99999999999}", "max_feval: 99999999999 must be within [-1000000000, 1000000000]"},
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
    assert_non_null(strstr(msg, "poses: want an array of at most 256 poses, got 257"));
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
    assert_string_equal(msg, "poses[1]: want an array of 7 numbers (only poses[0], the start, may be null)");
}


/* SPEC 10: obstacles as 10 numbers each, clearance_margin, 5 or 6 weights. */
#define REQ_HEAD "{\"poses\": [[2.14,0,2.556,0,0.7071,0,0.7071],[1.6,0.3,1.2,0,1,0,0]], \"group_sizes\": [1]"
static void test_obstacles(void **st)
{
    (void)st;
    zk_request_t r;
    char msg[256];
    const char *ok = REQ_HEAD ", \"obstacles\": [[1, 2, 3, 0.1, 0.2, 0.3, 1, 0, 0, 0],"
                     " [-1.5, 0.25, 0.5, 0.5, 0.5, 0.5, 0.7071, 0, 0, 0.7071]],"
                     " \"clearance_margin\": 0.02, \"criteria_coefficients\": [1, 2, 3, 4, 5, 0.5]}";
    assert_int_equal(decode(ok, &r, msg, sizeof msg), ZK_OK);
    assert_int_equal(r.n_obstacles, 2);
    const double want1[10] = {-1.5, 0.25, 0.5, 0.5, 0.5, 0.5, 0.7071, 0, 0, 0.7071};
    const zk_obstacle_t *o = &r.obstacles[1];
    const double got1[10] = {o->c[0], o->c[1], o->c[2], o->h[0], o->h[1], o->h[2],
                             o->q[0], o->q[1], o->q[2], o->q[3]};
    assert_memory_equal(got1, want1, sizeof want1);
    assert_true(r.obstacles[0].c[2] == 3 && r.obstacles[0].h[2] == 0.3 && r.obstacles[0].q[0] == 1);
    assert_true(r.clearance_margin == 0.02);
    assert_true(r.weights[1] == 2 && r.weights[ZK_CRIT_CLEARANCE] == 0.5);
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    /* written and read back: the same obstacles, margin and weights */
    char *text = zk_json_request(&r);
    assert_non_null(text);
    zk_request_t r2;
    assert_int_equal(decode(text, &r2, msg, sizeof msg), ZK_OK);
    free(text);
    assert_int_equal(r2.n_obstacles, 2);
    assert_memory_equal(r2.obstacles, r.obstacles, 2 * sizeof r.obstacles[0]);
    assert_true(r2.clearance_margin == 0.02 && r2.weights[ZK_CRIT_CLEARANCE] == 0.5);
    /* five weights: the sixth stays 1, and five are written back */
    const char *five = REQ_HEAD ", \"criteria_coefficients\": [1, 2, 3, 4, 5]}";
    assert_int_equal(decode(five, &r, msg, sizeof msg), ZK_OK);
    assert_true(r.weights[4] == 5 && r.weights[ZK_CRIT_CLEARANCE] == 1);
    assert_int_equal(r.n_obstacles, 0);
    assert_true(r.clearance_margin == 0);
    text = zk_json_request(&r);
    assert_non_null(text);
    assert_non_null(strstr(text, "\"criteria_coefficients\": [\n  1.0,\n  2.0,\n  3.0,\n  4.0,\n  5.0\n ]"));
    assert_null(strstr(text, "obstacles"));
    assert_null(strstr(text, "clearance_margin"));
    free(text);
    /* each field wrong in turn: refused while decoding, naming it */
    struct { const char *json, *expect; zk_status st; } bad[] = {
        {REQ_HEAD ", \"obstacles\": 3}", "obstacles: want an array of at most 64 obstacles", ZK_EPARSE},
        {REQ_HEAD ", \"obstacles\": [1]}", "obstacles[0]: want an array of 10 numbers", ZK_EPARSE},
        {REQ_HEAD ", \"obstacles\": [[1,2,3,0.1,0.1,0.1,1,0,0,0], [1,2,3,0.1,0.1,0.1,1,0,0]]}",
         "obstacles[1]: want an array of 10 numbers, got 9", ZK_ESIZE},
        {REQ_HEAD ", \"obstacles\": [[1,2,3,0.1,0.1,0.1,1,0,0,0,0]]}", "obstacles[0]: want an array of 10 numbers, got 11", ZK_ESIZE},
        {REQ_HEAD ", \"obstacles\": [[1,2,3,0.1,\"x\",0.1,1,0,0,0]]}", "obstacles[0][4]: want a number", ZK_EPARSE},
        {REQ_HEAD ", \"obstacles\": [[1,2,3,0.1,0.1,0.1,null,0,0,0]]}", "obstacles[0][6]: want a number", ZK_EPARSE},
        {REQ_HEAD ", \"clearance_margin\": \"0.1\"}", "clearance_margin: want a number", ZK_EPARSE},
        {REQ_HEAD ", \"clearance_margin\": [0.1]}", "clearance_margin: want a number", ZK_EPARSE},
        {REQ_HEAD ", \"criteria_coefficients\": [1, 1, 1, 1, 1, 1, 1]}",
         "criteria_coefficients: want an array of 5 or 6 numbers, got 7", ZK_ESIZE},
        {REQ_HEAD ", \"criteria_coefficients\": [1, 1, 1, 1]}", "criteria_coefficients: want an array of 5 or 6 numbers, got 4",
         ZK_ESIZE},
        {REQ_HEAD ", \"criteria_coefficients\": [1, 1, 1, 1, 1, \"1\"]}", "criteria_coefficients[5]: want a number",
         ZK_EPARSE},
        {REQ_HEAD ", \"obstacle\": []}", "request: unknown key 'obstacle'", ZK_EPARSE},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        zk_status s = decode(bad[i].json, &r, msg, sizeof msg);
        if (s != bad[i].st || strcmp(msg, bad[i].expect) != 0)
            fail_msg("case %zu (%s): status %d message '%s' (want %d '%s')", i, bad[i].json, s, msg, bad[i].st,
                     bad[i].expect);
    }
    /* 65 obstacles: beyond the maximum while decoding */
    size_t cap = 256 + (ZK_MAX_OBSTACLES + 1) * 40;
    char *big = malloc(cap);
    assert_non_null(big);
    strcpy(big, REQ_HEAD ", \"obstacles\": [");
    for (int i = 0; i < ZK_MAX_OBSTACLES + 1; i++) strcat(big, i ? ",[1,2,3,0.1,0.1,0.1,1,0,0,0]" : "[1,2,3,0.1,0.1,0.1,1,0,0,0]");
    strcat(big, "]}");
    assert_int_equal(decode(big, &r, msg, sizeof msg), ZK_ESIZE);
    assert_string_equal(msg, "obstacles: want an array of at most 64 obstacles, got 65");
    /* 64 are taken */
    char *end = strstr(big, ",[1,2,3,0.1,0.1,0.1,1,0,0,0]]}");
    assert_non_null(end);
    strcpy(end, "]}");
    assert_int_equal(decode(big, &r, msg, sizeof msg), ZK_OK);
    assert_int_equal(r.n_obstacles, ZK_MAX_OBSTACLES);
    free(big);
}

/* The response: without obstacles five criteria and the clearance fields
 * null, last; with them six criteria, c_min and where it is. */
static void test_response_clearance(void **st)
{
    (void)st;
    zk_response_t *a = calloc(1, sizeof *a);
    assert_non_null(a);
    a->status = ZK_RESULT_BUDGET;
    a->n_groups = 1;
    a->loss = 2.5;
    for (int j = 0; j < ZK_NCRIT; j++) a->criteria[j] = j + 0.5;
    a->criteria[ZK_CRIT_CLEARANCE] = 0;
    a->clearance = NAN;
    char *s = zk_json_response(a);
    assert_non_null(s);
    assert_non_null(strstr(s, "\"criteria\":[0.5,1.5,2.5,3.5,4.5],\"fevals\""));
    size_t n = strlen(s);
    const char *tail = ",\"clearance\":null,\"clearance_at\":null}";
    assert_true(n > strlen(tail) && strcmp(s + n - strlen(tail), tail) == 0);
    free(s);
    a->has_clearance = 1;
    a->criteria[ZK_CRIT_CLEARANCE] = 0.1 / 0.0625;
    a->clearance = 0.0625;
    a->clearance_point = 7;
    a->clearance_joint_move = 3;
    a->clearance_link = ZK_LINK_LOWER_ARM;
    a->clearance_obstacle = 12;
    s = zk_json_response(a);
    assert_non_null(s);
    assert_non_null(strstr(s, "\"criteria\":[0.5,1.5,2.5,3.5,4.5,1.6000000000000001],\"fevals\""));
    tail = ",\"clearance\":0.0625,\"clearance_at\":{\"point\":7,\"joint_move\":3,\"link\":\"lower_arm\",\"obstacle\":12}}";
    n = strlen(s);
    if (!(n > strlen(tail) && strcmp(s + n - strlen(tail), tail) == 0)) fail_msg("response tail: %s", s);
    free(s);
    /* an error answer of a request without obstacles: five nulls, as before */
    zk_response_error(a, ZK_ERANGE, "max_feval: 0 must be >= 1");
    s = zk_json_response(a);
    assert_non_null(s);
    assert_non_null(strstr(s, "\"loss\":null,\"criteria\":[null,null,null,null,null],\"fevals\":0"));
    assert_non_null(strstr(s, "\"clearance\":null,\"clearance_at\":null}"));
    free(s);
    free(a);
}

/* The readers' one wording (json_util.h): each kind of fault once, its
 * return value the kind, the status zk_json_read_request maps it to. */
static void test_json_util_wordings(void **st)
{
    (void)st;
    char msg[256];
    double x[6];
    int n = 0;
    json_t *o = json_loads("{\"a\": [1, 2], \"b\": \"s\", \"c\": 7, \"d\": [1, 2, 3, 4, 5, 6, 7]}", 0, NULL);
    assert_non_null(o);
    assert_int_equal(zk_jnums(json_object_get(o, "z"), "k.z", x, 3, msg, sizeof msg), -ZK_JF_MISSING);
    assert_string_equal(msg, "k.z: missing (want an array of 3 numbers)");
    assert_int_equal(zk_jnumber(json_object_get(o, "b"), "k.b", x, msg, sizeof msg), -ZK_JF_TYPE);
    assert_string_equal(msg, "k.b: want a number");
    assert_int_equal(zk_jnums(json_object_get(o, "a"), "k.a", x, 3, msg, sizeof msg), -ZK_JF_SIZE);
    assert_string_equal(msg, "k.a: want an array of 3 numbers, got 2");
    assert_int_equal(zk_jnums_in(json_object_get(o, "d"), "k.d", x, 5, 6, &n, msg, sizeof msg), -ZK_JF_SIZE);
    assert_string_equal(msg, "k.d: want an array of 5 or 6 numbers, got 7");
    assert_int_equal(zk_jnums_in(json_object_get(o, "a"), "k.a", x, 1, 6, &n, msg, sizeof msg), 0);
    assert_int_equal(n, 2);
    int i = 0;
    assert_int_equal(zk_jint(json_object_get(o, "c"), "k.c", 1, 5, &i, msg, sizeof msg), -ZK_JF_RANGE);
    assert_string_equal(msg, "k.c: 7 must be within [1, 5]");
    assert_int_equal(zk_jreal(json_object_get(o, "c"), "k.c", 0, 0.5, x, msg, sizeof msg), -ZK_JF_RANGE);
    assert_string_equal(msg, "k.c: 7 must be within [0, 0.5]");
    static const char *const known[] = {"a", "b", "c", NULL};
    assert_int_equal(zk_jobject(o, "k", known, msg, sizeof msg), -ZK_JF_UNKNOWN);
    assert_string_equal(msg, "k: unknown key 'd'");
    json_decref(o);
    assert_null(zk_jload("{\n \"a\": 1,\n}", 12, msg, sizeof msg));
    assert_non_null(strstr(msg, "JSON line 3 column 1: "));
    /* the status of each kind, through the request reader */
    zk_request_t r;
    assert_int_equal(decode("{\"poses\": [], \"group_sizes\": [1], \"max_feval\": 2000000000}", &r, msg, sizeof msg),
                     ZK_ERANGE);
    assert_int_equal(decode("{\"poses\": [], \"group_sizes\": [1], \"max_feval\": \"5\"}", &r, msg, sizeof msg),
                     ZK_EPARSE);
    assert_int_equal(decode("{\"poses\": [], \"group_sizes\": [1], \"extaxis_bounds\": [1]}", &r, msg, sizeof msg),
                     ZK_ESIZE);
    assert_string_equal(msg, "extaxis_bounds: want an array of 2 numbers, got 1");
    assert_int_equal(decode("{\"poses\": [], \"group_sizes\": [1], \"cond_mode\": 1}", &r, msg, sizeof msg), ZK_EPARSE);
    assert_string_equal(msg, "cond_mode: want \"rows\" or \"wrist\"");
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
        cmocka_unit_test(test_json_util_wordings),
        cmocka_unit_test(test_start_as_joints),
        cmocka_unit_test(test_obstacles),
        cmocka_unit_test(test_response_clearance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
