/* tools/zk/zk.c - the zk command: dispatch to the subcommands of SPEC 6.3. */
#include "zk/commands.h"
#include "zednik/zednik.h"

#include <stdio.h>
#include <string.h>

static const char zk__usage[] =
    "usage: zk COMMAND [ARGS] [--model FILE]\n"
    "\n"
    "  fk q0 q1 .. q6                    tool pose in W: x y z qw qx qy qz\n"
    "  ik x y z qw qx qy qz t [--config U|D|-] [--all]\n"
    "                                    admissible q1..q6, one per line, nearest to\n"
    "                                    q = 0 first; --all: every solution with its\n"
    "                                    branch, bulge and admissibility\n"
    "  cond q0 q1 .. q6 [--mode rows|wrist]\n"
    "                                    cond_t cond_r\n"
    "  model                             print the model file (nominal or --model)\n"
    "  intervals REQUEST.json            one line per group: lo hi (SPEC 4)\n"
    "  loss REQUEST.json t_1 .. t_G      loss, the five criteria, infeasible points\n"
    "  optimize REQUEST.json             the JSON response (SPEC 6.2); exit 1 when no\n"
    "                                    feasible path was found, 2 on bad input\n"
    "  send REQUEST.json [--lcm-url URL] [--id N] [--timeout S] [--retries N]\n"
    "       [--channel C] [--reply-channel C] [--repeat N]\n"
    "                                    the same through a running zkd over LCM;\n"
    "                                    exit 3 when no response came in time\n"
    "  wall [--lcm URL] [--weights w1,..,w5] [--max-feval N] [--interp N]\n"
    "       [--bounds lo,hi] [--rows A-B] [--json FILE] [--out DIR]\n"
    "       [--write-requests DIR] [--sweep-time-weight w,w,..]\n"
    "       [--slice CYCLE G1 G2 [--step S]] [--progress CYCLE]\n"
    "                                    the wall study of SPEC 8: optimized against\n"
    "                                    the baseline rule, per row and in total\n"
    "  genposes --setup SETUP.json [--out POSES.csv] [--val-every N]\n"
    "       [--explain]                  (--explain: every drop with its culprit)\n"
    "                                    measurable calibration poses (SPEC 9): the\n"
    "                                    CSV, and the drop reasons on stderr\n"
    "  simulate-measurements POSES.csv --setup SETUP.json [--out FILE] [--truth J]\n"
    "       [--truth-model FILE] [--seed N] [--outliers F] [--deflection M]\n"
    "       [--noise-scale S]              synthetic tracker data with a known truth\n"
    "  calibrate MEASUREMENTS.csv --setup SETUP.json [--out MODEL] [--report J]\n"
    "       [--quiet]                    the two-stage calibration: tables on stdout,\n"
    "                                    progress on stderr, the model file\n"
    "\n"
    "Units: metres, radians; quaternions (w, x, y, z). Bad input: one line on\n"
    "stderr, exit 2.\n";

int main(int argc, char **argv)
{
    static const struct { const char *name; int (*fn)(int, char **); } cmds[] = {
        {"fk", zk_cmd_fk},       {"ik", zk_cmd_ik},     {"cond", zk_cmd_cond},
        {"model", zk_cmd_model}, {"intervals", zk_cmd_intervals},
        {"loss", zk_cmd_loss},   {"optimize", zk_cmd_optimize},
        {"send", zk_cmd_send},   {"wall", zk_cmd_wall},
        {"genposes", zk_cmd_genposes}, {"simulate-measurements", zk_cmd_simulate},
        {"calibrate", zk_cmd_calibrate},
    };
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "help") == 0 ||
        strcmp(argv[1], "-h") == 0) {
        fputs(zk__usage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("zk %s\n", ZK_VERSION);
        return 0;
    }
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (strcmp(argv[1], cmds[i].name) == 0) return cmds[i].fn(argc - 2, argv + 2);
    fprintf(stderr, "zk: unknown command '%s' (see zk --help)\n", argv[1]);
    return 2;
}
