/* tools/jobs/zk_job.c - `zk job check JOB.json` (SPEC 11.3, 11.5): the job
 * file read strictly, then every pose of every cycle checked for reach
 * before anything is optimized, and the baseline chain checked for cycles
 * without a feasible path (collisions, points without IK). */
#include "common/cli.h"
#include "jobs/job.h"
#include "jobs/job_draw.h"
#include "zk/commands.h"

#include <stdio.h>
#include <string.h>

/* SPEC 11.5: the baseline chain as the study runs it; one line saying how
 * many of its cycles have no feasible path, and why. Returns that count
 * (-1: could not run). */
static int zk__baseline(const zk_job_t *j, const zk_model_t *m, const char *path)
{
    zk_job_base_sum_t sum;
    char what[400];
    int n = zk_job_check_baseline(j, m, stdout, &sum);
    if (n < 0) return n;
    zk_job_baseline_what(j, &sum, what, sizeof what);
    printf("%s: %s\n", path, what);
    return n;
}

/* The summary of zk_job_check_sum's failures: the cycles line on stdout
 * (reach only when the poses were checked), what failed on stderr. */
static void zk__summary(const zk_job_t *j, const zk_job_check_sum_t *s, const char *path)
{
    int early = s->values || s->strip || s->cross || s->stand || s->other; /* refused before the poses */
    printf("%s: %d cycles (%d pairs skipped at openings), %s\n", path, j->n_cycles, j->n_skipped,
           early ? "refused before the reach check (above)" : s->reach ? "NOT reachable" : "every pose reachable");
    char what[400];
    zk_job_check_what(s, what, sizeof what);
    if (what[0]) fprintf(stderr, "zk job: %s: %s\n", path, what);
}

int zk_cmd_job(int argc, char **argv)
{
    if (argc > 0 && !strcmp(argv[0], "draw")) return zk_cmd_job_draw(argc - 1, argv + 1);
    zk_cli_t c = {.cmd = "job"};
    int allow = 0, obstacles = 0;
    const zk_opt_t opts[] = {
        ZK_O_FLAG("--obstacles", &obstacles, "check with the cycles' obstacles although the job's "
                  "request.obstacles is false (as zk wall --obstacles runs it)"),
        ZK_O_FLAG("--allow-infeasible-baseline", &allow, "accept a job with baseline cycles without a feasible "
                  "path (exit 0; they are still listed)", .alias = "--allow-collisions"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "check JOB.json",
                 "Checks a job file (SPEC 11): the file strictly, then every pose of every\n"
                 "cycle for a track interval and an admissible IK solution in it (IK every\n"
                 "2 mm along the SPEC 4 interval, ends bisected) and every group for a\n"
                 "common interval. Prints the cycle count and what fails, by wall, row,\n"
                 "pair (or pallet, layer, depth row, side; helpers and nozzle poses by\n"
                 "name) and why. Then the baseline chain evaluated as zk wall runs it\n"
                 "(nothing optimized; with obstacles: the job's request.obstacles, or\n"
                 "--obstacles, which also refuses a cycle needing more boxes than a request\n"
                 "holds): each cycle without a feasible path, with why (a collision: the\n"
                 "clearance, the link and the obstacle by its job name; path points\n"
                 "without an admissible IK solution; a request that cannot be prepared),\n"
                 "and how many. The model: --model, else the job's `model` (SPEC 12.3),\n"
                 "else the nominal one. Exit 0: every pose in reach and every baseline\n"
                 "cycle feasible (or --allow-infeasible-baseline, old name\n"
                 "--allow-collisions); 2: a bad file or job value, a wall across the\n"
                 "track's strip, a pose out of reach, too many obstacles or a baseline\n"
                 "cycle without a feasible path.\n"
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
    zk_job_check_sum_t sum;
    int fails = zk_job_check_sum(&j, &c.model, stdout, &sum);
    zk__summary(&j, &sum, c.pos[1]);
    /* the baseline chain only when every cycle can be run as the study would */
    int base = !fails ? zk__baseline(&j, &c.model, c.pos[1]) : 0;
    if (base > 0 && !allow)
        fprintf(stderr, "zk job: %s: %d of %d baseline cycles without a feasible path (--allow-infeasible-baseline "
                "accepts them)\n", c.pos[1], base, j.n_cycles);
    zk_job_free(&j);
    zk_cli_done(&c); /* frees c.pos */
    return fails || base < 0 || (base > 0 && !allow) ? 2 : 0;
}
