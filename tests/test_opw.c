/* tests/test_opw.c - any OPW arm (SPEC 12): the eight arms of SPEC 12.6
 * through zk_model_set_opw and zk_model_opw, FK of their DH rows against an
 * OPW forward written here from opw.h's equations, the GP180-120 through
 * its [opw] parameters against its DH rows, the structure rule's refusals,
 * and closed-form IK round trips for every arm. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <glob.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define H 0.456 /* the nominal model's carriage height */
#define HP (M_PI / 2)

typedef struct arm_t {
    const char *name;
    zk_opw_t o;
} arm_t;

/* SPEC 12.6: lengths a1 a2 b c1 c2 c3 c4, offsets, signs */
static const arm_t ARMS[] = {
    {"gp180-120", {0.325, -0.300, 0, 0.650, 1.150, 1.590, 0.225,
                   {0, 0, -HP, 0, 0, M_PI}, {1, 1, -1, -1, -1, -1}}},
    {"gp225", {0.325, -0.300, 0, 0.650, 1.150, 1.225, 0.250,
               {0, 0, -HP, 0, 0, M_PI}, {1, 1, -1, -1, -1, -1}}},
    {"irb2400-10", {0.100, -0.135, 0, 0.615, 0.705, 0.755, 0.085,
                    {0, 0, -HP, 0, 0, 0}, {1, 1, 1, 1, 1, 1}}},
    {"kr6-r700-sixx", {0.025, -0.035, 0, 0.400, 0.315, 0.365, 0.080,
                       {0, -HP, 0, 0, 0, 0}, {-1, 1, 1, -1, 1, -1}}},
    {"r2000ib-200r", {0.720, -0.225, 0, 0.600, 1.075, 1.280, 0.235,
                      {0, 0, -HP, 0, 0, 0}, {1, 1, 1, 1, 1, 1}}},
    {"tx40", {0, 0, 0.035, 0.320, 0.225, 0.225, 0.065,
              {0, 0, -HP, 0, 0, 0}, {1, 1, 1, 1, 1, 1}}},
    {"irb2600-12-1.65", {0.150, -0.115, 0, 0.445, 0.700, 0.795, 0.085,
                         {0, 0, -HP, 0, 0, 0}, {1, 1, 1, 1, 1, 1}}},
    {"irb4600-60-2.05", {0.175, -0.175, 0, 0.495, 0.900, 0.960, 0.135,
                         {0, 0, -HP, 0, 0, 0}, {1, 1, 1, 1, 1, 1}}},
};
#define NARMS ((int)(sizeof ARMS / sizeof ARMS[0]))

static void build(const arm_t *a, zk_model_t *m)
{
    char msg[256];
    zk_model_nominal(m);
    zk_status st = zk_model_set_opw(m, &a->o, msg, sizeof msg);
    if (st != ZK_OK) fail_msg("%s: set_opw: %s", a->name, msg);
}

