/* tools/zkd/serve.c - zkd's request handling (serve.h): layout check,
 * decode, convert, optimize with a progress hook (the heartbeat and the
 * watchdog go on and a stop signal ends the run with the best point),
 * encode, publish, cache; the model's reload between requests. */
#define _GNU_SOURCE
#include "zkd/serve.h"
#include "common/clock.h"
#include "common/model_io.h"
#include "common/stats.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void zk_serve_log(const zk_serve_t *s, int level, const char *fmt, ...)
{
    static const char *names[] = {"error", "warn", "info", "debug"};
    if (level > s->level) return;
    FILE *f = s->log ? s->log : stderr;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    struct tm tm;
    gmtime_r(&ts.tv_sec, &tm);
    char when[32];
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
    /* one write per line; the result is not checked on purpose: a reader
     * that went away (EPIPE, SIGPIPE ignored in zkd) must not stop service */
    char line[1024];
    int n = snprintf(line, sizeof line, "%s.%03ldZ zkd %s: ", when, ts.tv_nsec / 1000000, names[level]);
    va_list ap;
    va_start(ap, fmt);
    if (n >= 0 && (size_t)n < sizeof line) n += vsnprintf(line + n, sizeof line - (size_t)n, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    if ((size_t)n > sizeof line - 2) n = (int)sizeof line - 2;
    line[n++] = '\n';
    fwrite(line, 1, (size_t)n, f);
    fflush(f);
    clearerr(f);
}

void zk_serve_defaults(zk_serve_t *s)
{
    memset(s, 0, sizeof *s);
    zk_model_nominal(&s->model);
    s->req_ch = ZK_CHANNEL_REQUEST;
    s->resp_ch = ZK_CHANNEL_RESPONSE;
    s->status_ch = ZK_CHANNEL_STATUS;
    s->level = ZK_LOG_INFO;
    s->cache_n = 16;
}

static zk_serve_slot_t *zk__cached(zk_serve_t *s, int64_t id)
{
    for (int i = 0; i < s->cache_n; i++)
        if (s->cache[i].used && s->cache[i].id == id) return &s->cache[i];
    return NULL;
}

static void zk__remember(zk_serve_t *s, int64_t id, const unsigned char *buf, int len)
{
    if (s->cache_n == 0) return;
    zk_serve_slot_t *c = &s->cache[s->cache_next];
    s->cache_next = (s->cache_next + 1) % s->cache_n;
    c->id = id;
    c->used = 1;
    c->len = len;
    memcpy(c->buf, buf, (size_t)len);
}

static void zk__latency(zk_serve_t *s, double dt)
{
    s->last_lat = dt;
    s->lat[s->lat_n % ZK_SERVE_LAT_WINDOW] = dt;
    s->lat_n++;
}

void zk_serve_status(zk_serve_t *s, zednik_status_t *out)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    out->utime = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
    out->uptime_s = zk_clock_now() - s->t_start;
    out->requests = s->requests;
    out->errors = s->errors;
    out->undecodable = s->undecodable + atomic_load(&s->rx_undecodable);
    out->cached = s->cached;
    out->dropped = atomic_load(&s->rx_dropped);
    out->last_latency_s = s->last_lat;
    size_t n = (size_t)(s->lat_n < ZK_SERVE_LAT_WINDOW ? s->lat_n : ZK_SERVE_LAT_WINDOW);
    memcpy(s->lat_tmp, s->lat, n * sizeof *s->lat_tmp);
    out->p99_latency_s = zk_percentile(s->lat_tmp, n, 99);
    out->model_name = s->model.name;
    out->model_hash = s->hash;
    out->version = (char *)ZK_VERSION;
}

