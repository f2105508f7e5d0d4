/* tests/test_wall.c - the wall study of SPEC 8 as the job generator
 * (SPEC 11.2) makes it from the shipped section-8 job: cycle count, group
 * sizes, pose values at hand-checked places, the pallet staircase order,
 * the extra group only for the left pallet, chaining, and the baseline
 * rule per row. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "jobs/job.h"

static zk_model_t M;
static zk_job_t J; /* the shipped section-8 job */

/* The old generator's calls, on the job (dies on a generator error). */
static const zk_job_cycle_t *describe(int cycle)
{
    assert_true(cycle >= 1 && cycle <= J.n_cycles);
    return &J.cycles[cycle - 1];
}

static void request(int cycle, const double *prev, zk_request_t *r)
{
    char msg[ZK_MSG_MAX];
    if (zk_job_request(&J, &M, cycle, prev, 0, r, msg, sizeof msg)) fail_msg("cycle %d: %s", cycle, msg);
}

static void pos(const zk_pose_t *p, double x, double y, double z)
{
    if (!(fabs(p->p[0] - x) < 1e-12 && fabs(p->p[1] - y) < 1e-12 && fabs(p->p[2] - z) < 1e-12))
        fail_msg("pose (%g, %g, %g), want (%g, %g, %g)", p->p[0], p->p[1], p->p[2], x, y, z);
}

static void quat(const zk_pose_t *p, const double q[4])
{
    for (int i = 0; i < 4; i++) assert_true(fabs(p->q[i] - q[i]) < 1e-15);
}

static void test_places(void **st)
{
    (void)st;
    assert_int_equal(J.n_cycles, 80);
    assert_int_equal(J.rows, 10);
    assert_int_equal(J.n_skipped, 0);
    struct { int cycle, row, col; double x, z; } cases[] = {
        {1, 1, 0, -1.75, 0.30},  {8, 1, 7, 1.75, 0.30},    /* row 1: odd */
        {9, 2, 0, -1.875, 0.55}, {16, 2, 7, 1.625, 0.55},  /* row 2: shifted -0.125 */
        {73, 10, 0, -1.875, 2.55}, {80, 10, 7, 1.625, 2.55},
        {33, 5, 0, -1.75, 1.30}, {36, 5, 3, -0.25, 1.30},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const zk_job_cycle_t *c = describe(cases[i].cycle);
        assert_int_equal(c->row, cases[i].row);
        assert_int_equal(c->pair, cases[i].col);
        assert_int_equal(c->wall, 0);
        assert_true(fabs(c->place[0] - cases[i].x) < 1e-12);
        assert_true(fabs(c->place[1] - 2.0) < 1e-12);
        assert_true(fabs(c->place[2] - cases[i].z) < 1e-12);
    }
}

static void test_staircase(void **st)
{
    (void)st;
    /* SPEC 8's table: position -> (layer from the top, depth row) */
    static const int table[5][4] = {{1, 3, 6, 10}, {2, 5, 9, 14}, {4, 8, 13, 17},
                                    {7, 12, 16, 19}, {11, 15, 18, 20}};
    int seen[21] = {0};
    for (int k = 1; k <= 80; k++) {
        const zk_job_cycle_t *c = describe(k);
        assert_int_equal(c->pallet, k > 40);
        assert_int_equal(c->left_pair, (k - 1) % 2); /* right pair first */
        assert_int_equal(c->position, ((k - 1) % 40) / 2 + 1);
        assert_int_equal(table[5 - c->layer][c->depth - 1], c->position);
        if (k <= 40) seen[c->position]++;
        assert_int_equal(c->g_extra, c->pallet ? 1 : -1);
        assert_int_equal(c->n_extra, c->pallet);
    }
    for (int p = 1; p <= 20; p++) assert_int_equal(seen[p], 2);
}

