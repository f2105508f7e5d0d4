/* tests/test_ik_newton.c - IK on calibrated (non-nominal) models: the
 * nominal closed form seeds, Newton reaches 1e-10 on the full model. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static void test_perturbed_round_trips(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 4242);
    int matched = 0, total = 0;
    for (int mi = 0; mi < 10; mi++) {
        zk_model_t m;
        zk_perturbed_model(&r, &m);
        assert_true(zk_model_ready(&m));
        assert_int_equal(m.prep.closed_form, 0);
        for (int it = 0; it < 200; it++) {
            double q[ZK_NJ];
            zk_rand_config(&r, &m, 0.05, q);
            zk_tf_t target;
            zk_fk_tool(&m, q, &target);
            zk_ik_sol_t sol[ZK_IK_MAX_SOLUTIONS];
            int n;
            assert_int_equal(zk_ik_solve(&m, &target, q[0], NULL, sol, &n), ZK_OK);
            int found = 0;
            for (int k = 0; k < n; k++) {
                double x[ZK_NJ] = {q[0]};
                memcpy(x + 1, sol[k].q, sizeof sol[k].q);
                zk_tf_t t;
                zk_fk_tool(&m, x, &t);
                assert_true(zk_tf_pos_err(&t, &target) < 1e-9);
                assert_true(zk_tf_rot_err(&t, &target) < 1e-9);
                double d = 0;
                for (int i = 0; i < ZK_NARM; i++)
                    d = fmax(d, fabs(zk_angdiff(sol[k].q[i], q[i + 1])));
                if (d < 1e-7) found = 1;
            }
            total++;
            matched += found;
        }
    }
    /* Every solution reaches the pose (checked above). Near a singular wrist
     * (|q5| ~ 1e-3) the calibrated wrist's q4/q6 split is ill-determined and
     * a seed may land on another split of the same pose; 99.5 % of the
     * samples must be found themselves. */
    if (matched < total - total / 200) fail_msg("only %d of %d samples found", matched, total);
}

static void test_nearest_on_calibrated(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 77);
    zk_model_t m;
    zk_perturbed_model(&r, &m);
    /* a tool-down pose in front of the robot, as in the wall study */
    zk_pose_t p = {{1.2, 1.5, 1.0}, {0, 0.7071067811865476, 0.7071067811865476, 0}};
    zk_tf_t target;
    zk_tf_from_pose(&p, &target);
    double q[ZK_NARM];
    assert_int_equal(zk_ik_nearest(&m, &target, 0.3, ZK_CONFIG_ANY, NULL, NULL, q), ZK_OK);
    double x[ZK_NJ] = {0.3, q[0], q[1], q[2], q[3], q[4], q[5]};
    zk_tf_t t;
    zk_fk_tool(&m, x, &t);
    assert_true(zk_tf_pos_err(&t, &target) < 1e-9);
    assert_true(zk_tf_rot_err(&t, &target) < 1e-9);
    /* the nominal answer differs by about the size of the errors */
    zk_model_t nom;
    zk_model_nominal(&nom);
    double qn[ZK_NARM];
    assert_int_equal(zk_ik_nearest(&nom, &target, 0.3, ZK_CONFIG_ANY, NULL, NULL, qn), ZK_OK);
    double d = 0;
    for (int i = 0; i < ZK_NARM; i++) d = fmax(d, fabs(q[i] - qn[i]));
    assert_true(d > 1e-5 && d < 0.05);
}

static void test_refine_reports_failure(void **st)
{
    (void)st;
    zk_model_t m;
    zk_rng_t r;
    zk_rng_seed(&r, 5);
    zk_perturbed_model(&r, &m);
    zk_pose_t p = {{6.0, 0, 1.0}, {1, 0, 0, 0}}; /* out of reach */
    zk_tf_t target;
    zk_tf_from_pose(&p, &target);
    double q[ZK_NARM] = {0, 0.3, 0.2, 0, 0.5, 0}, q2[ZK_NARM];
    memcpy(q2, q, sizeof q);
    assert_int_equal(zk_ik_refine(&m, &target, 0, q), ZK_ENOCONVERGE);
    assert_memory_equal(q, q2, sizeof q); /* left at the seed */
    zk_ik_sol_t sol[ZK_IK_MAX_SOLUTIONS];
    int n;
    assert_int_equal(zk_ik_solve(&m, &target, 0, NULL, sol, &n), ZK_EUNREACHABLE);
    q[1] = NAN;
    assert_int_equal(zk_ik_refine(&m, &target, 0, q), ZK_ENONFINITE);
}

/* A tool transform: poses are of tool0 * tool; IK inverts it. */
static void test_tool_transform(void **st)
{
    (void)st;
    zk_model_t m;
    zk_model_nominal(&m);
    zk_pose_t tp = {{0.01, -0.02, 0.3}, {0.9238795325112867, 0, 0, 0.3826834323650898}};
    zk_tf_from_pose(&tp, &m.tool);
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    assert_int_equal(m.prep.closed_form, 1); /* the tool does not break the closed form */
    double q[ZK_NJ] = {0.1, 0.4, 0.3, -0.2, 0.5, 0.8, -0.3};
    zk_fk_t fk;
    zk_fk(&m, q, &fk);
    zk_tf_t expect;
    zk_tf_mul(&fk.frame[6], &m.tool, &expect);
    assert_true(zk_tf_pos_err(&expect, &fk.tool) < 1e-15);
    double out[ZK_NARM];
    assert_int_equal(zk_ik_nearest(&m, &fk.tool, q[0], ZK_CONFIG_ANY, q + 1, NULL, out), ZK_OK);
    for (int i = 0; i < ZK_NARM; i++) assert_true(fabs(out[i] - q[i + 1]) < 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_perturbed_round_trips),
        cmocka_unit_test(test_nearest_on_calibrated),
        cmocka_unit_test(test_refine_reports_failure),
        cmocka_unit_test(test_tool_transform),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
