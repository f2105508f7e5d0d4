/* tests/test_genposes.c - the calibration pose sets (SPEC 9): the libccd
 * shapes against exact distances, the fixture cell's sets, each drop
 * reason provoked on a kept pose (a cage box around the gripper, a box in
 * a sight line, the reflectors turned away, the wrist folded onto the
 * forearm), and the setup keys' errors. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/json_io.h"
#include "calib/poses_gen.h"
#include "testutil.h"

static zk_model_t M;
static zk_cell_t *CELL;
static char *TEXT;
static size_t LEN;
static zk_meas_list_t KEPT;
static int DROPS[ZK_GEN_MAX_SETS][ZK_DROP_COUNT];

static int group_setup(void **st)
{
    (void)st;
    zk_model_nominal(&M);
    char msg[512];
    TEXT = zk_read_file("tests/data/calib_setup.json", &LEN, msg, sizeof msg);
    CELL = malloc(sizeof *CELL);
    if (!TEXT || !CELL || zk_cell_parse(TEXT, LEN, CELL, msg, sizeof msg)) return -1;
    return zk_genposes(CELL, &M, 4, NULL, &KEPT, DROPS, msg, sizeof msg) ? -1 : 0;
}

static int group_teardown(void **st)
{
    (void)st;
    zk_meas_free(&KEPT);
    free(CELL);
    free(TEXT);
    return 0;
}

/* Exact distance between segments (clamped closest points, by sampling
 * one parameter finely and solving the other exactly). */
static double seg_dist(const double a0[3], const double a1[3], const double b0[3], const double b1[3])
{
    double best = INFINITY, db[3], bb = 0;
    for (int i = 0; i < 3; i++) {
        db[i] = b1[i] - b0[i];
        bb += db[i] * db[i];
    }
    for (int k = 0; k <= 4000; k++) {
        double s = k / 4000.0, p[3], t = 0;
        for (int i = 0; i < 3; i++) p[i] = a0[i] + s * (a1[i] - a0[i]);
        for (int i = 0; i < 3; i++) t += (p[i] - b0[i]) * db[i];
        t = bb > 0 ? fmin(1, fmax(0, t / bb)) : 0;
        double d = 0;
        for (int i = 0; i < 3; i++) d += pow(p[i] - b0[i] - t * db[i], 2);
        best = fmin(best, sqrt(d));
    }
    return best;
}

static void test_capsules_against_distance(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 7);
    int hit = 0, miss = 0;
    for (int trial = 0; trial < 400; trial++) {
        double a0[3], a1[3], b0[3], b1[3];
        for (int i = 0; i < 3; i++) {
            a0[i] = zk_rng_uniform(&r, -1, 1);
            a1[i] = zk_rng_uniform(&r, -1, 1);
            b0[i] = zk_rng_uniform(&r, -1, 1);
            b1[i] = zk_rng_uniform(&r, -1, 1);
        }
        double ra = zk_rng_uniform(&r, 0.01, 0.3), rb = zk_rng_uniform(&r, 0.01, 0.3);
        double d = seg_dist(a0, a1, b0, b1);
        if (fabs(d - ra - rb) < 2e-3) continue; /* too close to call by sampling */
        zk_shape_t x, y;
        zk_shape_capsule(&x, a0, a1, ra);
        zk_shape_capsule(&y, b0, b1, rb);
        int want = d < ra + rb;
        if (zk_collide(&x, &y) != want) fail_msg("trial %d: distance %g, radii %g", trial, d, ra + rb);
        hit += want;
        miss += !want;
    }
    assert_true(hit > 50 && miss > 50);
}

