/* tools/bench/bench_calib.c - the calibration benchmark (SPEC 9): the fixture
 * cell's pose sets (tests/data/calib_setup.json), realistic synthetic
 * measurements (10 % outliers, 0.3 mm sag), then end to end in-process:
 * CSV text -> parse -> filter -> both LM stages -> model file and JSON
 * report. Medians over repeated runs; the error tables of one run. */
#include "bench/bench.h"
#include "common/clock.h"
#include "common/stats.h"
#include "calib/calib.h"
#include "common/json_io.h"
#include "common/model_io.h"
#include "calib/poses_gen.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double zk__median(double *v, int n)
{
    return zk_percentile(v, (size_t)n, 50);
}

/* One calibration of n poses (the fixture's, cycled, measured afresh) for
 * the memory figure: SPEC 9 sizes are bounded by ZK_CAL_MAX_POSES, and the
 * peak is the dense Jacobian plus SPQR's copy and factor of it. */
static void zk__peak(const zk_model_t *m, const zk_cal_setup_t *s, const zk_meas_list_t *poses,
                     int n, zk_cal_result_t *r)
{
    zk_meas_list_t big = *poses;
    big.n = big.cap = n;
    big.m = malloc(sizeof *big.m * (size_t)n);
    int *outl = calloc((size_t)n, sizeof *outl);
    if (!big.m || !outl) zk_bench_fail("calibration: out of memory");
    for (int i = 0; i < n; i++) big.m[i] = poses->m[i % poses->n];
    zk_cal_sim_opts_t o;
    zk_cal_sim_defaults(&o);
    o.seed = 2027;
    o.outlier_fraction = 0.10;
    zk_model_t tm;
    zk_cal_meas_params_t truth;
    char msg[512];
    if (zk_cal_simulate(m, s, &o, &big, outl, &tm, &truth, msg, sizeof msg))
        zk_bench_fail(msg);
    double before = zk_bench_peak_rss_mb(), t0 = zk_clock_now();
    if (zk_calibrate(m, s, &big, NULL, NULL, r, msg, sizeof msg)) zk_bench_fail(msg);
    printf("  %-46s %8.1f ms   peak RSS %.0f MiB (%.0f MiB before it; %d poses kept)\n",
           "one calibration of 20000 poses (the maximum)", (zk_clock_now() - t0) * 1e3,
           zk_bench_peak_rss_mb(), before, r->filter.kept);
    free(outl);
    free(big.m);
}

void zk_bench_calibration(int reps)
{
    const char *path = "tests/data/calib_setup.json";
    char msg[512];
    size_t len;
    char *text = zk_read_file(path, &len, msg, sizeof msg);
    zk_cell_t *cell = malloc(sizeof *cell);
    zk_cal_result_t *r = malloc(sizeof *r);
    zk_cal_setup_t s;
    zk_model_t m;
    zk_model_nominal(&m);
    if (!cell || !r) zk_bench_fail("calibration: out of memory");
    if (!text || zk_cal_setup_parse(text, len, &s, msg, sizeof msg) ||
        zk_cell_parse(text, len, cell, msg, sizeof msg)) {
        printf("calibration: %s (run from the project root)\n", msg);
        zk_bench_fail("calibration: no fixture");
    }
    static int drops[ZK_GEN_MAX_SETS][ZK_DROP_COUNT];
    zk_meas_list_t l;
    double t0 = zk_clock_now();
    if (zk_genposes(cell, &m, 4, NULL, &l, drops, msg, sizeof msg)) zk_bench_fail(msg);
    double t_gen = zk_clock_now() - t0;
    int cand = 0;
    for (int i = 0; i < cell->nsets; i++)
        for (int d = 0; d < ZK_DROP_COUNT; d++) cand += drops[i][d];
    zk_meas_list_t poses = l; /* reflectors empty: the 20000-pose run's source */
    poses.m = malloc(sizeof *poses.m * (size_t)l.n);
    if (!poses.m) zk_bench_fail("calibration: out of memory");
    memcpy(poses.m, l.m, sizeof *poses.m * (size_t)l.n);
    poses.cap = l.n;
    zk_cal_sim_opts_t o;
    zk_cal_sim_defaults(&o);
    o.seed = 2026;
    o.outlier_fraction = 0.10;
    o.deflection = 3e-4;
    int *outl = calloc((size_t)l.n, sizeof *outl);
    zk_model_t tm;
    zk_cal_meas_params_t truth;
    if (!outl) zk_bench_fail("calibration: out of memory");
    if (zk_cal_simulate(&m, &s, &o, &l, outl, &tm, &truth, msg, sizeof msg)) zk_bench_fail(msg);
    char *csv = NULL;
    size_t csvlen = 0;
    FILE *f = open_memstream(&csv, &csvlen);
    if (!f || zk_meas_write(f, &l) | fclose(f)) zk_bench_fail("calibration: out of memory");
    printf("\ncalibration (SPEC 9): fixture cell, %d candidates -> %d poses in %.0f ms "
           "(genposes); realistic data: 10 %% outliers, 0.3 mm sag\n", cand, l.n, t_gen * 1e3);
    double *tt = malloc(sizeof(double) * (size_t)reps), *tf = malloc(sizeof(double) * (size_t)reps);
    FILE *nul = fopen("/dev/null", "w");
    if (!tt || !tf || !nul) zk_bench_fail("calibration: out of memory or no /dev/null");
    for (int k = 0; k < reps; k++) {
        double a = zk_clock_now();
        zk_meas_list_t lp;
        if (zk_meas_parse(csv, csvlen, &lp, msg, sizeof msg)) zk_bench_fail(msg);
        double b = zk_clock_now();
        if (zk_calibrate(&m, &s, &lp, NULL, NULL, r, msg, sizeof msg)) zk_bench_fail(msg);
        double c = zk_clock_now();
        char *js = zk_cal_report_json(r);
        if (!js) zk_bench_fail("calibration: out of memory");
        zk_tool_model_write(nul, &r->model);
        fputs(js, nul);
        free(js);
        zk_meas_free(&lp);
        tt[k] = zk_clock_now() - a;
        tf[k] = c - b;
    }
    fclose(nul);
    int np = 0;
    for (int j = 0; j < r->nparams; j++) np += r->param[j].identifiable && !r->param[j].fixed;
    printf("  %-46s %8.1f ms   (target <= 1000 ms)\n", "end to end: CSV, filter, 2 stages, outputs",
           zk__median(tt, reps) * 1e3);
    printf("  %-46s %8.1f ms   (%d runs; %d poses kept, %d parameters, %d + %d iterations)\n",
           "the fit alone (zk_calibrate)", zk__median(tf, reps) * 1e3, reps, r->filter.kept, np,
           r->iterations[0], r->iterations[1]);
    int nout = 0;
    for (int i = 0; i < l.n; i++) nout += outl[i] != 0;
    printf("  dropped: %d missing, %d distance (simulated outliers: %d)\n", r->filter.missing,
           r->filter.distance, nout);
    zk_cal_report_print(stdout, r);
    /* last: the process's peak RSS is then this run's */
    zk__peak(&m, &s, &poses, ZK_CAL_MAX_POSES, r);
    free(tt);
    free(tf);
    free(csv);
    free(outl);
    zk_meas_free(&poses);
    zk_meas_free(&l);
    free(text);
    free(cell);
    free(r);
}
