/* tests/test_model.c - the nominal model, validation rules with their
 * messages, the text format: exact round trip and strict parsing errors
 * that name the line. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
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

/* The plausibility box (README "Model files"): 1e300..DBL_MAX was accepted
 * for carriage_height, limits, cable_limit, every translation and vmax.
 * Validation names the field; the parser names the line too. */
typedef struct { zk_mutator f; const char *field; } plaus_case_t;
MUT(pl_height, m->carriage_height = 1e300)
MUT(pl_height_neg, m->carriage_height = -0.1)
MUT(pl_height_hi, m->carriage_height = 5.01)
MUT(pl_cable, m->cable_limit = DBL_MAX)
MUT(pl_base, m->world_base.p[0] = 1e300)
MUT(pl_tool, m->tool.p[2] = -10.5)
MUT(pl_d, m->joint[1].d = 1e300)
MUT(pl_a, m->joint[2].a = DBL_MAX)
MUT(pl_a0, m->joint[0].a = 11)
MUT(pl_theta0, m->joint[0].theta = 1e300)
MUT(pl_alpha0, m->joint[0].alpha = -7)
MUT(pl_min0, m->joint[0].min = -1e300)
MUT(pl_max0, m->joint[0].max = 1e300)
MUT(pl_vmax, m->joint[3].vmax = 1e300)
MUT(pl_vmax0, m->joint[0].vmax = 100.5)
MUT(pl_err, m->joint[5].beta = -0.11)

static void test_plausibility(void **st)
{
    (void)st;
    const plaus_case_t cases[] = {
        {pl_height, "carriage_height: 1e+300 outside [0, 5] m"},
        {pl_height_neg, "carriage_height: -0.1 outside [0, 5] m"},
        {pl_height_hi, "carriage_height: 5.01 outside [0, 5] m"},
        {pl_cable, "cable_limit: 1.79769e+308 outside (0, 4 pi] rad"},
        {pl_base, "world_base: 1e+300 outside [-10, 10] m"},
        {pl_tool, "tool: -10.5 outside [-10, 10] m"},
        {pl_d, "joint 1 d: 1e+300 outside [-10, 10] m"},
        {pl_a, "joint 2 a: 1.79769e+308 outside [-10, 10] m"},
        {pl_a0, "joint 0 a: 11 outside [-10, 10] m"},
        {pl_theta0, "joint 0 theta: 1e+300 outside [-2 pi, 2 pi] rad"},
        {pl_alpha0, "joint 0 alpha: -7 outside [-2 pi, 2 pi] rad"},
        {pl_min0, "joint 0 min/max: -1e+300 outside [-10, 10] m"},
        {pl_max0, "joint 0 min/max: 1e+300 outside [-10, 10] m"},
        {pl_vmax, "joint 3 vmax: 1e+300 outside (0, 100] rad/s"},
        {pl_vmax0, "joint 0 vmax: 100.5 outside (0, 100] m/s"},
        {pl_err, "joint 5 beta: -0.11 outside [-0.1, 0.1] rad (error term)"},
    };
    char msg[ZK_MSG_MAX];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        zk_model_t m;
        zk_model_nominal(&m);
        cases[i].f(&m);
        zk_status s = zk_model_validate(&m, msg, sizeof msg);
        if (s != ZK_ERANGE || !strstr(msg, cases[i].field))
            fail_msg("case %zu: status %d msg '%s' (want '%s')", i, s, msg, cases[i].field);
    }
    /* the edges are inside */
    zk_model_t m;
    zk_model_nominal(&m);
    m.carriage_height = 5;
    m.joint[0].vmax = 100;
    m.joint[0].min = -10;
    m.joint[0].max = 10;
    m.world_base.p[1] = -10;
    m.cable_limit = 4 * M_PI;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_OK);
    m.carriage_height = 0;
    assert_int_equal(zk_model_validate(&m, msg, sizeof msg), ZK_OK);
    /* the parser refuses at the line, with the same rule */
    struct { const char *find, *repl, *expect; } lines[] = {
        {"carriage_height = ", "carriage_height = 1e300", "carriage_height: 1e+300 outside [0, 5] m"},
        {"cable_limit = ", "cable_limit = 1.7e308", "cable_limit: 1.7e+308 outside (0, 4 pi]"},
        {"world_base = ", "world_base = 0 1e300 0 0.5 -0.5 0.5 -0.5", "world_base: 1e+300 outside"},
        {"vmax = ", "vmax = 1e300", "joint 0 vmax: 1e+300 outside (0, 100] m/s"},
        {"min = ", "min = -1e300", "joint 0 min: -1e+300 outside [-10, 10] m"},
        {"d = ", "d = 1e300", "joint 0 d: 1e+300 outside [-10, 10] m"},
        {"dd = ", "dd = 0.06", "joint 0 dd: 0.06 outside [-0.05, 0.05] m (error term)"},
        {"tool = ", "tool = 0 0 20 1 0 0 0", "tool: 20 outside [-10, 10] m"},
    };
    char want[64];
    for (size_t i = 0; i < sizeof lines / sizeof lines[0]; i++) {
        zk_status s = parse_variant(lines[i].find, lines[i].repl, msg, sizeof msg);
        snprintf(want, sizeof want, "line %d: ", line_of(lines[i].find));
        if (s != ZK_ERANGE || !strstr(msg, lines[i].expect) || strncmp(msg, want, strlen(want)))
            fail_msg("line case %zu: status %d msg '%s' (want '%s%s')", i, s, msg, want,
                     lines[i].expect);
    }
    assert_int_equal(parse_variant(NULL, "", msg, sizeof msg), ZK_OK); /* the file itself */
}

/* format is the first key (README): a key or a section before it is an
 * error naming that line; comments and blank lines may come first. */
static void test_format_first(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX], want[64];
    int fl = line_of("format = ");
    assert_int_equal(parse_variant("format = ", "name = early\nformat = zednik-model-1", msg,
                                   sizeof msg), ZK_EPARSE);
    snprintf(want, sizeof want, "line %d: the first key must be format", fl);
    if (!strstr(msg, want)) fail_msg("msg '%s' (want '%s')", msg, want);
    assert_int_equal(parse_variant("format = ", "[joint0]\nformat = zednik-model-1", msg,
                                   sizeof msg), ZK_EPARSE);
    if (!strstr(msg, want)) fail_msg("msg '%s' (want '%s')", msg, want);
    /* a missing format is reported at the first key */
    assert_int_equal(parse_variant("format = ", "# no format", msg, sizeof msg), ZK_EPARSE);
    snprintf(want, sizeof want, "line %d: the first key must be format", fl + 1);
    if (!strstr(msg, want)) fail_msg("msg '%s' (want '%s')", msg, want);
    /* comments and blank lines before it are fine */
    assert_int_equal(parse_variant("format = ", "\n  # x\n\nformat = zednik-model-1", msg,
                                   sizeof msg), ZK_OK);
    zk_model_t m;
    assert_int_equal(zk_model_parse(NULL, 0, &m, msg, sizeof msg), ZK_EINVAL);
    assert_non_null(strstr(msg, "NULL"));
    assert_int_equal(zk_model_parse("x", 1, NULL, msg, sizeof msg), ZK_EINVAL);
    assert_int_equal(zk_model_validate(NULL, msg, sizeof msg), ZK_EINVAL);
    zk_model_nominal(NULL); /* no-op */
    assert_false(zk_model_ready(NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nominal),
        cmocka_unit_test(test_validate_rules),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_plausibility),
        cmocka_unit_test(test_format_first),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
