/* tools/zkd/serve.h - zkd's request handling without its main(): the
 * receive side (LCM's handler: too long or undecodable packets dropped and
 * counted, the rest queued in the bounded receive queue, tools/zkd/rxq.h),
 * the serving side (one queued packet in: layout check, decode, convert,
 * optimize; one response out: encode, publish, remember for repeated
 * request_ids), the counters and the 1 Hz heartbeat, the model's reload
 * between requests, the watchdog's beat (SPEC 6.1, 7). Tests drive it
 * in-process over memq:// (lcm_handle, then zk_serve_drain).
 * Buffers are allocated at zk_serve_start; LCM's generated decoder still
 * allocates per request (and frees at the end of it). Two threads: the
 * receive side (lcm_handle and its handler; the rx_ counters, atomics) and
 * the serving side (everything else); they share only the queue. */
#ifndef ZK_TOOLS_ZKD_SERVE_H
#define ZK_TOOLS_ZKD_SERVE_H

#include <lcm/lcm.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include "lcm/lcm_conv.h"
#include "zkd/rxq.h"

#define ZK_SERVE_LAT_WINDOW 1024 /* requests behind the heartbeat's p99 */
/* The receive queue: 1 MiB holds 49 requests of the largest size
 * (ZK_LCM_REQUEST_MAX) or about 330 of the section-8 wall's; a decodable
 * request that finds it full is dropped and counted (SPEC 7). */
#define ZK_SERVE_QUEUE_BYTES (1u << 20)
/* Messages LCM may hold for the receive thread (the subscription's queue
 * capacity; LCM keeps one more): enough for a client's burst (LCM's
 * notification and dispatch cost more per packet than a publish), while
 * the thread takes each message at once, a too long one by its length
 * alone, so it matters only when the thread is starved of CPU; each held
 * message costs its size (SPEC 7's memory bound). */
#define ZK_SERVE_LCM_QUEUE 256

enum { ZK_LOG_ERROR, ZK_LOG_WARN, ZK_LOG_INFO, ZK_LOG_DEBUG };

typedef struct zk_serve_slot_t {
    int64_t id;
    int used;
    int len;
    unsigned char *buf;
} zk_serve_slot_t;

typedef struct zk_serve_t {
    /* set by the caller before zk_serve_start (zk_serve_defaults first) */
    zk_model_t model;
    const char *req_ch, *resp_ch, *status_ch;
    int level;                    /* ZK_LOG_*: lines up to it are written */
    FILE *log;                    /* NULL: stderr */
    int cache_n;                  /* responses kept for repeated ids, 0 .. 1024 */
    volatile sig_atomic_t *stop;  /* a signal number: stop the optimization now */
    /* systemd's watchdog (zkd.c: sd_notify WATCHDOG=1; NULL: none): called
     * by zk_serve_tick every watchdog_s seconds, from the loop and from a
     * long request's progress hook alike */
    void (*watchdog)(void *ctx);
    void *watchdog_ctx;
    double watchdog_s;
    /* the counters of the heartbeat */
    int64_t requests, errors, undecodable, cached;
    int64_t beats;                /* heartbeats published */
    int64_t watchdog_beats;       /* watchdog calls */
    int64_t reloads;              /* successful model reloads */
    /* the receive side's counters (its thread writes them) */
    _Atomic int64_t rx_undecodable; /* too long, or failed the layout check */
    _Atomic int64_t rx_dropped;     /* decodable, but the queue was full */
    _Atomic int64_t rx_unlogged;    /* of those, not logged one by one */
    double rx_log_t;                /* the receive side's log budget: its second, */
    int rx_log_n;                   /* lines in it */
    double last_lat;
    /* internal */
    lcm_t *lcm;
    lcm_subscription_t *sub;
    char hash[17];
    char stop_msg[48];
    zk_request_t req;
    zk_workspace_t ws;
    zk_response_t resp;
    double *rows[ZK_MAX_PATH];
    unsigned char *enc;
    int cache_next;
    zk_serve_slot_t *cache;
    double lat[ZK_SERVE_LAT_WINDOW], lat_tmp[ZK_SERVE_LAT_WINDOW];
    long lat_n;
    double t_start, next_beat, next_wd;
    zk_model_t staged;            /* a reload's new model, parsed before the swap */
    zk_rxq_t q;                   /* receive thread -> serving loop */
    unsigned char *pkt;           /* the packet being served (ZK_LCM_REQUEST_MAX) */
} zk_serve_t;

