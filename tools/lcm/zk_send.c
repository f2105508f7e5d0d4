/* tools/lcm/zk_send.c - `zk send REQUEST.json`: publish a request to a running
 * zkd over LCM, wait for the response with the same request_id (retrying
 * with the same id, which the daemon answers from its cache if it already
 * did the work), print it as the JSON of `zk optimize`. Exit as zk
 * optimize does for the answer's status (zk_cli_answer_exit: 0, 1 or 2,
 * with its stderr line), 3 on timeout, 2 on bad input. A request refused
 * before sending (it does not decode; with --model, it fails zk optimize's
 * validation against that model) gets zk optimize's error answer, printed
 * by the same code (zk_cli_prepare, zk_cli_answer). `--repeat N` sends
 * N requests with consecutive ids (load tests) and stops at the first
 * answer that is not converged or budget. */
#define _GNU_SOURCE
#include "common/clock.h"
#include "common/cli.h"
#include "zk/commands.h"
#include "common/fmt.h"
#include "common/json_io.h"
#include "common/stats.h"
#include "lcm/lcm_client.h"
#include "lcm/lcm_url.h"

#include <lcm/lcm.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static int64_t zk__fresh_id(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    /* microseconds with the pid folded into the low bits: unique enough
     * across the cell's clients */
    return ((int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000) * 1024 + (getpid() & 1023);
}

/* What can be refused before sending, in zk optimize's words: 0, or the
 * status with the error answer in resp. Without --model only what the wire
 * cannot carry; with --model F also zk optimize --model F's validation
 * (limits, reach, intervals) on a copy, so the request goes out as read. */
static zk_status zk__check(zk_cli_t *c, const char *path, zk_request_t *req, zk_response_t *resp)
{
    zk_status st = zk_cli_prepare(c, path, req, NULL, resp);
    if (st || !c->model_path) {
        /* one lin_interpolation per group on the wire: another count
         * would be padded or cut silently */
        if (!st && req->n_lin != req->n_groups) {
            char msg[96];
            snprintf(msg, sizeof msg, "lin_interpolation: %d entries for %d groups", req->n_lin,
                     req->n_groups);
            zk_response_error(resp, st = ZK_ESIZE, msg);
        }
        return st;
    }
    struct {
        zk_request_t req;
        zk_workspace_t ws;
    } *v = malloc(sizeof *v);
    if (!v) zk_cli_die(c, "out of memory");
    v->req = *req;
    st = zk_optimize_prepare(&c->model, &v->req, &v->ws, resp);
    free(v);
    return st;
}

typedef struct zk__send_t {
    const char *url, *channel, *reply;
    long long id;
    double timeout;
    int retries, repeat, stats;
} zk__send_t;

/* Sends req o->repeat times and prints the answer (or the summary, or the
 * round-trip times); the exit status. */
static int zk__send(zk_cli_t *c, const zk__send_t *o, const zk_request_t *req, zk_response_t *resp)
{
    zk_lcm_client_t cl;
    if (zk_lcm_client_open(&cl, o->url, o->channel, o->reply) != 0)
        zk_cli_die(c, "cannot open LCM at '%s'", o->url ? o->url : "(default)");
    int rc = 0, repeat = o->repeat;
    double *rtt = o->stats ? malloc(sizeof *rtt * (size_t)repeat) : NULL;
    if (o->stats && !rtt) zk_cli_die(c, "out of memory");
    double t_all = zk_clock_now();
    for (int n = 0; n < repeat && rc == 0; n++) {
        double t_req = zk_clock_now();
        if (zk_lcm_client_call(&cl, req, o->id + n, o->timeout, o->retries, resp) != 0) {
            fprintf(stderr, "zk send: no response for request_id %lld within %g s (%d tries)\n",
                    (long long)(o->id + n), o->timeout, o->retries + 1);
            rc = ZK_EXIT_NOANSWER;
            break;
        }
        if (rtt) rtt[n] = zk_clock_now() - t_req;
        /* the answer as zk optimize prints it, or only its exit status and
         * stderr line (--repeat, --stats) */
        rc = repeat == 1 && !o->stats ? zk_cli_answer(c, resp) : zk_cli_answer_exit(c, resp);
    }
    if (repeat > 1 && rc == 0)
        printf("%d responses, ids %lld .. %lld, all matched\n", repeat, o->id, o->id + repeat - 1);
    if (rtt && rc == 0) {
        double wall = zk_clock_now() - t_all;
        size_t n = (size_t)repeat;
        zk_stats_sort(rtt, n);
        printf("rtt_p50_ms=%.3f rtt_p99_ms=%.3f rtt_max_ms=%.3f rate_per_s=%.1f n=%d\n",
               1e3 * zk_percentile_sorted(rtt, n, 50), 1e3 * zk_percentile_sorted(rtt, n, 99),
               1e3 * rtt[n - 1], repeat / wall, repeat);
    }
    free(rtt);
    zk_lcm_client_close(&cl);
    return rc;
}

