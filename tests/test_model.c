/* tests/test_model.c - the nominal model, validation rules with their
 * messages, the text format: exact round trip and strict parsing errors
 * that name the line. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/model_io.h"
#include "testutil.h"

static void test_nominal(void **st)
{
    (void)st;
    zk_model_t m;
    zk_model_nominal(&m);
    assert_true(zk_model_ready(&m));
    assert_int_equal(m.prep.closed_form, 1);
    assert_true(m.joint[6].d == -0.225);
    assert_true(m.joint[1].d == 1.106);
    assert_int_equal(m.joint[0].type, ZK_PRISMATIC);
    assert_true(m.joint[0].min == -1.132 && m.joint[0].max == 1.203);
    assert_true(fabs(m.joint[2].max - 76 * M_PI / 180) < 1e-15);
    assert_true(fabs(m.joint[6].vmax - 265 * M_PI / 180) < 1e-15);
    assert_true(m.joint[4].max == 2 * M_PI);
    assert_true(fabs(m.cable_limit - 0.75 * M_PI) < 1e-15);
    assert_true(m.carriage_height == 0.456);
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

static char *model_text(const zk_model_t *m, size_t *len)
{
    char *buf = NULL;
    FILE *f = open_memstream(&buf, len);
    assert_non_null(f);
    assert_int_equal(zk_tool_model_write(f, m), 0);
    fclose(f);
    return buf;
}

static void test_round_trip(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 11);
    for (int it = 0; it < 20; it++) {
        zk_model_t m, back;
        if (it == 0) zk_model_nominal(&m);
        else zk_perturbed_model(&r, &m);
        if (it == 3) {
            zk_pose_t tp = {{0.01, 0.02, 0.35}, {0.5, 0.5, 0.5, 0.5}};
            zk_tf_from_pose(&tp, &m.tool);
            zk_model_validate(&m, NULL, 0);
        }
        size_t len;
        char *text = model_text(&m, &len);
        char msg[ZK_MSG_MAX];
        zk_status s = zk_model_parse(text, len, &back, msg, sizeof msg);
        if (s) fail_msg("parse: %s", msg);
        free(text);
        assert_memory_equal(back.joint, m.joint, sizeof m.joint);
        assert_string_equal(back.name, m.name);
        assert_int_equal(back.prep.closed_form, m.prep.closed_form);
        /* world_base and tool go through a quaternion: equal to 1e-15 */
        assert_true(zk_tf_pos_err(&back.world_base, &m.world_base) < 1e-15);
        assert_true(zk_tf_rot_err(&back.world_base, &m.world_base) < 1e-15);
        assert_true(zk_tf_rot_err(&back.tool, &m.tool) < 1e-15);
        assert_true(zk_tf_pos_err(&back.tool, &m.tool) < 1e-15);
    }
}

/* The nominal text with one line replaced or appended. */
static zk_status parse_variant(const char *find, const char *repl, char *msg, size_t cap)
{
    zk_model_t m;
    zk_model_nominal(&m);
    size_t len;
    char *text = model_text(&m, &len);
    char *out = malloc(len + 512);
    assert_non_null(out);
    if (find) {
        char *at = strstr(text, find);
        assert_non_null(at);
        char *eol = strchr(at, '\n');
        size_t pre = (size_t)(at - text);
        memcpy(out, text, pre);
        strcpy(out + pre, repl);
        strcat(out, eol);
    } else {
        strcpy(out, text);
        strcat(out, repl);
    }
    zk_model_t back;
    zk_status s = zk_model_parse(out, strlen(out), &back, msg, cap);
    free(out);
    free(text);
    return s;
}

/* Line number of the first line starting with `find` in the nominal text. */
static int line_of(const char *find)
{
    zk_model_t m;
    zk_model_nominal(&m);
    size_t len;
    char *text = model_text(&m, &len);
    char *at = strstr(text, find);
    int line = 1;
    for (char *p = text; p < at; p++) line += *p == '\n';
    free(text);
    return line;
}

static void test_parse_errors(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX], want[64];
    struct { const char *find, *repl, *expect; } cases[] = {
        {"carriage_height = ", "carriage_hight = 0.456", "unknown key 'carriage_hight'"},
        {"carriage_height = ", "carriage_height =", "missing value for 'carriage_height'"},
        {"carriage_height = ", "carriage_height = nan", "non-finite number for 'carriage_height'"},
        {"carriage_height = ", "carriage_height = 1e999", "non-finite number"},
        {"carriage_height = ", "carriage_height = 0.4x", "not a number for 'carriage_height'"},
        {"carriage_height = ", "carriage_height = 0.4 0.5", "too many numbers"},
        {"world_base = ", "world_base = 0 0 0 0.5 -0.5 0.5", "too few numbers"},
        {"world_base = ", "world_base = 0 0 0 0.9 -0.5 0.5 -0.5", "quaternion"},
        {"format = ", "format = zednik-model-9", "unsupported format"},
        {"type = revolute", "type = rotary", "type must be revolute or prismatic"},
        {"[joint3]", "[joint9]", "unknown section 'joint9'"},
        {"[joint3]", "[joint3", "unterminated section"},
        {"vmax = ", "vmax 0.4", "expected key = value"},
        {"dalpha = ", "dalpha = inf", "non-finite number for 'dalpha'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        zk_status s = parse_variant(cases[i].find, cases[i].repl, msg, sizeof msg);
        snprintf(want, sizeof want, "line %d: ", line_of(cases[i].find));
        if (s != ZK_EPARSE || !strstr(msg, cases[i].expect) || strncmp(msg, want, strlen(want)))
            fail_msg("case %zu: status %d msg '%s' (want '%s%s')", i, s, msg, want,
                     cases[i].expect);
    }
    /* duplicates and missing parts */
    assert_int_equal(parse_variant(NULL, "[joint2]\n", msg, sizeof msg), ZK_EPARSE);
    assert_non_null(strstr(msg, "duplicate section"));
    assert_int_equal(parse_variant("cable_limit = ", "carriage_height = 0.5", msg, sizeof msg),
                     ZK_EPARSE);
    assert_non_null(strstr(msg, "duplicate key 'carriage_height'"));
    assert_int_equal(parse_variant("cable_limit = ", "# gone", msg, sizeof msg), ZK_EPARSE);
    assert_non_null(strstr(msg, "missing key 'cable_limit'"));
    assert_int_equal(parse_variant("vmax = ", "", msg, sizeof msg), ZK_EPARSE);
    assert_non_null(strstr(msg, "missing key 'vmax' in [joint0]"));
    /* parsed but invalid: validation names the field */
    assert_int_equal(parse_variant("min = ", "min = 5", msg, sizeof msg), ZK_ERANGE);
    assert_non_null(strstr(msg, "joint 0 min"));
    /* optional keys default: no error terms, no tool */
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
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_parse_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