/* The defaults: the nominal model, channels ZK_OPTIMIZE_REQUEST /
 * ZK_OPTIMIZE_RESPONSE / ZK_STATUS, level info, 16 cached responses. */
void zk_serve_defaults(zk_serve_t *s);

/* Allocates the buffers and the receive queue. 0, or -1 (out of memory). */
int zk_serve_alloc(zk_serve_t *s);

/* Subscribes to req_ch on lcm (the handler is zk_serve_admit) and
 * publishes the first heartbeat; s must be allocated. 0, or -1: the
 * subscription failed (LCM could not join the group: no route yet); then
 * nothing is kept and it may be called again, with another lcm. */
int zk_serve_subscribe(zk_serve_t *s, lcm_t *lcm);

/* zk_serve_alloc, then zk_serve_subscribe. */
int zk_serve_start(zk_serve_t *s, lcm_t *lcm);

/* The receive side, called by LCM's handler on the receive thread for each
 * message on the request channel: a packet longer than ZK_LCM_REQUEST_MAX
 * or failing the layout check is counted (rx_undecodable) and logged, never
 * kept; a decodable one is copied into the queue, or, when the queue is
 * full, counted (rx_dropped) and logged with its request_id. */
void zk_serve_admit(zk_serve_t *s, const void *data, size_t len);

/* The serving side: takes the oldest queued packet, waiting at most
 * timeout_ms, and serves it (zk_serve_packet). 1 when it served one, 0 when
 * none came (or zk_rxq_wake(&s->q) was called). */
int zk_serve_next(zk_serve_t *s, int timeout_ms);

/* Serves every queued packet without waiting; how many. */
int zk_serve_drain(zk_serve_t *s);

/* One packet from the request channel (public for tests): answered
 * exactly once when it decodes, else counted and logged. */
void zk_serve_packet(zk_serve_t *s, const void *data, size_t len);

/* Reloads the model from path (NULL: the nominal model) between requests:
 * the file is read, parsed and validated into a staging copy first. On
 * success the model, its hash (the heartbeat's) and nothing else swap, the
 * response cache is cleared (its answers were the old model's), counters
 * stay, the next zk_serve_tick publishes a heartbeat, and one line is logged: "model reloaded: 'NAME' hash H serves from
 * request N (FILE)", N the next answered request. On failure the old model
 * stays in service and the reason (naming the file) is logged. 0 or -1;
 * msg (may be NULL) gets the same line. */
int zk_serve_reload(zk_serve_t *s, const char *path, char *msg, size_t cap);

/* Publishes the heartbeat when one is due and calls the watchdog when its
 * beat is due (also called between a long request's evaluations); returns
 * the milliseconds until the next of them. */
int zk_serve_tick(zk_serve_t *s);

/* Calls the watchdog when its beat is due at now (zk_clock_now()); the
 * time of the next beat, INFINITY without a watchdog. zk_serve_tick uses
 * it, and zkd while it waits for the network (no heartbeat yet). */
double zk_serve_watchdog(zk_serve_t *s, double now);

/* The heartbeat as it would be published now; the strings point into s. */
void zk_serve_status(zk_serve_t *s, zednik_status_t *out);

/* One log line "<UTC time> zkd <level>: ..." when level <= s->level. A
 * failing write (a closed log pipe) is ignored: service goes on. */
void zk_serve_log(const zk_serve_t *s, int level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Unsubscribes and frees what zk_serve_start allocated (not the lcm). */
void zk_serve_end(zk_serve_t *s);

#endif
