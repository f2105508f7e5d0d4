/* tests/test_path.c - the path of SPEC 5.1: group splitting, interpolation
 * count and fractions, slerp endpoints and the shorter arc, track
 * interpolation, continuity of the nearest rule along a long line,
 * infeasible points, and the clearance checks of SPEC 10.3 (a box that
 * only the joint move's swing hits, a point too close that keeps its
 * joints, no boxes: nothing checked). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"

static zk_model_t M;
static zk_path_plan_t P;

static void add(zk_request_t *r, double x, double y, double z, double qw, double qx, double qy,
                double qz)
{
    zk_pose_t *p = &r->poses[r->n_poses++];
    p->p[0] = x; p->p[1] = y; p->p[2] = z;
    p->q[0] = qw; p->q[1] = qx; p->q[2] = qy; p->q[3] = qz;
}

static void test_layout(void **st)
{
    (void)st;
    zk_request_t r;
    zk_test_start_at_zero(&r, &M);
    const double s = 0.70710678118654752;
    add(&r, 1.2, -1.0, 1.9, 0, s, -s, 0);
    add(&r, 1.1, -1.2, 1.5, 0, s, -s, 0);
    add(&r, 2.0, -0.4, 1.35, 0, 1, 0, 0);
    add(&r, 1.2, 1.6, 0.9, 0, s, s, 0);
    add(&r, 1.0, 1.9, 0.5, 0, s, s, 0);
    add(&r, 1.0, 1.6, 0.5, 0, s, s, 0);
    r.n_groups = r.n_lin = 3;
    int sizes[3] = {2, 1, 3}, lin[3] = {0, 1, 1};
    memcpy(r.group_sizes, sizes, sizeof sizes);
    memcpy(r.lin_interpolation, lin, sizeof lin);
    r.interpolation_points = 4;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_path_plan(&M, &r, &P, msg, sizeof msg), ZK_OK);
    /* start + 2 + (4 + 1) + (4 + 3) */
    assert_int_equal(P.n, 15);
    static const short grp[15] = {-1, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2};
    /* entry point j of a group is -j */
    static const short pose[15] = {0, 1, 2, -1, -2, -3, -4, 3, -1, -2, -3, -4, 4, 5, 6};
    for (int k = 0; k < 15; k++) {
        assert_int_equal(P.group[k], grp[k]);
        assert_int_equal(P.pose[k], pose[k]);
    }
    /* fractions k/(n+1) and linear positions on the entry line of group 1
     * (from pose 2 to pose 3) */
    for (int j = 1; j <= 4; j++) {
        double f = j / 5.0;
        zk_assert_near(P.frac[2 + j], f, 1e-15, "entry point %d: fraction", j);
        for (int a = 0; a < 3; a++)
            zk_assert_near(P.target[2 + j].p[a],
                           r.poses[2].p[a] + f * (r.poses[3].p[a] - r.poses[2].p[a]), 1e-15,
                           "entry point %d: p[%d]", j, a);
        assert_int_equal(P.cfg[2 + j], ZK_CONFIG_ANY);
    }
    /* track values: group poses at t_g, the entry line linear from t_{g-1} */
    double t[3] = {-0.4, 0.6, 0.1};
    zk_assert_near(zk_path_track(&P, 0, t), 0.0, 0, "track at the start");
    zk_assert_near(zk_path_track(&P, 1, t), -0.4, 0, "track at group 0");
    zk_assert_near(zk_path_track(&P, 3, t), -0.4 + 0.2 * 1.0, 1e-15, "track on entry line 1");
    zk_assert_near(zk_path_track(&P, 7, t), 0.6, 0, "track at group 1");
    zk_assert_near(zk_path_track(&P, 11, t), 0.6 + 0.8 * (0.1 - 0.6), 1e-15, "track on entry line 2");
    /* the first group's entry starts from start_extaxis */
    r.lin_interpolation[0] = 1;
    r.start_extaxis = 0.5;
    r.has_seed = 0;
    zk_path_plan(&M, &r, &P, msg, sizeof msg);
    assert_int_equal(P.n, 19);
    zk_assert_near(zk_path_track(&P, 1, t), 0.5 + 0.2 * (-0.4 - 0.5), 1e-15,
                   "track on the first entry line from start_extaxis");
}