int zk_serve_tick(zk_serve_t *s)
{
    double now = zk_clock_now();
    if (now >= s->next_beat) {
        int64_t quiet = atomic_exchange(&s->rx_unlogged, 0);
        if (quiet)
            zk_serve_log(s, ZK_LOG_WARN, "%lld more packets dropped (undecodable or the queue full), not logged "
                         "one by one; the heartbeat counts them", (long long)quiet);
        zednik_status_t st;
        zk_serve_status(s, &st);
        zednik_status_t_publish(s->lcm, s->status_ch, &st);
        s->beats++;
        s->next_beat += 1.0;
        if (s->next_beat < now) s->next_beat = now + 1.0; /* after a stall: no burst */
    }
    double next = s->next_beat, wd = zk_serve_watchdog(s, now);
    if (wd < next) next = wd;
    return (int)((next - now) * 1e3) + 1;
}

double zk_serve_watchdog(zk_serve_t *s, double now)
{
    if (!s->watchdog || !(s->watchdog_s > 0)) return INFINITY;
    if (now >= s->next_wd) {
        s->watchdog(s->watchdog_ctx);
        s->watchdog_beats++;
        s->next_wd = now + s->watchdog_s;
    }
    return s->next_wd;
}

int zk_serve_reload(zk_serve_t *s, const char *path, char *msg, size_t cap)
{
    char why[ZK_MSG_MAX + 64], warn[1024] = "";
    zk_status st = ZK_OK;
    if (!path) {
        zk_model_nominal(&s->staged);
    } else if (strcmp(path, "-") == 0) {
        snprintf(why, sizeof why, "model -: standard input cannot be read again");
        st = ZK_EINVAL;
    } else {
        st = zk_tool_model_load_warn(path, &s->staged, why, sizeof why, warn, sizeof warn);
    }
    char line[ZK_MSG_MAX + 256];
    if (st) {
        snprintf(line, sizeof line, "model reload failed, still serving '%s' hash %s: %s", s->model.name,
                 s->hash, why);
        zk_serve_log(s, ZK_LOG_ERROR, "%s", line);
        if (msg && cap) snprintf(msg, cap, "%s", line);
        return -1;
    }
    if (warn[0]) zk_serve_log(s, ZK_LOG_WARN, "%s", warn);
    s->model = s->staged;
    snprintf(s->hash, sizeof s->hash, "%016llx", (unsigned long long)zk_model_hash(&s->model));
    /* the cached answers were computed on the old model */
    for (int i = 0; i < s->cache_n; i++) s->cache[i].used = 0;
    s->cache_next = 0;
    s->reloads++;
    s->next_beat = zk_clock_now(); /* the heartbeat shows the new model at once */
    snprintf(line, sizeof line, "model reloaded: '%s' hash %s serves from request %lld (%s)", s->model.name,
             s->hash, (long long)s->requests + 1, path ? path : "no --model: the nominal model");
    zk_serve_log(s, ZK_LOG_INFO, "%s", line);
    if (msg && cap) snprintf(msg, cap, "%s", line);
    return 0;
}

/* After every evaluation: the heartbeat keeps its 1 Hz through long
 * requests, and a stop signal ends the run (the best point is answered). */
static int zk__progress(void *ctx, int feval, const double *t, double loss)
{
    (void)feval;
    (void)t;
    (void)loss;
    zk_serve_t *s = ctx;
    zk_serve_tick(s);
    int sig = s->stop ? *s->stop : 0;
    if (!sig) return 0;
    snprintf(s->stop_msg, sizeof s->stop_msg, "stopped by %s",
             sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "a signal");
    return 1;
}

/* Encodes s->resp as the answer to id, publishes it on reply, remembers it,
 * counts and logs it. */
