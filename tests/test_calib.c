/* tests/test_calib.c - the calibrator (SPEC 9): the measurement CSV (strict,
 * errors naming the line), the Arun fit, filtering, recovery of a known
 * truth from clean synthetic data within 3 reported sigmas, realistic data
 * (outliers, unmodelled sag), the sign-off arithmetic (the chi-square of
 * the weighted fit, raw and scaled sigmas, warnings, the tolerance, the
 * inputs' SHA-256), unidentifiable setups reported, and the
 * calibrated model in the optimizer's loop. The poses are the fixture
 * cell's (tests/data/calib_setup.json through zk_genposes). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "calib/calib.h"
#include "common/json_io.h"
#include "calib/poses_gen.h"
#include "zednik/opw.h"
#include "testutil.h"

static zk_model_t M;
static zk_cal_setup_t S;
static zk_meas_list_t POSES; /* from genposes, reflectors empty */
static zk_cal_result_t RES;  /* one result buffer: it is large */

static int group_setup(void **st)
{
    (void)st;
    zk_model_nominal(&M);
    char msg[512];
    size_t len;
    char *text = zk_read_file("tests/data/calib_setup.json", &len, msg, sizeof msg);
    if (!text) return -1;
    zk_cell_t *cell = malloc(sizeof *cell);
    static int drops[ZK_GEN_MAX_SETS][ZK_DROP_COUNT];
    int rc = !cell || zk_cal_setup_parse(text, len, &S, msg, sizeof msg) ||
             zk_cell_parse(text, len, cell, msg, sizeof msg) ||
             zk_genposes(cell, &M, 4, NULL, &POSES, drops, msg, sizeof msg);
    free(text);
    free(cell);
    return rc ? -1 : 0;
}

static int group_teardown(void **st)
{
    (void)st;
    zk_meas_free(&POSES);
    return 0;
}

static void copy_list(const zk_meas_list_t *a, zk_meas_list_t *b)
{
    *b = *a;
    b->m = malloc(sizeof *b->m * (size_t)a->n);
    assert_non_null(b->m);
    memcpy(b->m, a->m, sizeof *b->m * (size_t)a->n);
    b->cap = a->n;
}

/* ---- CSV ----------------------------------------------------------------- */

#define HDR "set,q0,q1,q2,q3,q4,q5,q6,r1x,r1y,r1z,r2x,r2y,r2z,r3x,r3y,r3z,split\n"
#define ROW "A,0,0.1,0.2,0.3,0.4,0.5,0.6,1,2,3,4,5,6,7,8,9,cal\n"

