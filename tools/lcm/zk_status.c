/* tools/lcm/zk_status.c - `zk status`: the next heartbeat of a running zkd
 * (zednik.status_t on ZK_STATUS, SPEC 6.1), printed for a person; --watch
 * one line per beat. Exit 3 when no heartbeat came within --timeout (a
 * health check for scripts and systemd), 2 on bad options; with --model
 * FILE, 4 when zkd serves another model than FILE (zk__serves). */
#define _GNU_SOURCE
#include "common/cli.h"
#include "common/clock.h"
#include "lcm/lcm_conv.h"
#include "lcm/lcm_url.h"
#include "zk/commands.h"

#include <lcm/lcm.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

typedef struct zk__beat_t {
    int got, bad; /* heartbeats decoded / packets that did not decode */
    zednik_status_t st;
} zk__beat_t;

static void zk__on_status(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    zk__beat_t *b = user;
    if (b->got) return; /* one beat at a time; the next waits for the next call */
    if (zk_lcm_status_decode(rb->data, rb->data_size, &b->st) != 0) {
        b->bad++;
        return;
    }
    b->got = 1;
}

/* Waits up to timeout seconds for one heartbeat; 1 when b->st holds one. */
static int zk__next(lcm_t *lcm, zk__beat_t *b, double timeout)
{
    double end = zk_clock_now() + timeout;
    b->got = 0;
    while (!b->got) {
        double left = end - zk_clock_now();
        if (left <= 0) return 0;
        int ms = (int)(left * 1e3) + 1;
        if (lcm_handle_timeout(lcm, ms) < 0) return 0;
    }
    return 1;
}

static void zk__when(int64_t utime, char *out, size_t cap)
{
    time_t sec = (time_t)(utime / 1000000);
    struct tm tm;
    gmtime_r(&sec, &tm);
    size_t n = strftime(out, cap, "%Y-%m-%dT%H:%M:%S", &tm);
    snprintf(out + n, cap - n, ".%03dZ", (int)(utime % 1000000 / 1000));
}

static void zk__print(const zednik_status_t *s, const char *channel)
{
    char when[48];
    zk__when(s->utime, when, sizeof when);
    printf("zkd heartbeat on %s at %s\n", channel, when);
    printf("  version:      %s\n", s->version);
    printf("  uptime:       %.1f s\n", s->uptime_s);
    printf("  requests:     %lld\n", (long long)s->requests);
    printf("  errors:       %lld\n", (long long)s->errors);
    printf("  undecodable:  %lld\n", (long long)s->undecodable);
    printf("  cached:       %lld\n", (long long)s->cached);
    printf("  dropped:      %lld (requests that found the receive queue full)\n", (long long)s->dropped);
    printf("  last latency: %.3f ms\n", s->last_latency_s * 1e3);
    printf("  p99 latency:  %.3f ms\n", s->p99_latency_s * 1e3);
    printf("  model:        '%s'\n", s->model_name);
    printf("  model hash:   %s\n", s->model_hash);
}

static void zk__line(const zednik_status_t *s)
{
    char when[48];
    zk__when(s->utime, when, sizeof when);
    printf("%s uptime_s=%.1f requests=%lld errors=%lld undecodable=%lld cached=%lld dropped=%lld last_ms=%.3f "
           "p99_ms=%.3f model='%s' hash=%s version=%s\n",
           when, s->uptime_s, (long long)s->requests, (long long)s->errors, (long long)s->undecodable,
           (long long)s->cached, (long long)s->dropped, s->last_latency_s * 1e3, s->p99_latency_s * 1e3, s->model_name,
           s->model_hash, s->version);
    fflush(stdout);
}

/* --model FILE: whether the heartbeat's zkd serves FILE, by the model hash
 * (the heartbeat's model_hash is zkd's "%016llx" of zk_model_hash). 0 when
 * it does (and a line on stdout unless quiet), else 4 with a line on
 * stderr. */
