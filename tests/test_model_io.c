/* tests/test_model_io.c - the tools' model writer (tools/common/model_io)
 * with the core's parser: exact round trip, and strict parsing errors that
 * name the line, on variants of the written nominal text. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/model_io.h"
#include "testutil.h"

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
        if (it == 5) { /* radii other than the defaults go through the file */
            m.link_radius[0] = 0.3125;
            m.link_radius[3] = 0.1 + 1e-9;
            zk_model_validate(&m, NULL, 0);
        }
        size_t len;
        char *text = model_text(&m, &len);
        char msg[ZK_MSG_MAX];
        zk_status s = zk_model_parse(text, len, &back, msg, sizeof msg);
        if (s) fail_msg("parse: %s", msg);
        free(text);
        assert_memory_equal(back.joint, m.joint, sizeof m.joint);
        assert_memory_equal(back.link_radius, m.link_radius, sizeof m.link_radius);
        assert_true(zk_model_hash(&back) == zk_model_hash(&m));
        assert_string_equal(back.name, m.name);
        assert_int_equal(back.prep.closed_form, m.prep.closed_form);
        /* world_base and tool go through a quaternion: equal to 1e-15 */
        zk_assert_near(zk_tf_pos_err(&back.world_base, &m.world_base), 0, 1e-15,
                       "model %d: world_base position", it);
        zk_assert_near(zk_tf_rot_err(&back.world_base, &m.world_base), 0, 1e-15,
                       "model %d: world_base rotation", it);
        zk_assert_near(zk_tf_rot_err(&back.tool, &m.tool), 0, 1e-15, "model %d: tool rotation", it);
        zk_assert_near(zk_tf_pos_err(&back.tool, &m.tool), 0, 1e-15, "model %d: tool position", it);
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
}

/* The parser refuses an implausible value at its line, with the rule
 * zk_model_validate() names (test_model.c checks the validation). */
static void test_parse_plausibility(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX];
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

/* format is the first key (SPEC 6.6): a key or a section before it is an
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
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_parse_plausibility),
        cmocka_unit_test(test_format_first),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