static void test_csv_errors(void **st)
{
    (void)st;
    static const struct { const char *text, *want; } cases[] = {
        {"", "no header"},
        {"set,q0\n", "line 1: header"},
        {HDR ROW "A,0,0.1\n", "line 3: 3 fields"},
        {HDR ROW ROW "B,0,x,0,0,0,0,0,,,,,,,,,,cal\n", "line 4: field 'q1': not a finite"},
        {HDR "A,0,0,,0,0,0,0,,,,,,,,,,cal\n", "line 2: field 'q2': empty"},
        {HDR "A,0,0,0,0,0,0,0,1,2,,,,,,,,cal\n", "line 2: reflector 1: partly measured"},
        {HDR "A,0,0,0,0,0,0,0,1,2,3,4,5,6,7,8,9e999,val\n", "line 2: field 'r3z'"},
        {HDR "A,0,0,0,0,0,0,0,,,,,,,,,,test\n", "line 2: field 'split'"},
        {HDR "A b,0,0,0,0,0,0,0,,,,,,,,,,cal\n", "line 2: field 'set'"},
        {HDR "A,0,0,0,0,0,0,0,,,,,,,,,,cal,extra\n", "line 2: more than 18"},
        {HDR "A,nan,0,0,0,0,0,0,,,,,,,,,,cal\n", "line 2: field 'q0'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        zk_meas_list_t l;
        char msg[256] = "";
        assert_int_equal(zk_meas_parse(cases[i].text, strlen(cases[i].text), &l, msg, sizeof msg), -1);
        if (!strstr(msg, cases[i].want)) fail_msg("case %zu: '%s' lacks '%s'", i, msg, cases[i].want);
        assert_null(l.m); /* nothing left allocated */
    }
    zk_meas_list_t l;
    char msg[256] = "";
    static const char nul[] = HDR "A,0,0,0,0,0,0,0,,,,,,,,,,cal\0\n";
    assert_int_equal(zk_meas_parse(nul, sizeof nul - 1, &l, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "line 2: NUL byte"));
    /* more poses than ZK_CAL_MAX_POSES: refused at the first one too many */
    static const char row[] = "A,0,0,0,0,0,0,0,,,,,,,,,,cal\n";
    size_t n = ZK_CAL_MAX_POSES + 1, len = strlen(HDR) + n * strlen(row);
    char *big = malloc(len + 1), *p = big;
    p += sprintf(p, "%s", HDR);
    for (size_t i = 0; i < n; i++) p += sprintf(p, "%s", row);
    assert_int_equal(zk_meas_parse(big, len, &l, msg, sizeof msg), -1);
    char want[64];
    snprintf(want, sizeof want, "line %d: more than %d poses", ZK_CAL_MAX_POSES + 2, ZK_CAL_MAX_POSES);
    assert_non_null(strstr(msg, want));
    assert_int_equal(zk_meas_parse(big, len - strlen(row), &l, msg, sizeof msg), 0);
    assert_int_equal(l.n, ZK_CAL_MAX_POSES);
    zk_meas_free(&l);
    free(big);
}

static void test_csv_round_trip(void **st)
{
    (void)st;
    const char text[] = "# comment\r\n" HDR ROW "\nB,1,0,0,0,0,0,0,,,,4,5,6,7,8,9,val\n";
    zk_meas_list_t l, l2;
    char msg[256];
    assert_int_equal(zk_meas_parse(text, sizeof text - 1, &l, msg, sizeof msg), 0);
    assert_int_equal(l.n, 2);
    assert_int_equal(l.nsets, 2);
    assert_int_equal(l.m[0].have, 7u);
    assert_int_equal(l.m[1].have, 6u); /* reflector 1 not measured */
    assert_int_equal(l.m[1].val, 1);
    assert_int_equal(l.m[1].line, 5);
    assert_true(l.m[0].q[6] == 0.6 && l.m[0].r[2][2] == 9);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(zk_meas_write(f, &l), 0);
    fclose(f);
    assert_int_equal(zk_meas_parse(buf, len, &l2, msg, sizeof msg), 0);
    assert_int_equal(l2.n, 2);
    for (int i = 0; i < 2; i++) {
        assert_memory_equal(l.m[i].q, l2.m[i].q, sizeof l.m[i].q);
        assert_int_equal(l.m[i].have, l2.m[i].have);
        for (int k = 0; k < 3; k++)
            if (l.m[i].have & (1u << k)) assert_memory_equal(l.m[i].r[k], l2.m[i].r[k], 24);
    }
    free(buf);
    zk_meas_free(&l);
    zk_meas_free(&l2);
}

/* ---- the rigid fit --------------------------------------------------------- */

static void test_rigid_fit(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 11);
    for (int trial = 0; trial < 50; trial++) {
        double w[3] = {zk_rng_uniform(&r, -3, 3), zk_rng_uniform(&r, -3, 3), zk_rng_uniform(&r, -3, 3)};
        double R[3][3], t[3] = {zk_rng_uniform(&r, -5, 5), zk_rng_uniform(&r, -5, 5), 1}, a[12][3], b[12][3];
        zk_rot_exp(w, R);
        int planar = trial % 2; /* every other cloud lies in a plane: the reflection fix */
        for (int i = 0; i < 12; i++) {
            for (int c = 0; c < 3; c++) a[i][c] = zk_rng_uniform(&r, -1, 1);
            if (planar) a[i][2] = 0.3;
            zk_rot_apply(R, a[i], b[i]);
            for (int c = 0; c < 3; c++) b[i][c] += t[c];
        }
        double Rf[3][3], tf[3];
        assert_int_equal(zk_rigid_fit((const double (*)[3])a, (const double (*)[3])b, 12, Rf, tf), 0);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs(tf[i] - t[i]) < 1e-12);
            for (int j = 0; j < 3; j++) assert_true(fabs(Rf[i][j] - R[i][j]) < 1e-12);
        }
    }
    double line[4][3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, R[3][3], t[3];
    assert_int_equal(zk_rigid_fit((const double (*)[3])line, (const double (*)[3])line, 4, R, t), -1);
    assert_int_equal(zk_rigid_fit((const double (*)[3])line, (const double (*)[3])line, 2, R, t), -1);
}

/* ---- filtering ----------------------------------------------------------- */

static void test_filter(void **st)
{
    (void)st;
    zk_meas_list_t l;
    memset(&l, 0, sizeof l);
    zk_meas_t m;
    memset(&m, 0, sizeof m);
    m.have = 7;
    for (int i = 0; i < 7; i++) {
        for (int k = 0; k < 3; k++)
            for (int c = 0; c < 3; c++) m.r[k][c] = 3 + S.refl[k][c] + 1e-5 * ((i + k + c) % 3);
        assert_int_equal(zk_meas_add(&l, &m), 0);
    }
    l.m[2].have = 5; /* reflector 2 missing */
    double t[3];
    memcpy(t, l.m[4].r[0], sizeof t); /* 1 and 3 swapped */
    memcpy(l.m[4].r[0], l.m[4].r[2], sizeof t);
    memcpy(l.m[4].r[2], t, sizeof t);
    l.m[5].r[1][0] += 4e-4; /* a disturbed reflector, 0.4 mm */
    int keep[7];
    zk_cal_filter_t f;
    zk_cal_filter(&l, 3e-4, keep, &f);
    assert_int_equal(f.kept, 4);
    assert_int_equal(f.missing, 1);
    assert_int_equal(f.distance, 2);
    assert_int_equal(keep[2] + keep[4] + keep[5], 0);
    zk_cal_filter(&l, 5e-4, keep, &f); /* 0.4 mm passes a 0.5 mm threshold */
    assert_int_equal(f.distance, 1);
    zk_meas_free(&l);
}