/* 3x3 helpers for the independent forward */
static void rz(double t, double R[3][3])
{
    double c = cos(t), s = sin(t);
    double M[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
    memcpy(R, M, sizeof M);
}
static void ry(double t, double R[3][3])
{
    double c = cos(t), s = sin(t);
    double M[3][3] = {{c, 0, s}, {0, 1, 0}, {-s, 0, c}};
    memcpy(R, M, sizeof M);
}
static void mul(double A[3][3], double B[3][3])
{
    double C[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    memcpy(A, C, sizeof C);
}

/* opw.h's equations: the flange in A; A = track position + Tz(h) in W
 * (the nominal model's track along +x_W, SPEC 12.1's T_W^base). */
static void opw_forward(const zk_opw_t *o, const double q[ZK_NJ], zk_tf_t *out)
{
    double t[7];
    for (int i = 1; i <= 6; i++) t[i] = o->sign[i - 1] * q[i] - o->offset[i - 1];
    double k = hypot(o->a2, o->c3), psi3 = atan2(o->a2, o->c3);
    double cx = o->a1 + o->c2 * sin(t[2]) + k * sin(t[2] + t[3] + psi3);
    double cy = o->b, cz = o->c2 * cos(t[2]) + k * cos(t[2] + t[3] + psi3);
    double C[3] = {cx * cos(t[1]) - cy * sin(t[1]), cx * sin(t[1]) + cy * cos(t[1]), cz + o->c1};
    double R[3][3], X[3][3];
    rz(t[1], R);
    ry(t[2] + t[3], X); mul(R, X);
    rz(t[4], X); mul(R, X);
    ry(t[5], X); mul(R, X);
    rz(t[6], X); mul(R, X);
    memcpy(out->R, R, sizeof R);
    for (int i = 0; i < 3; i++) out->p[i] = C[i] + o->c4 * R[i][2];
    out->p[0] += q[0];
    out->p[2] += H;
}

static void test_roundtrip_params(void **st)
{
    (void)st;
    for (int a = 0; a < NARMS; a++) {
        zk_model_t m;
        zk_opw_t o;
        build(&ARMS[a], &m);
        assert_int_equal(zk_model_opw(&m, &o), ZK_OK);
        const zk_opw_t *w = &ARMS[a].o;
        const double g[7] = {o.a1, o.a2, o.b, o.c1, o.c2, o.c3, o.c4};
        const double e[7] = {w->a1, w->a2, w->b, w->c1, w->c2, w->c3, w->c4};
        for (int i = 0; i < 7; i++) zk_assert_near(g[i], e[i], 1e-12, "%s length %d", ARMS[a].name, i);
        for (int i = 0; i < 6; i++) {
            zk_assert_near(zk_angdiff(o.offset[i], w->offset[i]), 0, 1e-12, "%s offset %d",
                           ARMS[a].name, i + 1);
            if (o.sign[i] != w->sign[i]) fail_msg("%s sign %d: %g", ARMS[a].name, i + 1, o.sign[i]);
        }
        /* exact structure: the closed forms apply; the structural angles
         * are the exact doubles FK's fast rows need */
        assert_true(m.prep.closed_form);
        for (int k = 1; k < ZK_NJ; k++)
            if (m.prep.kind[k] == 0) fail_msg("%s row %d: not a fast row", ARMS[a].name, k);
        /* set_opw twice gives the same rows */
        zk_model_t m2 = m;
        char msg[200];
        assert_int_equal(zk_model_set_opw(&m2, w, msg, sizeof msg), ZK_OK);
        assert_int_equal(zk_model_hash(&m2), zk_model_hash(&m));
    }
}

static void test_fk_against_opw(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 2012);
    for (int a = 0; a < NARMS; a++) {
        zk_model_t m;
        build(&ARMS[a], &m);
        for (int n = 0; n < 2000; n++) {
            double q[ZK_NJ];
            zk_rand_config(&r, &m, 0, q);
            zk_tf_t want, got;
            zk_fk_t fk;
            opw_forward(&ARMS[a].o, q, &want);
            assert_int_equal(zk_fk_tool(&m, q, &got), ZK_OK);
            zk_assert_near(zk_tf_pos_err(&got, &want), 0, 1e-12, "%s fk_tool pos, case %d", ARMS[a].name, n);
            zk_assert_near(zk_tf_rot_err(&got, &want), 0, 1e-12, "%s fk_tool rot, case %d", ARMS[a].name, n);
            assert_int_equal(zk_fk(&m, q, &fk), ZK_OK);
            zk_assert_near(zk_tf_pos_err(&fk.frame[6], &want), 0, 1e-12, "%s fk pos, case %d", ARMS[a].name, n);
            zk_assert_near(zk_tf_rot_err(&fk.frame[6], &want), 0, 1e-12, "%s fk rot, case %d", ARMS[a].name, n);
            /* the wrist centre c4 behind the flange */
            double p[3];
            assert_int_equal(zk_fk_wrist(&m, q, p), ZK_OK);
            for (int i = 0; i < 3; i++)
                zk_assert_near(p[i], want.p[i] - ARMS[a].o.c4 * want.R[i][2], 1e-12, "%s wrist %d", ARMS[a].name, i);
        }
    }
}

/* The GP180-120 from its OPW parameters is the built-in model's arm. */
static void test_gp180_forms(void **st)
{
    (void)st;
    zk_model_t dh, op;
    zk_model_nominal(&dh);
    build(&ARMS[0], &op);
    assert_true(dh.prep.gp180 && op.prep.gp180);
    assert_true(dh.prep.canon_identity);
    assert_int_equal(op.prep.workspace, ZK_WORKSPACE_THESIS);
    for (int k = 1; k < ZK_NJ; k++) {
        assert_true(op.joint[k].theta == dh.joint[k].theta);
        assert_true(op.joint[k].alpha == dh.joint[k].alpha);
        zk_assert_near(op.joint[k].d, dh.joint[k].d, 1e-15, "row %d d", k);
        assert_true(op.joint[k].a == dh.joint[k].a);
    }
    assert_true(op.joint[0].alpha == dh.joint[0].alpha);
    zk_rng_t r;
    zk_rng_seed(&r, 180);
    for (int n = 0; n < 1000; n++) {
        double q[ZK_NJ];
        zk_rand_config(&r, &dh, 0, q);
        zk_tf_t a, b;
        zk_fk_tool(&dh, q, &a);
        zk_fk_tool(&op, q, &b);
        zk_assert_near(zk_tf_pos_err(&a, &b), 0, 1e-12, "case %d", n);
        zk_assert_near(zk_tf_rot_err(&a, &b), 0, 1e-12, "case %d", n);
    }
    /* the built-in model's rows read back as SPEC 12.1's parameters */
    zk_opw_t o;
    assert_int_equal(zk_model_opw(&dh, &o), ZK_OK);
    zk_assert_near(o.c1, 0.650, 1e-12, "c1");
    zk_assert_near(o.a2, -0.300, 1e-15, "a2");
    zk_assert_near(o.c3, 1.590, 1e-15, "c3");
    zk_assert_near(o.c4, 0.225, 1e-15, "c4");
    for (int i = 0; i < 6; i++) {
        assert_true(o.sign[i] == ARMS[0].o.sign[i]);
        assert_true(o.offset[i] == ARMS[0].o.offset[i]);
    }
}

static void expect_refusal(zk_model_t *m, zk_status want, const char *text)
{
    char msg[256];
    zk_status st = zk_model_validate(m, msg, sizeof msg);
    if (st != want || strcmp(msg, text) != 0)
        fail_msg("status %d, message '%s'; want %d, '%s'", st, msg, want, text);
    assert_false(zk_model_ready(m));
}

static void test_refusals(void **st)
{
    (void)st;
    zk_model_t m;
    zk_model_nominal(&m);
    m.joint[5].d = 0.1;
    expect_refusal(&m, ZK_EMODEL,
                   "joint 5 d: 0.1 must be 0 (the wrist axes must meet: an OPW arm's spherical wrist)");
    zk_model_nominal(&m);
    m.joint[2].alpha = 0.5;
    expect_refusal(&m, ZK_EMODEL,
                   "joint 2 alpha: 0.5 must be 0 or pi (the U axis parallel to the L axis: an OPW arm)");
    zk_model_nominal(&m);
    m.joint[4].a = 0.02;
    expect_refusal(&m, ZK_EMODEL,
                   "joint 4 a: 0.02 must be 0 (the wrist axes must meet: an OPW arm's spherical wrist)");
    zk_model_nominal(&m);
    m.joint[6].a = 1e-8; /* past the 1e-9 of SPEC 12.2 */
    expect_refusal(&m, ZK_EMODEL,
                   "joint 6 a: 1e-08 must be 0 (the flange centre on the T axis: an OPW arm)");
    zk_model_nominal(&m);
    m.joint[3].alpha = -M_PI / 2 + 1e-3; /* today's 0.1 rad tolerance is gone */
    expect_refusal(&m, ZK_EMODEL,
                   "joint 3 alpha: -1.5698 must be +-pi/2 (the R axis square to the U axis: an OPW arm)");
    /* within 1e-9 the structure holds; no longer exactly: Newton's path */
    zk_model_nominal(&m);
    m.joint[5].d = 5e-10;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    assert_false(m.prep.closed_form);
    /* error terms are free */
    zk_model_nominal(&m);
    m.joint[5].dd = 0.01;
    m.joint[3].dalpha = 0.05;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);

    char msg[256];
    zk_opw_t o = ARMS[0].o;
    o.sign[2] = 0.5;
    zk_model_nominal(&m);
    assert_int_equal(zk_model_set_opw(&m, &o, msg, sizeof msg), ZK_EINVAL);
    assert_string_equal(msg, "opw sign 3: must be +1 or -1, not 0.5");
    o = ARMS[0].o;
    o.c2 = 0;
    assert_int_equal(zk_model_set_opw(&m, &o, msg, sizeof msg), ZK_EMODEL);
    assert_string_equal(msg, "opw c2: must be > 0, not 0");
    o = ARMS[0].o;
    o.c3 = NAN;
    assert_int_equal(zk_model_set_opw(&m, &o, msg, sizeof msg), ZK_ENONFINITE);
    assert_string_equal(msg, "opw c3: non-finite number");
    o = ARMS[0].o;
    o.offset[4] = INFINITY;
    assert_int_equal(zk_model_set_opw(&m, &o, msg, sizeof msg), ZK_ENONFINITE);
    assert_string_equal(msg, "opw offset 5: non-finite number");
    assert_int_equal(zk_model_set_opw(NULL, &o, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_model_opw(NULL, &o), ZK_EINVAL);
    /* the model is untouched by a refused set_opw */
    zk_model_nominal(&m);
    zk_model_t before = m;
    o = ARMS[0].o;
    o.sign[0] = 2;
    zk_model_set_opw(&m, &o, NULL, 0);
    assert_int_equal(zk_model_hash(&m), zk_model_hash(&before));
}

/* A DH file may write the arm with its own axis directions (flips) and the
 * lateral offset split over rows 2 and 3: still an OPW arm. */
static void test_dh_variants(void **st)
{
    (void)st;
    zk_model_t m;
    build(&ARMS[3], &m); /* the KR6: joints 1, 4, 6 turned over */
    assert_true(m.prep.flip0);
    assert_true(m.prep.sigma[1] == -1 && m.prep.sigma[4] == 1 && m.prep.sigma[6] == 1);
    assert_false(m.prep.canon_identity);
    zk_model_t s;
    build(&ARMS[5], &s); /* the TX40: b = 0.035 in row 2 */
    zk_assert_near(s.prep.b, 0.035, 0, "TX40 b");
    zk_model_t t = s;
    t.joint[2].d -= 0.01;
    t.joint[3].d -= s.prep.sigma[3] * 0.01; /* canonical d3 = sigma3 d3 */
    assert_int_equal(zk_model_validate(&t, NULL, 0), ZK_OK);
    zk_assert_near(t.prep.b, 0.035, 1e-15, "b = d2 - d3");
    zk_rng_t r;
    zk_rng_seed(&r, 40);
    for (int n = 0; n < 200; n++) {
        double q[ZK_NJ];
        zk_rand_config(&r, &s, 0, q);
        zk_tf_t a, b;
        zk_fk_tool(&s, q, &a);
        zk_fk_tool(&t, q, &b);
        zk_assert_near(zk_tf_pos_err(&a, &b), 0, 1e-12, "split b, case %d", n);
    }
}

/* SPEC 12 decision: cable_limit 0 means the arm has none. */
static void test_cable_none(void **st)
{
    (void)st;
    zk_model_t m;
    zk_model_nominal(&m);
    m.cable_limit = 0;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    zk_ik_sol_t s = {{0, 0, 0, 3, 0, 3}, 0, 1};
    assert_int_equal(zk_ik_check(&m, &s, ZK_CONFIG_ANY), 0);
    m.cable_limit = 0.75 * M_PI;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    assert_int_equal(zk_ik_check(&m, &s, ZK_CONFIG_ANY), ZK_IK_CABLE);
    m.cable_limit = -1;
    char msg[200];
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "cable_limit: must be >= 0 (0: no cable limit)");
    /* R and T may turn +-3 pi (the IRB4600's +-400 deg) */
    zk_model_nominal(&m);
    m.joint[4].min = -400 * M_PI / 180; m.joint[4].max = 400 * M_PI / 180;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    m.joint[6].max = 3 * M_PI + 0.01;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_ERANGE);
    assert_string_equal(msg, "joint 6 min/max: 9.43478 outside [-3 pi, 3 pi] rad");
}

