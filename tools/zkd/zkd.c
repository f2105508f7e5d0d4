/* tools/zkd/zkd.c - the zednik daemon (SPEC 7): serves optimize requests over
 * LCM one at a time in arrival order, answers every decodable request
 * exactly once (errors included), counts and logs undecodable packets,
 * answers repeated request_ids from a cache, publishes a 1 Hz heartbeat,
 * and on SIGINT/SIGTERM finishes the current request before exiting 0.
 * Every buffer is allocated once at start. */
#define _GNU_SOURCE
#include "lcm/lcm_conv.h"
#include "common/model_io.h"
#include "common/opt.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define ZKD_LAT_WINDOW 1024

enum { ZKD_ERROR, ZKD_WARN, ZKD_INFO, ZKD_DEBUG };

typedef struct zkd_slot_t {
    int64_t id;
    int used;
    int len;
    unsigned char *buf;
} zkd_slot_t;

typedef struct zkd_t {
    lcm_t *lcm;
    zk_model_t model;
    char hash[17];
    const char *req_ch, *resp_ch, *status_ch;
    int level;
    zk_request_t req;
    zk_workspace_t ws;
    zk_response_t resp;
    double *rows[ZK_MAX_PATH];
    unsigned char *enc;
    int cache_n, cache_next;
    zkd_slot_t *cache;
    int64_t requests, errors, undecodable, cached;
    double lat[ZKD_LAT_WINDOW];
    long lat_n;
    double last_lat;
    double t_start;
} zkd_t;

static volatile sig_atomic_t zkd_stop;

static void zkd_on_signal(int sig)
{
    (void)sig;
    zkd_stop = 1;
}