/* ---- recovery ------------------------------------------------------------ */

/* The truth's value of a parameter named as in the report. */
static double truth_value(const char *name, const zk_meas_list_t *l, const zk_model_t *tm,
                          const zk_cal_meas_params_t *t)
{
    zk_cal_layout_t lay;
    zk_cal_layout(tm, &lay);
    for (int i = 0; i < lay.n; i++)
        if (strcmp(name, lay.term[i].name) == 0) return zk_cal_term_get(tm, &lay.term[i]);
    if (strncmp(name, "reflector", 9) == 0) return t->refl[name[9] - '1'][name[11] - 'x'];
    if (strncmp(name, "tracker.t", 9) == 0) return t->t[name[9] - 'x'];
    if (strncmp(name, "track_offset.", 13) == 0)
        for (int s = 0; s < l->nsets; s++)
            if (strcmp(name + 13, l->set_name[s]) == 0) return t->track_offset[s];
    fail_msg("no truth for %s", name);
    return NAN;
}

/* Every estimated parameter within k sigmas (the tracker rotation as the
 * rotation vector of R_est R_true^T against the sigmas of the left
 * increments). Returns the mean of (error / sigma)^2: about 1 when the
 * sigmas are right, so too large sigmas fail too. */
static double check_within(const zk_cal_result_t *r, const zk_meas_list_t *l,
                           const zk_model_t *tm, const zk_cal_meas_params_t *t, double k)
{
    double z2 = 0;
    int n = 0;
    double D[3][3], w[3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            D[i][j] = r->meas.R[i][0] * t->R[j][0] + r->meas.R[i][1] * t->R[j][1] +
                      r->meas.R[i][2] * t->R[j][2];
    zk_rot_log(D, w);
    for (int j = 0; j < r->nparams; j++) {
        const zk_cal_param_t *p = &r->param[j];
        if (p->fixed || !p->identifiable) continue;
        assert_true(isfinite(p->sigma) && p->sigma > 0);
        double err = strncmp(p->name, "tracker.r", 9) == 0 ? w[p->name[9] - 'x']
                                                           : p->value - truth_value(p->name, l, tm, t);
        double z = fabs(err) / p->sigma;
        if (z > k) fail_msg("%s: error %.3g is %.1f sigmas (sigma %.3g)", p->name, err, z, p->sigma);
        z2 += z * z;
        n++;
    }
    assert_true(n > 30);
    return z2 / n;
}

/* Simulated measurements of the fixture's poses with their truth. */
typedef struct sim_t {
    zk_meas_list_t l;
    int *outlier;
    zk_model_t tm;
    zk_cal_meas_params_t t;
} sim_t;

static void sim_make_noisy(sim_t *x, unsigned long long seed, double outliers,
                           double deflection, double noise_scale)
{
    zk_cal_sim_opts_t o;
    zk_cal_sim_defaults(&o);
    o.noise_const *= noise_scale;
    o.noise_per_m *= noise_scale;
    o.seed = seed;
    o.outlier_fraction = outliers;
    o.deflection = deflection;
    copy_list(&POSES, &x->l);
    x->outlier = calloc((size_t)x->l.n, sizeof *x->outlier);
    char msg[256];
    assert_int_equal(zk_cal_simulate(&M, &S, &o, &x->l, x->outlier, &x->tm, &x->t, msg, sizeof msg), 0);
}

static void sim_make(sim_t *x, unsigned long long seed, double outliers, double deflection)
{
    sim_make_noisy(x, seed, outliers, deflection, 1);
}

static void sim_free(sim_t *x)
{
    free(x->outlier);
    zk_meas_free(&x->l);
}

static void test_clean_recovery(void **st)
{
    (void)st;
    assert_true(POSES.n > 400); /* the fixture's sets give about 550 */
    sim_t x;
    sim_make(&x, 21, 0, 0);
    char msg[256];
    assert_int_equal(zk_calibrate(&M, &S, &x.l, NULL, NULL, &RES, msg, sizeof msg), 0);
    assert_int_equal(RES.filter.kept, x.l.n);
    for (int j = 0; j < RES.nparams; j++) assert_true(RES.param[j].identifiable);
    /* over 40 seeds: 36 have every parameter within 3 sigmas (0.9973^37 =
     * 90 % expected), the mean z^2 of 1480 estimates is 1.004 */
    double z2 = check_within(&RES, &x.l, &x.tm, &x.t, 3.0);
    assert_true(z2 > 0.4 && z2 < 1.7); /* chi^2 / 37: 1 +- 0.23 */
    /* at the noise floor: 15 um + 6 um/m per axis at 2-8 m gives ~0.06 mm */
    assert_true(RES.after[1].mean < 0.1e-3 && RES.after[1].mean > 0.03e-3);
    assert_true(RES.before[1].mean > 1e-3); /* mm of arm error before stage 2 */
    int nval = 0;
    for (int i = 0; i < x.l.n; i++) nval += x.l.m[i].val;
    assert_int_equal(RES.after[0].n, 3 * (x.l.n - nval)); /* per reflector */
    assert_int_equal(RES.after[1].n, 3 * nval);
    /* the calibrated model is close to the truth: tool positions within 0.05 mm */
    zk_rng_t r;
    zk_rng_seed(&r, 3);
    for (int i = 0; i < 200; i++) {
        double q[ZK_NJ];
        zk_rand_config(&r, &M, 0.2, q);
        zk_tf_t a, b;
        zk_fk_tool(&RES.model, q, &a);
        zk_fk_tool(&x.tm, q, &b);
        assert_true(zk_tf_pos_err(&a, &b) < 0.05e-3);
    }
    sim_free(&x);
}

/* SPEC 9's 19 arm terms, in its order: the layout the model's rows give
 * the GP180-120, and every other OPW arm (other signs and offsets turn
 * axes over, never make them parallel or offset). */
static void test_layout_from_the_model(void **st)
{
    (void)st;
    static const char *const want[ZK_CAL_ARM_PARAMS] = {
        "joint1.dtheta", "joint2.dtheta", "joint3.dtheta", "joint4.dtheta", "joint5.dtheta",
        "joint0.dalpha", "joint1.dalpha", "joint2.dalpha", "joint3.dalpha", "joint4.dalpha",
        "joint5.dalpha", "joint2.beta",   "joint1.da",     "joint2.da",     "joint3.da",
        "joint4.da",     "joint5.da",     "joint3.dd",     "joint4.dd"};
    static const zk_opw_t arms[] = {
        {0.175, -0.175, 0, 0.495, 0.900, 0.960, 0.135, {0, 0, -M_PI / 2, 0, 0, 0}, {1, 1, 1, 1, 1, 1}},
        {0.025, -0.035, 0, 0.400, 0.315, 0.365, 0.080, {0, -M_PI / 2, 0, 0, 0, 0}, {-1, 1, 1, -1, 1, -1}},
        {0, 0, 0.035, 0.320, 0.225, 0.225, 0.065, {0, 0, -M_PI / 2, 0, 0, 0}, {1, 1, 1, 1, 1, 1}}};
    for (int a = -1; a < (int)(sizeof arms / sizeof arms[0]); a++) {
        zk_model_t m;
        char msg[256];
        zk_model_nominal(&m);
        if (a >= 0 && zk_model_set_opw(&m, &arms[a], msg, sizeof msg)) fail_msg("arm %d: %s", a, msg);
        zk_cal_layout_t lay;
        zk_cal_layout(&m, &lay);
        assert_int_equal(lay.n, ZK_CAL_ARM_PARAMS);
        assert_int_equal(lay.n + lay.nheld, 5 * ZK_NJ);
        for (int i = 0; i < lay.n; i++)
            if (strcmp(lay.term[i].name, want[i])) fail_msg("arm %d term %d: %s, want %s", a, i, lay.term[i].name, want[i]);
        for (int i = 0; i < lay.nheld; i++) assert_non_null(lay.why[i]);
    }
    /* the reasons the report gives for two held terms */
    zk_cal_layout_t lay;
    zk_cal_layout(&M, &lay);
    int seen = 0;
    for (int i = 0; i < lay.nheld; i++) {
        if (!strcmp(lay.held[i].name, "joint2.dd")) seen += strstr(lay.why[i], "Hayati") != NULL;
        if (!strcmp(lay.held[i].name, "joint6.dtheta")) seen += strstr(lay.why[i], "reflectors") != NULL;
    }
    assert_int_equal(seen, 2);
}

/* ---- the sign-off ----------------------------------------------------------- */

/* The arithmetic by hand: the AT403's sigma at 5 m, a chi-square of three
 * residuals, its reduction by m - p. */
static void test_chi2_by_hand(void **st)
{
    (void)st;
    assert_true(fabs(zk_cal_sigma(15e-6, 6e-6, 5.0) - 45e-6) < 1e-18);
    assert_true(zk_cal_sigma(15e-6, 6e-6, 0) == 15e-6);
    const double r[3] = {45e-6, -90e-6, 0}, sg[3] = {45e-6, 45e-6, 1e-3};
    double c2 = zk_cal_chi2(r, sg, 3); /* 1 + 4 + 0 */
    assert_true(fabs(c2 - 5) < 1e-12);
    assert_true(fabs(zk_cal_chi2_reduced(c2, 3, 1) - 2.5) < 1e-12);
    assert_true(isnan(zk_cal_chi2_reduced(c2, 3, 3))); /* no degree of freedom */
}

/* The fit's chi-square is the weighted sum of its own per-pose residuals;
 * clean data gives 1; twice the noise gives 4 with the same raw sigmas
 * (a priori: the data's geometry and the tracker's sigmas) and scaled
 * sigmas twice those. */
static void test_chi2_of_the_fit(void **st)
{
    (void)st;
    zk_cal_setup_t s = S;
    s.threshold = 1.0; /* nothing filtered at twice the noise */
    double sig1[ZK_CAL_MAX_PARAMS], c2[2];
    for (int run = 0; run < 2; run++) {
        sim_t x;
        sim_make_noisy(&x, 23, 0, 0, run ? 2.0 : 1.0);
        char msg[256];
        assert_int_equal(zk_calibrate(&M, &s, &x.l, NULL, NULL, &RES, msg, sizeof msg), 0);
        zk_cal_pose_t *ps = malloc(sizeof *ps * (size_t)x.l.n);
        assert_int_equal(zk_cal_poses(&RES, &s, &x.l, ps), 0);
        double chi2 = 0;
        int m = 0;
        for (int i = 0; i < x.l.n; i++) {
            assert_int_equal(ps[i].dropped, 0);
            if (ps[i].val) continue;
            double r[3 * ZK_CAL_NREFL], sg[3 * ZK_CAL_NREFL];
            for (int k = 0; k < ZK_CAL_NREFL; k++)
                for (int c = 0; c < 3; c++) {
                    r[3 * k + c] = ps[i].after[k][c];
                    sg[3 * k + c] = ps[i].sigma[k];
                }
            chi2 += zk_cal_chi2(r, sg, 3 * ZK_CAL_NREFL);
            m += 3 * ZK_CAL_NREFL;
        }
        free(ps);
        assert_int_equal(RES.m[1], m);
        assert_int_equal(RES.p[1], RES.nparams - 1); /* all but the reference offset */
        assert_true(fabs(chi2 - RES.chi2[1]) < 1e-9 * chi2);
        assert_true(fabs(RES.chi2_red[1] - chi2 / (m - RES.p[1])) < 1e-12 * chi2);
        c2[run] = RES.chi2_red[1];
        for (int j = 0; j < RES.nparams; j++) {
            const zk_cal_param_t *p = &RES.param[j];
            if (p->fixed) continue;
            assert_true(fabs(p->sigma_scaled - p->sigma * sqrt(c2[run])) < 1e-12 * p->sigma_scaled);
            if (!run) sig1[j] = p->sigma;
            else if (fabs(p->sigma / sig1[j] - 1) > 0.02) /* the weights move with the noise a little */
                fail_msg("%s: raw sigma %.4g at twice the noise, %.4g at once", p->name, p->sigma, sig1[j]);
        }
        sim_free(&x);
    }
    /* chi^2 / (m - p) with m - p near 3700: 1 +- 0.023 */
    if (!(fabs(c2[0] - 1) < 0.1 && fabs(c2[1] / 4 - 1) < 0.1))
        fail_msg("reduced chi-square %.3f at the noise, %.3f at twice it", c2[0], c2[1]);
}

/* Warnings and the tolerance on a hand-made result. */
static void test_signoff(void **st)
{
    (void)st;
    zk_cal_result_t *r = calloc(1, sizeof *r);
    r->filter.kept = 20;
    r->filter.missing = 5;
    r->filter.distance = 10;
    r->converged[0] = r->converged[1] = 1;
    r->chi2_red[1] = 3.9;
    r->after[1] = (zk_cal_stats_t){.mean = 5e-5, .max = 1e-4, .n = 60};
    zk_cal_setup_t s = S;
    s.has_tracker = 0;
    zk_cal_signoff_t so = {.max_drop_share = 0.1, .min_poses = 30, .tolerance = 1e-4};
    zk_cal_signoff(r, &s, 35, &so);
    assert_true(fabs(so.drop_share - 15.0 / 35) < 1e-15);
    assert_int_equal(so.nwarn, 2);
    assert_non_null(strstr(so.warning[0], "dropped 15 of 35 poses (42.9 %, over --max-drop-share 10.0 %)"));
    assert_non_null(strstr(so.warning[1], "only 20 poses kept after filtering (fewer than --min-poses 30)"));
    assert_int_equal(so.pass, 1); /* the max at the tolerance passes */
    /* 15 of 35 is under a 50 % share, 20 poses meet 20; a stage cut short
     * and a chi-square over 4 warn; the max over the tolerance fails */
    so = (zk_cal_signoff_t){.max_drop_share = 0.5, .min_poses = 20, .tolerance = 0.99e-4};
    r->converged[1] = 0;
    r->chi2_red[1] = 4.1;
    zk_cal_signoff(r, &s, 35, &so);
    assert_int_equal(so.nwarn, 2);
    assert_non_null(strstr(so.warning[0], "stage 2 stopped at max_iterations"));
    assert_non_null(strstr(so.warning[1], "reduced chi-square 4.1 after stage 2 (over 4)"));
    assert_int_equal(so.pass, 0);
    /* no validation poses: no pass; no tolerance: no pass either */
    so.tolerance = 1;
    r->after[1] = (zk_cal_stats_t){.mean = NAN, .max = NAN, .n = 0};
    zk_cal_signoff(r, &s, 35, &so);
    assert_int_equal(so.pass, 0);
    free(r);
}

/* FIPS 180-4's examples: empty, one block, two blocks of padding. */
static void test_sha256(void **st)
{
    (void)st;
    char hex[65];
    zk_sha256_hex("", 0, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    zk_sha256_hex("abc", 3, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    const char *two = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    zk_sha256_hex(two, strlen(two), hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

static void test_realistic(void **st)
{
    (void)st;
    sim_t x;
    sim_make(&x, 22, 0.10, 3e-4);
    int nout = 0;
    for (int i = 0; i < x.l.n; i++) nout += x.outlier[i] != 0;
    assert_true(nout > x.l.n / 20 && nout < x.l.n / 5);
    /* every outlier filtered, no good pose dropped */
    int *keep = malloc(sizeof *keep * (size_t)x.l.n);
    zk_cal_filter_t f;
    zk_cal_filter(&x.l, S.threshold, keep, &f);
    for (int i = 0; i < x.l.n; i++)
        if (keep[i] != !x.outlier[i]) fail_msg("pose %d: outlier %d but keep %d", i, x.outlier[i], keep[i]);
    free(keep);
    char msg[256];
    assert_int_equal(zk_calibrate(&M, &S, &x.l, NULL, NULL, &RES, msg, sizeof msg), 0);
    assert_int_equal(RES.filter.kept, x.l.n - nout);
    assert_int_equal(RES.filter.missing + RES.filter.distance, nout);
    assert_true(RES.before[1].mean > 1.5e-3);  /* mm before */
    assert_true(RES.after[1].mean < 0.2e-3);   /* under 0.2 mm after */
    assert_true(RES.after[1].mean > RES.after[0].mean * 0.8); /* validation is honest */
    sim_free(&x);
}

static int has_name(const zk_cal_result_t *r, const char *prefix)
{
    for (int j = 0; j < r->nparams; j++)
        if (!r->param[j].identifiable && strncmp(r->param[j].name, prefix, strlen(prefix)) == 0)
            return 1;
    return 0;
}

static void test_unidentifiable_track_offsets(void **st)
{
    (void)st;
    sim_t x;
    sim_make(&x, 23, 0, 0);
    zk_cal_setup_t s = S;
    s.free_all_track_offsets = 1; /* every offset free: a common shift is the tracker's x */
    char msg[256];
    assert_int_equal(zk_calibrate(&M, &s, &x.l, NULL, NULL, &RES, msg, sizeof msg), 0);
    int n = 0;
    for (int j = 0; j < RES.nparams; j++)
        if (!RES.param[j].identifiable) {
            n++;
            assert_true(strstr(RES.param[j].confounded, "tracker.tx") != NULL);
            assert_true(!isfinite(RES.param[j].sigma));
        }
    assert_int_equal(n, 1); /* exactly the one dependency */
    assert_true(has_name(&RES, "track_offset."));
    assert_true(RES.after[1].mean < 0.1e-3); /* the rest is fitted as before */
    sim_free(&x);
}

static void test_unidentifiable_one_track_position(void **st)
{
    (void)st;
    sim_t x;
    sim_make(&x, 24, 0, 0);
    int n = 0;
    zk_meas_list_t one; /* the poses at track 0, their sets renumbered */
    memset(&one, 0, sizeof one);
    for (int i = 0; i < x.l.n; i++)
        if (x.l.m[i].q[0] == 0) {
            zk_meas_t me = x.l.m[i];
            me.set = zk_meas_set_index(&one, x.l.set_name[x.l.m[i].set]);
            assert_int_equal(zk_meas_add(&one, &me), 0);
            n++;
        }
    zk_meas_free(&x.l);
    x.l = one;
    assert_true(n > 100);
    char msg[256];
    assert_int_equal(zk_calibrate(&M, &S, &x.l, NULL, NULL, &RES, msg, sizeof msg), 0);
    /* without track motion the S axis's tilt and zero are the tracker's rotation */
    assert_true(has_name(&RES, "joint1.dtheta"));
    assert_true(has_name(&RES, "joint0.dalpha"));
    for (int j = 0; j < RES.nparams; j++)
        if (!RES.param[j].identifiable) {
            if (!strstr(RES.param[j].confounded, "tracker.r"))
                fail_msg("%s confounded with %s", RES.param[j].name, RES.param[j].confounded);
            assert_true(RES.param[j].value == 0); /* held, not guessed */
        }
    sim_free(&x);
}

static void test_calibrate_refuses(void **st)
{
    (void)st;
    zk_meas_list_t l;
    copy_list(&POSES, &l);
    char msg[256] = "";
    /* reflectors never measured: everything is dropped as missing */
    assert_int_equal(zk_calibrate(&M, &S, &l, NULL, NULL, &RES, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "calibration poses left"));
    zk_cal_setup_t s = S;
    strcpy(s.ref_set, "nope");
    assert_int_equal(zk_calibrate(&M, &s, &l, NULL, NULL, &RES, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "track_reference_set"));
    zk_meas_free(&l);
}

/* Regression: a row of joints 1e308
 * or 1e10 gave NaN estimates reported as converged and a "calibrated"
 * nominal model. Joints are checked against the limits plus the margin. */
static void test_calibrate_refuses_joints_beyond_limits(void **st)
{
    (void)st;
    sim_t x;
    sim_make(&x, 25, 0, 0);
    static const struct { int pose, joint; double q; const char *field; } cases[] = {
        {1, 0, 1e308, "q0"}, {7, 3, 1e10, "q3"}, {2, 6, -1e308, "q6"}, {3, 1, NAN, "q1"}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        zk_meas_t *me = &x.l.m[cases[c].pose];
        double keep = me->q[cases[c].joint];
        me->q[cases[c].joint] = cases[c].q;
        char msg[256] = "", want[64];
        assert_int_equal(zk_calibrate(&M, &S, &x.l, NULL, NULL, &RES, msg, sizeof msg), -1);
        snprintf(want, sizeof want, "line %d: field '%s': ", me->line, cases[c].field);
        if (!strstr(msg, want)) fail_msg("case %zu: '%s' lacks '%s'", c, msg, want);
        assert_non_null(strstr(msg, "beyond the joint limits"));
        me->q[cases[c].joint] = keep;
    }
    /* the margin: 0.04 beyond a limit passes, 0.06 does not */
    char msg[256] = "";
    zk_meas_t *me = &x.l.m[4];
    double keep = me->q[2];
    me->q[2] = M.joint[2].max + 0.04;
    assert_int_equal(zk_meas_check_joints(&M, &x.l, msg, sizeof msg), 0);
    me->q[2] = M.joint[2].min - 0.06;
    assert_int_equal(zk_meas_check_joints(&M, &x.l, msg, sizeof msg), -1);
    me->q[0] = M.joint[0].max + 0.06;
    me->q[2] = keep;
    assert_int_equal(zk_meas_check_joints(&M, &x.l, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "by more than 0.05 m"));
    sim_free(&x);
}

/* Regression: a stage whose residual is not finite is an error, never
 * "converged" (here poses measured 1e154 m away: the squares overflow; the
 * filter is opened wide so that they reach the fit). */
static void test_calibrate_non_finite_is_an_error(void **st)
{
    (void)st;
    sim_t x;
    sim_make(&x, 26, 0, 0);
    zk_cal_setup_t s = S;
    s.threshold = INFINITY;
    /* three poses, one axis each: the Arun fit still sees a 3-D cloud */
    for (int i = 0, c = 0; c < 3; i++)
        if (!x.l.m[i].val) {
            for (int k = 0; k < ZK_CAL_NREFL; k++) x.l.m[i].r[k][c] += 1e154;
            c++;
        }
    char msg[256] = "";
    assert_int_equal(zk_calibrate(&M, &s, &x.l, NULL, NULL, &RES, msg, sizeof msg), -1);
    if (!strstr(msg, "non-finite")) fail_msg("'%s'", msg);
    assert_int_equal(RES.converged[0] + RES.converged[1], 0);
    sim_free(&x);
}

static void test_setup_errors(void **st)
{
    (void)st;
    static const struct { const char *text, *want; } cases[] = {
        {"[]", "JSON line 1 column 1: want an object"},
        {"{}", "reflectors_nominal_tool0: missing"},
        {"{\"reflectors_nominal_tool0\": [[0,0,0],[1,0,0]]}", "reflectors_nominal_tool0: want an array of 3 rows of 3 numbers, got 2"},
        {"{\"reflectors_nominal_tool0\": [[0,0,0],[0,0,0.001],[1,0,0]]}", "less than 10 mm"},
        {"{\"reflectors_nominal_tool0\": [[0,0,0],[0.1,0,0],[0,0.1,0]], \"filter_threshold_m\": -1}",
         "filter_threshold_m"},
        {"{\"reflectors_nominal_tool0\": [[0,0,0],[0.1,0,0],[0,0.1,0]], \"bogus\": 1}",
         "unknown key 'bogus'"},
        {"{\"reflectors_nominal_tool0\": [[0,0,0],[0.1,0,0],[0,0.1,0]], \"track_reference_set\": 3}",
         "track_reference_set"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        zk_cal_setup_t s;
        char msg[256] = "";
        assert_int_equal(zk_cal_setup_parse(cases[i].text, strlen(cases[i].text), &s, msg, sizeof msg), -1);
        if (!strstr(msg, cases[i].want)) fail_msg("case %zu: '%s' lacks '%s'", i, msg, cases[i].want);
    }
}

/* ---- the model in the loop ------------------------------------------------ */

static void test_optimizer_on_calibrated_model(void **st)
{
    (void)st;
    sim_t x;
    sim_make(&x, 25, 0, 0);
    char msg[512];
    assert_int_equal(zk_calibrate(&M, &S, &x.l, NULL, NULL, &RES, msg, sizeof msg), 0);
    const zk_model_t *cm = &RES.model;
    assert_int_equal(cm->prep.closed_form, 0); /* Newton IK from here on */
    size_t len;
    char *text = zk_read_file("tests/data/brick_cycle.json", &len, msg, sizeof msg);
    assert_non_null(text);
    zk_request_t *req = calloc(1, sizeof *req);
    zk_response_t *resp = calloc(1, sizeof *resp);
    zk_workspace_t *ws = calloc(1, sizeof *ws); /* no trace hook */
    assert_int_equal(zk_json_read_request(text, len, cm, req, msg, sizeof msg), ZK_OK);
    /* the nominal start pose misses the seed's calibrated FK by mm: refused,
     * saying what to do; given as joints it is that FK (SPEC 5.1) */
    zk_request_t *joints = malloc(sizeof *joints);
    *joints = *req;
    assert_int_equal(zk_optimize(cm, req, ws, resp), ZK_ESEED);
    assert_non_null(strstr(resp->message, "give the start as joints (poses[0] null, joint_state_seed, "
                                          "start_extaxis) or recompute poses[0] with `zk fk --model`"));
    *req = *joints;
    joints->start_from_joints = 1;
    memset(&joints->poses[0], 0, sizeof joints->poses[0]);
    zk_response_t *jresp = malloc(sizeof *jresp);
    assert_int_equal(zk_optimize(cm, joints, ws, jresp), ZK_OK);
    assert_true(jresp->path[0][0] == req->start_extaxis);
    assert_memory_equal(jresp->path[0] + 1, req->seed, sizeof req->seed);
    /* the start pose is where the real robot stands: its joints through the
     * calibrated model (the nominal pose misses by mm: ZK_ESEED) */
    double q0[ZK_NJ] = {req->start_extaxis};
    memcpy(q0 + 1, req->seed, sizeof req->seed);
    zk_tf_t start;
    assert_int_equal(zk_fk_tool(cm, q0, &start), ZK_OK);
    zk_pose_from_tf(&start, &req->poses[0]);
    assert_int_equal(zk_optimize(cm, req, ws, resp), ZK_OK);
    assert_true(resp->status == ZK_RESULT_CONVERGED || resp->status == ZK_RESULT_BUDGET);
    assert_int_equal(resp->infeasible, 0);
    /* the start as joints answers as that recomputed pose does */
    assert_int_equal(jresp->fevals, resp->fevals);
    assert_true(jresp->loss == resp->loss);
    assert_memory_equal(jresp->solutions, resp->solutions, sizeof resp->solutions);
    free(jresp);
    free(joints);
    /* every path point (group poses and entry-line points) is reached on the
     * calibrated model to 1e-9 */
    zk_path_plan_t *plan = malloc(sizeof *plan);
    assert_int_equal(zk_path_plan(cm, req, plan, msg, sizeof msg), ZK_OK);
    assert_int_equal(plan->n, resp->n_path);
    int npts = 0;
    for (int k = 1; k < plan->n; k++) {
        zk_tf_t got;
        assert_int_equal(zk_fk_tool(cm, resp->path[k], &got), ZK_OK);
        assert_true(zk_tf_pos_err(&got, &plan->target[k]) < 1e-9);
        assert_true(zk_tf_rot_err(&got, &plan->target[k]) < 1e-9);
        npts += plan->pose[k] >= 0;
    }
    free(plan);
    assert_true(npts >= 3);
    free(text);
    free(req);
    free(resp);
    free(ws);
    sim_free(&x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_errors),
        cmocka_unit_test(test_csv_round_trip),
        cmocka_unit_test(test_rigid_fit),
        cmocka_unit_test(test_filter),
        cmocka_unit_test(test_setup_errors),
        cmocka_unit_test(test_clean_recovery),
        cmocka_unit_test(test_layout_from_the_model),
        cmocka_unit_test(test_realistic),
        cmocka_unit_test(test_chi2_by_hand),
        cmocka_unit_test(test_chi2_of_the_fit),
        cmocka_unit_test(test_signoff),
        cmocka_unit_test(test_sha256),
        cmocka_unit_test(test_unidentifiable_track_offsets),
        cmocka_unit_test(test_unidentifiable_one_track_position),
        cmocka_unit_test(test_calibrate_refuses),
        cmocka_unit_test(test_calibrate_refuses_joints_beyond_limits),
        cmocka_unit_test(test_calibrate_non_finite_is_an_error),
        cmocka_unit_test(test_optimizer_on_calibrated_model),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