static void zk__publish(zk_serve_t *s, int64_t id, const char *reply, int n_groups, double t0)
{
    zednik_optimize_response_t out;
    zk_lcm_from_response(&s->resp, id, &out, s->rows);
    int len = zednik_optimize_response_t_encode(s->enc, 0, ZK_LCM_RESPONSE_MAX, &out);
    if (len < 0) { /* cannot happen within ZK_LCM_RESPONSE_MAX; counted if it does */
        s->requests++;
        s->errors++;
        zk_serve_log(s, ZK_LOG_ERROR, "request id=%lld: response did not encode", (long long)id);
        return;
    }
    if (lcm_publish(s->lcm, reply, s->enc, (unsigned)len) != 0)
        zk_serve_log(s, ZK_LOG_ERROR, "request id=%lld: publish on %s failed", (long long)id, reply);
    zk__remember(s, id, s->enc, len);
    s->requests++;
    if (s->resp.status < 0) s->errors++;
    double dt = zk_clock_now() - t0;
    zk__latency(s, dt);
    int bad = s->resp.status < 0;
    zk_serve_log(s, bad ? ZK_LOG_WARN : ZK_LOG_INFO,
                 "request id=%lld groups=%d fevals=%d status=%s ms=%.3f%s%s", (long long)id, n_groups,
                 s->resp.fevals, zk_result_name(s->resp.status), dt * 1e3,
                 bad || s->stop_msg[0] ? " message=" : "", bad || s->stop_msg[0] ? s->resp.message : "");
}

static const char *zk__reply(const zk_serve_t *s, const char *reply)
{
    if (!reply || !reply[0] || strlen(reply) > 63) return s->resp_ch; /* LCM's channel limit */
    return reply;
}

/* Answers a repeated id from the cache; 1 when it did. */
static int zk__repeat(zk_serve_t *s, int64_t id, const char *reply, double t0)
{
    zk_serve_slot_t *c = zk__cached(s, id);
    if (!c) return 0;
    lcm_publish(s->lcm, reply, c->buf, (unsigned)c->len);
    s->requests++;
    s->cached++;
    zk__latency(s, zk_clock_now() - t0);
    zk_serve_log(s, ZK_LOG_INFO, "request id=%lld repeated: cached response", (long long)id);
    return 1;
}

void zk_serve_packet(zk_serve_t *s, const void *data, size_t len)
{
    double t0 = zk_clock_now();
    char msg[ZK_MSG_MAX];
    int64_t id = 0;
    int pre = zk_lcm_request_precheck(data, len, &id, msg, sizeof msg);
    if (pre < 0) {
        s->undecodable++;
        zk_serve_log(s, ZK_LOG_WARN, "undecodable packet (%zu bytes): %s", len, msg);
        return;
    }
    s->stop_msg[0] = '\0';
    if (pre > 0) { /* well formed, refused before the generated decoder */
        const char *reply = zk__reply(s, zk_lcm_request_reply_channel(data));
        if (zk__repeat(s, id, reply, t0)) return;
        zk_response_error(&s->resp, ZK_ESIZE, msg); /* null loss, criteria */
        zk__publish(s, id, reply, 0, t0);
        return;
    }
    /* the generated decoder allocates the arrays and strings of every
     * request (freed below); the precheck keeps it from failing half way */
    zednik_optimize_request_t m;
    if (zednik_optimize_request_t_decode(data, 0, (int)len, &m) < 0) {
        s->undecodable++;
        zk_serve_log(s, ZK_LOG_WARN, "undecodable packet (%zu bytes): decoding failed (id %lld)", len,
                     (long long)id);
        return;
    }
    const char *reply = zk__reply(s, m.reply_channel);
    if (!zk__repeat(s, m.request_id, reply, t0)) {
        zk_status st = zk_lcm_to_request(&m, &s->model, &s->req, msg, sizeof msg);
        if (st) {
            zk_response_error(&s->resp, st, msg);
        } else {
            zk_optimize_hooks_t h = {.progress = zk__progress, .progress_ctx = s,
                                     .stop_message = s->stop_msg};
            zk_optimize_with(&s->model, &s->req, &s->ws, &h, &s->resp);
        }
        zk__publish(s, m.request_id, reply, m.n_groups, t0);
    }
    zednik_optimize_request_t_decode_cleanup(&m);
}

static void zk__on_request(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    (void)channel;
    zk_serve_admit(user, rb->data, rb->data_size);
}

/* The receive side logs at most 10 lines a second: a flood must not
 * flood the journal too (the rest are counted, and the heartbeat's tick
 * says how many went unlogged). */
