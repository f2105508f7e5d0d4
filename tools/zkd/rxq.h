/* tools/zkd/rxq.h - zkd's receive queue: a FIFO of whole packets in one
 * ring of bytes allocated at start, shared by the receive thread (which
 * takes each packet from LCM at once and pushes it) and the serving loop
 * (which pops and answers it). Bounded in bytes, so the memory it holds is
 * fixed whatever arrives; a push that does not fit is refused and counted,
 * never kept (SPEC 7). */
#ifndef ZK_TOOLS_ZKD_RXQ_H
#define ZK_TOOLS_ZKD_RXQ_H

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>

typedef struct zk_rxq_t {
    pthread_mutex_t mu;
    pthread_cond_t cv;     /* signalled on a push and on zk_rxq_wake */
    unsigned char *ring;
    size_t cap;            /* bytes of the ring */
    size_t max_entry;      /* the largest packet a push accepts */
    size_t head, used;     /* read position; bytes in use (headers included) */
    int count;             /* packets queued */
    size_t peak_used;      /* the most bytes in use so far */
    int64_t pushed, refused;
    int woken;
} zk_rxq_t;

/* Bytes a packet of len takes in the ring (its 4-byte length first). */
#define ZK_RXQ_ENTRY(len) ((size_t)(len) + 4)

/* Allocates a ring of cap bytes for packets of at most max_entry bytes
 * (cap >= ZK_RXQ_ENTRY(max_entry)). 0, or -1 (out of memory, bad sizes). */
int zk_rxq_init(zk_rxq_t *q, size_t cap, size_t max_entry);

/* Frees the ring (no thread may use q any more). */
void zk_rxq_free(zk_rxq_t *q);

/* Appends a copy of the packet. 0; -1 when it does not fit now (the ring
 * is full: counted in refused) or is larger than max_entry (not counted:
 * the caller filters those first). */
int zk_rxq_push(zk_rxq_t *q, const void *data, size_t len);

/* Takes the oldest packet into out (cap >= max_entry bytes), waiting at
 * most timeout_ms for one (0: no wait). Its length, or 0: none came in
 * time, or zk_rxq_wake was called. */
size_t zk_rxq_pop(zk_rxq_t *q, void *out, size_t cap, int timeout_ms);

/* Ends the current (or next) wait of zk_rxq_pop at once: a signal or a
 * stop wants the loop. */
void zk_rxq_wake(zk_rxq_t *q);

/* A consistent copy of the counters and the fill. */
void zk_rxq_stats(zk_rxq_t *q, int *count, size_t *used, size_t *peak, int64_t *pushed, int64_t *refused);

#endif
