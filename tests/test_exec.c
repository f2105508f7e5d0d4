/* tests/test_exec.c - SPEC 13's executed time: T_i against closed-form
 * rest-to-rest profiles (triangle, trapezoid, the switch at d = v^2 / a),
 * synchronized axes, a linear move through entry points, the stops, the
 * accelerations from the model or a factor K, bad input refused; the
 * model's amax key, its plausibility and its hash. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

/* The time of a rest-to-rest move from its phases, worked out apart from
 * the library's formula: accelerate to the peak speed, cruise, brake. */
static double phases(double d, double v, double a)
{
    double vp = fmin(v, sqrt(a * d));  /* the peak speed reached */
    double ramp = vp / a;              /* each of the two ramps */
    double dr = vp * vp / (2 * a);     /* distance of one ramp */
    return 2 * ramp + (d - 2 * dr) / v;
}

static void test_axis_time(void **state)
{
    (void)state;
    const double v = 1.5, a = 3.0; /* the switch at v^2 / a = 0.75 */
    const double ds[] = {0, 1e-9, 0.1, 0.5, 0.75, 0.75 + 1e-12, 1, 3, 40};
    for (size_t i = 0; i < sizeof ds / sizeof ds[0]; i++)
        zk_assert_near(zk_exec_axis_time(ds[i], v, a), phases(ds[i], v, a), 1e-12, "d = %g", ds[i]);
    /* the closed forms themselves: triangle, trapezoid, continuous at the switch */
    zk_assert_near(zk_exec_axis_time(0.3, v, a), 2 * sqrt(0.3 / 3.0), 1e-15, "triangle");
    zk_assert_near(zk_exec_axis_time(2.0, v, a), 2.0 / 1.5 + 0.5, 1e-15, "trapezoid");
    zk_assert_near(zk_exec_axis_time(0.75, v, a), 1.0, 1e-15, "switch: d/v + v/a");
    zk_assert_near(zk_exec_axis_time(0.75 * (1 - 1e-12), v, a), 1.0, 1e-11, "switch: 2 sqrt(d/a)");
    assert_true(zk_exec_axis_time(0, v, a) == 0);
    /* always at least the velocity-only time, at most it plus v / a */
    for (double d = 0.01; d < 5; d *= 1.7) {
        double t = zk_exec_axis_time(d, v, a);
        assert_true(t >= d / v && t <= d / v + v / a + 1e-15);
    }
    /* bad input: NaN, never a number */
    assert_true(isnan(zk_exec_axis_time(1, v, 0)));
    assert_true(isnan(zk_exec_axis_time(1, v, -2)));
    assert_true(isnan(zk_exec_axis_time(1, 0, a)));
    assert_true(isnan(zk_exec_axis_time(-1, v, a)));
    assert_true(isnan(zk_exec_axis_time(NAN, v, a)));
    assert_true(isnan(zk_exec_axis_time(1, NAN, a)));
    assert_true(isnan(zk_exec_axis_time(1, v, INFINITY)));
}

static const double V[ZK_NJ] = {0.5, 1, 1, 1, 2, 2, 2};
static const double A[ZK_NJ] = {1, 2, 4, 2, 4, 4, 4};

/* One joint move from the start to a pose: the slowest axis's profile,
 * the axes synchronized to it (not the sum, not the velocity-only max). */
static void test_joint_move(void **state)
{
    (void)state;
    double q[2][ZK_NJ] = {{0}, {0.2, -0.3, 0.05, 0, 1.2, 0, 0}};
    unsigned char ok[2] = {1, 1};
    short pose[2] = {0, 1};
    double t;
    assert_int_equal(zk_exec_time((const double(*)[ZK_NJ])q, ok, pose, 2, V, A, &t), ZK_OK);
    double want = 0;
    for (int i = 0; i < ZK_NJ; i++) want = fmax(want, phases(fabs(q[1][i]), V[i], A[i]));
    /* track: triangle, 2 sqrt(0.2) = 0.894; joint 4: trapezoid 0.6 + 0.5 = 1.1 */
    zk_assert_near(want, 1.1, 1e-15, "the slowest axis is joint 4's trapezoid");
    zk_assert_near(t, want, 1e-15, "joint move");
    /* consecutive poses of a group: one move each, rest to rest */
    double q3[3][ZK_NJ] = {{0}, {0.2, 0, 0, 0, 0, 0, 0}, {0.2, 0, 0, 0, 0, 0, 0.1}};
    unsigned char ok3[3] = {1, 1, 1};
    short pose3[3] = {0, 1, 2}, grp3[3] = {-1, 0, 1};
    double tg[2];
    assert_int_equal(zk_exec_parts((const double(*)[ZK_NJ])q3, ok3, grp3, pose3, 3, V, A, tg, 2), ZK_OK);
    zk_assert_near(tg[0], 2 * sqrt(0.2 / 1.0), 1e-15, "group 0: the track's triangle");
    zk_assert_near(tg[1], 2 * sqrt(0.1 / 4.0), 1e-15, "group 1: joint 6's triangle");
}

