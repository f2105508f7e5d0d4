/* tests/test_intervals.c - SPEC 4 track intervals: hand-computed cases for
 * each curve (upper circle, lower circle, inner boundary), an empty
 * intersection, a two-piece pose, bounds narrower than the limits, the
 * exact (IK) refinement, an unreachable pose named as such. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

static zk_model_t M;

/* A tool-down pose whose wrist centre P is at (px, py, pz) in W:
 * tool z = -z_W, P = tool0 + 0.225 z_W. */
static zk_pose_t pose_with_wrist(double px, double py, double pz)
{
    zk_pose_t p = {{px, py, pz - 0.225}, {0, 1, 0, 0}};
    return p;
}

/* the caller's line and expression in the failure message */
#define near(a, b) zk_assert_near(a, b, 1e-12, "interval end")

static void test_upper_circle_and_inner(void **st)
{
    (void)st;
    /* z = 2 (above the lower circle's centre): upper circle r <= 0.0035 +
     * sqrt(9.18 - 1.63^2); inner r >= 1 - 0.379 (z - 1)^2 = 0.621 */
    double z = 2.0, rhi = 0.0035 + sqrt(9.18 - 1.63 * 1.63), rlo = 1 - 0.379;
    zk_pose_t p = pose_with_wrist(2.0, 0, z + 0.456);
    zk_interval_t iv[2];
    int n = zk_pose_track_set(&M, &p, -1.132, 1.203, iv);
    assert_int_equal(n, 1); /* the mirrored piece [2 + rlo, 2 + rhi] is off the track */
    near(iv[0].lo, 2.0 - rhi);
    near(iv[0].hi, 1.203); /* 2 - rlo = 1.379 is beyond the track's end */
    /* narrower bounds clip */
    n = zk_pose_track_set(&M, &p, -0.2, 0.5, iv);
    assert_int_equal(n, 1);
    near(iv[0].lo, -0.2);
    near(iv[0].hi, 0.5);
    /* the inner boundary bites: P at x = 0.3 beyond the track end */
    p = pose_with_wrist(1.203 + rlo - 0.1, 0, z + 0.456);
    n = zk_pose_track_set(&M, &p, -1.132, 1.203, iv);
    assert_int_equal(n, 1);
    near(iv[0].hi, 1.203 - 0.1);
    /* |Py| beyond the inner radius: one piece around Px */
    p = pose_with_wrist(0.2, 1.0, z + 0.456);
    n = zk_pose_track_set(&M, &p, -1.132, 1.203, iv);
    assert_int_equal(n, 1);
    double w = sqrt(rhi * rhi - 1.0);
    near(iv[0].lo, fmax(-1.132, 0.2 - w));
    near(iv[0].hi, fmin(1.203, 0.2 + w));
}

static void test_lower_circle(void **st)
{
    (void)st;
    /* z = 0.2 < 0.9148: r in [max(1.429 - R_l, inner), 1.429 + R_l] with
     * R_l = sqrt(2.475 - 0.7148^2); inner r >= 1 - 0.173 * 0.64 */
    double z = 0.2, rl = sqrt(2.475 - 0.7148 * 0.7148);
    double rhi = 1.429 + rl, rlo = 1 - 0.173 * 0.64;
    assert_true(rhi < 0.0035 + sqrt(9.18 - 0.17 * 0.17)); /* lower circle binds */
    zk_pose_t p = pose_with_wrist(-1.0 - rlo - 0.05, 0.0, z + 0.456);
    zk_interval_t iv[2];
    int n = zk_pose_track_set(&M, &p, -1.132, 1.203, iv);
    assert_int_equal(n, 1);
    near(iv[0].lo, p.p[0] + rlo); /* the inner boundary */
    near(iv[0].hi, fmin(1.203, p.p[0] + rhi));
    /* below the lower circle entirely: nowhere */
    p = pose_with_wrist(0.5, 0.5, 0.456 + 0.9148 - sqrt(2.475) - 0.01);
    assert_int_equal(zk_pose_track_set(&M, &p, -1.132, 1.203, iv), 0);
    /* above the upper circle: nowhere */
    p = pose_with_wrist(0.5, 0.5, 0.456 + 0.37 + sqrt(9.18) + 0.01);
    assert_int_equal(zk_pose_track_set(&M, &p, -1.132, 1.203, iv), 0);
}

