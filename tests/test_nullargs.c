/* tests/test_nullargs.c - every function of the library that returns a
 * zk_status answers ZK_EINVAL for each NULL pointer argument (one at a
 * time) instead of crashing; the helpers that return values say so with
 * NaN or a no-op. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static zk_model_t M;
static zk_workspace_t WS;
static zk_response_t RESP;

static void test_kinematics(void **st)
{
    (void)st;
    double q[ZK_NJ] = {0}, p[3], J[6][6], ct, cr, bz, q6[ZK_NARM] = {0};
    zk_tf_t tf;
    zk_fk_t fk;
    assert_int_equal(zk_fk_tool(&M, q, &tf), ZK_OK);
    assert_int_equal(zk_fk(&M, q, &fk), ZK_OK);
    assert_int_equal(zk_fk(NULL, q, &fk), ZK_EINVAL);
    /* clearance (SPEC 10) */
    double pts[ZK_NLINKS + 1][3];
    zk_obstacle_t ob = {{1, 0, 0}, {1, 1, 1}, {1, 0, 0, 0}};
    zk_box_t bx;
    zk_clearance_t cl;
    assert_int_equal(zk_box_prepare(&ob, &bx, NULL, 0), ZK_OK);
    assert_int_equal(zk_box_prepare(NULL, &bx, NULL, 0), ZK_EINVAL);
    assert_int_equal(zk_box_prepare(&ob, NULL, NULL, 0), ZK_EINVAL);
    assert_int_equal(zk_arm_segments(NULL, q, pts), ZK_EINVAL);
    assert_int_equal(zk_arm_segments(&M, NULL, pts), ZK_EINVAL);
    assert_int_equal(zk_arm_segments(&M, q, NULL), ZK_EINVAL);
    assert_int_equal(zk_clearance(&M, q, &bx, 1, NULL, NULL, &cl), ZK_OK);
    assert_int_equal(zk_clearance(NULL, q, &bx, 1, NULL, NULL, &cl), ZK_EINVAL);
    assert_int_equal(zk_clearance(&M, NULL, &bx, 1, NULL, NULL, &cl), ZK_EINVAL);
    assert_int_equal(zk_clearance(&M, q, NULL, 1, NULL, NULL, &cl), ZK_EINVAL);
    assert_int_equal(zk_clearance(&M, q, &bx, 1, NULL, NULL, NULL), ZK_EINVAL);
    assert_true(isnan(zk_segment_box_distance(NULL, p, &bx)));
    assert_true(isnan(zk_segment_box_distance(p, NULL, &bx)));
    assert_true(isnan(zk_segment_box_distance(p, p, NULL)));
    assert_int_equal(zk_fk(&M, NULL, &fk), ZK_EINVAL);
    assert_int_equal(zk_fk(&M, q, NULL), ZK_EINVAL);
    assert_int_equal(zk_fk_tool(NULL, q, &tf), ZK_EINVAL);
    assert_int_equal(zk_fk_tool(&M, NULL, &tf), ZK_EINVAL);
    assert_int_equal(zk_fk_tool(&M, q, NULL), ZK_EINVAL);
    assert_int_equal(zk_fk_wrist(NULL, q, p), ZK_EINVAL);
    assert_int_equal(zk_fk_wrist(&M, NULL, p), ZK_EINVAL);
    assert_int_equal(zk_fk_wrist(&M, q, NULL), ZK_EINVAL);
    assert_int_equal(zk_jacobian(NULL, q, J), ZK_EINVAL);
    assert_int_equal(zk_jacobian(&M, NULL, J), ZK_EINVAL);
    assert_int_equal(zk_jacobian(&M, q, NULL), ZK_EINVAL);
    assert_int_equal(zk_cond(NULL, q, ZK_COND_ROWS, &ct, &cr), ZK_EINVAL);
    assert_int_equal(zk_cond(&M, NULL, ZK_COND_ROWS, &ct, &cr), ZK_EINVAL);
    assert_int_equal(zk_cond(&M, q, ZK_COND_ROWS, NULL, &cr), ZK_EINVAL);
    assert_int_equal(zk_cond(&M, q, ZK_COND_ROWS, &ct, NULL), ZK_EINVAL);
    assert_int_equal(zk_cond_from_fk(NULL, ZK_COND_ROWS, &ct, &cr), ZK_EINVAL);
    assert_int_equal(zk_ik_bulge_z(NULL, q, &bz), ZK_EINVAL);
    assert_int_equal(zk_ik_bulge_z(&M, NULL, &bz), ZK_EINVAL);
    assert_int_equal(zk_ik_bulge_z(&M, q, NULL), ZK_EINVAL);
    zk_ik_sol_t sols[ZK_IK_MAX_SOLUTIONS];
    int n;
    assert_int_equal(zk_ik_branches(NULL, &tf, 0, NULL, sols, &n), ZK_EINVAL);
    assert_int_equal(zk_ik_branches(&M, NULL, 0, NULL, sols, &n), ZK_EINVAL);
    assert_int_equal(zk_ik_branches(&M, &tf, 0, NULL, NULL, &n), ZK_EINVAL);
    assert_int_equal(zk_ik_branches(&M, &tf, 0, NULL, sols, NULL), ZK_EINVAL);
    assert_int_equal(zk_ik_solve(NULL, &tf, 0, NULL, sols, &n), ZK_EINVAL);
    assert_int_equal(zk_ik_solve(&M, NULL, 0, NULL, sols, &n), ZK_EINVAL);
    assert_int_equal(zk_ik_solve(&M, &tf, 0, NULL, NULL, &n), ZK_EINVAL);
    assert_int_equal(zk_ik_solve(&M, &tf, 0, NULL, sols, NULL), ZK_EINVAL);
    assert_int_equal(zk_ik_nearest(NULL, &tf, 0, ZK_CONFIG_ANY, NULL, NULL, q6), ZK_EINVAL);
    assert_int_equal(zk_ik_nearest(&M, NULL, 0, ZK_CONFIG_ANY, NULL, NULL, q6), ZK_EINVAL);
    assert_int_equal(zk_ik_nearest(&M, &tf, 0, ZK_CONFIG_ANY, NULL, NULL, NULL), ZK_EINVAL);
    assert_int_equal(zk_ik_refine(NULL, &tf, 0, q6), ZK_EINVAL);
    assert_int_equal(zk_ik_refine(&M, NULL, 0, q6), ZK_EINVAL);
    assert_int_equal(zk_ik_refine(&M, &tf, 0, NULL), ZK_EINVAL);
    zk_pose_t pose;
    assert_int_equal(zk_pose_normalize(NULL, &pose), ZK_EINVAL);
    assert_int_equal(zk_pose_normalize(&pose, NULL), ZK_EINVAL);
}

