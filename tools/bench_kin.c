/* tools/bench_kin.c - kinematics benchmarks: FK, the closed-form branches,
 * IK with variants and admissibility, the nearest choice, the cond pair,
 * and IK on a calibrated model (Newton). Inputs cycle through 4096 random
 * reachable configurations so nothing is constant-folded. */
#include "bench.h"
#include "zednik/zednik.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define NCFG 4096

typedef struct zk__bk_t {
    zk_model_t model, cal;
    double q[NCFG][ZK_NJ];
    zk_tf_t pose[NCFG], pose_cal[NCFG];
} zk__bk_t;

/* The harness alone: an indirect call and the input lookup. */
static double zk__empty(void *c, long i)
{
    zk__bk_t *b = c;
    return b->q[i % NCFG][1];
}

static double zk__fk(void *c, long i)
{
    zk__bk_t *b = c;
    zk_tf_t t;
    zk_fk_tool(&b->model, b->q[i % NCFG], &t);
    return t.p[0];
}

static double zk__fk_all(void *c, long i)
{
    zk__bk_t *b = c;
    zk_fk_t f;
    zk_fk(&b->model, b->q[i % NCFG], &f);
    return f.frame[3].p[2];
}

static double zk__branches(void *c, long i)
{
    zk__bk_t *b = c;
    zk_ik_sol_t s[ZK_IK_MAX_BRANCHES];
    int n;
    zk_ik_branches(&b->model, &b->pose[i % NCFG], b->q[i % NCFG][0], NULL, s, &n);
    return s[0].q[1] + n;
}

static double zk__solve_check(void *c, long i)
{
    zk__bk_t *b = c;
    zk_ik_sol_t s[ZK_IK_MAX_SOLUTIONS];
    int n;
    zk_ik_solve(&b->model, &b->pose[i % NCFG], b->q[i % NCFG][0], NULL, s, &n);
    unsigned acc = 0;
    for (int k = 0; k < n; k++) acc += zk_ik_check(&b->model, &s[k], ZK_CONFIG_ANY);
    return acc + n;
}

static double zk__nearest(void *c, long i)
{
    zk__bk_t *b = c;
    double out[ZK_NARM];
    const double *prev = b->q[(i + 1) % NCFG] + 1;
    zk_ik_nearest(&b->model, &b->pose[i % NCFG], b->q[i % NCFG][0], ZK_CONFIG_ANY, prev,
                  NULL, out);
    return out[0];
}

static double zk__nearest_cal(void *c, long i)
{
    zk__bk_t *b = c;
    double out[ZK_NARM];
    zk_ik_nearest(&b->cal, &b->pose_cal[i % NCFG], b->q[i % NCFG][0], ZK_CONFIG_ANY,
                  b->q[i % NCFG] + 1, NULL, out);
    return out[0];
}

static double zk__cond_pair(void *c, long i)
{
    zk__bk_t *b = c;
    double ct, cr;
    zk_cond(&b->model, b->q[i % NCFG], ZK_COND_ROWS, &ct, &cr);
    return ct + cr;
}

static zk_fk_t zk__frames[NCFG];

static double zk__cond_only(void *c, long i)
{
    (void)c;
    double ct, cr;
    zk_cond_from_fk(&zk__frames[i % NCFG], ZK_COND_ROWS, &ct, &cr);
    return ct + cr;
}

void zk_bench_kinematics(long calls)
{
    zk__bk_t *b = malloc(sizeof *b);
    zk_model_nominal(&b->model);
    b->cal = b->model;
    static const double err[ZK_NJ] = {0, 1.5e-3, -1.2e-3, 0.8e-3, 1.9e-3, -1.1e-3, 0.6e-3};
    for (int k = 1; k < ZK_NJ; k++) {
        b->cal.joint[k].dtheta = err[k];
        b->cal.joint[k].dalpha = -0.5 * err[k];
        b->cal.joint[k].da = 0.5 * err[k];
    }
    b->cal.joint[2].beta = 0.7e-3;
    zk_model_validate(&b->cal, NULL, 0);
    srand(1);
    for (int k = 0; k < NCFG; k++) {
        for (int j = 0; j < ZK_NJ; j++) {
            const zk_joint_t *jt = &b->model.joint[j];
            b->q[k][j] = jt->min + (jt->max - jt->min) * (0.05 + 0.9 * rand() / (double)RAND_MAX);
        }
        /* keep the wrist inside the cable limit, as real path points are */
        b->q[k][6] = fmod(b->q[k][6], 1.0) - b->q[k][4] * 0.0;
        zk_fk_tool(&b->model, b->q[k], &b->pose[k]);
        zk_fk_tool(&b->cal, b->q[k], &b->pose_cal[k]);
        zk_fk(&b->model, b->q[k], &zk__frames[k]);
    }
    int reps = 15;
    long batch = calls / reps;
    zk_bench_result_t r;
    printf("kinematics (median ns per call over %d batches of %ld)\n", reps, batch);
    r = zk_bench_run(zk__empty, b, batch, reps);
    zk_bench_print("harness overhead (in every figure below)", &r, 0);
    r = zk_bench_run(zk__fk, b, batch, reps);
    zk_bench_print("FK, tool frame (zk_fk_tool)", &r, 100);
    r = zk_bench_run(zk__fk_all, b, batch, reps);
    zk_bench_print("FK, all frames (zk_fk)", &r, 0);
    r = zk_bench_run(zk__branches, b, batch, reps);
    zk_bench_print("IK, 8 closed-form branches", &r, 450);
    r = zk_bench_run(zk__solve_check, b, batch, reps);
    zk_bench_print("IK, all variants + admissibility", &r, 1000);
    r = zk_bench_run(zk__nearest, b, batch, reps);
    zk_bench_print("IK, nearest admissible (zk_ik_nearest)", &r, 0);
    r = zk_bench_run(zk__cond_only, b, batch, reps);
    zk_bench_print("cond pair from frames (zk_cond_from_fk)", &r, 200);
    r = zk_bench_run(zk__cond_pair, b, batch, reps);
    zk_bench_print("cond pair incl. FK (zk_cond)", &r, 0);
    r = zk_bench_run(zk__nearest_cal, b, batch / 10, reps);
    zk_bench_print("IK nearest, calibrated model (Newton)", &r, 0);
    free(b);
}
