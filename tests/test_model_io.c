/* tests/test_model_io.c - the tools' model writer (tools/common/model_io)
 * with the core's parser: exact round trip, strict parsing errors that
 * name the line, on variants of the written nominal text, and the hash
 * line (a file cut anywhere or a number edited is refused). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "common/model_io.h"
#include "common/opw_yaml.h"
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
        if (it == 6 || it == 7) { /* SPEC 13's amax: some joints, or every one */
            for (int k = 0; k < ZK_NJ; k++)
                if (it == 7 || k % 3 == 0) m.joint[k].amax = 0.1 * (k + 1) + 1e-9 * k;
            assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
        }
        size_t len;
        char *text = model_text(&m, &len);
        char msg[ZK_MSG_MAX];
        int hashed = 0;
        zk_status s = zk_model_parse_hashed(text, len, &back, &hashed, msg, sizeof msg);
        if (s) fail_msg("parse: %s", msg);
        assert_int_equal(hashed, 1); /* the stated hash is the one read back */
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
        {"cable_limit = ", "cable_limit = 1.7e308", "cable_limit: 1.7e+308 outside [0, 4 pi]"},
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


/* The written text's hash line: right after format, the 16 hex digits of
 * the header comment, the nominal's 5c33384c08ba09b2 (the key does not
 * enter the hash). */
static void test_hash_line(void **st)
{
    (void)st;
    zk_model_t m, back;
    zk_model_nominal(&m);
    size_t len;
    char *text = model_text(&m, &len);
    assert_non_null(strstr(text, "# Poses: x y z qw qx qy qz. Hash 5c33384c08ba09b2.\n"
                                 "format = zednik-model-1\nhash = 5c33384c08ba09b2\nname = "));
    int hashed = 0;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_model_parse_hashed(text, len, &back, &hashed, msg, sizeof msg), ZK_OK);
    assert_int_equal(hashed, 1);
    assert_true(zk_model_hash(&back) == 0x5c33384c08ba09b2ull);
    /* without the line: the same model, told apart by the flag */
    char *at = strstr(text, "hash = ");
    memmove(at, at + 24, strlen(at + 24) + 1);
    hashed = 1;
    assert_int_equal(zk_model_parse_hashed(text, strlen(text), &back, &hashed, msg, sizeof msg),
                     ZK_OK);
    assert_int_equal(hashed, 0);
    assert_true(zk_model_hash(&back) == 0x5c33384c08ba09b2ull);
    free(text);
}

/* A number edited: refused at the hash line, both hashes named; a comment
 * edited: loads. A hash key elsewhere or malformed: refused. */
