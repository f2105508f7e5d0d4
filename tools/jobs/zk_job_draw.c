/* tools/jobs/zk_job_draw.c - `zk job draw JOB.json --out DIR` (reference 11.6):
 * the job read strictly, its drawing's data and gnuplot script written
 * into DIR, then gnuplot run on them (plan.png, wall_1.png ..), before
 * anything is checked or optimized. */
#include "common/cli.h"
#include "common/gnuplot.h"
#include "jobs/job_draw.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* mkdir -p: DIR and its missing parents (a commissioner's
 * `--out drawings/house` works in a fresh folder). 0, or -1 with errno. */
static int zk__mkdirs(const char *dir)
{
    char p[4096];
    size_t n = strlen(dir);
    if (n == 0 || n >= sizeof p) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(p, dir, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (p[i] != '/' && p[i] != 0) continue;
        char keep = p[i];
        p[i] = 0;
        if (mkdir(p, 0777) && errno != EEXIST) return -1;
        p[i] = keep;
    }
    return 0;
}

int zk_cmd_job_draw(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "job draw"};
    const char *out = NULL;
    const zk_opt_t opts[] = {
        ZK_O_STR("--out", &out, "DIR", "the folder of the pictures, their data and draw.gp (made if missing)"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "JOB.json --out DIR",
                 "Draws a job file (reference 11.6) before anything runs, with gnuplot (PNG):\n"
                 "DIR/plan.png, the plan view in the job's frame (the track's: x along it):\n"
                 "the track between joint 0's limits and the job's extaxis_bounds, the\n"
                 "arm's reach from both track ends at the bottom and top rows' place\n"
                 "heights (where tool0 pointing down has its wrist centre in the model's\n"
                 "region, SPEC 4 / 12.4: the check's first test), every wall with its\n"
                 "bottom row's pairs, the pairs skipped at openings, the openings, the\n"
                 "working face and the laying direction, the pallets' bases and stacks\n"
                 "and the nozzle stand (the obstacle boxes of cycle 1); DIR/wall_N.png,\n"
                 "walls[N-1] in elevation as the robot sees it: every row's pairs with the\n"
                 "cycle laying them, the even rows' shift, the skipped pairs, the\n"
                 "openings. DIR also keeps the data and draw.gp (`gnuplot draw.gp` there\n"
                 "draws them again). gnuplot: $ZK_GNUPLOT, else gnuplot on PATH. The\n"
                 "model: --model, else the job's `model` (SPEC 12.3), else the nominal\n"
                 "one. Exit 0: drawn; 1: gnuplot missing or failed; 2: a bad file or\n"
                 "option, DIR not writable.\n",
                 opts);
    if (c.npos != 1) zk_cli_die(&c, "usage: zk job draw JOB.json --out DIR");
    if (!out || !*out) zk_cli_die(&c, "--out DIR is required (the folder of the pictures)");
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    if (zk_job_load(c.pos[0], &j, msg, sizeof msg)) zk_cli_die(&c, "%s", msg);
    /* SPEC 12.3: the job's model unless --model says otherwise */
    if (!c.model_path && j.model_path[0]) c.model_path = j.model_path;
    zk_cli_model(&c);
    if (zk__mkdirs(out)) zk_cli_die(&c, "--out: cannot make %s: %s", out, strerror(errno));
    const char *base = strrchr(c.pos[0], '/');
    if (zk_job_draw_write(&j, &c.model, out, base ? base + 1 : c.pos[0], msg, sizeof msg)) {
        zk_job_free(&j);
        zk_cli_die(&c, "%s", msg);
    }
    const char *gnuplot = zk_gnuplot_find();
    int rc = 0;
    const char *env = getenv("ZK_GNUPLOT");
    if (!gnuplot) {
        if (env && *env)
            fprintf(stderr, "zk job draw: %s (ZK_GNUPLOT) is not an executable: install gnuplot (Debian: apt-get "
                            "install gnuplot-nox) or fix ZK_GNUPLOT; the data and %s are in %s\n",
                    env, ZK_JOB_DRAW_SCRIPT, out);
        else
            fprintf(stderr, "zk job draw: gnuplot is not on PATH: install it (Debian: apt-get install gnuplot-nox) "
                            "or set ZK_GNUPLOT to its path; the data and %s are in %s\n",
                    ZK_JOB_DRAW_SCRIPT, out);
        rc = 1;
    } else if (zk_job_draw_run(gnuplot, out, &j, ZK_JOB_DRAW_TIMEOUT_S, msg, sizeof msg)) {
        fprintf(stderr, "zk job draw: %s\n", msg);
        rc = 1;
    } else {
        printf("%s/plan.png", out);
        for (int w = 0; w < j.n_walls; w++) printf(" %s/wall_%d.png", out, w + 1);
        printf(": %s drawn (%d wall%s, %d cycles, %d pairs skipped at openings)\n", c.pos[0], j.n_walls,
               j.n_walls == 1 ? "" : "s", j.n_cycles,
               j.n_skipped);
    }
    zk_job_free(&j);
    zk_cli_done(&c);
    return rc;
}
