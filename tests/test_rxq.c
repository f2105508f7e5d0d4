/* tests/test_rxq.c - zkd's receive queue (tools/zkd/rxq.c): packets come
 * out whole and in order across the ring's wrap, a push that does not fit
 * is refused and counted while the ring's bytes never exceed its size, a
 * pop waits at most its timeout and a wake ends the wait, and a producer
 * thread against a consumer loses or reorders nothing. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <pthread.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>

#include "common/clock.h"
#include "zkd/rxq.h"

/* packet k: its length and bytes follow from k alone */
static size_t pkt_len(int k) { return (size_t)(1 + (k * 37) % 200); }
static void pkt_fill(int k, unsigned char *b)
{
    for (size_t i = 0; i < pkt_len(k); i++) b[i] = (unsigned char)(k * 7 + (int)i);
}
static void pkt_check(int k, const unsigned char *b, size_t n)
{
    unsigned char want[256];
    pkt_fill(k, want);
    assert_int_equal(n, pkt_len(k));
    assert_memory_equal(b, want, n);
}

static void test_order_across_wrap(void **st)
{
    (void)st;
    zk_rxq_t q;
    assert_int_equal(zk_rxq_init(&q, 1000, 255), 0);
    unsigned char b[256];
    int next_in = 0, next_out = 0;
    /* two or three in, one or two out: the head walks round the ring many times */
    for (int round = 0; round < 2000; round++) {
        for (int j = 0; j < 2 + round % 2; j++) {
            pkt_fill(next_in, b);
            if (zk_rxq_push(&q, b, pkt_len(next_in)) == 0) next_in++;
        }
        for (int j = 0; j < 1 + round % 2 && next_out < next_in; j++) {
            size_t n = zk_rxq_pop(&q, b, sizeof b, 0);
            pkt_check(next_out++, b, n);
        }
        size_t used;
        zk_rxq_stats(&q, NULL, &used, NULL, NULL, NULL);
        assert_true(used <= 1000);
    }
    while (next_out < next_in) {
        size_t n = zk_rxq_pop(&q, b, sizeof b, 0);
        pkt_check(next_out++, b, n);
    }
    assert_int_equal(zk_rxq_pop(&q, b, sizeof b, 0), 0);
    int64_t pushed, refused;
    size_t peak;
    zk_rxq_stats(&q, NULL, NULL, &peak, &pushed, &refused);
    assert_int_equal(pushed, next_in);
    assert_true(refused > 0); /* the ring filled up on the way */
    assert_true(peak <= 1000 && peak > 1000 - ZK_RXQ_ENTRY(200));
    zk_rxq_free(&q);
}

static void test_full_refused(void **st)
{
    (void)st;
    zk_rxq_t q;
    assert_int_equal(zk_rxq_init(&q, 3 * ZK_RXQ_ENTRY(100), 100), 0);
    unsigned char b[100] = {1};
    for (int i = 0; i < 3; i++) assert_int_equal(zk_rxq_push(&q, b, 100), 0);
    assert_int_equal(zk_rxq_push(&q, b, 100), -1);
    assert_int_equal(zk_rxq_push(&q, b, 1), -1);
    assert_int_equal(zk_rxq_push(&q, b, 101), -1); /* beyond max_entry: not counted */
    int n;
    int64_t refused;
    zk_rxq_stats(&q, &n, NULL, NULL, NULL, &refused);
    assert_int_equal(n, 3);
    assert_int_equal(refused, 2);
    assert_int_equal(zk_rxq_pop(&q, b, sizeof b, 0), 100);
    assert_int_equal(zk_rxq_push(&q, b, 100), 0); /* room again */
    zk_rxq_free(&q);
    /* sizes that cannot work */
    assert_int_equal(zk_rxq_init(&q, 50, 100), -1);
    assert_int_equal(zk_rxq_init(&q, 50, 0), -1);
}

static void test_timeout_and_wake(void **st)
{
    (void)st;
    zk_rxq_t q;
    assert_int_equal(zk_rxq_init(&q, 1024, 64), 0);
    unsigned char b[64];
    double t0 = zk_clock_now();
    assert_int_equal(zk_rxq_pop(&q, b, sizeof b, 50), 0);
    assert_true(zk_clock_now() - t0 >= 0.049); /* it waited (no upper bound: a loaded machine) */
    zk_rxq_wake(&q);
    t0 = zk_clock_now();
    assert_int_equal(zk_rxq_pop(&q, b, sizeof b, 60000), 0);
    assert_true(zk_clock_now() - t0 < 30); /* the wake ended it, not the minute */
    zk_rxq_free(&q);
}

#define N_THREADED 20000
static void *producer(void *arg)
{
    zk_rxq_t *q = arg;
    unsigned char b[256];
    for (int k = 0; k < N_THREADED; k++) {
        pkt_fill(k, b);
        while (zk_rxq_push(q, b, pkt_len(k)) != 0) sched_yield(); /* full: try again */
    }
    return NULL;
}

static void test_threads(void **st)
{
    (void)st;
    zk_rxq_t q;
    assert_int_equal(zk_rxq_init(&q, 2048, 255), 0);
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, producer, &q), 0);
    unsigned char b[256];
    for (int k = 0; k < N_THREADED; k++) {
        size_t n = 0;
        while (n == 0) n = zk_rxq_pop(&q, b, sizeof b, 1000);
        pkt_check(k, b, n);
    }
    pthread_join(th, NULL);
    size_t peak;
    zk_rxq_stats(&q, NULL, NULL, &peak, NULL, NULL);
    assert_true(peak <= 2048);
    zk_rxq_free(&q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_across_wrap),
        cmocka_unit_test(test_full_refused),
        cmocka_unit_test(test_timeout_and_wake),
        cmocka_unit_test(test_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
