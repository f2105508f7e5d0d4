/* tools/lcm/zk_send.c - `zk send REQUEST.json`: publish a request to a running
 * zkd over LCM, wait for the response with the same request_id (retrying
 * with the same id, which the daemon answers from its cache if it already
 * did the work), print it as the JSON of `zk optimize`. Exit as zk
 * optimize does for the answer's status (zk_cli_answer_exit: 0, 1 or 2,
 * with its stderr line), 3 on timeout, 2 on bad input. `--repeat N` sends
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

int zk_cmd_send(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "send"};
    const char *url = NULL, *channel = ZK_CHANNEL_REQUEST, *reply = NULL;
    long long id = 0;
    double timeout = 20.0;
    int retries = 2, repeat = 1, stats = 0, id_set = 0;
    const zk_opt_t opts[] = {
        ZK_O_STR("--lcm-url", &url, "URL", "the LCM URL; default: LCM's default (LCM_DEFAULT_URL)"),
        ZK_O_I64("--id", &id, "N", "the request_id; default: a fresh one", 0, 0, .seen = &id_set),
        ZK_O_DBL("--timeout", &timeout, "S", "seconds to wait in all, split over the tries; default 20", 0.001, 86400),
        ZK_O_INT("--retries", &retries, "N", "tries after the first, same id; default 2", 0, 100),
        ZK_O_STR("--channel", &channel, "C", "the request channel; default " ZK_CHANNEL_REQUEST),
        ZK_O_STR("--reply-channel", &reply, "C", "the reply_channel of the request; default: the daemon's"),
        ZK_O_INT("--repeat", &repeat, "N", "send N requests with consecutive ids (load tests)", 1, 1000000),
        ZK_O_FLAG("--stats", &stats, "print round-trip times (p50, p99, max) and the rate, not the JSON"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "REQUEST.json",
                 "The request (SPEC 6.2; - for stdin) through a running zkd over LCM; prints\n"
                 "the JSON response and exits as zk optimize does (0 converged or budget,\n"
                 "1 no usable path, 2 bad input and other errors); 3 when no response came\n"
                 "in time.\n", opts);
    if (c.npos != 1) zk_cli_die(&c, "want REQUEST.json");
    if (!id_set) id = zk__fresh_id();
    char msg[512] = "";
    zk_request_t *req = malloc(sizeof *req);
    zk_response_t *resp = malloc(sizeof *resp);
    if (!req || !resp) zk_cli_die(&c, "out of memory");
    zk_status st = zk_cli_request(&c, c.pos[0], req, msg, sizeof msg);
    if (st) zk_cli_die(&c, "%s", msg);
    /* the wire carries one lin_interpolation per group: a count that
     * differs would be padded or cut silently, so it is refused here in
     * zk optimize's words */
    if (req->n_lin != req->n_groups)
        zk_cli_die(&c, "lin_interpolation: %d entries for %d groups", req->n_lin, req->n_groups);
    /* request ids id .. id + repeat - 1 must not overflow; LCM channels
     * have at most 63 characters (zkd would answer elsewhere) */
    if (id > INT64_MAX - (repeat - 1)) zk_cli_die(&c, "--id: %lld + --repeat %d overflows", (long long)id, repeat);
    if (reply && strlen(reply) > 63) zk_cli_die(&c, "--reply-channel: longer than LCM's 63 characters");
    if (channel && strlen(channel) > 63) zk_cli_die(&c, "--channel: longer than LCM's 63 characters");
    zk_lcm_client_t cl;
    if (zk_lcm_client_open(&cl, url, channel, reply) != 0)
        zk_cli_die(&c, "cannot open LCM at '%s'", url ? url : "(default)");
    int rc = 0;
    double *rtt = stats ? malloc(sizeof *rtt * (size_t)repeat) : NULL;
    if (stats && !rtt) zk_cli_die(&c, "out of memory");
    double t_all = zk_clock_now();
    for (int n = 0; n < repeat && rc == 0; n++) {
        double t_req = zk_clock_now();
        if (zk_lcm_client_call(&cl, req, id + n, timeout, retries, resp) != 0) {
            fprintf(stderr, "zk send: no response for request_id %lld within %g s (%d tries)\n",
                    (long long)(id + n), timeout, retries + 1);
            rc = 3;
            break;
        }
        if (rtt) rtt[n] = zk_clock_now() - t_req;
        if (repeat == 1 && !stats) {
            char *json = zk_json_response(resp);
            if (!json) zk_cli_die(&c, "out of memory");
            puts(json);
            free(json);
        }
        /* an error answer: zk optimize's exit status and stderr line */
        rc = zk_cli_answer_exit(&c, resp);
    }
    if (repeat > 1 && rc == 0)
        printf("%d responses, ids %lld .. %lld, all matched\n", repeat, (long long)id,
               (long long)(id + repeat - 1));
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
    free(req);
    free(resp);
    zk_cli_done(&c);
    return rc;
}
