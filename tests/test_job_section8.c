/* tests/test_job_section8.c - the shipped section-8 job (jobs/section8.json)
 * against the requests of the old hard-coded generator of SPEC 8, stored
 * as tests/data/section8_requests.jsonl (the 80 requests of the optimized
 * chain as `zk wall --write-requests` wrote them before the generator
 * became the job's): each cycle rebuilt from its stored start, every number
 * equal bit for bit. (The first version of this test compared in-process
 * with the old generator, byte for byte: git log.) And the obstacles of
 * SPEC 10.4, written out from its text, for a few cycles. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "common/io.h"
#include "common/json_io.h"
#include "jobs/job.h"

static zk_model_t M;
static zk_job_t J;

static void same(const void *a, const void *b, size_t n, int k, const char *what)
{
    if (memcmp(a, b, n)) fail_msg("cycle %d: %s differ", k, what);
}

static void test_fixture(void **st)
{
    (void)st;
    size_t len;
    char msg[ZK_MSG_MAX];
    char *text = zk_read_file("tests/data/section8_requests.jsonl", &len, msg, sizeof msg);
    if (!text) fail_msg("%s", msg);
    zk_request_t *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    char *line = text;
    int k = 0;
    while (*line) {
        char *end = strchr(line, '\n');
        assert_non_null(end);
        k++;
        assert_int_equal(zk_json_read_request(line, (size_t)(end - line), &M, a, msg, sizeof msg), ZK_OK);
        double prev[ZK_NJ] = {a->start_extaxis};
        memcpy(prev + 1, a->seed, sizeof a->seed);
        assert_int_equal(zk_job_request(&J, &M, k, k == 1 ? NULL : prev, 0, b, msg, sizeof msg), 0);
        assert_int_equal(a->n_poses, b->n_poses);
        same(a->poses, b->poses, (size_t)a->n_poses * sizeof a->poses[0], k, "poses");
        assert_int_equal(a->n_groups, b->n_groups);
        same(a->group_sizes, b->group_sizes, (size_t)a->n_groups * sizeof a->group_sizes[0], k, "group_sizes");
        assert_int_equal(a->n_lin, b->n_lin);
        same(a->lin_interpolation, b->lin_interpolation, (size_t)a->n_lin * sizeof(int), k, "lin_interpolation");
        same(&a->start_extaxis, &b->start_extaxis, sizeof(double), k, "start_extaxis");
        assert_int_equal(a->has_seed, b->has_seed);
        same(a->seed, b->seed, sizeof a->seed, k, "seeds");
        same(a->weights, b->weights, 5 * sizeof(double), k, "weights");
        same(a->speeds, b->speeds, sizeof a->speeds, k, "speeds");
        assert_int_equal(a->max_feval, b->max_feval);
        assert_int_equal(a->interpolation_points, b->interpolation_points);
        same(&a->time_limit_s, &b->time_limit_s, sizeof(double), k, "time limits");
        assert_int_equal(a->has_bounds, b->has_bounds);
        same(a->bounds, b->bounds, sizeof a->bounds, k, "bounds");
        assert_int_equal(a->n_config, b->n_config);
        assert_int_equal(a->cond_mode, b->cond_mode);
        assert_int_equal(a->exact_intervals, b->exact_intervals);
        assert_int_equal(a->start_from_joints, b->start_from_joints);
        assert_int_equal(b->n_obstacles, 0); /* "obstacles": false */
        line = end + 1;
    }
    assert_int_equal(k, 80);
    free(text);
    free(a);
    free(b);
}

/* SPEC 10.4 written out: the boxes of cycle k as [lo, hi] corners, in the
 * generator's order (wall rows, then per pallet its base and its stacks by
 * depth row, right then left, then the nozzle's stand). */
static int spec104(int k, double lo[][3], double hi[][3])
{
    int n = 0, row = (k - 1) / 8 + 1, col = (k - 1) % 8;
#define BOX(x0, x1, y0, y1, z0, z1)                                                                        \
    do {                                                                                                   \
        lo[n][0] = (x0), hi[n][0] = (x1), lo[n][1] = (y0), hi[n][1] = (y1), lo[n][2] = (z0), hi[n][2] = (z1); \
        n++;                                                                                               \
    } while (0)
    for (int r = 1; r < row; r++) {
        double s = r % 2 == 0 ? -0.125 : 0;
        BOX(-2.0 + s, 2.0 + s, 1.85, 2.15, 0.25 * (r - 1), 0.25 * r);
    }
    if (col > 0) {
        double s = row % 2 == 0 ? -0.125 : 0;
        double place_x = -1.75 + 0.5 * col + s;
        BOX(-2.0 + s, place_x - 0.25, 1.85, 2.15, 0.25 * (row - 1), 0.25 * row);
    }
    static const int stairs[5][4] = {{1, 3, 6, 10}, {2, 5, 9, 14}, {4, 8, 13, 17}, {7, 12, 16, 19}, {11, 15, 18, 20}};
    for (int p = 0; p < 2; p++) {
        double xc = p ? -0.7 : 0.7;
        BOX(xc - 0.5, xc + 0.5, -2.2, -1.0, 0, 0.15);
        for (int d = 0; d < 4; d++)
            for (int side = 0; side < 2; side++) {
                int top = 0;
                for (int i = 0; i < 5; i++) { /* layer 5 - i */
                    int pair = 40 * p + 2 * (stairs[i][d] - 1) + side; /* 0-based, the job's order */
                    if (pair >= k && 5 - i > top) top = 5 - i;        /* not taken before k nor by k */
                }
                if (!top) continue;
                double yd = -1.15 - 0.30 * d;
                BOX(side ? xc - 0.5 : xc, side ? xc : xc + 0.5, yd - 0.15, yd + 0.15, 0.15, 0.15 + 0.25 * top);
            }
    }
    BOX(2.15, 2.25, -0.05, 0.05, 0, 1.0);
#undef BOX
    return n;
}