/* Distance to the singularities, from opw.h's quantities (not the
 * library's): the stretched or folded elbow sin(theta3 + psi3), the wrist
 * sin(theta5), the wrist centre on the S axis (its in-plane distance). */
static double singular_margin(const zk_opw_t *o, const double q[ZK_NJ], int *back, int *down)
{
    double t[7];
    for (int i = 1; i <= 6; i++) t[i] = o->sign[i - 1] * q[i] - o->offset[i - 1];
    double k = hypot(o->a2, o->c3), psi3 = atan2(o->a2, o->c3);
    double rho = o->a1 + o->c2 * sin(t[2]) + k * sin(t[2] + t[3] + psi3);
    double el = sin(t[3] + psi3);
    *back = rho < 0;  /* SPEC 2 shoulder front: the wrist centre in front of S */
    *down = el < 0;   /* elbow up: the elbow above the shoulder-wrist line */
    return fmin(fmin(fabs(el), fabs(sin(t[5]))), fabs(rho));
}

static int same_q(const double *a, const double *b, double tol)
{
    for (int i = 0; i < ZK_NARM; i++)
        if (!(fabs(zk_angdiff(a[i], b[i])) <= tol)) return 0;
    return 1;
}

/* 1000 random FK -> IK -> FK round trips on model m (its OPW numbers o):
 * every branch back to the pose (1e-12 m, 1e-12 rad), its bulge, the
 * configuration's own branch with its front/up bits, the nearest choice. */
