/* tests/test_model.c - the nominal model, validation rules with their
 * messages, the core's parser on a minimal text (a library test: the
 * writer's round trip and the parse errors are in test_model_io.c). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static void test_nominal(void **st)
{
    (void)st;
    zk_model_t m;
    zk_model_nominal(&m);
    assert_true(zk_model_ready(&m));
    assert_int_equal(m.prep.closed_form, 1);
    assert_true(m.joint[6].d == -0.225);
    zk_assert_near(m.joint[1].d, 1.106, 0, "nominal joint 1 d");
    assert_int_equal(m.joint[0].type, ZK_PRISMATIC);
    zk_assert_near(m.joint[0].min, -1.132, 0, "nominal track min");
    zk_assert_near(m.joint[0].max, 1.203, 0, "nominal track max");
    zk_assert_near(m.joint[2].max, 76 * M_PI / 180, 1e-15, "nominal joint 2 max");
    zk_assert_near(m.joint[6].vmax, 265 * M_PI / 180, 1e-15, "nominal joint 6 vmax");
    zk_assert_near(m.joint[4].max, 2 * M_PI, 0, "nominal joint 4 max");
    zk_assert_near(m.cable_limit, 0.75 * M_PI, 1e-15, "nominal cable_limit");
    zk_assert_near(m.carriage_height, 0.456, 0, "nominal carriage_height");
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_OK);
    zk_model_t m2;
    zk_model_nominal(&m2);
    assert_true(zk_model_hash(&m) == zk_model_hash(&m2));
    m2.joint[3].a += 1e-12;
    assert_true(zk_model_hash(&m) != zk_model_hash(&m2));
}

typedef void (*zk_mutator)(zk_model_t *);
#define MUT(name, body) static void name(zk_model_t *m) { body; }
MUT(mut_minmax, m->joint[3].min = m->joint[3].max)
MUT(mut_vmax, m->joint[5].vmax = 0)
MUT(mut_nan, m->joint[2].a = NAN)
MUT(mut_type, m->joint[2].type = ZK_PRISMATIC)
MUT(mut_type0, m->joint[0].type = ZK_REVOLUTE)
MUT(mut_alpha, m->joint[3].alpha = 0)
MUT(mut_theta, m->joint[1].theta = 0)
MUT(mut_zero_len, m->joint[5].d = 0.3)
MUT(mut_err, m->joint[2].dtheta = 0.5)
MUT(mut_err_len, m->joint[4].dd = 0.2)
MUT(mut_lim, m->joint[2].max = 4)
MUT(mut_lim4, m->joint[4].max = 7)
MUT(mut_base, m->world_base.R[0][0] = 0.5)
MUT(mut_tool_nan, m->tool.p[2] = INFINITY)
MUT(mut_cable, m->cable_limit = -1)
MUT(mut_name, memset(m->name, 'x', sizeof m->name))

static void test_validate_rules(void **st)
{
    (void)st;
    struct { zk_mutator f; zk_status want; const char *field; } cases[] = {
        {mut_minmax, ZK_ERANGE, "joint 3 min"},
        {mut_vmax, ZK_ERANGE, "joint 5 vmax"},
        {mut_nan, ZK_ENONFINITE, "joint 2 a"},
        {mut_type, ZK_EMODEL, "joint 2 type"},
        {mut_type0, ZK_EMODEL, "joint 0 type"},
        {mut_alpha, ZK_EMODEL, "joint 3 alpha"},
        {mut_theta, ZK_EMODEL, "joint 1 theta"},
        {mut_zero_len, ZK_EMODEL, "joint 5 d"},
        {mut_err, ZK_ERANGE, "joint 2 dtheta"},
        {mut_err_len, ZK_ERANGE, "joint 4 dd"},
        {mut_lim, ZK_ERANGE, "joint 2 min/max"},
        {mut_lim4, ZK_ERANGE, "joint 4 min/max"},
        {mut_base, ZK_EMODEL, "world_base"},
        {mut_tool_nan, ZK_ENONFINITE, "tool"},
        {mut_cable, ZK_ERANGE, "cable_limit"},
        {mut_name, ZK_ERANGE, "name"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        zk_model_t m;
        zk_model_nominal(&m);
        cases[i].f(&m);
        char msg[ZK_MSG_MAX];
        zk_status s = zk_model_validate(&m, msg, sizeof msg);
        if (s != cases[i].want || !strstr(msg, cases[i].field))
            fail_msg("case %zu: status %d msg '%s'", i, s, msg);
        assert_false(zk_model_ready(&m));
    }
    /* a small non-structural change is accepted, and leaves the closed form */
    zk_model_t m;
    zk_model_nominal(&m);
    m.joint[3].alpha += 1e-3;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    assert_int_equal(m.prep.closed_form, 0);
    /* row 0 errors keep the closed form (they enter the IK exactly) */
    zk_model_nominal(&m);
    m.joint[0].dalpha = 1e-3;
    m.joint[0].da = 1e-3;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    assert_int_equal(m.prep.closed_form, 1);
}

/* The parser alone: a minimal hand-written text (optional keys default: no
 * error terms, no tool) and buffers that are not text. */
static void test_parse_minimal(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX];
    zk_model_t m;
    const char *minimal =
        "format = zednik-model-1\ncarriage_height = 0.456\ncable_limit = 2.356\n"
        "world_base = 0 0 0 0.5 -0.5 0.5 -0.5\n";
    char buf[4096];
    strcpy(buf, minimal);
    static const char *jt[7] = {"prismatic", "revolute", "revolute", "revolute",
                                "revolute", "revolute", "revolute"};
    static const char *th[7] = {"0", "1.5707963267948966", "-1.5707963267948966", "0", "0",
                                "0", "0"};
    static const char *al[7] = {"1.5707963267948966", "-1.5707963267948966",
                                "3.141592653589793", "-1.5707963267948966",
                                "1.5707963267948966", "-1.5707963267948966",
                                "3.141592653589793"};
    static const char *dd[7] = {"0", "1.106", "0", "0", "-1.59", "0", "-0.225"};
    static const char *aa[7] = {"0", "0.325", "1.15", "0.3", "0", "0", "0"};
    for (int k = 0; k < 7; k++) {
        char sec[256];
        snprintf(sec, sizeof sec,
                 "[joint%d]\ntype = %s\ntheta = %s\nd = %s\na = %s\nalpha = %s\n"
                 "min = -1\nmax = 1\nvmax = 1  # comment\n",
                 k, jt[k], th[k], dd[k], aa[k], al[k]);
        strcat(buf, sec);
    }
    assert_int_equal(zk_model_parse(buf, strlen(buf), &m, msg, sizeof msg), ZK_OK);
    assert_int_equal(m.prep.closed_form, 1);
    assert_true(m.tool.R[0][0] == 1 && m.tool.p[2] == 0);
    /* embedded NUL and a NULL buffer */
    assert_int_equal(zk_model_parse("format\0= x\n", 11, &m, msg, sizeof msg), ZK_EPARSE);
    assert_int_equal(zk_model_parse(NULL, 0, &m, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_model_parse("", 0, &m, msg, sizeof msg), ZK_EPARSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nominal),
        cmocka_unit_test(test_validate_rules),
        cmocka_unit_test(test_parse_minimal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
