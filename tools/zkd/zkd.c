/* tools/zkd/zkd.c - the zednik daemon (SPEC 7): options, the model, LCM
 * (opened and subscribed with a capped backoff until the network is
 * there), the signals, systemd's notifications (readiness, watchdog,
 * reload, stop, the start timeout's extension while waiting; sd_notify is
 * a no-op without NOTIFY_SOCKET), the receive thread (lcm_handle: each
 * packet into the bounded queue at once) and the serving loop, where
 * SIGHUP reloads the model between requests; the handling of a request
 * (answer every queued decodable one exactly once, errors included; count
 * undecodable and dropped packets; cache for repeated request_ids; the 1 Hz
 * heartbeat, kept during long requests) is tools/zkd/serve.c. SIGTERM/SIGINT
 * stop a running optimization at its next evaluation (answered with the
 * best point so far), then exit 0: a stop never waits for a long time
 * limit. */
#define _GNU_SOURCE
#include "zkd/serve.h"
#include "common/model_io.h"
#include "common/clock.h"
#include "common/opt.h"
#include "lcm/lcm_url.h"

#include <errno.h>
#include <fcntl.h>
#include <lcm/lcm.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <systemd/sd-daemon.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t zkd_stop, zkd_hup;

static void zkd_on_signal(int sig)
{
    if (sig == SIGHUP) zkd_hup = 1;
    else zkd_stop = sig;
}

static const char zkd_about[] =
    "Serves zednik optimize requests over LCM (SPEC 6.1, 7). Defaults: the\n"
    "LCM URL from LCM_DEFAULT_URL, else " ZK_LCM_DEFAULT_URL ", the nominal model, channels\n"
    "ZK_OPTIMIZE_REQUEST / ZK_OPTIMIZE_RESPONSE / ZK_STATUS, a cache of the\n"
    "last 16 responses for repeated request_ids, log level info. A bad model\n"
    "file or option (a malformed URL among them): one line on stderr, exit 2.\n"
    "A network that is not there yet (no multicast route): LCM is opened again\n"
    "after 0.5 s, doubling to 30 s, until it is (one log line per try).\n"
    "Requests wait in a receive queue of 1 MiB; one that finds it full is\n"
    "dropped and counted (the heartbeat's dropped). SIGTERM/SIGINT: a running\n"
    "optimization stops at its next evaluation and is answered with the best\n"
    "point so far (status budget, \"stopped by SIGTERM\"), then exit 0.\n"
    "SIGHUP: reloads --model (or the nominal model) between requests; a bad\n"
    "file keeps the old model in service (logged). SIGPIPE: ignored (a closed\n"
    "log pipe does not stop service). Under systemd (NOTIFY_SOCKET set):\n"
    "READY=1 once subscribed, EXTEND_TIMEOUT_USEC while waiting for the\n"
    "network, WATCHDOG=1 every WatchdogSec/2 (also during a long request and\n"
    "the wait), RELOADING=1 around a reload, STOPPING=1 on a stop.\n";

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

/* The receive thread: takes every packet from LCM as it comes (the
 * handler, zk_serve_admit, keeps it in the bounded queue or drops it), so
 * LCM's own queue stays near empty while a long request is served. */
typedef struct zkd_rx_t {
    lcm_t *lcm;
    zk_serve_t *d;
    atomic_int quit, failed;
    int err;
} zkd_rx_t;

static void *zkd_rx_main(void *arg)
{
    zkd_rx_t *r = arg;
    while (!atomic_load(&r->quit)) {
        if (lcm_handle_timeout(r->lcm, 100) < 0 && errno != EINTR) {
            r->err = errno;
            atomic_store(&r->failed, 1);
            zk_rxq_wake(&r->d->q);
            break;
        }
    }
    return NULL;
}

/* Starts it with every signal blocked: they go to the serving thread,
 * whose flags the optimizer's progress hook and the loop read. */
static int zkd_rx_start(zkd_rx_t *r, pthread_t *th)
{
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    int rc = pthread_create(th, NULL, zkd_rx_main, r);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return rc;
}

/* Sleeps up to secs, beating the watchdog, until a stop signal. */
static void zkd_wait(zk_serve_t *d, double secs)
{
    double end = zk_clock_now() + secs;
    while (!zkd_stop) {
        double left = end - zk_clock_now();
        if (left <= 0) break;
        zk_serve_watchdog(d, zk_clock_now());
        struct timespec ts = {0, (long)((left < 0.1 ? left : 0.1) * 1e9)};
        nanosleep(&ts, NULL);
    }
}

/* LCM prints a dozen lines of routing advice on stderr each time it cannot
 * open udpm: kept for the first try, sent to /dev/null for the others, so
 * the journal gets one line per try (ours). -1: nothing to restore. */