static double zkd_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void zkd_log(const zkd_t *d, int level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void zkd_log(const zkd_t *d, int level, const char *fmt, ...)
{
    static const char *names[] = {"error", "warn", "info", "debug"};
    if (level > d->level) return;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    struct tm tm;
    gmtime_r(&ts.tv_sec, &tm);
    char when[32];
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
    fprintf(stderr, "%s.%03ldZ zkd %s: ", when, ts.tv_nsec / 1000000, names[level]);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static zkd_slot_t *zkd_cached(zkd_t *d, int64_t id)
{
    for (int i = 0; i < d->cache_n; i++)
        if (d->cache[i].used && d->cache[i].id == id) return &d->cache[i];
    return NULL;
}

static void zkd_remember(zkd_t *d, int64_t id, const unsigned char *buf, int len)
{
    if (d->cache_n == 0) return;
    zkd_slot_t *s = &d->cache[d->cache_next];
    d->cache_next = (d->cache_next + 1) % d->cache_n;
    s->id = id;
    s->used = 1;
    s->len = len;
    memcpy(s->buf, buf, (size_t)len);
}

static void zkd_latency(zkd_t *d, double s)
{
    d->last_lat = s;
    d->lat[d->lat_n % ZKD_LAT_WINDOW] = s;
    d->lat_n++;
}

static int zkd_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double zkd_p99(const zkd_t *d)
{
    long n = d->lat_n < ZKD_LAT_WINDOW ? d->lat_n : ZKD_LAT_WINDOW;
    if (n == 0) return 0;
    static double tmp[ZKD_LAT_WINDOW];
    memcpy(tmp, d->lat, (size_t)n * sizeof *tmp);
    qsort(tmp, (size_t)n, sizeof *tmp, zkd_cmp);
    long k = (long)ceil(0.99 * (double)n) - 1;
    return tmp[k < 0 ? 0 : k];
}

/* Answers one decoded request: optimize, encode into d->enc, publish,
 * remember. */
static void zkd_answer(zkd_t *d, const zednik_optimize_request_t *m, const char *reply,
                       double t0)
{
    char msg[ZK_MSG_MAX];
    zk_status st = zk_lcm_to_request(m, &d->model, &d->req, msg, sizeof msg);
    if (st) {
        memset(&d->resp, 0, sizeof d->resp);
        d->resp.status = st;
        snprintf(d->resp.message, sizeof d->resp.message, "%s", msg);
    } else {
        zk_optimize(&d->model, &d->req, &d->ws, &d->resp);
    }
    zednik_optimize_response_t out;
    zk_lcm_from_response(&d->resp, m->request_id, &out, d->rows);
    int len = zednik_optimize_response_t_encode(d->enc, 0, ZK_LCM_RESPONSE_MAX, &out);
    if (len < 0) {
        zkd_log(d, ZKD_ERROR, "request id=%lld: response did not encode", (long long)m->request_id);
        return;
    }
    if (lcm_publish(d->lcm, reply, d->enc, (unsigned)len) != 0)
        zkd_log(d, ZKD_ERROR, "request id=%lld: publish on %s failed", (long long)m->request_id, reply);
    zkd_remember(d, m->request_id, d->enc, len);
    d->requests++;
    if (d->resp.status < 0) d->errors++;
    double dt = zkd_now() - t0;
    zkd_latency(d, dt);
    zkd_log(d, d->resp.status < 0 ? ZKD_WARN : ZKD_INFO,
            "request id=%lld groups=%d fevals=%d status=%s ms=%.3f%s%s",
            (long long)m->request_id, m->n_groups, d->resp.fevals,
            zk_result_name(d->resp.status), dt * 1e3, d->resp.status < 0 ? " message=" : "",
            d->resp.status < 0 ? d->resp.message : "");
}

static void zkd_on_request(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    (void)channel;
    zkd_t *d = user;
    double t0 = zkd_now();
    char msg[160];
    int64_t id = 0;
    if (zk_lcm_request_precheck(rb->data, rb->data_size, &id, msg, sizeof msg) != 0) {
        d->undecodable++;
        zkd_log(d, ZKD_WARN, "undecodable packet (%u bytes): %s", rb->data_size, msg);
        return;
    }
    zednik_optimize_request_t m;
    if (zednik_optimize_request_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
        d->undecodable++;
        zkd_log(d, ZKD_WARN, "undecodable packet (%u bytes): decoding failed (id %lld)",
                rb->data_size, (long long)id);
        return;
    }
    const char *reply = m.reply_channel && m.reply_channel[0] ? m.reply_channel : d->resp_ch;
    if (strlen(reply) > 63) reply = d->resp_ch; /* LCM's channel limit */
    zkd_slot_t *s = zkd_cached(d, m.request_id);
    if (s) {
        lcm_publish(d->lcm, reply, s->buf, (unsigned)s->len);
        d->requests++;
        d->cached++;
        zkd_latency(d, zkd_now() - t0);
        zkd_log(d, ZKD_INFO, "request id=%lld repeated: cached response", (long long)m.request_id);
    } else {
        zkd_answer(d, &m, reply, t0);
    }
    zednik_optimize_request_t_decode_cleanup(&m);
}

static void zkd_heartbeat(zkd_t *d)
{
    zednik_status_t s;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    s.utime = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
    s.uptime_s = zkd_now() - d->t_start;
    s.requests = d->requests;
    s.errors = d->errors;
    s.undecodable = d->undecodable;
    s.cached = d->cached;
    s.last_latency_s = d->last_lat;
    s.p99_latency_s = zkd_p99(d);
    s.model_name = d->model.name;
    s.model_hash = d->hash;
    zednik_status_t_publish(d->lcm, d->status_ch, &s);
}

static const char zkd_about[] =
    "Serves zednik optimize requests over LCM (SPEC 6.1, 7). Defaults: the\n"
    "LCM default URL (LCM_DEFAULT_URL), the nominal model, channels\n"
    "ZK_OPTIMIZE_REQUEST / ZK_OPTIMIZE_RESPONSE / ZK_STATUS, a cache of the\n"
    "last 16 responses for repeated request_ids, log level info. A bad model\n"
    "file or option: one line on stderr, exit 2. SIGINT/SIGTERM: the current\n"
    "request is answered, then exit 0.\n";

static void zkd_die(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));
static void zkd_die(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "zkd: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(2);
}

int main(int argc, char **argv)
{
    static zkd_t d;
    const char *url = NULL, *model_path = NULL;
    d.req_ch = ZK_CHANNEL_REQUEST;
    d.resp_ch = ZK_CHANNEL_RESPONSE;
    d.status_ch = ZK_CHANNEL_STATUS;
    d.level = ZKD_INFO;
    d.cache_n = 16;
    const char *level = NULL;
    const zk_opt_t opts[] = {
        ZK_O_STR("--lcm-url", &url, "URL", "the LCM URL; default: LCM's default"),
        ZK_O_STR("--model", &model_path, "FILE", "the model file (SPEC 1.3; - for stdin); default: the nominal model"),
        ZK_O_STR("--request-channel", &d.req_ch, "C", "default " ZK_CHANNEL_REQUEST),
        ZK_O_STR("--response-channel", &d.resp_ch, "C", "default " ZK_CHANNEL_RESPONSE " (or the request's reply_channel)"),
        ZK_O_STR("--status-channel", &d.status_ch, "C", "the 1 Hz heartbeat; default " ZK_CHANNEL_STATUS),
        ZK_O_INT("--cache", &d.cache_n, "N", "responses kept for repeated request_ids; default 16", 0, 1024),
        ZK_O_STR("--log-level", &level, "error|warn|info|debug", "default info"),
        ZK_O_END};
    const zk_prog_t prog = {"zkd", NULL, zkd_about, opts, NULL};
    char **pos = calloc((size_t)argc, sizeof *pos);
    int npos = 0;
    if (!pos) zkd_die("%s", "out of memory");
    zk_opt_parse(&prog, argc - 1, argv + 1, pos, &npos);
    if (npos) zkd_die("takes no positional arguments ('%s'; see zkd --help)", pos[0]);
    free(pos);
    if (level) {
        static const char *lv[] = {"error", "warn", "info", "debug"};
        int k = -1;
        for (int j = 0; j < 4; j++) if (strcmp(level, lv[j]) == 0) k = j;
        if (k < 0) zkd_die("--log-level: '%s' is not error, warn, info or debug", level);
        d.level = k;
    }
    if (model_path) {
        char msg[512];
        if (zk_tool_model_load(model_path, &d.model, msg, sizeof msg) != ZK_OK) zkd_die("%s", msg);
    } else {
        zk_model_nominal(&d.model);
    }
    snprintf(d.hash, sizeof d.hash, "%016llx", (unsigned long long)zk_model_hash(&d.model));
    d.enc = malloc(ZK_LCM_RESPONSE_MAX);
    d.cache = calloc((size_t)(d.cache_n ? d.cache_n : 1), sizeof *d.cache);
    if (!d.enc || !d.cache) zkd_die("%s", "out of memory");
    for (int i = 0; i < d.cache_n; i++)
        if (!(d.cache[i].buf = malloc(ZK_LCM_RESPONSE_MAX))) zkd_die("%s", "out of memory");
    d.lcm = lcm_create(url);
    if (!d.lcm) zkd_die("cannot open LCM at '%s'", url ? url : "(default)");
    lcm_subscription_t *sub = lcm_subscribe(d.lcm, d.req_ch, zkd_on_request, &d);
    lcm_subscription_set_queue_capacity(sub, 1000);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = zkd_on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    d.t_start = zkd_now();
    zkd_log(&d, ZKD_INFO, "serving %s on %s (model '%s' %s)", d.req_ch, url ? url : "the default LCM URL",
            d.model.name, d.hash);
    double next_beat = d.t_start;
    while (!zkd_stop) {
        double now = zkd_now();
        if (now >= next_beat) {
            zkd_heartbeat(&d);
            next_beat += 1.0;
            if (next_beat < now) next_beat = now + 1.0;
        }
        int ms = (int)((next_beat - now) * 1e3) + 1;
        if (ms > 200) ms = 200;
        if (lcm_handle_timeout(d.lcm, ms) < 0 && errno != EINTR && !zkd_stop) {
            zkd_log(&d, ZKD_ERROR, "LCM receive failed");
            break;
        }
    }
    zkd_log(&d, ZKD_INFO, "stopping: %lld requests, %lld errors, %lld undecodable, %lld cached",
            (long long)d.requests, (long long)d.errors, (long long)d.undecodable, (long long)d.cached);
    lcm_unsubscribe(d.lcm, sub);
    lcm_destroy(d.lcm);
    for (int i = 0; i < d.cache_n; i++) free(d.cache[i].buf);
    free(d.cache);
    free(d.enc);
    return 0;
}