static void test_capsule_box(void **st)
{
    (void)st;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 0.5};
    zk_shape_t box, cap;
    zk_shape_box_aabb(&box, lo, hi);
    /* a vertical capsule above the box: touching iff its bottom reaches z = 0.5 */
    for (int k = -3; k <= 3; k++) {
        if (k == 0) continue;
        double gap = k * 1e-3, a[3] = {0.5, 1, 0.5 + 0.1 + gap}, b[3] = {0.5, 1, 2};
        zk_shape_capsule(&cap, a, b, 0.1);
        assert_int_equal(zk_collide(&cap, &box), gap < 0);
    }
    /* beside a corner: the round end matters (distance to the corner edge) */
    double a[3] = {1.07, 2.07, 0.25}, b[3] = {1.07, 2.07, 0.3};
    zk_shape_capsule(&cap, a, b, 0.1); /* 0.099 from the vertical edge: touching */
    assert_int_equal(zk_collide(&cap, &box), 1);
    a[0] = b[0] = 1.075;
    a[1] = b[1] = 2.075; /* 0.106 */
    zk_shape_capsule(&cap, a, b, 0.1);
    assert_int_equal(zk_collide(&cap, &box), 0);
    /* a rotated box (45 deg about z) against an axis-aligned one */
    zk_shape_t rb = box;
    double c = sqrt(0.5);
    double R[3][3] = {{c, -c, 0}, {c, c, 0}, {0, 0, 1}};
    memcpy(rb.R, R, sizeof R);
    rb.h[0] = rb.h[1] = 0.5;
    rb.h[2] = 0.25;
    rb.c[0] = 1 + 0.5 * sqrt(2) - 0.01; /* its corner 0.01 inside the first box's face x = 1 */
    rb.c[1] = 1;
    rb.c[2] = 0.25;
    assert_int_equal(zk_collide(&rb, &box), 1);
    rb.c[0] += 0.02;
    assert_int_equal(zk_collide(&rb, &box), 0);
}

static void test_fixture_sets(void **st)
{
    (void)st;
    int total = 0, kept = 0;
    for (int s = 0; s < CELL->nsets; s++) {
        for (int d = 0; d < ZK_DROP_COUNT; d++) total += DROPS[s][d];
        kept += DROPS[s][ZK_DROP_NONE];
        assert_true(DROPS[s][ZK_DROP_NONE] > 10); /* every set contributes */
    }
    /* grids 3 x 288, tool_down 20, planes 3 x 24 points x 2 bulges */
    assert_int_equal(total, 3 * 288 + 20 + 3 * 48);
    assert_int_equal(kept, KEPT.n);
    assert_int_equal(KEPT.nsets, CELL->nsets);
    int nval = 0, bulge_up = 0, bulge_down = 0;
    for (int i = 0; i < KEPT.n; i++) {
        const zk_meas_t *me = &KEPT.m[i];
        assert_int_equal(zk_pose_check(CELL, &M, me->q, NULL, 0), ZK_DROP_NONE);
        assert_int_equal(me->have, 0u);
        nval += me->val;
        if (strncmp(KEPT.set_name[me->set], "plane", 5) == 0) {
            double bz;
            assert_int_equal(zk_ik_bulge_z(&M, me->q, &bz), ZK_OK);
            bulge_up += bz > 0;
            bulge_down += bz < 0;
        }
        if (strcmp(KEPT.set_name[me->set], "wall_pallet") == 0) {
            zk_tf_t T;
            zk_fk_tool(&M, me->q, &T);
            assert_true(T.R[2][2] < -1 + 1e-9); /* tool pointing down */
            assert_true(me->q[0] == 0);          /* at track 0 */
        }
    }
    assert_true(nval > KEPT.n / 5 && nval < KEPT.n / 3); /* every 4th of each set */
    assert_true(bulge_up > 10 && bulge_down > 10);
    assert_true(DROPS[0][ZK_DROP_SELF] > 0 && DROPS[0][ZK_DROP_CAGE] > 0 &&
                DROPS[0][ZK_DROP_FACING] > 0);
}

/* A kept grid pose with its reflectors' mean position. */
static const zk_meas_t *a_grid_pose(int skip)
{
    for (int i = 0; i < KEPT.n; i++)
        if (strcmp(KEPT.set_name[KEPT.m[i].set], "grid_0") == 0 && skip-- == 0) return &KEPT.m[i];
    fail_msg("no grid_0 pose");
    return NULL;
}

/* The fixture cell plus one cube (centre x, half size h) named name:
 * pose q's drop reason, its culprit in what. */
static zk_drop check_with_cube(const double q[ZK_NJ], const double x[3], double h,
                               const char *name, char *what, size_t wl)
{
    zk_cell_t *c = malloc(sizeof *c);
    memcpy(c, CELL, sizeof *c);
    double lo[3] = {x[0] - h, x[1] - h, x[2] - h}, hi[3] = {x[0] + h, x[1] + h, x[2] + h};
    zk_shape_box_aabb(&c->box[c->nboxes], lo, hi);
    strcpy(c->box_name[c->nboxes++], name);
    zk_drop d = zk_pose_check(c, &M, q, what, wl);
    free(c);
    return d;
}