static void test_obstacles_104(void **st)
{
    (void)st;
    zk_obstacle_t ob[ZK_MAX_OBSTACLES];
    double lo[64][3], hi[64][3];
    int lo_n = 99, hi_n = 0;
    for (int k = 1; k <= 80; k++) {
        int n = zk_job_obstacles(&J, k, ob, ZK_MAX_OBSTACLES);
        assert_int_equal(n, spec104(k, lo, hi));
        lo_n = n < lo_n ? n : lo_n;
        hi_n = n > hi_n ? n : hi_n;
        for (int i = 0; i < n; i++) {
            assert_true(ob[i].q[0] == 1 && ob[i].q[1] == 0 && ob[i].q[2] == 0 && ob[i].q[3] == 0);
            for (int a = 0; a < 3; a++) {
                zk_assert_near(ob[i].c[a] - ob[i].h[a], lo[i][a], 1e-12, "cycle %d box %d axis %d lo", k, i, a);
                zk_assert_near(ob[i].c[a] + ob[i].h[a], hi[i][a], 1e-12, "cycle %d box %d axis %d hi", k, i, a);
            }
        }
    }
    /* by hand: cycle 1 has both pallets full (16 stacks, the first's right
     * stack of depth row 1 up to layer 4: its top pair is this cycle's),
     * cycle 80 the nine rows, row 10's first seven pairs and empty pallets */
    assert_int_equal(zk_job_obstacles(&J, 1, ob, ZK_MAX_OBSTACLES), 19);
    zk_assert_near(ob[1].c[2] + ob[1].h[2], 0.15 + 4 * 0.25, 1e-12, "cycle 1, right stack of depth row 1");
    zk_assert_near(ob[2].c[2] + ob[2].h[2], 0.15 + 5 * 0.25, 1e-12, "cycle 1, left stack of depth row 1");
    assert_int_equal(zk_job_obstacles(&J, 80, ob, ZK_MAX_OBSTACLES), 13);
    zk_assert_near(ob[9].c[0] - ob[9].h[0], -2.125, 1e-12, "cycle 80, row 10's run from");
    zk_assert_near(ob[9].c[0] + ob[9].h[0], 1.375, 1e-12, "cycle 80, row 10's run to");
    /* cycle 12 (row 2, pair 3): row 1 whole, row 2 from -2.125 to -0.625 */
    assert_int_equal(zk_job_obstacles(&J, 12, ob, ZK_MAX_OBSTACLES), 21);
    zk_assert_near(ob[0].c[0] - ob[0].h[0], -2.0, 1e-12, "row 1 from");
    zk_assert_near(ob[0].c[0] + ob[0].h[0], 2.0, 1e-12, "row 1 to");
    zk_assert_near(ob[1].c[0] - ob[1].h[0], -2.125, 1e-12, "row 2 from");
    zk_assert_near(ob[1].c[0] + ob[1].h[0], -0.625, 1e-12, "row 2 to");
    zk_assert_near(ob[1].c[2] - ob[1].h[2], 0.25, 1e-12, "row 2 bottom");
    print_message("section 8: %d to %d obstacles per cycle\n", lo_n, hi_n);
    /* the request carries them when asked */
    zk_request_t *r = calloc(1, sizeof *r);
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_request(&J, &M, 12, NULL, 1, r, msg, sizeof msg), 0);
    assert_int_equal(r->n_obstacles, 21);
    assert_memory_equal(r->obstacles, ob, 21 * sizeof ob[0]);
    assert_int_equal(zk_request_validate(r, &M, msg, sizeof msg), ZK_OK);
    free(r);
}

int main(void)
{
    zk_model_nominal(&M);
    char msg[ZK_MSG_MAX];
    if (zk_job_load("jobs/section8.json", &J, msg, sizeof msg)) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixture),
        cmocka_unit_test(test_obstacles_104),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    zk_job_free(&J);
    return rc;
}
