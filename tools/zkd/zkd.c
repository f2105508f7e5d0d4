/* tools/zkd/zkd.c - the zednik daemon (SPEC 7): options, the model, LCM,
 * the signals, systemd's notifications (readiness, watchdog, reload, stop;
 * sd_notify is a no-op without NOTIFY_SOCKET) and the receive loop, where
 * SIGHUP reloads the model between requests; the handling of a request (answer
 * every decodable one exactly once, errors included; count undecodable
 * packets; cache for repeated request_ids; the 1 Hz heartbeat, kept during
 * long requests) is tools/zkd/serve.c. SIGTERM/SIGINT stop a running
 * optimization at its next evaluation (answered with the best point so
 * far), then exit 0: a stop never waits for a long time limit. */
#define _GNU_SOURCE
#include "zkd/serve.h"
#include "common/model_io.h"
#include "common/opt.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <systemd/sd-daemon.h>
#include <time.h>

static volatile sig_atomic_t zkd_stop, zkd_hup;

static void zkd_on_signal(int sig)
{
    if (sig == SIGHUP) zkd_hup = 1;
    else zkd_stop = sig;
}

static const char zkd_about[] =
    "Serves zednik optimize requests over LCM (SPEC 6.1, 7). Defaults: the\n"
    "LCM default URL (LCM_DEFAULT_URL), the nominal model, channels\n"
    "ZK_OPTIMIZE_REQUEST / ZK_OPTIMIZE_RESPONSE / ZK_STATUS, a cache of the\n"
    "last 16 responses for repeated request_ids, log level info. A bad model\n"
    "file or option: one line on stderr, exit 2. SIGTERM/SIGINT: a running\n"
    "optimization stops at its next evaluation and is answered with the best\n"
    "point so far (status budget, \"stopped by SIGTERM\"), then exit 0.\n"
    "SIGHUP: reloads --model (or the nominal model) between requests; a bad\n"
    "file keeps the old model in service (logged). SIGPIPE: ignored (a closed\n"
    "log pipe does not stop service). Under systemd (NOTIFY_SOCKET set):\n"
    "READY=1 once subscribed, WATCHDOG=1 every WatchdogSec/2 (also during a\n"
    "long request), RELOADING=1 around a reload, STOPPING=1 on a stop.\n";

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

static void zkd_watchdog(void *ctx)
{
    (void)ctx;
    sd_notify(0, "WATCHDOG=1");
}

static void zkd_ready(const zk_serve_t *d)
{
    sd_notifyf(0, "READY=1\nSTATUS=serving %s, model '%s' hash %s", d->req_ch, d->model.name, d->hash);
}

/* SIGHUP: between requests (the one being served, if any, has finished on
 * the old model); systemd sees RELOADING=1 .. READY=1 around it. */
static void zkd_reload(zk_serve_t *d, const char *path)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    sd_notifyf(0, "RELOADING=1\nMONOTONIC_USEC=%llu",
               (unsigned long long)ts.tv_sec * 1000000ull + (unsigned long long)ts.tv_nsec / 1000);
    zk_serve_log(d, ZK_LOG_INFO, "SIGHUP: reloading %s", path ? path : "the nominal model (no --model)");
    zk_serve_reload(d, path, NULL, 0);
    zkd_ready(d);
}

int main(int argc, char **argv)
{
    static zk_serve_t d; /* about 240 KB: the workspace, request, response */
    const char *url = NULL, *model_path = NULL;
    zk_serve_defaults(&d);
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
        char msg[512], warn[1024];
        if (zk_tool_model_load_warn(model_path, &d.model, msg, sizeof msg, warn, sizeof warn))
            zkd_die("%s", msg);
        if (warn[0]) zk_serve_log(&d, ZK_LOG_WARN, "%s", warn);
    } else {
        zk_model_nominal(&d.model);
    }
    /* a log reader that goes away must not kill the daemon: writes fail
     * with EPIPE instead, and serving goes on */
    signal(SIGPIPE, SIG_IGN);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = zkd_on_signal;
    /* a signal during a log write or the answer's publish must not fail
     * them with EINTR; select() is never restarted, so the loop still
     * notices a stop within its 200 ms wait */
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    d.stop = &zkd_stop;
    lcm_t *lcm = lcm_create(url);
    if (!lcm) zkd_die("cannot open LCM at '%s'", url ? url : "(default)");
    if (zk_serve_start(&d, lcm) != 0) zkd_die("%s", "out of memory");
    zk_serve_log(&d, ZK_LOG_INFO, "serving %s on %s (model '%s' %s)", d.req_ch,
                 url ? url : "the default LCM URL", d.model.name, d.hash);
    /* the watchdog beats at half systemd's WatchdogSec, from the loop and
     * from a long request's progress hook (zk_serve_tick) */
    uint64_t wd_usec = 0;
    if (getenv("NOTIFY_SOCKET") && sd_watchdog_enabled(0, &wd_usec) > 0 && wd_usec > 0) {
        d.watchdog = zkd_watchdog;
        d.watchdog_s = (double)wd_usec / 2e6;
        zk_serve_log(&d, ZK_LOG_INFO, "systemd watchdog: WATCHDOG=1 every %.3f s", d.watchdog_s);
    }
    zkd_ready(&d);
    int rc = 0;
    while (!zkd_stop) {
        if (zkd_hup) {
            zkd_hup = 0;
            zkd_reload(&d, model_path);
        }
        int ms = zk_serve_tick(&d);
        if (ms > 200) ms = 200;
        if (lcm_handle_timeout(lcm, ms) < 0 && errno != EINTR && !zkd_stop) {
            zk_serve_log(&d, ZK_LOG_ERROR, "LCM receive failed");
            rc = 1;
            break;
        }
    }
    sd_notify(0, "STOPPING=1");
    zk_serve_log(&d, ZK_LOG_INFO, "stopping (%s): %lld requests, %lld errors, %lld undecodable, %lld cached",
                 zkd_stop == SIGINT ? "SIGINT" : zkd_stop == SIGTERM ? "SIGTERM" : "receive failed",
                 (long long)d.requests, (long long)d.errors, (long long)d.undecodable,
                 (long long)d.cached);
    zk_serve_end(&d);
    lcm_destroy(lcm);
    return rc;
}