/* A linear move: start, two entry points, the group's first pose, then a
 * second pose. The line costs the velocity-only sum plus the largest ramp
 * excess over the axes' whole distances; the last segment is its own move. */
static void test_linear_move(void **state)
{
    (void)state;
    double q[5][ZK_NJ] = {{0},
                          {0.1, 0.2, 0, 0, 0, 0, 0},
                          {0.2, 0.5, 0, 0, 0, 0, 0},
                          {0.3, 0.6, 0.01, 0, 0, 0, 0},
                          {0.3, 0.6, 0.01, 0, 0, 0, 0.5}};
    unsigned char ok[5] = {1, 1, 1, 1, 1};
    short pose[5] = {0, -1, -2, 1, 2}, grp[5] = {-1, 0, 0, 0, 0};
    double tg[1];
    assert_int_equal(zk_exec_parts((const double(*)[ZK_NJ])q, ok, grp, pose, 5, V, A, tg, 1), ZK_OK);
    /* segments at speed: max(0.1/0.5, 0.2/1) = 0.2, max(0.2, 0.3) = 0.3,
     * max(0.2, 0.1, 0.01) = 0.2: sum 0.7. L = (0.3, 0.6, 0.01): the track
     * 0.3 >= v^2/a = 0.25: trapezoid, excess v/a = 0.5; joint 1 0.6 >=
     * 0.5: excess 0.5; joint 2 0.01 < 0.25: 2 sqrt(0.01/4) - 0.01 = 0.09 */
    double line = 0.7 + 0.5;
    double last = 2 * sqrt(0.5 / 4.0); /* joint 6's triangle */
    zk_assert_near(tg[0], line + last, 1e-14, "line plus the last pose's move");
    /* an infeasible entry point is skipped (its segments joined), as
     * criterion 1 skips it */
    ok[2] = 0;
    assert_int_equal(zk_exec_parts((const double(*)[ZK_NJ])q, ok, grp, pose, 5, V, A, tg, 1), ZK_OK);
    double seg1 = 0.2, seg2 = fmax(0.2 / 0.5, 0.4 / 1.0); /* q1 -> q3 */
    zk_assert_near(tg[0], seg1 + seg2 + 0.5 + last, 1e-14, "entry point 2 skipped");
    /* with every entry point infeasible the move has one segment */
    ok[1] = 0;
    assert_int_equal(zk_exec_parts((const double(*)[ZK_NJ])q, ok, grp, pose, 5, V, A, tg, 1), ZK_OK);
    double one = fmax(zk_exec_axis_time(0.3, 0.5, 1), zk_exec_axis_time(0.6, 1, 2));
    zk_assert_near(tg[0], one + last, 1e-14, "one segment: rest to rest");
}