static double one(void *ctx, const double *x) { (void)ctx; return x[0] * x[0]; }

static void test_model_request_optimize(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX];
    zk_model_t m;
    assert_int_equal(zk_model_validate(NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_model_parse(NULL, 0, &m, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_model_parse("format = zednik-model-1\n", 24, NULL, msg, sizeof msg),
                     ZK_EINVAL);
    zk_request_t r;
    zk_test_start_at_zero(&r, &M);
    double q7[ZK_NJ];
    assert_int_equal(zk_request_validate(NULL, &M, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_validate(&r, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_check_settings(NULL, &M, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_check_settings(&r, NULL, NULL, 0), ZK_OK); /* defaults; NULL msg */
    zk_setting_fault_t fault;
    assert_int_equal(zk_request_check_settings_at(NULL, &M, &fault, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(fault.field, ZK_SETTING_NONE);
    assert_int_equal(zk_request_check_settings_at(&r, NULL, NULL, NULL, 0), ZK_OK); /* NULL fault, NULL msg */
    r.max_feval = 0;
    assert_int_equal(zk_request_check_settings_at(&r, NULL, &fault, NULL, 0), ZK_ERANGE);
    assert_int_equal(fault.field, ZK_SETTING_MAX_FEVAL);
    assert_int_equal(fault.rule, 0); /* no message: the rule at its start */
    r.max_feval = 50;
    assert_int_equal(zk_request_start(NULL, &M, q7, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_start(&r, NULL, q7, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_request_start(&r, &M, NULL, msg, sizeof msg), ZK_EINVAL);
    zk_interval_t box[ZK_MAX_GROUPS];
    assert_int_equal(zk_intervals(NULL, &r, box, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_intervals(&M, NULL, box, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_intervals(&M, &r, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_path_plan(NULL, &r, &WS.plan, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_path_plan(&M, NULL, &WS.plan, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_path_plan(&M, &r, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_optimize_prepare(NULL, &r, &WS, &RESP), ZK_EINVAL);
    assert_int_equal(zk_optimize_prepare(&M, NULL, &WS, &RESP), ZK_EINVAL);
    assert_int_equal(zk_optimize_prepare(&M, &r, NULL, &RESP), ZK_EINVAL);
    assert_int_equal(zk_optimize_prepare(&M, &r, &WS, NULL), ZK_EINVAL);
    assert_int_equal(zk_optimize(NULL, &r, &WS, &RESP), ZK_EINVAL);
    assert_int_equal(zk_optimize(&M, NULL, &WS, &RESP), ZK_EINVAL);
    assert_int_equal(zk_optimize(&M, &r, NULL, &RESP), ZK_EINVAL);
    assert_int_equal(zk_optimize(&M, &r, &WS, NULL), ZK_EINVAL);
    assert_int_equal(zk_optimize_with(&M, &r, &WS, NULL, NULL), ZK_EINVAL);
    zk_nm_config_t cfg;
    zk_nm_defaults(&cfg, 1, 10);
    static zk_nm_work_t w;
    zk_nm_result_t res;
    assert_int_equal(zk_nm_minimize(NULL, one, NULL, &w, &res), ZK_EINVAL);
    assert_int_equal(zk_nm_minimize(&cfg, NULL, NULL, &w, &res), ZK_EINVAL);
    assert_int_equal(zk_nm_minimize(&cfg, one, NULL, NULL, &res), ZK_EINVAL);
    assert_int_equal(zk_nm_minimize(&cfg, one, NULL, &w, NULL), ZK_EINVAL);
    /* the books: NULL is a no-op */
    zk_nm_books_init(NULL, 1, 0, NULL, NULL);
    /* the value helpers: NaN or a no-op */
    double crit[ZK_NCRIT], t[ZK_MAX_GROUPS] = {0};
    assert_true(isnan(zk_loss_at(NULL, t, crit, NULL)));
    zk_response_at(NULL, t, &RESP);
    zk_response_error(NULL, ZK_EINVAL, "x");
    zk_request_defaults(NULL, &M);
    zk_model_nominal(NULL);
    assert_false(zk_model_ready(NULL));
    assert_non_null(zk_strerror(ZK_EINVAL));
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kinematics),
        cmocka_unit_test(test_model_request_optimize),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
