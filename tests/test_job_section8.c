/* tests/test_job_section8.c - the shipped section-8 job (jobs/section8.json)
 * against the old hard-coded generator of SPEC 8 (tools/wall/wall_gen.c),
 * in-process, cycle by cycle, every byte of every request. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "jobs/job.h"
#include "wall/wall_gen.h"

static zk_model_t M;

static void test_against_old(void **st)
{
    (void)st;
    zk_job_t J;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_load("jobs/section8.json", &J, msg, sizeof msg), 0);
    assert_int_equal(J.n_cycles, 80);
    zk_request_t *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
    zk_rng_t rng;
    zk_rng_seed(&rng, 8);
    for (int k = 1; k <= 80; k++) {
        double prev[ZK_NJ];
        zk_rand_config(&rng, &M, 0.01, prev);
        zk_wall_cycle_t info;
        memset(a, 0x5a, sizeof *a);
        memset(b, 0x5a, sizeof *b);
        zk_wall_request(&M, k, k == 1 ? NULL : prev, a, &info);
        memcpy(a->weights, (double[]){1, 1, 1, 1, 1}, sizeof a->weights); /* as zk wall applied them */
        assert_int_equal(zk_job_request(&J, &M, k, k == 1 ? NULL : prev, 0, b, msg, sizeof msg), 0);
        assert_int_equal(a->n_poses, b->n_poses);
        for (int p = 0; p < a->n_poses; p++)
            if (memcmp(&a->poses[p], &b->poses[p], sizeof a->poses[p]))
                fail_msg("cycle %d pose %d: (%.17g %.17g %.17g | %.17g %.17g %.17g %.17g) vs "
                         "(%.17g %.17g %.17g | %.17g %.17g %.17g %.17g)", k, p,
                         a->poses[p].p[0], a->poses[p].p[1], a->poses[p].p[2], a->poses[p].q[0],
                         a->poses[p].q[1], a->poses[p].q[2], a->poses[p].q[3], b->poses[p].p[0],
                         b->poses[p].p[1], b->poses[p].p[2], b->poses[p].q[0], b->poses[p].q[1],
                         b->poses[p].q[2], b->poses[p].q[3]);
        if (memcmp(a, b, sizeof *a)) fail_msg("cycle %d: the requests differ beside the poses", k);
        const zk_job_cycle_t *c = &J.cycles[k - 1];
        assert_int_equal(c->row, info.row);
        assert_int_equal(c->pair, info.col);
        assert_int_equal(c->pallet, info.left_pallet);
        assert_int_equal(c->position, info.position);
        assert_int_equal(c->layer, info.layer);
        assert_int_equal(c->depth, info.depth);
        assert_int_equal(c->left_pair, info.left_pair);
        assert_int_equal(c->g_extra, info.g_extra);
        assert_int_equal(c->g_foam, info.g_foam);
        assert_int_equal(c->g_lay, info.g_lay);
        assert_memory_equal(c->place, info.place, sizeof c->place);
        double ta[ZK_MAX_GROUPS], tb[ZK_MAX_GROUPS];
        zk_wall_baseline(&info, ta);
        zk_job_baseline(&J, k, NULL, tb);
        for (int g = 0; g < c->n_groups; g++) {
            ta[g] = fmin(fmax(ta[g], -1.0), 1.0);
            assert_memory_equal(&ta[g], &tb[g], sizeof ta[g]);
        }
    }
    free(a);
    free(b);
    zk_job_free(&J);
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_against_old)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
