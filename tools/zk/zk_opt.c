/* tools/zk/zk_opt.c - the optimizer subcommands of zk: intervals, loss,
 * optimize, clearance (SPEC 6.2, 6.3, 10.3). Requests are the JSON of
 * SPEC 6.2. */
#include "common/cli.h"
#include "zk/commands.h"
#include "common/fmt.h"

#include <stdlib.h>
#include <string.h>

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
    *st = zk_cli_prepare(c, c->pos[0], &b->req, &b->ws, &b->resp);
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
                              "The loss, criteria 1-5 (SPEC 3) and the count of infeasible path\n"
                              "points at the track positions t_1 .. t_G (SPEC 5); with obstacles in\n"
                              "the request the loss has criterion 6 too (SPEC 10.3), and the least\n"
                              "clearance (m) it comes from follows the count.\n"
                              "REQUEST.json: - for stdin.\n",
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
    /* loss, the five criteria of SPEC 3, infeasible[, clearance]: the
     * sixth criterion (0.1 m / clearance) is not printed, its clearance is */
    double out[ZK_NCRIT + 2], crit[ZK_NCRIT];
    int bad, n = ZK_NCRIT_BASE + 2;
    out[0] = zk_loss_at(&b->ws, t, crit, &bad);
    memcpy(out + 1, crit, ZK_NCRIT_BASE * sizeof *crit);
    out[ZK_NCRIT_BASE + 1] = bad;
    if (b->req.n_obstacles > 0) {
        zk_response_at(&b->ws, t, &b->resp);
        out[n++] = b->resp.clearance;
    }
    zk_cli_print(stdout, out, n);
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
    int rc = zk_cli_answer(&c, &b->resp);
    free(b);
    zk_cli_done(&c);
    return rc;
}

/* zk clearance REQUEST.json q0 .. q6: the clearance of one configuration
 * against the request's obstacles (SPEC 10.2), per link and the least. */
int zk_cmd_clearance(int argc, char **argv)
{
    static const char *const qn[ZK_NJ] = {"q0", "q1", "q2", "q3", "q4", "q5", "q6"};
    zk_cli_t c = {.cmd = "clearance"};
    zk_cli_parse(&c, argc, argv, "REQUEST.json q0 .. q6",
                 "The clearance (m) of each link of the arm (SPEC 10.1) at the joint values\n"
                 "q0 .. q6 against the request's obstacles (SPEC 10.2): one line per link,\n"
                 "name clearance obstacle_index (the nearest obstacle), then\n"
                 "least clearance link obstacle_index. REQUEST.json: - for stdin.\n", NULL);
    if (c.npos < 1) zk_cli_die(&c, "want REQUEST.json q0 .. q6");
    if (c.npos != 1 + ZK_NJ)
        zk_cli_die(&c, "want 7 joint values q0 .. q6 after REQUEST.json, got %d", c.npos - 1);
    double q[ZK_NJ];
    zk_cli_numbers(&c, 1, ZK_NJ, q, qn);
    char msg[512] = "";
    zk_request_t *req = malloc(sizeof *req);
    if (!req) zk_cli_die(&c, "out of memory");
    zk_status st = zk_cli_request(&c, c.pos[0], req, msg, sizeof msg);
    if (!st) st = zk_request_validate(req, &c.model, msg, sizeof msg);
    if (st) zk_cli_die(&c, "%s", msg);
    int n = req->n_obstacles;
    if (n == 0) zk_cli_die(&c, "obstacles: the request has none (SPEC 10.2)");
    zk_box_t boxes[ZK_MAX_OBSTACLES];
    for (int i = 0; i < n; i++)
        if ((st = zk_box_prepare(&req->obstacles[i], &boxes[i], msg, sizeof msg)))
            zk_cli_die(&c, "obstacles[%d]: %s", i, msg);
    double per_link[ZK_NLINKS];
    int per_obst[ZK_NLINKS];
    zk_clearance_t least;
    if ((st = zk_clearance(&c.model, q, boxes, n, per_link, per_obst, &least)))
        zk_cli_die(&c, "%s", zk_strerror(st));
    char v[32];
    for (int i = 0; i < ZK_NLINKS; i++) {
        zk_fmt_double(v, sizeof v, per_link[i]);
        printf("%s %s %d\n", zk_link_name(i), v, per_obst[i]);
    }
    zk_fmt_double(v, sizeof v, least.clearance);
    printf("least %s %s %d\n", v, zk_link_name(least.link), least.obstacle);
    free(req);
    zk_cli_done(&c);
    return 0;
}