static int zk__serves(const zk_cli_t *c, const zednik_status_t *s, int quiet)
{
    char want[24];
    snprintf(want, sizeof want, "%016llx", (unsigned long long)zk_model_hash(&c->model));
    if (strcmp(s->model_hash, want) == 0) {
        if (!quiet) printf("  serves %s (hash %s)\n", c->model_path, want);
        return 0;
    }
    fprintf(stderr, "zk status: zkd serves another model ('%s' hash %s; %s is '%s' hash %s)\n",
            s->model_name, s->model_hash, c->model_path, c->model.name, want);
    return ZK_EXIT_SIGNOFF;
}

int zk_cmd_status(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "status",
                  .model_help = "check that zkd serves this model file (the same hash; exit 4 if not); "
                                "default: no check"};
    const char *url = NULL, *channel = ZK_CHANNEL_STATUS;
    double timeout = 3.0;
    int watch = 0, count = 0, count_set = 0;
    const zk_opt_t opts[] = {
        ZK_O_STR("--lcm-url", &url, "URL", "the LCM URL; default: LCM's default (LCM_DEFAULT_URL)"),
        ZK_O_STR("--channel", &channel, "C", "the status channel; default " ZK_CHANNEL_STATUS),
        ZK_O_DBL("--timeout", &timeout, "S", "seconds to wait for a heartbeat (each one with --watch); default 3",
                 0.001, 86400),
        ZK_O_FLAG("--watch", &watch, "one line per heartbeat until killed (or --count)"),
        ZK_O_INT("--count", &count, "N", "with --watch: stop after N heartbeats", 1, 1000000, .seen = &count_set),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, NULL,
                 "The next heartbeat of a running zkd (SPEC 6.1, zednik.status_t), for a\n"
                 "person: version, uptime, requests, errors, undecodable packets, cached\n"
                 "replies, dropped requests (zkd's receive queue was full), last and\n"
                 "p99 latency, model name and hash. --watch: one line per heartbeat.\n"
                 "Exit 0, 3 when no heartbeat came within --timeout (a health check), 2 on\n"
                 "bad options or a bad model file. --model FILE: also whether zkd serves\n"
                 "FILE (the same model hash): 0 and \"serves FILE\", or exit 4 with \"zkd\n"
                 "serves another model\" and both hashes on stderr (with --watch: at the\n"
                 "first heartbeat from another model).\n",
                 opts);
    if (c.npos) zk_cli_die(&c, "takes no positional arguments ('%s')", c.pos[0]);
    if (count_set && !watch) zk_cli_die(&c, "--count: only with --watch");
    if (strlen(channel) > 63) zk_cli_die(&c, "--channel: longer than LCM's 63 characters");
    char umsg[600];
    if (zk_lcm_url_option(url, NULL, NULL, umsg, sizeof umsg) != 0) zk_cli_die(&c, "%s", umsg);
    if (c.model_path) zk_cli_model(&c); /* a bad file: exit 2 before waiting */
    lcm_t *lcm = lcm_create(url);
    if (!lcm) zk_cli_die(&c, "cannot open LCM at '%s'", url ? url : "(default)");
    static zk__beat_t b;
    lcm_subscription_t *sub = lcm_subscribe(lcm, channel, zk__on_status, &b);
    if (!sub) zk_cli_die(&c, "cannot subscribe to %s", channel);
    int rc = 0, n = 0;
    for (;;) {
        if (!zk__next(lcm, &b, timeout)) {
            fprintf(stderr, "zk status: no heartbeat on %s within %g s%s\n", channel, timeout,
                    b.bad ? " (packets came that did not decode as zednik.status_t: a zkd of another version?)"
                          : "");
            rc = ZK_EXIT_NOANSWER;
            break;
        }
        if (watch) zk__line(&b.st);
        else zk__print(&b.st, channel);
        if (c.model_path) rc = zk__serves(&c, &b.st, watch);
        zednik_status_t_decode_cleanup(&b.st);
        n++;
        if (rc || !watch || (count_set && n >= count)) break;
    }
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    zk_cli_done(&c);
    return rc;
}