static int zk__rx_may_log(zk_serve_t *s)
{
    double now = zk_clock_now();
    if (now - s->rx_log_t >= 1.0) {
        s->rx_log_t = now;
        s->rx_log_n = 0;
    }
    if (s->rx_log_n < 10) {
        s->rx_log_n++;
        return 1;
    }
    atomic_fetch_add(&s->rx_unlogged, 1);
    return 0;
}

void zk_serve_admit(zk_serve_t *s, const void *data, size_t len)
{
    char msg[ZK_MSG_MAX];
    int64_t id = 0;
    /* the precheck refuses anything longer than the largest request first,
     * before a byte of it is copied */
    if (zk_lcm_request_precheck(data, len, &id, msg, sizeof msg) < 0) {
        atomic_fetch_add(&s->rx_undecodable, 1);
        if (zk__rx_may_log(s)) zk_serve_log(s, ZK_LOG_WARN, "undecodable packet (%zu bytes): %s", len, msg);
        return;
    }
    if (zk_rxq_push(&s->q, data, len) == 0) return;
    atomic_fetch_add(&s->rx_dropped, 1);
    if (zk__rx_may_log(s)) {
        int n;
        size_t used;
        zk_rxq_stats(&s->q, &n, &used, NULL, NULL, NULL);
        zk_serve_log(s, ZK_LOG_WARN,
                     "request id=%lld dropped unanswered (%zu bytes): the receive queue is full (%d requests, "
                     "%zu of %zu bytes); the client's retry is answered once there is room",
                     (long long)id, len, n, used, s->q.cap);
    }
}

int zk_serve_next(zk_serve_t *s, int timeout_ms)
{
    size_t n = zk_rxq_pop(&s->q, s->pkt, ZK_LCM_REQUEST_MAX, timeout_ms);
    if (n == 0) return 0;
    zk_serve_packet(s, s->pkt, n);
    return 1;
}

int zk_serve_drain(zk_serve_t *s)
{
    int k = 0;
    while (zk_serve_next(s, 0)) k++;
    return k;
}

int zk_serve_alloc(zk_serve_t *s)
{
    snprintf(s->hash, sizeof s->hash, "%016llx", (unsigned long long)zk_model_hash(&s->model));
    s->enc = malloc(ZK_LCM_RESPONSE_MAX);
    s->pkt = malloc(ZK_LCM_REQUEST_MAX);
    s->cache = calloc((size_t)(s->cache_n ? s->cache_n : 1), sizeof *s->cache);
    if (!s->enc || !s->pkt || !s->cache) return -1;
    for (int i = 0; i < s->cache_n; i++)
        if (!(s->cache[i].buf = malloc(ZK_LCM_RESPONSE_MAX))) return -1;
    if (zk_rxq_init(&s->q, ZK_SERVE_QUEUE_BYTES, ZK_LCM_REQUEST_MAX) != 0) return -1;
    s->t_start = s->next_beat = s->next_wd = zk_clock_now();
    return 0;
}

int zk_serve_subscribe(zk_serve_t *s, lcm_t *lcm)
{
    s->sub = lcm_subscribe(lcm, s->req_ch, zk__on_request, s);
    if (!s->sub) return -1;
    s->lcm = lcm;
    lcm_subscription_set_queue_capacity(s->sub, ZK_SERVE_LCM_QUEUE);
    s->next_beat = zk_clock_now(); /* the first heartbeat at once */
    zk_serve_tick(s);
    return 0;
}

int zk_serve_start(zk_serve_t *s, lcm_t *lcm)
{
    if (zk_serve_alloc(s) != 0) return -1;
    return zk_serve_subscribe(s, lcm);
}

void zk_serve_end(zk_serve_t *s)
{
    if (s->sub) lcm_unsubscribe(s->lcm, s->sub);
    s->sub = NULL;
    zk_rxq_free(&s->q);
    free(s->pkt);
    s->pkt = NULL;
    if (s->cache)
        for (int i = 0; i < s->cache_n; i++) free(s->cache[i].buf);
    free(s->cache);
    free(s->enc);
    s->cache = NULL;
    s->enc = NULL;
}
