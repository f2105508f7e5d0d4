/* tools/jobs/zk_job.c - `zk job check JOB.json` (SPEC 11.3, 11.4): the job
 * file read strictly, then every pose of every cycle checked for reach
 * before anything is optimized, and with obstacles the baseline chain
 * checked for collisions. */
#include "common/cli.h"
#include "jobs/job.h"
#include "jobs/job_draw.h"
#include "zk/commands.h"

#include <stdio.h>
#include <string.h>

/* SPEC 11.4: the baseline chain against the obstacles; one line saying how
 * many of its cycles collide. Returns that count (-1: could not run). */
static int zk__collisions(const zk_job_t *j, const zk_model_t *m, const char *path)
{
    double least;
    int n = zk_job_check_collisions(j, m, stdout, &least);
    if (n < 0) return n;
    if (n) printf("%s: %d of %d baseline cycles collide (clearance at or below request.clearance_margin %g m, "
                  "SPEC 10.3)\n", path, n, j->n_cycles, j->clearance_margin);
    else printf("%s: no baseline cycle collides (least clearance %.4f m)\n", path, least);
    return n;
}

int zk_cmd_job(int argc, char **argv)
{
    if (argc > 0 && !strcmp(argv[0], "draw")) return zk_cmd_job_draw(argc - 1, argv + 1);
    zk_cli_t c = {.cmd = "job"};
    int allow = 0, obstacles = 0;
    const zk_opt_t opts[] = {
        ZK_O_FLAG("--obstacles", &obstacles, "check with the cycles' obstacles although the job's "
                  "request.obstacles is false (as zk wall --obstacles runs it)"),
        ZK_O_FLAG("--allow-collisions", &allow, "accept a job whose baseline chain collides (exit 0; "
                  "the collisions are still listed)"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "check JOB.json",
                 "Checks a job file (SPEC 11): the file strictly, then every pose of every\n"
                 "cycle for a track interval and an admissible IK solution in it (IK every\n"
                 "2 mm along the SPEC 4 interval, ends bisected) and every group for a\n"
                 "common interval. Prints the cycle count and what fails, by wall, row,\n"
                 "pair (or pallet, layer, depth row, side; helpers and nozzle poses by\n"
                 "name) and why. With obstacles (the job's request.obstacles, or\n"
                 "--obstacles) also a cycle needing more boxes than a request holds, and\n"
                 "the baseline chain evaluated against them (nothing optimized): each\n"
                 "cycle whose clearance is at or below the margin, with the link and the\n"
                 "obstacle by its job name, and how many collide. The model: --model,\n"
                 "else the job's `model` (SPEC 12.3), else the nominal one. Exit 0: every\n"
                 "pose in reach and no collision (or --allow-collisions); 2: a bad file, a\n"
                 "pose out of reach, too many obstacles or a baseline collision.\n"
                 "`zk job draw JOB.json --out DIR`: the job drawn (plan and walls, PNG;\n"
                 "zk job draw --help).\n",
                 opts);
    if (c.npos != 2 || strcmp(c.pos[0], "check"))
        zk_cli_die(&c, "usage: zk job check JOB.json");
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    if (zk_job_load(c.pos[1], &j, msg, sizeof msg)) zk_cli_die(&c, "%s", msg);
    /* SPEC 12.3: the job's model unless --model says otherwise */
    if (!c.model_path && j.model_path[0]) c.model_path = j.model_path;
    zk_cli_model(&c);
    j.obstacles |= obstacles;
    int over = j.obstacles && zk_job_obstacle_overflow(&j, NULL);
    int fails = zk_job_check(&j, &c.model, stdout);
    printf("%s: %d cycles (%d pairs skipped at openings), %s\n", c.pos[1], j.n_cycles, j.n_skipped,
           fails > over ? "NOT reachable" : "every pose reachable");
    /* the baseline chain only when every cycle can be run as the study would */
    int coll = !fails && j.obstacles ? zk__collisions(&j, &c.model, c.pos[1]) : 0;
    int n_cycles = j.n_cycles;
    zk_job_free(&j);
    if (fails > over) fprintf(stderr, "zk job: %s: %d poses or groups out of reach\n", c.pos[1], fails - over);
    if (over) fprintf(stderr, "zk job: %s: more obstacles in a cycle than a request holds\n", c.pos[1]);
    if (coll > 0 && !allow)
        fprintf(stderr, "zk job: %s: %d of %d baseline cycles collide (--allow-collisions accepts them)\n", c.pos[1],
                coll, n_cycles);
    zk_cli_done(&c); /* frees c.pos */
    return fails || coll < 0 || (coll > 0 && !allow) ? 2 : 0;
}