static void test_slerp(void **st)
{
    (void)st;
    double a[4] = {1, 0, 0, 0}, b[4] = {cos(0.6), sin(0.6), 0, 0}, o[4];
    zk_slerp(a, b, 0, o);
    for (int i = 0; i < 4; i++) zk_assert_near(o[i], a[i], 1e-15, "slerp at 0: q[%d]", i);
    zk_slerp(a, b, 1, o);
    for (int i = 0; i < 4; i++) zk_assert_near(o[i], b[i], 1e-15, "slerp at 1: q[%d]", i);
    zk_slerp(a, b, 0.5, o);
    zk_assert_near(o[0], cos(0.3), 1e-15, "slerp halfway: q[0]");
    zk_assert_near(o[1], sin(0.3), 1e-15, "slerp halfway: q[1]");
    /* the shorter arc: -b is the same rotation; halfway is still 0.3 */
    double nb[4] = {-b[0], -b[1], -b[2], -b[3]};
    zk_slerp(a, nb, 0.5, o);
    zk_assert_near(fabs(o[0]), cos(0.3), 1e-15, "slerp halfway to -b: |q[0]|");
    zk_assert_near(fabs(o[1]), sin(0.3), 1e-15, "slerp halfway to -b: |q[1]|");
    /* nearly equal quaternions do not blow up */
    double c[4] = {cos(1e-9), sin(1e-9), 0, 0};
    zk_slerp(a, c, 0.5, o);
    assert_true(isfinite(o[0]));
    zk_assert_near(o[1], sin(0.5e-9), 1e-15, "slerp between nearly equal quaternions: q[1]");
}

static void test_continuity_and_infeasible(void **st)
{
    (void)st;
    /* a long entry line with a large rotation: the nearest rule keeps the
     * joints continuous (no wrist flips between neighbours) */
    zk_request_t r;
    zk_test_start_at_zero(&r, &M);
    add(&r, 1.4, 1.2, 1.0, 0, 0.70710678118654752, 0.70710678118654752, 0); /* tool x = +y */
    add(&r, 1.6, -1.2, 1.4, 0, 0.70710678118654752, -0.70710678118654752, 0); /* x = -y */
    r.n_groups = r.n_lin = 2;
    r.group_sizes[0] = 1;
    r.group_sizes[1] = 1;
    r.lin_interpolation[0] = 0;
    r.lin_interpolation[1] = 1;
    r.interpolation_points = 32;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_path_plan(&M, &r, &P, msg, sizeof msg), ZK_OK);
    static double q[ZK_MAX_PATH][ZK_NJ];
    static unsigned char ok[ZK_MAX_PATH];
    double t[2] = {0.2, 0.2};
    assert_int_equal(zk_path_solve(&M, &P, t, q, ok), 0);
    for (int k = 2; k < P.n; k++)
        for (int i = 1; i < ZK_NJ; i++)
            if (fabs(q[k][i] - q[k - 1][i]) > 0.25)
                fail_msg("joint %d jumps by %g at point %d", i, q[k][i] - q[k - 1][i], k);
    /* each point reaches its target */
    for (int k = 1; k < P.n; k++) {
        zk_tf_t f;
        zk_fk_tool(&M, q[k], &f);
        zk_assert_near(zk_tf_pos_err(&f, &P.target[k]), 0, 1e-9, "point %d: position", k);
        zk_assert_near(zk_tf_rot_err(&f, &P.target[k]), 0, 1e-9, "point %d: rotation", k);
    }
    /* infeasible: a first group out of reach from where it must stand */
    r.poses[1].p[0] = -2.9;
    r.group_sizes[0] = 1;
    zk_path_plan(&M, &r, &P, msg, sizeof msg);
    double tb[2] = {1.0, 0.2};
    int bad = zk_path_solve(&M, &P, tb, q, ok);
    assert_true(bad >= 1);
    assert_int_equal(ok[1], 0);
    /* an infeasible point keeps the last feasible joints */
    assert_memory_equal(q[1] + 1, q[0] + 1, ZK_NARM * sizeof(double));
    zk_assert_near(q[1][0], 1.0, 0, "track of the infeasible point");
}

/* From q = 0 a joint move to q1 = 150 deg (SPEC 10.3: configurations
 * q1 = 25, 50, .. 125 deg at interpolation_points 5); a cube of 0.2 on the
 * forearm's line at q1 = 75 deg, 1.2 m from the S axis, is hit only by
 * the swing's third configuration. */
static void swing_request(zk_request_t *r)
{
    zk_test_start_at_zero(r, &M);
    double qp[ZK_NJ] = {0, 150 * M_PI / 180, 0, 0, 0, 0, 0};
    zk_tf_t t;
    zk_fk_tool(&M, qp, &t);
    zk_pose_from_tf(&t, &r->poses[r->n_poses++]);
    r->n_groups = r->n_lin = 1;
    r->group_sizes[0] = 1;
    r->lin_interpolation[0] = 0;
    r->interpolation_points = 5;
    const double a = 75 * M_PI / 180;
    r->n_obstacles = 1;
    r->obstacles[0] = (zk_obstacle_t){{1.2 * cos(a), 1.2 * sin(a), 2.556}, {0.1, 0.1, 0.1}, {1, 0, 0, 0}};
}