static int zkd_mute_stderr(void)
{
    fflush(stderr);
    int saved = dup(2), nul = open("/dev/null", O_WRONLY);
    if (saved < 0 || nul < 0 || dup2(nul, 2) < 0) {
        if (saved >= 0) close(saved);
        saved = -1;
    }
    if (nul >= 0) close(nul);
    return saved;
}

static void zkd_unmute_stderr(int saved)
{
    if (saved < 0) return;
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
}

/* Opens LCM at url and subscribes, again and again with a capped backoff
 * (0.5 s doubling to 30 s) while the network is not there: at boot the
 * cell interface's multicast route may come after zkd. Each try logs one
 * line and extends systemd's start timeout past the next one. NULL only
 * on a stop signal; a URL whose failure is final (file://, memq://) is a
 * bad option: exit 2. */
static lcm_t *zkd_open(zk_serve_t *d, const char *url)
{
    double delay = 0.5;
    for (long tries = 1; !zkd_stop; tries++) {
        int muted = tries > 1 ? zkd_mute_stderr() : -1;
        lcm_t *lcm = lcm_create(url);
        const char *what = "cannot open LCM";
        int subscribed = lcm && zk_serve_subscribe(d, lcm) == 0;
        zkd_unmute_stderr(muted);
        if (subscribed) {
            if (tries > 1) zk_serve_log(d, ZK_LOG_INFO, "LCM at %s opened on try %ld", url, tries);
            return lcm;
        }
        if (lcm) {
            what = "cannot subscribe (join the multicast group)";
            lcm_destroy(lcm);
        }
        if (!zk_lcm_url_waits(url)) zk_opt_die("zkd", "%s at '%s'", what, url);
        zk_serve_log(d, ZK_LOG_WARN, "%s at %s (try %ld: no route to the group yet?); trying again in %.1f s",
                     what, url, tries, delay);
        if (tries == 1) /* LCM's advice is for a desk (lo); the cell's is the interface's route */
            zk_serve_log(d, ZK_LOG_WARN, "on a cell the multicast route goes on its interface: ip route add "
                         "224.0.0.0/4 dev IFACE (ip route get ADDRESS shows the one in use)");
        sd_notifyf(0, "EXTEND_TIMEOUT_USEC=%llu\nSTATUS=waiting for the network: %s at %s (try %ld)",
                   (unsigned long long)((delay + 30) * 1e6), what, url, tries);
        zkd_wait(d, delay);
        delay = delay * 2 > 30 ? 30 : delay * 2;
    }
    return NULL;
}

/* The options into d, *url and *model_path (zkd takes no positionals; the
 * log level by name): a bad one is one line on stderr and exit 2. */
static void zkd_options(int argc, char **argv, zk_serve_t *d, const char **url,
                        const char **model_path)
{
    const char *level = NULL;
    const zk_opt_t opts[] = {
        ZK_O_STR("--lcm-url", url, "URL", "the LCM URL; default: LCM_DEFAULT_URL, else " ZK_LCM_DEFAULT_URL),
        ZK_O_STR("--model", model_path, "FILE", "the model file (SPEC 1.3; - for stdin); default: the nominal model"),
        ZK_O_STR("--request-channel", &d->req_ch, "C", "default " ZK_CHANNEL_REQUEST),
        ZK_O_STR("--response-channel", &d->resp_ch, "C", "default " ZK_CHANNEL_RESPONSE " (or the request's reply_channel)"),
        ZK_O_STR("--status-channel", &d->status_ch, "C", "the 1 Hz heartbeat; default " ZK_CHANNEL_STATUS),
        ZK_O_INT("--cache", &d->cache_n, "N", "responses kept for repeated request_ids; default 16", 0, 1024),
        ZK_O_STR("--log-level", &level, "error|warn|info|debug", "default info"),
        ZK_O_END};
    const zk_prog_t prog = {"zkd", NULL, zkd_about, opts, NULL};
    char **pos = calloc((size_t)argc, sizeof *pos);
    int npos = 0;
    if (!pos) zk_opt_die("zkd", "%s", "out of memory");
    zk_opt_parse(&prog, argc - 1, argv + 1, pos, &npos);
    if (npos) zk_opt_die("zkd", "takes no positional arguments ('%s'; see zkd --help)", pos[0]);
    free(pos);
    if (level) {
        static const char *lv[] = {"error", "warn", "info", "debug"};
        int k = -1;
        for (int j = 0; j < 4; j++) if (strcmp(level, lv[j]) == 0) k = j;
        if (k < 0) zk_opt_die("zkd", "--log-level: '%s' is not error, warn, info or debug", level);
        d->level = k;
    }
}