static void test_drop_cage(void **st)
{
    (void)st;
    const zk_meas_t *me = a_grid_pose(0);
    zk_tf_t T;
    zk_fk_tool(&M, me->q, &T);
    double x[3]; /* a 10 cm cube just beyond the flange, in the gripper */
    for (int i = 0; i < 3; i++) x[i] = T.p[i] + 0.3 * T.R[i][2];
    char what[96];
    assert_int_equal(check_with_cube(me->q, x, 0.05, "scaffold", what, sizeof what), ZK_DROP_CAGE);
    assert_non_null(strstr(what, "gripper and cage box 'scaffold'"));
}

static void test_drop_sight(void **st)
{
    (void)st;
    const zk_meas_t *me = a_grid_pose(3);
    zk_tf_t T;
    zk_fk_tool(&M, me->q, &T);
    const double *r = CELL->refl[1], *tr = CELL->tracker_w;
    double x[3]; /* a 4 cm cube a third of the way from the tracker to reflector 2 */
    zk_tf_apply(&T, r, x);
    for (int i = 0; i < 3; i++) x[i] = tr[i] + (x[i] - tr[i]) / 3;
    char what[96];
    assert_int_equal(check_with_cube(me->q, x, 0.02, "lamp", what, sizeof what), ZK_DROP_SIGHT);
    assert_non_null(strstr(what, "reflector 2 behind lamp"));
    /* and without the lamp the pose is kept */
    assert_int_equal(zk_pose_check(CELL, &M, me->q, what, sizeof what), ZK_DROP_NONE);
}

static void test_drop_facing(void **st)
{
    (void)st;
    /* turn T by half a turn (within the cable rule): the reflectors look away */
    int done = 0;
    for (int i = 0; i < KEPT.n && !done; i++) {
        double q[ZK_NJ];
        memcpy(q, KEPT.m[i].q, sizeof q);
        q[6] += fabs(q[4] + q[6] + M_PI) <= M_PI * 0.74 ? M_PI : -M_PI;
        if (fabs(q[4] + q[6]) > M_PI * 0.74) continue;
        char what[96];
        assert_int_equal(zk_pose_check(CELL, &M, q, what, sizeof what), ZK_DROP_FACING);
        assert_non_null(strstr(what, "reflector"));
        done = 1;
    }
    assert_true(done);
    /* and the aim turns it back */
    double q[ZK_NJ];
    memcpy(q, a_grid_pose(5)->q, sizeof q);
    q[5] = -q[5];
    double cs = zk_aim_wrist(CELL, &M, q);
    assert_true(cs > cos(30 * M_PI / 180));
}

static void test_drop_self_and_limits(void **st)
{
    (void)st;
    double q[ZK_NJ] = {0, 0, 0, 0, 0, 2.2, 0}; /* the wrist folded 126 deg */
    char what[96];
    zk_cell_t *c = malloc(sizeof *c);
    memcpy(c, CELL, sizeof *c);
    c->nboxes = 0; /* no cage: only the robot itself */
    memcpy(c->tracker_w, (double[3]){2.3, 5.0, 2.6}, sizeof c->tracker_w); /* beside the reflector face */
    for (int k = 0; k < 3; k++) memcpy(c->normal[k], (double[3]){0, 0, 0}, 24);
    c->facing_max = M_PI; /* every direction counts as facing */
    assert_int_equal(zk_pose_check(c, &M, q, what, sizeof what), ZK_DROP_SELF);
    assert_non_null(strstr(what, "gripper"));
    q[5] = 0;
    if (zk_pose_check(c, &M, q, what, sizeof what) != ZK_DROP_NONE) fail_msg("straight: %s", what);
    q[2] = 1.4; /* beyond +76 deg */
    assert_int_equal(zk_pose_check(c, &M, q, what, sizeof what), ZK_DROP_LIMITS);
    assert_non_null(strstr(what, "joint 2"));
    q[2] = 0;
    q[4] = 2.0;
    q[6] = 1.0; /* |q4 + q6| > 135 deg */
    assert_int_equal(zk_pose_check(c, &M, q, what, sizeof what), ZK_DROP_LIMITS);
    assert_non_null(strstr(what, "cable"));
    free(c);
}