static void roundtrips(const zk_model_t *m, const zk_opw_t *o, const char *name, zk_rng_t *r)
{
    int skipped = 0, checked = 0, nearest = 0;
    double q0[ZK_NJ] = {0};
    double bz0;
    assert_int_equal(zk_ik_bulge_z(m, q0, &bz0), ZK_OK);
    zk_assert_near(bz0, 1, 1e-15, "%s: the bulge points up at q = 0", name);
    for (int n = 0; n < 1000; n++) {
        double q[ZK_NJ];
        int back, down;
        zk_rand_config(r, m, 1e-3, q);
        if (singular_margin(o, q, &back, &down) < 1e-6) { skipped++; continue; }
        zk_tf_t pose;
        zk_fk_tool(m, q, &pose);
        zk_ik_sol_t sol[ZK_IK_MAX_BRANCHES];
        int ns = 0, found = 0;
        assert_int_equal(zk_ik_branches(m, &pose, q[0], NULL, sol, &ns), ZK_OK);
        for (int i = 0; i < ns; i++) {
            double x[ZK_NJ] = {q[0]};
            memcpy(x + 1, sol[i].q, sizeof sol[i].q);
            zk_tf_t back_pose;
            zk_fk_tool(m, x, &back_pose);
            zk_assert_near(zk_tf_pos_err(&back_pose, &pose), 0, 1e-12, "%s case %d branch %u pos",
                           name, n, sol[i].branch);
            zk_assert_near(zk_tf_rot_err(&back_pose, &pose), 0, 1e-12, "%s case %d branch %u rot",
                           name, n, sol[i].branch);
            double bz;
            zk_ik_bulge_z(m, x, &bz);
            zk_assert_near(sol[i].bulge_z, bz, 1e-9, "%s case %d branch %u bulge", name, n,
                           sol[i].branch);
            if (same_q(sol[i].q, q + 1, 1e-8)) {
                found = 1;
                unsigned want = (back ? ZK_IK_BACK : 0u) | (down ? ZK_IK_ELBOW_DOWN : 0u);
                if ((sol[i].branch & 3u) != want)
                    fail_msg("%s case %d: branch %u, want front/up bits %u", name, n, sol[i].branch,
                             want);
            }
        }
        if (!found) fail_msg("%s case %d: the configuration's branch is not among %d", name, n, ns);
        checked++;
        /* the nearest admissible solution to q itself is q */
        zk_ik_sol_t me = {{q[1], q[2], q[3], q[4], q[5], q[6]}, 0, 0};
        me.branch = (back ? ZK_IK_BACK : 0u) | (down ? ZK_IK_ELBOW_DOWN : 0u);
        zk_ik_bulge_z(m, q, &me.bulge_z);
        if (zk_ik_check(m, &me, ZK_CONFIG_ANY) == 0) {
            double qo[ZK_NARM];
            assert_int_equal(zk_ik_nearest(m, &pose, q[0], ZK_CONFIG_ANY, q + 1, NULL, qo), ZK_OK);
            for (int i = 0; i < ZK_NARM; i++)
                zk_assert_near(qo[i], q[i + 1], 1e-8, "%s case %d nearest q%d", name, n, i + 1);
            nearest++;
        }
    }
    print_message("%s: %d round trips, %d skipped near a singularity, %d nearest\n", name, checked,
                  skipped, nearest);
    assert_true(checked > 900 && nearest > 0);
}