static void one_group(zk_request_t *r, const zk_pose_t *p, int n)
{
    zk_test_start_at_zero(r, &M);
    r->n_poses = 1 + n;
    for (int i = 0; i < n; i++) r->poses[1 + i] = p[i];
    r->n_groups = r->n_lin = 1;
    r->group_sizes[0] = n;
    r->lin_interpolation[0] = 1;
}

static void test_groups_and_errors(void **st)
{
    (void)st;
    zk_request_t r;
    char msg[ZK_MSG_MAX];
    zk_interval_t out[ZK_MAX_GROUPS];
    /* two poses: the intersection */
    zk_pose_t ps[2] = {pose_with_wrist(1.5, 1.2, 1.6), pose_with_wrist(0.2, 1.4, 1.5)};
    one_group(&r, ps, 2);
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_OK);
    zk_interval_t a[2], b[2];
    zk_pose_track_set(&M, &ps[0], -1.132, 1.203, a);
    zk_pose_track_set(&M, &ps[1], -1.132, 1.203, b);
    near(out[0].lo, fmax(a[0].lo, b[0].lo));
    near(out[0].hi, fmin(a[0].hi, b[0].hi));
    /* an empty intersection names the group */
    zk_pose_t far[2] = {pose_with_wrist(-3.3, 1.2, 1.6), pose_with_wrist(3.4, 1.2, 1.6)};
    one_group(&r, far, 2);
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_EEMPTY);
    assert_non_null(strstr(msg, "group_sizes[0]"));
    /* a two-piece pose names the pose: P on the track axis, mid-track */
    zk_pose_t axis = pose_with_wrist(0.0, 0.0, 2.456);
    one_group(&r, &axis, 1);
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_ETWOPIECE);
    assert_non_null(strstr(msg, "poses[1]"));
    /* ... but narrow bounds that keep one piece are fine */
    r.has_bounds = 1;
    r.bounds[0] = 0.7;
    r.bounds[1] = 1.0;
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_OK);
    near(out[0].lo, 0.7);
    near(out[0].hi, 1.0);
}