static void test_bad_input(void **state)
{
    (void)state;
    char msg[ZK_MSG_MAX];
    double a[ZK_NJ];
    memcpy(a, A, sizeof a);
    a[2] = -1;
    assert_int_equal(zk_exec_check(V, a, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "accel[2]: -1 must be > 0");
    a[2] = 0;
    assert_int_equal(zk_exec_check(V, a, msg, sizeof msg), ZK_ERANGE);
    a[2] = NAN;
    assert_int_equal(zk_exec_check(V, a, msg, sizeof msg), ZK_ENONFINITE);
    assert_non_null(strstr(msg, "accel[2]"));
    double v[ZK_NJ];
    memcpy(v, V, sizeof v);
    v[0] = 0;
    assert_int_equal(zk_exec_check(v, A, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "speeds[0]: 0 must be > 0");
    double q[2][ZK_NJ] = {{0}, {1, 0, 0, 0, 0, 0, 0}};
    unsigned char ok[2] = {1, 1};
    short pose[2] = {0, 1};
    double t = 7;
    assert_int_equal(zk_exec_time((const double(*)[ZK_NJ])q, ok, pose, 2, V, a, &t), ZK_ENONFINITE);
    assert_true(t == 7); /* untouched */
    assert_int_equal(zk_exec_time((const double(*)[ZK_NJ])q, ok, NULL, 2, V, A, &t), ZK_EINVAL);
    assert_int_equal(zk_exec_time((const double(*)[ZK_NJ])q, ok, pose, 0, V, A, &t), ZK_EINVAL);
    short grp[2] = {-1, 3};
    double tg[2] = {7, 7};
    assert_int_equal(zk_exec_parts((const double(*)[ZK_NJ])q, ok, grp, pose, 2, V, A, tg, 2), ZK_EINVAL);
    assert_true(tg[0] == 7 && tg[1] == 7); /* untouched, as the header says */
}

/* The accelerations: the model's amax where given, else K v_i. */
static void test_accel_rule(void **state)
{
    (void)state;
    zk_model_t m;
    zk_model_nominal(&m);
    char msg[ZK_MSG_MAX];
    double acc[ZK_NJ];
    assert_int_equal(zk_exec_accel(&m, V, 2, acc, msg, sizeof msg), ZK_OK);
    for (int i = 0; i < ZK_NJ; i++) zk_assert_near(acc[i], 2 * V[i], 0, "K v, axis %d", i);
    assert_int_equal(zk_exec_accel(&m, V, 0, acc, msg, sizeof msg), ZK_EMODEL);
    assert_string_equal(msg, "joint 0 amax: the model has none and no acceleration factor was given");
    m.joint[3].amax = 7.5;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_OK);
    assert_int_equal(zk_exec_accel(&m, V, 2, acc, msg, sizeof msg), ZK_OK);
    assert_true(acc[3] == 7.5 && acc[2] == 2 * V[2]);
    for (int i = 0; i < ZK_NJ; i++) m.joint[i].amax = 1 + i;
    assert_int_equal(zk_exec_accel(&m, V, 0, acc, msg, sizeof msg), ZK_OK);
    for (int i = 0; i < ZK_NJ; i++) assert_true(acc[i] == 1 + i);
    assert_int_equal(zk_exec_accel(&m, V, -1, acc, msg, sizeof msg), ZK_ERANGE);
    assert_non_null(strstr(msg, "acceleration factor: -1 1/s: want 0 (the model's amax only) or within [0.001, 1000]"));
    assert_int_equal(zk_exec_accel(&m, V, 1e-300, acc, msg, sizeof msg), ZK_ERANGE);
    assert_int_equal(zk_exec_accel(&m, V, NAN, acc, msg, sizeof msg), ZK_ENONFINITE);
    assert_int_equal(zk_exec_accel(NULL, V, 2, acc, msg, sizeof msg), ZK_EINVAL);
}

/* amax in the model: validated, in the hash only when given. */
static void test_model_amax(void **state)
{
    (void)state;
    zk_model_t m;
    char msg[ZK_MSG_MAX];
    zk_model_nominal(&m);
    assert_true(zk_model_hash(&m) == 0x5c33384c08ba09b2ull); /* as before amax existed */
    uint64_t h0 = zk_model_hash(&m);
    m.joint[0].amax = 0.8;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_OK);
    uint64_t h1 = zk_model_hash(&m);
    assert_true(h1 != h0);
    m.joint[0].amax = 0.9;
    assert_true(zk_model_hash(&m) != h1);
    m.joint[0].amax = 0;
    assert_true(zk_model_hash(&m) == h0);
    m.joint[4].amax = -1;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "joint 4 amax: -1 outside (0, 1000] rad/s^2");
    m.joint[4].amax = NAN;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_ENONFINITE);
    assert_string_equal(msg, "joint 4 amax: non-finite number");
    m.joint[4].amax = 0;
    m.joint[0].amax = 2000;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "joint 0 amax: 2000 outside (0, 1000] m/s^2");
}

/* The text: `amax = X` in a [jointk] section; 0 is refused (absent is
 * none); the value counts in the hash. */