static void test_ik_roundtrip(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 1220);
    for (int a = 0; a < NARMS; a++) {
        zk_model_t m;
        build(&ARMS[a], &m);
        roundtrips(&m, &ARMS[a].o, ARMS[a].name, &r);
    }
}

/* The IK's target on any base rotation: axis-aligned ones (the usual
 * cell) take the signed-permutation path of ik.c, any other the product;
 * both round trip on every arm (100 configurations per base and arm). */
static void test_ik_bases(void **st)
{
    (void)st;
    const double G = 0.3; /* a generic rotation: Rz(G) Ry(G / 2) Rx(G / 3) */
    double Rg[3][3], X[3][3];
    rz(G, Rg);
    ry(G / 2, X); mul(Rg, X);
    double cx = cos(G / 3), sx = sin(G / 3);
    double Rx[3][3] = {{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}};
    mul(Rg, Rx);
    const struct { const char *name; double R[3][3]; int perm; } B[] = {
        {"identity", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 1},
        {"Rz(90)", {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}, 1},
        {"Rx(180)", {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}, 1},
        {"cyclic", {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, 1},
        {"generic", {{Rg[0][0], Rg[0][1], Rg[0][2]}, {Rg[1][0], Rg[1][1], Rg[1][2]},
                     {Rg[2][0], Rg[2][1], Rg[2][2]}}, 0},
    };
    zk_rng_t r;
    zk_rng_seed(&r, 1223);
    for (int a = 0; a < NARMS; a++) {
        for (size_t b = 0; b < sizeof B / sizeof B[0]; b++) {
            zk_model_t m;
            build(&ARMS[a], &m);
            memcpy(m.world_base.R, B[b].R, sizeof B[b].R);
            char msg[ZK_MSG_MAX];
            if (zk_model_validate(&m, msg, sizeof msg) != ZK_OK)
                fail_msg("%s on %s: %s", ARMS[a].name, B[b].name, msg);
            if (!m.prep.canon_identity && m.prep.ikmap.perm != B[b].perm)
                fail_msg("%s on %s: perm %d, want %d", ARMS[a].name, B[b].name,
                         m.prep.ikmap.perm, B[b].perm);
            int checked = 0;
            for (int n = 0; n < 100; n++) {
                double q[ZK_NJ];
                int back, down;
                zk_rand_config(&r, &m, 1e-3, q);
                if (singular_margin(&ARMS[a].o, q, &back, &down) < 1e-6) continue;
                zk_tf_t pose;
                zk_fk_tool(&m, q, &pose);
                zk_ik_sol_t sol[ZK_IK_MAX_BRANCHES];
                int ns = 0, found = 0;
                assert_int_equal(zk_ik_branches(&m, &pose, q[0], NULL, sol, &ns), ZK_OK);
                for (int i = 0; i < ns; i++) {
                    double x[ZK_NJ] = {q[0]};
                    memcpy(x + 1, sol[i].q, sizeof sol[i].q);
                    zk_tf_t back_pose;
                    zk_fk_tool(&m, x, &back_pose);
                    zk_assert_near(zk_tf_pos_err(&back_pose, &pose), 0, 1e-12,
                                   "%s on %s case %d branch %u pos", ARMS[a].name, B[b].name, n,
                                   sol[i].branch);
                    zk_assert_near(zk_tf_rot_err(&back_pose, &pose), 0, 1e-12,
                                   "%s on %s case %d branch %u rot", ARMS[a].name, B[b].name, n,
                                   sol[i].branch);
                    double bz;
                    zk_ik_bulge_z(&m, x, &bz);
                    zk_assert_near(sol[i].bulge_z, bz, 1e-9, "%s on %s case %d bulge",
                                   ARMS[a].name, B[b].name, n);
                    found |= same_q(sol[i].q, q + 1, 1e-8);
                }
                if (!found)
                    fail_msg("%s on %s case %d: the configuration is not among %d solutions",
                             ARMS[a].name, B[b].name, n, ns);
                checked++;
            }
            assert_true(checked > 80);
        }
    }
}

/* The same on every shipped model file (every .model in models/, the source tree's:
 * the tests run there), inside each file's own limits. */
static void test_ik_roundtrip_shipped(void **st)
{
    (void)st;
    glob_t gl;
    if (glob("models/*.model", 0, NULL, &gl) != 0)
        fail_msg("no models/*.model here: run the test from the source tree");
    zk_rng_t r;
    zk_rng_seed(&r, 1221);
    for (size_t i = 0; i < gl.gl_pathc; i++) {
        static char text[1 << 16];
        FILE *f = fopen(gl.gl_pathv[i], "rb");
        assert_non_null(f);
        size_t n = fread(text, 1, sizeof text, f);
        fclose(f);
        assert_true(n > 0 && n < sizeof text);
        zk_model_t m;
        char msg[ZK_MSG_MAX];
        if (zk_model_parse(text, n, &m, msg, sizeof msg) != ZK_OK)
            fail_msg("%s: %s", gl.gl_pathv[i], msg);
        zk_opw_t o;
        assert_int_equal(zk_model_opw(&m, &o), ZK_OK);
        roundtrips(&m, &o, gl.gl_pathv[i], &r);
    }
    assert_true(gl.gl_pathc >= 8);
    globfree(&gl);
}

/* The GP180-120 through its [opw] parameters and its DH rows: the same
 * solutions (the rows differ by round-off: 0.456 + 0.650). */
static void test_gp180_ik_forms(void **st)
{
    (void)st;
    zk_model_t dh, op;
    zk_model_nominal(&dh);
    build(&ARMS[0], &op);
    zk_rng_t r;
    zk_rng_seed(&r, 1801);
    int n_ok = 0;
    for (int n = 0; n < 1000; n++) {
        double q[ZK_NJ];
        int back, down;
        zk_rand_config(&r, &dh, 1e-3, q);
        if (singular_margin(&ARMS[0].o, q, &back, &down) < 1e-3) continue;
        zk_tf_t pose;
        zk_fk_tool(&dh, q, &pose);
        zk_ik_sol_t a[ZK_IK_MAX_SOLUTIONS], b[ZK_IK_MAX_SOLUTIONS];
        int na, nb;
        assert_int_equal(zk_ik_solve(&dh, &pose, q[0], NULL, a, &na), ZK_OK);
        assert_int_equal(zk_ik_solve(&op, &pose, q[0], NULL, b, &nb), ZK_OK);
        assert_int_equal(na, nb);
        for (int i = 0; i < na; i++) {
            assert_int_equal(a[i].branch, b[i].branch);
            for (int j = 0; j < ZK_NARM; j++)
                zk_assert_near(a[i].q[j], b[i].q[j], 1e-12, "case %d sol %d q%d", n, i, j + 1);
        }
        n_ok++;
    }
    assert_true(n_ok > 900);
}

/* Newton on calibrated models of other arms: seeds from the canonical
 * closed form of the nominal rows, every solution back to the pose. */
static void test_calibrated_arms(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 1226);
    for (int a = 2; a < NARMS; a++) {
        zk_model_t m;
        build(&ARMS[a], &m);
        zk_perturbed_model(&r, &m);
        assert_false(m.prep.closed_form);
        int solved = 0;
        for (int n = 0; n < 100; n++) {
            double q[ZK_NJ];
            int back, down;
            zk_rand_config(&r, &m, 1e-3, q);
            if (singular_margin(&ARMS[a].o, q, &back, &down) < 0.05) continue;
            zk_tf_t pose;
            zk_fk_tool(&m, q, &pose);
            zk_ik_sol_t sol[ZK_IK_MAX_SOLUTIONS];
            int ns = 0, found = 0;
            assert_int_equal(zk_ik_solve(&m, &pose, q[0], NULL, sol, &ns), ZK_OK);
            for (int i = 0; i < ns; i++) {
                double x[ZK_NJ] = {q[0]};
                memcpy(x + 1, sol[i].q, sizeof sol[i].q);
                zk_tf_t bp;
                zk_fk_tool(&m, x, &bp);
                zk_assert_near(zk_tf_pos_err(&bp, &pose), 0, 1e-9, "%s case %d pos", ARMS[a].name, n);
                zk_assert_near(zk_tf_rot_err(&bp, &pose), 0, 1e-9, "%s case %d rot", ARMS[a].name, n);
                if (same_q(sol[i].q, q + 1, 1e-7)) found = 1;
            }
            if (!found) fail_msg("%s case %d: the configuration is not among %d", ARMS[a].name, n, ns);
            solved++;
        }
        assert_true(solved > 50);
    }
}