static void test_hash_mismatch(void **st)
{
    (void)st;
    char msg[ZK_MSG_MAX], want[160];
    zk_status s = parse_variant("vmax = ", "vmax = 0.5", msg, sizeof msg);
    assert_int_equal(s, ZK_EPARSE);
    snprintf(want, sizeof want, "line %d: hash: the file states 5c33384c08ba09b2 but its "
             "numbers give ", line_of("hash = "));
    if (strncmp(msg, want, strlen(want))) fail_msg("msg '%s' (want '%s')", msg, want);
    assert_non_null(strstr(msg, "cut short or a number edited"));
    assert_non_null(strstr(msg, "delete this line"));
    assert_int_equal(parse_variant("name = ", "name = GP180-120 nominal # my notes", msg,
                                   sizeof msg), ZK_OK);
    assert_int_equal(parse_variant("name = ", "name = GP180-120 nomina", msg, sizeof msg),
                     ZK_EPARSE); /* the name is part of the identity */
    assert_int_equal(parse_variant("hash = ", "hash = 5C33384C08BA09B2", msg, sizeof msg), ZK_OK);
    struct { const char *find, *repl, *expect; } cases[] = {
        {"hash = ", "hash = 5c33384c08ba09b", "hash: want 16 hex digits"},
        {"hash = ", "hash = 5c33384c08ba09b2a", "hash: want 16 hex digits"},
        {"hash = ", "hash = 5c33384c08ba09bg", "hash: want 16 hex digits"},
        {"hash = ", "hash =", "missing value for 'hash'"},
        {"name = ", "name = x\nhash = 5c33384c08ba09b2", "duplicate key 'hash'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        s = parse_variant(cases[i].find, cases[i].repl, msg, sizeof msg);
        if (s != ZK_EPARSE || !strstr(msg, cases[i].expect))
            fail_msg("case %zu: status %d msg '%s' (want '%s')", i, s, msg, cases[i].expect);
    }
    /* the key only right after format: where a cut file still has it */
    s = parse_variant("hash = ", "", msg, sizeof msg);
    assert_int_equal(s, ZK_OK);
    s = parse_variant("hash = ", "name = GP180-120 nominal", msg, sizeof msg);
    assert_int_equal(s, ZK_EPARSE); /* duplicate name */
    zk_model_t m;
    zk_model_nominal(&m);
    size_t len;
    char *text = model_text(&m, &len);
    char *h = strstr(text, "hash = "), *n = strstr(text, "name = "), *e = strchr(n, '\n');
    /* swap the hash and name lines */
    char hl[25], nl[64];
    memcpy(hl, h, 24);
    hl[24] = '\0';
    snprintf(nl, sizeof nl, "%.*s", (int)(e + 1 - n), n);
    char *swapped = malloc(len + 1);
    assert_non_null(swapped);
    snprintf(swapped, len + 1, "%.*s%s%s%s", (int)(h - text), text, nl, hl, e + 1);
    zk_model_t back;
    assert_int_equal(zk_model_parse(swapped, strlen(swapped), &back, msg, sizeof msg), ZK_EPARSE);
    free(swapped);
    assert_non_null(strstr(msg, "hash must be the second key, right after format"));
    free(text);
}

/* A calibrated-style model behind provenance comments, cut at every byte:
 * none loads as another model (a cut inside the last section loaded with
 * a new hash before the hash line). Without the line, some cuts do. */
static void test_hash_cut_anywhere(void **st)
{
    (void)st;
    zk_rng_t r;
    zk_rng_seed(&r, 19);
    zk_model_t m, back;
    zk_perturbed_model(&r, &m);
    snprintf(m.name, sizeof m.name, "cell 2 calibrated");
    m.joint[6].beta = 2.5e-4; /* the last key of the last section: not a default */
    m.joint[6].vmax = 4.65;
    assert_int_equal(zk_model_validate(&m, NULL, 0), ZK_OK);
    size_t len;
    char *body = model_text(&m, &len);
    char *text = malloc(len + 256);
    assert_non_null(text);
    int pre = snprintf(text, 256, "# calibrated by zk calibrate (zednik)\n# poses: 80 in\n");
    memcpy(text + pre, body, len + 1);
    len += (size_t)pre;
    uint64_t full = zk_model_hash(&m);
    char msg[ZK_MSG_MAX];
    /* the end of the last number: only a cut in its comment or newline loads */
    char *last = strstr(text, "beta = 0.00025");
    assert_non_null(last);
    assert_null(strstr(last + 1, "beta = "));
    size_t last_end = (size_t)(last - text) + strlen("beta = 0.00025");
    int loads = 0, other = 0;
    for (size_t cut = 0; cut <= len; cut++) {
        zk_status s = zk_model_parse(text, cut, &back, msg, sizeof msg);
        if (s) continue;
        loads++;
        if (zk_model_hash(&back) != full || cut < last_end)
            fail_msg("cut at %zu of %zu loads", cut, len);
    }
    assert_int_equal(loads, (int)(len - last_end + 1));
    /* the same cuts without the hash line: some load as another model */
    char *h = strstr(text, "hash = ");
    memmove(h, h + 24, strlen(h + 24) + 1);
    len -= 24;
    for (size_t cut = 0; cut <= len; cut++)
        if (zk_model_parse(text, cut, &back, msg, sizeof msg) == ZK_OK &&
            zk_model_hash(&back) != full)
            other++;
    assert_true(other > 0);
    free(text);
    free(body);
}

/* The tools' loader: the warning for a file without the hash line, none
 * for one with it; a FIFO refused at once (it would block until a writer
 * came). */
static void test_tool_load(void **st)
{
    (void)st;
    char dir[] = "/tmp/zk_test_model_io_XXXXXX", path[64], fifo[64];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/a.model", dir);
    snprintf(fifo, sizeof fifo, "%s/fifo.model", dir);
    zk_model_t m;
    zk_model_nominal(&m);
    zk_tool_model_save("test", path, &m);
    char msg[512], warn[1024];
    assert_int_equal(zk_tool_model_load_warn(path, &m, msg, sizeof msg, warn, sizeof warn), ZK_OK);
    assert_string_equal(warn, "");
    size_t len;
    char *text = model_text(&m, &len);
    char *h = strstr(text, "hash = ");
    memmove(h, h + 24, strlen(h + 24) + 1);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
    free(text);
    assert_int_equal(zk_tool_model_load_warn(path, &m, msg, sizeof msg, warn, sizeof warn), ZK_OK);
    char want[160];
    snprintf(want, sizeof want, "model %s: no hash line (", path);
    if (strncmp(warn, want, strlen(want))) fail_msg("warn '%s'", warn);
    assert_non_null(strstr(warn, "a cut or edited file cannot be told"));
    assert_non_null(strstr(warn, "zk model --model"));
    assert_int_equal(zk_tool_model_load(path, &m, msg, sizeof msg), ZK_OK); /* no warn buffer */
    assert_int_equal(mkfifo(fifo, 0600), 0);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    alarm(10); /* a blocking open would hang the suite: end it instead */
    assert_int_equal(zk_tool_model_load(fifo, &m, msg, sizeof msg), ZK_EINVAL);
    alarm(0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    assert_true(t1.tv_sec - t0.tv_sec < 2);
    snprintf(want, sizeof want, "cannot read %s: not a regular file (a FIFO)", fifo);
    assert_string_equal(msg, want);
    assert_int_equal(zk_tool_model_load("/dev/zero", &m, msg, sizeof msg), ZK_EINVAL);
    assert_string_equal(msg, "cannot read /dev/zero: not a regular file (a character device)");
    unlink(fifo);
    unlink(path);
    assert_int_equal(rmdir(dir), 0);
}


/* SPEC 12.2: the opw_parameters reader takes the published form (deg(),
 * comments, '---') and refuses the rest naming the line. */
static void test_opw_yaml(void **st)
{
    (void)st;
    const char *ok_text = "---\n# GP225\nopw_kinematics_geometric_parameters:\n  a1: 0.325\n"
                          "  a2: -0.300\n  b: 0.000\n  c1: 0.650  # m\n  c2: 1.150\n  c3: 1.225\n"
                          "  c4: 0.250\nopw_kinematics_joint_offsets: [0.0, 0.0, deg(-90.0), 0, 0, deg(180.0)]\n"
                          "opw_kinematics_joint_sign_corrections: [1, 1, -1, -1, -1, -1]\n";
    zk_opw_t o;
    char msg[256];
    assert_int_equal(zk_opw_yaml_parse(ok_text, strlen(ok_text), &o, msg, sizeof msg), ZK_OK);
    assert_true(o.c3 == 1.225 && o.a2 == -0.3 && o.offset[2] == -M_PI / 2 && o.offset[5] == M_PI);
    assert_true(o.sign[0] == 1 && o.sign[5] == -1);
    struct { const char *find, *repl, *want; } bad[] = {
        {"  b: 0.000\n", "  b: 0.000\n  d: 1\n", "line 7: unknown key 'd' in opw_kinematics_geometric_parameters"},
        {"deg(-90.0)", "deg(x)", "line 11: opw_kinematics_joint_offsets: value 3 'deg(x)' is not a number or deg(NUMBER)"},
        {"[1, 1, -1,", "[1, 1, 0,", "line 12: opw_kinematics_joint_sign_corrections: value 3 is 0, must be 1 or -1"},
        {"  c2: 1.150\n", "  c2: .nan\n", "line 8: c2: '.nan' is not a number (m)"},
        {"  c2: 1.150\n", "\tc2: 1.150\n", "line 8: a tab"},
        {"[0.0, 0.0,", "[[0.0], 0.0,", "line 11: opw_kinematics_joint_offsets: a nested list"},
        {"  a1: 0.325\n", "", "end of file: missing a1 in opw_kinematics_geometric_parameters"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char text[1024];
        const char *at = strstr(ok_text, bad[i].find);
        assert_non_null(at);
        snprintf(text, sizeof text, "%.*s%s%s", (int)(at - ok_text), ok_text, bad[i].repl,
                 at + strlen(bad[i].find));
        assert_int_equal(zk_opw_yaml_parse(text, strlen(text), &o, msg, sizeof msg), ZK_EPARSE);
        if (strncmp(msg, bad[i].want, strlen(bad[i].want)) != 0) fail_msg("case %zu: '%s'", i, msg);
    }
}

/* SPEC 12.6: a bare name is looked up in the folders in order; a path, an
 * existing file and "-" are taken as they are. */
static void test_model_find(void **st)
{
    (void)st;
    char dirs[2][PATH_MAX], out[PATH_MAX];
    snprintf(dirs[0], PATH_MAX, "/nonexistent");
    snprintf(dirs[1], PATH_MAX, "models");
    assert_int_equal(zk_tool_model_find_in("gp225", dirs, 2, out, sizeof out), 1);
    assert_string_equal(out, "models/gp225.model");
    assert_int_equal(zk_tool_model_find_in("gp225.model", dirs, 2, out, sizeof out), 1);
    assert_string_equal(out, "models/gp225.model");
    assert_int_equal(zk_tool_model_find_in("no-such-arm", dirs, 2, out, sizeof out), -1);
    assert_int_equal(zk_tool_model_find_in("models/gp225.model", dirs, 2, out, sizeof out), 0);
    assert_int_equal(zk_tool_model_find_in("-", dirs, 2, out, sizeof out), 0);
    assert_int_equal(zk_tool_model_find_in("Makefile", dirs, 2, out, sizeof out), 0); /* a file here */
    zk_model_t m;
    char msg[512];
    assert_int_equal(zk_tool_model_load("models/gp225.model", &m, msg, sizeof msg), ZK_OK);
    assert_false(m.prep.gp180);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_parse_plausibility),
        cmocka_unit_test(test_format_first),
        cmocka_unit_test(test_hash_line),
        cmocka_unit_test(test_hash_mismatch),
        cmocka_unit_test(test_hash_cut_anywhere),
        cmocka_unit_test(test_tool_load),
        cmocka_unit_test(test_opw_yaml),
        cmocka_unit_test(test_model_find),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