static void test_clearance_checks(void **st)
{
    (void)st;
    static double q[ZK_MAX_PATH][ZK_NJ], q2[ZK_MAX_PATH][ZK_NJ];
    static unsigned char ok[ZK_MAX_PATH], ok2[ZK_MAX_PATH];
    static zk_point_clearance_t c[ZK_MAX_PATH];
    char msg[ZK_MSG_MAX];
    zk_request_t r;
    swing_request(&r);
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_path_plan(&M, &r, &P, msg, sizeof msg), ZK_OK);
    assert_int_equal(P.n, 2);
    assert_int_equal(P.n_boxes, 1);
    assert_int_equal(P.move_entry[1], 1);
    double t = 0;
    assert_int_equal(zk_path_solve_clear(&M, &P, &t, q, ok, c), 1);
    assert_int_equal(ok[1], 1);            /* the pose itself is clear */
    zk_assert_near(q[1][1], 150 * M_PI / 180, 1e-9, "the pose's q1");
    assert_true(c[1].at > 0.5);
    assert_int_equal(c[1].move_bad, 1);
    assert_int_equal(c[1].move_j, 3);      /* q1 = 75 deg */
    assert_int_equal(c[1].move_link, ZK_LINK_FOREARM);
    assert_int_equal(c[1].move_obstacle, 0);
    assert_true(c[1].move == -0.12);       /* the forearm's axis runs through the cube */
    /* the same through zk_path_solve (no report) */
    assert_int_equal(zk_path_solve(&M, &P, &t, q2, ok2), 1);
    assert_memory_equal(q2, q, (size_t)P.n * sizeof q[0]);
    /* the neighbours of the hit configuration are clear: by hand, the
     * cube's corner is 0.1 sqrt 2 from its centre, the forearm 25 deg off */
    zk_clearance_t cl;
    double q50[ZK_NJ] = {0, 50 * M_PI / 180, 0, 0, 0, 0, 0};
    assert_int_equal(zk_clearance(&M, q50, P.boxes, 1, NULL, NULL, &cl), ZK_OK);
    assert_true(cl.clearance > 0);
    /* a straight entry line instead of the joint move is not a joint move */
    r.lin_interpolation[0] = 1;
    assert_int_equal(zk_path_plan(&M, &r, &P, msg, sizeof msg), ZK_OK);
    assert_int_equal(P.move_entry[P.n - 1], 0);
    /* interpolation_points 0: no swing configurations to check */
    swing_request(&r);
    r.interpolation_points = 0;
    assert_int_equal(zk_path_plan(&M, &r, &P, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_path_solve_clear(&M, &P, &t, q, ok, c), 0);
    assert_int_equal(c[1].move_j, 0);
    assert_true(isinf(c[1].move));
    /* a margin above the pose's clearance: the point is infeasible but
     * keeps its joints (the next point starts from them), and each swing
     * configuration at or below the margin counts one more */
    swing_request(&r);
    r.clearance_margin = 0.95;
    assert_int_equal(zk_path_plan(&M, &r, &P, msg, sizeof msg), ZK_OK);
    int bad = zk_path_solve_clear(&M, &P, &t, q, ok, c);
    assert_int_equal(ok[1], 0);
    assert_true(c[1].at <= 0.95);
    zk_assert_near(q[1][1], 150 * M_PI / 180, 1e-9, "joints kept");
    assert_true(c[1].move_bad >= 1);
    assert_int_equal(bad, 1 + c[1].move_bad);
    int count = 0;
    for (int j = 1; j <= 5; j++) {
        double qj[ZK_NJ];
        for (int i = 0; i < ZK_NJ; i++) qj[i] = q[0][i] + (q[1][i] - q[0][i]) * j / 6.0;
        assert_int_equal(zk_clearance(&M, qj, P.boxes, 1, NULL, NULL, &cl), ZK_OK);
        count += cl.clearance <= 0.95;
    }
    assert_int_equal(c[1].move_bad, count);
    /* no boxes: exactly zk_path_solve, nothing checked */
    swing_request(&r);
    r.n_obstacles = 0;
    assert_int_equal(zk_path_plan(&M, &r, &P, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_path_solve_clear(&M, &P, &t, q, ok, c), 0);
    assert_int_equal(zk_path_solve(&M, &P, &t, q2, ok2), 0);
    assert_memory_equal(q2, q, (size_t)P.n * sizeof q[0]);
    assert_true(isinf(c[1].at) && isinf(c[1].move));
    assert_int_equal(c[1].at_link, -1);
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_slerp),
        cmocka_unit_test(test_continuity_and_infeasible),
        cmocka_unit_test(test_clearance_checks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