int zk_cmd_send(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "send",
                  .model_help = "the daemon's model file: validate the request against it before sending "
                                "(and take its defaults); default: the nominal model's defaults, no validation"};
    zk__send_t o = {.channel = ZK_CHANNEL_REQUEST, .timeout = 20.0, .retries = 2, .repeat = 1};
    int id_set = 0;
    const zk_opt_t opts[] = {
        ZK_O_STR("--lcm-url", &o.url, "URL", "the LCM URL; default: LCM's default (LCM_DEFAULT_URL)"),
        ZK_O_I64("--id", &o.id, "N", "the request_id; default: a fresh one", 0, 0, .seen = &id_set),
        ZK_O_DBL("--timeout", &o.timeout, "S", "seconds to wait in all, split over the tries; default 20", 0.001, 86400),
        ZK_O_INT("--retries", &o.retries, "N", "tries after the first, same id; default 2", 0, 100),
        ZK_O_STR("--channel", &o.channel, "C", "the request channel; default " ZK_CHANNEL_REQUEST),
        ZK_O_STR("--reply-channel", &o.reply, "C", "the reply_channel of the request; default: the daemon's"),
        ZK_O_INT("--repeat", &o.repeat, "N", "send N requests with consecutive ids (load tests)", 1, 1000000),
        ZK_O_FLAG("--stats", &o.stats, "print round-trip times (p50, p99, max) and the rate, not the JSON"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "REQUEST.json",
                 "The request (SPEC 6.2; - for stdin) through a running zkd over LCM; prints\n"
                 "the JSON response and exits as zk optimize does (0 converged or budget,\n"
                 "1 no usable path, 2 bad input and other errors); 3 when no response came\n"
                 "in time. A request that does not decode is not sent: zk optimize's error\n"
                 "answer is printed instead, exit 2. --model FILE (the daemon's model): the\n"
                 "request is also validated against it as zk optimize --model FILE does\n"
                 "(limits, reach, intervals) and not sent if it fails; the request's\n"
                 "defaults (max_joint_speeds) come from FILE, else from the nominal model.\n",
                 opts);
    if (c.npos != 1) zk_cli_die(&c, "want REQUEST.json");
    char umsg[600];
    if (zk_lcm_url_option(o.url, NULL, NULL, umsg, sizeof umsg) != 0) zk_cli_die(&c, "%s", umsg);
    if (!id_set) o.id = zk__fresh_id();
    /* request ids id .. id + repeat - 1 must not overflow; LCM channels
     * have at most 63 characters (zkd would answer elsewhere) */
    if (o.id > INT64_MAX - (o.repeat - 1)) zk_cli_die(&c, "--id: %lld + --repeat %d overflows", o.id, o.repeat);
    if (o.reply && strlen(o.reply) > 63) zk_cli_die(&c, "--reply-channel: longer than LCM's 63 characters");
    if (strlen(o.channel) > 63) zk_cli_die(&c, "--channel: longer than LCM's 63 characters");
    zk_request_t *req = malloc(sizeof *req);
    zk_response_t *resp = malloc(sizeof *resp);
    if (!req || !resp) zk_cli_die(&c, "out of memory");
    int rc = zk__check(&c, c.pos[0], req, resp) ? zk_cli_answer(&c, resp) : zk__send(&c, &o, req, resp);
    free(req);
    free(resp);
    zk_cli_done(&c);
    return rc;
}