static void test_model_text_amax(void **state)
{
    (void)state;
    static const char *th[7] = {"0", "1.5707963267948966", "-1.5707963267948966", "0", "0", "0", "0"};
    static const char *al[7] = {"1.5707963267948966", "-1.5707963267948966", "3.141592653589793",
                                "-1.5707963267948966", "1.5707963267948966", "-1.5707963267948966",
                                "3.141592653589793"};
    static const char *dd[7] = {"0", "1.106", "0", "0", "-1.59", "0", "-0.225"};
    static const char *aa[7] = {"0", "0.325", "1.15", "0.3", "0", "0", "0"};
    const char *extra[3] = {"", "amax = 2.5\n", "amax = 0\n"};
    uint64_t h[2];
    for (int x = 0; x < 3; x++) {
        char buf[4096] = "format = zednik-model-1\ncarriage_height = 0.456\ncable_limit = 2.356\n"
                         "world_base = 0 0 0 0.5 -0.5 0.5 -0.5\n";
        for (int k = 0; k < 7; k++) {
            char sec[300];
            snprintf(sec, sizeof sec, "[joint%d]\ntype = %s\ntheta = %s\nd = %s\na = %s\nalpha = %s\n"
                     "min = -1\nmax = 1\nvmax = 1\n%s", k, k ? "revolute" : "prismatic", th[k], dd[k],
                     aa[k], al[k], k == 2 ? extra[x] : "");
            strcat(buf, sec);
        }
        zk_model_t m;
        char msg[ZK_MSG_MAX];
        zk_status st = zk_model_parse(buf, strlen(buf), &m, msg, sizeof msg);
        if (x == 2) {
            assert_int_equal(st, ZK_ERANGE);
            assert_non_null(strstr(msg, "amax: 0 is no bound; leave the key out"));
            continue;
        }
        assert_int_equal(st, ZK_OK);
        assert_true(m.joint[2].amax == (x ? 2.5 : 0));
        h[x] = zk_model_hash(&m);
    }
    assert_true(h[0] != h[1]);
}

/* time_model and accel_factor in a request's settings (SPEC 13). */
static void test_request_time_model(void **state)
{
    (void)state;
    zk_model_t m;
    zk_model_nominal(&m);
    zk_request_t *r = test_malloc(sizeof *r);
    zk_request_defaults(r, &m);
    char msg[ZK_MSG_MAX];
    zk_setting_fault_t f;
    assert_int_equal(r->time_model, ZK_TIME_VELOCITY);
    assert_true(r->accel_factor == 0);
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_OK);
    r->time_model = ZK_TIME_ACCEL; /* the nominal model has no amax */
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_EMODEL);
    assert_int_equal(f.field, ZK_SETTING_TIME_MODEL);
    assert_string_equal(msg, "time_model: \"accel\" needs acceleration limits: joint 0 has no amax in the "
                             "model and the request no accel_factor");
    /* without a model (a job's parse) it waits for one */
    assert_int_equal(zk_request_check_settings_at(r, NULL, &f, msg, sizeof msg), ZK_OK);
    r->accel_factor = 2;
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_OK);
    r->accel_factor = 0;
    for (int i = 0; i < ZK_NJ; i++) m.joint[i].amax = 3;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_OK);
    m.joint[5].amax = 0;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_EMODEL);
    assert_non_null(strstr(msg, "joint 5 has no amax"));
    r->accel_factor = -1;
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_ERANGE);
    assert_int_equal(f.field, ZK_SETTING_ACCEL_FACTOR);
    assert_string_equal(msg, "accel_factor: -1 1/s: want 0 (the model's amax only) or within [0.001, 1000]");
    r->accel_factor = 1e-300; /* below 0.001: a path's time of 1e151 s is no answer */
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_ERANGE);
    assert_int_equal(f.field, ZK_SETTING_ACCEL_FACTOR);
    r->accel_factor = NAN;
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_ENONFINITE);
    assert_string_equal(msg, "accel_factor: non-finite number");
    r->accel_factor = 0;
    r->time_model = 2;
    assert_int_equal(zk_request_check_settings_at(r, &m, &f, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "time_model: 2 is not velocity (0) or accel (1)");
    test_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axis_time),   cmocka_unit_test(test_joint_move),
        cmocka_unit_test(test_linear_move), cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_accel_rule),  cmocka_unit_test(test_model_amax),
        cmocka_unit_test(test_model_text_amax), cmocka_unit_test(test_request_time_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
