/* tests/test_lcm_url.c - LCM URLs (tools/lcm/lcm_url.c): the URL in use
 * and where it came from (option, LCM_DEFAULT_URL, LCM's default), and the
 * check that tells a malformed URL (a bad option, exit 2 in zkd) from one
 * that only waits for its network: every part named in the message. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "lcm/lcm_url.h"

static void test_resolve(void **st)
{
    (void)st;
    const char *from;
    unsetenv("LCM_DEFAULT_URL");
    assert_string_equal(zk_lcm_url_resolve(NULL, &from), ZK_LCM_DEFAULT_URL);
    assert_string_equal(from, "LCM's default");
    assert_string_equal(zk_lcm_url_resolve("", &from), ZK_LCM_DEFAULT_URL);
    setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7667?ttl=1", 1);
    assert_string_equal(zk_lcm_url_resolve(NULL, &from), "udpm://239.255.76.67:7667?ttl=1");
    assert_string_equal(from, "LCM_DEFAULT_URL");
    assert_string_equal(zk_lcm_url_resolve("memq://", &from), "memq://");
    assert_string_equal(from, "--lcm-url");
    setenv("LCM_DEFAULT_URL", "", 1); /* empty: as LCM, not set */
    assert_string_equal(zk_lcm_url_resolve(NULL, &from), ZK_LCM_DEFAULT_URL);
    unsetenv("LCM_DEFAULT_URL");
}

static void test_well_formed(void **st)
{
    (void)st;
    static const char *good[] = {
        ZK_LCM_DEFAULT_URL, "udpm://", "udpm://239.255.76.67", "udpm://239.255.76.67:7667",
        "udpm://224.0.0.1:1?ttl=255", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304",
        "udpm://239.255.76.67:7667?ttl=1?recv_buf_size=1", "udpm://239.255.76.67:7667?", "mpudpm://239.255.76.67:7667",
        "memq://", "file:///tmp/x.log?mode=r", "tcpq://localhost:7700",
        "mpudpm://239.255.76.67:7667?ttl=0&nports=8", "udpm://239.255.76.67:7667?transmit_only=true",
    };
    char msg[256];
    for (size_t i = 0; i < sizeof good / sizeof *good; i++)
        if (zk_lcm_url_check(good[i], msg, sizeof msg) != 0) fail_msg("'%s' refused: %s", good[i], msg);
}

static void test_malformed(void **st)
{
    (void)st;
    static const char *bad[][2] = {
        {"239.255.76.67:7667", "not PROVIDER://NETWORK"},
        {"", "not PROVIDER://NETWORK"},
        {"udp://239.255.76.67:7667", "unknown provider 'udp'"},
        {"udpm://239.255.76.67:99999", "port '99999' is not 1-65535"},
        {"udpm://239.255.76.67:0", "port '0' is not 1-65535"},
        {"udpm://239.255.76.67:76x7", "port '76x7' is not 1-65535"},
        {"udpm://239.255.76.67:", "port '' is not 1-65535"},
        {"udpm://1.2.3.4:7667", "1.2.3.4 is not a multicast address"},
        {"udpm://240.0.0.1:7667", "240.0.0.1 is not a multicast address"},
        {"udpm://239.255.76:7667", "'239.255.76' is not an IPv4 address"},
        {"udpm://host.example:7667", "'host.example' is not an IPv4 address"},
        {"udpm://:7667", "'' is not an IPv4 address"},
        {"udpm://239.255.76.67:7667?tll=0", "unknown option 'tll'"},
        {"udpm://239.255.76.67:7667?ttl=256", "ttl '256' is not 0-255"},
        {"udpm://239.255.76.67:7667?ttl=", "ttl '' is not 0-255"},
        {"udpm://239.255.76.67:7667?ttl", "ttl '' is not 0-255"},
        {"udpm://239.255.76.67:7667?ttl=0&recv_buf_size=-1", "recv_buf_size '-1' is not a positive integer"},
        {"udpm://239.255.76.67:7667?nports=4", "unknown option 'nports' (udpm takes ttl, recv_buf_size)"},
        {"mpudpm://239.255.76.67:7667?nports=0", "nports '0' is not 1-65535"},
        {"mpudpm://239.255.76.67:7667?port=1", "unknown option 'port' (mpudpm takes ttl, recv_buf_size, nports)"},
    };
    char msg[256];
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        msg[0] = '\0';
        if (zk_lcm_url_check(bad[i][0], msg, sizeof msg) != -1) fail_msg("'%s' passed", bad[i][0]);
        if (!strstr(msg, bad[i][1])) fail_msg("'%s': message '%s' lacks '%s'", bad[i][0], msg, bad[i][1]);
        if (!strstr(msg, "LCM URL '")) fail_msg("'%s': message '%s' does not name the URL", bad[i][0], msg);
    }
    assert_int_equal(zk_lcm_url_check(NULL, msg, sizeof msg), -1);
}

/* Which failures are waited for: a network may come, a log file that does
 * not open will not. */
static void test_waits(void **st)
{
    (void)st;
    assert_int_equal(zk_lcm_url_waits(ZK_LCM_DEFAULT_URL), 1);
    assert_int_equal(zk_lcm_url_waits("mpudpm://239.255.76.67:7667"), 1);
    assert_int_equal(zk_lcm_url_waits("tcpq://localhost:7700"), 1);
    assert_int_equal(zk_lcm_url_waits("file:///tmp/none.log?mode=r"), 0);
    assert_int_equal(zk_lcm_url_waits("memq://"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resolve),
        cmocka_unit_test(test_well_formed),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_waits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
