/* tools/zk/zk_opt.c - the optimizer subcommands of zk: intervals, loss,
 * optimize (SPEC 6.2, 6.3). Requests are the JSON of SPEC 6.2. */
#include "common/cli.h"
#include "zk/commands.h"
#include "common/fmt.h"
#include "common/json_io.h"

#include <stdlib.h>
#include <string.h>

/* Loads the model and the request file, prepares the workspace. Bad input
 * is fatal (exit 2) unless resp_out is given, then the error response is
 * returned for printing first. */
static zk_status zk__prepare(zk_cli_t *c, const char *path, zk_request_t *req,
                             zk_workspace_t *ws, zk_response_t *resp)
{
    char msg[512] = "";
    size_t len;
    zk_cli_model(c);
    char *text = zk_read_file(path, &len, msg, sizeof msg);
    if (!text) zk_cli_die(c, "%s", msg);
    zk_status st = zk_json_read_request(text, len, &c->model, req, msg, sizeof msg);
    free(text);
    if (st) {
        zk_response_error(resp, st, msg);
        return st;
    }
    return zk_optimize_prepare(&c->model, req, ws, resp);
}

typedef struct zk__big_t {
    zk_request_t req;
    zk_workspace_t ws;
    zk_response_t resp;
} zk__big_t;

/* The common start of the three commands: options, REQUEST.json as the
 * first positional (want_pos: exactly that many, -1: at least one). */
static zk__big_t *zk__start(zk_cli_t *c, int argc, char **argv, int want_pos,
                            const char *usage, const char *about, zk_status *st)
{
    zk_cli_parse(c, argc, argv, usage, about, NULL);
    if (want_pos >= 0 ? c->npos != want_pos : c->npos < 1) zk_cli_die(c, "want %s", usage);
    zk__big_t *b = malloc(sizeof *b);
    if (!b) zk_cli_die(c, "out of memory");
    *st = zk__prepare(c, c->pos[0], &b->req, &b->ws, &b->resp);
    return b;
}

int zk_cmd_intervals(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "intervals"};
    zk_status st;
    zk__big_t *b = zk__start(&c, argc, argv, 1, "REQUEST.json",
                              "One line per group: the interval lo hi where it can stand (SPEC 4).\n"
                              "REQUEST.json is the request of SPEC 6.2 (- for stdin).\n", &st);
    if (st) zk_cli_die(&c, "%s", b->resp.message);
    for (int g = 0; g < b->req.n_groups; g++) zk_cli_print(stdout, b->resp.intervals[g], 2);
    free(b);
    zk_cli_done(&c);
    return 0;
}

int zk_cmd_loss(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "loss"};
    zk_status st;
    zk__big_t *b = zk__start(&c, argc, argv, -1, "REQUEST.json t_1 .. t_G",
                              "The loss, the five criteria and the count of infeasible path points\n"
                              "at the track positions t_1 .. t_G (SPEC 5). REQUEST.json: - for stdin.\n",
                              &st);
    if (st) zk_cli_die(&c, "%s", b->resp.message);
    int G = b->req.n_groups;
    if (c.npos - 1 != G) zk_cli_die(&c, "want %d track values (one per group), got %d", G, c.npos - 1);
    double t[ZK_MAX_GROUPS];
    const char *names[ZK_MAX_GROUPS];
    char nbuf[ZK_MAX_GROUPS][16];
    for (int g = 0; g < G; g++) {
        snprintf(nbuf[g], sizeof nbuf[g], "t_%d", g + 1);
        names[g] = nbuf[g];
    }
    zk_cli_numbers(&c, 1, G, t, names);
    double lo = b->req.has_bounds ? b->req.bounds[0] : c.model.joint[0].min;
    double hi = b->req.has_bounds ? b->req.bounds[1] : c.model.joint[0].max;
    for (int g = 0; g < G; g++)
        if (t[g] < lo || t[g] > hi)
            zk_cli_die(&c, "t_%d: %g outside the track bounds [%g, %g]", g + 1, t[g], lo, hi);
    double crit[ZK_NCRIT + 2];
    int bad, nc = b->req.n_obstacles > 0 ? ZK_NCRIT : ZK_NCRIT_BASE;
    crit[0] = zk_loss_at(&b->ws, t, crit + 1, &bad);
    crit[nc + 1] = bad;
    zk_cli_print(stdout, crit, nc + 2);
    free(b);
    zk_cli_done(&c);
    return 0;
}

int zk_cmd_optimize(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "optimize"};
    zk_status st;
    zk__big_t *b = zk__start(&c, argc, argv, 1, "REQUEST.json",
                              "The JSON response of SPEC 6.2 for the request (- for stdin). Exit 1\n"
                              "when no usable path was found (infeasible, no_finite_loss), 2 on\n"
                              "bad input.\n", &st);
    if (!st) st = zk_optimize(&c.model, &b->req, &b->ws, &b->resp);
    char *json = zk_json_response(&b->resp);
    if (!json) zk_cli_die(&c, "cannot encode the response");
    puts(json);
    free(json);
    int rc = zk_cli_answer_exit(&c, &b->resp);
    free(b);
    zk_cli_done(&c);
    return rc;
}