static void test_cell_errors(void **st)
{
    (void)st;
#define RF "\"reflectors_nominal_tool0\": [[0,0,0],[0.1,0,0],[0,0.1,0]], "
#define NR "\"reflector_normals_tool0\": [[0,-1,0],[0,-1,0],[0,-1,0]], "
#define TR "\"tracker_position_world_approx\": [4, -2, 1.4]"
#define V16 "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15"
    static const struct { const char *text, *want; } cases[] = {
        {"{" RF NR "\"sets\": []}", "tracker_position_world_approx: missing"},
        {"{" RF TR "}", "reflector_normals_tool0: missing"},
        {"{" RF NR TR ", \"cage\": [{\"name\": \"x\", \"min\": [0,0,0], \"max\": [1,0,1]}]}",
         "cage[0]: max[1] must exceed min[1]"},
        {"{" RF NR TR ", \"cage\": [{\"min\": [0,0,0], \"max\": [1,1,1], \"size\": 2}]}",
         "cage[0]: unknown key 'size'"},
        {"{" RF NR TR ", \"sets\": [{\"name\": \"a\", \"kind\": \"spiral\", \"track\": 0}]}",
         "sets.a.kind: want grid, tool_down or plane, not 'spiral'"},
        {"{" RF NR TR ", \"sets\": [{\"name\": \"a\", \"kind\": \"grid\", \"track\": 0, "
         "\"q1_deg\": [0], \"q2_deg\": [0], \"q3_deg\": [], \"q4_deg\": [0]}]}",
         "sets.a.q3_deg: want an array of 1 to 32 numbers, got 0"},
        {"{" RF NR TR ", \"sets\": [{\"name\": \"a\", \"kind\": \"plane\", \"track\": 0, "
         "\"y\": [0], \"z\": [1]}, {\"name\": \"a\", \"kind\": \"plane\", \"track\": 1, "
         "\"y\": [0], \"z\": [1]}]}", "sets[1].name: 'a' is used twice"},
        {"{" RF NR TR ", \"sets\": [{\"name\": \"a,b\", \"kind\": \"plane\", \"track\": 0}]}",
         "sets[0].name"},
        {"{" RF NR TR ", \"link_radii\": {\"elbow\": 5}}", "link_radii.elbow: 5 must be within [0.01, 1]"},
        {"{" RF NR TR ", \"sets\": [{\"name\": \"a\", \"kind\": \"grid\", \"track\": 0, "
         "\"q1_deg\": [" V16 "], \"q2_deg\": [" V16 "], \"q3_deg\": [" V16 "], \"q4_deg\": [" V16 "]}]}",
         "sets[0]: more than 50000 candidate poses"},
        {"{" RF NR TR ", \"link_radii\": {\"shoulder\": 0.2}}", "link_radii: unknown key 'shoulder'"},
        {"{" RF NR TR ", \"gripper_box_tool0\": {\"min\": [0,0,0], \"max\": [1,1,1], \"mins\": 1}}",
         "gripper_box_tool0: unknown key 'mins'"},
        {"{" RF NR TR ", \"gripper_box_tool0\": [0, 1]}", "gripper_box_tool0: want an object"},
        {"{" RF NR TR ", \"cage\": [3]}", "cage[0]: want an object"},
        {"{" RF NR TR ", \"cage\": {}}", "cage: want an array of at most 64 boxes"},
        {"{" RF NR TR ", \"sets\": 1}", "sets: want an array of at most 32 sets"},
        {"{" RF NR TR ", \"link_radii\": [0.2]}", "link_radii: want an object"},
        {"{" RF NR TR ", \"sets\": [{\"name\": \"a\", \"kind\": \"tool_down\", \"track\": 0, "
         "\"positions\": []}]}", "sets.a.positions: want an array of 1 to 128 rows [x, y, z], got 0"},
        {"{" RF NR TR ", \"sets\": [{\"name\": \"a\", \"kind\": \"tool_down\", \"track\": 0}]}",
         "sets.a.positions: missing (want an array of 1 to 128 rows [x, y, z])"},
        {"{\"reflectors_nominal_tool0\": [[0,0,0],[0.1,0,0],[0,2.5,0]], " NR TR "}",
         "reflectors_nominal_tool0[2][1]: 2.5 m must be within 2 m of the flange"},
    };
    zk_cell_t *c = malloc(sizeof *c);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char msg[256] = "";
        assert_int_equal(zk_cell_parse(cases[i].text, strlen(cases[i].text), c, msg, sizeof msg), -1);
        if (!strstr(msg, cases[i].want)) fail_msg("case %zu: '%s' lacks '%s'", i, msg, cases[i].want);
    }
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capsules_against_distance),
        cmocka_unit_test(test_capsule_box),
        cmocka_unit_test(test_fixture_sets),
        cmocka_unit_test(test_drop_cage),
        cmocka_unit_test(test_drop_sight),
        cmocka_unit_test(test_drop_facing),
        cmocka_unit_test(test_drop_self_and_limits),
        cmocka_unit_test(test_cell_errors),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
