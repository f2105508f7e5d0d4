/* tools/calib/zk_genposes.c - `zk genposes`: the measurable calibration poses of
 * SPEC 9 as a measurement CSV with empty reflector fields (the input of
 * zk simulate-measurements and of the measuring session), and on stderr how
 * many candidates each set dropped for which reason. */
#include "common/cli.h"
#include "zk/commands.h"
#include "common/json_io.h"
#include "calib/poses_gen.h"

#include <stdlib.h>
#include <string.h>

int zk_cmd_genposes(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "genposes"};
    const char *setup = NULL, *out = NULL;
    int every = 4, explain = 0;
    const zk_opt_t opts[] = {
        ZK_O_STR("--setup", &setup, "SETUP.json", "the cell setup (SPEC 9; - for stdin); required"),
        ZK_O_STR("--out", &out, "POSES.csv", "the pose CSV; default stdout"),
        ZK_O_INT("--val-every", &every, "N", "every Nth kept pose of a set is in the validation split (0: none); default 4", 0, 1000),
        ZK_O_FLAG("--explain", &explain, "every dropped candidate with its culprit, on stderr"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "--setup SETUP.json",
                 "The measurable calibration poses of SPEC 9 as a measurement CSV with\n"
                 "empty reflector fields; on stderr the drops per set and reason.\n", opts);
    if (c.npos != 0 || !setup)
        zk_cli_die(&c, "usage: zk genposes --setup SETUP.json [--out POSES.csv] [--val-every N] "
                       "[--explain]");
    zk_cli_model(&c);
    char msg[512];
    size_t len;
    char *text = zk_read_file(setup, &len, msg, sizeof msg);
    if (!text) zk_cli_die(&c, "setup: %s", msg);
    zk_cell_t *cell = malloc(sizeof *cell);
    if (!cell) zk_cli_die(&c, "out of memory");
    if (zk_cell_parse(text, len, cell, msg, sizeof msg)) zk_cli_die(&c, "setup %s: %s", setup, msg);
    free(text);
    if (cell->nsets == 0) zk_cli_die(&c, "setup %s: sets: none defined", setup);
    zk_meas_list_t poses;
    static int drops[ZK_GEN_MAX_SETS][ZK_DROP_COUNT];
    if (zk_genposes(cell, &c.model, every, explain ? stderr : NULL, &poses, drops, msg, sizeof msg)) zk_cli_die(&c, "%s", msg);
    FILE *f = out ? zk_open_or_die(c.name, out) : stdout;
    zk_meas_write(f, &poses);
    zk_close_or_die(c.name, f, f == stdout ? "stdout" : out);
    /* the summary: one line per set and the total */
    int tot[ZK_DROP_COUNT] = {0};
    fprintf(stderr, "%-16s %9s", "set", "candidates");
    for (int d = 0; d < ZK_DROP_COUNT; d++) fprintf(stderr, " %11s", zk_drop_name(d));
    fputc('\n', stderr);
    for (int s = 0; s <= cell->nsets; s++) {
        const int *row = s < cell->nsets ? drops[s] : tot;
        int n = 0;
        for (int d = 0; d < ZK_DROP_COUNT; d++) {
            n += row[d];
            if (s < cell->nsets) tot[d] += row[d];
        }
        fprintf(stderr, "%-16s %9d", s < cell->nsets ? cell->set[s].name : "total", n);
        for (int d = 0; d < ZK_DROP_COUNT; d++) fprintf(stderr, " %11d", row[d]);
        fputc('\n', stderr);
    }
    zk_meas_free(&poses);
    free(cell);
    zk_cli_done(&c);
    return 0;
}