static void test_requests(void **st)
{
    (void)st;
    zk_request_t r;
    const double s = 0.70710678118654752;
    const double qp[4] = {0, s, -s, 0}, qw[4] = {0, s, s, 0}, qn[4] = {0, 1, 0, 0};
    /* cycle 1: the start at q = 0, right pallet, right pair at the top,
     * depth row 1 */
    request(1, NULL, &r);
    assert_int_equal(r.n_groups, 3);
    int sizes1[3] = {3, 5, 3}, lin1[3] = {0, 1, 1};
    assert_memory_equal(r.group_sizes, sizes1, sizeof sizes1);
    assert_memory_equal(r.lin_interpolation, lin1, sizeof lin1);
    assert_int_equal(r.n_poses, 12);
    pos(&r.poses[0], 2.140, 0, 2.556);
    assert_true(r.has_seed && r.start_extaxis == 0 && r.seed[3] == 0);
    pos(&r.poses[1], 0.7, -1.0, 1.9); quat(&r.poses[1], qp);
    pos(&r.poses[2], 0.95, -1.15, 1.45); /* layer 5 top at 1.40, flange 0.05 above */
    pos(&r.poses[3], 1.3, -1.0, 1.9);    /* its (right) depart */
    pos(&r.poses[4], 2.2, -0.4, 1.35); quat(&r.poses[4], qn);
    pos(&r.poses[5], 2.2, 0.4, 1.35);
    pos(&r.poses[8], 1.6, 1.0, 1.8); quat(&r.poses[8], qw);
    pos(&r.poses[9], -1.75 + 0.35, 2.0 - 0.35, 0.30 + 0.20); /* approach */
    pos(&r.poses[10], -1.75, 2.0, 0.30);
    pos(&r.poses[11], -1.75, 1.65, 0.30);
    assert_true(r.has_bounds && r.bounds[0] == -1 && r.bounds[1] == 1);
    assert_int_equal(r.max_feval, 50);
    assert_int_equal(r.interpolation_points, 5);
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_request_validate(&r, &M, msg, sizeof msg), ZK_OK);
    /* cycle 2 (left pair) chains on the previous path end */
    double prev[ZK_NJ] = {0.3, 0.1, 0.2, -0.1, 0.4, 0.9, -0.2};
    request(2, prev, &r);
    int sizes2[3] = {4, 5, 3};
    assert_memory_equal(r.group_sizes, sizes2, sizeof sizes2);
    pos(&r.poses[0], -1.75, 1.65, 0.30); /* cycle 1's wall depart */
    quat(&r.poses[0], qw);
    assert_true(r.start_extaxis == 0.3);
    assert_memory_equal(r.seed, prev + 1, sizeof r.seed);
    pos(&r.poses[2], 0.45, -1.15, 1.45); /* the left pair */
    pos(&r.poses[3], 0.1, -1.0, 1.9);    /* its (left) depart */
    pos(&r.poses[4], 1.3, -1.0, 1.9);    /* then the right depart */
    /* cycle 41: the left pallet and its extra group */
    request(41, prev, &r);
    int sizes41[4] = {3, 1, 5, 3}, lin41[4] = {0, 1, 1, 1};
    assert_int_equal(r.n_groups, 4);
    assert_memory_equal(r.group_sizes, sizes41, sizeof sizes41);
    assert_memory_equal(r.lin_interpolation, lin41, sizeof lin41);
    pos(&r.poses[1], -0.7, -1.0, 1.9);
    pos(&r.poses[2], -0.45, -1.15, 1.45);
    pos(&r.poses[4], 1.3, -1.0, 1.9); /* the extra group: right pallet's right depart */
    request(80, prev, &r);
    int sizes80[4] = {4, 1, 5, 3};
    assert_memory_equal(r.group_sizes, sizes80, sizeof sizes80);
    pos(&r.poses[2], -0.95, -2.05, 0.45); /* position 20: bottom layer, depth row 4 */
    pos(&r.poses[r.n_poses - 2], 1.625, 2.0, 2.55);
}

static void test_baseline(void **st)
{
    (void)st;
    double t[ZK_MAX_GROUPS];
    for (int k = 1; k <= 32; k++) { /* rows 1-4: all at 0 */
        zk_job_baseline(&J, k, NULL, t);
        for (int g = 0; g < 4; g++) assert_true(t[g] == 0);
    }
    struct { int cycle; double lay; } cases[] = {
        {33, -1.0},   /* x -1.75 -> -1.05, clamped */
        {36, 0.45},   /* x -0.25 -> +0.45 */
        {37, -0.45},  /* x +0.25 -> -0.45 */
        {40, 1.0},    /* x 1.75 -> 1.05, clamped */
        {44, 0.325},  /* row 6, x -0.375 */
        {45, -0.575}, /* row 6, x 0.125: sign(x) = +1 */
        {80, 0.925},  /* row 10, x 1.625 */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const zk_job_cycle_t *c = describe(cases[i].cycle);
        zk_job_baseline(&J, cases[i].cycle, NULL, t);
        assert_true(fabs(t[c->g_lay] - cases[i].lay) < 1e-12);
        for (int g = 0; g < c->g_lay; g++) assert_true(t[g] == 0); /* pick, extra, foam */
    }
    /* then into the group's interval, as an operator would move the robot */
    zk_interval_t box[4] = {{-0.2, 0.3}, {0.1, 0.4}, {-1, -0.5}, {0.9, 1}};
    assert_int_equal(zk_job_baseline(&J, 41, box, t), 3);
    assert_true(t[0] == 0 && t[1] == 0.1 && t[2] == -0.5 && t[3] == 0.9);
}

int main(void)
{
    zk_model_nominal(&M);
    char msg[ZK_MSG_MAX];
    if (zk_job_section8(&J, msg, sizeof msg)) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_places),
        cmocka_unit_test(test_staircase),
        cmocka_unit_test(test_requests),
        cmocka_unit_test(test_baseline),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    zk_job_free(&J);
    return rc;
}