/* The Jacobian blocks hold for every arm: the geometric Jacobian against
 * central differences of FK, and the wrist mode's point is the wrist centre
 * (frame 5's origin, c4 behind the flange). */
static void test_jacobian_arms(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 1227);
    for (int a = 0; a < NARMS; a++) {
        zk_model_t m;
        build(&ARMS[a], &m);
        for (int n = 0; n < 50; n++) {
            double q[ZK_NJ], J[6][6], F[6][6];
            zk_rand_config(&r, &m, 1e-3, q);
            assert_int_equal(zk_jacobian(&m, q, J), ZK_OK);
            zk_fd_jacobian(&m, q, 1e-6, F);
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++)
                    zk_assert_near(J[i][j], F[i][j], 1e-7, "%s case %d J[%d][%d]", ARMS[a].name, n, i, j);
            zk_fk_t fk;
            zk_tf_t want;
            zk_fk(&m, q, &fk);
            opw_forward(&ARMS[a].o, q, &want);
            for (int i = 0; i < 3; i++)
                zk_assert_near(fk.frame[5].p[i], want.p[i] - ARMS[a].o.c4 * want.R[i][2], 1e-12,
                               "%s frame 5 = wrist centre", ARMS[a].name);
            double ct, cr;
            assert_int_equal(zk_cond(&m, q, ZK_COND_WRIST, &ct, &cr), ZK_OK);
            assert_true(ct >= 1 && cr >= 1);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roundtrip_params),
        cmocka_unit_test(test_fk_against_opw),
        cmocka_unit_test(test_gp180_forms),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_dh_variants),
        cmocka_unit_test(test_cable_none),
        cmocka_unit_test(test_ik_roundtrip),
        cmocka_unit_test(test_ik_bases),
        cmocka_unit_test(test_ik_roundtrip_shipped),
        cmocka_unit_test(test_gp180_ik_forms),
        cmocka_unit_test(test_calibrated_arms),
        cmocka_unit_test(test_jacobian_arms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