static void test_exact_mode(void **st)
{
    (void)st;
    /* the cable constraint forbids tool x pointing back at the track axis:
     * in the approximation's interval only part is admissible */
    /* tool x = -x_W, z down: the arm may not point within 45 deg of +x_W,
     * so P = (0.5, 0.8) is served only from t > 0.5 - 0.8 = -0.3 or so */
    zk_pose_t p = {{0.5, 0.8, 1.2}, {0, 0, 1, 0}};
    zk_interval_t approx[2], ex;
    int n = zk_pose_track_set(&M, &p, -1.0, 1.0, approx);
    assert_int_equal(n, 1);
    int ok = zk_pose_track_exact(&M, &p, ZK_CONFIG_ANY, approx[0], &ex);
    assert_true(ok);
    assert_true(ex.lo >= approx[0].lo && ex.hi <= approx[0].hi);
    assert_true(ex.hi - ex.lo < approx[0].hi - approx[0].lo); /* it did refine */
    zk_assert_near(ex.lo, -0.3, 0.05, "exact interval's lower end");
    double q[ZK_NARM];
    zk_tf_t t;
    zk_tf_from_pose(&p, &t);
    /* inside admissible, just outside (where it is not the approximation's
     * own end) not */
    assert_int_equal(zk_ik_nearest(&M, &t, 0.5 * (ex.lo + ex.hi), ZK_CONFIG_ANY, NULL, NULL, q), ZK_OK);
    if (ex.lo > approx[0].lo + 1e-6) {
        assert_int_equal(zk_ik_nearest(&M, &t, ex.lo + 1e-7, ZK_CONFIG_ANY, NULL, NULL, q), ZK_OK);
        assert_int_not_equal(zk_ik_nearest(&M, &t, ex.lo - 1e-6, ZK_CONFIG_ANY, NULL, NULL, q), ZK_OK);
    }
    if (ex.hi < approx[0].hi - 1e-6) {
        assert_int_equal(zk_ik_nearest(&M, &t, ex.hi - 1e-7, ZK_CONFIG_ANY, NULL, NULL, q), ZK_OK);
        assert_int_not_equal(zk_ik_nearest(&M, &t, ex.hi + 1e-6, ZK_CONFIG_ANY, NULL, NULL, q), ZK_OK);
    }
    /* a pose no track value can serve: none */
    zk_pose_t back = {{1.6, 0, 1.2}, {0, 0, 1, 0}};
    int nb = zk_pose_track_set(&M, &back, -1.0, 1.0, approx);
    assert_true(nb == 1);
    assert_int_equal(zk_pose_track_exact(&M, &back, ZK_CONFIG_ANY, approx[0], &ex), 0);
    /* in a request the exact mode names that pose: reachable, never
     * admissible (it was an empty interval of its group) */
    zk_request_t r;
    char msg[ZK_MSG_MAX];
    zk_interval_t out[ZK_MAX_GROUPS];
    one_group(&r, &back, 1);
    r.exact_intervals = 1;
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_ENOADMISSIBLE);
    assert_string_equal(msg, "poses[1]: no admissible IK solution at any track position in "
                             "[-1.132, 1.203] (exact_intervals)");
}

static void test_unreachable_pose(void **st)
{
    (void)st;
    zk_request_t r;
    char msg[ZK_MSG_MAX];
    zk_interval_t out[ZK_MAX_GROUPS];
    /* the second pose of the group is beyond reach from the whole track:
     * named as unreachable, not as an empty interval of group 0 */
    zk_pose_t ps[2] = {pose_with_wrist(0.2, 1.4, 1.5), pose_with_wrist(0.2, 4.5, 1.5)};
    one_group(&r, ps, 2);
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_EUNREACHABLE);
    assert_string_equal(msg, "poses[2]: out of reach from every track position [-1.132, 1.203] (SPEC 4)");
    /* reachable from the track, but not from inside the request's bounds:
     * the message says where */
    zk_pose_t near_end = pose_with_wrist(4.0, 0.5, 1.5);
    one_group(&r, &near_end, 1);
    zk_interval_t all[2];
    assert_int_equal(zk_pose_track_set(&M, &near_end, -1.132, 1.203, all), 1);
    assert_true(all[0].lo > 0.5);
    r.has_bounds = 1;
    r.bounds[0] = -1.0;
    r.bounds[1] = 0.5;
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_EUNREACHABLE);
    char want[ZK_MSG_MAX];
    snprintf(want, sizeof want, "poses[1]: out of reach from every track position in extaxis_bounds "
             "[-1, 0.5]; reachable from [%.6g, 1.203]", all[0].lo);
    assert_string_equal(msg, want);
    /* each pose reachable, never together: still the group's empty interval */
    zk_pose_t far[2] = {pose_with_wrist(-3.3, 1.2, 1.6), pose_with_wrist(3.4, 1.2, 1.6)};
    one_group(&r, far, 2);
    for (int i = 0; i < 2; i++) assert_int_equal(zk_pose_track_set(&M, &far[i], -1.132, 1.203, all), 1);
    assert_int_equal(zk_intervals(&M, &r, out, msg, sizeof msg), ZK_EEMPTY);
    assert_non_null(strstr(msg, "group_sizes[0]: the group can stand nowhere"));
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_upper_circle_and_inner),
        cmocka_unit_test(test_lower_circle),
        cmocka_unit_test(test_groups_and_errors),
        cmocka_unit_test(test_unreachable_pose),
        cmocka_unit_test(test_exact_mode),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
