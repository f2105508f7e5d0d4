/* tools/jobs/zk_job.c - `zk job check JOB.json` (SPEC 11.3): the job file
 * read strictly, then every pose of every cycle checked for reach before
 * anything is optimized. */
#include "common/cli.h"
#include "jobs/job.h"
#include "jobs/job_draw.h"
#include "zk/commands.h"

#include <stdio.h>
#include <string.h>

int zk_cmd_job(int argc, char **argv)
{
    if (argc > 0 && !strcmp(argv[0], "draw")) return zk_cmd_job_draw(argc - 1, argv + 1);
    zk_cli_t c = {.cmd = "job"};
    const zk_opt_t opts[] = {ZK_O_END};
    zk_cli_parse(&c, argc, argv, "check JOB.json",
                 "Checks a job file (SPEC 11): the file strictly, then every pose of every\n"
                 "cycle for a track interval and an admissible IK solution in it (IK every\n"
                 "2 mm along the SPEC 4 interval, ends bisected) and every group for a\n"
                 "common interval. Prints the cycle count and what fails, by wall, row,\n"
                 "pair (or pallet, layer, depth row, side; helpers and nozzle poses by\n"
                 "name) and why. The model: --model, else the job's `model` (SPEC 12.3),\n"
                 "else the nominal one. Exit 0: every pose in reach; 2: a bad file or a\n"
                 "pose out of reach.\n"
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
    int fails = zk_job_check(&j, &c.model, stdout);
    printf("%s: %d cycles (%d pairs skipped at openings), %s\n", c.pos[1], j.n_cycles, j.n_skipped,
           fails ? "NOT reachable" : "every pose reachable");
    zk_job_free(&j);
    if (fails) fprintf(stderr, "zk job: %s: %d poses or groups out of reach\n", c.pos[1], fails);
    zk_cli_done(&c); /* frees c.pos */
    return fails ? 2 : 0;
}
