/* tools/calib/zk_genposes.c - `zk genposes`: the measurable calibration poses of
 * SPEC 9 as a measurement CSV with empty reflector fields (the input of
 * zk simulate-measurements and of the measuring session), and on stderr how
 * many candidates each set dropped for which reason. */
#include "common/cli.h"
#include "zk/commands.h"
#include "common/json_io.h"
#include "calib/poses_gen.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

int zk_cmd_genposes(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "genposes"};
    static const char *const flags[] = {"--explain", NULL};
    static const char *const valued[] = {"--setup", "--out", "--val-every", NULL};
    const char *v[3] = {NULL, NULL, NULL};
    int fl[1] = {0};
    zk_cli_parse(&c, argc, argv, flags, fl, valued, v);
    if (c.npos != 0 || !v[0])
        zk_cli_die(&c, "usage: zk genposes --setup SETUP.json [--out POSES.csv] [--val-every N] "
                       "[--explain]");
    zk_cli_model(&c);
    int every = 4;
    if (v[2]) {
        char *end;
        errno = 0;
        long n = strtol(v[2], &end, 10);
        if (errno || *end || end == v[2] || n < 0 || n > 1000)
            zk_cli_die(&c, "--val-every: '%s' is not an integer in [0, 1000]", v[2]);
        every = (int)n;
    }
    char msg[512];
    size_t len;
    char *text = zk_read_file(v[0], &len, msg, sizeof msg);
    if (!text) zk_cli_die(&c, "setup %s", msg);
    zk_cell_t *cell = malloc(sizeof *cell);
    if (!cell) zk_cli_die(&c, "out of memory");
    if (zk_cell_parse(text, len, cell, msg, sizeof msg)) zk_cli_die(&c, "setup %s: %s", v[0], msg);
    free(text);
    if (cell->nsets == 0) zk_cli_die(&c, "setup %s: sets: none defined", v[0]);
    zk_meas_list_t out;
    static int drops[ZK_GEN_MAX_SETS][ZK_DROP_COUNT];
    if (zk_genposes(cell, &c.model, every, fl[0] ? stderr : NULL, &out, drops, msg, sizeof msg)) zk_cli_die(&c, "%s", msg);
    FILE *f = stdout;
    if (v[1] && strcmp(v[1], "-") != 0 && !(f = fopen(v[1], "w")))
        zk_cli_die(&c, "%s: %s", v[1], strerror(errno));
    zk_meas_write(f, &out);
    if (f != stdout ? (ferror(f) | fclose(f)) : fflush(f)) zk_cli_die(&c, "write error");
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
    zk_meas_free(&out);
    free(cell);
    free(c.pos);
    return 0;
}