/* The model in service: --model's file (a bad one: exit 2; its warning
 * logged) or the nominal model. */
static void zkd_model(zk_serve_t *d, const char *model_path)
{
    char msg[512], warn[1024];
    if (!model_path) {
        zk_model_nominal(&d->model);
        return;
    }
    if (zk_tool_model_load_warn(model_path, &d->model, msg, sizeof msg, warn, sizeof warn))
        zk_opt_die("zkd", "%s", msg);
    if (warn[0]) zk_serve_log(d, ZK_LOG_WARN, "%s", warn);
}

static void zkd_signals(void)
{
    /* a log reader that goes away must not kill the daemon: writes fail
     * with EPIPE instead, and serving goes on */
    signal(SIGPIPE, SIG_IGN);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = zkd_on_signal;
    /* a signal during a log write or the answer's publish must not fail
     * them with EINTR; the loop's waits are at most 200 ms, so it still
     * notices a stop within that */
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

/* The watchdog beats at half systemd's WatchdogSec, from the loop, from a
 * long request's progress hook (zk_serve_tick) and while waiting for the
 * network. */
static void zkd_watchdog_start(zk_serve_t *d)
{
    uint64_t wd_usec = 0;
    if (getenv("NOTIFY_SOCKET") && sd_watchdog_enabled(0, &wd_usec) > 0 && wd_usec > 0) {
        d->watchdog = zkd_watchdog;
        d->watchdog_s = (double)wd_usec / 2e6;
        zk_serve_log(d, ZK_LOG_INFO, "systemd watchdog: WATCHDOG=1 every %.3f s", d->watchdog_s);
    }
}

/* Serves until a stop signal (exit 0) or a failed receive (exit 1), SIGHUP
 * reloading the model between requests. */
static int zkd_serve(zk_serve_t *d, zkd_rx_t *rx, const char *model_path)
{
    while (!zkd_stop) {
        if (zkd_hup) {
            zkd_hup = 0;
            zkd_reload(d, model_path);
        }
        if (atomic_load(&rx->failed)) {
            zk_serve_log(d, ZK_LOG_ERROR, "LCM receive failed: %s", strerror(rx->err));
            return ZK_EXIT_NORESULT;
        }
        int ms = zk_serve_tick(d);
        zk_serve_next(d, ms > 200 ? 200 : ms);
    }
    return ZK_EXIT_OK;
}

/* The last log line: why, and the counters. */
static void zkd_log_stop(zk_serve_t *d)
{
    int q;
    zk_rxq_stats(&d->q, &q, NULL, NULL, NULL, NULL);
    zk_serve_log(d, ZK_LOG_INFO,
                 "stopping (%s): %lld requests, %lld errors, %lld undecodable, %lld cached, %lld dropped, %d queued "
                 "unanswered",
                 zkd_stop == SIGINT ? "SIGINT" : zkd_stop == SIGTERM ? "SIGTERM" : "receive failed",
                 (long long)d->requests, (long long)d->errors,
                 (long long)(d->undecodable + atomic_load(&d->rx_undecodable)), (long long)d->cached,
                 (long long)atomic_load(&d->rx_dropped), q);
}

int main(int argc, char **argv)
{
    static zk_serve_t d; /* about 290 KB: the workspace, request, response */
    const char *url = NULL, *model_path = NULL, *url_from;
    char msg[512];
    zk_serve_defaults(&d);
    zkd_options(argc, argv, &d, &url, &model_path);
    zkd_model(&d, model_path);
    if (zk_lcm_url_option(url, &url, &url_from, msg, sizeof msg) != 0) zk_opt_die("zkd", "%s", msg);
    zkd_signals();
    d.stop = &zkd_stop;
    if (zk_serve_alloc(&d) != 0) zk_opt_die("zkd", "%s", "out of memory");
    zkd_watchdog_start(&d);
    lcm_t *lcm = zkd_open(&d, url);
    int rc = ZK_EXIT_OK;
    zkd_rx_t rx = {.lcm = lcm, .d = &d};
    pthread_t th;
    if (lcm && zkd_rx_start(&rx, &th) != 0) zk_opt_die("zkd", "%s", "cannot start the receive thread");
    if (lcm) {
        zk_serve_log(&d, ZK_LOG_INFO, "serving %s on %s (%s; model '%s' %s)", d.req_ch, url, url_from,
                     d.model.name, d.hash);
        zkd_ready(&d);
        rc = zkd_serve(&d, &rx, model_path);
    }
    sd_notify(0, "STOPPING=1");
    if (lcm) {
        atomic_store(&rx.quit, 1);
        pthread_join(th, NULL);
    }
    zkd_log_stop(&d);
    zk_serve_end(&d);
    if (lcm) lcm_destroy(lcm);
    return rc;
}
