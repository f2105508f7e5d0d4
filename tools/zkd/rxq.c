/* tools/zkd/rxq.c - zkd's receive queue (see rxq.h): one ring of bytes,
 * entries [4-byte length][packet], split across the wrap where they meet
 * it; one mutex, one condition variable on the monotonic clock. */
#include "zkd/rxq.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int zk_rxq_init(zk_rxq_t *q, size_t cap, size_t max_entry)
{
    memset(q, 0, sizeof *q);
    if (max_entry == 0 || max_entry > UINT32_MAX || cap < ZK_RXQ_ENTRY(max_entry)) return -1;
    q->ring = malloc(cap);
    if (!q->ring) return -1;
    /* touched now: the queue's memory is resident from the start, so the
     * daemon's RSS stays flat whatever fills it later */
    memset(q->ring, 0xa5, cap); /* not 0: malloc + memset 0 may become a lazy calloc */
    q->cap = cap;
    q->max_entry = max_entry;
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    /* the waits are timeouts, not dates: a clock step must not stretch them */
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_cond_init(&q->cv, &ca);
    pthread_condattr_destroy(&ca);
    pthread_mutex_init(&q->mu, NULL);
    return 0;
}

void zk_rxq_free(zk_rxq_t *q)
{
    if (!q->ring) return;
    pthread_mutex_destroy(&q->mu);
    pthread_cond_destroy(&q->cv);
    free(q->ring);
    q->ring = NULL;
}

/* Copies n bytes in at ring offset at, wrapping. */
static void zk__put(zk_rxq_t *q, size_t at, const void *src, size_t n)
{
    at %= q->cap;
    size_t first = q->cap - at < n ? q->cap - at : n;
    memcpy(q->ring + at, src, first);
    memcpy(q->ring, (const unsigned char *)src + first, n - first);
}

static void zk__get(const zk_rxq_t *q, size_t at, void *dst, size_t n)
{
    at %= q->cap;
    size_t first = q->cap - at < n ? q->cap - at : n;
    memcpy(dst, q->ring + at, first);
    memcpy((unsigned char *)dst + first, q->ring, n - first);
}

int zk_rxq_push(zk_rxq_t *q, const void *data, size_t len)
{
    if (len > q->max_entry) return -1;
    pthread_mutex_lock(&q->mu);
    int rc = -1;
    if (q->cap - q->used >= ZK_RXQ_ENTRY(len)) {
        uint32_t n = (uint32_t)len;
        size_t tail = q->head + q->used;
        zk__put(q, tail, &n, 4);
        zk__put(q, tail + 4, data, len);
        q->used += ZK_RXQ_ENTRY(len);
        if (q->used > q->peak_used) q->peak_used = q->used;
        q->count++;
        q->pushed++;
        rc = 0;
        pthread_cond_signal(&q->cv);
    } else {
        q->refused++;
    }
    pthread_mutex_unlock(&q->mu);
    return rc;
}

size_t zk_rxq_pop(zk_rxq_t *q, void *out, size_t cap, int timeout_ms)
{
    struct timespec end;
    clock_gettime(CLOCK_MONOTONIC, &end);
    if (timeout_ms < 0) timeout_ms = 0;
    end.tv_sec += timeout_ms / 1000;
    end.tv_nsec += (long)(timeout_ms % 1000) * 1000000L;
    if (end.tv_nsec >= 1000000000L) {
        end.tv_sec++;
        end.tv_nsec -= 1000000000L;
    }
    pthread_mutex_lock(&q->mu);
    while (q->count == 0 && !q->woken && timeout_ms > 0)
        if (pthread_cond_timedwait(&q->cv, &q->mu, &end) == ETIMEDOUT) break;
    q->woken = 0;
    size_t len = 0;
    if (q->count > 0) {
        uint32_t n;
        zk__get(q, q->head, &n, 4);
        /* push never stores more than max_entry, and cap is at least that */
        if (n <= cap) {
            zk__get(q, q->head + 4, out, n);
            len = n;
        }
        q->head = (q->head + ZK_RXQ_ENTRY(n)) % q->cap;
        q->used -= ZK_RXQ_ENTRY(n);
        q->count--;
    }
    pthread_mutex_unlock(&q->mu);
    return len;
}

void zk_rxq_wake(zk_rxq_t *q)
{
    pthread_mutex_lock(&q->mu);
    q->woken = 1;
    pthread_cond_signal(&q->cv);
    pthread_mutex_unlock(&q->mu);
}

void zk_rxq_stats(zk_rxq_t *q, int *count, size_t *used, size_t *peak, int64_t *pushed, int64_t *refused)
{
    pthread_mutex_lock(&q->mu);
    if (count) *count = q->count;
    if (used) *used = q->used;
    if (peak) *peak = q->peak_used;
    if (pushed) *pushed = q->pushed;
    if (refused) *refused = q->refused;
    pthread_mutex_unlock(&q->mu);
}
