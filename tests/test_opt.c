/* tests/test_opt.c - the tools' option layer (tools/common/opt.c) on the
 * paths that return: values of every kind in both spellings, lists,
 * aliases, positionals (negative numbers, "-", after "--"); the strict
 * integer parser; model files that cannot be opened (the message says so
 * and why). The paths that exit are in tests/check_options.sh. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/model_io.h"
#include "common/opt.h"

typedef struct fields_t {
    int flag, n, seen_n;
    long long id;
    double x, list[4];
    int count;
    const char *s, *url;
} fields_t;

static int parse(fields_t *f, char **pos, int argc, char **argv)
{
    const zk_opt_t opts[] = {
        ZK_O_FLAG("--flag", &f->flag, "a flag"),
        ZK_O_INT("--n", &f->n, "N", "an int", -5, 50, .seen = &f->seen_n),
        ZK_O_I64("--id", &f->id, "N", "any 64-bit integer", 0, 0),
        ZK_O_DBL("--x", &f->x, "X", "a number", 0, 0),
        ZK_O_LIST("--list", f->list, "A,B", "2 .. 4 numbers", -1, 1, 2, 4, .count = &f->count),
        ZK_O_STR("--s", &f->s, "S", "a string"),
        ZK_O_STR("--lcm-url", &f->url, "URL", "the new name", .alias = "--lcm"),
        ZK_O_END};
    const zk_prog_t p = {"test", "ARGS", NULL, opts, NULL};
    int npos = -1;
    zk_opt_parse(&p, argc, argv, pos, &npos);
    return npos;
}

static void test_values(void **st)
{
    (void)st;
    fields_t f = {0};
    char *pos[32];
    char *argv[] = {"--flag", "--n", "-5", "--id=-9223372036854775808", "--x=-1.5e-3",
                    "--list", "-1,0.5,1", "--s=a=b", "--lcm", "udpm://x", NULL};
    int n = parse(&f, pos, 10, argv);
    assert_int_equal(n, 0);
    assert_int_equal(f.flag, 1);
    assert_int_equal(f.n, -5);
    assert_int_equal(f.seen_n, 1);
    assert_true(f.id == LLONG_MIN);
    assert_true(f.x == -1.5e-3);
    assert_int_equal(f.count, 3);
    assert_true(f.list[0] == -1 && f.list[1] == 0.5 && f.list[2] == 1);
    assert_string_equal(f.s, "a=b"); /* only the first '=' splits */
    assert_string_equal(f.url, "udpm://x");
    fields_t g = {0};
    char *argv2[] = {"--lcm-url=u", "--s", "--flag", NULL}; /* a value may look like an option */
    assert_int_equal(parse(&g, pos, 3, argv2), 0);
    assert_string_equal(g.url, "u");
    assert_string_equal(g.s, "--flag");
    assert_int_equal(g.flag, 0);
    assert_int_equal(g.seen_n, 0);
}

static void test_positionals(void **st)
{
    (void)st;
    fields_t f = {0};
    char *pos[32];
    char *argv[] = {"-0.5", "-", "--n", "3", "-.25", "x", "--", "--flag", "-q", NULL};
    int n = parse(&f, pos, 9, argv);
    assert_int_equal(n, 6);
    assert_string_equal(pos[0], "-0.5");
    assert_string_equal(pos[1], "-");
    assert_string_equal(pos[2], "-.25");
    assert_string_equal(pos[3], "x");
    assert_string_equal(pos[4], "--flag");
    assert_string_equal(pos[5], "-q");
    assert_int_equal(f.n, 3);
    assert_int_equal(f.flag, 0);
}

static void test_parse_ll(void **st)
{
    (void)st;
    long long v = 7;
    assert_int_equal(zk_opt_parse_ll("42", 0, 100, &v), 0);
    assert_true(v == 42);
    assert_int_equal(zk_opt_parse_ll("-3", -3, 3, &v), 0);
    assert_true(v == -3);
    v = 7;
    const char *bad[] = {"", "5x", "abc", " ", " 5", "5 ", "1.5", "1e3", "101", "-4", "99999999999999999999", NULL};
    for (int i = 0; bad[i]; i++) {
        long long lo = bad[i][0] == '-' ? -3 : 0;
        assert_int_equal(zk_opt_parse_ll(bad[i], lo, 100, &v), -1);
        assert_true(v == 7); /* untouched on failure */
    }
    assert_int_equal(zk_opt_parse_ll(NULL, 0, 1, &v), -1);
}

static void test_model_open(void **st)
{
    (void)st;
    zk_model_t m;
    char msg[512] = "";
    assert_int_equal(zk_tool_model_load("/nonexistent/zk.model", &m, msg, sizeof msg), ZK_EINVAL);
    assert_string_equal(msg, "cannot open /nonexistent/zk.model: No such file or directory");
    msg[0] = '\0';
    assert_int_equal(zk_tool_model_load("tests", &m, msg, sizeof msg), ZK_EINVAL);
    assert_non_null(strstr(msg, "cannot read tests"));
    /* a malformed file: the parser's status and the line */
    char path[] = "/tmp/zk_test_opt_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_true(write(fd, "format = nope\n", 14) == 14);
    close(fd);
    zk_status s = zk_tool_model_load(path, &m, msg, sizeof msg);
    unlink(path);
    assert_int_equal(s, ZK_EPARSE);
    assert_non_null(strstr(msg, "model /tmp/zk_test_opt_"));
    assert_non_null(strstr(msg, "line 1"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values),
        cmocka_unit_test(test_positionals),
        cmocka_unit_test(test_parse_ll),
        cmocka_unit_test(test_model_open),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
