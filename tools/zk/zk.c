/* tools/zk/zk.c - the zk command: dispatch to the subcommands of SPEC 6.3. */
#include "common/io.h"
#include "zk/commands.h"
#include "zednik/zednik.h"

#include <stdio.h>
#include <string.h>

static const struct zk__cmd_t {
    const char *name;
    int (*fn)(int, char **);
    const char *summary;
} zk__cmds[] = {
    {"fk", zk_cmd_fk, "tool pose in W at the joint values"},
    {"ik", zk_cmd_ik, "admissible arm joint values for a tool pose and track position"},
    {"cond", zk_cmd_cond, "the condition numbers cond_t cond_r"},
    {"model", zk_cmd_model, "print the model file (nominal or --model)"},
    {"intervals", zk_cmd_intervals, "where each group of a request can stand (SPEC 4)"},
    {"loss", zk_cmd_loss, "the loss and its criteria (SPEC 3, 10.3) at given track positions"},
    {"optimize", zk_cmd_optimize, "the JSON response to a request (SPEC 6.2)"},
    {"clearance", zk_cmd_clearance, "the arm's clearance to a request's obstacles (SPEC 10)"},
    {"send", zk_cmd_send, "the same through a running zkd over LCM"},
    {"status", zk_cmd_status, "the next heartbeat of a running zkd (exit 3: none)"},
    {"wall", zk_cmd_wall, "the wall study of SPEC 8"},
    {"job", zk_cmd_job, "check or draw a job file (reference 11)"},
    {"genposes", zk_cmd_genposes, "measurable calibration poses (SPEC 9)"},
    {"simulate-measurements", zk_cmd_simulate, "synthetic tracker data with a known truth"},
    {"calibrate", zk_cmd_calibrate, "the two-stage calibration (SPEC 9)"},
};
#define ZK__NCMDS (int)(sizeof zk__cmds / sizeof zk__cmds[0])

/* The command list; each command's options come from its own table
 * (zk COMMAND --help), so this text names none of them. */
static void zk__usage(FILE *f)
{
    fputs("usage: zk COMMAND [ARGS] [options]\n\ncommands:\n", f);
    for (int i = 0; i < ZK__NCMDS; i++) fprintf(f, "  %-22s %s\n", zk__cmds[i].name, zk__cmds[i].summary);
    fputs("\n`zk COMMAND --help`: the command's arguments and options. Every command\n"
          "takes --model FILE, --help and --version; a file argument or option of\n"
          "an input file takes - for standard input. Units: metres, radians;\n"
          "quaternions (w, x, y, z). Bad input or a failed write: one line on\n"
          "stderr, exit 2.\n", f);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        zk__usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "help") == 0 || strcmp(argv[1], "-h") == 0) {
        zk__usage(stdout);
        zk_close_or_die("zk", stdout, "stdout");
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("zk %s\n", ZK_VERSION);
        zk_close_or_die("zk", stdout, "stdout");
        return 0;
    }
    for (int i = 0; i < ZK__NCMDS; i++)
        if (strcmp(argv[1], zk__cmds[i].name) == 0) return zk__cmds[i].fn(argc - 2, argv + 2);
    if (argv[1][0] == '-') fprintf(stderr, "zk: unknown option %s (see zk --help)\n", argv[1]);
    else fprintf(stderr, "zk: unknown command '%s' (see zk --help)\n", argv[1]);
    return 2;
}
