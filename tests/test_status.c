/* tests/test_status.c - zk_strerror for every status, and the core's
 * private message builder (numbers in messages must read right). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "../src/strbuf.h"
#include "zednik/request.h"
#include "zednik/status.h"

static void test_strerror(void **st)
{
    (void)st;
    /* every value from ZK_OK down to ZK_STATUS_MIN: a message and a name,
     * both non-empty and unique (names are machine-readable: [a-z_]) */
    enum { N = 1 - ZK_STATUS_MIN };
    const char *seen[N] = {0}, *names[N] = {0};
    for (int s = 0; s >= ZK_STATUS_MIN; s--) {
        const char *m = zk_strerror((zk_status)s);
        assert_non_null(m);
        assert_true(m[0] != '\0');
        assert_string_not_equal(m, "unknown status");
        for (int k = 0; k < -s; k++) assert_string_not_equal(m, seen[k]);
        seen[-s] = m;
        const char *nm = zk_status_name((zk_status)s);
        assert_non_null(nm);
        assert_true(nm[0] != '\0');
        assert_true(strspn(nm, "abcdefghijklmnopqrstuvwxyz_") == strlen(nm));
        assert_string_not_equal(nm, "unknown");
        for (int k = 0; k < -s; k++) assert_string_not_equal(nm, names[k]);
        names[-s] = nm;
    }
    assert_int_equal(ZK_STATUS_MIN, ZK_ENOFINITE);
    /* nothing below ZK_STATUS_MIN has a name: a status appended without
     * moving ZK_STATUS_MIN fails here */
    assert_string_equal(zk_status_name((zk_status)(ZK_STATUS_MIN - 1)), "unknown");
    assert_string_equal(zk_strerror((zk_status)(ZK_STATUS_MIN - 1)), "unknown status");
    assert_string_equal(zk_status_name((zk_status)-99), "unknown");
    assert_string_equal(zk_strerror((zk_status)-999), "unknown status");
    assert_string_equal(zk_strerror((zk_status)5), "unknown status");
    /* the result names of a response: the two usable kinds, then statuses */
    assert_string_equal(zk_result_name(ZK_RESULT_CONVERGED), "converged");
    assert_string_equal(zk_result_name(ZK_RESULT_BUDGET), "budget");
    assert_string_equal(zk_result_name(ZK_ENOFINITE), "no_finite_loss");
}

static void num(double v, const char *want)
{
    char b[32];
    zk__sb_t sb;
    zk__sb_init(&sb, b, sizeof b);
    zk__sb_num(&sb, v);
    assert_string_equal(b, want);
}

static void test_strbuf(void **st)
{
    (void)st;
    num(0, "0"); num(1, "1"); num(-2.5, "-2.5"); num(0.001, "0.001");
    num(1.203, "1.203"); num(123456, "123456"); num(1e6, "1e+06");
    num(1e-5, "1e-05"); num(3.14159265, "3.14159"); num(NAN, "nan");
    num(-INFINITY, "-inf"); num(9.9999999, "10"); num(2.5e-12, "2.5e-12");
    num(256, "256"); num(0.1, "0.1");
    /* subnormals printed "4.94066e-324", not ").)+(0(e-324" */
    num(DBL_TRUE_MIN, "4.94066e-324"); num(-DBL_TRUE_MIN, "-4.94066e-324");
    num(DBL_MIN, "2.22507e-308"); num(1e-310, "1e-310"); num(DBL_MAX, "1.79769e+308");
    char b[8];
    zk__sb_t sb;
    zk__sb_init(&sb, b, sizeof b);
    zk__sb_str(&sb, "abcdefghij"); /* truncates, stays terminated */
    assert_string_equal(b, "abcdefg");
    zk__sb_init(&sb, b, sizeof b);
    zk__sb_int(&sb, -42);
    zk__sb_strn(&sb, "xyz", 2);
    assert_string_equal(b, "-42xy");
    /* a cut inside a UTF-8 character drops the character (the JSON answer
     * lost its status_message on such a tail); nothing is appended after a
     * cut, so no stray byte follows */
    char u[6];
    zk__sb_init(&sb, u, sizeof u);
    zk__sb_str(&sb, "abc\xc3\xa9\xc3\xa9");
    zk__sb_str(&sb, "z");
    assert_string_equal(u, "abc\xc3\xa9");
    zk__sb_init(&sb, u, 5);
    zk__sb_str(&sb, "abc\xc3\xa9");
    zk__sb_str(&sb, "z");
    assert_string_equal(u, "abc");
    zk__sb_init(&sb, NULL, 0); /* no buffer: a no-op */
    zk__sb_str(&sb, "x");
    assert_int_equal(sb.len, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strerror),
        cmocka_unit_test(test_strbuf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
